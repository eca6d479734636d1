//! The master's own behaviour: parameters by name with the model
//! description's types and enumeration items, clear errors, the FMUs'
//! refusals passed on, and the Gauss-Seidel loop's direct feedthrough.

mod common;

use cosim::{Error, Fmus, Scenario, Value};
use fmi_schema::Enumeration;
use rtoc_fmus::types::Rule;

#[test]
fn missing_fmus_say_how_to_build_them() {
    let e = Fmus::load("/nonexistent").unwrap_err();
    assert!(matches!(e, Error::Missing(_)));
    assert!(
        e.to_string().contains("run `cargo xtask build` first"),
        "{e}"
    );
}

#[test]
fn enumerations_are_read_from_the_model_description() {
    let c = &common::fmus().controller;
    let rule = c.variable("rule").unwrap();
    let cosim::description::Kind::Enumeration(items) = &rule.kind else {
        panic!("rule is {:?}", rule.kind);
    };
    let items: Vec<(&str, i32)> = items.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    let declared: Vec<(&str, i32)> = Rule::ALL.iter().map(|r| (r.name(), r.value())).collect();
    assert_eq!(items, declared);
    assert_eq!(c.variable("force").unwrap().causality, "output");
    assert_eq!(
        common::fmus().plant.variable("force").unwrap().causality,
        "input"
    );
}

#[test]
fn an_enumeration_by_name_and_by_value_is_the_same_setting() {
    let fmus = common::fmus();
    let base = Scenario::new("rule", 1e-3, 3.0)
        .both("nu_min", 0.1)
        .both("nu_max", 0.5)
        .plant("nu_min", 0.3)
        .plant("nu_max", 0.3);
    let item = Rule::MinimaxNoSliding;
    let value = item.value();
    let by_name = cosim::simulate(fmus, &base.clone().controller("rule", item.name())).unwrap();
    let by_value = cosim::simulate(fmus, &base.controller("rule", value)).unwrap();
    assert_eq!(by_name.samples, by_value.samples);
    let nu_hat = {
        let s = Scenario::new("nu_hat", 1e-3, 1.0)
            .both("nu_min", 0.1)
            .both("nu_max", 0.5)
            .controller("rule", "minimax_no_sliding");
        let mut l = cosim::ClosedLoop::new(fmus, &s).unwrap();
        l.controller().real("nu_hat").unwrap()
    };
    assert_eq!(nu_hat, 0.5); // [40]: ν̂ = ν+
}

#[test]
fn bad_settings_are_named() {
    let fmus = common::fmus();
    let run = |s: Scenario| cosim::simulate(fmus, &s).unwrap_err().to_string();
    let s = || Scenario::new("bad", 1e-3, 1.0);
    assert!(run(s().controller("nu_hatt", 0.3)).contains("no variable `nu_hatt`"));
    let e = run(s().controller("rule", "bayesian"));
    assert!(
        e.contains("no item `bayesian`") && e.contains("minimax_no_overshoot"),
        "{e}"
    );
    assert!(run(s().plant("seed", 0.5)).contains("seed is Integer"));
    assert!(run(s().controller("density_samples", 3)).contains("String"));
    // refused by the FMU itself at fmi2ExitInitializationMode
    let e = run(s().controller("nu_min", 0.5).controller("nu_max", 0.2));
    assert!(
        e.contains("fmi2ExitInitializationMode") && e.contains("fmi2Error"),
        "{e}"
    );
    assert!(run(Scenario::new("bad step", 0.0, 1.0)).contains("step"));
}

#[test]
fn strings_booleans_and_integers_reach_the_fmu() {
    let fmus = common::fmus();
    let s = Scenario::new("empirical", 1e-3, 0.01)
        .both("density", "empirical")
        .both("density_samples", "0.21, 0.25, 0.33, 0.38")
        .both("nu_min", 0.2)
        .both("nu_max", 0.4)
        .controller("rule", "bayes")
        .controller("mc_samples", 10_i64);
    let mut l = cosim::ClosedLoop::new(fmus, &s).unwrap();
    let nu_hat = l.controller().real("nu_hat").unwrap();
    assert!(nu_hat > 0.2 && nu_hat < 0.4, "{nu_hat}");
    let e = cosim::simulate(fmus, &s.clone().both("density_samples", "0.3, x")).unwrap_err();
    assert!(e.to_string().contains("fmi2Error"), "{e}");
    let e = cosim::simulate(fmus, &s.controller("structure", Value::Boolean(true))).unwrap_err();
    assert!(e.to_string().contains("Enumeration"), "{e}");
}

#[test]
fn the_controller_answers_the_state_just_set() {
    // direct feedthrough: the force read after setting the inputs already
    // reflects them (the state right of the curve asks for u = -1)
    let fmus = common::fmus();
    let s = Scenario::new("feedthrough", 1e-3, 1.0)
        .start(2.0, 0.0)
        .target(0.0, 0.0);
    let mut l = cosim::ClosedLoop::new(fmus, &s).unwrap();
    let first = l.exchange().unwrap();
    assert_eq!((first.position, first.u, first.region), (2.0, -1.0, -2));
    assert_eq!(first.force, -1.0);
}

/// The controller reads the plant's sensors, the trajectory records the
/// true state: with a 5 cm encoder the controller sees only the grid (and
/// its loop differs from the exact one), while the recorded positions are
/// off the grid; with the sensors exact the loop is the one of `position`.
#[test]
fn the_controller_reads_the_sensors_and_the_trajectory_the_truth() {
    let fmus = common::fmus();
    let base = Scenario::new("sensors", 1e-3, 3.0)
        .both("nu_min", 0.3)
        .both("nu_max", 0.3)
        .target(0.2, 0.0);
    let exact = cosim::simulate(fmus, &base).unwrap();
    let coarse = cosim::simulate(fmus, &base.clone().plant("encoder_resolution", 0.05)).unwrap();
    assert_ne!(exact.samples, coarse.samples);
    let off_grid = coarse
        .samples
        .iter()
        .filter(|s| ((s.position / 0.05) - (s.position / 0.05).round()).abs() > 1e-6)
        .count();
    assert!(
        off_grid > coarse.samples.len() / 2,
        "{off_grid} off the grid"
    );
    // the readings are what the controller got: the grid point of the truth
    let mut lp = cosim::ClosedLoop::new(fmus, &base.plant("encoder_resolution", 0.05)).unwrap();
    for _ in 0..400 {
        let s = lp.exchange().unwrap();
        lp.advance(&s).unwrap();
    }
    let s = lp.exchange().unwrap();
    let read = lp.controller().real("position").unwrap();
    assert_eq!(read, (s.position / 0.05).round() * 0.05);
    assert!(s.position > 0.0);
}
