//! The FMI 3.0 C functions, generic over the model: the 3.0 signatures
//! converted to the safe [`Instance`] methods the 2.0 front uses.
//!
//! Every function goes through the same frame as the 2.0 functions
//! ([`crate::ffi`]'s guard: panic containment, the instance check, the
//! state-machine mask of its call), then checks its own arguments. The
//! functions whose C signature is the same in both standards (free instance,
//! exit initialisation, terminate, reset, the FMU state functions but
//! (de)serialisation) are the 2.0 ones under their 3.0 names; the functions
//! of features these FMUs do not have return `fmi3Error` with the reason.
//!
//! # Safety
//!
//! All functions are called by an FMI importer with arguments as the FMI 3.0
//! standard specifies: `instance` is null or a pointer returned by
//! `fmi3InstantiateCoSimulation` of this FMU and not yet freed; arrays have
//! the given lengths; strings are NUL-terminated. Null pointers, wrong
//! lengths and out-of-range values are checked and rejected with `fmi3Error`.

#![allow(clippy::missing_safety_doc, non_snake_case)]

use std::ffi::{CStr, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;

use super::time_vr;
use super::types::*;
use crate::ffi::{Handle, INSTANCE_MAGIC, guard, null_array, slice, slice_mut, tag, text};
use crate::instance::{Call, Front, Instance};
use crate::model::{LogTarget, Logger, Model, c_string};
use crate::table::VarType;

/// `fmi3GetVersion`.
pub extern "C" fn get_version() -> *const c_char {
    c"3.0".as_ptr()
}

/// The logger of the callback an `fmi3Instantiate*` was given.
fn logger(
    environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
    name: &str,
    logging_on: fmi3Boolean,
) -> Logger {
    let target = match log_message {
        Some(logger) => LogTarget::Fmi3 {
            logger,
            environment,
        },
        None => LogTarget::None,
    };
    Logger::new(target, name, logging_on != fmi3False)
}

/// The instance name as text (lossy if not UTF-8), `None` if null.
unsafe fn name_of(instance_name: fmi3String) -> Option<String> {
    if instance_name.is_null() {
        return None;
    }
    // SAFETY: a NUL-terminated string from the importer.
    let bytes = unsafe { CStr::from_ptr(instance_name) }.to_bytes();
    Some(String::from_utf8_lossy(bytes).into_owned())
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
    let call = "fmi3InstantiateCoSimulation";
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: strings from the importer, NUL-terminated or null.
        let name = unsafe { name_of(instance_name) };
        let log = logger(
            instance_environment,
            log_message,
            name.as_deref().unwrap_or(""),
            logging_on,
        );
        if name.is_none() {
            log.error(&format!("{call}: instanceName is NULL"));
            return ptr::null_mut();
        }
        if event_mode_used != fmi3False {
            log.error(&format!(
                "{call}: eventModeUsed = true, but {} has no event mode (hasEventMode=\"false\")",
                M::info().model_identifier
            ));
            return ptr::null_mut();
        }
        if n_required_intermediate_variables > 0 {
            log.error(&format!(
                "{call}: {n_required_intermediate_variables} requiredIntermediateVariables, but {} provides no intermediate update (providesIntermediateUpdate=\"false\")",
                M::info().model_identifier
            ));
            return ptr::null_mut();
        }
        // The resource path may be null or anything: the models need no resources.
        // SAFETY: as above.
        let token = match unsafe { text(instantiation_token) } {
            Some(Ok(t)) => t,
            Some(Err(_)) => "(not UTF-8)",
            None => {
                log.error(&format!("{call}: instantiationToken is NULL"));
                return ptr::null_mut();
            }
        };
        match Instance::<M>::with_front(Front::Fmi3, token, log) {
            Ok(instance) => Box::into_raw(Box::new(Handle {
                magic: tag::<M>(INSTANCE_MAGIC),
                instance,
            }))
            .cast::<c_void>(),
            Err(_) => ptr::null_mut(),
        }
    }));
    result.unwrap_or(ptr::null_mut())
}

/// `fmi3InstantiateModelExchange` and `fmi3InstantiateScheduledExecution`:
/// these FMUs are Co-Simulation only; null, with the reason logged.
pub unsafe fn instantiate_other<M: Model>(
    call: &str,
    instance_name: fmi3String,
    logging_on: fmi3Boolean,
    instance_environment: fmi3InstanceEnvironment,
    log_message: fmi3LogMessageCallback,
) -> fmi3Instance {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: a string from the importer, NUL-terminated or null.
        let name = unsafe { name_of(instance_name) }.unwrap_or_default();
        let log = logger(instance_environment, log_message, &name, logging_on);
        log.error(&format!(
            "{call}: {} is a Co-Simulation FMU only (fmi3InstantiateCoSimulation); it has no {} interface",
            M::info().model_identifier,
            call.trim_start_matches("fmi3Instantiate")
        ));
    }));
    ptr::null_mut()
}

