//! The peers: controllers a user would pick instead, implemented for the
//! benchmark only and tuned fairly on the nominal friction level.
//!
//! * [`Ptos`] — Workman's proximate time-optimal servomechanism (1987), the
//!   standard near-time-optimal controller of disk-drive servos: a linear
//!   region of half-width `y_l` around the target joined continuously to the
//!   time-optimal braking curve with an acceleration discount `α < 1`.
//! * [`Pid`] — a saturated PID with anti-windup (integration stops while the
//!   output is saturated) and friction feedforward.
//!
//! Both get the friction feedforward `ν_nom·sign(v)`, so the nominal plant
//! looks like a double integrator whose braking authority is
//! `a_max·(1 + ν_nom)`.

use serde::Serialize;

/// The direction the friction feedforward compensates: the motion's, or at
/// rest the commanded acceleration's (none when both are zero).
fn direction(v: f64, acc: f64) -> f64 {
    if v != 0.0 {
        v.signum()
    } else if acc != 0.0 {
        acc.signum()
    } else {
        0.0
    }
}

/// Workman's PTOS in the normalised control `u` (docs/design.md section 1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Ptos {
    /// `a_max` (m/s²).
    pub a_max: f64,
    /// The nominal level `ν_nom` the controller is tuned for.
    pub nu_nom: f64,
    /// Acceleration discount `0 < α < 1`.
    pub alpha: f64,
    /// Position gain `k1` (1/s²).
    pub k1: f64,
}

impl Ptos {
    /// The braking acceleration the curve assumes.
    fn a_brake(&self) -> f64 {
        self.a_max * (1.0 + self.nu_nom)
    }

    /// `k2 = sqrt(2 k1 / α)`, which joins the linear and the square-root
    /// parts of the curve continuously with a continuous slope.
    fn k2(&self) -> f64 {
        (2.0 * self.k1 / self.alpha).sqrt()
    }

    /// The control for position error `e = p_f − x1` and velocity `v`
    /// (rest target).
    pub fn control(&self, e: f64, v: f64) -> f64 {
        let a = self.a_brake();
        let k2 = self.k2();
        let y_l = a / self.k1;
        let f = if e.abs() <= y_l {
            self.k1 / k2 * e
        } else {
            e.signum() * ((2.0 * self.alpha * a * e.abs()).sqrt() - a / k2)
        };
        let acc = k2 * (f - v);
        let ff = direction(v, acc);
        (acc / self.a_max + self.nu_nom * ff).clamp(-1.0, 1.0)
    }
}

/// A saturated PID with anti-windup and friction feedforward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Pid {
    /// `a_max` (m/s²).
    pub a_max: f64,
    /// The nominal level.
    pub nu_nom: f64,
    /// Closed-loop natural frequency `ω` (rad/s).
    pub omega: f64,
    /// Damping ratio `ζ`.
    pub zeta: f64,
    /// Integral state `∫e dt`.
    #[serde(skip)]
    pub integral: f64,
}

impl Pid {
    /// The control for error `e`, velocity `v`, over a step `h`; updates the
    /// integral unless the output saturates.
    pub fn control(&mut self, e: f64, v: f64, h: f64) -> f64 {
        let (kp, kd) = (self.omega * self.omega, 2.0 * self.zeta * self.omega);
        let ki = kp * self.omega / 10.0;
        let acc = kp * e - kd * v + ki * self.integral;
        let ff = direction(v, acc);
        let raw = acc / self.a_max + self.nu_nom * ff;
        let u = raw.clamp(-1.0, 1.0);
        if u == raw {
            self.integral += e * h;
        }
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ptos_curve_is_continuous_at_the_linear_region() {
        let p = Ptos {
            a_max: 1.0,
            nu_nom: 0.3,
            alpha: 0.9,
            k1: 400.0,
        };
        let y_l = p.a_brake() / p.k1;
        let k2 = p.k2();
        let inside = p.k1 / k2 * y_l;
        let outside = (2.0 * p.alpha * p.a_brake() * y_l).sqrt() - p.a_brake() / k2;
        assert!((inside - outside).abs() < 1e-12);
        // far away it saturates towards the target, at the target it rests
        assert_eq!(p.control(1.0, 0.0), 1.0);
        assert_eq!(p.control(-1.0, 0.0), -1.0);
        assert_eq!(p.control(0.0, 0.0), 0.0);
    }

    #[test]
    fn pid_does_not_wind_up_while_saturated() {
        let mut p = Pid {
            a_max: 1.0,
            nu_nom: 0.3,
            omega: 10.0,
            zeta: 1.0,
            integral: 0.0,
        };
        assert_eq!(p.control(1.0, 0.0, 1e-3), 1.0);
        assert_eq!(p.integral, 0.0);
        let u = p.control(1e-4, 0.0, 1e-3);
        assert!(u < 1.0 && p.integral > 0.0);
    }
}
