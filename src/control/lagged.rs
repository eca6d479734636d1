//! A body with Coulomb friction behind a first-order lag of its force, in
//! closed form (docs/design.md section 10):
//!
//! ```text
//! T_a·F' = u − F,    x'' = a_max·(F − ν·sign x'),
//! ```
//!
//! `F` the applied force as a fraction of `force_max`, `u` the command held
//! over an interval, `ν` the friction level, `T_a` the lag.
//!
//! * [`Lagged::arc`]: one arc with `u` held while the body slides one way.
//!   With `e = 1 − exp(−t/T_a)` and `d = F0 − u`, `c = u − ν·dir`:
//!   `F = F0 − d·e`, `v = v0 + a·(c·t + d·T_a·e)`,
//!   `x = x0 + v0·t + a·(c·t²/2 + d·T_a·(t − T_a·e))`.
//! * [`Lagged::held_stop`]: the fastest stop of a moving body that ends
//!   *held*: full braking `u = −dir` for `τ`, then `u = +dir` for `σ`, so that
//!   the force, rising from its braking value, reaches the holding force
//!   `−dir·H` exactly when the body stops. The force cannot jump, so a
//!   body stopped under full braking would be pushed back; this is the
//!   policy that brakes hardest and still leaves the body at rest. `σ`
//!   follows from the force at the release `F1` alone,
//!   `σ = T_a·ln((1 − F1)/(1 + H))` (forward frame), and the end velocity
//!   falls with `τ` at the rate `2·a·(F1 − ν)/(1 − F1)`, concave in `τ`, so
//!   Newton's method from the shortest feasible `τ` converges from the
//!   right after one step. When even full braking stops the body before
//!   the force has come down to `−H`, the stop is under full braking, with
//!   the force inside the holding band.
//!
//! The stop point of this policy is what the drive chain's law steers by
//! ([`super::chain::law`]), and from rest it gives the physical bound
//! `T_bound` ([`super::oracle::chain_bound`]).

/// The body and its lag, Coulomb friction at one level.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lagged {
    /// `a_max` (m/s²).
    pub a_max: f64,
    /// The friction level `ν` (sliding).
    pub nu: f64,
    /// The lag `T_a` (s), `>= 0` (`0`: the force is the command).
    pub lag: f64,
}

/// Position, velocity and force at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Position (m).
    pub x: f64,
    /// Velocity (m/s).
    pub v: f64,
    /// The applied force as a fraction of `force_max`.
    pub force: f64,
}

/// The fastest held stop of a forward motion ([`Lagged::held_stop`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldStop {
    /// The full-braking time `τ` (s).
    pub brake: f64,
    /// The release time `σ` (s): `0` when the body stops under full braking.
    pub release: f64,
    /// The distance travelled until the stop (m).
    pub distance: f64,
    /// The force at the stop.
    pub force: f64,
}

impl HeldStop {
    /// The time to the stop (s).
    pub fn duration(&self) -> f64 {
        self.brake + self.release
    }
}

/// Newton iterations of a stop at most (they converge in about five).
const NEWTON_MAX: usize = 60;

