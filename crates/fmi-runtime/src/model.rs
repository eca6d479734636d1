//! The model trait, the experiment setup, model errors and the log sink.

use std::ffi::{CString, c_char, c_void};
use std::fmt;

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

pub use fmi_schema::Category;
use fmi_schema::ModelInfo;

use super::types::Status;
use super::values::Values;

/// A co-simulation model behind the FMI layer.
///
/// The layer owns the values of all variables ([`Values`]) and the state
/// machine; the model owns what it derived from the parameters (tables,
/// curves, plans) and its *memory*: what it remembers from one step to the
/// next and cannot derive again (a state, a latch, a counter).
///
/// An FMU state saved in memory (`fmi2GetFMUstate`) is a clone of the
/// values and the model, so the model must be `Clone`; derived tables that
/// never change are best shared (`Arc`) so that the clone is cheap. A
/// *serialized* FMU state holds the values and [`Model::Memory`] only.
/// Reading one back into an instance whose model was built from the same
/// parameters and experiment takes that model's copy and puts the memory
/// back ([`Model::reuse`]: the cost of a clone, the tables shared); only a
/// state of other parameters is rebuilt ([`Model::restore`]: the cost of an
/// initialisation). Either way the model must continue bit for bit as the
/// one that was saved.
pub trait Model: Clone + Send + 'static {
    /// The model's memory: everything [`initialize`](Model::initialize)
    /// cannot derive from the values and the experiment (serialized with
    /// postcard into the FMU state, see [`crate::state`]).
    type Memory: Serialize + DeserializeOwned;

    /// The variable table, enumerations, units and default experiment.
    fn info() -> &'static ModelInfo;

    /// Validates the parameters and builds the model from the current values.
    ///
    /// Called at `fmi2ExitInitializationMode`, or earlier when a calculated
    /// variable is read in initialisation mode (and again if a parameter
    /// changes after that). Each message of the error is logged verbatim and
    /// the call returns `fmi2Error`.
    fn initialize(
        values: &Values,
        experiment: &Experiment,
        log: &Logger,
    ) -> Result<Self, ModelError>;

    /// The memory now (`fmi2SerializeFMUstate`).
    fn memory(&self) -> Self::Memory;

    /// The model of a serialized FMU state (`fmi2DeSerializeFMUstate`):
    /// `values` and `experiment` are the state's, `memory` what
    /// [`memory`](Model::memory) returned when it was saved. Usually
    /// [`initialize`](Model::initialize) followed by putting the memory
    /// back; a model whose initialisation read values that may have changed
    /// since (inputs) keeps those in its memory and builds from them.
    fn restore(
        values: &Values,
        experiment: &Experiment,
        memory: Self::Memory,
        log: &Logger,
    ) -> Result<Self, ModelError>;

    /// The model of a serialized FMU state read into an instance that holds
    /// `self`, when the state's parameters (`causality="parameter"`, bit for
    /// bit) and experiment are those `self` was built from: the layer checks
    /// that, [`Values::same_parameters`]. A copy of `self` with `memory` put
    /// back, and every cache of what came before cleared, so that it
    /// continues bit for bit as [`restore`](Model::restore)'s model would;
    /// nothing derived from the parameters is built again. `Err(memory)`
    /// where `self` cannot serve (a table that depends on more than the
    /// parameters and differs): the layer then calls `restore`. The default
    /// always rebuilds.
    fn reuse(&self, values: &Values, memory: Self::Memory) -> Result<Self, Self::Memory> {
        let _ = values;
        Err(memory)
    }

    /// Computes the outputs (and other calculated variables) at `time` from
    /// the current inputs, parameters and internal state: direct feedthrough.
    ///
    /// The layer calls it when a calculated variable is read after an input
    /// changed, before each step (so that `do_step` sees outputs consistent
    /// with its inputs) and after each step. It may be called several times
    /// with different inputs at the same `time` (a master iterating), so it
    /// must not commit anything that only a step should commit.
    fn calculate_outputs(
        &mut self,
        values: &mut Values,
        time: f64,
        log: &Logger,
    ) -> Result<(), ModelError>;

    /// Advances the model over `[time, time + step]` with the inputs held.
    /// The layer then sets the time to `time + step` and calls
    /// [`calculate_outputs`](Model::calculate_outputs).
    fn do_step(
        &mut self,
        values: &mut Values,
        time: f64,
        step: f64,
        log: &Logger,
    ) -> Result<(), ModelError>;
}

/// What `fmi2SetupExperiment` told the instance (FMI 2.0 section 2.1.6).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Experiment {
    /// `startTime` (s).
    pub start_time: f64,
    /// `stopTime` (s), when defined.
    pub stop_time: Option<f64>,
    /// The relative `tolerance`, when defined.
    pub tolerance: Option<f64>,
}

impl Default for Experiment {
    fn default() -> Self {
        Self {
            start_time: 0.0,
            stop_time: None,
            tolerance: None,
        }
    }
}

/// Why a model call failed: one or more messages, each naming what is wrong.
///
/// Any `std::error::Error` converts into it, so `?` works on the core's
/// typed errors.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelError {
    messages: Vec<String>,
}

impl ModelError {
    /// An error with one message.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            messages: vec![message.into()],
        }
    }

    /// Adds a message.
    pub fn push(&mut self, message: impl Into<String>) {
        self.messages.push(message.into());
    }

    /// The messages, in order.
    pub fn messages(&self) -> &[String] {
        &self.messages
    }
}

impl<E: std::error::Error> From<E> for ModelError {
    fn from(e: E) -> Self {
        Self::new(e.to_string())
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.messages.join("; "))
    }
}

const ALL_CATEGORIES: u32 = (1 << Category::ALL.len()) - 1;

