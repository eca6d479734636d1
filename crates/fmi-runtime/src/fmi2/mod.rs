//! The FMI 2.0 Co-Simulation front: its table of C functions
//! ([`fmi2_functions!`](crate::fmi2_functions)), and what FMI 2.0 says that
//! the shared parts ([`crate::instance`], [`crate::front`]) leave to the
//! front: the names of its states and the wording of a type mismatch.
//!
//! * [`types`]: the C types of `fmi2TypesPlatform.h` / `fmi2FunctionTypes.h`;
//! * [`ffi`]: the functions of the table that are FMI 2.0's own;
//! * [`Call`] and [`FUNCTIONS`]: generated from the table, as are the
//!   exported functions ([`export_fmi2!`](crate::export_fmi2)) and
//!   [`import::Functions`], the typed pointers an importer loads.

pub mod ffi;
pub mod types;

#[cfg(test)]
pub(crate) mod tests;

use fmi_schema::{Standard, Variable};

use crate::front::CApi;
use crate::instance::mask::*;
use crate::instance::{Call as _, Front, Instance, MachineState, Op};
use crate::model::Model;
use crate::types::Status;

/// The FMI 2.0 Co-Simulation functions (FMI 2.0 sections 2.1 and 4.2), in
/// header order: each one's `Call`, C name and arguments, the states it is
/// allowed in (the masks of FMI 2.0 section 4.2.4), the operations of the
/// instance it serves, the variable types it reaches, and how it is
/// implemented (see [`crate::functions`] for the columns). Everything of a
/// function is here and in its implementation, nowhere else.
///
/// A macro that hands the rows to `$then!`, one of the generators of
/// [`crate::functions`].
#[macro_export]
macro_rules! fmi2_functions {
    ($then:ident ($($args:tt)*)) => { $crate::$then! { ($($args)*)
        GetTypesPlatform = fmi2GetTypesPlatform() -> String,
            mask NONE, for [], reaches [], own get_types_platform;
        GetVersion = fmi2GetVersion() -> String,
            mask NONE, for [], reaches [], own get_version;
        SetDebugLogging = fmi2SetDebugLogging(c: [Component], logging_on: [Boolean], n: [usize], categories: [*const String]) -> Status,
            mask ALL_BUT_FATAL, for [SetDebugLogging], reaches [], own set_debug_logging;
        Instantiate = fmi2Instantiate(name: [String], fmu_type: [Type], guid: [String], resources: [String], functions: [*const Callbacks], visible: [Boolean], logging_on: [Boolean]) -> Component,
            mask NONE, for [], reaches [], own instantiate;
        FreeInstance = fmi2FreeInstance(c: [Component]) -> (),
            mask ALL_BUT_FATAL, for [], reaches [], shared free_instance;
        SetupExperiment = fmi2SetupExperiment(c: [Component], tolerance_defined: [Boolean], tolerance: [Real], start: [Real], stop_defined: [Boolean], stop: [Real]) -> Status,
            mask INSTANTIATED, for [SetupExperiment], reaches [], own setup_experiment;
        EnterInitializationMode = fmi2EnterInitializationMode(c: [Component]) -> Status,
            mask INSTANTIATED, for [EnterInitializationMode], reaches [], own enter_initialization_mode;
        ExitInitializationMode = fmi2ExitInitializationMode(c: [Component]) -> Status,
            mask INIT, for [ExitInitializationMode], reaches [], shared exit_initialization_mode;
        Terminate = fmi2Terminate(c: [Component]) -> Status,
            mask STEP, for [Terminate], reaches [], shared terminate;
        Reset = fmi2Reset(c: [Component]) -> Status,
            mask ALL_BUT_FATAL, for [Reset], reaches [], shared reset;
        GetReal = fmi2GetReal(c: [Component], vr: [*const Vr], nvr: [usize], value: [*mut Real]) -> Status,
            mask INIT | STEP | TERMINATED | ERROR, for [GetReal], reaches [Real], own get_real;
        // FMI 2.0 section 2.2.7: enumerations are accessed as Integers.
        GetInteger = fmi2GetInteger(c: [Component], vr: [*const Vr], nvr: [usize], value: [*mut Integer]) -> Status,
            mask INIT | STEP | TERMINATED | ERROR, for [GetInteger GetEnumeration], reaches [Integer Enumeration], own get_integer;
        GetBoolean = fmi2GetBoolean(c: [Component], vr: [*const Vr], nvr: [usize], value: [*mut Boolean]) -> Status,
            mask INIT | STEP | TERMINATED | ERROR, for [GetBoolean], reaches [Boolean], own get_boolean;
        GetString = fmi2GetString(c: [Component], vr: [*const Vr], nvr: [usize], value: [*mut String]) -> Status,
            mask INIT | STEP | TERMINATED | ERROR, for [GetString], reaches [String], own get_string;
        SetReal = fmi2SetReal(c: [Component], vr: [*const Vr], nvr: [usize], value: [*const Real]) -> Status,
            mask INSTANTIATED | INIT | STEP, for [SetReal], reaches [Real], own set_real;
        SetInteger = fmi2SetInteger(c: [Component], vr: [*const Vr], nvr: [usize], value: [*const Integer]) -> Status,
            mask INSTANTIATED | INIT | STEP, for [SetInteger SetEnumeration], reaches [Integer Enumeration], own set_integer;
        SetBoolean = fmi2SetBoolean(c: [Component], vr: [*const Vr], nvr: [usize], value: [*const Boolean]) -> Status,
            mask INSTANTIATED | INIT | STEP, for [SetBoolean], reaches [Boolean], own set_boolean;
        SetString = fmi2SetString(c: [Component], vr: [*const Vr], nvr: [usize], value: [*const String]) -> Status,
            mask INSTANTIATED | INIT | STEP, for [SetString], reaches [String], own set_string;
        GetFmuState = fmi2GetFMUstate(c: [Component], state: [*mut FmuState]) -> Status,
            mask ALL_BUT_FATAL, for [GetFmuState], reaches [], shared get_fmu_state;
        SetFmuState = fmi2SetFMUstate(c: [Component], state: [FmuState]) -> Status,
            mask ALL_BUT_FATAL, for [SetFmuState], reaches [], shared set_fmu_state;
        FreeFmuState = fmi2FreeFMUstate(c: [Component], state: [*mut FmuState]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], shared free_fmu_state;
        SerializedFmuStateSize = fmi2SerializedFMUstateSize(c: [Component], state: [FmuState], size: [*mut usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], shared serialized_fmu_state_size;
        SerializeFmuState = fmi2SerializeFMUstate(c: [Component], state: [FmuState], bytes: [*mut Byte], size: [usize]) -> Status,
            mask ALL_BUT_FATAL, for [], reaches [], own serialize_fmu_state;
        DeserializeFmuState = fmi2DeSerializeFMUstate(c: [Component], bytes: [*const Byte], size: [usize], state: [*mut FmuState]) -> Status,
            mask ALL_BUT_FATAL, for [DeserializeFmuState], reaches [], own deserialize_fmu_state;
        GetDirectionalDerivative = fmi2GetDirectionalDerivative(c: [Component], unknown: [*const Vr], n_unknown: [usize], known: [*const Vr], n_known: [usize], dv_known: [*const Real], dv_unknown: [*mut Real]) -> Status,
            mask INIT | STEP | TERMINATED | ERROR, for [], reaches [],
            refused get_directional_derivative "directional derivatives (providesDirectionalDerivative=\"false\") are";
        SetRealInputDerivatives = fmi2SetRealInputDerivatives(c: [Component], vr: [*const Vr], nvr: [usize], order: [*const Integer], value: [*const Real]) -> Status,
            mask INSTANTIATED | INIT | STEP, for [], reaches [],
            refused set_real_input_derivatives "input derivatives (canInterpolateInputs=\"false\") are";
        GetRealOutputDerivatives = fmi2GetRealOutputDerivatives(c: [Component], vr: [*const Vr], nvr: [usize], order: [*const Integer], value: [*mut Real]) -> Status,
            mask STEP | TERMINATED | ERROR, for [], reaches [],
            refused get_real_output_derivatives "output derivatives (maxOutputDerivativeOrder=\"0\") are";
        DoStep = fmi2DoStep(c: [Component], t: [Real], h: [Real], no_set_prior: [Boolean]) -> Status,
            mask STEP, for [DoStep], reaches [], own do_step;
        // stepInProgress never occurs; answered in stepComplete with the reason.
        CancelStep = fmi2CancelStep(c: [Component]) -> Status,
            mask STEP, for [], reaches [],
            refused cancel_step "asynchronous steps (canRunAsynchronuously=\"false\") are";
        GetStatus = fmi2GetStatus(c: [Component], kind: [StatusKind], value: [*mut Status]) -> Status,
            mask STEP | TERMINATED, for [], reaches [], own get_status;
        GetRealStatus = fmi2GetRealStatus(c: [Component], kind: [StatusKind], value: [*mut Real]) -> Status,
            mask STEP | TERMINATED, for [], reaches [], own get_real_status;
        GetIntegerStatus = fmi2GetIntegerStatus(c: [Component], kind: [StatusKind], value: [*mut Integer]) -> Status,
            mask STEP | TERMINATED, for [], reaches [], own get_integer_status;
        GetBooleanStatus = fmi2GetBooleanStatus(c: [Component], kind: [StatusKind], value: [*mut Boolean]) -> Status,
            mask STEP | TERMINATED, for [], reaches [], own get_boolean_status;
        GetStringStatus = fmi2GetStringStatus(c: [Component], kind: [StatusKind], value: [*mut String]) -> Status,
            mask STEP | TERMINATED, for [], reaches [], own get_string_status;
    } };
}

crate::fmi2_functions!(__fmi_calls(Fmi2));

/// Exports the 34 FMI 2.0 Co-Simulation functions for a model type under
/// their C names. Use it once, in the root of a `cdylib` crate:
///
/// ```ignore
/// fmi_runtime::export_fmi2!(rtoc_fmus::controller::Controller);
/// ```
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        $crate::fmi2_functions!(__fmi_exports(fmi2 Fmi2 $model));
    };
}

