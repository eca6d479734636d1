//! One FMU instance: its state machine, values, model and time.
//!
//! This is the safe half of the layer: every FMI 2.0 function is a method
//! here taking Rust types, starting with the state-machine check of the
//! standard (FMI 2.0 section 4.2.4, "state machine of calling sequence from
//! master to slave"). The `extern "C"` functions in [`super::ffi`] check
//! the handle, the state machine and the pointers, contain panics and call
//! these. Rust masters and tests can use an [`Instance`] directly.

use std::ffi::CString;

use serde::{Deserialize, Serialize};

use super::model::{Experiment, Logger, Model, ModelError};
use super::table::{Causality, Initial, VarType, Variability, Variable};
use super::types::Status;
use super::values::{Value, Values};

/// The states of the FMI 2.0 Co-Simulation state machine (section 4.2.4).
///
/// `stepInProgress`, `stepFailed` and `stepCanceled` do not occur: steps are
/// synchronous (`canRunAsynchronuously="false"`) and never return `fmi2Discard`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum MachineState {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Ready for `fmi2DoStep`.
    StepComplete,
    /// After `fmi2Terminate`.
    Terminated,
    /// After a call returned `fmi2Error`: only inspection, `fmi2SetFMUstate`,
    /// `fmi2Reset` and `fmi2FreeInstance` remain.
    Error,
    /// After a call returned `fmi2Fatal` (a contained panic): only
    /// `fmi2FreeInstance` remains.
    Fatal,
}

impl MachineState {
    const fn bit(self) -> u8 {
        1 << self as u8
    }

    /// The name of the state in the messages of `front` (FMI 3.0 calls
    /// `StepComplete` `StepMode`).
    pub fn name_in(self, front: Front) -> &'static str {
        match (front, self) {
            (Front::Fmi3, _) => super::fmi3::state_name(self),
            (Front::Fmi2, MachineState::Instantiated) => "Instantiated",
            (Front::Fmi2, MachineState::InitializationMode) => "InitializationMode",
            (Front::Fmi2, MachineState::StepComplete) => "StepComplete",
            (Front::Fmi2, MachineState::Terminated) => "Terminated",
            (Front::Fmi2, MachineState::Error) => "Error",
            (Front::Fmi2, MachineState::Fatal) => "Fatal",
        }
    }
}

const INSTANTIATED: u8 = MachineState::Instantiated.bit();
const INIT: u8 = MachineState::InitializationMode.bit();
const STEP: u8 = MachineState::StepComplete.bit();
const TERMINATED: u8 = MachineState::Terminated.bit();
const ERROR: u8 = MachineState::Error.bit();
const ALL_BUT_FATAL: u8 = INSTANTIATED | INIT | STEP | TERMINATED | ERROR;

/// The FMI functions that take an instance, with the states they are allowed
/// in (the masks of FMI 2.0 section 4.2.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Call {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    /// `fmi3GetInt64` (FMI 3.0 only: the Enumerations).
    GetInt64,
    /// `fmi3SetInt64` (FMI 3.0 only: the Enumerations).
    SetInt64,
    /// A function of the FMI 3.0 header for a feature these FMUs do not
    /// have (other types, clocks, event mode, Model Exchange, ...), by its
    /// index in [`fmi3::ffi::EXPORTED_FUNCTIONS`](super::fmi3::ffi::EXPORTED_FUNCTIONS)
    /// (an index, not the name, so that a `Call` stays two bytes: every
    /// entry point passes one).
    Unsupported(u8),
}

// Every FMI call passes a `Call` along; keep it small.
const _: () = assert!(std::mem::size_of::<Call>() <= 2);

