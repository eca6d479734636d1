//! Reliability tests of the two FMUs through their C API (test-only crate).
//!
//! An FMU runs inside someone else's tool: it must never crash it, never
//! corrupt its data, and always say clearly what was wrong. The tests in
//! `tests/` load the shipped shared libraries ([`api`]) and drive them as an
//! importer would ([`fmu`]):
//!
//! * `bad_input`: every parameter and input of both FMUs out of its range,
//!   non-finite, or malformed ([`cases`], generated from the variable tables
//!   plus `bad_input.json`), each answered with `fmi2Error` and a message
//!   naming the variable, the value and the allowed range, then `fmi2Reset`
//!   and a normal run, bit-identical to a fresh instance's; the same cases
//!   against the FMI 3.0 builds ([`fmi3`]), whose good runs must also be
//!   the 2.0 builds' bit for bit;
//! * `misuse`: calls out of state order, unknown references, null arrays,
//!   bad step sizes, bad instantiation arguments;
//! * `fuzz`: seeded random call sequences checked against an independent
//!   model of the FMI 2.0 state machine ([`oracle`]);
//! * `soak`: 10^7 steps without drift, instantiate/free cycles without
//!   memory growth, threads, FMU state round trips;
//! * `threads_freed`: an open-loop controller, whose planning runs on
//!   several threads, leaves the process with the threads it had once it is
//!   freed (`/proc/self/task` counted before and after).
//!
//! See `docs/reliability.md` for the figures and how to rerun each part.

pub mod api;
pub mod cases;
pub mod expected;
pub mod fmi3;
pub mod fmu;
pub mod importer;
pub mod oracle;
pub mod rng;

pub use api::{Api, Kind};
pub use fmi_runtime::Status;
pub use fmu::{Fmu, Instantiation, Message, Val, status};
pub use importer::Importer;

/// The resident set size of this process in bytes (`/proc/self/statm`).
pub fn rss_bytes() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: u64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .expect("statm: resident pages");
    // The page size of every Linux platform we ship (x86-64, AArch64 with 4 KiB pages).
    pages * 4096
}

/// A count from the environment (`name`), else `default`: lets the valgrind
/// step and a developer scale the long tests.
pub fn env_count(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.replace('_', "").parse().ok())
        .unwrap_or(default)
}
