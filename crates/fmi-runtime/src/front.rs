//! The C side both fronts share, generic over the model and the front: the
//! handles, the frame of every function that takes an instance (`guard`:
//! panic containment, the handle check, the state-machine mask), the arrays
//! and strings of the get and set functions, instance creation and the
//! decoding of its names, the FMU state functions and the refusal of a
//! function the FMUs do not provide. A front ([`crate::fmi2`],
//! [`crate::fmi3`]) adds its table of C functions and what its standard
//! does differently.
//!
//! The functions a table names as `shared` take the row's call first, then
//! the C arguments ([`crate::functions`]).
//!
//! # Safety
//!
//! The `unsafe` functions here are called by the exported C functions with
//! the arguments an FMI importer passed, as the standard specifies: an
//! instance pointer is null or one returned by this FMU's instantiation and
//! not yet freed; an FMU state pointer is null or one this FMU returned;
//! arrays have the given lengths; strings are NUL-terminated. Null pointers,
//! foreign handles and wrong lengths are checked and rejected with an error
//! status.

use std::any::Any;
use std::ffi::{CStr, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::ptr;

use crate::instance::{Call as _, FmuState, Front, Instance};
use crate::model::{Logger, Model, c_string};
use crate::types::Status;

/// Tag of a live instance allocation.
const INSTANCE_MAGIC: u64 = 0x5254_4f43_494e_5354; // "RTOCINST"
/// Tag of a live FMU state allocation.
const STATE_MAGIC: u64 = 0x5254_4f43_5354_4154; // "RTOCSTAT"

/// The tag of model `M`'s allocations of kind `base`: the base mixed with
/// the model's GUID, so that a handle of another FMU built from this layer
/// (an importer mixing up two FMUs' pointers) is refused instead of being
/// read as one of ours.
fn tag<M: Model>(base: u64) -> u64 {
    base ^ M::info().guid_hash()
}

/// The tag of model `M`'s instances behind front `F`: an instance of the
/// other standard's front (where both live in one process) is another type.
fn instance_tag<M: Model, F: Front>() -> u64 {
    tag::<M>(INSTANCE_MAGIC) ^ ((F::STANDARD as u64) << 56)
}

/// What an instance pointer points to. `repr(C)` with the tag first: the
/// tag is at offset 0 for every model, so checking a foreign pointer reads
/// only its first 8 bytes (Rust's default layout may put it anywhere, and
/// did put it at different offsets for the two FMUs).
#[repr(C)]
struct Handle<M: Model, F: Front> {
    magic: u64,
    instance: Instance<M, F>,
}

/// What an FMU state pointer points to (tag first, as [`Handle`]).
#[repr(C)]
struct StateHandle<M: Model> {
    magic: u64,
    state: FmuState<M>,
}

/// The instance behind `c`, if `c` is one of ours.
///
/// # Safety
///
/// `c` is null or a pointer returned by this FMU's instantiation.
pub(crate) unsafe fn instance<'a, M: Model, F: Front>(
    c: *mut c_void,
) -> Option<&'a mut Instance<M, F>> {
    if c.is_null() {
        return None;
    }
    // SAFETY: non-null `c` was returned by an instantiation (the caller's
    // contract); every such allocation starts with its 8-byte tag.
    let magic = unsafe { c.cast::<u64>().read() };
    if magic != instance_tag::<M, F>() {
        return None;
    }
    // SAFETY: the tag says it is a `Handle<M, F>` of this model.
    Some(unsafe { &mut (*c.cast::<Handle<M, F>>()).instance })
}

/// The state behind `s`, if it is one of ours.
///
/// # Safety
///
/// `s` is null or a pointer returned by this FMU's get or deserialize.
unsafe fn fmu_state<'a, M: Model>(s: *mut c_void) -> Option<&'a mut FmuState<M>> {
    if s.is_null() {
        return None;
    }
    // SAFETY: non-null `s` was returned by a get or a deserialize of an FMU
    // state (the caller's contract): it starts with its tag.
    let magic = unsafe { s.cast::<u64>().read() };
    if magic != tag::<M>(STATE_MAGIC) {
        return None;
    }
    // SAFETY: the tag says it is a `StateHandle<M>` of this model.
    Some(unsafe { &mut (*s.cast::<StateHandle<M>>()).state })
}

