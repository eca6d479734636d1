//! The controller's own model of the plant, used to predict one sampling
//! step ahead (docs/design.md section 7).
//!
//! `x2' = a_max·(u − ν(x2)·f(x2))` in the target frame, with the level of
//! the curve part the velocity is on ([`super::law::Law::model_level`]), so
//! that each switching curve is exactly a trajectory of the model. The
//! controller knows no stiction: at rest the model moves as soon as
//! `|u| > ν·f(0+)`. Coulomb friction is advanced in closed form (piecewise
//! constant acceleration, events at `x2 = 0` and `x2 = w`); other shapes by
//! classical Runge–Kutta on substeps short against the shape's velocity
//! scale, with the zero crossing located by bisection.

use serde::{Deserialize, Serialize};

use super::geometry::Part;
use crate::friction::FrictionShape;

/// A model state `(x1, x2)` in the target frame.
pub type State = (f64, f64);

/// The controller's prediction model for one target velocity `w >= 0`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Model {
    /// `a_max` (m/s²): of a rest target, and of a moving target's part
    /// `x2 < 0`.
    pub a_max: f64,
    /// `a_max` (m/s²) of a moving target's parts `0 <= x2 <= w` and
    /// `x2 > w`: `a_max` itself but for a mass known to a range
    /// (docs/design.md section 11), where they take the heaviest mass.
    pub a_moving: f64,
    /// The assumed friction shape.
    pub shape: FrictionShape,
    /// Levels on `x2 < 0`, `0 <= x2 <= w`, `x2 > w`.
    pub levels: [f64; 3],
    /// The target velocity `w >= 0` (where the level may change).
    pub w: f64,
}

/// `f(0+)` of `shape`, out of line: inlined, the compiler would evaluate
/// the Stribeck `exp` in it speculatively on every prediction, although only
/// a start from rest needs it.
#[inline(never)]
fn limit_at_zero(shape: &FrictionShape) -> f64 {
    shape.limit_at_zero()
}

/// `(y.ceil() as usize).clamp(1, 64)` without the call to libm's `ceil`
/// (the baseline x86-64 has no rounding instruction) nor the saturating
/// cast: below 64, `y` truncates exactly to an integer that its ceiling
/// exceeds by at most one.
#[inline]
fn substeps(y: f64) -> usize {
    // NaN too, which `ceil` and the cast take to 0
    if y.is_nan() || y <= 1.0 {
        return 1;
    }
    if y >= 64.0 {
        return 64;
    }
    let k = y as u32;
    (k + u32::from(f64::from(k) < y)) as usize
}

impl Model {
    /// The level on part `p`.
    #[inline]
    fn level(&self, p: Part) -> f64 {
        match p {
            Part::Reverse => self.levels[0],
            Part::Below => self.levels[1],
            Part::Above => self.levels[2],
        }
    }

    /// `a_max` on part `p`.
    #[inline]
    fn a(&self, p: Part) -> f64 {
        if p == Part::Reverse || self.w == 0.0 {
            self.a_max
        } else {
            self.a_moving
        }
    }

    /// The largest `a_max` of the parts.
    #[inline]
    pub fn a_largest(&self) -> f64 {
        self.a_max.max(self.a_moving)
    }

    /// The smallest `a_max` of the parts.
    #[inline]
    pub fn a_smallest(&self) -> f64 {
        self.a_max.min(self.a_moving)
    }

    /// Coulomb friction's acceleration while moving with velocity `x2 != 0`
    /// (part from `x2`): `f(x2) = sign(x2)`. Written out rather than through
    /// [`FrictionShape::f`], whose other shapes' `exp` and `powf` the
    /// compiler would evaluate here too, speculatively.
    #[inline]
    fn accel_coulomb(&self, x2: f64, u: f64) -> f64 {
        let part = Part::of(x2, self.w);
        self.a(part) * (u - self.level(part) * x2.signum())
    }

    /// Acceleration at rest: `None` while stuck, else the direction and the
    /// acceleration just after breakaway; `g0 = f(0+)` of the shape.
    #[inline]
    fn breakaway(&self, u: f64, g0: f64) -> Option<(f64, f64)> {
        let dir = if u > 0.0 {
            1.0
        } else if u < 0.0 {
            -1.0
        } else {
            return None;
        };
        let part = if dir > 0.0 {
            Part::of(f64::MIN_POSITIVE, self.w)
        } else {
            Part::Reverse
        };
        let nu = self.level(part);
        if u.abs() <= (nu * g0).max(0.0) {
            None
        } else {
            Some((dir, self.a(part) * (u - dir * nu * g0)))
        }
    }

