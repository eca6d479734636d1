//! The closed-form step for Coulomb friction at a constant level and no
//! actuator lag (docs/design.md section 1, "Exact integration"; paper [4], [18]-[19]).
//!
//! With `f = sign` and `V ≡ ν` the acceleration is piecewise constant,
//! `a = a_max·(u − ν·σ)` while sliding in direction `σ = ±1`, so each phase
//! is `x1 = x1₀ + x2₀·t + a·t²/2`, `x2 = x2₀ + a·t`. A phase ends at the
//! stop `t_s = −x2₀/a` when the friction decelerates (`σ·a < 0`); at rest
//! the body sticks when `|u|` is within the holding threshold, else it
//! slides off in the direction of `u`. After a reversal the acceleration
//! points along the motion, so a step has at most three phases
//! (slide – stop – slide back, or slide – stop – stick).

/// The motion parameters of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CoulombStep {
    /// `a_max = force_max / mass`.
    pub a_max: f64,
    /// `u = force / force_max`, held.
    pub u: f64,
    /// The level `ν`.
    pub nu: f64,
    /// The holding threshold on `|u|` at rest (see `Plant::holding_threshold`).
    pub hold: f64,
}

impl CoulombStep {
    /// The state `(x1, x2)` after a time `h` from `(x1, x2)`, and the number
    /// of stops (moving to rest) on the way.
    pub fn advance(&self, mut x1: f64, mut x2: f64, h: f64) -> (f64, f64, u64) {
        let mut left = h;
        let mut stops = 0;
        for _ in 0..3 {
            let sigma = if x2 != 0.0 {
                x2.signum()
            } else if self.u.abs() <= self.hold {
                return (x1, 0.0, stops); // stuck: the position does not move
            } else {
                self.u.signum()
            };
            let a = self.a_max * (self.u - self.nu * sigma);
            let t_stop = if sigma * a < 0.0 {
                -x2 / a
            } else {
                f64::INFINITY
            };
            if t_stop >= left {
                // No stop in this step (a stop exactly at its end included).
                let x2_end = x2 + a * left;
                x1 += x2 * left + 0.5 * a * left * left;
                if sigma * x2_end > 0.0 {
                    return (x1, x2_end, stops);
                }
                return (x1, 0.0, stops + 1);
            }
            // Stop: x1 + x2·t_s + a·t_s²/2 = x1 − x2²/(2a), velocity exactly 0.
            x1 -= x2 * x2 / (2.0 * a);
            x2 = 0.0;
            stops += 1;
            left -= t_stop;
        }
        // Unreachable: after a reversal σ·a > 0.
        (x1, x2, stops)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_phases_at_most() {
        // slide right at 1 m/s against u = −0.8, ν = 0.3, s = 1: a = −1.1·a_max
        let s = CoulombStep {
            a_max: 2.0,
            u: -0.8,
            nu: 0.3,
            hold: 0.3,
        };
        let (x1, x2, stops) = s.advance(0.0, 1.0, 1.0);
        assert_eq!(stops, 1);
        let (a1, a2) = (2.0 * (-0.8 - 0.3), 2.0 * (-0.8 + 0.3));
        let ts = -1.0 / a1;
        let xs = -1.0 / (2.0 * a1);
        let r = 1.0 - ts;
        assert!((x1 - (xs + 0.5 * a2 * r * r)).abs() < 1e-15);
        assert!((x2 - a2 * r).abs() < 1e-15);
    }
}
