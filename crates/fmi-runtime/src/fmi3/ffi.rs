//! The FMI 3.0 functions of the table ([`crate::fmi3_functions!`]) that are
//! FMI 3.0's own, generic over the model: its instantiation, the experiment
//! at `fmi3EnterInitializationMode`, the C types of its values and the
//! independent variable, `fmi3DoStep`'s output arguments. Every function
//! goes through the frame and arrays the 2.0 functions use
//! ([`crate::front`]); the functions the standards share and those of
//! features these FMUs do not have are in the table alone.
//!
//! # Safety
//!
//! All functions are called by an FMI importer with arguments as the FMI 3.0
//! standard specifies: `instance` is null or a pointer returned by
//! `fmi3InstantiateCoSimulation` of this FMU and not yet freed; arrays have
//! the given lengths; strings are NUL-terminated. Null pointers, wrong
//! lengths and out-of-range values are checked and rejected with `fmi3Error`.

#![allow(clippy::missing_safety_doc)]

use std::ffi::c_char;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;

use fmi_schema::VarType;

use super::types::*;
use super::{Call, Fmi3};
use crate::front::{self, guard};
use crate::instance::{Call as _, Instance};
use crate::model::{LogTarget, Logger, Model};

/// `fmi3GetVersion`.
pub extern "C" fn get_version<M: Model>() -> *const c_char {
    c"3.0".as_ptr()
}

/// The logger of the callback an `fmi3Instantiate*` was given, and the
/// instance name (`None` if null).
///
/// # Safety
///
/// `instance_name` is null or NUL-terminated.
unsafe fn logger(
    instance_name: fmi3String,
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    logging_on: fmi3Boolean,
) -> (Logger, Option<String>) {
    let target = match log_message {
        Some(logger) => LogTarget::Fmi3 {
            logger,
            environment,
        },
        None => LogTarget::None,
    };
    // SAFETY: forwarded caller contract.
    let name = unsafe { front::instance_name(instance_name) };
    let log = Logger::new(
        target,
        name.as_deref().unwrap_or(""),
        logging_on != fmi3False,
    );
    (log, name)
}

/// `fmi3InstantiateCoSimulation`. Returns null on
/// failure, after logging the reason through `logMessage` (if any).
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn instantiate_co_simulation<M: Model>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    event_mode_used: fmi3Boolean,
    _early_return_allowed: fmi3Boolean,
    _required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _intermediate_update: fmi3IntermediateUpdateCallback,
) -> fmi3Instance {
    let call = Call::InstantiateCoSimulation.name();
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: a string from the importer, NUL-terminated or null.
        let (log, name) =
            unsafe { logger(instance_name, instance_environment, log_message, logging_on) };
        let id = M::info().model_identifier;
        if name.is_none() {
            log.error(&format!("{call}: instanceName is NULL"));
            return ptr::null_mut();
        }
        if event_mode_used != fmi3False {
            log.error(&format!(
                "{call}: eventModeUsed = true, but {id} has no event mode (hasEventMode=\"false\")"
            ));
            return ptr::null_mut();
        }
        if n_required_intermediate_variables > 0 {
            log.error(&format!(
                "{call}: {n_required_intermediate_variables} requiredIntermediateVariables, but {id} provides no intermediate update (providesIntermediateUpdate=\"false\")"
            ));
            return ptr::null_mut();
        }
        // The resource path may be null or anything: the models need no resources.
        // SAFETY: as above.
        let Some(token) = (unsafe { front::token(instantiation_token) }) else {
            log.error(&format!("{call}: instantiationToken is NULL"));
            return ptr::null_mut();
        };
        front::create::<M, Fmi3>(token, log)
    }));
    result.unwrap_or(ptr::null_mut())
}

/// `fmi3InstantiateModelExchange` and `fmi3InstantiateScheduledExecution`:
/// these FMUs are Co-Simulation only; null, with the reason logged.
///
/// # Safety
///
/// `instance_name` is null or NUL-terminated.
unsafe fn instantiate_other<M: Model>(
    call: Call,
    instance_name: fmi3String,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: a string from the importer, NUL-terminated or null.
        let (log, _) =
            unsafe { logger(instance_name, instance_environment, log_message, logging_on) };
        log.error(&format!(
            "{}: {} is a Co-Simulation FMU only ({}); it has no {} interface",
            call.name(),
            M::info().model_identifier,
            Call::InstantiateCoSimulation.name(),
            call.name().trim_start_matches("fmi3Instantiate")
        ));
    }));
    ptr::null_mut()
}

/// `fmi3InstantiateModelExchange`: not a Model Exchange FMU (null, with the reason logged).
pub unsafe extern "C" fn instantiate_model_exchange<M: Model>(
    instance_name: fmi3String,
    _instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let call = Call::InstantiateModelExchange;
    // SAFETY: forwarded caller contract.
    unsafe {
        instantiate_other::<M>(
            call,
            instance_name,
            logging_on,
            instance_environment,
            log_message,
        )
    }
}

