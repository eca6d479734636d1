//! The variable table: the single source of truth of an FMU's interface.
//!
//! An FMU module declares one `static` [`ModelInfo`] holding its variables,
//! enumeration types, units and default experiment. The runtime dispatches
//! value references with it, the model descriptions of both standards and
//! the parameter reference are generated from it ([`crate::xml`],
//! [`crate::docs`]), and [`ModelInfo::check`] verifies it against the rules
//! of the FMI 2.0 standard (section 2.2.7). What the writers derive from the
//! rows (the model structure, the attribute texts) is in [`crate::structure`].
//!
//! The value reference of a variable is its position in the table: append new
//! variables at the end to keep the references of the others.

use std::sync::OnceLock;

/// `causality` (FMI 2.0 section 2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// Set by the user before initialisation (or, when tunable, between steps).
    Parameter,
    /// Computed from parameters at initialisation.
    CalculatedParameter,
    /// Set by the master at any communication point.
    Input,
    /// Computed by the FMU, read by the master.
    Output,
    /// Internal, visible for inspection only.
    Local,
}

impl Causality {
    /// The XML spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

/// `variability` (FMI 2.0 section 2.2.7). `constant` is not used by these tables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    /// Fixed after initialisation.
    Fixed,
    /// May change between communication points (parameters only).
    Tunable,
    /// Changes only at communication points / events.
    Discrete,
    /// May change at any time (Real only).
    Continuous,
}

impl Variability {
    /// The XML spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

/// `initial` (FMI 2.0 section 2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    /// The start value is the value.
    Exact,
    /// The start value is a guess that initialisation may change.
    Approx,
    /// Computed during initialisation; no start value.
    Calculated,
}

impl Initial {
    /// The XML spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// The base type of a variable and its start value (`None` for `initial="calculated"`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VarType {
    /// `fmi2Real`.
    Real {
        /// Start value.
        start: Option<f64>,
    },
    /// `fmi2Integer`.
    Integer {
        /// Start value.
        start: Option<i32>,
    },
    /// `fmi2Boolean`.
    Boolean {
        /// Start value.
        start: Option<bool>,
    },
    /// `fmi2String`.
    String {
        /// Start value.
        start: Option<&'static str>,
    },
    /// An FMI `Enumeration`, accessed with `fmi2Get/SetInteger` (values 1, 2, ... in item order).
    Enumeration {
        /// The name of the [`EnumerationType`] in [`ModelInfo::enumerations`].
        type_name: &'static str,
        /// The start item's name.
        start: Option<&'static str>,
    },
}

impl VarType {
    /// The FMI type name (`"Real"`, ...), for messages and the XML.
    pub fn name(&self) -> &'static str {
        match self {
            VarType::Real { .. } => "Real",
            VarType::Integer { .. } => "Integer",
            VarType::Boolean { .. } => "Boolean",
            VarType::String { .. } => "String",
            VarType::Enumeration { .. } => "Enumeration",
        }
    }

    /// Whether a start value is given.
    pub fn has_start(&self) -> bool {
        match self {
            VarType::Real { start } => start.is_some(),
            VarType::Integer { start } => start.is_some(),
            VarType::Boolean { start } => start.is_some(),
            VarType::String { start } => start.is_some(),
            VarType::Enumeration { start, .. } => start.is_some(),
        }
    }
}

/// Which inputs an output depends on directly (`ModelStructure/Outputs`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Dependencies {
    /// Direct feedthrough from every input.
    AllInputs,
    /// Direct feedthrough from the named inputs only (empty: none, `dependencies=""`).
    Inputs(&'static [&'static str]),
}

/// One row of the variable table.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variable {
    /// The public name (flat naming convention).
    pub name: &'static str,
    /// What it means, with its unit and allowed range, for a control engineer.
    pub description: &'static str,
    /// `causality`.
    pub causality: Causality,
    /// `variability`.
    pub variability: Variability,
    /// `initial`, `None` where the standard forbids the attribute (inputs).
    pub initial: Option<Initial>,
    /// Base type and start value.
    pub ty: VarType,
    /// Unit (a name from [`ModelInfo::units`]), Real only; `None` for dimensionless.
    pub unit: Option<&'static str>,
    /// Smallest allowed value (Real and Integer), enforced on set.
    pub min: Option<f64>,
    /// Largest allowed value (Real and Integer), enforced on set.
    pub max: Option<f64>,
    /// Direct dependencies of an output on the inputs.
    pub dependencies: Dependencies,
}

