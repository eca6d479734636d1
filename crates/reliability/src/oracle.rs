//! An independent model of the FMI 2.0 Co-Simulation state machine, written
//! from the standard (FMI 2.0.4 section 4.2.4, the table "calling sequence
//! from master to slave"), not from the layer's masks: the misuse and fuzz
//! tests compare the FMUs' statuses with it.
//!
//! `stepInProgress`, `stepFailed` and `stepCanceled` are not modelled: the
//! FMUs declare `canRunAsynchronuously="false"` and never return
//! `fmi2Discard` from `fmi2DoStep`, so those states are unreachable.

use fmi_schema::{Causality, Initial, Variability, Variable};

/// The states of the slave.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum State {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// After `fmi2EnterInitializationMode`.
    InitializationMode,
    /// After `fmi2ExitInitializationMode` or a successful `fmi2DoStep`.
    StepComplete,
    /// After `fmi2Terminate`.
    Terminated,
    /// After any call returned `fmi2Error`.
    Error,
}

impl State {
    /// Every state.
    pub const ALL: [State; 5] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::Terminated,
        State::Error,
    ];
}

/// The FMI functions that take an instance (all but `fmi2Instantiate`,
/// `fmi2FreeInstance`, `fmi2GetTypesPlatform`, `fmi2GetVersion`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum Func {
    SetDebugLogging,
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
}

impl Func {
    /// Every function.
    pub const ALL: [Func; 30] = [
        Func::SetDebugLogging,
        Func::SetupExperiment,
        Func::EnterInitializationMode,
        Func::ExitInitializationMode,
        Func::Terminate,
        Func::Reset,
        Func::GetReal,
        Func::GetInteger,
        Func::GetBoolean,
        Func::GetString,
        Func::SetReal,
        Func::SetInteger,
        Func::SetBoolean,
        Func::SetString,
        Func::GetFMUstate,
        Func::SetFMUstate,
        Func::FreeFMUstate,
        Func::SerializedFMUstateSize,
        Func::SerializeFMUstate,
        Func::DeSerializeFMUstate,
        Func::GetDirectionalDerivative,
        Func::SetRealInputDerivatives,
        Func::GetRealOutputDerivatives,
        Func::DoStep,
        Func::CancelStep,
        Func::GetStatus,
        Func::GetRealStatus,
        Func::GetIntegerStatus,
        Func::GetBooleanStatus,
        Func::GetStringStatus,
    ];

    /// The C name.
    pub fn c_name(self) -> String {
        format!("fmi2{self:?}")
    }

    /// Whether the standard allows the call in `s` (an `x` in its table).
    pub fn allowed_in(self, s: State) -> bool {
        use Func::*;
        use State::*;
        match self {
            // Everywhere but start/end and fatal.
            SetDebugLogging
            | Reset
            | GetFMUstate
            | SetFMUstate
            | FreeFMUstate
            | SerializedFMUstateSize
            | SerializeFMUstate
            | DeSerializeFMUstate => true,
            SetupExperiment | EnterInitializationMode => s == Instantiated,
            ExitInitializationMode => s == InitializationMode,
            Terminate => s == StepComplete,
            DoStep => s == StepComplete,
            GetReal | GetInteger | GetBoolean | GetString | GetDirectionalDerivative => {
                matches!(s, InitializationMode | StepComplete | Terminated | Error)
            }
            SetReal | SetInteger | SetBoolean | SetString | SetRealInputDerivatives => {
                matches!(s, Instantiated | InitializationMode | StepComplete)
            }
            GetRealOutputDerivatives => matches!(s, StepComplete | Terminated | Error),
            // Only in stepInProgress, which never occurs.
            CancelStep => false,
            GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
                matches!(s, StepComplete | Terminated)
            }
        }
    }

    /// Whether the FMUs provide it (their capability flags): the optional
    /// derivative functions and `fmi2CancelStep` always return `fmi2Error`.
    pub fn provided(self) -> bool {
        !matches!(
            self,
            Func::GetDirectionalDerivative
                | Func::SetRealInputDerivatives
                | Func::GetRealOutputDerivatives
                | Func::CancelStep
        )
    }

    /// The state after a successful (`fmi2OK`/`fmi2Warning`) call in `s`;
    /// `fmi2SetFMUstate` takes the saved state's instead.
    pub fn next(self, s: State) -> State {
        match self {
            Func::EnterInitializationMode => State::InitializationMode,
            Func::ExitInitializationMode => State::StepComplete,
            Func::Terminate => State::Terminated,
            Func::Reset => State::Instantiated,
            Func::DoStep => State::StepComplete,
            _ => s,
        }
    }
}

/// Whether `fmi2Set<Type>` may change `v` in `s` (FMI 2.0.4 section 4.2.4,
/// notes to the table: instantiated: `initial` exact/approx and inputs;
/// initialisation mode: `initial` exact and inputs; step complete: inputs
/// and tunable parameters).
pub fn settable(v: &Variable, s: State) -> bool {
    let input = v.causality == Causality::Input;
    match s {
        State::Instantiated => input || matches!(v.initial, Some(Initial::Exact | Initial::Approx)),
        State::InitializationMode => input || v.initial == Some(Initial::Exact),
        State::StepComplete => {
            input || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
        }
        State::Terminated | State::Error => false,
    }
}
