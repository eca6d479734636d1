//! A generic FMI 2.0 (and 3.0) Co-Simulation slave layer: the only unsafe
//! code of the project.
//!
//! Generic over a small [`Model`] trait and knowing nothing about friction,
//! it implements the whole C API of an FMI 2.0 Co-Simulation slave, and of
//! an FMI 3.0 one in [`fmi3`] over the same instance:
//!
//! * [`table`]: the variable table of an FMU ([`ModelInfo`]), the single source
//!   of truth from which [`xml`] writes `modelDescription.xml` and [`docs`] the
//!   parameter reference; [`description`] reads a model description back
//!   (for masters and for the tests that compare it with the table);
//! * [`values`]: the values of all variables, read and written by the model
//!   through typed handles checked against the table at compile time;
//! * [`enumeration`]: FMI Enumeration types as Rust enums ([`enumeration!`](macro@crate::enumeration));
//! * [`model`]: the [`Model`] trait, model errors and the [`Logger`];
//! * [`instance`]: one instance with the state machine of FMI 2.0 section
//!   4.2.4, value-reference dispatch and the checks of every argument, as
//!   safe Rust (usable directly by Rust masters);
//! * [`state`]: the versioned byte format of serialized FMU states;
//! * [`ffi`] and [`export_fmi2!`](crate::export_fmi2): the 34 `extern "C"`
//!   functions, pointer checks and panic containment;
//! * [`types`]: the C types;
//! * [`fmi3`]: the FMI 3.0 Co-Simulation front over the same instance,
//!   with [`export_fmi3!`](crate::export_fmi3) and its model description
//!   (the differences between the two standards are listed there, once).
//!
//! An FMU is a type implementing [`Model`] plus one line in a `cdylib` crate
//! per standard:
//!
//! ```ignore
//! fmi_layer::export_fmi2!(rtoc_fmus::plant::Plant); // or export_fmi3!
//! ```
//!
//! Instances share nothing: there is no global mutable state, so any number
//! of instances can live in one process and run on different threads.

pub mod description;
pub mod docs;
pub mod enumeration;
pub mod ffi;
pub mod fmi3;
pub mod instance;
pub mod model;
pub mod state;
pub mod table;
pub mod types;
pub mod values;
pub mod xml;

#[cfg(test)]
mod tests;

pub use enumeration::Enumeration;
pub use instance::{Call, FmuState, Front, Instance, MachineState};
pub use model::{Category, Experiment, LOG_CATEGORIES, LogTarget, Logger, Model, ModelError};
pub use table::{
    Causality, DefaultExperiment, Dependencies, EnumItem, EnumerationType, Initial, ModelInfo,
    Unit, VarType, Variability, Variable,
};
pub use types::Status;
pub use values::{BooleanVar, EnumVar, IntegerVar, RealVar, StringVar, UnknownItem, Value, Values};
pub use xml::model_description;
