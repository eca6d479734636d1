//! The physical bound of a move behind a drive chain (docs/design.md
//! section 10, "The physical bound"): the minimum time
//! `T_bound = d + T_lag(ν)` of a rest-to-rest move of the delayed, lagged
//! plant
//!
//! ```text
//! T_a·F' = u(t − d) − F,    x'' = a_max·(F − ν·f(x')),    |u| <= 1,
//! ```
//!
//! at a level `ν` known in advance. No controller can beat it: the
//! command reaches the body `d` late, and the force follows it through the
//! lag. From rest with no force, the minimum-time control is three arcs,
//! `+1, −1, +1` (forward frame): the force rises through the holding level
//! `H = max(s, f(0+))·ν` (the body breaks away), the body accelerates until
//! the first switch, brakes at full force, and the last arc lets the force
//! rise again from its braking value so that it reaches `−H` exactly when
//! the body stops on the target, where the body is then held. The last two
//! arcs are [`Lagged::held_stop`] from the state at the first switch, whose
//! distance rises with the switch time: one root.
//!
//! * Coulomb friction: the arcs in closed form ([`Lagged`]), Brent's method
//!   on the first switch time, Newton's on the braking time.
//! * The other shapes: the same arcs integrated (Dormand–Prince, the
//!   force in closed form along each arc), roots by Brent's method.
//!
//! With `T_a → 0` it tends to the lag-free `T*` (Theorem 8).

use super::{Mechanics, OracleError};
use crate::control::lagged::{HeldStop, Lagged, Motion};
use crate::numerics::ode::{Direction, Options, Stop, integrate};
use crate::numerics::root::{bracket_right, brent_with};

/// The minimum-time rest-to-rest move behind a drive chain. Times are
/// from the instant the first command is issued.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainBound {
    /// The first command `±1` (the direction of the move; `0` for none).
    pub first: f64,
    /// When the first switch (`+1 → −1`, forward frame) is issued (s).
    pub t_switch: f64,
    /// When the release (`−1 → +1`) is issued (s).
    pub t_release: f64,
    /// When the body breaks away (s), `d` plus the time the force takes
    /// to reach the holding level.
    pub t_breakaway: f64,
    /// The arrival at rest on the target with the force at the holding
    /// level: `T_bound` (s).
    pub t_bound: f64,
}

/// The bound for a move over `distance` (m, either sign) from rest with
/// no force, at level `nu`, behind a dead time `dead_time` and a lag `lag`
/// (s, both `>= 0`).
pub fn chain_bound(
    mech: &Mechanics,
    nu: f64,
    lag: f64,
    dead_time: f64,
    distance: f64,
) -> Result<ChainBound, OracleError> {
    for (name, x) in [("lag", lag), ("dead_time", dead_time)] {
        if !(x >= 0.0 && x.is_finite()) {
            return Err(OracleError::Numerical(format!("{name} = {x}: not >= 0")));
        }
    }
    if distance == 0.0 {
        return Ok(ChainBound {
            first: 0.0,
            t_switch: 0.0,
            t_release: 0.0,
            t_breakaway: 0.0,
            t_bound: 0.0,
        });
    }
    let hold = mech.hold(nu);
    if hold >= 1.0 {
        return Err(OracleError::Unreachable(format!(
            "stiction holds the body at rest at the start (max(s, f(0+))·nu = {hold} >= 1)"
        )));
    }
    let breakaway = if lag == 0.0 {
        0.0
    } else {
        -lag * (-hold).ln_1p()
    };
    let arcs: &dyn Fn(f64) -> Result<(f64, HeldStop), OracleError> = if mech.shape.is_coulomb() {
        &|tau1| Ok(coulomb_arcs(mech, nu, lag, hold, tau1))
    } else {
        &|tau1| Integrated { mech, nu, lag }.arcs(hold, tau1)
    };
    let d = distance.abs();
    let (reach0, _) = arcs(0.0)?;
    if reach0 > d {
        return Err(OracleError::Unreachable(format!(
            "a move of {d} m is shorter than the least move from breakaway ({reach0} m)"
        )));
    }
    // the distance rises with the first switch time: bracket and solve
    let mut reach = |tau1: f64| arcs(tau1).map_or(f64::NAN, |(x, _)| x - d);
    let v_guess = (mech.a_max * d).sqrt();
    let guess = (v_guess / mech.a_max).max(lag).max(1e-9);
    let (lo, hi, flo, fhi) = bracket_right(&mut reach, 0.0, guess, 200)
        .ok_or_else(|| OracleError::Numerical("first switch not bracketed".into()))?;
    let tol = 1e-15 * (hi + lag);
    let tau1 = brent_with(&mut reach, lo, hi, flo, fhi, tol, 300)
        .map_err(|e| OracleError::Numerical(format!("first switch: {e}")))?;
    let (_, stop) = arcs(tau1)?;
    let t_switch = breakaway + tau1;
    Ok(ChainBound {
        first: distance.signum(),
        t_switch,
        t_release: t_switch + stop.brake,
        t_breakaway: dead_time + breakaway,
        t_bound: dead_time + t_switch + stop.duration(),
    })
}