impl Call {
    /// The C name, e.g. `"fmi2DoStep"`.
    pub fn name(self) -> &'static str {
        use Call::*;
        match self {
            SetDebugLogging => "fmi2SetDebugLogging",
            FreeInstance => "fmi2FreeInstance",
            SetupExperiment => "fmi2SetupExperiment",
            EnterInitializationMode => "fmi2EnterInitializationMode",
            ExitInitializationMode => "fmi2ExitInitializationMode",
            Terminate => "fmi2Terminate",
            Reset => "fmi2Reset",
            GetReal => "fmi2GetReal",
            GetInteger => "fmi2GetInteger",
            GetBoolean => "fmi2GetBoolean",
            GetString => "fmi2GetString",
            SetReal => "fmi2SetReal",
            SetInteger => "fmi2SetInteger",
            SetBoolean => "fmi2SetBoolean",
            SetString => "fmi2SetString",
            GetFMUstate => "fmi2GetFMUstate",
            SetFMUstate => "fmi2SetFMUstate",
            FreeFMUstate => "fmi2FreeFMUstate",
            SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            SerializeFMUstate => "fmi2SerializeFMUstate",
            DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            DoStep => "fmi2DoStep",
            CancelStep => "fmi2CancelStep",
            GetStatus => "fmi2GetStatus",
            GetRealStatus => "fmi2GetRealStatus",
            GetIntegerStatus => "fmi2GetIntegerStatus",
            GetBooleanStatus => "fmi2GetBooleanStatus",
            GetStringStatus => "fmi2GetStringStatus",
            GetInt64 => "fmi3GetInt64",
            SetInt64 => "fmi3SetInt64",
            Unsupported(i) => super::fmi3::ffi::EXPORTED_FUNCTIONS[usize::from(i)],
        }
    }

    /// The C name in the standard of `front` (`fmi3GetFloat64` for [`Call::GetReal`]).
    pub fn name_in(self, front: Front) -> &'static str {
        match front {
            Front::Fmi2 => self.name(),
            Front::Fmi3 => super::fmi3::call_name(self),
        }
    }

    /// The [`Access`] kinds whose variables this call reads or writes under
    /// `front` (inlined: at every call site `self` is a constant).
    #[inline(always)]
    fn accepts(self, front: Front) -> u8 {
        use Call::*;
        let integers = match front {
            // FMI 2.0 section 2.2.7: enumerations are accessed as Integers.
            Front::Fmi2 => Access::Integer.bit() | Access::Enumeration.bit(),
            // FMI 3.0: Int32 variables by fmi3Get/SetInt32,
            // enumerations by fmi3Get/SetInt64.
            Front::Fmi3 => Access::Integer.bit(),
        };
        match self {
            GetReal | SetReal => Access::Real.bit(),
            GetInteger | SetInteger => integers,
            GetInt64 | SetInt64 => Access::Enumeration.bit(),
            GetBoolean | SetBoolean => Access::Boolean.bit(),
            GetString | SetString => Access::String.bit(),
            _ => 0,
        }
    }

    /// The states this call is allowed in.
    fn mask(self) -> u8 {
        use Call::*;
        match self {
            SetDebugLogging | FreeInstance | Reset => ALL_BUT_FATAL,
            GetFMUstate | SetFMUstate | FreeFMUstate => ALL_BUT_FATAL,
            SerializedFMUstateSize | SerializeFMUstate | DeSerializeFMUstate => ALL_BUT_FATAL,
            SetupExperiment | EnterInitializationMode => INSTANTIATED,
            ExitInitializationMode => INIT,
            Terminate | DoStep => STEP,
            GetReal | GetInteger | GetBoolean | GetString | GetInt64 => {
                INIT | STEP | TERMINATED | ERROR
            }
            SetReal | SetInteger | SetBoolean | SetString | SetInt64 => INSTANTIATED | INIT | STEP,
            // Refused with a reason in every state but fatal.
            Unsupported(_) => ALL_BUT_FATAL,
            GetDirectionalDerivative => INIT | STEP | TERMINATED | ERROR,
            SetRealInputDerivatives => INSTANTIATED | INIT | STEP,
            GetRealOutputDerivatives => STEP | TERMINATED | ERROR,
            // stepInProgress never occurs; answer in stepComplete with the reason.
            CancelStep => STEP,
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                STEP | TERMINATED
            }
        }
    }
}

/// The front whose C API an [`Instance`] serves: the names in its messages
/// and which get/set function reaches which variable type. Everything else
/// (the state machine, the checks, the values, the FMU state format) is shared;
/// the differences are listed in [`crate::fmi3`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Front {
    /// FMI 2.0 Co-Simulation.
    Fmi2,
    /// FMI 3.0 Co-Simulation.
    Fmi3,
}

/// The variable types, as the get/set families reach them ([`Call::accepts`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Access {
    Real,
    Integer,
    Enumeration,
    Boolean,
    String,
}

impl Access {
    const fn bit(self) -> u8 {
        1 << self as u8
    }
}

fn access_of(ty: &VarType) -> Access {
    match ty {
        VarType::Real { .. } => Access::Real,
        VarType::Integer { .. } => Access::Integer,
        VarType::Enumeration { .. } => Access::Enumeration,
        VarType::Boolean { .. } => Access::Boolean,
        VarType::String { .. } => Access::String,
    }
}

/// Whether `fmi2Set<Type>` may change `v` in `state` (FMI 2.0 section 4.2.4:
/// instantiated: `initial` exact/approx and inputs; initialisation mode:
/// `initial` exact and inputs; step complete: inputs and tunable parameters).
fn settable(v: &Variable, state: MachineState) -> bool {
    let input = v.causality == Causality::Input;
    match state {
        MachineState::Instantiated => {
            input || matches!(v.initial, Some(Initial::Exact | Initial::Approx))
        }
        MachineState::InitializationMode => input || v.initial == Some(Initial::Exact),
        MachineState::StepComplete => {
            input || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
        }
        _ => false,
    }
}

