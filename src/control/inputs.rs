//! What the sampled controller reads at a communication point: shared by
//! the closed loop ([`super::controller`]) and the adaptive estimate inside
//! it ([`super::adaptive`]), which both build on this and not on each other.

use serde::{Deserialize, Serialize};

/// The measured state and the target at one communication point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Inputs {
    /// `position` (m).
    pub position: f64,
    /// `velocity` (m/s).
    pub velocity: f64,
    /// `target_position` `p_f` (m).
    pub target_position: f64,
    /// `target_velocity` `w_f` (m/s).
    pub target_velocity: f64,
}
