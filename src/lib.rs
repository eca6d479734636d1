//! Random time-optimal control of mechanical systems with uncertain friction.
//!
//! The method of P. Kulczycki, *Random time-optimal control for mechanical
//! systems*, as pure Rust: the friction shapes (`friction`), the densities of
//! the friction level (`density`), the switching curves, decision rules,
//! control laws, open-loop structures and the time-optimal oracle
//! (`control`), the friction processes and the exact plant (`plant`), and the
//! numerical tools they share (`numerics`). Nothing here knows about FMI: the
//! FMI 2.0 and 3.0 layer is the `fmi-schema` and `fmi-runtime` crates and the
//! two FMUs are `rtoc-fmus`.
//! Equation numbers `[n]` refer to the paper.

#![forbid(unsafe_code)]

pub mod control;
pub mod density;
pub mod error;
pub mod friction;
pub mod numerics;
pub mod plant;

pub use error::ParamError;
