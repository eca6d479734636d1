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

/// The resident set size of this process in bytes: `/proc/self/statm` on
/// Linux, the working set (`K32GetProcessMemoryInfo`) on Windows.
pub fn rss_bytes() -> u64 {
    #[cfg(windows)]
    return windows::working_set();
    #[cfg(not(windows))]
    {
        let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
        let pages: u64 = statm
            .split_whitespace()
            .nth(1)
            .and_then(|s| s.parse().ok())
            .expect("statm: resident pages");
        // The page size of every Linux platform we ship (x86-64, AArch64 with 4 KiB pages).
        pages * 4096
    }
}

/// The threads of this process now: `/proc/self/task` on Linux, a
/// Toolhelp snapshot on Windows.
pub fn thread_count() -> usize {
    #[cfg(windows)]
    return windows::threads();
    #[cfg(not(windows))]
    std::fs::read_dir("/proc/self/task")
        .expect("/proc/self/task")
        .count()
}

/// What the Windows builds of the tests ask the system (kernel32).
#[cfg(windows)]
mod windows {
    use std::ffi::c_void;

    type Handle = *mut c_void;

    #[repr(C)]
    struct ProcessMemoryCounters {
        cb: u32,
        page_fault_count: u32,
        peak_working_set_size: usize,
        working_set_size: usize,
        quota_peak_paged_pool_usage: usize,
        quota_paged_pool_usage: usize,
        quota_peak_non_paged_pool_usage: usize,
        quota_non_paged_pool_usage: usize,
        pagefile_usage: usize,
        peak_pagefile_usage: usize,
    }

    #[repr(C)]
    struct ThreadEntry32 {
        size: u32,
        usage: u32,
        thread_id: u32,
        owner_process_id: u32,
        base_priority: i32,
        delta_priority: i32,
        flags: u32,
    }

    const TH32CS_SNAPTHREAD: u32 = 0x4;

    #[link(name = "kernel32")]
    unsafe extern "system" {
        fn GetCurrentProcess() -> Handle;
        fn GetCurrentProcessId() -> u32;
        fn K32GetProcessMemoryInfo(p: Handle, c: *mut ProcessMemoryCounters, cb: u32) -> i32;
        fn CreateToolhelp32Snapshot(flags: u32, process: u32) -> Handle;
        fn Thread32First(snapshot: Handle, entry: *mut ThreadEntry32) -> i32;
        fn Thread32Next(snapshot: Handle, entry: *mut ThreadEntry32) -> i32;
        fn CloseHandle(h: Handle) -> i32;
    }

    pub fn working_set() -> u64 {
        let cb = size_of::<ProcessMemoryCounters>() as u32;
        // SAFETY: plain data, zero is a valid value.
        let mut c: ProcessMemoryCounters = unsafe { std::mem::zeroed() };
        c.cb = cb;
        // SAFETY: the pseudo handle of this process and a buffer of `cb` bytes.
        let ok = unsafe { K32GetProcessMemoryInfo(GetCurrentProcess(), &mut c, cb) };
        assert!(ok != 0, "K32GetProcessMemoryInfo failed");
        c.working_set_size as u64
    }

    pub fn threads() -> usize {
        // SAFETY: a snapshot handle, closed below; entries are plain data with their size set.
        unsafe {
            let snapshot = CreateToolhelp32Snapshot(TH32CS_SNAPTHREAD, 0);
            assert!(snapshot as isize != -1, "CreateToolhelp32Snapshot failed");
            let me = GetCurrentProcessId();
            let mut entry: ThreadEntry32 = std::mem::zeroed();
            entry.size = size_of::<ThreadEntry32>() as u32;
            let mut n = 0;
            let mut more = Thread32First(snapshot, &mut entry) != 0;
            while more {
                n += usize::from(entry.owner_process_id == me);
                more = Thread32Next(snapshot, &mut entry) != 0;
            }
            CloseHandle(snapshot);
            n
        }
    }
}

/// A count from the environment (`name`), else `default`: lets the valgrind
/// step and a developer scale the long tests.
pub fn env_count(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|s| s.replace('_', "").parse().ok())
        .unwrap_or(default)
}
