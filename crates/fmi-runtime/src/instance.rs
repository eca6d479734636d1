//! One FMU instance: its state machine, values, model and time, and what
//! it needs of the C front it serves ([`Front`]).
//!
//! This is the safe half of the runtime: every operation of the instance
//! ([`Op`]) is a method here taking Rust types, starting with the
//! state-machine check of the standard (FMI 2.0 section 4.2.4, "state
//! machine of calling sequence from master to slave"; FMI 3.0 section 3.2
//! has the same states for Co-Simulation without event mode). The mask of
//! each check, the names in the messages and which get or set reaches which
//! variable type are the front's, from its table of C functions
//! ([`crate::fmi2`], [`crate::fmi3`]); the instance knows no standard. The
//! `extern "C"` functions check the handle, the state machine and the
//! pointers, contain panics and call these ([`crate::front`]). Rust masters
//! and tests can use an [`Instance`] directly.

use std::ffi::CString;

use fmi_schema::{Category, Causality, Initial, Standard, VarType, Variability, Variable};
use serde::{Deserialize, Serialize};

use super::model::{Experiment, Logger, Model, ModelError};
use super::types::Status;
use super::values::{Value, Values};

/// The states of the Co-Simulation state machine (FMI 2.0 section 4.2.4).
///
/// `stepInProgress`, `stepFailed` and `stepCanceled` do not occur: steps are
/// synchronous (`canRunAsynchronuously="false"`) and never return `fmi2Discard`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum MachineState {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Ready for `fmi2DoStep` (FMI 3.0: `StepMode`).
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
    /// Every state.
    pub const ALL: [MachineState; 6] = [
        MachineState::Instantiated,
        MachineState::InitializationMode,
        MachineState::StepComplete,
        MachineState::Terminated,
        MachineState::Error,
        MachineState::Fatal,
    ];

    /// The state's bit in a [`mask`].
    pub const fn bit(self) -> u8 {
        1 << self as u8
    }
}

/// The masks of the function tables: the states a function is allowed in.
pub mod mask {
    use super::MachineState;

    /// `Instantiated`.
    pub const INSTANTIATED: u8 = MachineState::Instantiated.bit();
    /// `InitializationMode`.
    pub const INIT: u8 = MachineState::InitializationMode.bit();
    /// `StepComplete` (`StepMode`).
    pub const STEP: u8 = MachineState::StepComplete.bit();
    /// `Terminated`.
    pub const TERMINATED: u8 = MachineState::Terminated.bit();
    /// `Error`.
    pub const ERROR: u8 = MachineState::Error.bit();
    /// Every state but `Fatal`.
    pub const ALL_BUT_FATAL: u8 = INSTANTIATED | INIT | STEP | TERMINATED | ERROR;
    /// None: a function that takes no instance (never checked).
    pub const NONE: u8 = 0;
}

/// What an instance does, whatever a standard calls it: the operations of
/// its methods. Each front's table says which of its C functions serves
/// each operation ([`Front::call`]), and so the mask and the name an
/// operation's check and messages use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Op {
    /// [`Instance::set_debug_logging`].
    SetDebugLogging,
    /// [`Instance::setup_experiment`].
    SetupExperiment,
    /// [`Instance::enter_initialization_mode`].
    EnterInitializationMode,
    /// [`Instance::exit_initialization_mode`].
    ExitInitializationMode,
    /// [`Instance::terminate`].
    Terminate,
    /// [`Instance::reset`].
    Reset,
    /// [`Instance::get_real`].
    GetReal,
    /// [`Instance::get_integer`].
    GetInteger,
    /// [`Instance::get_enumeration`].
    GetEnumeration,
    /// [`Instance::get_boolean`].
    GetBoolean,
    /// [`Instance::get_string`].
    GetString,
    /// [`Instance::set_real`].
    SetReal,
    /// [`Instance::set_integer`].
    SetInteger,
    /// [`Instance::set_enumeration`].
    SetEnumeration,
    /// [`Instance::set_boolean`].
    SetBoolean,
    /// [`Instance::set_string`].
    SetString,
    /// [`Instance::do_step`].
    DoStep,
    /// [`Instance::get_fmu_state`].
    GetFmuState,
    /// [`Instance::set_fmu_state`].
    SetFmuState,
    /// [`Instance::deserialize_fmu_state`].
    DeserializeFmuState,
}

/// The variable types, as the get/set functions reach them ([`Call::reaches`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    /// Real (`Float64`).
    Real,
    /// Integer (`Int32`).
    Integer,
    /// Enumeration.
    Enumeration,
    /// Boolean.
    Boolean,
    /// String.
    String,
}

