//! The runtime of FMI 2.0 and FMI 3.0 Co-Simulation FMUs: the project's FMI
//! C API, over a small [`Model`] trait, knowing nothing about friction. The
//! interface itself (the variable tables, the model descriptions) is the
//! `fmi-schema` crate's, on which this one builds.
//!
//! * [`model`]: the [`Model`] trait, model errors and the [`Logger`];
//! * [`values`]: the values of all variables, read and written by the model
//!   through typed handles checked against the table at compile time;
//! * [`state`]: the versioned byte format of serialized FMU states;
//! * [`instance`]: one instance with the state machine of FMI 2.0 section
//!   4.2.4, value-reference dispatch and the checks of every argument, as
//!   safe Rust (usable directly by Rust masters), and the [`Front`] trait it
//!   asks for the names and masks of the standard it serves;
//! * [`front`]: the C side both standards share: handles, the frame of
//!   every function (panic containment, the handle and state-machine
//!   checks), arrays, strings, instance creation, FMU states;
//! * [`functions`]: what a standard's table of C functions is turned into
//!   (the `Call` enum, names, masks, the exported functions, the list of
//!   names, an importer's typed pointers);
//! * [`fmi2`] and [`fmi3`]: the two fronts, each its table
//!   ([`fmi2_functions!`], [`fmi3_functions!`]) and what its standard does
//!   differently (listed once, in [`fmi3`]);
//! * [`types`]: the status both standards return.
//!
//! Modules depend one way: `model`, `values`, `state` → `instance` →
//! `front` → `fmi2`, `fmi3` (the instance knows no front).
//!
//! An FMU is a type implementing [`Model`] plus one line in a `cdylib` crate
//! per standard:
//!
//! ```ignore
//! fmi_runtime::export_fmi2!(rtoc_fmus::plant::Plant); // or export_fmi3!
//! ```
//!
//! The unsafe code of the C API is here and in the fronts; every block
//! says why it is sound. Instances share nothing: there is no global
//! mutable state, so any number of instances can live in one process and
//! run on different threads.

pub mod fmi2;
pub mod fmi3;
pub mod front;
pub mod functions;
pub mod instance;
pub mod model;
pub mod state;
pub mod types;
pub mod values;

pub use instance::{Access, Call, FmuState, Front, MachineState, Op};
pub use model::{Category, Experiment, LogTarget, Logger, Model, ModelError};
pub use types::Status;
pub use values::{BooleanVar, EnumVar, IntegerVar, RealVar, StringVar, UnknownItem, Value, Values};

/// An instance serving the C API of front `F`, FMI 2.0 unless said
/// otherwise ([`instance::Instance`]).
pub type Instance<M, F = fmi2::Fmi2> = instance::Instance<M, F>;
