//! The status every FMI function returns, the same in both standards.

use std::ffi::c_int;

/// `fmi2Status` (FMI 2.0 section 2.1.3) and `fmi3Status` (FMI 3.0 section
/// 2.2.3): the same values, ordered by severity.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    /// `fmi2OK`: all well.
    OK = 0,
    /// `fmi2Warning`: things are not quite right, but the computation can continue.
    Warning = 1,
    /// `fmi2Discard`: the request was not carried out (unsupported status kind).
    Discard = 2,
    /// `fmi2Error`: the instance cannot continue; reset, restore a state or free it.
    Error = 3,
    /// `fmi2Fatal`: the instance is corrupted; only freeing it is possible.
    Fatal = 4,
    /// `fmi2Pending`: never returned (no asynchronous steps).
    Pending = 5,
}

impl Status {
    /// The C spelling, for messages (`"fmi2Error"`).
    pub fn c_name(self) -> &'static str {
        match self {
            Status::OK => "fmi2OK",
            Status::Warning => "fmi2Warning",
            Status::Discard => "fmi2Discard",
            Status::Error => "fmi2Error",
            Status::Fatal => "fmi2Fatal",
            Status::Pending => "fmi2Pending",
        }
    }
}

// The C enum is an `int`.
const _: () = assert!(std::mem::size_of::<Status>() == std::mem::size_of::<c_int>());