impl Lagged {
    /// `(v, x, F)` after `t` of a slide in direction `dir` (±1) from `s`
    /// with `u` held, the friction `ν·dir` throughout (no stop is checked).
    #[inline]
    pub fn arc(&self, s: &Motion, u: f64, dir: f64, t: f64) -> (f64, f64, f64) {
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

    /// The fastest stop of a body moving forward (`v > 0`, force `f0`) that
    /// ends with the force at `−hold` or inside `(−hold, ν)`: the module
    /// doc's policy. `0 <= hold < 1`.
    pub fn held_stop(&self, v0: f64, f0: f64, hold: f64) -> HeldStop {
        self.held_stop_from(v0, f0, hold, None)
    }

    /// [`held_stop`](Self::held_stop) with Newton's method started at the
    /// braking time `guess` (that of a nearby state), if given.
    pub fn held_stop_from(&self, v0: f64, f0: f64, hold: f64, guess: Option<f64>) -> HeldStop {
        let a = self.a_max;
        let start = Motion {
            x: 0.0,
            v: v0,
            force: f0,
        };
        if self.lag == 0.0 {
            // the force is the command: full braking to the stop
            let brake = v0 / (a * (1.0 + self.nu));
            return HeldStop {
                brake,
                release: 0.0,
                distance: 0.5 * v0 * brake,
                force: -1.0,
            };
        }
        let tl = self.lag;
        // the shortest braking that brings the force down to −hold
        let tau_min = if f0 <= -hold {
            0.0
        } else {
            tl * ((f0 + 1.0) / (1.0 - hold)).ln()
        };
        let (v_min, _, _) = self.arc(&start, -1.0, 1.0, tau_min);
        if v_min <= 0.0 {
            // stops under full braking, before the force is down to −hold:
            // v is concave in t (the force falls), so Newton's method from
            // the right end converges from the right
            let t = self.stop_under(&start, -1.0, tau_min);
            let (_, x, force) = self.arc(&start, -1.0, 1.0, t);
            return HeldStop {
                brake: t,
                release: 0.0,
                distance: x,
                force,
            };
        }
        // Newton from the long-braking asymptote (the force down at −1 by
        // the release, the release's loss of speed in closed form): for a
        // braking much longer than the lag it is all but the root
        let sigma_inf = tl * (2.0 / (1.0 + hold)).ln();
        let guess = guess.unwrap_or_else(|| {
            (v0 + a * ((f0 + 1.0) * tl + (1.0 - self.nu) * sigma_inf + (hold - 1.0) * tl))
                / (a * (1.0 + self.nu))
        });
        let (mut lo, mut hi) = (tau_min, f64::INFINITY);
        let mut tau = guess.max(tau_min);
        for _ in 0..NEWTON_MAX {
            let (v2, f1) = self.release_end(&start, tau, hold);
            if v2 > 0.0 {
                lo = tau;
            } else {
                hi = tau;
            }
            let slope = 2.0 * a * (f1 - self.nu) / (1.0 - f1);
            let newton = tau - v2 / slope;
            // Newton converges quadratically here (the end velocity is
            // smooth and strictly falling in the braking time): a step
            // under 1e-8 of the time leaves the next one within about
            // 1e-16 of it, so it is taken without another evaluation
            if (newton - tau).abs() <= 1e-8 * (tl + tau) {
                tau = newton.max(tau_min);
                break;
            }
            tau = if newton > lo && newton < hi {
                newton
            } else if hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                // no bracket yet: the velocity falls at least at a·(hold + ν)
                lo + v2 / (a * (hold + self.nu).max(1e-3))
            };
        }
        self.stop_after(&start, tau, hold)
    }

    /// The end velocity of braking for `tau` from `s` and releasing until
    /// the force is at `−hold`, and the force at the release.
    #[inline]
    fn release_end(&self, s: &Motion, tau: f64, hold: f64) -> (f64, f64) {
        let (v1, _, f1) = self.arc(s, -1.0, 1.0, tau);
        let sigma = self.lag * ((1.0 - f1) / (1.0 + hold)).ln();
        // (F1 − 1)·T·e2 = T·(F1 + hold) for the release arc
        let v2 = v1 + self.a_max * ((1.0 - self.nu) * sigma + self.lag * (f1 + hold));
        (v2, f1)
    }

    /// The held stop of braking for `tau` and releasing.
    fn stop_after(&self, s: &Motion, tau: f64, hold: f64) -> HeldStop {
        let (v1, x1, f1) = self.arc(s, -1.0, 1.0, tau);
        let sigma = (self.lag * ((1.0 - f1) / (1.0 + hold)).ln()).max(0.0);
        let at_release = Motion {
            x: x1,
            v: v1,
            force: f1,
        };
        let (_, x2, f2) = self.arc(&at_release, 1.0, 1.0, sigma);
        HeldStop {
            brake: tau,
            release: sigma,
            distance: x2,
            force: f2,
        }
    }