/// `fmi3InstantiateScheduledExecution`: not a Scheduled Execution FMU (null,
/// with the reason logged).
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn instantiate_scheduled_execution<M: Model>(
    instance_name: fmi3String,
    _instantiation_token: fmi3String,
    _resource_path: fmi3String,
    _visible: fmi3Boolean,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    _clock_update: fmi3ClockUpdateCallback,
    _lock_preemption: fmi3LockPreemptionCallback,
    _unlock_preemption: fmi3UnlockPreemptionCallback,
) -> fmi3Instance {
    let call = Call::InstantiateScheduledExecution;
    // SAFETY: forwarded caller contract.
    unsafe {
        instantiate_other::<M>(
            call,
            instance_name,
            logging_on,
            instance_environment,
            log_message,
        )
    }
}

/// `fmi3SetDebugLogging`: the 2.0 function with a C `bool`.
pub unsafe extern "C" fn set_debug_logging<M: Model>(
    instance: fmi3Instance,
    logging_on: fmi3Boolean,
    n_categories: usize,
    categories: *const fmi3String,
) -> Status {
    let (call, on) = (Call::SetDebugLogging, logging_on != fmi3False);
    // SAFETY: forwarded caller contract.
    unsafe { front::set_debug_logging::<M, Fmi3>(instance, call, on, n_categories, categories) }
}

/// `fmi3EnterInitializationMode`: the experiment of 2.0's
/// `fmi2SetupExperiment` (with its checks), then initialisation mode.
pub unsafe extern "C" fn enter_initialization_mode<M: Model>(
    instance: fmi3Instance,
    tolerance_defined: fmi3Boolean,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3Boolean,
    stop_time: fmi3Float64,
) -> Status {
    let tolerance = (tolerance_defined != fmi3False).then_some(tolerance);
    let stop_time = (stop_time_defined != fmi3False).then_some(stop_time);
    // SAFETY: caller contract.
    unsafe {
        guard::<M, Fmi3>(instance, Call::EnterInitializationMode, |inst| {
            match inst.setup_experiment(tolerance, start_time, stop_time) {
                Status::OK => inst.enter_initialization_mode(),
                refused => refused,
            }
        })
    }
}

/// `fmi3DoStep`: the 2.0 step; no event handling is ever needed, the FMU
/// never asks to terminate and never returns early, so `lastSuccessfulTime`
/// is the instance's time after the call.
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn do_step<M: Model>(
    instance: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> Status {
    let (t, h) = (current_communication_point, communication_step_size);
    let call = Call::DoStep;
    // SAFETY: caller contract.
    unsafe {
        guard::<M, Fmi3>(instance, call, |inst| {
            for (p, name) in [
                (event_handling_needed, "eventHandlingNeeded"),
                (terminate_simulation, "terminateSimulation"),
                (early_return, "earlyReturn"),
            ] {
                if p.is_null() {
                    return inst.reject(call, &format!("{name} is NULL"));
                }
            }
            if last_successful_time.is_null() {
                return inst.reject(call, "lastSuccessfulTime is NULL");
            }
            let status = inst.do_step(t, h);
            *event_handling_needed = fmi3False;
            *terminate_simulation = fmi3False;
            *early_return = fmi3False;
            *last_successful_time = inst.time();
            status
        })
    }
}

/// `fmi3GetFloat64`: the Reals, and `time` (the instance's time).
pub unsafe extern "C" fn get_float64<M: Model>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Float64,
    n_values: usize,
) -> Status {
    let time = M::info().time_vr();
    let get = |inst: &mut Instance<M, Fmi3>, vrs: &[u32], out: &mut [f64]| {
        if !vrs.contains(&time) {
            return inst.get_real(vrs, out);
        }
        let others: Vec<u32> = vrs.iter().copied().filter(|&v| v != time).collect();
        let mut read = vec![0.0; others.len()];
        let status = inst.get_real(&others, &mut read);
        if status <= Status::Warning {
            let mut read = read.into_iter();
            for (&v, o) in vrs.iter().zip(out) {
                *o = if v == time {
                    inst.time()
                } else {
                    read.next().unwrap_or_default()
                };
            }
        }
        status
    };
    // SAFETY: caller contract.
    unsafe {
        front::get_direct(
            instance,
            Call::GetFloat64,
            (vr, nvr),
            (values, n_values),
            get,
        )
    }
}

/// `fmi3GetInt32`: the Integers.
pub unsafe extern "C" fn get_int32<M: Model>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int32,
    n_values: usize,
) -> Status {
    let get = |i: &mut Instance<M, Fmi3>, v: &[u32], o: &mut [i32]| i.get_integer(v, o);
    // SAFETY: caller contract.
    unsafe { front::get_direct(instance, Call::GetInt32, (vr, nvr), (values, n_values), get) }
}