/// What the checks of `fmi2Get/Set<Type>` need of one variable, derived
/// once per model from its table row ([`super::table::ModelInfo::layer_view`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct VarMeta {
    /// The declared minimum, `-f64::MAX` when there is none (clipped to the
    /// finite numbers, see [`in_range`](Self::in_range)).
    min: f64,
    /// The declared maximum, `f64::MAX` when there is none.
    max: f64,
    /// [`Access::bit`] of the variable's type, tested against [`Call::accepts`]
    /// by one `and` on every get and set.
    access: u8,
    /// The [`MachineState::bit`]s of the states in which [`settable`] holds.
    settable: u8,
    /// [`Variable::is_calculated`].
    calculated: bool,
    /// `causality="parameter"`.
    parameter: bool,
}

impl VarMeta {
    pub(crate) fn of(v: &Variable) -> Self {
        use MachineState::*;
        let settable = [
            Instantiated,
            InitializationMode,
            StepComplete,
            Terminated,
            Error,
            Fatal,
        ]
        .into_iter()
        .filter(|&s| settable(v, s))
        .fold(0, |bits, s| bits | s.bit());
        let access = access_of(&v.ty).bit();
        Self {
            min: v.min.unwrap_or(f64::NEG_INFINITY).max(-f64::MAX),
            max: v.max.unwrap_or(f64::INFINITY).min(f64::MAX),
            access,
            settable,
            calculated: v.is_calculated(),
            parameter: v.causality == Causality::Parameter,
        }
    }

    /// Within the declared range: neither below a declared minimum nor above
    /// a declared maximum (NaN fails both comparisons).
    #[inline]
    fn in_range(&self, x: f64) -> bool {
        x >= self.min && x <= self.max
    }
}

/// `x.is_finite()` as one comparison, `|x| <= f64::MAX`: every value set
/// and every step is checked, and `is_finite` (and `|x| < inf`, which the
/// compiler turns into it) becomes a test of the exponent bits of about ten
/// instructions.
#[inline(always)]
fn finite(x: f64) -> bool {
    x.abs() <= f64::MAX
}

/// `"[min, max]"` of `v` as declared in the table (`-inf`/`inf` for a
/// missing side), `None` when it declares neither.
fn declared_range(v: &Variable) -> Option<String> {
    if v.min.is_none() && v.max.is_none() {
        return None;
    }
    let lo = v.min.map_or("-inf".to_string(), |m| m.to_string());
    let hi = v.max.map_or("inf".to_string(), |m| m.to_string());
    Some(format!("[{lo}, {hi}]"))
}

/// Everything a saved FMU state holds.
#[derive(Clone)]
struct Core<M> {
    state: MachineState,
    values: Values,
    model: Option<M>,
    time: f64,
    experiment: Experiment,
    /// An input or tunable parameter changed since the outputs were computed.
    outputs_stale: bool,
}

impl<M: Model> Core<M> {
    fn start() -> Self {
        Self {
            state: MachineState::Instantiated,
            values: Values::start(M::info()),
            model: None,
            time: 0.0,
            experiment: Experiment::default(),
            outputs_stale: true,
        }
    }
}

/// The serialized form of [`Core`] (borrowed for writing): the model's
/// memory instead of the model.
#[derive(Serialize)]
struct CoreRef<'a, T> {
    state: MachineState,
    values: &'a [Value],
    memory: Option<T>,
    time: f64,
    experiment: Experiment,
    outputs_stale: bool,
}

/// The serialized form of [`Core`] (owned for reading).
#[derive(Deserialize)]
struct CoreOwned<T> {
    state: MachineState,
    values: Vec<Value>,
    memory: Option<T>,
    time: f64,
    experiment: Experiment,
    outputs_stale: bool,
}

/// A saved FMU state (`fmi2GetFMUstate`): a copy of the whole instance but
/// its logger (the model's derived tables shared, when the model shares them).
#[derive(Clone)]
pub struct FmuState<M: Model> {
    core: Core<M>,
}

impl<M: Model> FmuState<M> {
    /// The machine state it holds.
    pub fn machine_state(&self) -> MachineState {
        self.core.state
    }

    /// The time it holds.
    pub fn time(&self) -> f64 {
        self.core.time
    }

    /// The serialized bytes (FMI 2.0 section 2.1.8), see [`super::state`]:
    /// the values, the model's [`Model::Memory`], the machine state, the
    /// time and the experiment.
    pub fn to_bytes(&self) -> Vec<u8> {
        let c = &self.core;
        let values = c.values.to_slots();
        let repr = CoreRef {
            state: c.state,
            values: &values,
            memory: c.model.as_ref().map(M::memory),
            time: c.time,
            experiment: c.experiment,
            outputs_stale: c.outputs_stale,
        };
        let payload = postcard::to_allocvec(&repr)
            .expect("postcard serialization of an FMU state cannot fail");
        super::state::encode(M::info().guid(), &payload)
    }