/// The machine state of the instance behind `c` (for tests).
///
/// # Safety
///
/// As the [module's contract](self).
#[cfg(test)]
pub(crate) unsafe fn machine_state<M: Model, F: Front>(
    c: *mut c_void,
) -> Option<crate::instance::MachineState> {
    // SAFETY: forwarded caller contract.
    unsafe { instance::<M, F>(c) }.map(|i| i.machine_state())
}

fn new_state<M: Model>(state: FmuState<M>) -> *mut c_void {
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
/// state-machine check of `call` (its mask), then `f` (the argument checks
/// and the dispatch to the [`Instance`] method). A null or foreign `c`
/// gives an error status (there is nobody to log to); a contained panic the
/// fatal status and a logged message, never an unwind across the C boundary.
///
/// Inlined: each instance of it serves one C function (its closure's type
/// is that function's), and out of line the function only moved its
/// arguments into a closure for it (86 instructions per co-simulation
/// step, `cargo xtask bench steps`).
///
/// # Safety
///
/// As the [module's contract](self).
#[inline(always)]
pub(crate) unsafe fn guard<M: Model, F: Front>(
    c: *mut c_void,
    call: F::Call,
    f: impl FnOnce(&mut Instance<M, F>) -> Status,
) -> Status {
    let run = || {
        // SAFETY: forwarded caller contract.
        let inst = unsafe { instance::<M, F>(c) }?;
        Some(match inst.allow(call) {
            Status::OK => f(inst),
            refused => refused,
        })
    };
    match catch_unwind(AssertUnwindSafe(run)) {
        Ok(Some(status)) => status,
        Ok(None) => Status::Error,
        // SAFETY: as above; `c` was one of ours when the call began.
        Err(payload) => match unsafe { instance::<M, F>(c) } {
            Some(inst) => contained(inst, call, payload),
            None => Status::Fatal,
        },
    }
}

/// What a contained panic of `call` gives: a logged message and the fatal
/// status. Out of line, so that the functions it guards keep nothing for
/// the message (with [`null_array`], 78 instructions per co-simulation step).
#[cold]
#[inline(never)]
fn contained<M: Model, F: Front>(
    inst: &mut Instance<M, F>,
    call: F::Call,
    payload: Box<dyn Any + Send>,
) -> Status {
    let msg = format!(
        "panic in the FMU (a bug; please report it): {}",
        panic_message(payload.as_ref())
    );
    // Even logging must not unwind out of here.
    let _ = catch_unwind(AssertUnwindSafe(|| inst.fatal(call, &msg)));
    Status::Fatal
}

/// A slice from a C array; `None` if the pointer is null with `n > 0`.
///
/// # Safety
///
/// `p` is null or points to `n` elements.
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
///
/// # Safety
///
/// `p` is null or points to `n` writable elements.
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
///
/// # Safety
///
/// `s` is null or NUL-terminated.
pub(crate) unsafe fn text<'a>(s: *const c_char) -> Option<Result<&'a str, std::str::Utf8Error>> {
    if s.is_null() {
        return None;
    }
    // SAFETY: the caller passes a NUL-terminated string.
    Some(unsafe { CStr::from_ptr(s) }.to_str())
}

/// An instance name as text (bytes that are not UTF-8 replaced), `None` if null.
///
/// # Safety
///
/// As [`text`].
pub(crate) unsafe fn instance_name(s: *const c_char) -> Option<String> {
    if s.is_null() {
        return None;
    }
    // SAFETY: the caller passes a NUL-terminated string.
    let bytes = unsafe { CStr::from_ptr(s) }.to_bytes();
    Some(String::from_utf8_lossy(bytes).into_owned())
}

/// The GUID (instantiation token) an importer passed, `"(not UTF-8)"` for
/// bytes that cannot be one; `None` if null.
///
/// # Safety
///
/// As [`text`].
pub(crate) unsafe fn token<'a>(s: *const c_char) -> Option<&'a str> {
    // SAFETY: forwarded caller contract.
    unsafe { text(s) }.map(|t| t.unwrap_or("(not UTF-8)"))
}

/// A new instance for `token` behind a tagged handle, or null (the reason
/// logged to `log`).
pub(crate) fn create<M: Model, F: Front>(token: &str, log: Logger) -> *mut c_void {
    match Instance::<M, F>::new(token, log) {
        Ok(instance) => Box::into_raw(Box::new(Handle {
            magic: instance_tag::<M, F>(),
            instance,
        }))
        .cast::<c_void>(),
        Err(_) => ptr::null_mut(),
    }
}

/// The error of a null array with a non-zero length (out of line: the get
/// and set functions keep nothing for its message).
#[cold]
#[inline(never)]
pub(crate) fn null_array<M: Model, F: Front>(
    inst: &mut Instance<M, F>,
    call: F::Call,
    what: &str,
    n: usize,
) -> Status {
    inst.reject(call, &format!("{what} is NULL but its length is {n}"))
}

/// What the shared C side needs of a front beyond what the instance needs:
/// how it names and checks the arrays of its get and set functions.
pub trait CApi: Front {
    /// The function that tells the size of a serialized state (named when
    /// the size given is too small).
    const SERIALIZED_SIZE: Self::Call;

    /// The names of the value-reference and the value arguments, for messages.
    const NAMES: (&'static str, &'static str);

    /// The checks of the arrays beyond null pointers (`n_values` values for
    /// `vrs`), before the instance's own.
    fn check<M: Model>(
        inst: &mut Instance<M, Self>,
        call: Self::Call,
        vrs: &[u32],
        n_values: usize,
    ) -> Result<(), Status>;
}

/// The value references of a get or a set, checked.
///
/// # Safety
///
/// `vr` is null or points to `nvr` value references.
unsafe fn value_references<'a, M: Model, F: CApi>(
    inst: &mut Instance<M, F>,
    call: F::Call,
    vr: *const u32,
    nvr: usize,
) -> Result<&'a [u32], Status> {
    // SAFETY: forwarded caller contract.
    match unsafe { slice(vr, nvr) } {
        Some(vrs) => Ok(vrs),
        None => Err(null_array(inst, call, F::NAMES.0, nvr)),
    }
}

