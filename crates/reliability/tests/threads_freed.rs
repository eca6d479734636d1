//! No thread outlives the FMI call that started it. The open-loop
//! structures solve their Monte Carlo realisations on several threads
//! during `fmi2ExitInitializationMode`; an importer that frees the instance
//! and unloads the library (fmpy does) must be left with the threads it had,
//! or threads whose code is gone would remain in its process.
//!
//! Alone in its test binary, so that no other test starts or ends threads
//! while this one counts them.

use std::time::{Duration, Instant};

use reliability::{Fmu, Kind, Val};

/// The threads of this process now (`/proc/self/task`, a Toolhelp snapshot on Windows).
fn threads() -> usize {
    reliability::thread_count()
}

/// The thread count once it is back at `want`, or the last one seen after a
/// grace period: a joined thread leaves `/proc/self/task` a few microseconds
/// after `pthread_join` returns (the kernel reaps it after clearing its id),
/// while a pooled thread never leaves.
fn settled(want: usize) -> usize {
    let deadline = Instant::now() + Duration::from_millis(200);
    loop {
        let n = threads();
        if n == want || Instant::now() > deadline {
            return n;
        }
        std::thread::sleep(Duration::from_millis(1));
    }
}

/// Instantiates an open-loop controller, plans its profile (more
/// realisations than one thread's share of a batch, so several threads and
/// several batches run), steps it and frees it.
fn open_loop_instance(structure: &str) {
    let f = Fmu::in_init(Kind::Controller);
    f.ok(
        f.set("structure", &Val::Item(structure.into())),
        "structure",
    );
    f.ok(f.set("process", &Val::Item("ou".into())), "process");
    f.ok(f.set("tau", &Val::Real(0.2)), "tau");
    f.ok(f.set("mc_samples", &Val::Int(600)), "mc_samples");
    f.ok(f.exit_init(), "fmi2ExitInitializationMode");
    for k in 0..100 {
        f.ok(f.step(f64::from(k) * 1e-3, 1e-3), "fmi2DoStep");
    }
    assert!(f.real("u").abs() > 0.0, "{structure}: the profile drives");
    f.ok(f.terminate(), "fmi2Terminate");
    // dropped here: fmi2FreeInstance
}

#[test]
fn freeing_an_open_loop_controller_leaves_the_threads_the_process_had() {
    // Load the library first: what is counted is what the instance leaves.
    let _ = Kind::Controller.api();
    for structure in ["open_loop_expected_control", "open_loop_expected_switching"] {
        let before = threads();
        open_loop_instance(structure);
        let after = settled(before);
        println!(
            "{structure}: {before} threads before fmi2Instantiate, {after} after fmi2FreeInstance"
        );
        assert_eq!(
            after,
            before,
            "{structure}: {} thread(s) left in the process after fmi2FreeInstance",
            after as isize - before as isize
        );
    }
}
