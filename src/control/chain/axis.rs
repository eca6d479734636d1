//! The controller's model of the axis behind a drive chain (docs/design.md
//! section 10): the body, its friction at the assumed level and the
//! first-order lag of the force,
//!
//! ```text
//! x' = v,    v' = a_max·(F − ν·f(v)),    T_a·F' = u − F,
//! ```
//!
//! `F` the applied force as a fraction of `force_max`, `u` the command that
//! has reached the drive (after the dead time). With `u` held over an
//! interval the force has the closed form `F(t) = u + (F0 − u)·e^(−t/T_a)`,
//! so only the body is integrated: in closed form for Coulomb friction,
//! by the midpoint rule on short substeps for the other shapes. At rest the
//! body is held while `|F| <= ν·f(0+)` (the controller assumes no stiction
//! beyond the friction itself) and breaks away in the direction of `F`.

use crate::friction::FrictionShape;

/// The state the chain model carries.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AxisState {
    /// Position (m).
    pub x: f64,
    /// Velocity (m/s); exactly `0.0` at rest.
    pub v: f64,
    /// The applied force as a fraction of `force_max` (the lag's state).
    pub force: f64,
}

/// The controller's model of the axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axis {
    /// `a_max` (m/s²).
    pub a_max: f64,
    /// The assumed friction shape.
    pub shape: FrictionShape,
    /// The assumed level `ν`.
    pub nu: f64,
    /// The lag `T_a` (s), `0` = none.
    pub lag: f64,
    /// How far above `ν` the level is that holds a body at rest, `>= 0`: a
    /// law that brakes on a level a margin below the one it believes still
    /// holds the body at rest as that level does (else it would believe a
    /// force short of it breaks the body away, and park there).
    pub stick: f64,
}

/// `f(0+)` of a shape, out of line (see [`Axis::hold`]).
#[inline(never)]
fn limit_at_zero(shape: &FrictionShape) -> f64 {
    shape.limit_at_zero()
}

/// Substeps of the non-Coulomb shapes: at most this long (s).
const SUBSTEP: f64 = 2.5e-4;

impl Axis {
    /// The force `F(t)` after `t` from `f0` with `u` held.
    #[inline]
    pub fn force_after(&self, f0: f64, u: f64, t: f64) -> f64 {
        if self.lag == 0.0 {
            u
        } else {
            u + (f0 - u) * (-t / self.lag).exp()
        }
    }

    /// The force to start from under the command `u`: a force within 1e-12
    /// of `u` has settled (the lag's exponential no longer changes anything
    /// a motion can show), and without a lag the force is the command.
    #[inline]
    fn settled(&self, f0: f64, u: f64) -> f64 {
        if self.lag == 0.0 || (f0 - u).abs() <= 1e-12 {
            u
        } else {
            f0
        }
    }

    /// `(∫F dt, F(t))` over `t` from the force `f0` with `u` held (a force
    /// settled as in [`advance`](Self::advance)).
    pub fn impulse(&self, f0: f64, u: f64, t: f64) -> (f64, f64) {
        let f0 = self.settled(f0, u);
        if f0 == u {
            (u * t, u)
        } else {
            let integral = u * t - (f0 - u) * self.lag * (-t / self.lag).exp_m1();
            (integral, self.force_after(f0, u, t))
        }
    }

    /// The level that holds the body at rest.
    #[inline]
    fn hold(&self) -> f64 {
        // Coulomb first: inlined, the other shapes' `exp`/`powf` would be
        // evaluated speculatively
        let g0 = if self.shape.is_coulomb() {
            1.0
        } else {
            limit_at_zero(&self.shape)
        };
        ((self.nu + self.stick) * g0).max(0.0)
    }

    /// The acceleration `v'` at velocity `v != 0` under the force `f`.
    #[inline]
    pub fn acceleration(&self, v: f64, f: f64) -> f64 {
        if v == 0.0 {
            return 0.0;
        }
        let g = if self.shape.is_coulomb() {
            v.signum()
        } else {
            self.shape.f(v)
        };
        self.a_max * (f - self.nu * g)
    }

    /// The state after `dt >= 0` with the command `u` held.
    pub fn advance(&self, s: AxisState, u: f64, dt: f64) -> AxisState {
        let mut s = AxisState {
            force: self.settled(s.force, u),
            ..s
        };
        let mut t = 0.0;
        // a stop and a breakaway at most per monotone piece of F
        for _ in 0..4 {
            if t >= dt {
                break;
            }
            if s.v == 0.0 {
                match self.breakaway(s.force, u, dt - t) {
                    None => {
                        s.force = self.force_after(s.force, u, dt - t);
                        return s;
                    }
                    Some(tb) => {
                        s.force = self.force_after(s.force, u, tb);
                        t += tb;
                        if t >= dt {
                            return s;
                        }
                        // moving off in the direction of F
                        s.v = f64::MIN_POSITIVE.copysign(s.force);
                    }
                }
            }
            let (next, used) = self.slide(s, u, dt - t);
            s = next;
            t += used;
        }
        s
    }

