//! The C types of the FMI 2.0 API (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`),
//! declared here so that the layer needs no generated bindings.
//!
//! Enumerations that the importer passes *in* (`fmi2Type`, `fmi2StatusKind`)
//! are plain `c_int`s: an out-of-range value from C must be a checked error,
//! not undefined behaviour. `fmi2Status` is a Rust enum because the FMU only
//! ever produces it.

#![allow(non_camel_case_types, non_upper_case_globals)]

use std::ffi::{c_char, c_int, c_uint, c_void};

pub use crate::types::Status;

/// Pointer to an FMU instance (the `Box` of an [`Instance`](crate::Instance)).
pub type fmi2Component = *mut c_void;
/// Pointer to the importer's environment, passed back to its callbacks.
pub type fmi2ComponentEnvironment = *mut c_void;
/// Pointer to a saved FMU state.
pub type fmi2FMUstate = *mut c_void;
/// Value reference of a variable.
pub type fmi2ValueReference = c_uint;
/// `double`.
pub type fmi2Real = f64;
/// `int`.
pub type fmi2Integer = c_int;
/// `int`, [`fmi2True`] or [`fmi2False`].
pub type fmi2Boolean = c_int;
/// `char`.
pub type fmi2Char = c_char;
/// `const char*`, NUL-terminated.
pub type fmi2String = *const fmi2Char;
/// `char`, one byte of a serialized FMU state.
pub type fmi2Byte = c_char;

/// The true value of [`fmi2Boolean`].
pub const fmi2True: fmi2Boolean = 1;
/// The false value of [`fmi2Boolean`].
pub const fmi2False: fmi2Boolean = 0;

/// `fmi2Type` (FMI 2.0 section 2.1.5): `fmi2ModelExchange` = 0, `fmi2CoSimulation` = 1.
pub type fmi2Type = c_int;
/// `fmi2ModelExchange`.
pub const fmi2ModelExchange: fmi2Type = 0;
/// `fmi2CoSimulation`.
pub const fmi2CoSimulation: fmi2Type = 1;

/// `fmi2StatusKind` (FMI 2.0 section 4.2.3).
pub type fmi2StatusKind = c_int;
/// `fmi2DoStepStatus`.
pub const fmi2DoStepStatus: fmi2StatusKind = 0;
/// `fmi2PendingStatus`.
pub const fmi2PendingStatus: fmi2StatusKind = 1;
/// `fmi2LastSuccessfulTime`.
pub const fmi2LastSuccessfulTime: fmi2StatusKind = 2;
/// `fmi2Terminated`.
pub const fmi2Terminated: fmi2StatusKind = 3;

/// `fmi2Status`.
pub type fmi2Status = Status;

/// `fmi2CallbackLogger`: variadic, `printf`-like. The layer always calls it
/// with the format `"%s"` and the message as the single argument.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
>;
/// `fmi2CallbackAllocateMemory` (never called: `canNotUseMemoryManagementFunctions="true"`).
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory` (never called).
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// `fmi2StepFinished` (never called: no asynchronous steps).
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

/// `fmi2CallbackFunctions` (FMI 2.0 section 2.1.5). Copied at instantiation.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
#[allow(non_snake_case)]
pub struct fmi2CallbackFunctions {
    /// The logger; may be null (the layer then logs nothing).
    pub logger: fmi2CallbackLogger,
    /// Unused.
    pub allocateMemory: fmi2CallbackAllocateMemory,
    /// Unused.
    pub freeMemory: fmi2CallbackFreeMemory,
    /// Unused.
    pub stepFinished: fmi2StepFinished,
    /// Passed back as the first argument of `logger`.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

// Layout checks against the C header on the platforms we ship (LP64).
const _: () = assert!(
    std::mem::size_of::<fmi2CallbackFunctions>() == 5 * std::mem::size_of::<*const c_void>()
);

/// The short names of the C types in the FMI 2.0 table ([`crate::fmi2_functions!`]).
pub mod short {
    use super::*;

    /// [`fmi2Component`].
    pub type Component = fmi2Component;
    /// [`fmi2FMUstate`].
    pub type FmuState = fmi2FMUstate;
    /// [`fmi2Status`].
    pub type Status = fmi2Status;
    /// [`fmi2StatusKind`].
    pub type StatusKind = fmi2StatusKind;
    /// [`fmi2Type`].
    pub type Type = fmi2Type;
    /// [`fmi2Real`].
    pub type Real = fmi2Real;
    /// [`fmi2Integer`].
    pub type Integer = fmi2Integer;
    /// [`fmi2Boolean`].
    pub type Boolean = fmi2Boolean;
    /// [`fmi2String`].
    pub type String = fmi2String;
    /// [`fmi2Byte`].
    pub type Byte = fmi2Byte;
    /// [`fmi2ValueReference`].
    pub type Vr = fmi2ValueReference;
    /// [`fmi2CallbackFunctions`].
    pub type Callbacks = fmi2CallbackFunctions;
}