    /// Reads bytes written by [`to_bytes`](Self::to_bytes), rejecting foreign
    /// or corrupt ones with a message, and rebuilds the model from the
    /// values and its memory ([`Model::restore`], logging to `log`).
    pub fn from_bytes(bytes: &[u8], log: &Logger) -> Result<Self, String> {
        let payload = super::state::decode(M::info().guid(), bytes)?;
        let repr: CoreOwned<M::Memory> =
            postcard::from_bytes(payload).map_err(|e| format!("corrupt FMU state: {e}"))?;
        let values = Values::from_slots(M::info(), repr.values)
            .map_err(|e| format!("corrupt FMU state: {e}"))?;
        let model = match repr.memory {
            None => None,
            Some(memory) => Some(
                M::restore(&values, &repr.experiment, memory, log)
                    .map_err(|e| format!("cannot rebuild the model of the FMU state: {e}"))?,
            ),
        };
        let core = Core {
            state: repr.state,
            values,
            model,
            time: repr.time,
            experiment: repr.experiment,
            outputs_stale: repr.outputs_stale,
        };
        Ok(Self { core })
    }
}

/// One FMU instance.
pub struct Instance<M: Model> {
    front: Front,
    log: Logger,
    core: Core<M>,
    /// `M::info().layer_view()`, looked up once.
    meta: &'static [VarMeta],
    /// Strings handed out by `fmi2GetString`, valid until its next call.
    pub(crate) strings: Vec<CString>,
}

impl<M: Model> Instance<M> {
    /// `fmi2Instantiate` (FMI 2.0 section 2.1.6) for Co-Simulation: checks
    /// the GUID against the model description. On failure the reason is
    /// logged and returned.
    pub fn new(guid: &str, log: Logger) -> Result<Self, String> {
        Self::with_front(Front::Fmi2, guid, log)
    }

    /// An instance serving the C API of `front`: `fmi2Instantiate` with the
    /// GUID or `fmi3InstantiateCoSimulation` with the instantiation token
    /// (the same string, [`ModelInfo::guid`](super::table::ModelInfo::guid)).
    pub fn with_front(front: Front, guid: &str, log: Logger) -> Result<Self, String> {
        let expected = M::info().guid();
        if guid != expected {
            let (call, what) = match front {
                Front::Fmi2 => ("fmi2Instantiate", "GUID"),
                Front::Fmi3 => ("fmi3InstantiateCoSimulation", "instantiationToken"),
            };
            let msg = format!(
                "{call}: {what} {guid} does not match the {what} {expected} of {} in this binary: the model description and the shared library come from different builds",
                M::info().model_identifier
            );
            log.error(&msg);
            return Err(msg);
        }
        Ok(Self {
            front,
            log,
            core: Core::start(),
            meta: M::info().layer_view(),
            strings: Vec::new(),
        })
    }

    /// The front whose C API this instance serves.
    pub fn front(&self) -> Front {
        self.front
    }

    /// The current state of the state machine.
    pub fn machine_state(&self) -> MachineState {
        self.core.state
    }

    /// The current simulation time (s).
    pub fn time(&self) -> f64 {
        self.core.time
    }

    /// The current values (read-only).
    pub fn values(&self) -> &Values {
        &self.core.values
    }

    /// The model, once built.
    pub fn model(&self) -> Option<&M> {
        self.core.model.as_ref()
    }

    /// The logger.
    pub fn logger(&self) -> &Logger {
        &self.log
    }

    /// Checks the state machine for `call`.
    #[inline]
    fn enter(&mut self, call: Call) -> Result<(), Status> {
        if call.mask() & self.core.state.bit() != 0 {
            return Ok(());
        }
        Err(self.not_allowed(call))
    }

    #[cold]
    #[inline(never)]
    fn not_allowed(&mut self, call: Call) -> Status {
        let state = self.core.state.name_in(self.front);
        self.fail(call, &format!("not allowed in state {state}"))
    }

    /// Logs `"<call>: <message>"` as an error and moves to the Error state
    /// (FMI 2.0 section 2.1.3: after `fmi2Error` the instance cannot go on).
    fn fail(&mut self, call: Call, message: &str) -> Status {
        self.log
            .error(&format!("{}: {message}", call.name_in(self.front)));
        if self.core.state != MachineState::Fatal {
            self.core.state = MachineState::Error;
        }
        Status::Error
    }

    /// Logs the model's messages verbatim and fails `call`.
    #[cold]
    #[inline(never)]
    fn model_failed(&mut self, call: Call, error: ModelError) -> Status {
        for m in error.messages() {
            self.log.error(m);
        }
        let n = error.messages().len();
        self.fail(call, &format!("the model reported {n} error(s), see above"))
    }

    /// Marks the instance fatally broken (a contained panic).
    pub(crate) fn fatal(&mut self, call: Call, message: &str) -> Status {
        self.log
            .fatal(&format!("{}: {message}", call.name_in(self.front)));
        self.core.state = MachineState::Fatal;
        Status::Fatal
    }