    /// The time after which a body at rest under force `f0` (command `u`)
    /// breaks away, if it does within `left`.
    fn breakaway(&self, f0: f64, u: f64, left: f64) -> Option<f64> {
        let hold = self.hold();
        if f0.abs() > hold {
            return Some(0.0);
        }
        if u.abs() <= hold || self.lag == 0.0 {
            // F = u at once (no lag), or F never leaves the holding band
            return (u.abs() > hold).then_some(0.0);
        }
        // u + (f0 − u)·e^(−t/T) = sign(u)·hold
        let ratio = (u - hold.copysign(u)) / (u - f0);
        let tb = -self.lag * ratio.ln();
        (tb <= left).then_some(tb.max(0.0))
    }

    /// Slides for at most `left` from a moving state; returns the state and
    /// the time used (less than `left` when the body stops).
    fn slide(&self, s: AxisState, u: f64, left: f64) -> (AxisState, f64) {
        if self.shape.is_coulomb() {
            self.slide_coulomb(s, u, left)
        } else {
            self.slide_substeps(s, u, left)
        }
    }

    /// Velocity, position and force after `t` of a Coulomb slide in
    /// direction `dir` (one exponential for the lag's three terms).
    #[inline]
    fn coulomb_at(&self, s: &AxisState, u: f64, dir: f64, t: f64) -> (f64, f64, f64) {
        let c = u - self.nu * dir;
        let (lagv, lagx, force) = if self.lag == 0.0 || s.force == u {
            (0.0, 0.0, u)
        } else {
            let tl = self.lag;
            let e = -(-t / tl).exp_m1(); // 1 − e^(−t/T)
            let d = s.force - u;
            (d * tl * e, d * tl * (t - tl * e), s.force - d * e)
        };
        let v = s.v + self.a_max * (c * t + lagv);
        let x = s.x + s.v * t + self.a_max * (0.5 * c * t * t + lagx);
        (v, x, force)
    }

    fn slide_coulomb(&self, s: AxisState, u: f64, left: f64) -> (AxisState, f64) {
        let dir = s.v.signum();
        let (v1, x1, f1) = self.coulomb_at(&s, u, dir, left);
        // v is convex or concave (F monotone): a stop shows at the end, or
        // inside where the motion decelerates first and accelerates at the
        // end, at the extremum of v (where the acceleration vanishes)
        let mut stop_before = if v1 * dir <= 0.0 { Some(left) } else { None };
        let slows_then_speeds =
            (s.force - self.nu * dir) * dir < 0.0 && (f1 - self.nu * dir) * dir > 0.0;
        if stop_before.is_none() && slows_then_speeds {
            // u − ν·dir + (F0 − u)·e^(−t/T) = 0
            let r = -(u - self.nu * dir) / (s.force - u);
            if r > 0.0 && r < 1.0 {
                let te = -self.lag * r.ln();
                if te < left && self.coulomb_at(&s, u, dir, te).0 * dir <= 0.0 {
                    stop_before = Some(te);
                }
            }
        }
        let Some(mut hi) = stop_before else {
            return (
                AxisState {
                    x: x1,
                    v: v1,
                    force: f1,
                },
                left,
            );
        };
        // the first stop: Newton's method on v(t) = 0 (v' = a·(F − ν·dir)),
        // kept inside the bracket [lo, hi] by bisection where it leaves it
        let mut lo = 0.0;
        let mut t = 0.0;
        for _ in 0..60 {
            let (v, _, f) = self.coulomb_at(&s, u, dir, t);
            if v * dir > 0.0 {
                lo = t;
            } else {
                hi = t;
            }
            let slope = self.a_max * (f - self.nu * dir);
            let newton = t - v / slope;
            let next = if newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if (next - t).abs() <= 1e-15 * (1.0 + t) || hi - lo <= 1e-15 * (1.0 + hi) {
                // converged: the root is `next` (Newton) or the bracket
                hi = next.clamp(lo, hi);
                break;
            }
            t = next;
        }
        let (_, x, force) = self.coulomb_at(&s, u, dir, hi);
        (AxisState { x, v: 0.0, force }, hi.max(f64::MIN_POSITIVE))
    }

