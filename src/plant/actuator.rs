//! The optional first-order actuator lag `T_a·F' = force_in − F` (docs/design.md
//! section 1, "delay occurring in the object"), `F` the force applied to
//! the body.
//!
//! With the input held over a step the lag has the closed form
//! `F(t) = force_in + (F(t0) − force_in)·exp(−(t − t0)/T_a)`, so `F` is not
//! integrated numerically: the plant's ODE stays two-dimensional and `F` is
//! exact at every stage of the integrator and at every event.

/// The applied force over one step with the input held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ForceProfile {
    /// `force_in`, the held input (N).
    pub force_in: f64,
    /// `F(t0)`, the applied force at the start of the step (N).
    pub applied_start: f64,
    /// `t0`.
    pub t0: f64,
    /// `1/T_a`; `0` for no lag (`F = force_in` at once).
    pub inv_time_constant: f64,
}

impl ForceProfile {
    /// No lag: the applied force is the input.
    pub fn direct(force_in: f64, t0: f64) -> Self {
        Self {
            force_in,
            applied_start: force_in,
            t0,
            inv_time_constant: 0.0,
        }
    }

    /// The lag `T_a > 0` from `applied_start`; `T_a = 0` is [`Self::direct`].
    pub fn lagged(force_in: f64, applied_start: f64, t0: f64, time_constant: f64) -> Self {
        if time_constant == 0.0 || applied_start == force_in {
            return Self::direct(force_in, t0);
        }
        Self {
            force_in,
            applied_start,
            t0,
            inv_time_constant: 1.0 / time_constant,
        }
    }

    /// `true` when `F` is constant over the step.
    pub fn is_constant(&self) -> bool {
        self.inv_time_constant == 0.0
    }

    /// `F(t)`.
    #[inline]
    pub fn at(&self, t: f64) -> f64 {
        if self.is_constant() {
            return self.force_in;
        }
        let decay = (-(t - self.t0) * self.inv_time_constant).exp();
        self.force_in + (self.applied_start - self.force_in) * decay
    }

    /// The time where `F` changes sign (between opposite-signed start and
    /// input), if any. `|F|` is monotone on either side of it.
    pub fn sign_change(&self) -> Option<f64> {
        if self.is_constant() || self.applied_start * self.force_in >= 0.0 {
            return None;
        }
        // F = 0 ⇔ exp(−s/T_a) = −force_in / (applied_start − force_in) ∈ (0, 1)
        let ratio = -self.force_in / (self.applied_start - self.force_in);
        Some(self.t0 - ratio.ln() / self.inv_time_constant)
    }

    /// The largest `|F|` on `[t0, t1]` (`|F|` is monotone or V-shaped).
    pub fn max_abs(&self, t1: f64) -> f64 {
        self.applied_start.abs().max(self.at(t1).abs())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lag_solves_its_equation() {
        let p = ForceProfile::lagged(2.0, -1.0, 0.5, 0.1);
        assert_eq!(p.at(0.5), -1.0);
        // T_a F' = force_in − F by a central difference
        for t in [0.55, 0.6, 0.9] {
            let d = (p.at(t + 1e-6) - p.at(t - 1e-6)) / 2e-6;
            assert!((0.1 * d - (2.0 - p.at(t))).abs() < 1e-7);
        }
        let z = p.sign_change().unwrap();
        assert!(p.at(z).abs() < 1e-15 && z > 0.5);
        assert!((p.at(10.0) - 2.0).abs() < 1e-15);
        assert_eq!(ForceProfile::lagged(2.0, 1.0, 0.0, 0.1).sign_change(), None);
        assert_eq!(ForceProfile::lagged(2.0, -1.0, 0.0, 0.0).at(0.3), 2.0);
    }
}