    /// The first stop in `(0, t_end]` of a forward slide under `u`, where
    /// the velocity at `t_end` is `<= 0` and the force falls (the velocity
    /// concave in `t`).
    fn stop_under(&self, s: &Motion, u: f64, t_end: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, t_end);
        let mut t = t_end;
        for _ in 0..NEWTON_MAX {
            let (v, _, f) = self.arc(s, u, 1.0, t);
            if v > 0.0 {
                lo = t;
            } else {
                hi = t;
            }
            let slope = self.a_max * (f - self.nu);
            let newton = t - v / slope;
            if slope < 0.0 && (newton - t).abs() <= 1e-12 * t {
                t = newton;
                break;
            }
            t = if newton > lo && newton <= hi && slope < 0.0 {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo <= 1e-12 * hi {
                break;
            }
        }
        t.clamp(lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The stop of braking for `tau` and releasing for `sigma`, by the
    /// midpoint rule on a fine grid of each arc (the force by its
    /// exponential): `(distance, end velocity, end force)`.
    fn euler(l: &Lagged, v0: f64, f0: f64, tau: f64, sigma: f64) -> (f64, f64, f64) {
        let (mut x, mut v, mut f) = (0.0, v0, f0);
        for (u, span) in [(-1.0, tau), (1.0, sigma)] {
            let n = 500_000;
            let k = span / n as f64;
            for _ in 0..n {
                let fm = u + (f - u) * (-0.5 * k / l.lag).exp();
                let vm = v + 0.5 * k * l.a_max * (f - l.nu);
                x += k * vm;
                v += k * l.a_max * (fm - l.nu);
                f = u + (f - u) * (-k / l.lag).exp();
            }
        }
        (x, v, f)
    }

    #[test]
    fn the_held_stop_ends_at_rest_with_the_holding_force() {
        for (lag, v0, f0, hold) in [
            (0.02, 1.0, 1.0, 0.3),
            (0.05, 0.3, 0.5, 0.19),
            (0.005, 200.0, 1.0, 0.39),
            (0.02, 0.5, -0.8, 0.2),
            (0.01, 2.0, 0.0, 0.0),
        ] {
            let l = Lagged {
                a_max: 2.0,
                nu: 0.3,
                lag,
            };
            let stop = l.held_stop(v0, f0, hold);
            assert!(stop.release > 0.0, "{stop:?}");
            assert!((stop.force + hold).abs() < 1e-12, "{stop:?}");
            let (x, v, f) = euler(&l, v0, f0, stop.brake, stop.release);
            let scale = v0 * stop.duration();
            assert!(
                (x - stop.distance).abs() < 1e-6 * scale && v.abs() < 1e-6 * v0,
                "lag {lag}: {stop:?} vs ({x}, {v}, {f})"
            );
            assert!((f + hold).abs() < 1e-9, "{f}");
        }
    }

    #[test]
    fn no_held_stop_is_shorter() {
        // any other braking time ends moving (shorter) or pushed back
        // (longer): the end velocity changes sign at the stop's τ
        let l = Lagged {
            a_max: 3.0,
            nu: 0.25,
            lag: 0.03,
        };
        let stop = l.held_stop(1.5, 1.0, 0.24);
        let s = Motion {
            x: 0.0,
            v: 1.5,
            force: 1.0,
        };
        let (before, _) = l.release_end(&s, stop.brake * (1.0 - 1e-6), 0.24);
        let (after, _) = l.release_end(&s, stop.brake * (1.0 + 1e-6), 0.24);
        assert!(before > 0.0 && after < 0.0);
    }

    #[test]
    fn a_slow_body_stops_under_full_braking_inside_the_band() {
        let l = Lagged {
            a_max: 1.0,
            nu: 0.3,
            lag: 0.05,
        };
        // slow, the force still high: braking stops it before F reaches −H
        let stop = l.held_stop(1e-3, 0.2, 0.29);
        assert_eq!(stop.release, 0.0);
        assert!(stop.force > -0.29 && stop.force < 0.3, "{stop:?}");
        let (x, v, _) = euler(&l, 1e-3, 0.2, stop.brake, 0.0);
        assert!(
            v.abs() < 1e-8 && (x - stop.distance).abs() < 1e-9,
            "{x} {v}"
        );
    }

    #[test]
    fn without_a_lag_the_stop_is_the_parabola() {
        let l = Lagged {
            a_max: 2.0,
            nu: 0.3,
            lag: 0.0,
        };
        let stop = l.held_stop(1.3, 1.0, 0.3);
        assert!((stop.distance - 1.3f64.powi(2) / (2.0 * 2.0 * 1.3)).abs() < 1e-15);
    }

    #[test]
    fn a_short_lag_approaches_the_parabola() {
        let v0: f64 = 1.3;
        let parabola = v0 * v0 / (2.0 * 2.0 * 1.3);
        let mut last = f64::INFINITY;
        for lag in [1e-2, 1e-3, 1e-4] {
            let l = Lagged {
                a_max: 2.0,
                nu: 0.3,
                lag,
            };
            let gap = (l.held_stop(v0, 1.0, 0.3).distance - parabola).abs();
            assert!(gap < last && gap < 2.0 * v0 * lag, "{lag}: {gap}");
            last = gap;
        }
    }
}
