//! The FMI 2.0 C functions, generic over the model: pointer checks, panic
//! containment, conversion to the safe [`Instance`] methods.
//!
//! The [`export_fmi2!`](crate::export_fmi2) macro instantiates each of these
//! for one model type under its exact C name. Each function that takes an
//! instance has one path, the same for all of them (`guard`): a panic guard
//! ([`catch_unwind`]: a panic in a model becomes `fmi2Fatal` and a logged
//! message, never an unwind across the C boundary), the instance pointer
//! check, the state-machine check of the call (its mask), the checks of its
//! arguments, then the dispatch to the [`Instance`] method.
//!
//! # Safety
//!
//! All functions are called by an FMI importer with arguments as the FMI 2.0
//! standard specifies: `c` is null or a pointer returned by
//! `fmi2Instantiate` of this FMU and not yet freed; arrays have the given
//! lengths; strings are NUL-terminated. Null pointers and out-of-range
//! values are checked and rejected with `fmi2Error`.

#![allow(clippy::missing_safety_doc, non_snake_case)]

use std::any::Any;
use std::ffi::{CStr, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;

use super::instance::{Call, FmuState, Instance};
use super::model::{LogTarget, Logger, Model, c_string};
use super::types::*;

/// Tag of a live instance allocation.
pub(crate) const INSTANCE_MAGIC: u64 = 0x5254_4f43_494e_5354; // "RTOCINST"
/// Tag of a live FMU state allocation.
const STATE_MAGIC: u64 = 0x5254_4f43_5354_4154; // "RTOCSTAT"

/// The tag of model `M`'s allocations of kind `base`: the base mixed with
/// the model's GUID, so that a handle of another FMU built from this layer
/// (an importer mixing up two FMUs' pointers) is refused instead of being
/// read as one of ours.
pub(crate) fn tag<M: Model>(base: u64) -> u64 {
    base ^ M::info().guid_hash()
}

/// What an `fmi2Component` points to. `repr(C)` with the tag first: the tag
/// is at offset 0 for every model, so checking a foreign pointer reads only
/// its first 8 bytes (Rust's default layout may put it anywhere, and did
/// put it at different offsets for the two FMUs).
#[repr(C)]
pub(crate) struct Handle<M: Model> {
    pub(crate) magic: u64,
    pub(crate) instance: Instance<M>,
}

/// What an `fmi2FMUstate` points to (tag first, as [`Handle`]).
#[repr(C)]
struct StateHandle<M: Model> {
    magic: u64,
    state: FmuState<M>,
}

/// The instance behind `c`, if `c` is one of ours.
pub(crate) unsafe fn instance<'a, M: Model>(c: fmi2Component) -> Option<&'a mut Instance<M>> {
    if c.is_null() {
        return None;
    }
    // SAFETY: non-null `c` was returned by an `fmi2Instantiate` (the caller's
    // contract); every such allocation starts with its 8-byte tag.
    let magic = unsafe { c.cast::<u64>().read() };
    if magic != tag::<M>(INSTANCE_MAGIC) {
        return None;
    }
    // SAFETY: the tag says it is a `Handle<M>` of this model.
    Some(unsafe { &mut (*c.cast::<Handle<M>>()).instance })
}

/// The state behind `s`, if it is one of ours.
unsafe fn fmu_state<'a, M: Model>(s: fmi2FMUstate) -> Option<&'a mut FmuState<M>> {
    if s.is_null() {
        return None;
    }
    // SAFETY: non-null `s` was returned by an fmi2GetFMUstate or
    // fmi2DeSerializeFMUstate (the caller's contract): it starts with its tag.
    let magic = unsafe { s.cast::<u64>().read() };
    if magic != tag::<M>(STATE_MAGIC) {
        return None;
    }
    // SAFETY: the tag says it is a `StateHandle<M>` of this model.
    Some(unsafe { &mut (*s.cast::<StateHandle<M>>()).state })
}

/// The machine state of the instance behind `c` (for tests).
#[cfg(test)]
pub(crate) unsafe fn machine_state<M: Model>(c: fmi2Component) -> Option<super::MachineState> {
    // SAFETY: forwarded caller contract.
    unsafe { instance::<M>(c) }.map(|i| i.machine_state())
}

fn new_state<M: Model>(state: FmuState<M>) -> fmi2FMUstate {
    Box::into_raw(Box::new(StateHandle {
        magic: tag::<M>(STATE_MAGIC),
        state,
    }))
    .cast::<c_void>()
}

fn panic_message(payload: &(dyn Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "(no message)".to_string()
    }
}

/// The frame of every FMI function that takes an instance, in the order of
/// the Reference FMUs: a panic guard around the instance pointer check, the
/// state-machine check of `call` (its mask, FMI 2.0 section 4.2.4), then `f`
/// (the argument checks and the dispatch to the [`Instance`] method). A null
/// or foreign `c` gives `fmi2Error` (there is nobody to log to); a contained
/// panic `fmi2Fatal` and a logged message.
///
/// Inlined: each instance of it serves one C function (its closure's type
/// is that function's), and out of line the function only moved its
/// arguments into a closure for it.
#[inline(always)]
pub(crate) unsafe fn guard<M: Model>(
    c: fmi2Component,
    call: Call,
    f: impl FnOnce(&mut Instance<M>) -> Status,
) -> Status {
    let run = || {
        // SAFETY: forwarded caller contract.
        let inst = unsafe { instance::<M>(c) }?;
        Some(match inst.allow(call) {
            Status::OK => f(inst),
            refused => refused,
        })
    };
    match catch_unwind(AssertUnwindSafe(run)) {
        Ok(Some(status)) => status,
        Ok(None) => Status::Error,
        // SAFETY: as above; `c` was one of ours when the call began.
        Err(payload) => match unsafe { instance::<M>(c) } {
            Some(inst) => contained(inst, call, payload),
            None => Status::Fatal,
        },
    }
}

/// What a contained panic of `call` gives: a logged message and `fmi2Fatal`.
/// Out of line, so that the functions it guards keep nothing for the message.
#[cold]
#[inline(never)]
fn contained<M: Model>(inst: &mut Instance<M>, call: Call, payload: Box<dyn Any + Send>) -> Status {
    let msg = format!(
        "panic in the FMU (a bug; please report it): {}",
        panic_message(payload.as_ref())
    );
    // Even logging must not unwind out of here.
    let _ = catch_unwind(AssertUnwindSafe(|| inst.fatal(call, &msg)));
    Status::Fatal
}

/// A slice from a C array; `None` if the pointer is null with `n > 0`.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the caller passes an array of `n` elements.
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// A mutable slice from a C array; `None` if the pointer is null with `n > 0`.
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: the caller passes an array of `n` elements.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// A `&str` from a C string; `None` if null, `Err` if not UTF-8.
pub(crate) unsafe fn text<'a>(s: fmi2String) -> Option<Result<&'a str, std::str::Utf8Error>> {
    if s.is_null() {
        return None;
    }
    // SAFETY: the caller passes a NUL-terminated string.
    Some(unsafe { CStr::from_ptr(s) }.to_str())
}

/// The error of a null array with a non-zero length (out of line: the get
/// and set functions keep nothing for its message).
#[cold]
#[inline(never)]
pub(crate) fn null_array(
    inst: &mut Instance<impl Model>,
    call: Call,
    what: &str,
    n: usize,
) -> Status {
    inst.reject(call, &format!("{what} is NULL but its length is {n}"))
}

/// `fmi2GetTypesPlatform`.
pub extern "C" fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
pub extern "C" fn get_version() -> *const c_char {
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
        // SAFETY: strings from the importer, NUL-terminated or null.
        let name = unsafe { text(instance_name) };
        let name_text = match name {
            Some(Ok(n)) => n.to_string(),
            Some(Err(_)) => {
                String::from_utf8_lossy(unsafe { CStr::from_ptr(instance_name) }.to_bytes())
                    .into_owned()
            }
            None => String::new(),
        };
        let log = Logger::new(target, &name_text, logging_on != fmi2False);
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
        let guid = match unsafe { text(guid) } {
            Some(Ok(g)) => g,
            Some(Err(_)) => "(not UTF-8)",
            None => {
                log.error("fmi2Instantiate: fmuGUID is NULL");
                return ptr::null_mut();
            }
        };
        match Instance::<M>::new(guid, log) {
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

/// `fmi2FreeInstance`: null is a no-op.
pub unsafe extern "C" fn free_instance<M: Model>(c: fmi2Component) {
    // SAFETY: caller contract.
    if unsafe { instance::<M>(c) }.is_none() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` came from `Box::into_raw` in `instantiate::<M>`.
        let mut handle = unsafe { Box::from_raw(c.cast::<Handle<M>>()) };
        handle.magic = 0;
        drop(handle);
    }));
}

/// `fmi2SetDebugLogging`.
pub unsafe extern "C" fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> Status {
    let call = Call::SetDebugLogging;
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |inst| {
            let Some(list) = slice(categories, n_categories) else {
                return null_array(inst, call, "categories", n_categories);
            };
            let mut names = Vec::with_capacity(list.len());
            for (i, &p) in list.iter().enumerate() {
                match text(p) {
                    Some(Ok(s)) => names.push(s),
                    Some(Err(_)) => names.push("(not UTF-8)"),
                    None => return inst.reject(call, &format!("categories[{i}] is NULL")),
                }
            }
            inst.set_debug_logging(logging_on != fmi2False, &names)
        })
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
        guard::<M>(c, Call::SetupExperiment, |inst| {
            inst.setup_experiment(tolerance, start_time, stop_time)
        })
    }
}

/// `fmi2EnterInitializationMode`.
pub unsafe extern "C" fn enter_initialization_mode<M: Model>(c: fmi2Component) -> Status {
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, Call::EnterInitializationMode, |inst| {
            inst.enter_initialization_mode()
        })
    }
}

/// `fmi2ExitInitializationMode`.
pub unsafe extern "C" fn exit_initialization_mode<M: Model>(c: fmi2Component) -> Status {
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, Call::ExitInitializationMode, |inst| {
            inst.exit_initialization_mode()
        })
    }
}

/// `fmi2Terminate`.
pub unsafe extern "C" fn terminate<M: Model>(c: fmi2Component) -> Status {
    // SAFETY: caller contract.
    unsafe { guard::<M>(c, Call::Terminate, |inst| inst.terminate()) }
}

/// `fmi2Reset`.
pub unsafe extern "C" fn reset<M: Model>(c: fmi2Component) -> Status {
    // SAFETY: caller contract.
    unsafe { guard::<M>(c, Call::Reset, |inst| inst.reset()) }
}

/// The shared body of `fmi2Get<Type>` for the plain-data types.
unsafe fn get_values<M: Model, T: Copy + Default, C>(
    c: fmi2Component,
    call: Call,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut C,
    get: impl FnOnce(&mut Instance<M>, &[u32], &mut [T]) -> Status,
    convert: impl Fn(T) -> C,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null_array(inst, call, "vr", nvr);
            };
            let Some(out) = slice_mut(value, nvr) else {
                return null_array(inst, call, "value", nvr);
            };
            let mut buffer = vec![T::default(); nvr];
            let status = get(inst, vrs, &mut buffer);
            if status <= Status::Warning {
                for (o, x) in out.iter_mut().zip(buffer) {
                    *o = convert(x);
                }
            }
            status
        })
    }
}

/// The shared body of `fmi2GetReal`/`fmi2GetInteger`, whose C and Rust
/// types coincide: no buffer. The instance writes `out` only after every
/// check has passed, so an error leaves the caller's array untouched.
unsafe fn get_direct<M: Model, T>(
    c: fmi2Component,
    call: Call,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    get: impl FnOnce(&mut Instance<M>, &[u32], &mut [T]) -> Status,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null_array(inst, call, "vr", nvr);
            };
            let Some(out) = slice_mut(value, nvr) else {
                return null_array(inst, call, "value", nvr);
            };
            get(inst, vrs, out)
        })
    }
}

/// The shared body of `fmi2SetReal`/`fmi2SetInteger`: no copy (the instance
/// checks every value before it sets any).
unsafe fn set_direct<M: Model, T>(
    c: fmi2Component,
    call: Call,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    set: impl FnOnce(&mut Instance<M>, &[u32], &[T]) -> Status,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null_array(inst, call, "vr", nvr);
            };
            let Some(values) = slice(value, nvr) else {
                return null_array(inst, call, "value", nvr);
            };
            set(inst, vrs, values)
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
    // SAFETY: caller contract.
    unsafe { get_direct::<M, f64>(c, Call::GetReal, vr, nvr, value, |i, v, o| i.get_real(v, o)) }
}

/// `fmi2GetInteger` (also for Enumerations).
pub unsafe extern "C" fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        get_direct::<M, i32>(c, Call::GetInteger, vr, nvr, value, |i, v, o| {
            i.get_integer(v, o)
        })
    }
}

/// `fmi2GetBoolean`.
pub unsafe extern "C" fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> Status {
    let to_c = |b: bool| if b { fmi2True } else { fmi2False };
    // SAFETY: caller contract.
    unsafe {
        get_values::<M, bool, i32>(
            c,
            Call::GetBoolean,
            vr,
            nvr,
            value,
            |i, v, o| i.get_boolean(v, o),
            to_c,
        )
    }
}

/// `fmi2GetString`: the returned pointers stay valid until the next
/// `fmi2GetString` on this instance (or its reset or freeing).
pub unsafe extern "C" fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> Status {
    let call = Call::GetString;
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null_array(inst, call, "vr", nvr);
            };
            let Some(out) = slice_mut(value, nvr) else {
                return null_array(inst, call, "value", nvr);
            };
            let mut strings = vec![String::new(); nvr];
            let status = inst.get_string(vrs, &mut strings);
            if status <= Status::Warning {
                inst.strings = strings.iter().map(|s| c_string(s)).collect();
                for (o, s) in out.iter_mut().zip(&inst.strings) {
                    *o = s.as_ptr();
                }
            }
            status
        })
    }
}

/// The shared body of `fmi2Set<Type>` for the plain-data types.
unsafe fn set_values<M: Model, T, C: Copy>(
    c: fmi2Component,
    call: Call,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const C,
    set: impl FnOnce(&mut Instance<M>, &[u32], &[T]) -> Status,
    convert: impl Fn(C) -> T,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null_array(inst, call, "vr", nvr);
            };
            let Some(values) = slice(value, nvr) else {
                return null_array(inst, call, "value", nvr);
            };
            let values: Vec<T> = values.iter().map(|&x| convert(x)).collect();
            set(inst, vrs, &values)
        })
    }
}

/// `fmi2SetReal`.
pub unsafe extern "C" fn set_real<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> Status {
    // SAFETY: caller contract.
    unsafe { set_direct::<M, f64>(c, Call::SetReal, vr, nvr, value, |i, v, x| i.set_real(v, x)) }
}

/// `fmi2SetInteger` (also for Enumerations).
pub unsafe extern "C" fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        set_direct::<M, i32>(c, Call::SetInteger, vr, nvr, value, |i, v, x| {
            i.set_integer(v, x)
        })
    }
}

/// `fmi2SetBoolean` (any non-zero value is true).
pub unsafe extern "C" fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        set_values::<M, bool, i32>(
            c,
            Call::SetBoolean,
            vr,
            nvr,
            value,
            |i, v, x| i.set_boolean(v, x),
            |x| x != fmi2False,
        )
    }
}

/// `fmi2SetString` (the strings are copied).
pub unsafe extern "C" fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> Status {
    let call = Call::SetString;
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |inst| {
            let Some(vrs) = slice(vr, nvr) else {
                return null_array(inst, call, "vr", nvr);
            };
            let Some(values) = slice(value, nvr) else {
                return null_array(inst, call, "value", nvr);
            };
            let mut strings = Vec::with_capacity(nvr);
            for (i, &p) in values.iter().enumerate() {
                match text(p) {
                    Some(Ok(s)) => strings.push(s),
                    Some(Err(_)) => {
                        return inst.reject(
                            call,
                            &format!("value[{i}] (vr {}) is not valid UTF-8", vrs[i]),
                        );
                    }
                    None => {
                        return inst.reject(call, &format!("value[{i}] (vr {}) is NULL", vrs[i]));
                    }
                }
            }
            inst.set_string(vrs, &strings)
        })
    }
}

/// `fmi2GetFMUstate`: allocates a new state if `*state` is null, else
/// overwrites the given one (FMI 2.0 section 2.1.8).
pub unsafe extern "C" fn get_fmu_state<M: Model>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> Status {
    let call = Call::GetFMUstate;
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |inst| {
            let Some(slot) = state.as_mut() else {
                return inst.reject(call, "FMUstate is NULL");
            };
            if slot.is_null() {
                match inst.get_fmu_state() {
                    Ok(s) => {
                        *slot = new_state(s);
                        Status::OK
                    }
                    Err(status) => status,
                }
            } else {
                match fmu_state::<M>(*slot) {
                    Some(existing) => inst.get_fmu_state_into(existing),
                    None => inst.reject(call, "*FMUstate is not a state of this FMU"),
                }
            }
        })
    }
}

/// `fmi2SetFMUstate`.
pub unsafe extern "C" fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> Status {
    let call = Call::SetFMUstate;
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |inst| match fmu_state::<M>(state) {
            Some(s) => inst.set_fmu_state(s),
            None if state.is_null() => inst.reject(call, "FMUstate is NULL"),
            None => inst.reject(call, "FMUstate is not a state of this FMU"),
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*state` and sets it to null; a null `*state` is ignored.
pub unsafe extern "C" fn free_fmu_state<M: Model>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> Status {
    let call = Call::FreeFMUstate;
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |inst| {
            let Some(slot) = state.as_mut() else {
                return inst.reject(call, "FMUstate is NULL");
            };
            if slot.is_null() {
                return Status::OK;
            }
            if fmu_state::<M>(*slot).is_none() {
                return inst.reject(call, "*FMUstate is not a state of this FMU");
            }
            let mut handle = Box::from_raw(slot.cast::<StateHandle<M>>());
            handle.magic = 0;
            drop(handle);
            *slot = ptr::null_mut();
            Status::OK
        })
    }
}

/// The serialized bytes of `state`, or a rejection.
unsafe fn state_bytes<M: Model>(
    inst: &mut Instance<M>,
    call: Call,
    state: fmi2FMUstate,
) -> Result<Vec<u8>, Status> {
    // SAFETY: caller contract.
    match unsafe { fmu_state::<M>(state) } {
        Some(s) => Ok(s.to_bytes()),
        None => Err(inst.reject(call, "FMUstate is NULL or not a state of this FMU")),
    }
}

/// `fmi2SerializedFMUstateSize`.
pub unsafe extern "C" fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> Status {
    let call = Call::SerializedFMUstateSize;
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |inst| {
            if size.is_null() {
                return inst.reject(call, "size is NULL");
            }
            match state_bytes(inst, call, state) {
                Ok(bytes) => {
                    *size = bytes.len();
                    Status::OK
                }
                Err(status) => status,
            }
        })
    }
}