    /// Logs a "not supported" error for an optional feature the model
    /// description declares absent.
    pub fn unsupported(&mut self, call: Call, what: &str) -> Status {
        if let Err(s) = self.enter(call) {
            return s;
        }
        self.fail(
            call,
            &format!("{what} not supported (see the capability flags in modelDescription.xml)"),
        )
    }

    /// Builds the model if needed and recomputes stale outputs. Only in
    /// initialisation mode and step complete; elsewhere the stored values stand.
    #[inline]
    fn refresh(&mut self, call: Call) -> Result<(), Status> {
        if !matches!(
            self.core.state,
            MachineState::InitializationMode | MachineState::StepComplete
        ) {
            return Ok(());
        }
        let core = &mut self.core;
        let Some(model) = core.model.as_mut() else {
            return self.build(call);
        };
        if core.outputs_stale {
            if let Err(e) = model.calculate_outputs(&mut core.values, core.time, &self.log) {
                return Err(self.model_failed(call, e));
            }
            core.outputs_stale = false;
        }
        Ok(())
    }

    /// [`refresh`](Self::refresh) without a model: builds it and computes
    /// the outputs. Kept out of line: it runs once per initialisation, and
    /// inlined it would make every get and step reserve its stack frame.
    #[inline(never)]
    fn build(&mut self, call: Call) -> Result<(), Status> {
        let core = &mut self.core;
        match M::initialize(&core.values, &core.experiment, &self.log) {
            Ok(m) => core.model = Some(m),
            Err(e) => return Err(self.model_failed(call, e)),
        }
        core.outputs_stale = true;
        self.refresh(call)
    }