impl Access {
    /// The type's bit in [`Call::reaches`].
    pub const fn bit(self) -> u8 {
        1 << self as u8
    }

    /// The access of a variable of type `ty`.
    pub fn of(ty: &VarType) -> Access {
        match ty {
            VarType::Real { .. } => Access::Real,
            VarType::Integer { .. } => Access::Integer,
            VarType::Enumeration { .. } => Access::Enumeration,
            VarType::Boolean { .. } => Access::Boolean,
            VarType::String { .. } => Access::String,
        }
    }
}

/// A C function of a front, as its table declares it (implemented by the
/// table's generated `Call` enum): its name, the states it is allowed in,
/// the variable types it reads or writes.
pub trait Call: Copy + Eq + std::fmt::Debug + 'static {
    /// The C name, e.g. `"fmi2DoStep"`.
    fn name(self) -> &'static str;
    /// The [`MachineState::bit`]s of the states it is allowed in.
    fn mask(self) -> u8;
    /// The [`Access::bit`]s of the types its variables may have (0 for a
    /// function that reads or writes no variable).
    fn reaches(self) -> u8;
}

/// A standard's C API in front of the instance: what the instance's checks
/// and messages need of it. Implemented by [`crate::fmi2::Fmi2`] and
/// [`crate::fmi3::Fmi3`], each from its table of C functions; everything
/// else (the state machine, the checks, the values, the FMU state format)
/// is the instance's, shared.
pub trait Front: Copy + Send + Sync + 'static {
    /// The standard's C functions.
    type Call: Call;
    /// The standard (its names for the token and the types).
    const STANDARD: Standard;
    /// The function that creates an instance (in the messages of a wrong token).
    const INSTANTIATE: Self::Call;
    /// The function that serves `op`.
    fn call(op: Op) -> Self::Call;
    /// The name of `state` in the messages.
    fn state_name(state: MachineState) -> &'static str;
    /// The message of `call` reaching variable `v` (value reference `vr`)
    /// of a type it does not reach.
    fn wrong_type(call: Self::Call, v: &Variable, vr: u32) -> String;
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
/// once per instance from its table row.
#[derive(Clone, Copy, Debug)]
pub(crate) struct VarMeta {
    /// The declared minimum, `-f64::MAX` when there is none (clipped to the
    /// finite numbers, see [`in_range`](Self::in_range)).
    min: f64,
    /// The declared maximum, `f64::MAX` when there is none.
    max: f64,
    /// [`Access::bit`] of the variable's type, tested against [`Call::reaches`]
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
        let settable = MachineState::ALL
            .into_iter()
            .filter(|&s| settable(v, s))
            .fold(0, |bits, s| bits | s.bit());
        let access = Access::of(&v.ty).bit();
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
    fn in_range(&self, x: f64) -> bool {
        x >= self.min && x <= self.max
    }
}

