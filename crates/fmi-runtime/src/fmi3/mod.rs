//! The FMI 3.0 Co-Simulation front: its table of C functions
//! ([`fmi3_functions!`](crate::fmi3_functions)) over the same
//! [`Instance`], state machine, value dispatch,
//! checks, logging and FMU state format as the FMI 2.0 front, and what FMI
//! 3.0 does differently, which is all this module adds:
//!
//! * [`types`]: the C types of `fmi3PlatformTypes.h` / `fmi3FunctionTypes.h`;
//! * [`ffi`]: the functions of the table that are FMI 3.0's own;
//! * [`Call`] and [`FUNCTIONS`]: generated from the table, as are the
//!   exported functions ([`export_fmi3!`](crate::export_fmi3)) and
//!   [`import::Functions`].
//!
//! # Where FMI 3.0 differs from 2.0 (and nowhere else)
//!
//! | | FMI 2.0 | FMI 3.0 |
//! | --- | --- | --- |
//! | instantiation | `fmi2Instantiate(fmuType, fmuGUID, ...)` | `fmi3InstantiateCoSimulation(instantiationToken, ...)`; the token is the 2.0 GUID (the same derivation, so a table change changes both); `eventModeUsed = true` is refused (`hasEventMode="false"`); Model Exchange and Scheduled Execution return NULL with a logged reason |
//! | experiment | `fmi2SetupExperiment` then `fmi2EnterInitializationMode` | `fmi3EnterInitializationMode(toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime)`: the same checks, under the 3.0 name |
//! | state names (FMI 3.0 section 3.2, in messages) | `Instantiated`, `InitializationMode`, `StepComplete`, `Terminated` | `Instantiated`, `InitializationMode`, `StepMode`, `Terminated` ([`Fmi3`]'s `state_name`) |
//! | types | `Real`, `Integer`, `Boolean`, `String`; enumerations by `fmi2Get/SetInteger` | `Float64`, `Int32`, `Boolean` (a C `bool`), `String`; enumerations by `fmi3Get/SetInt64` (as FMI 3.0 reaches them), `fmi3Get/SetInt32` reaches `Int32` variables only; the other types (`Float32`, `Int8`..`UInt64`, `Binary`, `Clock`) give `fmi3Error` naming the function |
//! | arrays | `nvr` values | `nValueReferences` and `nValues`: all variables are scalars, so `nValues` must equal `nValueReferences` |
//! | the independent variable | implicit | `time`, value reference `ModelInfo::time_vr` (one past the table's), `causality="independent"`: readable by `fmi3GetFloat64`, never settable |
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

#[cfg(test)]
mod tests;

use fmi_schema::{Standard, Variable};

use crate::front::CApi;
use crate::instance::mask::*;
use crate::instance::{Access, Call as _, Front, Instance, MachineState, Op};
use crate::model::Model;
use crate::types::Status;