/// `fmi3GetInt64`: the Enumerations (FMI 3.0 reaches enumerations as Int64).
pub unsafe extern "C" fn get_int64<M: Model>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int64,
    n_values: usize,
) -> Status {
    let get = |i: &mut Instance<M, Fmi3>, v: &[u32], o: &mut [i32]| i.get_enumeration(v, o);
    let (call, values) = (Call::GetInt64, (values, n_values));
    // SAFETY: caller contract.
    unsafe { front::get_converted(instance, call, (vr, nvr), values, get, i64::from) }
}

/// `fmi3GetBoolean`.
pub unsafe extern "C" fn get_boolean<M: Model>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Boolean,
    n_values: usize,
) -> Status {
    let get = |i: &mut Instance<M, Fmi3>, v: &[u32], o: &mut [bool]| i.get_boolean(v, o);
    let to_c = |b: bool| if b { fmi3True } else { fmi3False };
    let (call, values) = (Call::GetBoolean, (values, n_values));
    // SAFETY: caller contract.
    unsafe { front::get_converted(instance, call, (vr, nvr), values, get, to_c) }
}

/// `fmi3GetString`: the returned pointers stay valid until the next
/// `fmi3GetString` on this instance (or its reset or freeing).
pub unsafe extern "C" fn get_string<M: Model>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3String,
    n_values: usize,
) -> Status {
    let (call, values) = (Call::GetString, (values, n_values));
    // SAFETY: caller contract.
    unsafe { front::get_strings::<M, Fmi3>(instance, call, (vr, nvr), values) }
}

/// `fmi3SetFloat64`.
pub unsafe extern "C" fn set_float64<M: Model>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> Status {
    let set = |i: &mut Instance<M, Fmi3>, v: &[u32], x: &[f64]| i.set_real(v, x);
    // SAFETY: caller contract.
    unsafe {
        front::set_direct(
            instance,
            Call::SetFloat64,
            (vr, nvr),
            (values, n_values),
            set,
        )
    }
}

/// `fmi3SetInt32`.
pub unsafe extern "C" fn set_int32<M: Model>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int32,
    n_values: usize,
) -> Status {
    let set = |i: &mut Instance<M, Fmi3>, v: &[u32], x: &[i32]| i.set_integer(v, x);
    // SAFETY: caller contract.
    unsafe { front::set_direct(instance, Call::SetInt32, (vr, nvr), (values, n_values), set) }
}

/// `fmi3SetInt64`: the Enumerations; the value must be an item (a value
/// beyond the `i32` item numbers is refused here, naming the items).
pub unsafe extern "C" fn set_int64<M: Model>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Int64,
    n_values: usize,
) -> Status {
    let call = Call::SetInt64;
    let narrow = |inst: &mut Instance<M, Fmi3>, vr: u32, x: i64| match i32::try_from(x) {
        Ok(x) => Ok(x),
        Err(_) => {
            let info = M::info();
            match info.variable(vr).map(|v| (v, &v.ty)) {
                Some((v, VarType::Enumeration { type_name, .. })) => {
                    let allowed = info
                        .enumeration(type_name)
                        .map(|e| e.allowed())
                        .unwrap_or_default();
                    let msg = format!(
                        "`{}` = {x} is not an item of `{type_name}`: allowed {allowed}",
                        v.name
                    );
                    Err(inst.reject(call, &msg))
                }
                // Not an enumeration: the instance names what is wrong.
                _ => Ok(i32::MAX),
            }
        }
    };
    let set = |i: &mut Instance<M, Fmi3>, v: &[u32], x: &[i32]| i.set_enumeration(v, x);
    // SAFETY: caller contract.
    unsafe { front::set_converted(instance, call, (vr, nvr), (values, n_values), set, narrow) }
}

/// `fmi3SetBoolean` (any non-zero byte is true).
pub unsafe extern "C" fn set_boolean<M: Model>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Boolean,
    n_values: usize,
) -> Status {
    let set = |i: &mut Instance<M, Fmi3>, v: &[u32], x: &[bool]| i.set_boolean(v, x);
    let from_c = |_: &mut Instance<M, Fmi3>, _, x: fmi3Boolean| Ok(x != fmi3False);
    let (call, values) = (Call::SetBoolean, (values, n_values));
    // SAFETY: caller contract.
    unsafe { front::set_converted(instance, call, (vr, nvr), values, set, from_c) }
}

/// `fmi3SetString` (the strings are copied).
pub unsafe extern "C" fn set_string<M: Model>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3String,
    n_values: usize,
) -> Status {
    let (call, values) = (Call::SetString, (values, n_values));
    // SAFETY: caller contract.
    unsafe { front::set_strings::<M, Fmi3>(instance, call, (vr, nvr), values) }
}
