//! The C types of the FMI 3.0 API (`fmi3PlatformTypes.h`,
//! `fmi3FunctionTypes.h`), declared here so that the layer needs no
//! generated bindings.
//!
//! `fmi3Boolean` is a C `bool` (one byte): it is read as a `u8` and any
//! non-zero byte is true, so that a byte other than 0 or 1 from C is not
//! undefined behaviour. `fmi3Status` has the values of [`Status`] (which
//! the FMI 3.0 front never returns as `Pending`).

#![allow(non_camel_case_types, non_upper_case_globals)]

use std::ffi::{c_char, c_int, c_uint, c_void};

pub use crate::types::Status;

/// Pointer to an FMU instance.
pub type fmi3Instance = *mut c_void;
/// Pointer to the importer's environment, passed back to its callbacks.
pub type fmi3InstanceEnvironment = *mut c_void;
/// Pointer to a saved FMU state.
pub type fmi3FMUState = *mut c_void;
/// Value reference of a variable.
pub type fmi3ValueReference = c_uint;
/// `float`.
pub type fmi3Float32 = f32;
/// `double`.
pub type fmi3Float64 = f64;
/// `int8_t`.
pub type fmi3Int8 = i8;
/// `uint8_t`.
pub type fmi3UInt8 = u8;
/// `int16_t`.
pub type fmi3Int16 = i16;
/// `uint16_t`.
pub type fmi3UInt16 = u16;
/// `int32_t`.
pub type fmi3Int32 = i32;
/// `uint32_t`.
pub type fmi3UInt32 = u32;
/// `int64_t`.
pub type fmi3Int64 = i64;
/// `uint64_t`.
pub type fmi3UInt64 = u64;
/// `bool`, read as its byte.
pub type fmi3Boolean = u8;
/// `char`.
pub type fmi3Char = c_char;
/// `const char*`, NUL-terminated.
pub type fmi3String = *const fmi3Char;
/// `uint8_t`, one byte of a serialized FMU state or a binary.
pub type fmi3Byte = u8;
/// `const uint8_t*`.
pub type fmi3Binary = *const fmi3Byte;
/// `bool`, a clock's tick.
pub type fmi3Clock = u8;
/// `fmi3Status`.
pub type fmi3Status = Status;
/// `fmi3DependencyKind` (an `enum`, never produced: no dependency queries).
pub type fmi3DependencyKind = c_int;
/// `fmi3IntervalQualifier` (an `enum`, never produced: no clocks).
pub type fmi3IntervalQualifier = c_int;

/// The true value of [`fmi3Boolean`].
pub const fmi3True: fmi3Boolean = 1;
/// The false value of [`fmi3Boolean`].
pub const fmi3False: fmi3Boolean = 0;

/// `fmi3LogMessageCallback`.
pub type fmi3LogMessageCallback =
    Option<unsafe extern "C" fn(fmi3InstanceEnvironment, fmi3Status, fmi3String, fmi3String)>;
/// `fmi3IntermediateUpdateCallback` (never called: `providesIntermediateUpdate="false"`).
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        fmi3InstanceEnvironment,
        fmi3Float64,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ),
>;
/// `fmi3ClockUpdateCallback` (never called: no Scheduled Execution).
pub type fmi3ClockUpdateCallback = Option<unsafe extern "C" fn(fmi3InstanceEnvironment)>;
/// `fmi3LockPreemptionCallback` (never called).
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
/// `fmi3UnlockPreemptionCallback` (never called).
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

/// The short names of the C types in the FMI 3.0 table ([`crate::fmi3_functions!`]).
pub mod short {
    use super::*;

    /// [`fmi3Instance`].
    pub type Instance = fmi3Instance;
    /// [`fmi3InstanceEnvironment`].
    pub type Environment = fmi3InstanceEnvironment;
    /// [`fmi3FMUState`].
    pub type FmuState = fmi3FMUState;
    /// [`fmi3Status`].
    pub type Status = fmi3Status;
    /// [`fmi3Float32`].
    pub type Float32 = fmi3Float32;
    /// [`fmi3Float64`].
    pub type Float64 = fmi3Float64;
    /// [`fmi3Int8`].
    pub type Int8 = fmi3Int8;
    /// [`fmi3UInt8`].
    pub type UInt8 = fmi3UInt8;
    /// [`fmi3Int16`].
    pub type Int16 = fmi3Int16;
    /// [`fmi3UInt16`].
    pub type UInt16 = fmi3UInt16;
    /// [`fmi3Int32`].
    pub type Int32 = fmi3Int32;
    /// [`fmi3UInt32`].
    pub type UInt32 = fmi3UInt32;
    /// [`fmi3Int64`].
    pub type Int64 = fmi3Int64;
    /// [`fmi3UInt64`].
    pub type UInt64 = fmi3UInt64;
    /// [`fmi3Boolean`].
    pub type Boolean = fmi3Boolean;
    /// [`fmi3String`].
    pub type String = fmi3String;
    /// [`fmi3Byte`].
    pub type Byte = fmi3Byte;
    /// [`fmi3Binary`].
    pub type Binary = fmi3Binary;
    /// [`fmi3Clock`].
    pub type Clock = fmi3Clock;
    /// [`fmi3ValueReference`].
    pub type Vr = fmi3ValueReference;
    /// [`fmi3DependencyKind`].
    pub type DependencyKind = fmi3DependencyKind;
    /// [`fmi3IntervalQualifier`].
    pub type IntervalQualifier = fmi3IntervalQualifier;
    /// [`fmi3LogMessageCallback`].
    pub type LogMessage = fmi3LogMessageCallback;
    /// [`fmi3LogMessageCallback`] as an importer declares the one it hands
    /// in: the status received as a `c_int`.
    pub type ImportedLogMessage = Option<
        unsafe extern "C" fn(fmi3InstanceEnvironment, std::ffi::c_int, fmi3String, fmi3String),
    >;
    /// [`fmi3IntermediateUpdateCallback`].
    pub type IntermediateUpdate = fmi3IntermediateUpdateCallback;
    /// [`fmi3ClockUpdateCallback`].
    pub type ClockUpdate = fmi3ClockUpdateCallback;
    /// [`fmi3LockPreemptionCallback`].
    pub type LockPreemption = fmi3LockPreemptionCallback;
    /// [`fmi3UnlockPreemptionCallback`].
    pub type UnlockPreemption = fmi3UnlockPreemptionCallback;
}