/// The arrays of a get: the value references and the output, checked.
///
/// # Safety
///
/// `vr` is null or points to `nvr` value references, `values` null or to
/// `n_values` writable values.
unsafe fn get_arrays<'a, M: Model, F: CApi, T>(
    inst: &mut Instance<M, F>,
    call: F::Call,
    (vr, nvr): (*const u32, usize),
    (values, n_values): (*mut T, usize),
) -> Result<(&'a [u32], &'a mut [T]), Status> {
    // SAFETY: forwarded caller contract.
    let vrs = unsafe { value_references(inst, call, vr, nvr) }?;
    // SAFETY: forwarded caller contract.
    let Some(out) = (unsafe { slice_mut(values, n_values) }) else {
        return Err(null_array(inst, call, F::NAMES.1, n_values));
    };
    F::check(inst, call, vrs, n_values)?;
    Ok((vrs, out))
}

/// The arrays of a set: the value references and the input, checked.
///
/// # Safety
///
/// `vr` is null or points to `nvr` value references, `values` null or to
/// `n_values` values.
unsafe fn set_arrays<'a, M: Model, F: CApi, T>(
    inst: &mut Instance<M, F>,
    call: F::Call,
    (vr, nvr): (*const u32, usize),
    (values, n_values): (*const T, usize),
) -> Result<(&'a [u32], &'a [T]), Status> {
    // SAFETY: forwarded caller contract.
    let vrs = unsafe { value_references(inst, call, vr, nvr) }?;
    // SAFETY: forwarded caller contract.
    let Some(input) = (unsafe { slice(values, n_values) }) else {
        return Err(null_array(inst, call, F::NAMES.1, n_values));
    };
    F::check(inst, call, vrs, n_values)?;
    Ok((vrs, input))
}