const fn unit_of(unit: &'static str) -> Option<&'static str> {
    if unit.is_empty() { None } else { Some(unit) }
}

impl Variable {
    const fn new(name: &'static str, description: &'static str, ty: VarType) -> Self {
        Self {
            name,
            description,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            initial: Some(Initial::Exact),
            ty,
            unit: None,
            min: None,
            max: None,
            dependencies: Dependencies::AllInputs,
        }
    }

    /// A fixed Real parameter (`unit` `""` for dimensionless).
    pub const fn parameter_real(
        name: &'static str,
        start: f64,
        unit: &'static str,
        description: &'static str,
    ) -> Self {
        let mut v = Self::new(name, description, VarType::Real { start: Some(start) });
        v.unit = unit_of(unit);
        v
    }

    /// A fixed Integer parameter.
    pub const fn parameter_integer(
        name: &'static str,
        start: i32,
        description: &'static str,
    ) -> Self {
        Self::new(name, description, VarType::Integer { start: Some(start) })
    }

    /// A fixed Boolean parameter.
    pub const fn parameter_boolean(
        name: &'static str,
        start: bool,
        description: &'static str,
    ) -> Self {
        Self::new(name, description, VarType::Boolean { start: Some(start) })
    }

    /// A fixed String parameter.
    pub const fn parameter_string(
        name: &'static str,
        start: &'static str,
        description: &'static str,
    ) -> Self {
        Self::new(name, description, VarType::String { start: Some(start) })
    }

    /// A fixed Enumeration parameter of type `type_name`, starting at item `start`.
    pub const fn parameter_enumeration(
        name: &'static str,
        type_name: &'static str,
        start: &'static str,
        description: &'static str,
    ) -> Self {
        Self::new(
            name,
            description,
            VarType::Enumeration {
                type_name,
                start: Some(start),
            },
        )
    }

    /// A continuous Real input.
    pub const fn input_real(
        name: &'static str,
        start: f64,
        unit: &'static str,
        description: &'static str,
    ) -> Self {
        let mut v = Self::new(name, description, VarType::Real { start: Some(start) });
        v.causality = Causality::Input;
        v.variability = Variability::Continuous;
        v.initial = None;
        v.unit = unit_of(unit);
        v
    }

    /// A continuous Real output, computed by the model (`initial="calculated"`).
    pub const fn output_real(
        name: &'static str,
        unit: &'static str,
        description: &'static str,
    ) -> Self {
        let mut v = Self::new(name, description, VarType::Real { start: None });
        v.causality = Causality::Output;
        v.variability = Variability::Continuous;
        v.initial = Some(Initial::Calculated);
        v.unit = unit_of(unit);
        v
    }

    /// A discrete Integer output (`initial="calculated"`).
    pub const fn output_integer(name: &'static str, description: &'static str) -> Self {
        let mut v = Self::new(name, description, VarType::Integer { start: None });
        v.causality = Causality::Output;
        v.variability = Variability::Discrete;
        v.initial = Some(Initial::Calculated);
        v
    }

    /// A discrete Boolean output (`initial="calculated"`).
    pub const fn output_boolean(name: &'static str, description: &'static str) -> Self {
        let mut v = Self::new(name, description, VarType::Boolean { start: None });
        v.causality = Causality::Output;
        v.variability = Variability::Discrete;
        v.initial = Some(Initial::Calculated);
        v
    }

    /// Sets the smallest allowed value.
    pub const fn min(mut self, min: f64) -> Self {
        self.min = Some(min);
        self
    }

    /// Sets the largest allowed value.
    pub const fn max(mut self, max: f64) -> Self {
        self.max = Some(max);
        self
    }

    /// Makes a parameter tunable (settable between communication steps).
    pub const fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }

    /// Declares the inputs an output depends on directly (`&[]`: none).
    pub const fn depends_on(mut self, inputs: &'static [&'static str]) -> Self {
        self.dependencies = Dependencies::Inputs(inputs);
        self
    }

    /// Whether the model computes this variable (it is refreshed before being read).
    pub fn is_calculated(&self) -> bool {
        matches!(
            self.causality,
            Causality::Output | Causality::CalculatedParameter | Causality::Local
        )
    }
}

/// One item of an [`EnumerationType`]; its value is its position + 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnumItem {
    /// The item name (part of the public contract).
    pub name: &'static str,
    /// What it selects.
    pub description: &'static str,
}

/// An FMI `Enumeration` simple type (`TypeDefinitions`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnumerationType {
    /// The type name.
    pub name: &'static str,
    /// What it selects.
    pub description: &'static str,
    /// The items, in value order 1, 2, ...
    pub items: &'static [EnumItem],
}