/// `fmi2SerializeFMUstate`.
pub unsafe extern "C" fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    serialized: *mut fmi2Byte,
    size: usize,
) -> Status {
    let call = Call::SerializeFMUstate;
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |inst| {
            let bytes = match state_bytes(inst, call, state) {
                Ok(b) => b,
                Err(status) => return status,
            };
            if size < bytes.len() {
                let msg = format!(
                    "size = {size} is too small: the state needs {} bytes (fmi2SerializedFMUstateSize)",
                    bytes.len()
                );
                return inst.reject(call, &msg);
            }
            let Some(out) = slice_mut(serialized.cast::<u8>(), bytes.len()) else {
                return null_array(inst, call, "serializedState", size);
            };
            out.copy_from_slice(&bytes);
            Status::OK
        })
    }
}

/// `fmi2DeSerializeFMUstate`: into a new state if `*state` is null, else
/// into the given one.
pub unsafe extern "C" fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    serialized: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> Status {
    let call = Call::DeSerializeFMUstate;
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |inst| {
            let Some(bytes) = slice(serialized.cast::<u8>(), size) else {
                return null_array(inst, call, "serializedState", size);
            };
            let Some(slot) = state.as_mut() else {
                return inst.reject(call, "FMUstate is NULL");
            };
            let new = match inst.deserialize_fmu_state(bytes) {
                Ok(s) => s,
                Err(status) => return status,
            };
            if slot.is_null() {
                *slot = new_state(new);
            } else {
                match fmu_state::<M>(*slot) {
                    Some(existing) => *existing = new,
                    None => return inst.reject(call, "*FMUstate is not a state of this FMU"),
                }
            }
            Status::OK
        })
    }
}

