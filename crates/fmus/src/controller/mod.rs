//! The `TimeOptimalController` FMU: its variable table and its model.

pub mod model;
pub mod variables;

pub use model::Controller;