    /// The state after `dt` seconds with `u` held.
    pub fn advance(&self, x: State, u: f64, dt: f64) -> State {
        if self.shape.is_coulomb() {
            self.advance_coulomb(x, u, dt)
        } else {
            self.advance_rk4(x, u, dt)
        }
    }

    /// The state after `dt` with `u` held, to second order, for the midpoint
    /// rule of a step average: `x2 + a·dt`, `x1 + (x2 + a·dt/2)·dt` with the
    /// acceleration `a` at `x`. The rule `∫u ≈ h·u(mid)` errs by
    /// `h³·ü/24`; the midpoint's velocity error `ȧ·dt²/2` (`dt = h/2`)
    /// shifts `u(mid)` by the same order, `h³·u_x2·ȧ/8` over the step, so
    /// the step average keeps its order at one friction evaluation instead
    /// of Runge–Kutta's four or more. Coulomb friction (piecewise constant
    /// acceleration) is advanced exactly; where the step starts at rest,
    /// would stop the body or leave the part of the curve (the level
    /// changes there) it is [`advance`](Self::advance).
    #[inline]
    pub fn midpoint(&self, x: State, u: f64, dt: f64) -> State {
        let (x1, x2) = x;
        if !self.shape.is_coulomb() && x2 != 0.0 {
            let part = Part::of(x2, self.w);
            let a = self.a(part) * (u - self.level(part) * self.shape.f(x2));
            let v = x2 + a * dt;
            if v * x2 > 0.0 && Part::of(v, self.w) == part && v != self.w {
                return (x1 + (x2 + 0.5 * a * dt) * dt, v);
            }
        }
        self.advance(x, u, dt)
    }

    fn advance_coulomb(&self, (mut x1, mut x2): State, u: f64, dt: f64) -> State {
        let mut left = dt;
        for _ in 0..6 {
            if left <= 0.0 {
                break;
            }
            let acc = if x2 == 0.0 {
                match self.breakaway(u, 1.0) {
                    None => return (x1, 0.0),
                    Some((_, acc)) => acc,
                }
            } else if x2 == self.w && self.w > 0.0 {
                // At the level change: go up with the upper level if it
                // accelerates, else down with the lower one.
                let up = self.a(Part::Above) * (u - self.level(Part::Above));
                if up > 0.0 {
                    up
                } else {
                    self.a(Part::Below) * (u - self.level(Part::Below))
                }
            } else {
                self.accel_coulomb(x2, u)
            };
            // next event: x2 reaches 0, or crosses w
            let mut t = left;
            let mut snap = None;
            if acc != 0.0 {
                let events = [Some(0.0), (self.w > 0.0).then_some(self.w)];
                for v in events.into_iter().flatten() {
                    let te = (v - x2) / acc;
                    if te > 0.0 && te < t {
                        t = te;
                        snap = Some(v);
                    }
                }
            }
            x1 += x2 * t + 0.5 * acc * t * t;
            x2 = match snap {
                Some(v) => v,
                None => x2 + acc * t,
            };
            left -= t;
        }
        (x1, x2)
    }

    /// Velocity scale of the shape: substeps change `x2` by a fraction of it.
    fn velocity_scale(&self) -> f64 {
        match self.shape {
            FrictionShape::Stribeck {
                stribeck_velocity, ..
            } => stribeck_velocity,
            FrictionShape::CoulombViscous {
                coulomb_ratio,
                viscous_k,
            } if viscous_k > 0.0 => ((1.0 - coulomb_ratio) / viscous_k).max(1e-9),
            _ => f64::INFINITY,
        }
    }

