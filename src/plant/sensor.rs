//! The sensors of the drive chain (docs/design.md section 1, "Sensors"):
//! an encoder on the position and a velocity reading, each with white
//! Gaussian noise.
//!
//! At communication point `k` (the plant's `k`-th step from the start,
//! `k = 0` before the first one):
//!
//! ```text
//! measured_position = r·round((x1 + σ_x·Z_2k) / r)     (r = encoder_resolution; no rounding for r = 0)
//! measured_velocity = x2 + σ_v·Z_2k+1
//! ```
//!
//! `round` is to the nearest integer (halves away from zero), so without
//! noise the quantisation error is within `±r/2`. `Z_j` is draw `j` of the
//! ChaCha12 stream 4 of the `seed` ([`super::process`] documents the
//! generator): a pure function of `(seed, k)`, so a reading does not change
//! when the outputs are read again at the same point, a rollback reads the
//! same values again, and the friction level (streams 1-3) is the same
//! realisation with or without noise. The memory this needs is the point
//! counter `k` alone. With the three parameters `0` the readings are the
//! true state, bit for bit.

use serde::{Deserialize, Serialize};

use super::process::{STREAM_SENSOR, generator, next_normal};
use crate::error::{ParamResult, non_negative};

/// The validated sensor parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct Sensors {
    /// `encoder_resolution` `r >= 0` (m), `0` = no quantisation.
    resolution: f64,
    /// `position_noise` `σ_x >= 0` (m).
    position_noise: f64,
    /// `velocity_noise` `σ_v >= 0` (m/s).
    velocity_noise: f64,
    /// `seed` (the noise has its own stream of it).
    seed: u64,
}

impl Sensors {
    /// Checks the three parameters (each `>= 0` and finite, named).
    pub fn new(
        resolution: f64,
        position_noise: f64,
        velocity_noise: f64,
        seed: u64,
    ) -> ParamResult<Self> {
        Ok(Self {
            resolution: non_negative("encoder_resolution", resolution)?,
            position_noise: non_negative("position_noise", position_noise)?,
            velocity_noise: non_negative("velocity_noise", velocity_noise)?,
            seed,
        })
    }

    /// `(measured_position, measured_velocity)` of the true state
    /// `(x1, x2)` at communication point `point`.
    #[inline]
    pub fn measure(&self, x1: f64, x2: f64, point: u64) -> (f64, f64) {
        if self.resolution == 0.0 && self.position_noise == 0.0 && self.velocity_noise == 0.0 {
            return (x1, x2); // exact sensors
        }
        let noisy = self.position_noise > 0.0 || self.velocity_noise > 0.0;
        let (z_x, z_v) = if noisy {
            let mut rng = generator(self.seed, STREAM_SENSOR, 2 * point);
            (next_normal(&mut rng), next_normal(&mut rng))
        } else {
            (0.0, 0.0)
        };
        let position = if self.position_noise > 0.0 {
            x1 + self.position_noise * z_x
        } else {
            x1
        };
        let velocity = if self.velocity_noise > 0.0 {
            x2 + self.velocity_noise * z_v
        } else {
            x2
        };
        (self.quantise(position), velocity)
    }

    /// The nearest multiple of the resolution. A resolution below the
    /// spacing of `f64` at `x` (where `x/r` overflows) leaves `x` as it is:
    /// `x` is then already as fine as that grid.
    fn quantise(&self, x: f64) -> f64 {
        if self.resolution == 0.0 {
            return x;
        }
        let steps = (x / self.resolution).round();
        if steps.is_finite() {
            steps * self.resolution
        } else {
            x
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn off_is_the_identity_and_names_its_errors() {
        let s = Sensors::new(0.0, 0.0, 0.0, 7).unwrap();
        for (x1, x2) in [(0.3, -1.25), (-0.0, 0.0), (1e300, -1e-300)] {
            let (p, v) = s.measure(x1, x2, 12);
            assert_eq!((p.to_bits(), v.to_bits()), (x1.to_bits(), x2.to_bits()));
        }
        for (name, edit) in [
            ("encoder_resolution", [-1e-6, 0.0, 0.0]),
            ("position_noise", [0.0, f64::NAN, 0.0]),
            ("velocity_noise", [0.0, 0.0, f64::INFINITY]),
        ] {
            let e = Sensors::new(edit[0], edit[1], edit[2], 1).unwrap_err();
            assert_eq!(e.name, name);
        }
    }

    #[test]
    fn quantises_to_the_nearest_multiple() {
        let s = Sensors::new(0.25, 0.0, 0.0, 1).unwrap();
        assert_eq!(s.measure(0.37, 0.0, 0).0, 0.25);
        assert_eq!(s.measure(0.38, 0.0, 0).0, 0.5);
        assert_eq!(s.measure(-0.13, 0.0, 0).0, -0.25);
        // a grid finer than f64 at x leaves x alone
        let fine = Sensors::new(5e-324, 0.0, 0.0, 1).unwrap();
        assert_eq!(fine.measure(2.0, 0.0, 0).0, 2.0);
    }

    #[test]
    fn a_reading_is_a_function_of_the_seed_and_the_point() {
        let s = Sensors::new(0.0, 1e-3, 1e-2, 5).unwrap();
        assert_eq!(s.measure(1.0, 2.0, 3), s.measure(1.0, 2.0, 3));
        assert_ne!(s.measure(1.0, 2.0, 3), s.measure(1.0, 2.0, 4));
        let other = Sensors::new(0.0, 1e-3, 1e-2, 6).unwrap();
        assert_ne!(s.measure(1.0, 2.0, 3), other.measure(1.0, 2.0, 3));
        // the two draws of a point are those of the stream's words 4k..4k+3
        let mut rng = generator(5, STREAM_SENSOR, 6);
        let (zx, zv) = (next_normal(&mut rng), next_normal(&mut rng));
        assert_eq!(s.measure(1.0, 2.0, 3), (1.0 + 1e-3 * zx, 2.0 + 1e-2 * zv));
    }
}