/// `fmi3SetDebugLogging`: the 2.0 function with a C `bool`.
pub unsafe extern "C" fn set_debug_logging<M: Model>(
    instance: fmi3Instance,
    logging_on: fmi3Boolean,
    n_categories: usize,
    categories: *const fmi3String,
) -> Status {
    let on = std::ffi::c_int::from(logging_on != fmi3False);
    // SAFETY: forwarded caller contract.
    unsafe { crate::ffi::set_debug_logging::<M>(instance, on, n_categories, categories) }
}

/// `fmi3EnterInitializationMode`: the experiment of
/// 2.0's `fmi2SetupExperiment` (with its checks), then initialisation mode.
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
        guard::<M>(instance, Call::EnterInitializationMode, |inst| {
            match inst.setup_experiment(tolerance, start_time, stop_time) {
                Status::OK => inst.enter_initialization_mode(),
                refused => refused,
            }
        })
    }
}

/// `fmi3DoStep`: the 2.0 step; no event handling is
/// ever needed, the FMU never asks to terminate and never returns early, so
/// `lastSuccessfulTime` is the instance's time after the call.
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
        guard::<M>(instance, call, |inst| {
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

/// The checks every `fmi3Get/Set<Type>` makes before the instance's: the
/// arrays (null with a non-zero length), `nValues` (every variable is a
/// scalar) and the independent variable (`time` is a Float64, read only).
unsafe fn arrays<'a, M: Model>(
    inst: &mut Instance<M>,
    call: Call,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values_null: bool,
    n_values: usize,
) -> Result<&'a [u32], Status> {
    // SAFETY: caller contract.
    let Some(vrs) = (unsafe { slice(vr, nvr) }) else {
        return Err(null_array(inst, call, "valueReferences", nvr));
    };
    if values_null && n_values > 0 {
        return Err(null_array(inst, call, "values", n_values));
    }
    if n_values != nvr {
        let msg = format!(
            "nValues = {n_values} but nValueReferences = {nvr}: every variable of {} is a scalar",
            M::info().model_identifier
        );
        return Err(inst.reject(call, &msg));
    }
    let time = time_vr(M::info());
    let reads_time = matches!(call, Call::GetReal);
    if !reads_time && vrs.contains(&time) {
        let msg = if matches!(call, Call::SetReal) {
            format!("`time` (value reference {time}) is the independent variable: it cannot be set")
        } else {
            format!(
                "variable `time` (value reference {time}) is Float64: {} cannot reach it, use fmi3GetFloat64",
                call.name_in(Front::Fmi3)
            )
        };
        return Err(inst.reject(call, &msg));
    }
    Ok(vrs)
}

/// The output array of a get (checked by [`arrays`]).
unsafe fn output<'a, T>(values: *mut T, n: usize) -> &'a mut [T] {
    // SAFETY: checked by `arrays`: non-null or `n == 0`.
    unsafe { slice_mut(values, n) }.expect("checked by arrays")
}

/// The input array of a set (checked by [`arrays`]).
unsafe fn input<'a, T>(values: *const T, n: usize) -> &'a [T] {
    // SAFETY: checked by `arrays`: non-null or `n == 0`.
    unsafe { slice(values, n) }.expect("checked by arrays")
}

/// The shared body of the `fmi3Get<Type>`s: the instance's get into a
/// buffer of the Rust type, converted into the caller's array only when
/// every check has passed.
#[allow(clippy::too_many_arguments)]
unsafe fn get_values<M: Model, T: Copy + Default, C>(
    instance: fmi3Instance,
    call: Call,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut C,
    n_values: usize,
    get: impl FnOnce(&mut Instance<M>, &[u32], &mut [T]) -> Status,
    convert: impl Fn(T) -> C,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(instance, call, |inst| {
            let vrs = match arrays(inst, call, vr, nvr, values.is_null(), n_values) {
                Ok(vrs) => vrs,
                Err(status) => return status,
            };
            let mut buffer = vec![T::default(); nvr];
            let status = get(inst, vrs, &mut buffer);
            if status <= Status::Warning {
                for (o, x) in output(values, n_values).iter_mut().zip(buffer) {
                    *o = convert(x);
                }
            }
            status
        })
    }
}

