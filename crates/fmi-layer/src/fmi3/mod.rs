//! The FMI 3.0 Co-Simulation front: the same [`Instance`](crate::Instance),
//! state machine, value dispatch, checks, logging and FMU state format as
//! the FMI 2.0 front, behind the C API of FMI 3.0.
//!
//! * [`types`]: the C types of `fmi3PlatformTypes.h` / `fmi3FunctionTypes.h`;
//! * [`ffi`] and [`export_fmi3!`](crate::export_fmi3): every function of
//!   the FMI 3.0 header, pointer and length checks, panic containment;
//! * [`xml`]: the FMI 3.0 `modelDescription.xml`, from the same
//!   [`ModelInfo`] as the 2.0 one.
//!
//! # Where FMI 3.0 differs from 2.0 (and nowhere else)
//!
//! | | FMI 2.0 | FMI 3.0 |
//! | --- | --- | --- |
//! | instantiation | `fmi2Instantiate(fmuType, fmuGUID, ...)` | `fmi3InstantiateCoSimulation(instantiationToken, ...)`; the token is the 2.0 GUID (the same derivation, so a table change changes both); `eventModeUsed = true` is refused (`hasEventMode="false"`); Model Exchange and Scheduled Execution return NULL with a logged reason |
//! | experiment | `fmi2SetupExperiment` then `fmi2EnterInitializationMode` | `fmi3EnterInitializationMode(toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime)`: the same checks, under the 3.0 name |
//! | state names (FMI 3.0 section 3.2, in messages) | `Instantiated`, `InitializationMode`, `StepComplete`, `Terminated` | `Instantiated`, `InitializationMode`, `StepMode`, `Terminated` ([`state_name`]) |
//! | types | `Real`, `Integer`, `Boolean`, `String`; enumerations by `fmi2Get/SetInteger` | `Float64`, `Int32`, `Boolean` (a C `bool`), `String`; enumerations by `fmi3Get/SetInt64` (as FMI 3.0 reaches them), `fmi3Get/SetInt32` reaches `Int32` variables only; the other types (`Float32`, `Int8`..`UInt64`, `Binary`, `Clock`) give `fmi3Error` naming the function |
//! | arrays | `nvr` values | `nValueReferences` and `nValues`: all variables are scalars, so `nValues` must equal `nValueReferences` |
//! | the independent variable | implicit | `time`, value reference [`time_vr`] (one past the table's), `causality="independent"`: readable by `fmi3GetFloat64`, never settable |
//! | `DoStep` | status only; `fmi2GetRealStatus(fmi2LastSuccessfulTime)` | `eventHandlingNeeded`, `terminateSimulation`, `earlyReturn` always false, `lastSuccessfulTime` the instance's time |
//! | logger | `fmi2CallbackLogger(env, instanceName, status, category, "%s", message)` | `fmi3LogMessageCallback(env, status, category, message)` |
//! | model description | `ScalarVariable`, `ModelStructure/Outputs/Unknown index=` | `Float64`/`Int32`/`Boolean`/`String`/`Enumeration` elements, `ModelStructure/Output valueReference=`, `EnumerationType` |
//! | optional features | directional derivatives, input/output derivatives, asynchronous steps, status queries: `fmi2Error` | directional/adjoint derivatives, dependencies, configuration mode, clocks, event mode, Model Exchange functions, output derivatives: `fmi3Error` with the reason |
//!
//! The machine states of an error are shared: after `fmi3Error` only
//! inspection, `fmi3SetFMUState`, `fmi3Reset` and `fmi3FreeInstance`
//! remain; after `fmi3Fatal` only `fmi3FreeInstance`.

pub mod ffi;
pub mod types;
pub mod xml;

#[cfg(test)]
mod tests;

use crate::instance::{Call, MachineState};
use crate::table::{ModelInfo, VarType, Variable};

/// The value reference of the independent variable `time`: one past the
/// table's (the tables number their variables from 0).
pub fn time_vr(info: &ModelInfo) -> u32 {
    u32::try_from(info.variables.len()).expect("fewer than 2^32 variables")
}