/// What an FMI 2.0 importer loads: the table's functions as typed pointers.
pub mod import {
    crate::fmi2_functions!(__fmi_imports(fmi2));
}

/// The FMI 2.0 Co-Simulation front.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fmi2;

impl Front for Fmi2 {
    type Call = Call;
    const STANDARD: Standard = Standard::Fmi2;
    const INSTANTIATE: Call = Call::Instantiate;

    /// Inlined (across the crate boundary) so that the call of a constant
    /// operation is a constant: 81 instructions per co-simulation step.
    #[inline]
    fn call(op: Op) -> Call {
        call_of(op)
    }

    fn state_name(state: MachineState) -> &'static str {
        match state {
            MachineState::Instantiated => "Instantiated",
            MachineState::InitializationMode => "InitializationMode",
            MachineState::StepComplete => "StepComplete",
            MachineState::Terminated => "Terminated",
            MachineState::Error => "Error",
            MachineState::Fatal => "Fatal",
        }
    }

    fn wrong_type(call: Call, v: &Variable, vr: u32) -> String {
        // `fmi2GetInteger` reaches Integers: the type is the name's tail.
        let reached = call
            .name()
            .trim_start_matches("fmi2Get")
            .trim_start_matches("fmi2Set");
        format!(
            "variable `{}` (value reference {vr}) is {}, not {reached}",
            v.name,
            v.ty.name()
        )
    }
}

impl CApi for Fmi2 {
    const SERIALIZED_SIZE: Call = Call::SerializedFmuStateSize;
    const NAMES: (&'static str, &'static str) = ("vr", "value");

    /// FMI 2.0 passes one length for both arrays: nothing more to check.
    fn check<M: Model>(
        _inst: &mut Instance<M, Self>,
        _call: Call,
        _vrs: &[u32],
        _n_values: usize,
    ) -> Result<(), Status> {
        Ok(())
    }
}