/// The shared body of the `fmi3Set<Type>`s: the caller's values converted,
/// then the instance's set (which checks every value before it sets any).
#[allow(clippy::too_many_arguments)]
unsafe fn set_values<M: Model, T, C: Copy>(
    instance: fmi3Instance,
    call: Call,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const C,
    n_values: usize,
    set: impl FnOnce(&mut Instance<M>, &[u32], &[T]) -> Status,
    convert: impl Fn(&mut Instance<M>, u32, C) -> Result<T, Status>,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(instance, call, |inst| {
            let vrs = match arrays(inst, call, vr, nvr, values.is_null(), n_values) {
                Ok(vrs) => vrs,
                Err(status) => return status,
            };
            let values = input(values, n_values);
            let mut converted = Vec::with_capacity(nvr);
            for (&vr, &x) in vrs.iter().zip(values) {
                match convert(inst, vr, x) {
                    Ok(v) => converted.push(v),
                    Err(status) => return status,
                }
            }
            set(inst, vrs, &converted)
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
    let time = time_vr(M::info());
    let get = |inst: &mut Instance<M>, vrs: &[u32], out: &mut [f64]| {
        if !vrs.contains(&time) {
            return inst.get_real(vrs, out);
        }
        let others: Vec<u32> = vrs.iter().copied().filter(|&v| v != time).collect();
        let mut read = vec![0.0; others.len()];
        let status = inst.get_real(&others, &mut read);
        let mut read = read.into_iter();
        for (&v, o) in vrs.iter().zip(out) {
            *o = if v == time {
                inst.time()
            } else {
                read.next().unwrap_or_default()
            };
        }
        status
    };
    // SAFETY: caller contract.
    unsafe {
        get_values::<M, f64, f64>(
            instance,
            Call::GetReal,
            vr,
            nvr,
            values,
            n_values,
            get,
            |x| x,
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
    // SAFETY: caller contract.
    unsafe {
        get_values::<M, i32, i32>(
            instance,
            Call::GetInteger,
            vr,
            nvr,
            values,
            n_values,
            |i, v, o| i.get_integer(v, o),
            |x| x,
        )
    }
}

/// `fmi3GetInt64`: the Enumerations (FMI 3.0 reaches enumerations as Int64).
pub unsafe extern "C" fn get_int64<M: Model>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Int64,
    n_values: usize,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        get_values::<M, i32, i64>(
            instance,
            Call::GetInt64,
            vr,
            nvr,
            values,
            n_values,
            |i, v, o| i.get_enumeration(v, o),
            i64::from,
        )
    }
}

/// `fmi3GetBoolean`.
pub unsafe extern "C" fn get_boolean<M: Model>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut fmi3Boolean,
    n_values: usize,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        get_values::<M, bool, fmi3Boolean>(
            instance,
            Call::GetBoolean,
            vr,
            nvr,
            values,
            n_values,
            |i, v, o| i.get_boolean(v, o),
            |b| if b { fmi3True } else { fmi3False },
        )
    }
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
    let call = Call::GetString;
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(instance, call, |inst| {
            let vrs = match arrays(inst, call, vr, nvr, values.is_null(), n_values) {
                Ok(vrs) => vrs,
                Err(status) => return status,
            };
            let mut strings = vec![String::new(); nvr];
            let status = inst.get_string(vrs, &mut strings);
            if status <= Status::Warning {
                inst.strings = strings.iter().map(|s| c_string(s)).collect();
                for (o, s) in output(values, n_values).iter_mut().zip(&inst.strings) {
                    *o = s.as_ptr();
                }
            }
            status
        })
    }
}

/// `fmi3SetFloat64`.
pub unsafe extern "C" fn set_float64<M: Model>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Float64,
    n_values: usize,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        set_values::<M, f64, f64>(
            instance,
            Call::SetReal,
            vr,
            nvr,
            values,
            n_values,
            |i, v, x| i.set_real(v, x),
            |_, _, x| Ok(x),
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
    // SAFETY: caller contract.
    unsafe {
        set_values::<M, i32, i32>(
            instance,
            Call::SetInteger,
            vr,
            nvr,
            values,
            n_values,
            |i, v, x| i.set_integer(v, x),
            |_, _, x| Ok(x),
        )
    }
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
    let narrow = |inst: &mut Instance<M>, vr: u32, x: i64| match i32::try_from(x) {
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
    // SAFETY: caller contract.
    unsafe {
        set_values::<M, i32, i64>(
            instance,
            call,
            vr,
            nvr,
            values,
            n_values,
            |i, v, x| i.set_enumeration(v, x),
            narrow,
        )
    }
}

/// `fmi3SetBoolean` (any non-zero byte is true).
pub unsafe extern "C" fn set_boolean<M: Model>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3Boolean,
    n_values: usize,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        set_values::<M, bool, fmi3Boolean>(
            instance,
            Call::SetBoolean,
            vr,
            nvr,
            values,
            n_values,
            |i, v, x| i.set_boolean(v, x),
            |_, _, x| Ok(x != fmi3False),
        )
    }
}