/// The FMI 3.0 name of a call.
pub(crate) fn call_name(call: Call) -> &'static str {
    use Call::*;
    match call {
        SetDebugLogging => "fmi3SetDebugLogging",
        FreeInstance => "fmi3FreeInstance",
        // fmi3EnterInitializationMode takes the experiment.
        SetupExperiment | EnterInitializationMode => "fmi3EnterInitializationMode",
        ExitInitializationMode => "fmi3ExitInitializationMode",
        Terminate => "fmi3Terminate",
        Reset => "fmi3Reset",
        GetReal => "fmi3GetFloat64",
        GetInteger => "fmi3GetInt32",
        GetBoolean => "fmi3GetBoolean",
        GetString => "fmi3GetString",
        SetReal => "fmi3SetFloat64",
        SetInteger => "fmi3SetInt32",
        SetBoolean => "fmi3SetBoolean",
        SetString => "fmi3SetString",
        GetFMUstate => "fmi3GetFMUState",
        SetFMUstate => "fmi3SetFMUState",
        FreeFMUstate => "fmi3FreeFMUState",
        SerializedFMUstateSize => "fmi3SerializedFMUStateSize",
        SerializeFMUstate => "fmi3SerializeFMUState",
        DeSerializeFMUstate => "fmi3DeserializeFMUState",
        GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
        SetRealInputDerivatives => "fmi3SetRealInputDerivatives",
        GetRealOutputDerivatives => "fmi3GetOutputDerivatives",
        DoStep => "fmi3DoStep",
        CancelStep => "fmi3CancelStep",
        GetStatus | GetRealStatus | GetIntegerStatus | GetBooleanStatus | GetStringStatus => {
            "fmi3DoStep"
        }
        GetInt64 => "fmi3GetInt64",
        SetInt64 => "fmi3SetInt64",
        Unsupported(_) => call.name(),
    }
}

/// The FMI 3.0 name of a machine state (FMI 3.0 section 3.2 for
/// Co-Simulation without event mode: `StepComplete` is `StepMode`).
pub fn state_name(state: MachineState) -> &'static str {
    match state {
        MachineState::Instantiated => "Instantiated",
        MachineState::InitializationMode => "InitializationMode",
        MachineState::StepComplete => "StepMode",
        MachineState::Terminated => "Terminated",
        MachineState::Error => "Error (after fmi3Error)",
        MachineState::Fatal => "Fatal (after fmi3Fatal)",
    }
}

/// The FMI 3.0 element of a variable type.
pub fn type_name(ty: &VarType) -> &'static str {
    match ty {
        VarType::Real { .. } => "Float64",
        VarType::Integer { .. } => "Int32",
        VarType::Boolean { .. } => "Boolean",
        VarType::String { .. } => "String",
        VarType::Enumeration { .. } => "Enumeration",
    }
}

/// The functions that read a variable of type `ty`.
fn accessors(ty: &VarType) -> &'static str {
    match ty {
        VarType::Real { .. } => "fmi3GetFloat64/fmi3SetFloat64",
        VarType::Integer { .. } => "fmi3GetInt32/fmi3SetInt32",
        VarType::Boolean { .. } => "fmi3GetBoolean/fmi3SetBoolean",
        VarType::String { .. } => "fmi3GetString/fmi3SetString",
        VarType::Enumeration { .. } => "fmi3GetInt64/fmi3SetInt64",
    }
}

/// The message of a variable reached by the get/set function of another type.
pub(crate) fn wrong_type(call: Call, v: &Variable, vr: u32) -> String {
    format!(
        "variable `{}` (value reference {vr}) is {}: {} cannot reach it, use {}",
        v.name,
        type_name(&v.ty),
        call_name(call),
        accessors(&v.ty)
    )
}

/// A text of the table (a description) as it reads for an FMI 3.0 user:
/// the 2.0 function names it mentions replaced by their 3.0 counterparts.
pub(crate) fn for_fmi3(text: &str) -> String {
    text.replace("fmi2SetupExperiment", "fmi3EnterInitializationMode")
        .replace("fmi2SetInteger", "fmi3SetInt64")
        .replace("fmi2Warning", "fmi3Warning")
        .replace("fmi2Error", "fmi3Error")
        .replace("fmi2Fatal", "fmi3Fatal")
}