    /// `fmi2SetDebugLogging`. Unknown categories give `fmi2Warning`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Status {
        if let Err(s) = self.enter(Call::SetDebugLogging) {
            return s;
        }
        let unknown = self.log.set_categories(on, categories);
        if unknown.is_empty() {
            return Status::OK;
        }
        let declared: Vec<&str> = super::model::LOG_CATEGORIES
            .iter()
            .map(|c| c.name)
            .collect();
        self.log.warning(&format!(
            "{}: unknown log categor{} {} ignored; declared: {}",
            Call::SetDebugLogging.name_in(self.front),
            if unknown.len() == 1 { "y" } else { "ies" },
            unknown.join(", "),
            declared.join(", ")
        ));
        Status::Warning
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Status {
        let call = Call::SetupExperiment;
        if let Err(s) = self.enter(call) {
            return s;
        }
        if let Some(t) = tolerance
            && !(t.is_finite() && t > 0.0)
        {
            return self.fail(call, &format!("tolerance = {t}: must be finite and > 0"));
        }
        if !start_time.is_finite() {
            return self.fail(call, &format!("startTime = {start_time}: must be finite"));
        }
        if let Some(stop) = stop_time
            && !(stop.is_finite() && stop >= start_time)
        {
            return self.fail(
                call,
                &format!("stopTime = {stop}: must be finite and >= startTime = {start_time}"),
            );
        }
        self.core.experiment = Experiment {
            start_time,
            stop_time,
            tolerance,
        };
        self.core.time = start_time;
        Status::OK
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Status {
        if let Err(s) = self.enter(Call::EnterInitializationMode) {
            return s;
        }
        self.core.state = MachineState::InitializationMode;
        self.core.time = self.core.experiment.start_time;
        Status::OK
    }

    /// `fmi2ExitInitializationMode`: validates the parameters (builds the
    /// model) and computes the outputs.
    pub fn exit_initialization_mode(&mut self) -> Status {
        let call = Call::ExitInitializationMode;
        if let Err(s) = self.enter(call) {
            return s;
        }
        if let Err(s) = self.refresh(call) {
            return s;
        }
        self.core.state = MachineState::StepComplete;
        Status::OK
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Status {
        if let Err(s) = self.enter(Call::Terminate) {
            return s;
        }
        self.core.state = MachineState::Terminated;
        Status::OK
    }

    /// `fmi2Reset`: back to Instantiated with all start values (FMI 2.0
    /// section 2.1.6); the logging settings stay.
    pub fn reset(&mut self) -> Status {
        if let Err(s) = self.enter(Call::Reset) {
            return s;
        }
        self.core = Core::start();
        self.strings.clear();
        Status::OK
    }

    /// Common checks of the `fmi2Get<Type>` functions; refreshes the outputs
    /// when a calculated variable is read.
    ///
    /// `accepts` is `call.accepts(self.front)`, computed by the caller,
    /// where `call` is a constant (this function may stay out of line).
    #[inline]
    fn prepare_get(&mut self, call: Call, accepts: u8, vrs: &[u32]) -> Result<(), Status> {
        self.enter(call)?;
        let mut calculated = false;
        for &vr in vrs {
            match self.meta.get(vr as usize) {
                Some(m) if m.access & accepts != 0 => calculated |= m.calculated,
                _ => return Err(self.not_gettable(call, vr)),
            }
        }
        if calculated {
            self.refresh(call)?;
        }
        Ok(())
    }

    /// The error of [`prepare_get`](Self::prepare_get) for `vr`.
    #[cold]
    #[inline(never)]
    fn not_gettable(&mut self, call: Call, vr: u32) -> Status {
        match self.lookup(call, vr) {
            Err(status) => status,
            Ok(_) => unreachable!("vr {vr} passed the checks of {}", call.name()),
        }
    }

    #[cold]
    fn lookup(&mut self, call: Call, vr: u32) -> Result<&'static Variable, Status> {
        let Some(v) = M::info().variable(vr) else {
            return Err(self.fail(call, &format!("unknown value reference {vr}")));
        };
        if access_of(&v.ty).bit() & call.accepts(self.front) == 0 {
            let msg = match self.front {
                Front::Fmi2 => format!(
                    "variable `{}` (value reference {vr}) is {}, not {}",
                    v.name,
                    v.ty.name(),
                    call.name()
                        .trim_start_matches("fmi2Get")
                        .trim_start_matches("fmi2Set")
                ),
                Front::Fmi3 => super::fmi3::wrong_type(call, v, vr),
            };
            return Err(self.fail(call, &msg));
        }
        Ok(v)
    }

    /// Common checks of the `fmi2Set<Type>` functions: known, right type,
    /// settable now; `accepts` as for [`prepare_get`](Self::prepare_get).
    #[inline]
    fn prepare_set(&mut self, call: Call, accepts: u8, vrs: &[u32]) -> Result<(), Status> {
        self.enter(call)?;
        let state = self.core.state.bit();
        for &vr in vrs {
            match self.meta.get(vr as usize) {
                Some(m) if m.access & accepts != 0 && m.settable & state != 0 => {}
                _ => return Err(self.not_settable(call, vr)),
            }
        }
        Ok(())
    }

    /// The error of [`prepare_set`](Self::prepare_set) for `vr`.
    #[cold]
    #[inline(never)]
    fn not_settable(&mut self, call: Call, vr: u32) -> Status {
        match self.lookup(call, vr) {
            Err(status) => status,
            Ok(v) => {
                debug_assert!(!settable(v, self.core.state));
                let msg = format!(
                    "variable `{}` (causality {}, variability {}) cannot be set in state {}",
                    v.name,
                    v.causality.as_str(),
                    v.variability.as_str(),
                    self.core.state.name_in(self.front)
                );
                self.fail(call, &msg)
            }
        }
    }

    /// Whether a parameter is among `vrs` (all known).
    fn any_parameter(&self, vrs: &[u32]) -> bool {
        vrs.iter().any(|&vr| self.meta[vr as usize].parameter)
    }

    /// What a successful set changes: a parameter set before the end of
    /// initialisation invalidates the model; anything invalidates the outputs.
    #[inline(always)]
    fn after_set(&mut self, parameter: bool) {
        let before_step = matches!(
            self.core.state,
            MachineState::Instantiated | MachineState::InitializationMode
        );
        if before_step && parameter {
            self.core.model = None;
        }
        self.core.outputs_stale = true;
    }

    /// `shown` is only formatted when the value is out of range (the hot path
    /// of `fmi2SetReal` must not format numbers).
    #[inline]
    fn check_range(
        &mut self,
        call: Call,
        vr: u32,
        x: f64,
        shown: &dyn std::fmt::Display,
    ) -> Result<(), Status> {
        if self.meta[vr as usize].in_range(x) {
            return Ok(());
        }
        Err(self.out_of_range(call, vr, shown))
    }

    #[cold]
    fn out_of_range(&mut self, call: Call, vr: u32, shown: &dyn std::fmt::Display) -> Status {
        let v = &M::info().variables[vr as usize];
        self.fail(
            call,
            &format!(
                "`{}` = {shown}: outside the allowed range {}",
                v.name,
                declared_range(v).expect("a bound is declared")
            ),
        )
    }

    #[cold]
    fn not_finite(&mut self, call: Call, vr: u32, x: f64) -> Status {
        let v = &M::info().variables[vr as usize];
        // Name the declared range too, so that the message says what
        // is allowed, not only what is not (docs/design.md section 6).
        let range = declared_range(v)
            .map(|r| format!(" in the allowed range {r}"))
            .unwrap_or_default();
        self.fail(
            call,
            &format!("`{}` = {x}: must be a finite number{range}", v.name),
        )
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        assert_eq!(vrs.len(), out.len());
        if let Err(s) = self.prepare_get(Call::GetReal, Call::GetReal.accepts(self.front), vrs) {
            return s;
        }
        self.core.values.get_reals(vrs, out);
        Status::OK
    }

    /// `fmi2GetInteger` (Integers and Enumerations); `fmi3GetInt32` (Integers).
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        self.get_integers(Call::GetInteger, vrs, out)
    }