impl EnumerationType {
    /// The value of item `name`.
    pub fn value_of(&self, name: &str) -> Option<i32> {
        self.items
            .iter()
            .position(|i| i.name == name)
            .map(|p| p as i32 + 1)
    }

    /// The item of value `value`.
    pub fn item(&self, value: i32) -> Option<&'static EnumItem> {
        // `checked_sub`: `i32::MIN - 1` overflowed (a panic, so fmi2Fatal, in
        // builds with overflow checks; a wrap to `i32::MAX` in release).
        value
            .checked_sub(1)
            .and_then(|i| usize::try_from(i).ok())
            .and_then(|i| self.items.get(i))
    }

    /// `"1 = a, 2 = b"`, for messages.
    pub fn allowed(&self) -> String {
        let items: Vec<String> = self
            .items
            .iter()
            .enumerate()
            .map(|(i, it)| format!("{} = {}", i + 1, it.name))
            .collect();
        items.join(", ")
    }
}

/// A unit and its exponents of the SI base units kg, m, s and of the
/// radian (`UnitDefinitions`; FMI 2.0 section 2.2.2 counts `rad` among the
/// base units, so that an angle and a length are told apart).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Unit {
    /// The unit name, as used in `unit="..."`.
    pub name: &'static str,
    /// Exponent of kg.
    pub kg: i32,
    /// Exponent of m.
    pub m: i32,
    /// Exponent of s.
    pub s: i32,
    /// Exponent of rad.
    pub rad: i32,
}

impl Unit {
    /// The exponents that are not zero, `(base unit, exponent)`, in the
    /// order kg, m, s, rad (the attributes of `BaseUnit`).
    pub fn base_exponents(&self) -> impl Iterator<Item = (&'static str, i32)> {
        [
            ("kg", self.kg),
            ("m", self.m),
            ("s", self.s),
            ("rad", self.rad),
        ]
        .into_iter()
        .filter(|&(_, exp)| exp != 0)
    }
}

/// `DefaultExperiment`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    /// `startTime` (s).
    pub start_time: f64,
    /// `stopTime` (s).
    pub stop_time: f64,
    /// `stepSize` (s), the suggested communication step.
    pub step_size: f64,
}

/// Everything the model descriptions say about an FMU.
#[derive(Debug)]
pub struct ModelInfo {
    /// `modelName` and `modelIdentifier` (the shared library's file name).
    pub model_identifier: &'static str,
    /// `description`.
    pub description: &'static str,
    /// The variables; the value reference of each is its position.
    pub variables: &'static [Variable],
    /// The enumeration types the variables use.
    pub enumerations: &'static [EnumerationType],
    /// The units the variables use.
    pub units: &'static [Unit],
    /// `DefaultExperiment`.
    pub default_experiment: DefaultExperiment,
    /// [`ModelInfo::guid`], derived on first use ([`crate::guid`]).
    pub(crate) guid: OnceLock<String>,
    /// [`ModelInfo::guid_hash`], derived on first use.
    pub(crate) guid_hash: OnceLock<u64>,
}

impl ModelInfo {
    /// A model description (the GUID is derived from it on first use).
    pub const fn new(
        model_identifier: &'static str,
        description: &'static str,
        variables: &'static [Variable],
        enumerations: &'static [EnumerationType],
        units: &'static [Unit],
        default_experiment: DefaultExperiment,
    ) -> Self {
        Self {
            model_identifier,
            description,
            variables,
            enumerations,
            units,
            default_experiment,
            guid: OnceLock::new(),
            guid_hash: OnceLock::new(),
        }
    }

