//! The Theorem 8 oracle: the time-optimal control for a friction level
//! known in advance (docs/design.md section 2).
//!
//! For every realisation of `V` the time-optimal control is bang-bang with
//! values `±1` and at most one switch [25]-[28]: `σ` until `t_s`, then `−σ`
//! until the arrival `t_f`. This module finds `σ`, `t_s` and `t_f`
//!
//! * in closed form for Coulomb friction with a constant level
//!   ([`coulomb_constant`]), for rest and moving targets;
//! * by shooting for any shape and any level `ν(t, x1)`
//!   ([`shoot`]): the end position after `σ` until `t_s` and `−σ` until the
//!   velocity reaches the target velocity is monotone in `t_s`, so a secant
//!   iteration on `t_s`, safeguarded by a bracket (bisection when a step
//!   leaves it), finds the unique switch. The arcs are integrated with
//!   the Dormand–Prince integrator, with events at zero velocity (stick or
//!   reversal) and at breakaway.
//!
//! The oracle's `t_f` is the lower bound `T*` every benchmark compares
//! against. Stiction follows the plant: at rest the body is held while
//! `|u| <= max(s, f(0+))·max(ν, 0)`; a manoeuvre that must restart from rest
//! against a level that holds `|u| = 1` is unreachable.

mod bound;

pub use bound::{ChainBound, chain_bound};

use crate::friction::FrictionShape;
use crate::numerics::ode::{Direction, Options, Stop, integrate};
use crate::numerics::root::brent;

/// A time-optimal manoeuvre: `first` on `[0, t_switch)`, `−first` on
/// `[t_switch, t_arrival)` (times from the start).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Optimal {
    /// The first control `σ ∈ {−1, +1}` (0 when the start is the target).
    pub first: f64,
    /// The switch time `t_s` (s); `t_s = t_f` for a single arc [27]-[28].
    pub t_switch: f64,
    /// The arrival time `t_f` (s): the minimum time `T*`.
    pub t_arrival: f64,
}

impl Optimal {
    /// The optimal control at time `t` after the start (0 after arrival).
    pub fn control_at(&self, t: f64) -> f64 {
        if t < self.t_switch {
            self.first
        } else if t < self.t_arrival {
            -self.first
        } else {
            0.0
        }
    }
}

/// Why the oracle has no answer.
#[derive(Debug, Clone, PartialEq)]
pub enum OracleError {
    /// The manoeuvre needs a restart from rest that stiction forbids
    /// (`1 <= max(s, f(0+))·ν` when the body is at rest).
    Unreachable(String),
    /// The shooting did not converge or an arc could not be integrated.
    Numerical(String),
}

impl std::fmt::Display for OracleError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Unreachable(m) => write!(f, "target unreachable: {m}"),
            Self::Numerical(m) => write!(f, "oracle failed: {m}"),
        }
    }
}

impl std::error::Error for OracleError {}

/// The mechanical data of a problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mechanics {
    /// `a_max = force_max / mass` (m/s²).
    pub a_max: f64,
    /// The friction shape.
    pub shape: FrictionShape,
    /// The stiction factor `s >= 0`.
    pub stiction: f64,
}

impl Mechanics {
    /// The holding threshold at rest for level `nu` (plant convention).
    fn hold(&self, nu: f64) -> f64 {
        self.stiction.max(self.shape.limit_at_zero()) * nu.max(0.0)
    }
}