/// Every function of the FMI 3.0 header (`fmi3Functions.h`), all of which
/// an FMI 3.0 FMU exports, in header order: each one's `Call`, C name and
/// arguments, the states it is allowed in, the operations of the instance
/// it serves, the variable types it reaches, and how it is implemented (see
/// [`crate::functions`] for the columns). The functions of features these
/// FMUs do not have are `refused`: `fmi3Error`, naming the reason.
///
/// A macro that hands the rows to `$then!`, one of the generators of
/// [`crate::functions`].
#[macro_export]
macro_rules! fmi3_functions {
    ($then:ident ($($args:tt)*)) => { $crate::$then! { ($($args)*)
        GetVersion = fmi3GetVersion() -> String,
            mask NONE, for [], reaches [], own get_version;
        SetDebugLogging = fmi3SetDebugLogging(c: [Instance], logging_on: [Boolean], n: [usize], categories: [*const String]) -> Status,
            mask ALL_BUT_FATAL, for [SetDebugLogging], reaches [], own set_debug_logging;
        InstantiateModelExchange = fmi3InstantiateModelExchange(name: [String], token: [String], resources: [String], visible: [Boolean], logging_on: [Boolean], environment: [Environment], log_message: [LogMessage]) -> Instance,
            mask NONE, for [], reaches [], own instantiate_model_exchange;
        InstantiateCoSimulation = fmi3InstantiateCoSimulation(name: [String], token: [String], resources: [String], visible: [Boolean], logging_on: [Boolean], event_mode_used: [Boolean], early_return_allowed: [Boolean], required: [*const Vr], n_required: [usize], environment: [Environment], log_message: [LogMessage], intermediate_update: [IntermediateUpdate]) -> Instance,
            mask NONE, for [], reaches [], own instantiate_co_simulation;
        InstantiateScheduledExecution = fmi3InstantiateScheduledExecution(name: [String], token: [String], resources: [String], visible: [Boolean], logging_on: [Boolean], environment: [Environment], log_message: [LogMessage], clock_update: [ClockUpdate], lock_preemption: [LockPreemption], unlock_preemption: [UnlockPreemption]) -> Instance,
            mask NONE, for [], reaches [], own instantiate_scheduled_execution;
        FreeInstance = fmi3FreeInstance(c: [Instance]) -> (),
            mask ALL_BUT_FATAL, for [], reaches [], shared free_instance;
        // fmi3EnterInitializationMode takes the experiment of 2.0's fmi2SetupExperiment.
        EnterInitializationMode = fmi3EnterInitializationMode(c: [Instance], tolerance_defined: [Boolean], tolerance: [Float64], start: [Float64], stop_defined: [Boolean], stop: [Float64]) -> Status,
            mask INSTANTIATED, for [SetupExperiment EnterInitializationMode], reaches [], own enter_initialization_mode;
        ExitInitializationMode = fmi3ExitInitializationMode(c: [Instance]) -> Status,
            mask INIT, for [ExitInitializationMode], reaches [], shared exit_initialization_mode;
        EnterEventMode = fmi3EnterEventMode(c: [Instance]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused enter_event_mode "event mode (hasEventMode=\"false\") is";
        Terminate = fmi3Terminate(c: [Instance]) -> Status,
            mask STEP, for [Terminate], reaches [], shared terminate;
        Reset = fmi3Reset(c: [Instance]) -> Status,
            mask ALL_BUT_FATAL, for [Reset], reaches [], shared reset;
        GetFloat32 = fmi3GetFloat32(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut Float32], n_values: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_float32 "Float32 variables are";
        GetFloat64 = fmi3GetFloat64(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut Float64], n_values: [usize]) -> Status,
            mask INIT | STEP | TERMINATED | ERROR, for [GetReal], reaches [Real], own get_float64;
        GetInt8 = fmi3GetInt8(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut Int8], n_values: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_int8 "Int8 variables are";
        GetUInt8 = fmi3GetUInt8(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut UInt8], n_values: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_uint8 "UInt8 variables are";
        GetInt16 = fmi3GetInt16(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut Int16], n_values: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_int16 "Int16 variables are";
        GetUInt16 = fmi3GetUInt16(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut UInt16], n_values: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_uint16 "UInt16 variables are";
        GetInt32 = fmi3GetInt32(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut Int32], n_values: [usize]) -> Status,
            mask INIT | STEP | TERMINATED | ERROR, for [GetInteger], reaches [Integer], own get_int32;
        GetUInt32 = fmi3GetUInt32(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut UInt32], n_values: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_uint32 "UInt32 variables are";
        // FMI 3.0 reaches enumerations as Int64.
        GetInt64 = fmi3GetInt64(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut Int64], n_values: [usize]) -> Status,
            mask INIT | STEP | TERMINATED | ERROR, for [GetEnumeration], reaches [Enumeration], own get_int64;
        GetUInt64 = fmi3GetUInt64(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut UInt64], n_values: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_uint64 "UInt64 variables are";
        GetBoolean = fmi3GetBoolean(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut Boolean], n_values: [usize]) -> Status,
            mask INIT | STEP | TERMINATED | ERROR, for [GetBoolean], reaches [Boolean], own get_boolean;
        GetString = fmi3GetString(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut String], n_values: [usize]) -> Status,
            mask INIT | STEP | TERMINATED | ERROR, for [GetString], reaches [String], own get_string;
        GetBinary = fmi3GetBinary(c: [Instance], vr: [*const Vr], nvr: [usize], sizes: [*mut usize], values: [*mut Binary], n_values: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_binary "Binary variables are";
        GetClock = fmi3GetClock(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut Clock]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_clock "clocks are";
        SetFloat32 = fmi3SetFloat32(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const Float32], n_values: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused set_float32 "Float32 variables are";
        SetFloat64 = fmi3SetFloat64(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const Float64], n_values: [usize]) -> Status,
            mask INSTANTIATED | INIT | STEP, for [SetReal], reaches [Real], own set_float64;
        SetInt8 = fmi3SetInt8(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const Int8], n_values: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused set_int8 "Int8 variables are";
        SetUInt8 = fmi3SetUInt8(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const UInt8], n_values: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused set_uint8 "UInt8 variables are";
        SetInt16 = fmi3SetInt16(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const Int16], n_values: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused set_int16 "Int16 variables are";
        SetUInt16 = fmi3SetUInt16(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const UInt16], n_values: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused set_uint16 "UInt16 variables are";
        SetInt32 = fmi3SetInt32(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const Int32], n_values: [usize]) -> Status,
            mask INSTANTIATED | INIT | STEP, for [SetInteger], reaches [Integer], own set_int32;
        SetUInt32 = fmi3SetUInt32(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const UInt32], n_values: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused set_uint32 "UInt32 variables are";
        SetInt64 = fmi3SetInt64(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const Int64], n_values: [usize]) -> Status,
            mask INSTANTIATED | INIT | STEP, for [SetEnumeration], reaches [Enumeration], own set_int64;
        SetUInt64 = fmi3SetUInt64(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const UInt64], n_values: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused set_uint64 "UInt64 variables are";
        SetBoolean = fmi3SetBoolean(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const Boolean], n_values: [usize]) -> Status,
            mask INSTANTIATED | INIT | STEP, for [SetBoolean], reaches [Boolean], own set_boolean;
        SetString = fmi3SetString(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const String], n_values: [usize]) -> Status,
            mask INSTANTIATED | INIT | STEP, for [SetString], reaches [String], own set_string;
        SetBinary = fmi3SetBinary(c: [Instance], vr: [*const Vr], nvr: [usize], sizes: [*const usize], values: [*const Binary], n_values: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused set_binary "Binary variables are";
        SetClock = fmi3SetClock(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const Clock]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused set_clock "clocks are";
        GetNumberOfVariableDependencies = fmi3GetNumberOfVariableDependencies(c: [Instance], vr: [Vr], n: [*mut usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_number_of_variable_dependencies "dependency queries (providesPerElementDependencies=\"false\"; see ModelStructure) are";
        GetVariableDependencies = fmi3GetVariableDependencies(c: [Instance], dependent: [Vr], element_dependent: [*mut usize], independents: [*mut Vr], element_independents: [*mut usize], kinds: [*mut DependencyKind], n: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_variable_dependencies "dependency queries (providesPerElementDependencies=\"false\"; see ModelStructure) are";
        GetFmuState = fmi3GetFMUState(c: [Instance], state: [*mut FmuState]) -> Status,
            mask ALL_BUT_FATAL, for [GetFmuState], reaches [], shared get_fmu_state;
        SetFmuState = fmi3SetFMUState(c: [Instance], state: [FmuState]) -> Status,
            mask ALL_BUT_FATAL, for [SetFmuState], reaches [], shared set_fmu_state;
        FreeFmuState = fmi3FreeFMUState(c: [Instance], state: [*mut FmuState]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], shared free_fmu_state;
        SerializedFmuStateSize = fmi3SerializedFMUStateSize(c: [Instance], state: [FmuState], size: [*mut usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], shared serialized_fmu_state_size;
        SerializeFmuState = fmi3SerializeFMUState(c: [Instance], state: [FmuState], bytes: [*mut Byte], size: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], shared serialize_fmu_state;
        DeserializeFmuState = fmi3DeserializeFMUState(c: [Instance], bytes: [*const Byte], size: [usize], state: [*mut FmuState]) -> Status,
            mask ALL_BUT_FATAL, for [DeserializeFmuState], reaches [], shared deserialize_fmu_state;
        GetDirectionalDerivative = fmi3GetDirectionalDerivative(c: [Instance], unknowns: [*const Vr], n_unknowns: [usize], knowns: [*const Vr], n_knowns: [usize], seed: [*const Float64], n_seed: [usize], sensitivity: [*mut Float64], n_sensitivity: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_directional_derivative "directional derivatives (providesDirectionalDerivatives=\"false\") are";
        GetAdjointDerivative = fmi3GetAdjointDerivative(c: [Instance], unknowns: [*const Vr], n_unknowns: [usize], knowns: [*const Vr], n_knowns: [usize], seed: [*const Float64], n_seed: [usize], sensitivity: [*mut Float64], n_sensitivity: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_adjoint_derivative "adjoint derivatives (providesAdjointDerivatives=\"false\") are";
        EnterConfigurationMode = fmi3EnterConfigurationMode(c: [Instance]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused enter_configuration_mode "configuration mode (no structural parameters) is";
        ExitConfigurationMode = fmi3ExitConfigurationMode(c: [Instance]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused exit_configuration_mode "configuration mode (no structural parameters) is";
        GetIntervalDecimal = fmi3GetIntervalDecimal(c: [Instance], vr: [*const Vr], nvr: [usize], intervals: [*mut Float64], qualifiers: [*mut IntervalQualifier]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_interval_decimal "clocks are";
        GetIntervalFraction = fmi3GetIntervalFraction(c: [Instance], vr: [*const Vr], nvr: [usize], counters: [*mut UInt64], resolutions: [*mut UInt64], qualifiers: [*mut IntervalQualifier]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_interval_fraction "clocks are";
        GetShiftDecimal = fmi3GetShiftDecimal(c: [Instance], vr: [*const Vr], nvr: [usize], shifts: [*mut Float64]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_shift_decimal "clocks are";
        GetShiftFraction = fmi3GetShiftFraction(c: [Instance], vr: [*const Vr], nvr: [usize], counters: [*mut UInt64], resolutions: [*mut UInt64]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_shift_fraction "clocks are";
        SetIntervalDecimal = fmi3SetIntervalDecimal(c: [Instance], vr: [*const Vr], nvr: [usize], intervals: [*const Float64]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused set_interval_decimal "clocks are";
        SetIntervalFraction = fmi3SetIntervalFraction(c: [Instance], vr: [*const Vr], nvr: [usize], counters: [*const UInt64], resolutions: [*const UInt64]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused set_interval_fraction "clocks are";
        SetShiftDecimal = fmi3SetShiftDecimal(c: [Instance], vr: [*const Vr], nvr: [usize], shifts: [*const Float64]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused set_shift_decimal "clocks are";
        SetShiftFraction = fmi3SetShiftFraction(c: [Instance], vr: [*const Vr], nvr: [usize], counters: [*const UInt64], resolutions: [*const UInt64]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused set_shift_fraction "clocks are";
        EvaluateDiscreteStates = fmi3EvaluateDiscreteStates(c: [Instance]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused evaluate_discrete_states "discrete-state evaluation (providesEvaluateDiscreteStates=\"false\") is";
        UpdateDiscreteStates = fmi3UpdateDiscreteStates(c: [Instance], need_update: [*mut Boolean], terminate: [*mut Boolean], nominals_changed: [*mut Boolean], values_changed: [*mut Boolean], next_defined: [*mut Boolean], next_time: [*mut Float64]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused update_discrete_states "event mode (hasEventMode=\"false\") is";
        EnterContinuousTimeMode = fmi3EnterContinuousTimeMode(c: [Instance]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused enter_continuous_time_mode "Model Exchange is";
        CompletedIntegratorStep = fmi3CompletedIntegratorStep(c: [Instance], no_set_prior: [Boolean], enter_event_mode: [*mut Boolean], terminate: [*mut Boolean]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused completed_integrator_step "Model Exchange is";
        SetTime = fmi3SetTime(c: [Instance], time: [Float64]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused set_time "Model Exchange is";
        SetContinuousStates = fmi3SetContinuousStates(c: [Instance], x: [*const Float64], n: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused set_continuous_states "Model Exchange is";
        GetContinuousStateDerivatives = fmi3GetContinuousStateDerivatives(c: [Instance], dx: [*mut Float64], n: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_continuous_state_derivatives "Model Exchange is";
        GetEventIndicators = fmi3GetEventIndicators(c: [Instance], z: [*mut Float64], n: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_event_indicators "Model Exchange is";
        GetContinuousStates = fmi3GetContinuousStates(c: [Instance], x: [*mut Float64], n: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_continuous_states "Model Exchange is";
        GetNominalsOfContinuousStates = fmi3GetNominalsOfContinuousStates(c: [Instance], nominals: [*mut Float64], n: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_nominals_of_continuous_states "Model Exchange is";
        GetNumberOfEventIndicators = fmi3GetNumberOfEventIndicators(c: [Instance], n: [*mut usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_number_of_event_indicators "Model Exchange is";
        GetNumberOfContinuousStates = fmi3GetNumberOfContinuousStates(c: [Instance], n: [*mut usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_number_of_continuous_states "Model Exchange is";
        EnterStepMode = fmi3EnterStepMode(c: [Instance]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused enter_step_mode "event mode (hasEventMode=\"false\"; the FMU is in step mode after fmi3ExitInitializationMode) is";
        GetOutputDerivatives = fmi3GetOutputDerivatives(c: [Instance], vr: [*const Vr], nvr: [usize], orders: [*const Int32], values: [*mut Float64], n_values: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused get_output_derivatives "output derivatives (maxOutputDerivativeOrder=\"0\") are";
        DoStep = fmi3DoStep(c: [Instance], t: [Float64], h: [Float64], no_set_prior: [Boolean], event_handling_needed: [*mut Boolean], terminate_simulation: [*mut Boolean], early_return: [*mut Boolean], last_successful_time: [*mut Float64]) -> Status,
            mask STEP, for [DoStep], reaches [], own do_step;
        ActivateModelPartition = fmi3ActivateModelPartition(c: [Instance], clock: [Vr], time: [Float64]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], refused activate_model_partition "Scheduled Execution is";
    } };
}

crate::fmi3_functions!(__fmi_calls(Fmi3));

/// Exports every FMI 3.0 function for a model type under its C name. Use it
/// once, in the root of a `cdylib` crate:
///
/// ```ignore
/// fmi_runtime::export_fmi3!(rtoc_fmus::controller::Controller);
/// ```
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        $crate::fmi3_functions!(__fmi_exports(fmi3 Fmi3 $model));
    };
}

/// What an FMI 3.0 importer loads: the table's functions as typed pointers.
pub mod import {
    crate::fmi3_functions!(__fmi_imports(fmi3));
}

/// The FMI 3.0 Co-Simulation front.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fmi3;

impl Front for Fmi3 {
    type Call = Call;
    const STANDARD: Standard = Standard::Fmi3;
    const INSTANTIATE: Call = Call::InstantiateCoSimulation;

    /// Inlined as [`Fmi2`](crate::fmi2::Fmi2)'s (whose steps are the ones
    /// measured).
    #[inline]
    fn call(op: Op) -> Call {
        call_of(op)
    }

    /// FMI 3.0 section 3.2 for Co-Simulation without event mode:
    /// `StepComplete` is `StepMode`.
    fn state_name(state: MachineState) -> &'static str {
        match state {
            MachineState::Instantiated => "Instantiated",
            MachineState::InitializationMode => "InitializationMode",
            MachineState::StepComplete => "StepMode",
            MachineState::Terminated => "Terminated",
            MachineState::Error => "Error (after fmi3Error)",
            MachineState::Fatal => "Fatal (after fmi3Fatal)",
        }
    }

    /// Names the functions of the table that do reach the variable.
    fn wrong_type(call: Call, v: &Variable, vr: u32) -> String {
        let bit = Access::of(&v.ty).bit();
        let accessors: Vec<&str> = Call::ALL
            .iter()
            .filter(|c| c.reaches() & bit != 0)
            .map(|c| c.name())
            .collect();
        format!(
            "variable `{}` (value reference {vr}) is {}: {} cannot reach it, use {}",
            v.name,
            Standard::Fmi3.type_name(&v.ty),
            call.name(),
            accessors.join("/")
        )
    }
}

impl CApi for Fmi3 {
    const SERIALIZED_SIZE: Call = Call::SerializedFmuStateSize;
    const NAMES: (&'static str, &'static str) = ("valueReferences", "values");

    /// `nValues` (every variable is a scalar) and the independent variable
    /// (`time` is a Float64, read only).
    fn check<M: Model>(
        inst: &mut Instance<M, Self>,
        call: Call,
        vrs: &[u32],
        n_values: usize,
    ) -> Result<(), Status> {
        let info = M::info();
        if n_values != vrs.len() {
            let msg = format!(
                "nValues = {n_values} but nValueReferences = {}: every variable of {} is a scalar",
                vrs.len(),
                info.model_identifier
            );
            return Err(inst.reject(call, &msg));
        }
        let time = info.time_vr();
        if call != Call::GetFloat64 && vrs.contains(&time) {
            let msg = if call == Call::SetFloat64 {
                format!(
                    "`time` (value reference {time}) is the independent variable: it cannot be set"
                )
            } else {
                format!(
                    "variable `time` (value reference {time}) is Float64: {} cannot reach it, use {}",
                    call.name(),
                    Call::GetFloat64.name()
                )
            };
            return Err(inst.reject(call, &msg));
        }
        Ok(())
    }
}
