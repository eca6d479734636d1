//! The state estimator of the drive chain (docs/design.md section 10): a
//! Kalman filter on position, velocity and a correction `δν` of the
//! assumed friction level, whose prediction is the chain's own model
//! ([`super::axis::Axis`]) under the commands the controller issued.
//!
//! * Prediction: the mean by the model (exact for Coulomb friction), the
//!   covariance by the model linearised along the step,
//!   `Φ = [[1, Δ, −a·g·Δ²/2], [0, 1, −a·g·Δ], [0, 0, 1]]`
//!   (`g = f(v)` the friction shape at the velocity), plus the process noise
//!   of a white acceleration (the model's error) and a slow random walk of
//!   the level correction.
//! * Correction: the position reading (variance `position_noise²`) and, if
//!   the axis has a velocity sensor, the velocity reading
//!   (`velocity_noise²`), one after the other (scalar updates).
//! * Stiction: when the model says the body rests and the readings agree
//!   with that (both within four standard deviations), the velocity is
//!   known to be exactly zero and the readings' noise cannot move it: the
//!   filter keeps `v = 0` and only refines the position. A body that has
//!   moved off shows in the readings at once, and the filter follows it.

use super::axis::{Axis, AxisState};

/// A symmetric 3×3 covariance of `(x, v, δν)`.
pub type Covariance = [[f64; 3]; 3];

/// What the filter knows about the readings and the model's error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// Variance of a position reading (m²), `> 0`.
    pub position: f64,
    /// Variance of a velocity reading (m²/s²); `None` = no velocity sensor.
    pub velocity: Option<f64>,
    /// Spectral density of the model's acceleration error (m²/s³).
    pub acceleration: f64,
    /// Spectral density of the level correction's random walk (1/s).
    pub level: f64,
}

/// The filter's estimate at one instant.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Estimate {
    /// The instant (s).
    pub time: f64,
    /// Position, velocity and applied force.
    pub state: AxisState,
    /// The correction of the assumed level (the model runs at `ν + δν`).
    pub level_correction: f64,
    /// The covariance of `(x, v, δν)`.
    pub covariance: Covariance,
}

/// The readings at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Readings {
    /// Position reading (m).
    pub position: f64,
    /// Velocity reading (m/s), if the axis has a velocity sensor.
    pub velocity: Option<f64>,
}

impl Estimate {
    /// The first estimate, from the first readings: a body with no velocity
    /// reading is assumed at rest, with a velocity variance of `(1 m/s)²`
    /// so that a motion shows within a few readings.
    pub fn first(time: f64, readings: Readings, noise: &Noise, level_variance: f64) -> Self {
        let (v, var_v) = match (readings.velocity, noise.velocity) {
            (Some(v), Some(r)) => (v, r),
            _ => (0.0, 1.0),
        };
        Self {
            time,
            state: AxisState {
                x: readings.position,
                v,
                force: 0.0,
            },
            level_correction: 0.0,
            covariance: [
                [noise.position, 0.0, 0.0],
                [0.0, var_v, 0.0],
                [0.0, 0.0, level_variance],
            ],
        }
    }
}

/// Propagates the covariance over `dt` at velocity `v` (the mean is the
/// model's): `P ← Φ·P·Φᵀ + Q`, written out for the structure of `Φ`
/// (unit diagonal, zeros below).
pub fn predict_covariance(
    p: &Covariance,
    axis: &Axis,
    v: f64,
    dt: f64,
    noise: &Noise,
) -> Covariance {
    let g = if v == 0.0 { 0.0 } else { axis.shape.f(v) };
    // Φ = [[1, dt, c], [0, 1, b], [0, 0, 1]]
    let b = -axis.a_max * g * dt;
    let c = 0.5 * b * dt;
    // A = Φ·P
    let a0 = [
        p[0][0] + dt * p[1][0] + c * p[2][0],
        p[0][1] + dt * p[1][1] + c * p[2][1],
        p[0][2] + dt * p[1][2] + c * p[2][2],
    ];
    let a1 = [p[1][1] + b * p[2][1], p[1][2] + b * p[2][2]];
    let a2 = p[2][2];
    // Φ·P·Φᵀ, symmetric
    let q = noise.acceleration;
    let p00 = a0[0] + dt * a0[1] + c * a0[2] + q * dt * dt * dt / 3.0;
    let p01 = a0[1] + b * a0[2] + q * dt * dt / 2.0;
    let p02 = a0[2];
    let p11 = a1[0] + b * a1[1] + q * dt;
    let p12 = a1[1];
    let p22 = a2 + noise.level * dt;
    [[p00, p01, p02], [p01, p11, p12], [p02, p12, p22]]
}

