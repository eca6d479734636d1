//! Errors of the master: every message names the FMU, the variable or the
//! FMI function involved, so a failed run says what to fix.

use std::fmt;
use std::path::PathBuf;

/// What went wrong.
#[derive(Debug)]
pub enum Error {
    /// An `.fmu` file is not where the master looks for it.
    Missing(PathBuf),
    /// The `fmi` crate could not unpack or load an FMU.
    Load {
        /// The `.fmu` file.
        path: PathBuf,
        /// The `fmi` crate's reason.
        message: String,
    },
    /// `modelDescription.xml` could not be read.
    Description {
        /// The FMU.
        fmu: String,
        /// The reader's reason.
        message: String,
    },
    /// No variable of that name.
    UnknownVariable {
        /// The FMU.
        fmu: String,
        /// The name asked for.
        name: String,
    },
    /// A value of the wrong type for the variable.
    WrongType {
        /// The FMU.
        fmu: String,
        /// The variable.
        name: String,
        /// Its type.
        expected: String,
        /// The type of the value given.
        got: String,
    },
    /// An enumeration item that the variable's type does not declare.
    UnknownItem {
        /// The FMU.
        fmu: String,
        /// The variable.
        name: String,
        /// The item given.
        item: String,
        /// The items of its type.
        items: Vec<String>,
    },
    /// An FMI call returned `fmi2Discard`, `fmi2Error` or `fmi2Fatal`.
    Call {
        /// The instance.
        instance: String,
        /// The FMI function.
        function: &'static str,
        /// The status it returned.
        status: String,
    },
    /// A scenario that cannot be run.
    Scenario(String),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Missing(path) => write!(
                f,
                "{} not found: run `cargo xtask build` first",
                path.display()
            ),
            Self::Load { path, message } => write!(f, "cannot load {}: {message}", path.display()),
            Self::Description { fmu, message } => {
                write!(f, "{fmu}: cannot read modelDescription.xml: {message}")
            }
            Self::UnknownVariable { fmu, name } => write!(f, "{fmu} has no variable `{name}`"),
            Self::WrongType {
                fmu,
                name,
                expected,
                got,
            } => write!(f, "{fmu}.{name} is {expected}; got {got}"),
            Self::UnknownItem {
                fmu,
                name,
                item,
                items,
            } => write!(
                f,
                "{fmu}.{name}: no item `{item}` (items: {})",
                items.join(", ")
            ),
            Self::Call {
                instance,
                function,
                status,
            } => write!(f, "{instance}: {function} returned {status}"),
            Self::Scenario(message) => write!(f, "scenario: {message}"),
        }
    }
}

impl std::error::Error for Error {}

/// Results of the master.
pub type Result<T> = std::result::Result<T, Error>;