/// The categories of the messages that explain a status other than
/// `fmi2OK`: on from `fmi2Instantiate` whatever `loggingOn` says (which
/// switches the debug logging, `logEvents`), so that an error never comes
/// without its reason; `fmi2SetDebugLogging` can still switch them off.
const STATUS_CATEGORIES: u32 = (1 << Category::StatusWarning as u32)
    | (1 << Category::StatusError as u32)
    | (1 << Category::StatusFatal as u32);

/// The bit of `category` in [`Logger`]'s mask.
fn bit(category: Category) -> u32 {
    1 << category as u32
}

/// A Rust log callback: `(status, category, message)`.
pub type RustLogger = Box<dyn Fn(Status, &str, &str) + Send + Sync>;

/// Where log messages go.
pub enum LogTarget {
    /// Nowhere.
    None,
    /// The importer's `fmi2CallbackLogger` and its environment pointer.
    C {
        /// The callback (non-null): `(componentEnvironment, instanceName,
        /// status, category, format, ...)`.
        logger: unsafe extern "C" fn(
            *mut c_void,
            *const c_char,
            Status,
            *const c_char,
            *const c_char,
            ...
        ),
        /// `componentEnvironment`, passed back unchanged.
        environment: *mut c_void,
    },
    /// The importer's FMI 3.0 `fmi3LogMessageCallback` and its environment
    /// pointer (the message as data; no instance name, no format).
    Fmi3 {
        /// The callback (non-null).
        /// `(instanceEnvironment, status, category, message)`.
        logger: unsafe extern "C" fn(*mut c_void, Status, *const c_char, *const c_char),
        /// `instanceEnvironment`, passed back unchanged.
        environment: *mut c_void,
    },
    /// A Rust closure (for Rust masters and tests).
    Rust(RustLogger),
}

/// The log sink of one instance: the target, the instance name and the
/// categories enabled by `fmi2Instantiate(loggingOn)` and
/// `fmi2SetDebugLogging` (FMI 2.0 section 2.1.5).
pub struct Logger {
    target: LogTarget,
    instance_name: CString,
    enabled: u32,
}

impl Logger {
    /// A logger for instance `instance_name`: with `logging_on` every
    /// category, else the warnings and errors only (the messages that
    /// explain a status; the debug logging, `logEvents`, is off).
    pub fn new(target: LogTarget, instance_name: &str, logging_on: bool) -> Self {
        Self {
            target,
            instance_name: c_string(instance_name),
            enabled: if logging_on {
                ALL_CATEGORIES
            } else {
                STATUS_CATEGORIES
            },
        }
    }

    /// A logger that drops everything.
    pub fn silent() -> Self {
        Self::new(LogTarget::None, "", false)
    }

    /// `fmi2SetDebugLogging`: with no categories, switches all of them;
    /// otherwise the named ones. Returns the names that are not declared.
    pub fn set_categories(&mut self, on: bool, categories: &[&str]) -> Vec<String> {
        let mut unknown = Vec::new();
        let mut bits = 0;
        if categories.is_empty() {
            bits = ALL_CATEGORIES;
        }
        for name in categories {
            match Category::named(name) {
                Some(c) => bits |= bit(c),
                None => unknown.push((*name).to_string()),
            }
        }
        if on {
            self.enabled |= bits;
        } else {
            self.enabled &= !bits;
        }
        unknown
    }

    /// Whether a message of `category` would be passed on.
    pub fn enabled(&self, category: Category) -> bool {
        match category {
            // Errors are always reported while any logging is on.
            Category::StatusError | Category::StatusFatal => self.enabled != 0,
            _ => self.enabled & (bit(category) | bit(Category::All)) != 0,
        }
    }

    /// Logs an event (`logEvents`, `fmi2OK`).
    pub fn event(&self, message: &str) {
        self.log(Status::OK, Category::Events, message);
    }

    /// Logs a warning (`logStatusWarning`, `fmi2Warning`).
    pub fn warning(&self, message: &str) {
        self.log(Status::Warning, Category::StatusWarning, message);
    }

    /// Logs an error (`logStatusError`, `fmi2Error`).
    pub fn error(&self, message: &str) {
        self.log(Status::Error, Category::StatusError, message);
    }

    /// Logs a fatal error (`logStatusFatal`, `fmi2Fatal`).
    pub fn fatal(&self, message: &str) {
        self.log(Status::Fatal, Category::StatusFatal, message);
    }

    /// Passes `message` to the target if `category` is enabled.
    pub fn log(&self, status: Status, category: Category, message: &str) {
        if !self.enabled(category) {
            return;
        }
        match &self.target {
            LogTarget::None => {}
            LogTarget::Rust(f) => f(status, category.name(), message),
            LogTarget::C {
                logger,
                environment,
            } => {
                let message = c_string(message);
                // SAFETY: the importer gave this callback for this instance;
                // the message is passed as data behind a constant "%s" format,
                // never as a format string (FMI 2.0 section 2.1.5).
                unsafe {
                    logger(
                        *environment,
                        self.instance_name.as_ptr(),
                        status,
                        category.c_name().as_ptr(),
                        c"%s".as_ptr(),
                        message.as_ptr(),
                    );
                }
            }
            LogTarget::Fmi3 {
                logger,
                environment,
            } => {
                let message = c_string(message);
                // SAFETY: the importer gave this callback for this instance
                // (fmi3LogMessageCallback); both strings live across the call.
                unsafe {
                    logger(
                        *environment,
                        status,
                        category.c_name().as_ptr(),
                        message.as_ptr(),
                    );
                }
            }
        }
    }
}

/// A C string of `s`, dropping interior NULs rather than failing.
pub(crate) fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "")).unwrap_or_default()
}
