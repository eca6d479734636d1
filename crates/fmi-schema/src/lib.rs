//! The interface of an FMI Co-Simulation FMU as data, without any runtime:
//! what a model description says, written once per FMU as a table and
//! turned into the texts of both standards.
//!
//! * [`table`]: the variable table of an FMU ([`ModelInfo`]), the single
//!   source of truth, checked against the FMI rules by [`ModelInfo::check`];
//! * [`enumeration`](mod@enumeration): FMI Enumeration types as Rust enums
//!   ([`enumeration!`](macro@crate::enumeration));
//! * [`structure`]: what the writers derive from the rows, once: the
//!   outputs' dependencies, the initial unknowns, the attribute texts;
//! * [`standard`] and [`log`]: the two standards and what their texts call
//!   things (token, types, statuses in the log categories);
//! * [`xml`]: the model description writers, [`xml::fmi2`] and
//!   [`xml::fmi3`], and the helpers other XML writers use ([`xml::document`],
//!   [`xml::real`], [`xml::write_unit`]);
//! * [`guid`]: the GUID, derived from both descriptions;
//! * [`description`]: the model description reader (for masters and tests);
//! * [`docs`]: the parameter reference (Markdown and HTML);
//! * [`example`]: a small table, the example of the docs and the tests.
//!
//! Modules depend one way: `table` (with `enumeration`) ← `structure`,
//! `standard`, `log` ← `xml` ← `guid` ← `docs`; `description` stands alone.
//! The runtime (`fmi-runtime`) builds on this crate; this crate knows
//! nothing of it.
//!
//! ```
//! use fmi_schema::{Standard, example::INFO, xml};
//! assert!(INFO.check().is_empty());
//! let two = xml::model_description(&INFO, Standard::Fmi2);
//! let three = xml::model_description(&INFO, Standard::Fmi3);
//! assert!(two.contains(&format!("guid=\"{}\"", INFO.guid())));
//! assert!(three.contains(&format!("instantiationToken=\"{}\"", INFO.guid())));
//! ```

pub mod description;
pub mod docs;
pub mod enumeration;
pub mod example;
pub mod guid;
pub mod log;
pub mod standard;
pub mod structure;
pub mod table;
pub mod xml;

#[cfg(test)]
mod tests;

pub use enumeration::Enumeration;
pub use log::Category;
pub use standard::Standard;
pub use structure::Output;
pub use table::{
    Causality, DefaultExperiment, Dependencies, EnumItem, EnumerationType, Initial, ModelInfo,
    Unit, VarType, Variability, Variable,
};