    fn slide_substeps(&self, mut s: AxisState, u: f64, left: f64) -> (AxisState, f64) {
        let n = (left / SUBSTEP).ceil().clamp(1.0, 4096.0);
        let dt = left / n;
        let f0 = s.force;
        let mut t = 0.0;
        for _ in 0..n as usize {
            let fm = self.force_after(f0, u, t + 0.5 * dt);
            let a0 = self.acceleration(s.v, self.force_after(f0, u, t));
            let vm = s.v + 0.5 * dt * a0;
            let a = if vm.signum() == s.v.signum() {
                self.acceleration(vm, fm)
            } else {
                a0
            };
            let v = s.v + dt * a;
            if v == 0.0 || v.signum() != s.v.signum() {
                // stops inside the substep (linear in v)
                let tau = dt * s.v / (s.v - v);
                s.x += 0.5 * s.v * tau;
                s.v = 0.0;
                s.force = self.force_after(f0, u, t + tau);
                return (s, (t + tau).max(f64::MIN_POSITIVE));
            }
            s.x += 0.5 * (s.v + v) * dt;
            s.v = v;
            t += dt;
        }
        s.force = self.force_after(f0, u, left);
        (s, left)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(lag: f64, shape: FrictionShape) -> Axis {
        Axis {
            a_max: 2.0,
            shape,
            nu: 0.3,
            lag,
            stick: 0.0,
        }
    }

    /// Brute-force explicit Euler on a fine grid, F integrated too.
    fn euler(a: &Axis, mut s: AxisState, u: f64, dt: f64) -> AxisState {
        let n = 2_000_000;
        let k = dt / n as f64;
        for _ in 0..n {
            let f = if a.lag == 0.0 {
                u
            } else {
                s.force + k * (u - s.force) / a.lag
            };
            let acc = if s.v == 0.0 {
                if f.abs() <= a.hold() {
                    0.0
                } else {
                    a.a_max * (f - a.nu * a.shape.magnitude(0.0) * f.signum())
                }
            } else {
                a.acceleration(s.v, f)
            };
            let v = s.v + k * acc;
            let v = if s.v != 0.0 && v * s.v <= 0.0 { 0.0 } else { v };
            s.x += 0.5 * (s.v + v) * k;
            s.v = v;
            s.force = f;
        }
        s
    }

    #[test]
    fn the_closed_form_matches_a_fine_simulation() {
        let cases = [
            // accelerating from rest through the lag, braking to a stop,
            // reversing, without lag
            (0.05, 0.0, 0.0, 1.0, 0.3),
            (0.05, 0.2, 1.0, -1.0, 0.4),
            (0.02, 0.05, -1.0, 1.0, 0.2),
            (0.0, 0.1, 1.0, -1.0, 0.2),
            (0.05, 0.1, -1.0, 0.0, 0.3),
        ];
        for shape in [
            FrictionShape::Coulomb,
            FrictionShape::stribeck(0.5, 0.05, 2.0).unwrap(),
        ] {
            for (lag, v, f, u, dt) in cases {
                let a = axis(lag, shape);
                let s = AxisState {
                    x: 0.1,
                    v,
                    force: f,
                };
                let exact = a.advance(s, u, dt);
                let brute = euler(&a, s, u, dt);
                let tol = if shape.is_coulomb() { 2e-6 } else { 2e-5 };
                assert!(
                    (exact.x - brute.x).abs() < tol && (exact.v - brute.v).abs() < 10.0 * tol,
                    "{shape:?} {lag} {v} {f} {u}: {exact:?} vs {brute:?}"
                );
                assert!((exact.force - a.force_after(f, u, dt)).abs() < 1e-12 || lag == 0.0);
            }
        }
    }

    #[test]
    fn splitting_an_interval_changes_nothing() {
        for lag in [0.0, 0.03] {
            let a = axis(lag, FrictionShape::Coulomb);
            let s = AxisState {
                x: 0.0,
                v: 0.15,
                force: 1.0,
            };
            let whole = a.advance(s, -1.0, 0.3);
            let mut parts = s;
            for _ in 0..30 {
                parts = a.advance(parts, -1.0, 0.01);
            }
            assert!((whole.x - parts.x).abs() < 1e-12 && (whole.v - parts.v).abs() < 1e-12);
        }
    }

    #[test]
    fn a_held_body_stays_and_breaks_away_when_the_force_exceeds_the_level() {
        let a = axis(0.05, FrictionShape::Coulomb);
        let rest = AxisState {
            x: 0.0,
            v: 0.0,
            force: 0.0,
        };
        assert_eq!(a.advance(rest, 0.25, 1.0).v, 0.0);
        // F reaches 0.3 at T·ln(1/(1 − 0.3)) = 17.8 ms under u = 1
        let tb = 0.05 * (1.0f64 / 0.7).ln();
        assert_eq!(a.advance(rest, 1.0, tb - 1e-4).v, 0.0);
        assert!(a.advance(rest, 1.0, tb + 1e-3).v > 0.0);
    }
}