    /// `fmi3GetInt64` (Enumerations, whose items are numbered as `i32`s).
    pub fn get_enumeration(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        self.get_integers(Call::GetInt64, vrs, out)
    }

    #[inline]
    fn get_integers(&mut self, call: Call, vrs: &[u32], out: &mut [i32]) -> Status {
        assert_eq!(vrs.len(), out.len());
        if let Err(s) = self.prepare_get(call, call.accepts(self.front), vrs) {
            return s;
        }
        for (&vr, o) in vrs.iter().zip(out) {
            if let Some(x) = self.core.values.integer_of(vr) {
                *o = x;
            }
        }
        Status::OK
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Status {
        assert_eq!(vrs.len(), out.len());
        if let Err(s) =
            self.prepare_get(Call::GetBoolean, Call::GetBoolean.accepts(self.front), vrs)
        {
            return s;
        }
        for (&vr, o) in vrs.iter().zip(out) {
            if let Some(x) = self.core.values.boolean_of(vr) {
                *o = x;
            }
        }
        Status::OK
    }

    /// `fmi2GetString`.
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [String]) -> Status {
        assert_eq!(vrs.len(), out.len());
        if let Err(s) = self.prepare_get(Call::GetString, Call::GetString.accepts(self.front), vrs)
        {
            return s;
        }
        for (&vr, o) in vrs.iter().zip(out) {
            if let Some(x) = self.core.values.string_of(vr) {
                x.clone_into(o);
            }
        }
        Status::OK
    }