/// `fmi2GetDirectionalDerivative`: not provided.
pub unsafe extern "C" fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    _unknown: *const fmi2ValueReference,
    _n_unknown: usize,
    _known: *const fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> Status {
    let call = Call::GetDirectionalDerivative;
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |i| {
            i.unsupported(
                call,
                "directional derivatives (providesDirectionalDerivative=\"false\") are",
            )
        })
    }
}

/// `fmi2SetRealInputDerivatives`: not provided.
pub unsafe extern "C" fn set_real_input_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> Status {
    let call = Call::SetRealInputDerivatives;
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |i| {
            i.unsupported(
                call,
                "input derivatives (canInterpolateInputs=\"false\") are",
            )
        })
    }
}

/// `fmi2GetRealOutputDerivatives`: not provided.
pub unsafe extern "C" fn get_real_output_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> Status {
    let call = Call::GetRealOutputDerivatives;
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |i| {
            i.unsupported(
                call,
                "output derivatives (maxOutputDerivativeOrder=\"0\") are",
            )
        })
    }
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
    unsafe { guard::<M>(c, Call::DoStep, |inst| inst.do_step(t, h)) }
}

/// `fmi2CancelStep`: there is never a step to cancel.
pub unsafe extern "C" fn cancel_step<M: Model>(c: fmi2Component) -> Status {
    let call = Call::CancelStep;
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |i| {
            i.unsupported(
                call,
                "asynchronous steps (canRunAsynchronuously=\"false\") are",
            )
        })
    }
}