/// A get whose C and Rust types coincide: no buffer. The instance writes
/// `values` only after every check has passed, so an error leaves the
/// caller's array untouched.
///
/// # Safety
///
/// As [`guard`] and [`get_arrays`].
pub(crate) unsafe fn get_direct<M: Model, F: CApi, T>(
    c: *mut c_void,
    call: F::Call,
    vr: (*const u32, usize),
    values: (*mut T, usize),
    get: impl FnOnce(&mut Instance<M, F>, &[u32], &mut [T]) -> Status,
) -> Status {
    // SAFETY: forwarded caller contract.
    unsafe {
        guard::<M, F>(c, call, |inst| match get_arrays(inst, call, vr, values) {
            Ok((vrs, out)) => get(inst, vrs, out),
            Err(status) => status,
        })
    }
}

/// A get into a buffer of the Rust type, converted into the caller's array
/// only when every check has passed.
///
/// # Safety
///
/// As [`guard`] and [`get_arrays`].
pub(crate) unsafe fn get_converted<M: Model, F: CApi, T: Copy + Default, C>(
    c: *mut c_void,
    call: F::Call,
    vr: (*const u32, usize),
    values: (*mut C, usize),
    get: impl FnOnce(&mut Instance<M, F>, &[u32], &mut [T]) -> Status,
    convert: impl Fn(T) -> C,
) -> Status {
    // SAFETY: forwarded caller contract.
    unsafe {
        guard::<M, F>(c, call, |inst| {
            let (vrs, out) = match get_arrays(inst, call, vr, values) {
                Ok(arrays) => arrays,
                Err(status) => return status,
            };
            let mut buffer = vec![T::default(); vrs.len()];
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

/// A set whose C and Rust types coincide: no copy (the instance checks
/// every value before it sets any).
///
/// # Safety
///
/// As [`guard`] and [`set_arrays`].
pub(crate) unsafe fn set_direct<M: Model, F: CApi, T>(
    c: *mut c_void,
    call: F::Call,
    vr: (*const u32, usize),
    values: (*const T, usize),
    set: impl FnOnce(&mut Instance<M, F>, &[u32], &[T]) -> Status,
) -> Status {
    // SAFETY: forwarded caller contract.
    unsafe {
        guard::<M, F>(c, call, |inst| match set_arrays(inst, call, vr, values) {
            Ok((vrs, input)) => set(inst, vrs, input),
            Err(status) => status,
        })
    }
}

/// A set of values converted from the C type first (a conversion may
/// refuse a value), then the instance's set.
///
/// # Safety
///
/// As [`guard`] and [`set_arrays`].
pub(crate) unsafe fn set_converted<M: Model, F: CApi, T, C: Copy>(
    c: *mut c_void,
    call: F::Call,
    vr: (*const u32, usize),
    values: (*const C, usize),
    set: impl FnOnce(&mut Instance<M, F>, &[u32], &[T]) -> Status,
    convert: impl Fn(&mut Instance<M, F>, u32, C) -> Result<T, Status>,
) -> Status {
    // SAFETY: forwarded caller contract.
    unsafe {
        guard::<M, F>(c, call, |inst| {
            let (vrs, input) = match set_arrays(inst, call, vr, values) {
                Ok(arrays) => arrays,
                Err(status) => return status,
            };
            let mut converted = Vec::with_capacity(vrs.len());
            for (&vr, &x) in vrs.iter().zip(input) {
                match convert(inst, vr, x) {
                    Ok(v) => converted.push(v),
                    Err(status) => return status,
                }
            }
            set(inst, vrs, &converted)
        })
    }
}

/// The strings of a get: the returned pointers stay valid until the next
/// string get on this instance (or its reset or freeing).
///
/// # Safety
///
/// As [`guard`] and [`get_arrays`].
pub(crate) unsafe fn get_strings<M: Model, F: CApi>(
    c: *mut c_void,
    call: F::Call,
    vr: (*const u32, usize),
    values: (*mut *const c_char, usize),
) -> Status {
    // SAFETY: forwarded caller contract.
    unsafe {
        guard::<M, F>(c, call, |inst| {
            let (vrs, out) = match get_arrays(inst, call, vr, values) {
                Ok(arrays) => arrays,
                Err(status) => return status,
            };
            let mut strings = vec![String::new(); vrs.len()];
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

/// The strings of a set, decoded (the instance copies them).
///
/// # Safety
///
/// As [`guard`] and [`set_arrays`]; each string is null or NUL-terminated.
pub(crate) unsafe fn set_strings<M: Model, F: CApi>(
    c: *mut c_void,
    call: F::Call,
    vr: (*const u32, usize),
    values: (*const *const c_char, usize),
) -> Status {
    // SAFETY: forwarded caller contract.
    unsafe {
        guard::<M, F>(c, call, |inst| {
            let (vrs, input) = match set_arrays(inst, call, vr, values) {
                Ok(arrays) => arrays,
                Err(status) => return status,
            };
            let name = F::NAMES.1;
            let mut strings = Vec::with_capacity(vrs.len());
            for (i, (&p, &vr)) in input.iter().zip(vrs).enumerate() {
                match text(p) {
                    Some(Ok(s)) => strings.push(s),
                    Some(Err(_)) => {
                        let msg = format!("{name}[{i}] (vr {vr}) is not valid UTF-8");
                        return inst.reject(call, &msg);
                    }
                    None => return inst.reject(call, &format!("{name}[{i}] (vr {vr}) is NULL")),
                }
            }
            inst.set_string(vrs, &strings)
        })
    }
}

/// `SetDebugLogging`: the categories decoded, then the instance's.
///
/// # Safety
///
/// As [`guard`]; `categories` null or `n_categories` strings.
pub(crate) unsafe fn set_debug_logging<M: Model, F: Front>(
    c: *mut c_void,
    call: F::Call,
    on: bool,
    n_categories: usize,
    categories: *const *const c_char,
) -> Status {
    // SAFETY: forwarded caller contract.
    unsafe {
        guard::<M, F>(c, call, |inst| {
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
            inst.set_debug_logging(on, &names)
        })
    }
}

/// `FreeInstance`: null or a foreign pointer is a no-op.
///
/// # Safety
///
/// As the [module's contract](self); `c` is not used after this call.
pub unsafe fn free_instance<M: Model, F: Front>(_call: F::Call, c: *mut c_void) {
    // SAFETY: caller contract.
    if unsafe { instance::<M, F>(c) }.is_none() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` is one of ours, so it came from `Box::into_raw` in `create::<M, F>`.
        let mut handle = unsafe { Box::from_raw(c.cast::<Handle<M, F>>()) };
        handle.magic = 0;
        drop(handle);
    }));
}

/// `ExitInitializationMode`.
///
/// # Safety
///
/// As the [module's contract](self).
pub unsafe fn exit_initialization_mode<M: Model, F: Front>(
    call: F::Call,
    c: *mut c_void,
) -> Status {
    // SAFETY: caller contract.
    unsafe { guard::<M, F>(c, call, |inst| inst.exit_initialization_mode()) }
}

/// `Terminate`.
///
/// # Safety
///
/// As the [module's contract](self).
pub unsafe fn terminate<M: Model, F: Front>(call: F::Call, c: *mut c_void) -> Status {
    // SAFETY: caller contract.
    unsafe { guard::<M, F>(c, call, |inst| inst.terminate()) }
}

/// `Reset`.
///
/// # Safety
///
/// As the [module's contract](self).
pub unsafe fn reset<M: Model, F: Front>(call: F::Call, c: *mut c_void) -> Status {
    // SAFETY: caller contract.
    unsafe { guard::<M, F>(c, call, |inst| inst.reset()) }
}

/// `GetFMUstate`: allocates a new state if `*state` is null, else
/// overwrites the given one (FMI 2.0 section 2.1.8).
///
/// # Safety
///
/// As the [module's contract](self); `state` null or a valid slot holding null or one of our states.
pub unsafe fn get_fmu_state<M: Model, F: Front>(
    call: F::Call,
    c: *mut c_void,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        guard::<M, F>(c, call, |inst| {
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

/// `SetFMUstate`.
///
/// # Safety
///
/// As the [module's contract](self); `state` null or one of our states.
pub unsafe fn set_fmu_state<M: Model, F: Front>(
    call: F::Call,
    c: *mut c_void,
    state: *mut c_void,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        guard::<M, F>(c, call, |inst| match fmu_state::<M>(state) {
            Some(s) => inst.set_fmu_state(s),
            None if state.is_null() => inst.reject(call, "FMUstate is NULL"),
            None => inst.reject(call, "FMUstate is not a state of this FMU"),
        })
    }
}

/// `FreeFMUstate`: frees `*state` and sets it to null; a null `*state` is
/// ignored.
///
/// # Safety
///
/// As the [module's contract](self); `state` null or a valid slot holding null or one of our states.
pub unsafe fn free_fmu_state<M: Model, F: Front>(
    call: F::Call,
    c: *mut c_void,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        guard::<M, F>(c, call, |inst| {
            let Some(slot) = state.as_mut() else {
                return inst.reject(call, "FMUstate is NULL");
            };
            if slot.is_null() {
                return Status::OK;
            }
            if fmu_state::<M>(*slot).is_none() {
                return inst.reject(call, "*FMUstate is not a state of this FMU");
            }
            // SAFETY: the tag says `*slot` came from `Box::into_raw` in `new_state::<M>`.
            let mut handle = Box::from_raw(slot.cast::<StateHandle<M>>());
            handle.magic = 0;
            drop(handle);
            *slot = ptr::null_mut();
            Status::OK
        })
    }
}

/// The serialized bytes of `state`, or a rejection.
///
/// # Safety
///
/// `state` null or one of our states.
unsafe fn state_bytes<M: Model, F: Front>(
    inst: &mut Instance<M, F>,
    call: F::Call,
    state: *mut c_void,
) -> Result<Vec<u8>, Status> {
    // SAFETY: caller contract.
    match unsafe { fmu_state::<M>(state) } {
        Some(s) => Ok(s.to_bytes()),
        None => Err(inst.reject(call, "FMUstate is NULL or not a state of this FMU")),
    }
}

/// `SerializedFMUstateSize`.
///
/// # Safety
///
/// As the [module's contract](self); `state` null or one of our states; `size` null or writable.
pub unsafe fn serialized_fmu_state_size<M: Model, F: Front>(
    call: F::Call,
    c: *mut c_void,
    state: *mut c_void,
    size: *mut usize,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        guard::<M, F>(c, call, |inst| {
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

/// `SerializeFMUstate`, into `size` bytes at `serialized`.
///
/// # Safety
///
/// As the [module's contract](self); `state` null or one of our states; `serialized` null or
/// `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model, F: CApi>(
    call: F::Call,
    c: *mut c_void,
    state: *mut c_void,
    serialized: *mut u8,
    size: usize,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        guard::<M, F>(c, call, |inst| {
            let bytes = match state_bytes(inst, call, state) {
                Ok(b) => b,
                Err(status) => return status,
            };
            if size < bytes.len() {
                let msg = format!(
                    "size = {size} is too small: the state needs {} bytes ({})",
                    bytes.len(),
                    F::SERIALIZED_SIZE.name()
                );
                return inst.reject(call, &msg);
            }
            let Some(out) = slice_mut(serialized, bytes.len()) else {
                return null_array(inst, call, "serializedState", size);
            };
            out.copy_from_slice(&bytes);
            Status::OK
        })
    }
}

/// `DeSerializeFMUstate`: into a new state if `*state` is null, else into
/// the given one.
///
/// # Safety
///
/// As the [module's contract](self); `serialized` null or `size` bytes; `state` null or a
/// valid slot holding null or one of our states.
pub unsafe fn deserialize_fmu_state<M: Model, F: Front>(
    call: F::Call,
    c: *mut c_void,
    serialized: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Status {
    // SAFETY: caller contract.
    unsafe {
        guard::<M, F>(c, call, |inst| {
            let Some(bytes) = slice(serialized, size) else {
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

/// A function of a feature these FMUs do not have: an error status, with
/// the reason logged (or the error status alone for a null or foreign
/// instance). `what` names the feature and the capability flag that
/// declares it absent.
///
/// # Safety
///
/// As the [module's contract](self).
pub unsafe fn refuse<M: Model, F: Front>(c: *mut c_void, call: F::Call, what: &str) -> Status {
    // SAFETY: caller contract.
    unsafe { guard::<M, F>(c, call, |inst| inst.unsupported(call, what)) }
}
