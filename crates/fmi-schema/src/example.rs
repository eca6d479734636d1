//! A small table in every form a table takes: one variable of each type and
//! causality, a tunable parameter, an Enumeration, outputs with and without
//! direct feedthrough. The example of this crate's documentation and the
//! test model of the tests of both layers (the runtime's `TestModel` runs
//! behind it).

use crate::{DefaultExperiment, Enumeration, EnumerationType, ModelInfo, Unit, Variable};

crate::enumeration! {
    /// The example's `mode`.
    pub enum Mode = "mode", "How y is formed" {
        Add = "add", "y = gain x + offset",
        Multiply = "multiply", "y = gain x offset",
    }
}

/// The type of `mode`.
pub const MODE: EnumerationType = Mode::TYPE;

/// The rows; a variable's value reference is its position.
pub const VARIABLES: &[Variable] = &[
    Variable::parameter_real("gain", 2.0, "", "Gain, > 0.").min(0.0),
    Variable::parameter_real("offset", 0.5, "m", "Offset, tunable.").tunable(),
    Variable::parameter_enumeration(
        "mode",
        Mode::TYPE.name,
        Mode::Add.item_name(),
        "How y is formed.",
    ),
    Variable::parameter_string("label", "hello", "A label echoed to `echo`."),
    Variable::parameter_boolean("explode", false, "Panic in the next step."),
    Variable::input_real("x", 1.0, "m", "The input."),
    Variable::output_real("y", "m", "gain x + offset: direct feedthrough."),
    Variable::output_real("area", "m", "Integral of y over time.").depends_on(&[]),
    Variable::output_integer("steps", "Steps taken.").depends_on(&[]),
    Variable::output_boolean("positive", "y > 0."),
];

/// The unit of the example, the metre.
pub const UNITS: &[Unit] = &[Unit {
    name: "m",
    kg: 0,
    m: 1,
    s: 0,
    rad: 0,
}];

/// The default experiment of the example.
pub const DEFAULT_EXPERIMENT: DefaultExperiment = DefaultExperiment {
    start_time: 0.0,
    stop_time: 10.0,
    step_size: 0.1,
};

/// The table.
pub static INFO: ModelInfo = ModelInfo::new(
    "TestModel",
    "A model to test the FMI layer",
    VARIABLES,
    &[MODE],
    UNITS,
    DEFAULT_EXPERIMENT,
);
