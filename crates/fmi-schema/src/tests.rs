//! Tests of the writers and the GUID on the example table.

use crate::example::{INFO, VARIABLES};
use crate::{DefaultExperiment, ModelInfo, Standard, description, docs, example, xml};

#[test]
fn the_example_table_is_valid() {
    assert_eq!(INFO.check(), Vec::<String>::new());
}

#[test]
fn the_2_0_description_is_well_formed() {
    let xml = xml::fmi2::model_description(&INFO);
    let read = description::Variables::parse(&xml).expect("a readable model description");
    let names: Vec<&str> = read.iter().map(|v| v.name.as_str()).collect();
    assert_eq!(names, VARIABLES.iter().map(|v| v.name).collect::<Vec<_>>());
    // `y` (index 7) depends on the one input `x` (index 6); `area` on none.
    assert!(
        xml.contains("<Unknown index=\"7\" dependencies=\"6\" dependenciesKind=\"dependent\"/>"),
        "{xml}"
    );
    assert!(xml.contains("<Unknown index=\"8\" dependencies=\"\" dependenciesKind=\"\"/>"));
    assert!(xml.contains(&format!("guid=\"{}\"", INFO.guid())));
    assert!(xml.contains("description=\"Calls that returned fmi2Error,"));
}

#[test]
fn the_3_0_description_has_the_same_variables_by_value_reference() {
    let xml = xml::fmi3::model_description(&INFO);
    assert!(xml.contains(&format!("instantiationToken=\"{}\"", INFO.guid())));
    assert!(xml.contains("<Float64 name=\"time\" valueReference=\"10\""));
    assert!(
        xml.contains(
            "<Output valueReference=\"6\" dependencies=\"5\" dependenciesKind=\"dependent\"/>"
        ),
        "{xml}"
    );
    assert!(xml.contains("<Output valueReference=\"7\" dependencies=\"\" dependenciesKind=\"\"/>"));
    assert!(xml.contains("<String name=\"label\""));
    assert!(xml.contains("<Start value=\"hello\"/>"));
    assert!(xml.contains("description=\"Calls that returned fmi3Error,"));
    assert!(!xml.contains("fmi2"), "no 2.0 name in the 3.0 text");
}

#[test]
fn the_model_structure_follows_the_rows() {
    let outputs: Vec<(u32, Vec<u32>)> = INFO
        .outputs()
        .into_iter()
        .map(|o| (o.vr, o.dependencies))
        .collect();
    assert_eq!(
        outputs,
        vec![(6, vec![5]), (7, vec![]), (8, vec![]), (9, vec![5])]
    );
    assert_eq!(INFO.initial_unknowns(), vec![6, 7, 8, 9]);
    assert_eq!(INFO.time_vr(), 10);
    let gain = &VARIABLES[0];
    assert_eq!(
        (gain.min_text().as_deref(), gain.max_text()),
        (Some("0.0"), None)
    );
    assert_eq!(VARIABLES[2].start_text(&INFO).as_deref(), Some("1"));
}

/// A table that differs from the example in `description` only.
static RENAMED: ModelInfo = ModelInfo::new(
    "TestModel",
    "Another description",
    VARIABLES,
    &[example::MODE],
    example::UNITS,
    example::DEFAULT_EXPERIMENT,
);

/// A table with one variable fewer.
static SHORTER: ModelInfo = ModelInfo::new(
    "TestModel",
    "A model to test the FMI layer",
    VARIABLES.split_at(9).0,
    &[example::MODE],
    example::UNITS,
    DefaultExperiment {
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 0.1,
    },
);

#[test]
fn the_guid_is_a_stable_uuid_of_the_interface() {
    let g = INFO.guid();
    assert_eq!(g.len(), 38);
    assert!(g.starts_with('{') && g.ends_with('}'));
    assert_eq!(&g[15..16], "8", "version 8");
    assert!(
        matches!(&g[20..21], "8" | "9" | "a" | "b"),
        "variant RFC 9562"
    );
    assert_ne!(SHORTER.guid(), g);
    assert_ne!(RENAMED.guid(), g);
    assert_ne!(INFO.guid_hash(), SHORTER.guid_hash());
}

#[test]
fn the_html_reference_names_the_standard_and_its_token() {
    let two = docs::html(&INFO, Standard::Fmi2);
    let three = docs::html(&INFO, Standard::Fmi3);
    let guid = INFO.guid();
    assert!(two.contains(&format!(
        "<p>FMI 2.0 Co-Simulation, GUID <code>{guid}</code>"
    )));
    assert!(three.contains(&format!(
        "<p>FMI 3.0 Co-Simulation, instantiationToken <code>{guid}</code>"
    )));
    assert!(!three.contains("FMI 2.0"));
}