/// `fmi3SetString` (the strings are copied).
pub unsafe extern "C" fn set_string<M: Model>(
    instance: fmi3Instance,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const fmi3String,
    n_values: usize,
) -> Status {
    let call = Call::SetString;
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(instance, call, |inst| {
            let vrs = match arrays(inst, call, vr, nvr, values.is_null(), n_values) {
                Ok(vrs) => vrs,
                Err(status) => return status,
            };
            let values = input(values, n_values);
            let mut strings = Vec::with_capacity(nvr);
            for (i, &p) in values.iter().enumerate() {
                match text(p) {
                    Some(Ok(s)) => strings.push(s),
                    Some(Err(_)) => {
                        let msg = format!("values[{i}] (vr {}) is not valid UTF-8", vrs[i]);
                        return inst.reject(call, &msg);
                    }
                    None => {
                        return inst.reject(call, &format!("values[{i}] (vr {}) is NULL", vrs[i]));
                    }
                }
            }
            inst.set_string(vrs, &strings)
        })
    }
}

/// `fmi3SerializeFMUState`: the 2.0 function with `fmi3Byte`s.
pub unsafe extern "C" fn serialize_fmu_state<M: Model>(
    instance: fmi3Instance,
    state: fmi3FMUState,
    serialized: *mut fmi3Byte,
    size: usize,
) -> Status {
    // SAFETY: forwarded caller contract (a byte is a byte).
    unsafe { crate::ffi::serialize_fmu_state::<M>(instance, state, serialized.cast(), size) }
}

/// `fmi3DeserializeFMUState`: the 2.0 function with `fmi3Byte`s.
pub unsafe extern "C" fn deserialize_fmu_state<M: Model>(
    instance: fmi3Instance,
    serialized: *const fmi3Byte,
    size: usize,
    state: *mut fmi3FMUState,
) -> Status {
    // SAFETY: forwarded caller contract (a byte is a byte).
    unsafe { crate::ffi::deserialize_fmu_state::<M>(instance, serialized.cast(), size, state) }
}

/// A function of a feature these FMUs do not have: `fmi3Error`, with the
/// reason logged (or `fmi3Error` alone for a null or foreign instance).
pub unsafe fn unsupported<M: Model>(
    instance: fmi3Instance,
    name: &'static str,
    what: &str,
) -> Status {
    let index = EXPORTED_FUNCTIONS
        .iter()
        .position(|&f| f == name)
        .expect("an unsupported function is a function of the header");
    let call = Call::Unsupported(u8::try_from(index).expect("fewer than 256 functions"));
    // SAFETY: caller contract.
    unsafe { guard::<M>(instance, call, |inst| inst.unsupported(call, what)) }
}

/// The names of every function of the FMI 3.0 header (`fmi3Functions.h`),
/// all of which an FMI 3.0 FMU exports, in header order.
pub const EXPORTED_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3EnterEventMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt8",
    "fmi3GetUInt8",
    "fmi3GetInt16",
    "fmi3GetUInt16",
    "fmi3GetInt32",
    "fmi3GetUInt32",
    "fmi3GetInt64",
    "fmi3GetUInt64",
    "fmi3GetBoolean",
    "fmi3GetString",
    "fmi3GetBinary",
    "fmi3GetClock",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt8",
    "fmi3SetUInt8",
    "fmi3SetInt16",
    "fmi3SetUInt16",
    "fmi3SetInt32",
    "fmi3SetUInt32",
    "fmi3SetInt64",
    "fmi3SetUInt64",
    "fmi3SetBoolean",
    "fmi3SetString",
    "fmi3SetBinary",
    "fmi3SetClock",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3EnterStepMode",
    "fmi3GetOutputDerivatives",
    "fmi3DoStep",
    "fmi3ActivateModelPartition",
];

