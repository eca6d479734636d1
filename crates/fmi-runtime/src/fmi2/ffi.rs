//! The FMI 2.0 functions of the table ([`crate::fmi2_functions!`]) that are
//! FMI 2.0's own, generic over the model: its instantiation, experiment,
//! C types of the values and status queries, converted to the
//! [`Instance`] methods through the shared frame and arrays of
//! [`crate::front`]. The functions the two standards share are there.
//!
//! # Safety
//!
//! All functions are called by an FMI importer with arguments as the FMI 2.0
//! standard specifies: `c` is null or a pointer returned by
//! `fmi2Instantiate` of this FMU and not yet freed; arrays have the given
//! lengths; strings are NUL-terminated. Null pointers and out-of-range
//! values are checked and rejected with `fmi2Error`.

#![allow(clippy::missing_safety_doc)]

use std::ffi::c_char;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;

use super::types::*;
use super::{Call, Fmi2};
use crate::front::{self, guard};
use crate::instance::Instance;
use crate::model::{LogTarget, Logger, Model};

/// `fmi2GetTypesPlatform`.
pub extern "C" fn get_types_platform<M: Model>() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
pub extern "C" fn get_version<M: Model>() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate` (FMI 2.0 section 2.1.6). Returns null on failure, after
/// logging the reason through the given logger (if any).
pub unsafe extern "C" fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    _resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `functions` is null or points to the importer's struct; it is copied.
        let callbacks = unsafe { functions.as_ref() }.copied();
        let target = match callbacks.and_then(|f| f.logger.map(|l| (l, f.componentEnvironment))) {
            Some((logger, environment)) => LogTarget::C {
                logger,
                environment,
            },
            None => LogTarget::None,
        };
        // SAFETY: a string from the importer, NUL-terminated or null.
        let name = unsafe { front::instance_name(instance_name) };
        let log = Logger::new(
            target,
            name.as_deref().unwrap_or(""),
            logging_on != fmi2False,
        );
        let id = M::info().model_identifier;
        if name.is_none() {
            log.error("fmi2Instantiate: instanceName is NULL");
            return ptr::null_mut();
        }
        if fmu_type != fmi2CoSimulation {
            log.error(&format!(
                "fmi2Instantiate: fmuType = {fmu_type}: {id} is a Co-Simulation FMU (fmi2CoSimulation = 1) and has no Model Exchange interface"
            ));
            return ptr::null_mut();
        }
        // The resource location may be null or anything: the models need no resources.
        // SAFETY: as above.
        let Some(guid) = (unsafe { front::token(guid) }) else {
            log.error("fmi2Instantiate: fmuGUID is NULL");
            return ptr::null_mut();
        };
        front::create::<M, Fmi2>(guid, log)
    }));
    result.unwrap_or(ptr::null_mut())
}

/// `fmi2SetDebugLogging`.
pub unsafe extern "C" fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> Status {
    let on = logging_on != fmi2False;
    // SAFETY: forwarded caller contract.
    unsafe {
        front::set_debug_logging::<M, Fmi2>(c, Call::SetDebugLogging, on, n_categories, categories)
    }
}

/// `fmi2SetupExperiment`.
pub unsafe extern "C" fn setup_experiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> Status {
    let tolerance = (tolerance_defined != fmi2False).then_some(tolerance);
    let stop_time = (stop_time_defined != fmi2False).then_some(stop_time);
    // SAFETY: caller contract.
    unsafe {
        guard::<M, Fmi2>(c, Call::SetupExperiment, |inst| {
            inst.setup_experiment(tolerance, start_time, stop_time)
        })
    }
}

/// `fmi2EnterInitializationMode`.
pub unsafe extern "C" fn enter_initialization_mode<M: Model>(c: fmi2Component) -> Status {
    // SAFETY: caller contract.
    unsafe {
        guard::<M, Fmi2>(c, Call::EnterInitializationMode, |inst| {
            inst.enter_initialization_mode()
        })
    }
}

/// `fmi2GetReal`.
pub unsafe extern "C" fn get_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> Status {
    let get = |i: &mut Instance<M, Fmi2>, v: &[u32], o: &mut [f64]| i.get_real(v, o);
    // SAFETY: caller contract.
    unsafe { front::get_direct(c, Call::GetReal, (vr, nvr), (value, nvr), get) }
}

/// `fmi2GetInteger` (also for Enumerations).
pub unsafe extern "C" fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> Status {
    let get = |i: &mut Instance<M, Fmi2>, v: &[u32], o: &mut [i32]| i.get_integer(v, o);
    // SAFETY: caller contract.
    unsafe { front::get_direct(c, Call::GetInteger, (vr, nvr), (value, nvr), get) }
}

/// `fmi2GetBoolean`.
pub unsafe extern "C" fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> Status {
    let get = |i: &mut Instance<M, Fmi2>, v: &[u32], o: &mut [bool]| i.get_boolean(v, o);
    let to_c = |b: bool| if b { fmi2True } else { fmi2False };
    // SAFETY: caller contract.
    unsafe { front::get_converted(c, Call::GetBoolean, (vr, nvr), (value, nvr), get, to_c) }
}

/// `fmi2GetString`: the returned pointers stay valid until the next
/// `fmi2GetString` on this instance (or its reset or freeing).
pub unsafe extern "C" fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> Status {
    // SAFETY: caller contract.
    unsafe { front::get_strings::<M, Fmi2>(c, Call::GetString, (vr, nvr), (value, nvr)) }
}

/// `fmi2SetReal`.
pub unsafe extern "C" fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> Status {
    let set = |i: &mut Instance<M, Fmi2>, v: &[u32], x: &[f64]| i.set_real(v, x);
    // SAFETY: caller contract.
    unsafe { front::set_direct(c, Call::SetReal, (vr, nvr), (value, nvr), set) }
}

/// `fmi2SetInteger` (also for Enumerations).
pub unsafe extern "C" fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> Status {
    let set = |i: &mut Instance<M, Fmi2>, v: &[u32], x: &[i32]| i.set_integer(v, x);
    // SAFETY: caller contract.
    unsafe { front::set_direct(c, Call::SetInteger, (vr, nvr), (value, nvr), set) }
}

/// `fmi2SetBoolean` (any non-zero value is true).
pub unsafe extern "C" fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> Status {
    let set = |i: &mut Instance<M, Fmi2>, v: &[u32], x: &[bool]| i.set_boolean(v, x);
    let from_c = |_: &mut Instance<M, Fmi2>, _, x: fmi2Boolean| Ok(x != fmi2False);
    // SAFETY: caller contract.
    unsafe { front::set_converted(c, Call::SetBoolean, (vr, nvr), (value, nvr), set, from_c) }
}

/// `fmi2SetString` (the strings are copied).
pub unsafe extern "C" fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> Status {
    // SAFETY: caller contract.
    unsafe { front::set_strings::<M, Fmi2>(c, Call::SetString, (vr, nvr), (value, nvr)) }
}

/// `fmi2SerializeFMUstate` (an `fmi2Byte` is a C `char`).
pub unsafe extern "C" fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized: *mut fmi2Byte,
    size: usize,
) -> Status {
    let call = Call::SerializeFmuState;
    // SAFETY: forwarded caller contract (a byte is a byte).
    unsafe { front::serialize_fmu_state::<M, Fmi2>(call, c, state, serialized.cast(), size) }
}

/// `fmi2DeSerializeFMUstate` (an `fmi2Byte` is a C `char`).
pub unsafe extern "C" fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    serialized: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> Status {
    let call = Call::DeserializeFmuState;
    // SAFETY: forwarded caller contract (a byte is a byte).
    unsafe { front::deserialize_fmu_state::<M, Fmi2>(call, c, serialized.cast(), size, state) }
}

/// `fmi2DoStep`.
pub unsafe extern "C" fn do_step<M: Model>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> Status {
    let (t, h) = (current_communication_point, communication_step_size);
    // SAFETY: caller contract.
    unsafe { guard::<M, Fmi2>(c, Call::DoStep, |inst| inst.do_step(t, h)) }
}

/// The shared body of `fmi2Get<Type>Status` (FMI 2.0 section 4.2.3): an
/// unavailable status kind gives `fmi2Discard`.
unsafe fn get_status_of<M: Model, T>(
    c: fmi2Component,
    call: Call,
    kind: fmi2StatusKind,
    value: *mut T,
    answer: impl FnOnce(&mut Instance<M, Fmi2>, fmi2StatusKind) -> Option<T>,
) -> Status {
    use crate::instance::Call as _;
    // SAFETY: caller contract.
    unsafe {
        guard::<M, Fmi2>(c, call, |inst| {
            let Some(out) = value.as_mut() else {
                return inst.reject(call, "value is NULL");
            };
            match answer(inst, kind) {
                Some(x) => {
                    *out = x;
                    Status::OK
                }
                None => {
                    inst.logger().warning(&format!(
                        "{}: status kind {kind} is not available (steps are synchronous)",
                        call.name()
                    ));
                    Status::Discard
                }
            }
        })
    }
}

/// `fmi2GetStatus`: nothing is available (no pending steps).
pub unsafe extern "C" fn get_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut Status,
) -> Status {
    // SAFETY: caller contract.
    unsafe { get_status_of::<M, Status>(c, Call::GetStatus, kind, value, |_, _| None) }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` is the current time.
pub unsafe extern "C" fn get_real_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        get_status_of::<M, f64>(c, Call::GetRealStatus, kind, value, |inst, k| {
            (k == fmi2LastSuccessfulTime).then(|| inst.time())
        })
    }
}

/// `fmi2GetIntegerStatus`: nothing is available.
pub unsafe extern "C" fn get_integer_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> Status {
    // SAFETY: caller contract.
    unsafe { get_status_of::<M, i32>(c, Call::GetIntegerStatus, kind, value, |_, _| None) }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` is always false (the FMU never
/// asks to stop the simulation).
pub unsafe extern "C" fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        get_status_of::<M, fmi2Boolean>(c, Call::GetBooleanStatus, kind, value, |_, k| {
            (k == fmi2Terminated).then_some(fmi2False)
        })
    }
}

/// `fmi2GetStringStatus`: nothing is available.
pub unsafe extern "C" fn get_string_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> Status {
    // SAFETY: caller contract.
    unsafe { get_status_of::<M, fmi2String>(c, Call::GetStringStatus, kind, value, |_, _| None) }
}