/// The shared body of `fmi2Get<Type>Status` (FMI 2.0 section 4.2.3): an
/// unavailable status kind gives `fmi2Discard`.
unsafe fn get_status_of<M: Model, T>(
    c: fmi2Component,
    call: Call,
    kind: fmi2StatusKind,
    value: *mut T,
    answer: impl FnOnce(&mut Instance<M>, fmi2StatusKind) -> Option<T>,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        guard::<M>(c, call, |inst| {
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

/// The names of all 34 functions an FMI 2.0 Co-Simulation FMU exports
/// (FMI 2.0 sections 2.1 and 4.2), in header order.
pub const EXPORTED_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Exports the 34 FMI 2.0 Co-Simulation functions for a model type under
/// their C names. Use it once, in the root of a `cdylib` crate:
///
/// ```ignore
/// fmi_layer::export_fmi2!(rtoc_fmus::controller::Controller);
/// ```
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        $crate::__export_fmi2_fns! { $model;
            fmi2SetDebugLogging = set_debug_logging(c: [Component], logging_on: [Boolean], n: [usize], categories: [*const String]) -> Status;
            fmi2Instantiate = instantiate(name: [String], fmu_type: [Type], guid: [String], resources: [String], functions: [*const Callbacks], visible: [Boolean], logging_on: [Boolean]) -> Component;
            fmi2FreeInstance = free_instance(c: [Component]) -> ();
            fmi2SetupExperiment = setup_experiment(c: [Component], tolerance_defined: [Boolean], tolerance: [Real], start: [Real], stop_defined: [Boolean], stop: [Real]) -> Status;
            fmi2EnterInitializationMode = enter_initialization_mode(c: [Component]) -> Status;
            fmi2ExitInitializationMode = exit_initialization_mode(c: [Component]) -> Status;
            fmi2Terminate = terminate(c: [Component]) -> Status;
            fmi2Reset = reset(c: [Component]) -> Status;
            fmi2GetReal = get_real(c: [Component], vr: [*const Vr], nvr: [usize], value: [*mut Real]) -> Status;
            fmi2GetInteger = get_integer(c: [Component], vr: [*const Vr], nvr: [usize], value: [*mut Integer]) -> Status;
            fmi2GetBoolean = get_boolean(c: [Component], vr: [*const Vr], nvr: [usize], value: [*mut Boolean]) -> Status;
            fmi2GetString = get_string(c: [Component], vr: [*const Vr], nvr: [usize], value: [*mut String]) -> Status;
            fmi2SetReal = set_real(c: [Component], vr: [*const Vr], nvr: [usize], value: [*const Real]) -> Status;
            fmi2SetInteger = set_integer(c: [Component], vr: [*const Vr], nvr: [usize], value: [*const Integer]) -> Status;
            fmi2SetBoolean = set_boolean(c: [Component], vr: [*const Vr], nvr: [usize], value: [*const Boolean]) -> Status;
            fmi2SetString = set_string(c: [Component], vr: [*const Vr], nvr: [usize], value: [*const String]) -> Status;
            fmi2GetFMUstate = get_fmu_state(c: [Component], state: [*mut FmuState]) -> Status;
            fmi2SetFMUstate = set_fmu_state(c: [Component], state: [FmuState]) -> Status;
            fmi2FreeFMUstate = free_fmu_state(c: [Component], state: [*mut FmuState]) -> Status;
            fmi2SerializedFMUstateSize = serialized_fmu_state_size(c: [Component], state: [FmuState], size: [*mut usize]) -> Status;
            fmi2SerializeFMUstate = serialize_fmu_state(c: [Component], state: [FmuState], bytes: [*mut Byte], size: [usize]) -> Status;
            fmi2DeSerializeFMUstate = deserialize_fmu_state(c: [Component], bytes: [*const Byte], size: [usize], state: [*mut FmuState]) -> Status;
            fmi2GetDirectionalDerivative = get_directional_derivative(c: [Component], unknown: [*const Vr], n_unknown: [usize], known: [*const Vr], n_known: [usize], dv_known: [*const Real], dv_unknown: [*mut Real]) -> Status;
            fmi2SetRealInputDerivatives = set_real_input_derivatives(c: [Component], vr: [*const Vr], nvr: [usize], order: [*const Integer], value: [*const Real]) -> Status;
            fmi2GetRealOutputDerivatives = get_real_output_derivatives(c: [Component], vr: [*const Vr], nvr: [usize], order: [*const Integer], value: [*mut Real]) -> Status;
            fmi2DoStep = do_step(c: [Component], t: [Real], h: [Real], no_set_prior: [Boolean]) -> Status;
            fmi2CancelStep = cancel_step(c: [Component]) -> Status;
            fmi2GetStatus = get_status(c: [Component], kind: [StatusKind], value: [*mut Status]) -> Status;
            fmi2GetRealStatus = get_real_status(c: [Component], kind: [StatusKind], value: [*mut Real]) -> Status;
            fmi2GetIntegerStatus = get_integer_status(c: [Component], kind: [StatusKind], value: [*mut Integer]) -> Status;
            fmi2GetBooleanStatus = get_boolean_status(c: [Component], kind: [StatusKind], value: [*mut Boolean]) -> Status;
            fmi2GetStringStatus = get_string_status(c: [Component], kind: [StatusKind], value: [*mut String]) -> Status;
        }

        /// `fmi2GetTypesPlatform`.
        #[unsafe(no_mangle)]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            $crate::ffi::get_types_platform()
        }

        /// `fmi2GetVersion`.
        #[unsafe(no_mangle)]
        pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            $crate::ffi::get_version()
        }
    };
}