/// Exports every FMI 3.0 function for a model type under its C name. Use it
/// once, in the root of a `cdylib` crate:
///
/// ```ignore
/// fmi_layer::export_fmi3!(rtoc_fmus::controller::Controller);
/// ```
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        $crate::__export_fmi3_fns! { $model;
            fmi3SetDebugLogging = set_debug_logging(c: [Instance], logging_on: [Boolean], n: [usize], categories: [*const String]) -> Status;
            fmi3InstantiateCoSimulation = instantiate_co_simulation(name: [String], token: [String], resources: [String], visible: [Boolean], logging_on: [Boolean], event_mode_used: [Boolean], early_return_allowed: [Boolean], required: [*const Vr], n_required: [usize], environment: [Environment], log_message: [LogMessage], intermediate_update: [IntermediateUpdate]) -> Instance;
            fmi3EnterInitializationMode = enter_initialization_mode(c: [Instance], tolerance_defined: [Boolean], tolerance: [Float64], start: [Float64], stop_defined: [Boolean], stop: [Float64]) -> Status;
            fmi3GetFloat64 = get_float64(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut Float64], n_values: [usize]) -> Status;
            fmi3GetInt32 = get_int32(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut Int32], n_values: [usize]) -> Status;
            fmi3GetInt64 = get_int64(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut Int64], n_values: [usize]) -> Status;
            fmi3GetBoolean = get_boolean(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut Boolean], n_values: [usize]) -> Status;
            fmi3GetString = get_string(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut String], n_values: [usize]) -> Status;
            fmi3SetFloat64 = set_float64(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const Float64], n_values: [usize]) -> Status;
            fmi3SetInt32 = set_int32(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const Int32], n_values: [usize]) -> Status;
            fmi3SetInt64 = set_int64(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const Int64], n_values: [usize]) -> Status;
            fmi3SetBoolean = set_boolean(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const Boolean], n_values: [usize]) -> Status;
            fmi3SetString = set_string(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const String], n_values: [usize]) -> Status;
            fmi3SerializeFMUState = serialize_fmu_state(c: [Instance], state: [FmuState], bytes: [*mut Byte], size: [usize]) -> Status;
            fmi3DeserializeFMUState = deserialize_fmu_state(c: [Instance], bytes: [*const Byte], size: [usize], state: [*mut FmuState]) -> Status;
            fmi3DoStep = do_step(c: [Instance], t: [Float64], h: [Float64], no_set_prior: [Boolean], event_handling_needed: [*mut Boolean], terminate_simulation: [*mut Boolean], early_return: [*mut Boolean], last_successful_time: [*mut Float64]) -> Status;
        }

        // The functions whose C signature FMI 3.0 kept from 2.0.
        $crate::__export_fmi3_shared! { $model;
            fmi3FreeInstance = free_instance(c: [Instance]) -> ();
            fmi3ExitInitializationMode = exit_initialization_mode(c: [Instance]) -> Status;
            fmi3Terminate = terminate(c: [Instance]) -> Status;
            fmi3Reset = reset(c: [Instance]) -> Status;
            fmi3GetFMUState = get_fmu_state(c: [Instance], state: [*mut FmuState]) -> Status;
            fmi3SetFMUState = set_fmu_state(c: [Instance], state: [FmuState]) -> Status;
            fmi3FreeFMUState = free_fmu_state(c: [Instance], state: [*mut FmuState]) -> Status;
            fmi3SerializedFMUStateSize = serialized_fmu_state_size(c: [Instance], state: [FmuState], size: [*mut usize]) -> Status;
        }

        // What these FMUs do not have: fmi3Error with the reason.
        $crate::__export_fmi3_unsupported! { $model;
            fmi3EnterEventMode("event mode (hasEventMode=\"false\") is")(c: [Instance]);
            fmi3GetFloat32("Float32 variables are")(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut Float32], n_values: [usize]);
            fmi3GetInt8("Int8 variables are")(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut Int8], n_values: [usize]);
            fmi3GetUInt8("UInt8 variables are")(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut UInt8], n_values: [usize]);
            fmi3GetInt16("Int16 variables are")(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut Int16], n_values: [usize]);
            fmi3GetUInt16("UInt16 variables are")(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut UInt16], n_values: [usize]);
            fmi3GetUInt32("UInt32 variables are")(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut UInt32], n_values: [usize]);
            fmi3GetUInt64("UInt64 variables are")(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut UInt64], n_values: [usize]);
            fmi3GetBinary("Binary variables are")(c: [Instance], vr: [*const Vr], nvr: [usize], sizes: [*mut usize], values: [*mut Binary], n_values: [usize]);
            fmi3GetClock("clocks are")(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*mut Clock]);
            fmi3SetFloat32("Float32 variables are")(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const Float32], n_values: [usize]);
            fmi3SetInt8("Int8 variables are")(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const Int8], n_values: [usize]);
            fmi3SetUInt8("UInt8 variables are")(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const UInt8], n_values: [usize]);
            fmi3SetInt16("Int16 variables are")(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const Int16], n_values: [usize]);
            fmi3SetUInt16("UInt16 variables are")(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const UInt16], n_values: [usize]);
            fmi3SetUInt32("UInt32 variables are")(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const UInt32], n_values: [usize]);
            fmi3SetUInt64("UInt64 variables are")(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const UInt64], n_values: [usize]);
            fmi3SetBinary("Binary variables are")(c: [Instance], vr: [*const Vr], nvr: [usize], sizes: [*const usize], values: [*const Binary], n_values: [usize]);
            fmi3SetClock("clocks are")(c: [Instance], vr: [*const Vr], nvr: [usize], values: [*const Clock]);
            fmi3GetNumberOfVariableDependencies("dependency queries (providesPerElementDependencies=\"false\"; see ModelStructure) are")(c: [Instance], vr: [Vr], n: [*mut usize]);
            fmi3GetVariableDependencies("dependency queries (providesPerElementDependencies=\"false\"; see ModelStructure) are")(c: [Instance], dependent: [Vr], element_dependent: [*mut usize], independents: [*mut Vr], element_independents: [*mut usize], kinds: [*mut DependencyKind], n: [usize]);
            fmi3GetDirectionalDerivative("directional derivatives (providesDirectionalDerivatives=\"false\") are")(c: [Instance], unknowns: [*const Vr], n_unknowns: [usize], knowns: [*const Vr], n_knowns: [usize], seed: [*const Float64], n_seed: [usize], sensitivity: [*mut Float64], n_sensitivity: [usize]);
            fmi3GetAdjointDerivative("adjoint derivatives (providesAdjointDerivatives=\"false\") are")(c: [Instance], unknowns: [*const Vr], n_unknowns: [usize], knowns: [*const Vr], n_knowns: [usize], seed: [*const Float64], n_seed: [usize], sensitivity: [*mut Float64], n_sensitivity: [usize]);
            fmi3EnterConfigurationMode("configuration mode (no structural parameters) is")(c: [Instance]);
            fmi3ExitConfigurationMode("configuration mode (no structural parameters) is")(c: [Instance]);
            fmi3GetIntervalDecimal("clocks are")(c: [Instance], vr: [*const Vr], nvr: [usize], intervals: [*mut Float64], qualifiers: [*mut IntervalQualifier]);
            fmi3GetIntervalFraction("clocks are")(c: [Instance], vr: [*const Vr], nvr: [usize], counters: [*mut UInt64], resolutions: [*mut UInt64], qualifiers: [*mut IntervalQualifier]);
            fmi3GetShiftDecimal("clocks are")(c: [Instance], vr: [*const Vr], nvr: [usize], shifts: [*mut Float64]);
            fmi3GetShiftFraction("clocks are")(c: [Instance], vr: [*const Vr], nvr: [usize], counters: [*mut UInt64], resolutions: [*mut UInt64]);
            fmi3SetIntervalDecimal("clocks are")(c: [Instance], vr: [*const Vr], nvr: [usize], intervals: [*const Float64]);
            fmi3SetIntervalFraction("clocks are")(c: [Instance], vr: [*const Vr], nvr: [usize], counters: [*const UInt64], resolutions: [*const UInt64]);
            fmi3SetShiftDecimal("clocks are")(c: [Instance], vr: [*const Vr], nvr: [usize], shifts: [*const Float64]);
            fmi3SetShiftFraction("clocks are")(c: [Instance], vr: [*const Vr], nvr: [usize], counters: [*const UInt64], resolutions: [*const UInt64]);
            fmi3EvaluateDiscreteStates("discrete-state evaluation (providesEvaluateDiscreteStates=\"false\") is")(c: [Instance]);
            fmi3UpdateDiscreteStates("event mode (hasEventMode=\"false\") is")(c: [Instance], need_update: [*mut Boolean], terminate: [*mut Boolean], nominals_changed: [*mut Boolean], values_changed: [*mut Boolean], next_defined: [*mut Boolean], next_time: [*mut Float64]);
            fmi3EnterContinuousTimeMode("Model Exchange is")(c: [Instance]);
            fmi3CompletedIntegratorStep("Model Exchange is")(c: [Instance], no_set_prior: [Boolean], enter_event_mode: [*mut Boolean], terminate: [*mut Boolean]);
            fmi3SetTime("Model Exchange is")(c: [Instance], time: [Float64]);
            fmi3SetContinuousStates("Model Exchange is")(c: [Instance], x: [*const Float64], n: [usize]);
            fmi3GetContinuousStateDerivatives("Model Exchange is")(c: [Instance], dx: [*mut Float64], n: [usize]);
            fmi3GetEventIndicators("Model Exchange is")(c: [Instance], z: [*mut Float64], n: [usize]);
            fmi3GetContinuousStates("Model Exchange is")(c: [Instance], x: [*mut Float64], n: [usize]);
            fmi3GetNominalsOfContinuousStates("Model Exchange is")(c: [Instance], nominals: [*mut Float64], n: [usize]);
            fmi3GetNumberOfEventIndicators("Model Exchange is")(c: [Instance], n: [*mut usize]);
            fmi3GetNumberOfContinuousStates("Model Exchange is")(c: [Instance], n: [*mut usize]);
            fmi3EnterStepMode("event mode (hasEventMode=\"false\"; the FMU is in step mode after fmi3ExitInitializationMode) is")(c: [Instance]);
            fmi3GetOutputDerivatives("output derivatives (maxOutputDerivativeOrder=\"0\") are")(c: [Instance], vr: [*const Vr], nvr: [usize], orders: [*const Int32], values: [*mut Float64], n_values: [usize]);
            fmi3ActivateModelPartition("Scheduled Execution is")(c: [Instance], clock: [Vr], time: [Float64]);
        }

        /// `fmi3GetVersion`.
        #[unsafe(no_mangle)]
        pub extern "C" fn fmi3GetVersion() -> *const ::std::ffi::c_char {
            $crate::fmi3::ffi::get_version()
        }

        /// `fmi3InstantiateModelExchange`: not a Model Exchange FMU (null, with the reason logged).
        ///
        /// # Safety
        ///
        /// Called by an FMI importer with arguments as the FMI 3.0 standard specifies.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn fmi3InstantiateModelExchange(
            name: $crate::fmi3::types::fmi3String,
            _token: $crate::fmi3::types::fmi3String,
            _resources: $crate::fmi3::types::fmi3String,
            _visible: $crate::fmi3::types::fmi3Boolean,
            logging_on: $crate::fmi3::types::fmi3Boolean,
            environment: $crate::fmi3::types::fmi3InstanceEnvironment,
            log_message: $crate::fmi3::types::fmi3LogMessageCallback,
        ) -> $crate::fmi3::types::fmi3Instance {
            // SAFETY: forwarded caller contract.
            unsafe {
                $crate::fmi3::ffi::instantiate_other::<$model>(
                    "fmi3InstantiateModelExchange", name, logging_on, environment, log_message,
                )
            }
        }

        /// `fmi3InstantiateScheduledExecution`: not a Scheduled Execution FMU (null, with the reason logged).
        ///
        /// # Safety
        ///
        /// Called by an FMI importer with arguments as the FMI 3.0 standard specifies.
        #[unsafe(no_mangle)]
        #[allow(clippy::too_many_arguments)]
        pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
            name: $crate::fmi3::types::fmi3String,
            _token: $crate::fmi3::types::fmi3String,
            _resources: $crate::fmi3::types::fmi3String,
            _visible: $crate::fmi3::types::fmi3Boolean,
            logging_on: $crate::fmi3::types::fmi3Boolean,
            environment: $crate::fmi3::types::fmi3InstanceEnvironment,
            log_message: $crate::fmi3::types::fmi3LogMessageCallback,
            _clock_update: $crate::fmi3::types::fmi3ClockUpdateCallback,
            _lock_preemption: $crate::fmi3::types::fmi3LockPreemptionCallback,
            _unlock_preemption: $crate::fmi3::types::fmi3UnlockPreemptionCallback,
        ) -> $crate::fmi3::types::fmi3Instance {
            // SAFETY: forwarded caller contract.
            unsafe {
                $crate::fmi3::ffi::instantiate_other::<$model>(
                    "fmi3InstantiateScheduledExecution", name, logging_on, environment, log_message,
                )
            }
        }
    };
}