    /// One RK4 step with the friction direction frozen to `dir` (the sign of
    /// the velocity at the start), so the right-hand side is smooth and a
    /// stop shows as a sign change of `x2`.
    fn rk4(&self, (x1, x2): State, u: f64, h: f64, dir: f64) -> State {
        let part = Part::of(x2, self.w);
        let (a, nu) = (self.a(part), self.level(part));
        let f = |v: f64| a * (u - nu * dir * self.shape.magnitude(v.abs()));
        let k1 = f(x2);
        let k2 = f(x2 + 0.5 * h * k1);
        let k3 = f(x2 + 0.5 * h * k2);
        let k4 = f(x2 + h * k3);
        let v1 = x2 + 0.5 * h * k1;
        let v2 = x2 + 0.5 * h * k2;
        let v3 = x2 + h * k3;
        (
            x1 + h / 6.0 * (x2 + 2.0 * v1 + 2.0 * v2 + v3),
            x2 + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4),
        )
    }

    fn advance_rk4(&self, (mut x1, mut x2): State, u: f64, dt: f64) -> State {
        let mut left = dt;
        let scale = self.velocity_scale();
        for _ in 0..4 {
            if left <= 0.0 {
                break;
            }
            if x2 == 0.0 {
                match self.breakaway(u, limit_at_zero(&self.shape)) {
                    None => return (x1, 0.0),
                    Some((dir, _)) => {
                        // leave rest on the side of u
                        x2 = dir * f64::MIN_POSITIVE;
                    }
                }
            }
            let amax = self.a_largest() * 2.0;
            let n = substeps(amax * left / (0.25 * scale));
            let h = left / n as f64;
            let mut crossed = false;
            for _ in 0..n {
                let dir = x2.signum();
                let next = self.rk4((x1, x2), u, h, dir);
                if next.1.signum() != dir {
                    // locate the stop inside this substep
                    let (mut lo, mut hi) = (0.0, h);
                    for _ in 0..60 {
                        let m = 0.5 * (lo + hi);
                        let s = self.rk4((x1, x2), u, m, dir);
                        if s.1.signum() == dir { lo = m } else { hi = m }
                    }
                    let s = self.rk4((x1, x2), u, hi, dir);
                    x1 = s.0;
                    x2 = 0.0;
                    left -= hi;
                    crossed = true;
                    break;
                }
                x1 = next.0;
                x2 = next.1;
                left -= h;
            }
            if !crossed {
                break;
            }
        }
        (x1, x2)
    }

    /// The control that brings the velocity from `x2` to `v` in `dt`
    /// without passing through rest (`v` on the same side as `x2`, or 0):
    /// `(v − x2)/(a·dt) + ν·f̄`, `f̄` the mean friction along a linear
    /// velocity ramp (Simpson; exact for Coulomb). May lie outside `[−1, 1]`.
    pub fn velocity_control(&self, x2: f64, v: f64, dt: f64) -> f64 {
        let dir = if x2 != 0.0 { x2.signum() } else { v.signum() };
        let part = Part::of(
            if x2 != 0.0 {
                x2
            } else {
                dir * f64::MIN_POSITIVE
            },
            self.w,
        );
        self.velocity_control_at(self.level(part), self.a(part), x2, v, dt)
    }

    /// [`velocity_control`](Self::velocity_control) at the level `nu` and
    /// `a_max` `a` whatever the part (a bound of the posterior).
    pub fn velocity_control_at(&self, nu: f64, a: f64, x2: f64, v: f64, dt: f64) -> f64 {
        let dir = if x2 != 0.0 { x2.signum() } else { v.signum() };
        if dir == 0.0 {
            return 0.0;
        }
        let f = |z: f64| {
            if z == 0.0 {
                dir * self.shape.limit_at_zero()
            } else {
                self.shape.f(z)
            }
        };
        let mean_f = (f(x2) + 4.0 * f(0.5 * (x2 + v)) + f(v)) / 6.0;
        (v - x2) / (a * dt) + nu * mean_f
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// The midpoint prediction agrees with the integrated model to
        /// second order: within `|ȧ|·dt²/2` in velocity (a bound of `ȧ`
        /// from the shape's slope) and `dt` times that in position, and
        /// exactly for Coulomb friction.
        #[test]
        fn midpoint_is_second_order(
            x1 in -1.0f64..1.0, x2 in -1.0f64..1.0, u in -1.0f64..1.0,
            nu in -0.5f64..0.8, w in prop_oneof![Just(0.0), 0.0f64..0.5],
            dt in prop_oneof![Just(5e-4), Just(5e-3), 1e-5f64..0.02], s in 0usize..3,
        ) {
            let shape = [
                FrictionShape::Coulomb,
                FrictionShape::stribeck(0.5, 0.05, 2.0).unwrap(),
                FrictionShape::coulomb_viscous(0.3, 2.0).unwrap(),
            ][s];
            let m = Model { a_max: 2.0, a_moving: 2.0, shape, levels: [nu, 0.5 * nu, nu.abs()], w };
            let mid = m.midpoint((x1, x2), u, dt);
            let exact = m.advance((x1, x2), u, dt);
            if shape.is_coulomb() {
                prop_assert_eq!(mid, exact);
            } else {
                // |f'| <= (1 − c)·sqrt(2/e)/z_s (Stribeck, δ = 2) or k
                // (viscous); |ȧ| <= a_max·|ν|·|f'|·|a|, |a| <= 2·a_max
                let slope = [0.0, 0.5 * (2.0f64 / std::f64::consts::E).sqrt() / 0.05, 2.0][s];
                let adot = 2.0 * 0.8 * slope * 2.0 * 2.0;
                let tol = 0.5 * adot * dt * dt * 1.001 + 1e-12;
                prop_assert!((mid.1 - exact.1).abs() <= tol, "{:?} vs {:?}", mid, exact);
                prop_assert!((mid.0 - exact.0).abs() <= tol * dt + 1e-12, "{:?} vs {:?}", mid, exact);
            }
        }
    }

    fn coulomb(nu: f64) -> Model {
        Model {
            a_max: 2.0,
            a_moving: 2.0,
            shape: FrictionShape::Coulomb,
            levels: [nu; 3],
            w: 0.0,
        }
    }

    #[test]
    fn coulomb_braking_stops_and_sticks() {
        let m = coulomb(0.25);
        // braking from 1 m/s with u = -0.2: decel 2·(0.2 + 0.25) = 0.9 → stops at t = 1/0.9
        // and sticks, since |u| <= ν
        let (x1, x2) = m.advance((0.0, 1.0), -0.2, 2.0);
        assert_eq!(x2, 0.0);
        assert!((x1 - 1.0 / (2.0 * 0.9)).abs() < 1e-15);
        // |u| <= ν at rest: stays
        assert_eq!(m.advance((0.3, 0.0), 0.2, 1.0), (0.3, 0.0));
    }

    #[test]
    fn coulomb_reverses_through_zero() {
        let m = coulomb(0.25);
        // u = -1 from +0.5 m/s: decel 2.5 until 0.2 s, then accelerate left at 1.5
        let (x1, x2) = m.advance((0.0, 0.5), -1.0, 0.5);
        let x_stop = 0.5 * 0.5 / (2.0 * 2.5);
        let t = 0.3;
        assert!((x2 + 1.5 * t).abs() < 1e-15);
        assert!((x1 - (x_stop - 0.5 * 1.5 * t * t)).abs() < 1e-15);
    }

    #[test]
    fn rk4_matches_closed_form_for_saturated_viscous() {
        // k = 0 makes the viscous shape a Coulomb level c: compare both paths
        let mut m = coulomb(0.3);
        m.shape = FrictionShape::coulomb_viscous(0.5, 1e-12).unwrap();
        let mut c = coulomb(0.15);
        c.shape = FrictionShape::Coulomb;
        for (x, u) in [((0.0, 1.0), -1.0), ((0.1, -0.4), 1.0), ((0.0, 0.0), 0.7)] {
            let a = m.advance(x, u, 0.8);
            let b = c.advance(x, u, 0.8);
            assert!(
                (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9,
                "{a:?} vs {b:?}"
            );
        }
    }

    #[test]
    fn substeps_is_the_clamped_ceiling() {
        for y in [
            f64::NAN,
            f64::NEG_INFINITY,
            -3.5,
            -0.0,
            0.0,
            1e-300,
            0.5,
            1.0,
            1.0 + f64::EPSILON,
            1.5,
            2.0,
            7.999_999_999,
            8.0,
            63.0,
            63.000_000_1,
            64.0,
            64.5,
            1e300,
            f64::INFINITY,
        ] {
            assert_eq!(substeps(y), (y.ceil() as usize).clamp(1, 64), "{y}");
        }
        for i in 0..20_000 {
            let y = f64::from(i) * 0.003_7;
            assert_eq!(substeps(y), (y.ceil() as usize).clamp(1, 64), "{y}");
        }
    }

    #[test]
    fn velocity_control_hits_the_velocity() {
        let m = coulomb(0.25);
        let u = m.velocity_control(0.01, 0.0, 0.01);
        let (_, x2) = m.advance((0.0, 0.01), u, 0.01);
        assert!(x2.abs() < 1e-15);
        let s = Model {
            shape: FrictionShape::stribeck(0.5, 0.05, 2.0).unwrap(),
            ..m
        };
        let u = s.velocity_control(0.2, 0.21, 0.001);
        let (_, x2) = s.advance((0.0, 0.2), u, 0.001);
        assert!((x2 - 0.21).abs() < 1e-9, "{x2}");
    }
}