/// Closed form for Coulomb friction with a constant level `nu`, from
/// `(x1, x2)` to the target `(p_f, w_f)`.
pub fn coulomb_constant(
    mech: &Mechanics,
    nu: f64,
    start: (f64, f64),
    target: (f64, f64),
) -> Result<Optimal, OracleError> {
    let (m, x1, x2, w) = frame(start, target);
    let a1 = mech.a_max * (1.0 - nu);
    let a2 = mech.a_max * (1.0 + nu);
    let restart = |at: &str| -> Result<(), OracleError> {
        if 1.0 <= mech.hold(nu) {
            Err(OracleError::Unreachable(format!(
                "stiction holds the body at rest {at} (max(s, f(0+))·nu = {} >= 1)",
                mech.hold(nu)
            )))
        } else {
            Ok(())
        }
    };
    if x1 == 0.0 && x2 == w {
        return Ok(Optimal {
            first: 0.0,
            t_switch: 0.0,
            t_arrival: 0.0,
        });
    }
    // The three-part curve of the true level (see geometry.rs).
    let c = -w * w / (2.0 * a1);
    let curve = if x2 > w || w == 0.0 && x2 >= 0.0 {
        -(x2 * x2 - w * w) / (2.0 * a2)
    } else if x2 >= 0.0 {
        -(w * w - x2 * x2) / (2.0 * a1)
    } else {
        c + x2 * x2 / (2.0 * a2)
    };
    let s = x1 - curve;
    let inv = 1.0 / (2.0 * a1) + 1.0 / (2.0 * a2);
    let plus_first = s < 0.0 || (s == 0.0 && (x2 < w || (w == 0.0 && x2 < 0.0)));
    let opt = if plus_first {
        // σ = +1: stop a reverse motion, drive to the peak v_p, brake to w.
        let (x1r, v0, t0) = if x2 < 0.0 {
            (x1 - x2 * x2 / (2.0 * a2), 0.0, -x2 / a2)
        } else {
            (x1, x2, 0.0)
        };
        let vp = ((-x1r + v0 * v0 / (2.0 * a1) + w * w / (2.0 * a2)) / inv)
            .max(0.0)
            .sqrt();
        let vp = vp.max(w).max(v0);
        if v0 == 0.0 && vp > 0.0 {
            restart(if t0 > 0.0 {
                "after stopping the reverse motion"
            } else {
                "at the start"
            })?;
        }
        let ts = t0 + (vp - v0) / a1;
        Optimal {
            first: 1.0,
            t_switch: ts,
            t_arrival: ts + (vp - w) / a2,
        }
    } else if x2 > w && s == 0.0 {
        // on the braking part: one arc of −1 [28]
        Optimal {
            first: -1.0,
            t_switch: (x2 - w) / a2,
            t_arrival: (x2 - w) / a2,
        }
    } else {
        // σ = −1: stop a forward motion, drive backwards to speed v, then +1
        // brakes it and (for w > 0) drives up to w through the crossing c.
        let (x1r, v0, t0) = if x2 > 0.0 {
            (x1 + x2 * x2 / (2.0 * a2), 0.0, x2 / a2)
        } else {
            (x1, -x2, 0.0)
        };
        let v = ((x1r - c + v0 * v0 / (2.0 * a1)) / inv)
            .max(0.0)
            .sqrt()
            .max(v0);
        if v0 == 0.0 && v > 0.0 {
            restart(if t0 > 0.0 {
                "after stopping the forward motion"
            } else {
                "at the start"
            })?;
        }
        if w > 0.0 {
            restart("at the reversal before the target")?;
        }
        let ts = t0 + (v - v0) / a1;
        Optimal {
            first: -1.0,
            t_switch: ts,
            t_arrival: ts + v / a2 + w / a1,
        }
    };
    Ok(Optimal {
        first: m * opt.first,
        ..opt
    })
}

/// Target frame and mirror: returns `(m, x1 − p_f, x2, w)` multiplied by
/// `m = ±1` so that `w >= 0`.
fn frame(start: (f64, f64), target: (f64, f64)) -> (f64, f64, f64, f64) {
    let m = if target.1 < 0.0 { -1.0 } else { 1.0 };
    (m, m * (start.0 - target.0), m * start.1, m * target.1)
}

/// Integration settings of the shooting oracle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShootingOptions {
    /// Relative tolerance of the arcs.
    pub rtol: f64,
    /// Absolute tolerance of the switch time (s).
    pub t_tol: f64,
    /// The longest manoeuvre considered (s).
    pub horizon: f64,
    /// Largest integrator step (s), so a time-varying level is resolved.
    pub h_max: f64,
}

impl Default for ShootingOptions {
    fn default() -> Self {
        Self {
            rtol: 1e-12,
            t_tol: 1e-13,
            horizon: 1e4,
            h_max: f64::INFINITY,
        }
    }
}