/// A scalar reading of component `i` with variance `r`: the mean
/// `(x, v, δν)` and the covariance corrected.
fn correct(mean: &mut [f64; 3], p: &mut Covariance, i: usize, z: f64, r: f64) {
    let s = p[i][i] + r;
    if s <= 0.0 || !s.is_finite() {
        return;
    }
    let k = [p[0][i] / s, p[1][i] / s, p[2][i] / s];
    let innovation = z - mean[i];
    for (m, ki) in mean.iter_mut().zip(k) {
        *m += ki * innovation;
    }
    let row = p[i];
    for (a, ka) in k.iter().enumerate() {
        for (b, rb) in row.iter().enumerate() {
            p[a][b] -= ka * rb;
        }
    }
}

/// The estimate after the readings at `prior.time`, from the model's
/// prediction `prior` (its covariance already propagated).
pub fn update(prior: &Estimate, readings: Readings, noise: &Noise) -> Estimate {
    let mut p = prior.covariance;
    let mut mean = [prior.state.x, prior.state.v, prior.level_correction];
    let resting = prior.state.v == 0.0
        && (readings.position - prior.state.x).abs() <= 4.0 * (p[0][0] + noise.position).sqrt()
        && match (readings.velocity, noise.velocity) {
            (Some(v), Some(r)) => v.abs() <= 4.0 * r.sqrt(),
            _ => true,
        };
    if resting {
        // the velocity is known: zero, and uncorrelated with the rest
        p[1] = [0.0; 3];
        for row in p.iter_mut() {
            row[1] = 0.0;
        }
        correct(&mut mean, &mut p, 0, readings.position, noise.position);
        mean[1] = 0.0;
    } else {
        correct(&mut mean, &mut p, 0, readings.position, noise.position);
        if let (Some(v), Some(r)) = (readings.velocity, noise.velocity) {
            correct(&mut mean, &mut p, 1, v, r);
        }
        if mean[1] == 0.0 {
            // moving by the readings: keep the body off the rest state
            mean[1] = f64::MIN_POSITIVE.copysign(readings.velocity.unwrap_or(1.0));
        }
    }
    Estimate {
        time: prior.time,
        state: AxisState {
            x: mean[0],
            v: mean[1],
            force: prior.state.force,
        },
        level_correction: mean[2],
        covariance: p,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction::FrictionShape;
    use rand_core::{Rng, SeedableRng};

    /// A standard normal draw by Box–Muller (the test needs nothing more).
    fn normal(rng: &mut impl Rng) -> f64 {
        let uniform = |r: &mut dyn FnMut() -> u64| ((r() >> 11) as f64 + 0.5) * 2f64.powi(-53);
        let u1 = uniform(&mut || rng.next_u64());
        let u2 = uniform(&mut || rng.next_u64());
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    fn noise(velocity: Option<f64>) -> Noise {
        Noise {
            position: 1e-12,
            velocity,
            acceleration: 1e-6,
            level: 1e-5,
        }
    }

    /// A body sliding under Coulomb friction at a level the model does not
    /// know (0.3 against 0.25), read through noise: the filter's velocity
    /// error is far below the readings' and its level correction finds the
    /// difference.
    #[test]
    fn the_filter_tracks_a_sliding_body_and_its_level() {
        let truth = Axis {
            a_max: 1.0,
            shape: FrictionShape::Coulomb,
            nu: 0.3,
            lag: 0.0,
            stick: 0.0,
        };
        let model = Axis { nu: 0.25, ..truth };
        for velocity_sensor in [true, false] {
            let nz = if velocity_sensor {
                noise(Some(1e-6))
            } else {
                Noise {
                    position: (1e-5f64).powi(2) / 12.0,
                    ..noise(None)
                }
            };
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
            let h = 1e-3;
            let mut body = AxisState {
                x: 0.0,
                v: 0.0,
                force: 0.0,
            };
            let mut est = Estimate::first(
                0.0,
                Readings {
                    position: 0.0,
                    velocity: Some(0.0),
                },
                &nz,
                0.01,
            );
            let mut worst: f64 = 0.0;
            for k in 1..=1500 {
                let u = 1.0;
                body = truth.advance(body, u, h);
                let m = Axis {
                    nu: model.nu + est.level_correction,
                    ..model
                };
                let mut prior = est;
                prior.state = m.advance(est.state, u, h);
                prior.time = k as f64 * h;
                prior.covariance = predict_covariance(&est.covariance, &m, est.state.v, h, &nz);
                let readings = Readings {
                    position: body.x + nz.position.sqrt() * normal(&mut rng),
                    velocity: velocity_sensor.then(|| body.v + 1e-3 * normal(&mut rng)),
                };
                est = update(&prior, readings, &nz);
                if k > 500 {
                    worst = worst.max((est.state.v - body.v).abs());
                }
            }
            assert!(
                worst < 3e-4,
                "velocity error {worst} (sensor {velocity_sensor})"
            );
            let level = model.nu + est.level_correction;
            assert!(
                (level - 0.3).abs() < 0.01,
                "level {level} (sensor {velocity_sensor})"
            );
        }
    }

    /// The written-out propagation is `Φ·P·Φᵀ + Q` by the matrix products.
    #[test]
    fn the_covariance_propagation_is_the_matrix_product() {
        let p = [[2.0, 0.3, -0.1], [0.3, 1.5, 0.2], [-0.1, 0.2, 0.7]];
        let axis = Axis {
            a_max: 1.7,
            shape: FrictionShape::Coulomb,
            nu: 0.3,
            lag: 0.0,
            stick: 0.0,
        };
        let nz = noise(Some(1e-6));
        let (v, dt) = (0.4, 0.01);
        let b = -axis.a_max * dt;
        let phi = [[1.0, dt, 0.5 * b * dt], [0.0, 1.0, b], [0.0, 0.0, 1.0]];
        let mut want = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                for k in 0..3 {
                    for l in 0..3 {
                        want[i][j] += phi[i][k] * p[k][l] * phi[j][l];
                    }
                }
            }
        }
        let q = nz.acceleration;
        want[0][0] += q * dt.powi(3) / 3.0;
        want[0][1] += q * dt * dt / 2.0;
        want[1][0] += q * dt * dt / 2.0;
        want[1][1] += q * dt;
        want[2][2] += nz.level * dt;
        let got = predict_covariance(&p, &axis, v, dt, &nz);
        for i in 0..3 {
            for j in 0..3 {
                assert!((got[i][j] - want[i][j]).abs() < 1e-15, "{i}{j}");
            }
        }
    }

    #[test]
    fn a_resting_body_keeps_zero_velocity_under_noisy_readings() {
        let nz = noise(Some(1e-6));
        let axis = Axis {
            a_max: 1.0,
            shape: FrictionShape::Coulomb,
            nu: 0.3,
            lag: 0.0,
            stick: 0.0,
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut est = Estimate::first(
            0.0,
            Readings {
                position: 0.5,
                velocity: Some(0.0),
            },
            &nz,
            0.01,
        );
        for k in 1..=1000 {
            let mut prior = est;
            prior.state = axis.advance(est.state, 0.0, 1e-3);
            prior.time = k as f64 * 1e-3;
            prior.covariance = predict_covariance(&est.covariance, &axis, 0.0, 1e-3, &nz);
            let readings = Readings {
                position: 0.5 + 1e-6 * normal(&mut rng),
                velocity: Some(1e-3 * normal(&mut rng)),
            };
            est = update(&prior, readings, &nz);
            assert_eq!(est.state.v, 0.0);
            assert!((est.state.x - 0.5).abs() < 5e-6);
        }
    }
}