/// Coulomb: the distance of the three arcs with the first switch `tau1`
/// after the breakaway, and the held stop.
fn coulomb_arcs(mech: &Mechanics, nu: f64, lag: f64, hold: f64, tau1: f64) -> (f64, HeldStop) {
    let l = Lagged {
        a_max: mech.a_max,
        nu,
        lag,
    };
    let start = Motion {
        x: 0.0,
        v: 0.0,
        force: hold,
    };
    let (v1, x1, f1) = l.arc(&start, 1.0, 1.0, tau1);
    let stop = l.held_stop(v1.max(f64::MIN_POSITIVE), f1, hold);
    (x1 + stop.distance, stop)
}

/// The arcs of any shape, integrated.
struct Integrated<'a> {
    mech: &'a Mechanics,
    nu: f64,
    lag: f64,
}

/// Where an integrated forward slide ended.
struct Slid {
    x: f64,
    v: f64,
    force: f64,
    /// The time it stopped at, if it did.
    stopped: Option<f64>,
}

impl Integrated<'_> {
    /// The force after `t` from `f0` under `u`.
    fn force(&self, f0: f64, u: f64, t: f64) -> f64 {
        if self.lag == 0.0 {
            u
        } else {
            u + (f0 - u) * (-t / self.lag).exp()
        }
    }

    /// A forward slide under `u` for `t`, stopping where the velocity
    /// reaches zero.
    fn slide(&self, x: f64, v: f64, f0: f64, u: f64, t: f64) -> Result<Slid, OracleError> {
        if t <= 0.0 {
            return Ok(Slid {
                x,
                v,
                force: f0,
                stopped: None,
            });
        }
        let (a, shape, nu) = (self.mech.a_max, self.mech.shape, self.nu);
        let opts = Options::new(1e-12, [1e-15, 1e-15]);
        let out = integrate(
            |s, y: &[f64; 2]| {
                [
                    y[1],
                    a * (self.force(f0, u, s) - nu * shape.magnitude(y[1].max(0.0))),
                ]
            },
            |_, y: &[f64; 2]| [y[1]],
            [Direction::Falling],
            0.0,
            [x, v],
            t,
            -1.0,
            &opts,
        )
        .map_err(|e| OracleError::Numerical(e.to_string()))?;
        let stopped = matches!(out.stop, Stop::Event(_)).then_some(out.t);
        Ok(Slid {
            x: out.y[0],
            v: if stopped.is_some() { 0.0 } else { out.y[1] },
            force: self.force(f0, u, out.t),
            stopped,
        })
    }

    /// Brake for `tau` from `(v, f0)`, then release until the force is at
    /// `−hold`: `(how far past a stop at the force −hold it ends, as a
    /// signed velocity or minus the time left, and the slide's end)`.
    fn brake_release(
        &self,
        v: f64,
        f0: f64,
        hold: f64,
        tau: f64,
    ) -> Result<(f64, Slid, f64), OracleError> {
        let braked = self.slide(0.0, v, f0, -1.0, tau)?;
        if let Some(t) = braked.stopped {
            return Ok((-(tau - t) - 1.0, braked, 0.0));
        }
        let sigma = if self.lag == 0.0 {
            0.0
        } else {
            (self.lag * ((1.0 - braked.force) / (1.0 + hold)).ln()).max(0.0)
        };
        let released = self.slide(braked.x, braked.v, braked.force, 1.0, sigma)?;
        let g = match released.stopped {
            Some(t) => -(sigma - t),
            None => released.v,
        };
        Ok((g, released, sigma))
    }

    /// The held stop from a forward motion.
    fn held_stop(&self, v: f64, f0: f64, hold: f64) -> Result<HeldStop, OracleError> {
        let tau_min = if f0 <= -hold || self.lag == 0.0 {
            0.0
        } else {
            self.lag * ((f0 + 1.0) / (1.0 - hold)).ln()
        };
        let braked = self.slide(0.0, v, f0, -1.0, tau_min.max(0.0))?;
        if let Some(t) = braked.stopped {
            return Ok(HeldStop {
                brake: t,
                release: 0.0,
                distance: braked.x,
                force: braked.force,
            });
        }
        if self.lag == 0.0 {
            // the force is the command: brake until the stop
            let horizon = 2.0 * v / (self.mech.a_max * self.nu.max(1e-3)) + 1.0;
            let s = self.slide(0.0, v, -1.0, -1.0, horizon)?;
            let t = s.stopped.ok_or_else(|| {
                OracleError::Numerical("no stop within the braking horizon".into())
            })?;
            return Ok(HeldStop {
                brake: t,
                release: 0.0,
                distance: s.x,
                force: -1.0,
            });
        }
        let mut g = |tau: f64| {
            self.brake_release(v, f0, hold, tau)
                .map_or(f64::NAN, |(g, _, _)| g)
        };
        let first = (tau_min + v / self.mech.a_max).max(tau_min + self.lag);
        let (lo, hi, glo, ghi) = bracket_right(&mut g, tau_min, first, 200)
            .ok_or_else(|| OracleError::Numerical("braking time not bracketed".into()))?;
        let tau = brent_with(&mut g, lo, hi, glo, ghi, 1e-15, 300)
            .map_err(|e| OracleError::Numerical(format!("braking time: {e}")))?;
        let (_, end, sigma) = self.brake_release(v, f0, hold, tau)?;
        Ok(HeldStop {
            brake: tau,
            release: sigma,
            distance: end.x,
            force: end.force,
        })
    }

    /// The distance of the three arcs with the first switch `tau1` after
    /// the breakaway, and the held stop.
    fn arcs(&self, hold: f64, tau1: f64) -> Result<(f64, HeldStop), OracleError> {
        let run = self.slide(0.0, f64::MIN_POSITIVE, hold, 1.0, tau1)?;
        let stop = self.held_stop(run.v.max(f64::MIN_POSITIVE), run.force, hold)?;
        Ok((run.x + stop.distance, stop))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::oracle::coulomb_constant;
    use crate::friction::FrictionShape;

    fn mech(a_max: f64, shape: FrictionShape) -> Mechanics {
        Mechanics {
            a_max,
            shape,
            stiction: 1.0,
        }
    }

    /// The three arcs simulated with a fine explicit scheme from rest:
    /// `(position, velocity, force)` at `t_bound`.
    fn simulate(m: &Mechanics, nu: f64, lag: f64, d: f64, b: &ChainBound) -> (f64, f64, f64) {
        let n = 2_000_000;
        let k = b.t_bound / n as f64;
        let (mut x, mut v, mut f) = (0.0f64, 0.0f64, 0.0f64);
        for i in 0..n {
            let t = (i as f64 + 0.5) * k - d;
            let u = if t < 0.0 {
                0.0
            } else if t < b.t_switch {
                1.0
            } else if t < b.t_release {
                -1.0
            } else {
                1.0
            } * b.first;
            let f_next = if lag == 0.0 {
                u
            } else {
                u + (f - u) * (-k / lag).exp()
            };
            let fm = 0.5 * (f + f_next);
            let acc = if v == 0.0 && fm.abs() <= m.hold(nu) {
                0.0
            } else {
                let dir = if v != 0.0 { v.signum() } else { fm.signum() };
                m.a_max * (fm - nu * dir * m.shape.magnitude(v.abs()))
            };
            let v_next = v + k * acc;
            let v_next = if v != 0.0 && v_next * v <= 0.0 {
                0.0
            } else {
                v_next
            };
            x += 0.5 * (v + v_next) * k;
            v = v_next;
            f = f_next;
        }
        (x, v, f)
    }

    #[test]
    fn the_bound_ends_at_rest_on_the_target_with_the_holding_force() {
        for (a_max, nu, lag, dead, dist) in [
            (1.0, 0.3, 0.05, 0.0, 1.0),
            (1.0, 0.2, 0.02, 0.01, -0.2),
            (3157.9, 0.4, 0.005, 0.004, 15.7),
            (3157.9, 0.2, 0.05, 0.01, -3.9),
        ] {
            let m = mech(a_max, FrictionShape::Coulomb);
            let b = chain_bound(&m, nu, lag, dead, dist).unwrap();
            let (x, v, f) = simulate(&m, nu, lag, dead, &b);
            let scale = dist.abs();
            assert!((x - dist).abs() < 1e-5 * scale, "{b:?}: x = {x}");
            let v_scale = (a_max * scale).sqrt();
            assert!(v.abs() < 1e-4 * v_scale, "{b:?}: v = {v}");
            assert!((f + b.first * nu).abs() < 1e-3, "{b:?}: F = {f}");
        }
    }

    #[test]
    fn the_bound_tends_to_t_star_without_a_lag() {
        let m = mech(1.0, FrictionShape::Coulomb);
        let t_star = coulomb_constant(&m, 0.3, (0.0, 0.0), (1.0, 0.0))
            .unwrap()
            .t_arrival;
        let none = chain_bound(&m, 0.3, 0.0, 0.0, 1.0).unwrap();
        assert!((none.t_bound - t_star).abs() < 1e-12 * t_star);
        let mut last = f64::INFINITY;
        for lag in [0.1, 0.01, 1e-3, 1e-4] {
            let b = chain_bound(&m, 0.3, lag, 0.0, 1.0).unwrap();
            let gap = b.t_bound - t_star;
            // the lag costs time, less for a shorter lag
            assert!(gap > 0.0 && gap < last && gap < 3.0 * lag, "{lag}: {gap}");
            last = gap;
        }
        // a dead time adds itself
        let delayed = chain_bound(&m, 0.3, 0.02, 0.007, 1.0).unwrap();
        let b = chain_bound(&m, 0.3, 0.02, 0.0, 1.0).unwrap();
        assert!((delayed.t_bound - b.t_bound - 0.007).abs() < 1e-12);
    }

    #[test]
    fn the_integrated_arcs_agree_with_the_closed_forms() {
        let m = mech(2.0, FrictionShape::Coulomb);
        for (nu, lag, dist) in [(0.3, 0.05, 1.0), (0.25, 0.01, 0.3)] {
            let closed = chain_bound(&m, nu, lag, 0.0, dist).unwrap();
            let hold = m.hold(nu);
            let integrated = Integrated { mech: &m, nu, lag };
            let (reach, _) = integrated
                .arcs(hold, closed.t_switch - (-lag * (-hold).ln_1p()))
                .unwrap();
            assert!((reach - dist).abs() < 1e-8, "{reach} vs {dist}");
        }
    }

    #[test]
    fn the_bound_of_a_stribeck_axis_ends_at_rest_on_the_target() {
        let m = mech(1.0, FrictionShape::stribeck(0.5, 0.1, 2.0).unwrap());
        for (nu, lag, dist) in [(0.3, 0.05, 1.0), (0.4, 0.02, -0.2)] {
            let b = chain_bound(&m, nu, lag, 0.0, dist).unwrap();
            let (x, v, _) = simulate(&m, nu, lag, 0.0, &b);
            assert!((x - dist).abs() < 2e-5 * dist.abs(), "{b:?}: x = {x}");
            assert!(v.abs() < 1e-3, "{b:?}: v = {v}");
        }
    }

    #[test]
    fn no_other_switch_times_reach_the_target_sooner() {
        // a grid of three-arc schedules around the bound's: whatever ends
        // at rest within the position tolerance ends later
        let m = mech(1.0, FrictionShape::Coulomb);
        let (nu, lag, dist) = (0.3, 0.05, 0.5);
        let b = chain_bound(&m, nu, lag, 0.0, dist).unwrap();
        let l = Lagged {
            a_max: 1.0,
            nu,
            lag,
        };
        let hold = m.hold(nu);
        for i in -20..=20 {
            let tau1 = (b.t_switch - (-lag * (-hold).ln_1p())) * (1.0 + 0.01 * i as f64);
            let start = Motion {
                x: 0.0,
                v: 0.0,
                force: hold,
            };
            let (v1, x1, f1) = l.arc(&start, 1.0, 1.0, tau1);
            let stop = l.held_stop(v1, f1, hold);
            let reach = x1 + stop.distance;
            if (reach - dist).abs() < 1e-3 {
                let t = -lag * (-hold).ln_1p() + tau1 + stop.duration();
                assert!(t >= b.t_bound - 1e-3 * b.t_bound, "{t} vs {}", b.t_bound);
            }
        }
    }
}