/// Where an arc stops.
#[derive(Debug, Clone, Copy)]
enum Until {
    /// At this time.
    Time(f64),
    /// When the velocity reaches this value.
    Velocity(f64),
}

/// A friction level known in advance: any function of time and position.
pub trait Level {
    /// The level at time `t` (s, from the start) and position `x1` (m).
    fn level(&mut self, t: f64, x1: f64) -> f64;

    /// The first time after `t` at which the level may not be smooth in
    /// time (the integrator stops there); `inf` when it is smooth throughout.
    fn next_break(&self, _t: f64) -> f64 {
        f64::INFINITY
    }
}

impl<F: FnMut(f64, f64) -> f64> Level for F {
    fn level(&mut self, t: f64, x1: f64) -> f64 {
        self(t, x1)
    }
}

impl Level for crate::plant::process::FrictionProcess {
    fn level(&mut self, t: f64, x1: f64) -> f64 {
        crate::plant::process::FrictionProcess::level(self, t, x1)
    }

    fn next_break(&self, t: f64) -> f64 {
        self.next_grid_time(t)
    }
}

/// Arc integration in the mirrored target frame.
struct Arcs<'a> {
    mech: Mechanics,
    m: f64,
    p_f: f64,
    level: &'a mut dyn Level,
    opts: ShootingOptions,
}

impl Arcs<'_> {
    /// The level at time `t` and frame position `x1`.
    fn nu(&mut self, t: f64, x1: f64) -> f64 {
        self.level.level(t, self.p_f + self.m * x1)
    }

    /// Runs `u` from `(t, x)` until `until`; returns the end time and state.
    fn run(
        &mut self,
        mut t: f64,
        mut x: [f64; 2],
        u: f64,
        until: Until,
    ) -> Result<(f64, [f64; 2]), OracleError> {
        let end = t + self.opts.horizon;
        let mut phases = 0;
        // the step size carries over from one smooth segment to the next
        let mut h_start = -1.0;
        while phases < 16 {
            match until {
                Until::Time(te) if t >= te => return Ok((t, x)),
                Until::Velocity(v) if x[1] == v => return Ok((t, x)),
                _ => {}
            }
            let t1 = match until {
                Until::Time(te) => te,
                Until::Velocity(_) => end,
            };
            if t >= end {
                return Err(OracleError::Numerical("arc longer than the horizon".into()));
            }
            let dir = if x[1] != 0.0 {
                x[1].signum()
            } else {
                let nu = self.nu(t, x[0]);
                if u.abs() <= self.mech.hold(nu) {
                    t = self.breakaway(t, x, u, t1)?;
                    if t >= t1 {
                        return Ok((t1, x));
                    }
                }
                u.signum()
            };
            let (a, shape) = (self.mech.a_max, self.mech.shape);
            let target_v = match until {
                Until::Velocity(v) => v,
                Until::Time(_) => f64::NAN,
            };
            let opts = Options {
                h_max: self.opts.h_max,
                ..Options::new(self.opts.rtol, [1e-14, 1e-14])
            };
            // integrate up to the next point where the level is not smooth
            let seg = t1.min(self.level.next_break(t));
            let level = &mut *self.level;
            let (m, p_f) = (self.m, self.p_f);
            let out = integrate(
                |tt, y: &[f64; 2]| {
                    [
                        y[1],
                        a * (u - level.level(tt, p_f + m * y[0])
                            * dir
                            * shape.magnitude(y[1].abs())),
                    ]
                },
                |_, y: &[f64; 2]| [dir * y[1], y[1] - target_v],
                [Direction::Falling, Direction::Either],
                t,
                x,
                seg,
                h_start,
                &opts,
            )
            .map_err(|e| OracleError::Numerical(e.to_string()))?;
            t = out.t;
            x = out.y;
            h_start = out.h_next;
            match out.stop {
                Stop::End if seg >= t1 => return Ok((t, x)),
                Stop::End => {}
                Stop::Event(1) => return Ok((t, [x[0], target_v])),
                _ => {
                    x[1] = 0.0;
                    phases += 1;
                }
            }
        }
        Err(OracleError::Numerical(
            "too many stick-slip phases in one arc".into(),
        ))
    }

    /// The first time after `t` when `|u|` exceeds the holding threshold.
    fn breakaway(&mut self, t: f64, x: [f64; 2], u: f64, t1: f64) -> Result<f64, OracleError> {
        let h = if self.opts.h_max.is_finite() {
            self.opts.h_max
        } else {
            1e-3
        };
        let mut ta = t;
        while ta < t1.min(t + self.opts.horizon) {
            let tb = ta + h;
            let nu = self.nu(tb, x[0]);
            if u.abs() > self.mech.hold(nu) {
                let mech = self.mech;
                let level = &mut *self.level;
                let (m, p_f) = (self.m, self.p_f);
                let g = |tt: f64| u.abs() - mech.hold(level.level(tt, p_f + m * x[0]));
                return brent(g, ta, tb, 1e-15, 200)
                    .map_err(|e| OracleError::Numerical(e.to_string()));
            }
            ta = tb;
        }
        Err(OracleError::Unreachable(format!(
            "stiction holds the body at rest at t = {t} with |u| = {}",
            u.abs()
        )))
    }
}

