//! Native FMI 2.0 co-simulation master for the two FMUs,
//! `TimeOptimalController` and `RandomFrictionPlant`, through the `fmi`
//! crate (the import side): it loads the `.fmu` archives, instantiates
//! them, sets parameters by name (enumerations by item name, read from the
//! model description), and runs the Gauss-Seidel closed loop of a
//! [`Scenario`] into a [`Trajectory`].
//!
//! ```no_run
//! use cosim::{Fmus, Scenario, simulate};
//!
//! let fmus = Fmus::load_default()?; // target/fmu, written by `cargo xtask build`
//! let scenario = Scenario::new("known level", 1e-3, 5.0)
//!     .both("nu_min", 0.3)
//!     .both("nu_max", 0.3)
//!     .controller("rule", "minimax_no_overshoot")
//!     .target(1.0, 0.0);
//! let run = simulate(&fmus, &scenario)?;
//! println!("arrival at {:?} s", run.arrival());
//! # Ok::<(), cosim::Error>(())
//! ```

/// The model-description reader (the FMI layer's: one reader for the
/// master and the tests).
pub use fmi_schema::description;
pub mod campaign;
mod error;
pub mod master;
pub mod messages;
pub mod scenario;
pub mod slave;
pub mod trajectory;
pub mod value;

use std::path::PathBuf;

pub use error::{Error, Result};
pub use master::{Axis, ClosedLoop, Fmus, simulate};
pub use scenario::Scenario;
pub use slave::{Fmu, Slave, State};
pub use trajectory::{Sample, Trajectory};
pub use value::Value;

/// Where the FMUs are: `$RTOC_FMU_DIR`, else `target/fmu` of the workspace
/// (`$CARGO_TARGET_DIR/fmu` when that is set), where `cargo xtask build`
/// writes them.
pub fn fmu_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("RTOC_FMU_DIR") {
        return PathBuf::from(dir);
    }
    let root = workspace_root();
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => root.join(dir).join("fmu"),
        None => root.join("target").join("fmu"),
    }
}

/// The workspace root (two levels above this crate).
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap_or_else(|_| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../.."))
}
