//! What both model description writers derive from the table, written once:
//! the model structure (each output's direct dependencies, the initial
//! unknowns), the FMI 3.0 independent variable and the attribute texts of
//! bounds and start values. The writers only put these into their elements.

use super::table::{Causality, Dependencies, Initial, ModelInfo, VarType, Variable};

/// An output and the inputs it depends on directly (`ModelStructure`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Output {
    /// The output's value reference.
    pub vr: u32,
    /// The value references of the inputs it depends on directly, in table order.
    pub dependencies: Vec<u32>,
}

impl ModelInfo {
    /// The value references of the inputs, in table order.
    pub fn inputs(&self) -> Vec<u32> {
        self.vrs_where(|v| v.causality == Causality::Input)
    }

    /// Every output with its direct dependencies on the inputs
    /// (`ModelStructure/Outputs`, FMI 2.0 section 2.2.8; `Output`, FMI 3.0
    /// section 2.4.8): all inputs unless the row names some.
    pub fn outputs(&self) -> Vec<Output> {
        let inputs = self.inputs();
        self.variables
            .iter()
            .zip(0u32..)
            .filter(|(v, _)| v.causality == Causality::Output)
            .map(|(v, vr)| Output {
                vr,
                dependencies: match v.dependencies {
                    Dependencies::AllInputs => inputs.clone(),
                    Dependencies::Inputs(names) => names
                        .iter()
                        .map(|n| self.vr(n).expect("a checked table names its inputs"))
                        .collect(),
                },
            })
            .collect()
    }

    /// The initial unknowns: outputs and calculated parameters whose
    /// `initial` is calculated or approx. Their dependencies are left out of
    /// both descriptions: they may depend on every known.
    pub fn initial_unknowns(&self) -> Vec<u32> {
        self.vrs_where(|v| {
            matches!(
                v.causality,
                Causality::Output | Causality::CalculatedParameter
            ) && matches!(v.initial, Some(Initial::Calculated | Initial::Approx))
        })
    }

    /// The value reference of FMI 3.0's independent variable `time`: one
    /// past the table's (the tables number their variables from 0).
    pub fn time_vr(&self) -> u32 {
        u32::try_from(self.variables.len()).expect("fewer than 2^32 variables")
    }

    fn vrs_where(&self, keep: impl Fn(&Variable) -> bool) -> Vec<u32> {
        self.variables
            .iter()
            .zip(0u32..)
            .filter(|(v, _)| keep(v))
            .map(|(_, vr)| vr)
            .collect()
    }
}

/// A number as the XML wants it: the shortest text that reads back to the same `f64`.
pub fn real(x: f64) -> String {
    format!("{x:?}")
}

impl Variable {
    /// The `min` attribute's text, if a minimum is declared.
    pub fn min_text(&self) -> Option<String> {
        self.min.map(|x| self.bound_text(x))
    }

    /// The `max` attribute's text, if a maximum is declared.
    pub fn max_text(&self) -> Option<String> {
        self.max.map(|x| self.bound_text(x))
    }

    /// A bound in the variable's type: an Integer's bounds are integers.
    fn bound_text(&self, x: f64) -> String {
        match self.ty {
            VarType::Integer { .. } => (x as i64).to_string(),
            _ => real(x),
        }
    }

    /// The `start` attribute's text, if a start value is given: an
    /// Enumeration's is its item's number.
    pub fn start_text(&self, info: &ModelInfo) -> Option<String> {
        match self.ty {
            VarType::Real { start } => start.map(real),
            VarType::Integer { start } => start.map(|s| s.to_string()),
            VarType::Boolean { start } => start.map(|s| s.to_string()),
            VarType::String { start } => start.map(str::to_string),
            VarType::Enumeration { type_name, start } => info
                .enumeration(type_name)
                .zip(start)
                .and_then(|(t, s)| t.value_of(s))
                .map(|x| x.to_string()),
        }
    }
}