/// `x.is_finite()` as one comparison, `|x| <= f64::MAX`: every value set
/// and every step is checked, and `is_finite` (and `|x| < inf`, which the
/// compiler turns into it) becomes a test of the exponent bits of about ten
/// instructions.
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
        Self::read(bytes, None, log)
    }

    /// [`from_bytes`](Self::from_bytes), the model taken from `donor` (an
    /// instance's) where its parameters and experiment are the state's
    /// ([`Model::reuse`]); rebuilt otherwise.
    fn read(bytes: &[u8], donor: Option<&Core<M>>, log: &Logger) -> Result<Self, String> {
        let payload = super::state::decode(M::info().guid(), bytes)?;
        let repr: CoreOwned<M::Memory> =
            postcard::from_bytes(payload).map_err(|e| format!("corrupt FMU state: {e}"))?;
        let values = Values::from_slots(M::info(), repr.values)
            .map_err(|e| format!("corrupt FMU state: {e}"))?;
        let built = donor
            .filter(|d| d.experiment == repr.experiment && d.values.same_parameters(&values))
            .and_then(|d| d.model.as_ref());
        let model = match repr.memory {
            None => None,
            Some(memory) => {
                let reused = match built {
                    Some(m) => m.reuse(&values, memory),
                    None => Err(memory),
                };
                Some(match reused {
                    Ok(model) => model,
                    Err(memory) => M::restore(&values, &repr.experiment, memory, log)
                        .map_err(|e| format!("cannot rebuild the model of the FMU state: {e}"))?,
                })
            }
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

/// One FMU instance, serving the C API of front `F`.
pub struct Instance<M: Model, F: Front> {
    log: Logger,
    core: Core<M>,
    /// What the checks need of each variable, by value reference, derived
    /// from the table when the instance is created.
    meta: Box<[VarMeta]>,
    /// Strings handed out by `fmi2GetString`, valid until its next call.
    pub(crate) strings: Vec<CString>,
    front: std::marker::PhantomData<F>,
}

impl<M: Model, F: Front> Instance<M, F> {
    /// `fmi2Instantiate` (FMI 2.0 section 2.1.6) or
    /// `fmi3InstantiateCoSimulation` for Co-Simulation: checks the GUID
    /// (the instantiation token, the same string) against the model
    /// description. On failure the reason is logged and returned.
    pub fn new(guid: &str, log: Logger) -> Result<Self, String> {
        let expected = M::info().guid();
        if guid != expected {
            let what = F::STANDARD.token_name();
            let msg = format!(
                "{}: {what} {guid} does not match the {what} {expected} of {} in this binary: the model description and the shared library come from different builds",
                F::INSTANTIATE.name(),
                M::info().model_identifier
            );
            log.error(&msg);
            return Err(msg);
        }
        Ok(Self {
            log,
            core: Core::start(),
            meta: M::info().variables.iter().map(VarMeta::of).collect(),
            strings: Vec::new(),
            front: std::marker::PhantomData,
        })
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
    fn enter(&mut self, call: F::Call) -> Result<(), Status> {
        if call.mask() & self.core.state.bit() != 0 {
            return Ok(());
        }
        Err(self.not_allowed(call))
    }

    #[cold]
    #[inline(never)]
    fn not_allowed(&mut self, call: F::Call) -> Status {
        let state = F::state_name(self.core.state);
        self.fail(call, &format!("not allowed in state {state}"))
    }

    /// Logs `"<call>: <message>"` as an error and moves to the Error state
    /// (FMI 2.0 section 2.1.3: after `fmi2Error` the instance cannot go on).
    fn fail(&mut self, call: F::Call, message: &str) -> Status {
        self.log.error(&format!("{}: {message}", call.name()));
        if self.core.state != MachineState::Fatal {
            self.core.state = MachineState::Error;
        }
        Status::Error
    }

    /// Logs the model's messages verbatim and fails `call`.
    #[cold]
    #[inline(never)]
    fn model_failed(&mut self, call: F::Call, error: ModelError) -> Status {
        for m in error.messages() {
            self.log.error(m);
        }
        let n = error.messages().len();
        self.fail(call, &format!("the model reported {n} error(s), see above"))
    }

    /// Marks the instance fatally broken (a contained panic).
    pub(crate) fn fatal(&mut self, call: F::Call, message: &str) -> Status {
        self.log.fatal(&format!("{}: {message}", call.name()));
        self.core.state = MachineState::Fatal;
        Status::Fatal
    }

    /// Logs a "not supported" error for an optional feature the model
    /// description declares absent (`call`, a function of the front that
    /// serves no operation).
    pub fn unsupported(&mut self, call: F::Call, what: &str) -> Status {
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
    fn refresh(&mut self, call: F::Call) -> Result<(), Status> {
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
    /// inlined it would make every get and step reserve its stack frame
    /// (out of line with `not_allowed` and `model_failed`, 65 instructions
    /// fewer per co-simulation step, `cargo xtask bench steps`).
    #[inline(never)]
    fn build(&mut self, call: F::Call) -> Result<(), Status> {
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
        if let Err(s) = self.enter(F::call(Op::SetDebugLogging)) {
            return s;
        }
        let unknown = self.log.set_categories(on, categories);
        if unknown.is_empty() {
            return Status::OK;
        }
        let declared: Vec<&str> = Category::ALL.iter().map(|c| c.name()).collect();
        self.log.warning(&format!(
            "{}: unknown log categor{} {} ignored; declared: {}",
            F::call(Op::SetDebugLogging).name(),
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
        let call = F::call(Op::SetupExperiment);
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
        if let Err(s) = self.enter(F::call(Op::EnterInitializationMode)) {
            return s;
        }
        self.core.state = MachineState::InitializationMode;
        self.core.time = self.core.experiment.start_time;
        Status::OK
    }

    /// `fmi2ExitInitializationMode`: validates the parameters (builds the
    /// model) and computes the outputs.
    pub fn exit_initialization_mode(&mut self) -> Status {
        let call = F::call(Op::ExitInitializationMode);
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
        if let Err(s) = self.enter(F::call(Op::Terminate)) {
            return s;
        }
        self.core.state = MachineState::Terminated;
        Status::OK
    }

    /// `fmi2Reset`: back to Instantiated with all start values (FMI 2.0
    /// section 2.1.6); the logging settings stay.
    pub fn reset(&mut self) -> Status {
        if let Err(s) = self.enter(F::call(Op::Reset)) {
            return s;
        }
        self.core = Core::start();
        self.strings.clear();
        Status::OK
    }

    /// Common checks of the `fmi2Get<Type>` functions; refreshes the outputs
    /// when a calculated variable is read.
    ///
    /// `accepts` is `call.reaches()`, computed by the caller,
    /// where `call` is a constant (this function may stay out of line).
    fn prepare_get(&mut self, call: F::Call, accepts: u8, vrs: &[u32]) -> Result<(), Status> {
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

    /// The error of [`prepare_get`](Self::prepare_get) for `vr` (out of
    /// line, as `lookup` and `refused_reals`: 12 instructions per
    /// co-simulation step).
    #[cold]
    #[inline(never)]
    fn not_gettable(&mut self, call: F::Call, vr: u32) -> Status {
        match self.lookup(call, vr) {
            Err(status) => status,
            Ok(_) => unreachable!("vr {vr} passed the checks of {}", call.name()),
        }
    }

    #[cold]
    fn lookup(&mut self, call: F::Call, vr: u32) -> Result<&'static Variable, Status> {
        let Some(v) = M::info().variable(vr) else {
            return Err(self.fail(call, &format!("unknown value reference {vr}")));
        };
        if Access::of(&v.ty).bit() & call.reaches() == 0 {
            let msg = F::wrong_type(call, v, vr);
            return Err(self.fail(call, &msg));
        }
        Ok(v)
    }

    /// Common checks of the `fmi2Set<Type>` functions: known, right type,
    /// settable now; `accepts` as for [`prepare_get`](Self::prepare_get).
    fn prepare_set(&mut self, call: F::Call, accepts: u8, vrs: &[u32]) -> Result<(), Status> {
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
    fn not_settable(&mut self, call: F::Call, vr: u32) -> Status {
        match self.lookup(call, vr) {
            Err(status) => status,
            Ok(v) => {
                debug_assert!(!settable(v, self.core.state));
                let msg = format!(
                    "variable `{}` (causality {}, variability {}) cannot be set in state {}",
                    v.name,
                    v.causality.as_str(),
                    v.variability.as_str(),
                    F::state_name(self.core.state)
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
    fn check_range(
        &mut self,
        call: F::Call,
        vr: u32,
        x: f64,
        shown: &dyn std::fmt::Display,
    ) -> Result<(), Status> {
        if self.meta[vr as usize].in_range(x) {
            return Ok(());
        }
        Err(self.out_of_range(call, vr, shown))
    }

    fn out_of_range(&mut self, call: F::Call, vr: u32, shown: &dyn std::fmt::Display) -> Status {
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

    fn not_finite(&mut self, call: F::Call, vr: u32, x: f64) -> Status {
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
        if let Err(s) = self.prepare_get(F::call(Op::GetReal), F::call(Op::GetReal).reaches(), vrs)
        {
            return s;
        }
        self.core.values.get_reals(vrs, out);
        Status::OK
    }

    /// `fmi2GetInteger` (Integers and Enumerations); `fmi3GetInt32` (Integers).
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        self.get_integers(F::call(Op::GetInteger), vrs, out)
    }

    /// `fmi3GetInt64` (Enumerations, whose items are numbered as `i32`s).
    pub fn get_enumeration(&mut self, vrs: &[u32], out: &mut [i32]) -> Status {
        self.get_integers(F::call(Op::GetEnumeration), vrs, out)
    }

    fn get_integers(&mut self, call: F::Call, vrs: &[u32], out: &mut [i32]) -> Status {
        assert_eq!(vrs.len(), out.len());
        if let Err(s) = self.prepare_get(call, call.reaches(), vrs) {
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
        if let Err(s) = self.prepare_get(
            F::call(Op::GetBoolean),
            F::call(Op::GetBoolean).reaches(),
            vrs,
        ) {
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
        if let Err(s) = self.prepare_get(
            F::call(Op::GetString),
            F::call(Op::GetString).reaches(),
            vrs,
        ) {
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
    /// `VarMeta`. The declared range is clipped to the finite numbers, so
    /// being in range implies being finite.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        assert_eq!(vrs.len(), values.len());
        let call = F::call(Op::SetReal);
        if let Err(s) = self.enter(call) {
            return s;
        }
        let (accepts, state) = (call.reaches(), self.core.state.bit());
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
        let call = F::call(Op::SetReal);
        if let Err(s) = self.prepare_set(call, call.reaches(), vrs) {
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
        self.set_integers(F::call(Op::SetInteger), vrs, values)
    }

    /// `fmi3SetInt64` (Enumerations: the value must be an item).
    pub fn set_enumeration(&mut self, vrs: &[u32], values: &[i32]) -> Status {
        self.set_integers(F::call(Op::SetEnumeration), vrs, values)
    }

    fn set_integers(&mut self, call: F::Call, vrs: &[u32], values: &[i32]) -> Status {
        assert_eq!(vrs.len(), values.len());
        if let Err(s) = self.prepare_set(call, call.reaches(), vrs) {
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
        if let Err(s) = self.prepare_set(
            F::call(Op::SetBoolean),
            F::call(Op::SetBoolean).reaches(),
            vrs,
        ) {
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
        if let Err(s) = self.prepare_set(
            F::call(Op::SetString),
            F::call(Op::SetString).reaches(),
            vrs,
        ) {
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
        let call = F::call(Op::DoStep);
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
    // that the step keeps nothing for formatting them (6 instructions per
    // co-simulation step).

    #[cold]
    #[inline(never)]
    fn bad_step_size(&mut self, h: f64) -> Status {
        let msg = format!("communicationStepSize = {h}: must be finite and > 0");
        self.fail(F::call(Op::DoStep), &msg)
    }

    #[cold]
    #[inline(never)]
    fn bad_communication_point(&mut self, t: f64) -> Status {
        let msg = format!("currentCommunicationPoint = {t}: must be finite");
        self.fail(F::call(Op::DoStep), &msg)
    }

    #[cold]
    #[inline(never)]
    fn past_stop_time(&mut self, t: f64, h: f64, stop: f64) -> Status {
        let msg = format!("a step from {t} by {h} goes past stopTime = {stop}");
        self.fail(F::call(Op::DoStep), &msg)
    }

    #[cold]
    #[inline(never)]
    fn time_differs(&self, t: f64, now: f64) {
        self.log.warning(&format!(
            "{}: currentCommunicationPoint = {t} differs from the instance's time {now}; stepping from {t}",
            F::call(Op::DoStep).name()
        ));
    }

    /// `fmi2GetFMUstate`: a copy of the whole instance.
    pub fn get_fmu_state(&mut self) -> Result<FmuState<M>, Status> {
        self.enter(F::call(Op::GetFmuState))?;
        Ok(FmuState {
            core: self.core.clone(),
        })
    }

    /// `fmi2GetFMUstate` into an existing state object.
    pub fn get_fmu_state_into(&mut self, state: &mut FmuState<M>) -> Status {
        if let Err(s) = self.enter(F::call(Op::GetFmuState)) {
            return s;
        }
        state.core.clone_from(&self.core);
        Status::OK
    }

    /// `fmi2SetFMUstate`: restores everything, including the machine state and time.
    pub fn set_fmu_state(&mut self, state: &FmuState<M>) -> Status {
        if let Err(s) = self.enter(F::call(Op::SetFmuState)) {
            return s;
        }
        self.core.clone_from(&state.core);
        Status::OK
    }

    /// The state-machine check of `call` (its mask, FMI 2.0 section 4.2.4):
    /// `fmi2OK` when it is allowed now, else the error, logged. The C layer
    /// makes it first in every call; the methods here make it too, for Rust
    /// masters.
    pub fn allow(&mut self, call: F::Call) -> Status {
        match self.enter(call) {
            Ok(()) => Status::OK,
            Err(s) => s,
        }
    }

    /// `fmi2DeSerializeFMUstate`: a state of this instance's parameters and
    /// experiment takes a copy of its model, the memory put back
    /// ([`Model::reuse`], no table rebuilt); a state of other parameters is
    /// rebuilt ([`Model::restore`]).
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState<M>, Status> {
        let call = F::call(Op::DeserializeFmuState);
        self.enter(call)?;
        FmuState::read(bytes, Some(&self.core), &self.log).map_err(|e| self.fail(call, &e))
    }

    /// Fails `call` with `message` (for argument errors found by the C layer).
    pub fn reject(&mut self, call: F::Call, message: &str) -> Status {
        self.fail(call, message)
    }
}
