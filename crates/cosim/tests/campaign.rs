//! The campaign's native loop (`cosim::campaign`): the three ways of
//! keeping instances give the same rows; a run the FMUs refuse is a row
//! that names the FMU and what it said, and the runs after it are those of
//! a batch without it; the measurements against the master's trajectory.

mod common;

use cosim::campaign::{Reuse, Row, Run, Settings, run_batch};
use cosim::{Scenario, Value, simulate};

const SETTINGS: Settings = Settings {
    step: 2e-3,
    stop_time: 4.0,
    hold: 0.2,
};

fn run(rule: &str, target: f64, mass: f64, seed: i64) -> Run {
    let shared = [
        ("nu_min", Value::Real(0.2)),
        ("nu_max", Value::Real(0.4)),
        ("mass", Value::Real(mass)),
    ];
    let mut controller: Vec<(String, Value)> = shared
        .iter()
        .map(|(n, v)| ((*n).into(), v.clone()))
        .collect();
    controller.extend([
        (
            "structure".into(),
            Value::from("closed_loop_boundary_layer"),
        ),
        ("rule".into(), Value::from(rule)),
        ("target_position".into(), Value::Real(target)),
        ("sample_period".into(), Value::Real(2e-3)),
    ]);
    let mut plant: Vec<(String, Value)> = shared
        .iter()
        .map(|(n, v)| ((*n).into(), v.clone()))
        .collect();
    plant.push(("seed".into(), Value::Integer(seed)));
    Run { controller, plant }
}

/// A grid point's samples run one after the other, as a task has them:
/// the controller's parameters repeat, the plant's seed does not.
fn runs() -> Vec<Run> {
    let mut out = Vec::new();
    for rule in ["minimax_no_overshoot", "bayes"] {
        for seed in 1..=3 {
            out.push(run(rule, 0.6, 1.0, seed));
        }
    }
    out
}

/// Rows without their wall times, bitwise comparable.
fn key(rows: &[Row]) -> Vec<String> {
    rows.iter()
        .map(|r| {
            format!(
                "{:x} {:x} {:x} {:x} {} {} {:x} {:?}",
                r.nu.to_bits(),
                r.nu_hat.to_bits(),
                r.t.to_bits(),
                r.overshoot.to_bits(),
                r.sign_changes,
                r.settled,
                r.end_time.to_bits(),
                r.error
            )
        })
        .collect()
}

#[test]
fn every_way_of_keeping_instances_gives_the_same_rows() {
    let fmus = common::fmus();
    let runs = runs();
    let fresh = run_batch(fmus, &SETTINGS, &runs, Reuse::Fresh);
    assert!(fresh.iter().all(|r| r.error.is_empty() && r.settled));
    for reuse in [Reuse::Reset, Reuse::SavedState] {
        let rows = run_batch(fmus, &SETTINGS, &runs, reuse);
        assert_eq!(key(&rows), key(&fresh), "{reuse:?}");
    }
    // common random numbers: the same seed, the same level, whatever the rule
    assert_eq!(fresh[0].nu.to_bits(), fresh[3].nu.to_bits());
    assert_ne!(fresh[0].nu.to_bits(), fresh[1].nu.to_bits());
}

#[test]
fn a_refused_run_is_a_row_naming_the_fmu_and_the_batch_goes_on() {
    let fmus = common::fmus();
    let good = runs();
    // the plant refuses a body without mass at its initialisation; the
    // controller, told of a 0.5 s dead time, refuses its first step of
    // 0.2 ms (it remembers the commands of at most 1000 steps)
    let settings = Settings {
        step: 2e-4,
        stop_time: 2.0,
        ..SETTINGS
    };
    let mut refused_plant = run("bayes", 0.6, 1.0, 1);
    refused_plant.plant.push(("mass".into(), Value::Real(-1.0)));
    let mut refused_step = run("bayes", 0.6, 1.0, 2);
    refused_step
        .controller
        .push(("dead_time".into(), Value::Real(0.5)));
    for reuse in [Reuse::Fresh, Reuse::SavedState] {
        let mut batch = good[..3].to_vec();
        batch.insert(1, refused_plant.clone());
        batch.insert(3, refused_step.clone());
        let rows = run_batch(fmus, &settings, &batch, reuse);
        let plant = &rows[1];
        assert!(
            plant
                .error
                .starts_with("RandomFrictionPlant: invalid value -1 for `mass`"),
            "{reuse:?}: {}",
            plant.error
        );
        let step = &rows[3];
        assert!(
            step.error.starts_with(
                "TimeOptimalController at t = 0.000000 s: invalid value 0.5 for `dead_time`"
            ),
            "{reuse:?}: {}",
            step.error
        );
        for r in [plant, step] {
            assert!(r.t.is_nan() && r.nu.is_nan() && r.overshoot.is_nan() && r.end_time.is_nan());
            assert!(!r.settled && r.sign_changes == -1);
        }
        let others: Vec<Row> = [0, 2, 4].iter().map(|&i| rows[i].clone()).collect();
        assert_eq!(
            key(&others),
            key(&run_batch(fmus, &settings, &good[..3], reuse))
        );
        assert!(others.iter().all(|r| r.error.is_empty() && r.settled));
    }
}

#[test]
fn the_measurements_are_those_of_the_masters_trajectory() {
    let fmus = common::fmus();
    let r = run("bayes", 0.6, 1.1, 5);
    let row = &run_batch(fmus, &SETTINGS, std::slice::from_ref(&r), Reuse::SavedState)[0];
    let mut scenario =
        Scenario::new("campaign run", SETTINGS.step, SETTINGS.stop_time).target(0.6, 0.0);
    for (name, value) in &r.controller {
        if name != "target_position" {
            scenario = scenario.controller(name, value.clone());
        }
    }
    for (name, value) in &r.plant {
        scenario = scenario.plant(name, value.clone());
    }
    let traj = simulate(fmus, &scenario).unwrap();
    let inside = |s: &cosim::Sample| (s.position - 0.6).abs() <= 1e-3 && s.velocity.abs() <= 1e-3;
    // T: the point from which the state stays inside (the row's run ended
    // `hold` after it; the trajectory runs on to the stop time)
    let last_out = traj.samples.iter().rposition(|s| !inside(s)).unwrap();
    let settle = traj.samples[last_out + 1].t;
    assert_eq!(row.t.to_bits(), settle.to_bits());
    assert!((row.end_time - (settle + SETTINGS.hold)).abs() < 1e-9);
    let peak = traj
        .samples
        .iter()
        .map(|s| s.position)
        .fold(f64::MIN, f64::max);
    assert_eq!(row.overshoot, (peak - 0.6 - 1e-3).max(0.0));
    assert_eq!(row.nu, traj.samples[0].nu);
}