    /// The variable of value reference `vr`.
    pub fn variable(&self, vr: u32) -> Option<&'static Variable> {
        self.variables.get(vr as usize)
    }

    /// The value reference of the variable called `name`.
    pub fn vr(&self, name: &str) -> Option<u32> {
        self.variables
            .iter()
            .position(|v| v.name == name)
            .map(|i| i as u32)
    }

    /// The enumeration type called `name`.
    pub fn enumeration(&self, name: &str) -> Option<&'static EnumerationType> {
        self.enumerations.iter().find(|e| e.name == name)
    }

    /// Checks the table against the FMI 2.0 rules (section 2.2.7, the table of
    /// legal causality/variability/initial combinations) and its own
    /// conventions. Returns every problem found.
    pub fn check(&self) -> Vec<String> {
        let mut problems = Vec::new();
        let mut p = |s: String| problems.push(s);
        if !is_c_identifier(self.model_identifier) {
            p(format!(
                "modelIdentifier `{}` is not a C identifier",
                self.model_identifier
            ));
        }
        for (i, v) in self.variables.iter().enumerate() {
            let n = v.name;
            if !is_c_identifier(n) {
                p(format!("`{n}`: not a flat identifier"));
            }
            if self.variables[..i].iter().any(|w| w.name == n) {
                p(format!("`{n}`: duplicate name"));
            }
            if v.description.trim().is_empty() {
                p(format!("`{n}`: no description"));
            }
            check_combination(v, &mut p);
            check_type(self, v, &mut p);
        }
        for e in self.enumerations {
            if e.items.is_empty() {
                p(format!("enumeration `{}` has no items", e.name));
            }
            for (i, it) in e.items.iter().enumerate() {
                if e.items[..i].iter().any(|o| o.name == it.name) {
                    p(format!(
                        "enumeration `{}`: duplicate item `{}`",
                        e.name, it.name
                    ));
                }
            }
        }
        let d = &self.default_experiment;
        if !(d.start_time.is_finite() && d.stop_time > d.start_time && d.step_size > 0.0) {
            p("DefaultExperiment: need startTime < stopTime and stepSize > 0".to_string());
        }
        problems
    }
}

fn check_combination(v: &Variable, p: &mut impl FnMut(String)) {
    use Causality as C;
    use Initial as I;
    use Variability as V;
    let n = v.name;
    let ok = matches!(
        (v.causality, v.variability, v.initial),
        (C::Parameter, V::Fixed | V::Tunable, Some(I::Exact))
            | (
                C::CalculatedParameter,
                V::Fixed | V::Tunable,
                Some(I::Calculated | I::Approx)
            )
            | (C::Input, V::Discrete | V::Continuous, None)
            | (C::Output | C::Local, V::Discrete | V::Continuous, Some(_))
            | (
                C::Local,
                V::Fixed | V::Tunable,
                Some(I::Calculated | I::Approx)
            )
    );
    if !ok {
        p(format!(
            "`{n}`: causality {} with variability {} and initial {:?} is not allowed by FMI 2.0",
            v.causality.as_str(),
            v.variability.as_str(),
            v.initial.map(Initial::as_str)
        ));
    }
    if v.variability == V::Continuous && !matches!(v.ty, VarType::Real { .. }) {
        p(format!("`{n}`: only Real variables can be continuous"));
    }
    let needs_start = v.causality == C::Input || matches!(v.initial, Some(I::Exact | I::Approx));
    if needs_start != v.ty.has_start() {
        p(format!(
            "`{n}`: start value must be {}",
            if needs_start { "given" } else { "absent" }
        ));
    }
    if v.causality != C::Output && v.dependencies != Dependencies::AllInputs {
        p(format!("`{n}`: only outputs declare dependencies"));
    }
}

fn check_type(info: &ModelInfo, v: &Variable, p: &mut impl FnMut(String)) {
    let n = v.name;
    if let Some(u) = v.unit {
        if !matches!(v.ty, VarType::Real { .. }) {
            p(format!("`{n}`: only Real variables have units"));
        }
        if !info.units.iter().any(|d| d.name == u) {
            p(format!("`{n}`: unit `{u}` not declared"));
        }
    }
    let (lo, hi) = (
        v.min.unwrap_or(f64::NEG_INFINITY),
        v.max.unwrap_or(f64::INFINITY),
    );
    if lo > hi {
        p(format!("`{n}`: min > max"));
    }
    let start = match v.ty {
        VarType::Real { start } => start,
        VarType::Integer { start } => start.map(f64::from),
        _ => {
            if v.min.is_some() || v.max.is_some() {
                p(format!("`{n}`: min/max only for Real and Integer"));
            }
            None
        }
    };
    if let Some(s) = start
        && (!s.is_finite() || s < lo || s > hi)
    {
        p(format!("`{n}`: start {s} outside [{lo}, {hi}]"));
    }
    if let VarType::Enumeration { type_name, start } = v.ty {
        match info.enumeration(type_name) {
            None => p(format!(
                "`{n}`: enumeration type `{type_name}` not declared"
            )),
            Some(e) => {
                if let Some(s) = start
                    && e.value_of(s).is_none()
                {
                    p(format!(
                        "`{n}`: start `{s}` is not an item of `{type_name}`"
                    ));
                }
            }
        }
    }
    if let (Causality::Output, Dependencies::Inputs(deps)) = (v.causality, v.dependencies) {
        for d in deps {
            let is_input = info
                .variables
                .iter()
                .any(|w| w.name == *d && w.causality == Causality::Input);
            if !is_input {
                p(format!("`{n}`: dependency `{d}` is not an input"));
            }
        }
    }
}

fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}