/// Implementation detail of [`export_fmi3!`]: one exported function per
/// line, calling the function of this module.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3_fns {
    ($model:ty; $( $cname:ident = $rust:ident ( $( $arg:ident : [ $($ty:tt)+ ] ),* ) -> $ret:tt ; )* ) => {
        $(
            #[doc = concat!("`", stringify!($cname), "` (FMI 3.0).\n\n# Safety\n\nCalled by an FMI importer with arguments as the FMI 3.0 standard specifies.")]
            #[unsafe(no_mangle)]
            #[allow(non_snake_case, clippy::unused_unit, clippy::too_many_arguments)]
            pub unsafe extern "C" fn $cname( $( $arg : $crate::__fmi3_type!($($ty)+) ),* ) -> $crate::__fmi3_type!($ret) {
                // SAFETY: forwarded caller contract.
                unsafe { $crate::fmi3::ffi::$rust::<$model>( $( $arg ),* ) }
            }
        )*
    };
}

/// Implementation detail of [`export_fmi3!`]: the 2.0 functions under 3.0 names.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3_shared {
    ($model:ty; $( $cname:ident = $rust:ident ( $( $arg:ident : [ $($ty:tt)+ ] ),* ) -> $ret:tt ; )* ) => {
        $(
            #[doc = concat!("`", stringify!($cname), "` (FMI 3.0, as in 2.0).\n\n# Safety\n\nCalled by an FMI importer with arguments as the FMI 3.0 standard specifies.")]
            #[unsafe(no_mangle)]
            #[allow(non_snake_case, clippy::unused_unit)]
            pub unsafe extern "C" fn $cname( $( $arg : $crate::__fmi3_type!($($ty)+) ),* ) -> $crate::__fmi3_type!($ret) {
                // SAFETY: forwarded caller contract.
                unsafe { $crate::ffi::$rust::<$model>( $( $arg ),* ) }
            }
        )*
    };
}