    /// `fmi2SetReal`: all values are checked (settable, finite, in range)
    /// before any is set, in one pass with one look-up of each variable's
    /// [`VarMeta`]. The declared range is clipped to the finite numbers, so
    /// being in range implies being finite.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        assert_eq!(vrs.len(), values.len());
        let call = Call::SetReal;
        if let Err(s) = self.enter(call) {
            return s;
        }
        let (accepts, state) = (call.accepts(self.front), self.core.state.bit());
        let mut parameter = false;
        for (&vr, &x) in vrs.iter().zip(values) {
            match self.meta.get(vr as usize) {
                Some(m) if m.access & accepts != 0 && m.settable & state != 0 && m.in_range(x) => {
                    parameter |= m.parameter
                }
                _ => return self.refused_reals(vrs, values),
            }
        }
        self.core.values.put_reals(vrs, values);
        self.after_set(parameter);
        Status::OK
    }

    /// The error of [`set_real`](Self::set_real), found as the checks are
    /// specified: the first variable that cannot be set at all, else the
    /// first value that is not finite or out of its range.
    #[cold]
    #[inline(never)]
    fn refused_reals(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        let call = Call::SetReal;
        if let Err(s) = self.prepare_set(call, call.accepts(self.front), vrs) {
            return s;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            if !finite(x) {
                return self.not_finite(call, vr, x);
            }
            if let Err(s) = self.check_range(call, vr, x, &x) {
                return s;
            }
        }
        unreachable!("{} passed its checks", call.name())
    }

    /// `fmi2SetInteger` (Integers and Enumerations: the value must be an
    /// item); `fmi3SetInt32` (Integers).
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        self.set_integers(Call::SetInteger, vrs, values)
    }

    /// `fmi3SetInt64` (Enumerations: the value must be an item).
    pub fn set_enumeration(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        self.set_integers(Call::SetInt64, vrs, values)
    }

    #[inline]
    fn set_integers(&mut self, call: Call, vrs: &[u32], values: &[i32]) -> Status {
        assert_eq!(vrs.len(), values.len());
        if let Err(s) = self.prepare_set(call, call.accepts(self.front), vrs) {
            return s;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = &M::info().variables[vr as usize];
            if let VarType::Enumeration { type_name, .. } = v.ty {
                let e = M::info().enumeration(type_name).expect("checked table");
                if e.item(x).is_none() {
                    let msg = format!(
                        "`{}` = {x} is not an item of `{type_name}`: allowed {}",
                        v.name,
                        e.allowed()
                    );
                    return self.fail(call, &msg);
                }
            } else if let Err(s) = self.check_range(call, vr, f64::from(x), &x) {
                return s;
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            self.core.values.put_integer(vr, x);
        }
        self.after_set(self.any_parameter(vrs));
        Status::OK
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Status {
        assert_eq!(vrs.len(), values.len());
        if let Err(s) =
            self.prepare_set(Call::SetBoolean, Call::SetBoolean.accepts(self.front), vrs)
        {
            return s;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            self.core.values.put_boolean(vr, x);
        }
        self.after_set(self.any_parameter(vrs));
        Status::OK
    }

    /// `fmi2SetString` (the strings are copied).
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Status {
        assert_eq!(vrs.len(), values.len());
        if let Err(s) = self.prepare_set(Call::SetString, Call::SetString.accepts(self.front), vrs)
        {
            return s;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            self.core.values.put_string(vr, x);
        }
        self.after_set(self.any_parameter(vrs));
        Status::OK
    }

    /// `fmi2DoStep` (FMI 2.0 section 4.2.2): advances from
    /// `current_communication_point` by `step`. The new time is
    /// `current_communication_point + step`, never an accumulated sum.
    pub fn do_step(&mut self, current_communication_point: f64, step: f64) -> Status {
        let call = Call::DoStep;
        if let Err(s) = self.enter(call) {
            return s;
        }
        let (t, h) = (current_communication_point, step);
        // `h > 0 && finite(h)`: a positive `h` is its own magnitude.
        if !(h > 0.0 && h <= f64::MAX) {
            return self.bad_step_size(h);
        }
        if !finite(t) {
            return self.bad_communication_point(t);
        }
        // FMI 2.0 section 2.1.6: computing past a defined stopTime is an error.
        if let Some(stop) = self.core.experiment.stop_time
            && t + h > stop + 1e-9 * stop.abs().max(1.0)
        {
            return self.past_stop_time(t, h, stop);
        }
        let mut status = Status::OK;
        let now = self.core.time;
        if (t - now).abs() > 1e-9 * now.abs().max(1.0) {
            self.time_differs(t, now);
            status = Status::Warning;
        }
        if let Err(s) = self.refresh(call) {
            return s;
        }
        let core = &mut self.core;
        let model = core
            .model
            .as_mut()
            .expect("built at fmi2ExitInitializationMode");
        if let Err(e) = model.do_step(&mut core.values, t, h, &self.log) {
            return self.model_failed(call, e);
        }
        core.time = t + h;
        // The outputs at the new time are computed when they are read: a
        // master sets new inputs first, so computing them now would be
        // wasted work (and the model would be evaluated twice per step).
        core.outputs_stale = true;
        status
    }

    // The messages of `fmi2DoStep`, out of line: they take only numbers, so
    // that the step keeps nothing for formatting them.

    #[cold]
    #[inline(never)]
    fn bad_step_size(&mut self, h: f64) -> Status {
        let msg = format!("communicationStepSize = {h}: must be finite and > 0");
        self.fail(Call::DoStep, &msg)
    }

    #[cold]
    #[inline(never)]
    fn bad_communication_point(&mut self, t: f64) -> Status {
        let msg = format!("currentCommunicationPoint = {t}: must be finite");
        self.fail(Call::DoStep, &msg)
    }

    #[cold]
    #[inline(never)]
    fn past_stop_time(&mut self, t: f64, h: f64, stop: f64) -> Status {
        let msg = format!("a step from {t} by {h} goes past stopTime = {stop}");
        self.fail(Call::DoStep, &msg)
    }

    #[cold]
    #[inline(never)]
    fn time_differs(&self, t: f64, now: f64) {
        self.log.warning(&format!(
            "{}: currentCommunicationPoint = {t} differs from the instance's time {now}; stepping from {t}",
            Call::DoStep.name_in(self.front)
        ));
    }

    /// `fmi2GetFMUstate`: a copy of the whole instance.
    pub fn get_fmu_state(&mut self) -> Result<FmuState<M>, Status> {
        self.enter(Call::GetFMUstate)?;
        Ok(FmuState {
            core: self.core.clone(),
        })
    }

    /// `fmi2GetFMUstate` into an existing state object.
    pub fn get_fmu_state_into(&mut self, state: &mut FmuState<M>) -> Status {
        if let Err(s) = self.enter(Call::GetFMUstate) {
            return s;
        }
        state.core.clone_from(&self.core);
        Status::OK
    }

    /// `fmi2SetFMUstate`: restores everything, including the machine state and time.
    pub fn set_fmu_state(&mut self, state: &FmuState<M>) -> Status {
        if let Err(s) = self.enter(Call::SetFMUstate) {
            return s;
        }
        self.core.clone_from(&state.core);
        Status::OK
    }

    /// The state-machine check of `call` (its mask, FMI 2.0 section 4.2.4):
    /// `fmi2OK` when it is allowed now, else the error, logged. The C layer
    /// makes it first in every call; the methods here make it too, for Rust
    /// masters.
    pub fn allow(&mut self, call: Call) -> Status {
        match self.enter(call) {
            Ok(()) => Status::OK,
            Err(s) => s,
        }
    }

    /// `fmi2DeSerializeFMUstate`.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState<M>, Status> {
        let call = Call::DeSerializeFMUstate;
        self.enter(call)?;
        FmuState::from_bytes(bytes, &self.log).map_err(|e| self.fail(call, &e))
    }

    /// Fails `call` with `message` (for argument errors found by the C layer).
    pub fn reject(&mut self, call: Call, message: &str) -> Status {
        self.fail(call, message)
    }

    /// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` is the time; other kinds `fmi2Discard`.
    pub fn last_successful_time(&mut self) -> Result<f64, Status> {
        self.enter(Call::GetRealStatus)?;
        Ok(self.core.time)
    }
}
