//! Soak and scale through the C API of the shipped libraries: 10^7 steps
//! without drift, many instances on many threads bit-identical to a
//! sequential run, FMU state round trips bit-identical including the random
//! generator. (Memory growth is measured alone in its process: `memory.rs`.)
//!
//! `RTOC_SOAK_STEPS` (default 10^7) scales the first.

use std::thread;

use fmi_runtime::fmi2::types::fmi2LastSuccessfulTime;
use reliability::{Fmu, Kind, Status, Val, env_count, status};

fn last_successful_time(f: &Fmu) -> f64 {
    let mut t = f64::NAN;
    // SAFETY: valid out pointer.
    let st = status(unsafe { (f.api.get_real_status)(f.c, fmi2LastSuccessfulTime, &mut t) });
    f.ok(st, "fmi2GetRealStatus");
    t
}

#[test]
fn ten_million_steps_of_one_millisecond_end_exactly_on_time() {
    let n = env_count("RTOC_SOAK_STEPS", 10_000_000);
    let (start, h) = (0.25, 1e-3);
    let f = Fmu::new(Kind::Plant);
    f.ok(f.setup(start, None), "setup");
    f.ok(f.enter_init(), "enter");
    f.ok(f.exit_init(), "exit");
    let force = 0.5;
    f.ok(f.set("force", &Val::Real(force)), "force");
    let t0 = std::time::Instant::now();
    for k in 0..n {
        // The master's clock: start + k h, never a running sum.
        let t = start + k as f64 * h;
        let st = f.step(t, h);
        if st != Status::OK {
            panic!("step {k} at t = {t}: {st:?}: {:#?}", f.messages());
        }
    }
    let elapsed = t0.elapsed().as_secs_f64();
    let end = start + n as f64 * h;
    let t_fmu = last_successful_time(&f);
    assert_eq!(
        t_fmu.to_bits(),
        (start + (n - 1) as f64 * h + h).to_bits(),
        "the FMU's time is the last communication point plus the step"
    );
    assert!((t_fmu - end).abs() <= 1e-12 * end, "{t_fmu} vs {end}");
    // The plant's clock through its behaviour: under a constant force on
    // Coulomb friction the body accelerates uniformly from rest, so the
    // position is a/2 (T - start)^2 exactly (the plant integrates piecewise
    // constant accelerations exactly); drift in the plant's time would show.
    let (x, v, nu) = (f.real("position"), f.real("velocity"), f.real("nu"));
    let a = force - nu; // a_max = 1
    let span = t_fmu - start;
    assert!(
        ((v - a * span) / (a * span)).abs() < 1e-9,
        "velocity {v} vs {}",
        a * span
    );
    assert!(
        ((x - 0.5 * a * span * span) / (0.5 * a * span * span)).abs() < 1e-9,
        "position {x} vs {}",
        0.5 * a * span * span
    );
    println!(
        "soak: {n} steps of {h} s from {start} s in {elapsed:.2} s ({:.0} ns/step); FMU time {t_fmu} = start + n h; position {x} m vs {} m",
        elapsed * 1e9 / n as f64,
        0.5 * a * span * span
    );
}

/// A closed loop of one controller and one plant, `steps` of 1 ms; the bits
/// of the plant's position and velocity and the controller's force.
fn closed_loop(seed: i32, target: f64, steps: u32) -> Vec<[u64; 3]> {
    let c = Fmu::in_init(Kind::Controller);
    let p = Fmu::in_init(Kind::Plant);
    c.ok(c.set("target_position", &Val::Real(target)), "target");
    p.ok(p.set("process", &Val::Item("ou".into())), "process");
    p.ok(p.set("tau", &Val::Real(0.2)), "tau");
    p.ok(p.set("seed", &Val::Int(seed)), "seed");
    c.ok(c.exit_init(), "exit");
    p.ok(p.exit_init(), "exit");
    let mut out = Vec::with_capacity(steps as usize);
    for k in 0..steps {
        let t = f64::from(k) * 1e-3;
        let (x, v) = (p.real("position"), p.real("velocity"));
        c.ok(c.set("position", &Val::Real(x)), "x");
        c.ok(c.set("velocity", &Val::Real(v)), "v");
        let force = c.real("force");
        p.ok(p.set("force", &Val::Real(force)), "force");
        c.ok(c.step(t, 1e-3), "controller step");
        p.ok(p.step(t, 1e-3), "plant step");
        out.push([x.to_bits(), v.to_bits(), force.to_bits()]);
    }
    out
}

