//! The bad-input battery through the C API of the shipped libraries (see
//! `reliability::cases`): every parameter and input of both FMUs.

use std::collections::{BTreeMap, BTreeSet};

use reliability::cases::{self, Case};
use reliability::{Fmu, Kind};

#[test]
fn every_parameter_and_input_has_an_entry_in_bad_input_json() {
    for kind in Kind::ALL {
        let entries = cases::json_entries(kind);
        let settable: BTreeSet<&str> = kind
            .info()
            .variables
            .iter()
            .filter(|v| cases::settable(v))
            .map(|v| v.name)
            .collect();
        let listed: BTreeSet<&str> = entries.keys().map(String::as_str).collect();
        let missing: Vec<_> = settable.difference(&listed).collect();
        let unknown: Vec<_> = listed.difference(&settable).collect();
        assert!(
            missing.is_empty(),
            "{}: add these to crates/reliability/bad_input.json (cases, or why none are needed): {missing:?}",
            kind.name()
        );
        assert!(
            unknown.is_empty(),
            "{}: bad_input.json lists variables that are not parameters or inputs: {unknown:?}",
            kind.name()
        );
    }
}

#[test]
fn the_table_generates_cases_for_every_settable_number_and_enumeration() {
    for kind in Kind::ALL {
        let cases = cases::table_cases(kind);
        for v in kind.info().variables.iter().filter(|v| cases::settable(v)) {
            let n = cases.iter().filter(|c| c.variable == v.name).count();
            let expected = match v.ty {
                fmi_schema::VarType::Real { .. } => {
                    3 + 2 * usize::from(v.min.is_some()) + 2 * usize::from(v.max.is_some())
                }
                fmi_schema::VarType::Integer { .. } => {
                    2 * usize::from(v.min.is_some()) + 2 * usize::from(v.max.is_some())
                }
                fmi_schema::VarType::Enumeration { .. } => 5,
                _ => 0,
            };
            assert_eq!(n, expected, "{}: `{}`", kind.name(), v.name);
        }
    }
}

fn battery(kind: Kind) {
    // RTOC_BAD_INPUT_STRIDE = k runs every k-th case (the valgrind step).
    let stride = reliability::env_count("RTOC_BAD_INPUT_STRIDE", 1).max(1) as usize;
    let cases: Vec<Case> = cases::all_cases(kind).into_iter().step_by(stride).collect();
    let mut references: BTreeMap<String, Vec<Vec<u64>>> = BTreeMap::new();
    let mut failures = Vec::new();
    let mut calls = 0;
    for case in &cases {
        let key = format!("{:?}", case.context);
        let reference = references.entry(key).or_insert_with(|| {
            let f = Fmu::new(kind);
            cases::good_run(&f, &case.context)
                .unwrap_or_else(|e| panic!("the good run of {} fails: {e}", case.label()))
        });
        match cases::run::<Fmu>(case, reference) {
            Ok(o) => calls += o.calls,
            Err(e) => failures.push(e),
        }
    }
    let by_source = |s: &str| cases.iter().filter(|c: &&Case| c.source == s).count();
    println!(
        "bad-input battery {}: {} cases ({} from the table, {} from bad_input.json), {} failed, about {calls} FMI calls",
        kind.name(),
        cases.len(),
        by_source("table"),
        by_source("bad_input.json"),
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
fn bad_input_to_the_controller_is_an_error_that_names_it_and_reset_recovers() {
    battery(Kind::Controller);
}

#[test]
fn bad_input_to_the_plant_is_an_error_that_names_it_and_reset_recovers() {
    battery(Kind::Plant);
}