/// The time-optimal manoeuvre for friction `level(t, position)` known in
/// advance (any function of time and/or position; `t` from 0 at the start),
/// from `start` to `target = (p_f, w_f)`, by shooting on the switch time.
pub fn shoot(
    mech: &Mechanics,
    level: &mut dyn Level,
    start: (f64, f64),
    target: (f64, f64),
    opts: ShootingOptions,
) -> Result<Optimal, OracleError> {
    let (m, x1, x2, w) = frame(start, target);
    if x1 == 0.0 && x2 == w {
        return Ok(Optimal {
            first: 0.0,
            t_switch: 0.0,
            t_arrival: 0.0,
        });
    }
    let mut arcs = Arcs {
        mech: *mech,
        m,
        p_f: target.0,
        level,
        opts,
    };
    let x0 = [x1, x2];
    match shoot_sigma(&mut arcs, x0, w, 1.0)? {
        Some(o) => Ok(Optimal { first: m, ..o }),
        None => match shoot_sigma(&mut arcs, x0, w, -1.0)? {
            Some(o) => Ok(Optimal { first: -m, ..o }),
            None => Err(OracleError::Numerical(
                "neither first control reaches the target".into(),
            )),
        },
    }
}

/// Shooting for a given first control `σ` (frame with `w >= 0`). `None`
/// when `σ` cannot be the first arc (the target is on the other side).
fn shoot_sigma(
    arcs: &mut Arcs<'_>,
    x0: [f64; 2],
    w: f64,
    sigma: f64,
) -> Result<Option<Optimal>, OracleError> {
    // The final arc −σ ends when the velocity reaches w: from above for
    // σ = +1 (braking to w), from below for σ = −1 (through the reversal).
    // Phase 0: under σ, reach a velocity from which −σ can end at w.
    let ready = |v: f64| if sigma > 0.0 { v >= w } else { v <= 0.0 };
    let (t_min, x_min) = if ready(x0[1]) {
        (0.0, x0)
    } else {
        let v = if sigma > 0.0 { w } else { 0.0 };
        arcs.run(0.0, x0, sigma, Until::Velocity(v))?
    };
    // End position after switching at t_s. The σ arc is resumed from a
    // checkpoint: the latest switch time known to be too early, which every
    // later trial exceeds (each lies inside the shrinking bracket).
    let mut ckpt = (t_min, x_min);
    let mut end = |arcs: &mut Arcs<'_>, ts: f64| -> Result<(f64, f64), OracleError> {
        let (tc, xc) = if ts >= ckpt.0 { ckpt } else { (t_min, x_min) };
        let (t, x) = arcs.run(tc, xc, sigma, Until::Time(ts))?;
        let (tf, xf) = arcs.run(t, x, -sigma, Until::Velocity(w))?;
        if sigma * xf[0] < 0.0 && ts > ckpt.0 {
            ckpt = (t, x);
        }
        Ok((xf[0], tf))
    };
    let (p0, tf0) = end(arcs, t_min)?;
    if sigma * p0 > 0.0 {
        return Ok(None);
    }
    if p0 == 0.0 {
        return Ok(Some(Optimal {
            first: sigma,
            t_switch: t_min,
            t_arrival: tf0,
        }));
    }
    // Bracket the switch (σ·P(t_s) rises with t_s), starting around the
    // Coulomb closed form for the level at t_min.
    let nu0 = arcs.nu(t_min, x_min[0]).clamp(-0.99, 0.99);
    let coulomb = Mechanics {
        shape: FrictionShape::Coulomb,
        ..arcs.mech
    };
    let guess = coulomb_constant(&coulomb, nu0, (x_min[0], x_min[1]), (0.0, w))
        .ok()
        .filter(|o| o.first == sigma && o.t_switch.is_finite())
        .map(|o| t_min + o.t_switch);
    // Secant steps from the guess, safeguarded by the bracket [lo, hi]
    // (bisection when a step leaves it): P(t_s) is smooth and close to
    // linear, so a handful of arcs suffice (Brent's method, with its closing
    // minimal steps, took about twice as many). Each trial integrates the
    // whole braking part.
    let first = guess.unwrap_or(t_min + 0.1);
    let (p, tf) = end(arcs, first)?;
    let mut cur = (first, sigma * p, tf);
    let mut lo = (t_min, sigma * p0);
    let mut hi = (cur.1 >= 0.0).then_some((cur.0, cur.1));
    if cur.1 < 0.0 {
        lo = (cur.0, cur.1);
    }
    // the previous iterate: a probe just above the guess, widened until the
    // root is bracketed
    let mut d = 0.02 * (first - t_min) + 1e-6;
    let mut prev = lo;
    while hi.is_none() {
        let t = lo.0 + d;
        if t - t_min > arcs.opts.horizon {
            return Err(OracleError::Numerical(
                "switch time beyond the horizon".into(),
            ));
        }
        let (p, tf) = end(arcs, t)?;
        prev = (cur.0, cur.1);
        cur = (t, sigma * p, tf);
        if cur.1 < 0.0 {
            lo = (cur.0, cur.1);
            d *= 4.0;
        } else {
            hi = Some((cur.0, cur.1));
        }
    }
    if prev.0 == cur.0 {
        prev = lo;
    }
    let t_tol = arcs.opts.t_tol;
    for _ in 0..200 {
        let h = hi.expect("bracketed above");
        if cur.1 == 0.0 || h.0 - lo.0 <= t_tol {
            break;
        }
        let secant = cur.0 - cur.1 * (cur.0 - prev.0) / (cur.1 - prev.1);
        let next = if secant.is_finite() && secant > lo.0 && secant < h.0 {
            secant
        } else {
            0.5 * (lo.0 + h.0)
        };
        if (next - cur.0).abs() <= t_tol {
            break;
        }
        let (p, tf) = end(arcs, next)?;
        prev = (cur.0, cur.1);
        cur = (next, sigma * p, tf);
        if cur.1 < 0.0 {
            lo = (cur.0, cur.1);
        } else {
            hi = Some((cur.0, cur.1));
        }
    }
    Ok(Some(Optimal {
        first: sigma,
        t_switch: cur.0,
        t_arrival: cur.2,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn coulomb(a_max: f64) -> Mechanics {
        Mechanics {
            a_max,
            shape: FrictionShape::Coulomb,
            stiction: 1.0,
        }
    }

    #[test]
    fn rest_to_rest_closed_form() {
        // docs/design.md section 2: w = sqrt(2 d a1 a2/(a1+a2)), T* = w/a1 + w/a2 = 2 sqrt(d/(a(1−ν²)))
        let (a, nu, d) = (2.0, 0.3, 1.5);
        let o = coulomb_constant(&coulomb(a), nu, (0.0, 0.0), (d, 0.0)).unwrap();
        let (a1, a2) = (a * (1.0 - nu), a * (1.0 + nu));
        let w = (2.0 * d * a1 * a2 / (a1 + a2)).sqrt();
        assert_eq!(o.first, 1.0);
        assert!((o.t_switch - w / a1).abs() < 1e-15);
        assert!((o.t_arrival - 2.0 * (d / (a * (1.0 - nu * nu))).sqrt()).abs() < 1e-14);
        // the mirror image
        let m = coulomb_constant(&coulomb(a), nu, (d, 0.0), (0.0, 0.0)).unwrap();
        assert_eq!(m.first, -1.0);
        assert!((m.t_arrival - o.t_arrival).abs() < 1e-15);
    }

    #[test]
    fn frictionless_double_integrator_is_the_textbook_answer() {
        // x0 = (-1, 0), a = 1: T* = 2 (Athans & Falb, section 7.2)
        let o = coulomb_constant(&coulomb(1.0), 0.0, (-1.0, 0.0), (0.0, 0.0)).unwrap();
        assert!((o.t_arrival - 2.0).abs() < 1e-15 && (o.t_switch - 1.0).abs() < 1e-15);
        // moving away from the target: x0 = (0, -1): T* = 1 + 2·sqrt(1/2)·... closed form
        // stop in 1 s at x = -0.5, then rest-to-rest over 0.5: 2 sqrt(0.5)
        let o = coulomb_constant(&coulomb(1.0), 0.0, (0.0, -1.0), (0.0, 0.0)).unwrap();
        assert!((o.t_arrival - (1.0 + 2.0 * 0.5f64.sqrt())).abs() < 1e-15);
    }

    #[test]
    fn driessen_coulomb_benchmark() {
        // Driessen (Sandia), "Minimum-time control of systems with Coulomb
        // friction", example 1, also a TOMLAB/PROPT example: q'' = u − sign(q'),
        // |u| <= 2, from (0, 1) to (−1, 0). In our units a_max = 2, ν = 0.5.
        // Exact: brake at 3 m/s² to rest at q = 1/6 in 1/3 s, then
        // rest-to-rest over 7/6 m: 2·sqrt((7/6)/(2·0.75)) = (2/3)·sqrt(7).
        let exact = 1.0 / 3.0 + 2.0 * 7f64.sqrt() / 3.0;
        let o = coulomb_constant(&coulomb(2.0), 0.5, (0.0, 1.0), (-1.0, 0.0)).unwrap();
        assert!((o.t_arrival - exact).abs() < 1e-14);
        assert_eq!(o.first, -1.0);
        let s = shoot(
            &coulomb(2.0),
            &mut |_, _| 0.5,
            (0.0, 1.0),
            (-1.0, 0.0),
            ShootingOptions::default(),
        )
        .unwrap();
        assert!((s.t_arrival - exact).abs() < 1e-9);
        // The published collocation optimum (60 points, smoothed sign) is
        // t_F = 2.0702: about 1.3 % too short, as direct collocation with a
        // sampled sign tends to be. The exact answer is 2.0972.
        let published = 2.070_229_757_725_04;
        assert!(published < exact && (exact - published) / exact < 0.02);
    }

    #[test]
    fn single_arc_from_the_curve() {
        let (a, nu) = (1.0, 0.2);
        let x2 = -0.9;
        let x1 = x2 * x2 / (2.0 * a * (1.0 + nu));
        let o = coulomb_constant(&coulomb(a), nu, (x1, x2), (0.0, 0.0)).unwrap();
        assert_eq!(o.first, 1.0);
        assert!((o.t_arrival - 0.9 / 1.2).abs() < 1e-15);
        assert_eq!(o.t_switch, o.t_arrival);
    }

    #[test]
    fn stiction_can_make_the_target_unreachable() {
        let mech = Mechanics {
            stiction: 3.0,
            ..coulomb(1.0)
        };
        assert!(matches!(
            coulomb_constant(&mech, 0.4, (0.0, 0.0), (1.0, 0.0)),
            Err(OracleError::Unreachable(_))
        ));
        assert!(matches!(
            shoot(
                &mech,
                &mut |_, _| 0.4,
                (0.0, 0.0),
                (1.0, 0.0),
                ShootingOptions::default()
            ),
            Err(OracleError::Unreachable(_))
        ));
    }

    #[test]
    fn moving_target_closed_form() {
        // from rest at -2 to (0, 0.5) without friction: drive to vp, brake to w:
        // vp² = (2 + w²/2)/1 ; t = vp + (vp − w)
        let o = coulomb_constant(&coulomb(1.0), 0.0, (-2.0, 0.0), (0.0, 0.5)).unwrap();
        let vp = (2.0f64 + 0.125).sqrt();
        assert!((o.t_arrival - (vp + vp - 0.5)).abs() < 1e-14);
        // negative target velocity is the mirror image
        let m = coulomb_constant(&coulomb(1.0), 0.0, (2.0, 0.0), (0.0, -0.5)).unwrap();
        assert!((m.t_arrival - o.t_arrival).abs() < 1e-15 && m.first == -1.0);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        /// Closed forms agree with shooting to 1e-9, rest and moving targets.
        #[test]
        fn shooting_agrees_with_closed_forms(
            x1 in -3.0f64..3.0, x2 in -2.0f64..2.0, pf in -1.0f64..1.0, wf in -1.0f64..1.0,
            nu in -0.3f64..0.6, a in 0.5f64..5.0, rest in proptest::bool::ANY,
        ) {
            let wf = if rest { 0.0 } else { wf };
            let mech = Mechanics { stiction: 1.0, ..coulomb(a) };
            let c = coulomb_constant(&mech, nu, (x1, x2), (pf, wf));
            let s = shoot(&mech, &mut |_, _| nu, (x1, x2), (pf, wf), ShootingOptions::default());
            match (c, s) {
                (Ok(c), Ok(s)) => {
                    prop_assert_eq!(c.first, s.first);
                    prop_assert!((c.t_arrival - s.t_arrival).abs() <= 1e-9 * (1.0 + c.t_arrival), "{:?} {:?}", c, s);
                    prop_assert!((c.t_switch - s.t_switch).abs() <= 1e-9 * (1.0 + c.t_arrival), "{:?} {:?}", c, s);
                }
                (Err(OracleError::Unreachable(_)), Err(OracleError::Unreachable(_))) => {}
                (c, s) => prop_assert!(false, "closed form {:?} vs shooting {:?}", c, s),
            }
        }
    }

    #[test]
    fn shooting_with_stribeck_and_a_time_varying_level() {
        // A smooth level and a Stribeck shape: check the manoeuvre by
        // replaying it with an independent fixed-step RK4 at 1e-5 s.
        let mech = Mechanics {
            a_max: 1.0,
            shape: FrictionShape::stribeck(0.5, 0.1, 2.0).unwrap(),
            stiction: 1.0,
        };
        let level = |t: f64| 0.3 + 0.1 * (3.0 * t).sin();
        let o = shoot(
            &mech,
            &mut |t, _| level(t),
            (0.0, 0.0),
            (1.0, 0.0),
            ShootingOptions::default(),
        )
        .unwrap();
        let (mut x1, mut x2, mut t) = (0.0f64, 0.0f64, 0.0f64);
        let h = 1e-5_f64;
        let acc = |t: f64, v: f64, u: f64| {
            let dir = if v != 0.0 { v.signum() } else { u.signum() };
            mech.a_max * (u - level(t) * dir * mech.shape.magnitude(v.abs()))
        };
        while t < o.t_arrival - 1e-12 {
            let dt = h.min(o.t_arrival - t);
            let u = if t < o.t_switch && t + dt > o.t_switch {
                f64::NAN
            } else {
                o.control_at(t + 0.5 * dt)
            };
            let (dt, u) = if u.is_nan() {
                (o.t_switch - t, o.first)
            } else {
                (dt, u)
            };
            let k1 = acc(t, x2, u);
            let k2 = acc(t + dt / 2.0, x2 + dt / 2.0 * k1, u);
            let k3 = acc(t + dt / 2.0, x2 + dt / 2.0 * k2, u);
            let k4 = acc(t + dt, x2 + dt * k3, u);
            x1 += dt / 6.0
                * (x2 + 2.0 * (x2 + dt / 2.0 * k1) + 2.0 * (x2 + dt / 2.0 * k2) + x2 + dt * k3);
            x2 += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            t += dt;
        }
        assert!(
            (x1 - 1.0).abs() < 1e-8 && x2.abs() < 1e-8,
            "end ({x1}, {x2}) at {t}"
        );
    }
}