#[test]
fn closed_loops_on_eight_threads_are_bit_identical_to_a_sequential_run() {
    let runs: Vec<(i32, f64)> = (0..8).map(|i| (i + 1, 0.5 + 0.25 * f64::from(i))).collect();
    let steps = 3000;
    let sequential: Vec<_> = runs
        .iter()
        .map(|&(s, t)| closed_loop(s, t, steps))
        .collect();
    let threaded: Vec<_> = thread::scope(|scope| {
        let handles: Vec<_> = runs
            .iter()
            .map(|&(s, t)| scope.spawn(move || closed_loop(s, t, steps)))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("no panic"))
            .collect()
    });
    for (i, (a, b)) in sequential.iter().zip(&threaded).enumerate() {
        assert!(a == b, "run {i}: the threaded trajectory differs");
    }
    // The runs differ from each other (seeds and targets matter).
    assert_ne!(sequential[0], sequential[1]);
    println!(
        "threads: 8 controller+plant closed loops x {steps} steps, threaded = sequential bit for bit"
    );
}

/// `n` steps of `f` under a varying input; every variable's bits after each.
fn trajectory(f: &Fmu, t0: f64, n: u32) -> Vec<Vec<u64>> {
    (0..n)
        .map(|k| {
            let t = t0 + f64::from(k) * 1e-3;
            let input = 0.9 * (t * 7.0).sin();
            match f.kind {
                Kind::Plant => f.ok(f.set("force", &Val::Real(input)), "force"),
                Kind::Controller => f.ok(f.set("position", &Val::Real(input)), "position"),
            }
            f.ok(f.step(t, 1e-3), "step");
            f.snapshot()
        })
        .collect()
}

fn configured(kind: Kind) -> Fmu {
    let f = Fmu::in_init(kind);
    match kind {
        // The ou process: its generator position and its cache must round trip.
        Kind::Plant => {
            f.ok(f.set("process", &Val::Item("ou".into())), "process");
            f.ok(f.set("tau", &Val::Real(0.05)), "tau");
            f.ok(f.set("seed", &Val::Int(12345)), "seed");
        }
        // An open-loop profile planned from Monte Carlo realisations.
        Kind::Controller => {
            f.ok(
                f.set("structure", &Val::Item("open_loop_expected_control".into())),
                "structure",
            );
            f.ok(f.set("process", &Val::Item("ou".into())), "process");
            f.ok(f.set("mc_samples", &Val::Int(50)), "mc");
        }
    }
    f.ok(f.exit_init(), "exit");
    f
}

#[test]
fn fmu_state_round_trips_are_bit_identical_including_the_random_generator() {
    // RTOC_ROUND_TRIP_STEPS (default 1500) scales it for the valgrind step.
    let n = env_count("RTOC_ROUND_TRIP_STEPS", 1500) as u32;
    for kind in Kind::ALL {
        let f = configured(kind);
        trajectory(&f, 0.0, 700);
        let saved = f.get_state();
        let bytes = f.serialize(saved);
        let ahead = trajectory(&f, 0.7, n);
        // 1. fmi2SetFMUstate on the same instance.
        f.ok(f.set_state(saved), "set state");
        assert_eq!(
            trajectory(&f, 0.7, n),
            ahead,
            "{}: after fmi2SetFMUstate",
            kind.name()
        );
        // 2. The bytes again: serializing a restored state gives the same bytes.
        f.ok(f.set_state(saved), "set state");
        let again = f.get_state();
        assert_eq!(
            f.serialize(again),
            bytes,
            "{}: serialize twice",
            kind.name()
        );
        f.free_state(again);
        // 3. Deserialized into a fresh instance of the same FMU.
        let g = Fmu::new(kind);
        let (st, s) = g.deserialize(&bytes);
        g.ok(st, "deserialize");
        g.ok(g.set_state(s), "set deserialized state");
        assert_eq!(
            trajectory(&g, 0.7, n),
            ahead,
            "{}: in another instance",
            kind.name()
        );
        g.free_state(s);
        f.free_state(saved);
        println!(
            "states {}: {} serialized bytes; {n} steps after restore bit-identical (same instance, fresh instance)",
            kind.name(),
            bytes.len()
        );
    }
}
