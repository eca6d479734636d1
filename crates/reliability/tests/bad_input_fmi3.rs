//! The bad-input battery against the FMI 3.0 builds: the cases of
//! `reliability::cases` (the tables plus `bad_input.json`, the same lists as
//! for the 2.0 builds) through the FMI 3.0 C API. The reference good run of
//! each context is the FMI 2.0 build's: after `fmi3Reset` the 3.0 instance
//! must run it bit for bit.

use std::collections::BTreeMap;

use reliability::cases::{self, Case};
use reliability::fmi3::Fmu3;
use reliability::{Fmu, Kind};

fn battery(kind: Kind) {
    // RTOC_BAD_INPUT_STRIDE = k runs every k-th case (the valgrind step).
    let stride = reliability::env_count("RTOC_BAD_INPUT_STRIDE", 1).max(1) as usize;
    let cases: Vec<Case> = cases::all_cases(kind).into_iter().step_by(stride).collect();
    let mut references: BTreeMap<String, Vec<Vec<u64>>> = BTreeMap::new();
    let mut failures = Vec::new();
    for case in &cases {
        let key = format!("{:?}", case.context);
        let reference = references.entry(key).or_insert_with(|| {
            let two = Fmu::new(kind);
            cases::good_run(&two, &case.context)
                .unwrap_or_else(|e| panic!("the 2.0 good run of {} fails: {e}", case.label()))
        });
        if let Err(e) = cases::run::<Fmu3>(case, reference) {
            failures.push(e);
        }
    }
    println!(
        "bad-input battery {} (FMI 3.0): {} cases, {} failed",
        kind.name(),
        cases.len(),
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n\n")
    );
}

#[test]
fn bad_input_to_the_fmi3_controller_is_an_error_that_names_it_and_reset_recovers() {
    battery(Kind::Controller);
}

#[test]
fn bad_input_to_the_fmi3_plant_is_an_error_that_names_it_and_reset_recovers() {
    battery(Kind::Plant);
}

#[test]
fn a_fresh_fmi3_instance_runs_the_fmi2_good_run_bit_for_bit() {
    for kind in Kind::ALL {
        let three = cases::good_run(&Fmu3::new(kind), &[]).expect("the 3.0 good run");
        let two = cases::good_run(&Fmu::new(kind), &[]).expect("the 2.0 good run");
        assert_eq!(three, two, "{}", kind.name());
    }
}