/// Implementation detail of [`export_fmi2!`]: one exported function per line,
/// with the short type names mapped to the C types.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi2_fns {
    ($model:ty; $( $cname:ident = $rust:ident ( $( $arg:ident : [ $($ty:tt)+ ] ),* ) -> $ret:tt ; )* ) => {
        $(
            #[doc = concat!("`", stringify!($cname), "` (FMI 2.0).\n\n# Safety\n\nCalled by an FMI importer with arguments as the FMI 2.0 standard specifies.")]
            #[unsafe(no_mangle)]
            #[allow(non_snake_case, clippy::unused_unit)]
            pub unsafe extern "C" fn $cname( $( $arg : $crate::__fmi2_type!($($ty)+) ),* ) -> $crate::__fmi2_type!($ret) {
                // SAFETY: forwarded caller contract.
                unsafe { $crate::ffi::$rust::<$model>( $( $arg ),* ) }
            }
        )*
    };
}

/// Implementation detail of [`export_fmi2!`]: short names of the C types.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_type {
    (()) => { () };
    (usize) => { usize };
    (Component) => { $crate::types::fmi2Component };
    (FmuState) => { $crate::types::fmi2FMUstate };
    (Status) => { $crate::types::fmi2Status };
    (StatusKind) => { $crate::types::fmi2StatusKind };
    (Type) => { $crate::types::fmi2Type };
    (Real) => { $crate::types::fmi2Real };
    (Integer) => { $crate::types::fmi2Integer };
    (Boolean) => { $crate::types::fmi2Boolean };
    (String) => { $crate::types::fmi2String };
    (Byte) => { $crate::types::fmi2Byte };
    (Vr) => { $crate::types::fmi2ValueReference };
    (Callbacks) => { $crate::types::fmi2CallbackFunctions };
    (*const $($t:tt)+) => { *const $crate::__fmi2_type!($($t)+) };
    (*mut $($t:tt)+) => { *mut $crate::__fmi2_type!($($t)+) };
}
