//! The Kalman filter's state of `(velocity, level)` for time-varying levels.

use serde::{Deserialize, Serialize};

/// The Kalman filter of `(velocity, level)` for time-varying levels: the
/// level an Ornstein–Uhlenbeck process with the prior's mean and variance
/// (in time for `ou`, along the path for `position`), the velocity the
/// model's, the readings with noise `σ`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub(super) struct Filter {
    /// The level's estimate has been initialised from the prior.
    pub(super) started: bool,
    /// A motion segment is running (the velocity estimate is valid).
    pub(super) moving: bool,
    pub(super) v: f64,
    pub(super) nu: f64,
    pub(super) pvv: f64,
    pub(super) pvn: f64,
    pub(super) pnn: f64,
}