/// Implementation detail of [`export_fmi3!`]: the unsupported functions.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3_unsupported {
    ($model:ty; $( $cname:ident ( $what:literal ) ( $c:ident : [Instance] $(, $arg:ident : [ $($ty:tt)+ ] )* ) ; )* ) => {
        $(
            #[doc = concat!("`", stringify!($cname), "` (FMI 3.0): not supported, `fmi3Error`.\n\n# Safety\n\nCalled by an FMI importer with arguments as the FMI 3.0 standard specifies.")]
            #[unsafe(no_mangle)]
            #[allow(non_snake_case, clippy::too_many_arguments)]
            pub unsafe extern "C" fn $cname( $c : $crate::fmi3::types::fmi3Instance $(, $arg : $crate::__fmi3_type!($($ty)+) )* ) -> $crate::fmi3::types::fmi3Status {
                $( let _ = $arg; )*
                // SAFETY: forwarded caller contract.
                unsafe { $crate::fmi3::ffi::unsupported::<$model>($c, stringify!($cname), $what) }
            }
        )*
    };
}

/// Implementation detail of [`export_fmi3!`]: short names of the C types.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_type {
    (()) => { () };
    (usize) => { usize };
    (Instance) => { $crate::fmi3::types::fmi3Instance };
    (Environment) => { $crate::fmi3::types::fmi3InstanceEnvironment };
    (FmuState) => { $crate::fmi3::types::fmi3FMUState };
    (Status) => { $crate::fmi3::types::fmi3Status };
    (Float32) => { $crate::fmi3::types::fmi3Float32 };
    (Float64) => { $crate::fmi3::types::fmi3Float64 };
    (Int8) => { $crate::fmi3::types::fmi3Int8 };
    (UInt8) => { $crate::fmi3::types::fmi3UInt8 };
    (Int16) => { $crate::fmi3::types::fmi3Int16 };
    (UInt16) => { $crate::fmi3::types::fmi3UInt16 };
    (Int32) => { $crate::fmi3::types::fmi3Int32 };
    (UInt32) => { $crate::fmi3::types::fmi3UInt32 };
    (Int64) => { $crate::fmi3::types::fmi3Int64 };
    (UInt64) => { $crate::fmi3::types::fmi3UInt64 };
    (Boolean) => { $crate::fmi3::types::fmi3Boolean };
    (String) => { $crate::fmi3::types::fmi3String };
    (Byte) => { $crate::fmi3::types::fmi3Byte };
    (Binary) => { $crate::fmi3::types::fmi3Binary };
    (Clock) => { $crate::fmi3::types::fmi3Clock };
    (Vr) => { $crate::fmi3::types::fmi3ValueReference };
    (DependencyKind) => { $crate::fmi3::types::fmi3DependencyKind };
    (IntervalQualifier) => { $crate::fmi3::types::fmi3IntervalQualifier };
    (LogMessage) => { $crate::fmi3::types::fmi3LogMessageCallback };
    (IntermediateUpdate) => { $crate::fmi3::types::fmi3IntermediateUpdateCallback };
    (*const $($t:tt)+) => { *const $crate::__fmi3_type!($($t)+) };
    (*mut $($t:tt)+) => { *mut $crate::__fmi3_type!($($t)+) };
}
