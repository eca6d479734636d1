//! The current values of all variables of an instance.
//!
//! Models read their parameters and inputs and write their outputs here
//! through typed handles ([`RealVar`], [`EnumVar`], ...) that are constants
//! checked against the table when the model is built: no access by name at
//! run time, so none can name a missing variable. Enumerations read as the
//! model's Rust enum ([`Enumeration`]).

use std::marker::PhantomData;

use serde::{Deserialize, Serialize};

use fmi_schema::{Enumeration, ModelInfo, VarType, Variable};

/// One variable's value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Value {
    /// A Real.
    Real(f64),
    /// An Integer.
    Integer(i32),
    /// A Boolean.
    Boolean(bool),
    /// A String.
    String(String),
    /// An Enumeration, by item value (1, 2, ...).
    Enumeration(i32),
}

impl Value {
    /// The start value of `v` (zero-like for calculated variables).
    pub fn start_of(v: &Variable, info: &ModelInfo) -> Value {
        match v.ty {
            VarType::Real { start } => Value::Real(start.unwrap_or(0.0)),
            VarType::Integer { start } => Value::Integer(start.unwrap_or(0)),
            VarType::Boolean { start } => Value::Boolean(start.unwrap_or(false)),
            VarType::String { start } => Value::String(start.unwrap_or("").to_string()),
            VarType::Enumeration { type_name, start } => {
                let value = info
                    .enumeration(type_name)
                    .zip(start)
                    .and_then(|(e, s)| e.value_of(s));
                Value::Enumeration(value.unwrap_or(1))
            }
        }
    }

    /// Whether this value has the base type of `ty`.
    pub fn matches(&self, ty: &VarType) -> bool {
        matches!(
            (self, ty),
            (Value::Real(_), VarType::Real { .. })
                | (Value::Integer(_), VarType::Integer { .. })
                | (Value::Boolean(_), VarType::Boolean { .. })
                | (Value::String(_), VarType::String { .. })
                | (Value::Enumeration(_), VarType::Enumeration { .. })
        )
    }
}

/// The base type of a [`Slot`] (a [`Value`] variant without its data).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
}

/// One variable's value in [`Values`]: its type and 64 bits of data (the
/// Real's bits, the Integer or Enumeration value, the Boolean, or for a
/// String its index in [`Values::strings`]). Sixteen bytes without a
/// discriminant to decode, so that reading or writing a value by reference
/// is an indexed load or store and a one-byte type test.
#[derive(Clone, Copy, Debug)]
struct Slot {
    bits: u64,
    kind: Kind,
}

impl Slot {
    fn real(x: f64) -> Self {
        Self {
            bits: x.to_bits(),
            kind: Kind::Real,
        }
    }

    fn int(kind: Kind, x: i32) -> Self {
        Self {
            bits: u64::from(x as u32),
            kind,
        }
    }

    fn as_f64(self) -> f64 {
        f64::from_bits(self.bits)
    }

    fn as_i32(self) -> i32 {
        self.bits as u32 as i32
    }
}

/// The values of all variables of one instance, indexed by value reference.
///
/// Stored by type (`Slot`s and the Strings apart) rather than as a
/// [`Value`] per variable: the FMI layer and the models' hot paths read and
/// write them by value reference on every step. FMU states are still
/// serialized as a list of [`Value`]s (`to_slots`).
#[derive(Clone)]
pub struct Values {
    info: &'static ModelInfo,
    slots: Vec<Slot>,
    /// The Strings' values, at the indices their slots hold.
    strings: Vec<String>,
}

impl PartialEq for Values {
    fn eq(&self, other: &Self) -> bool {
        // Value by value, as `Value`'s `==` (so Reals compare as numbers).
        std::ptr::eq(self.info, other.info)
            && self.slots.len() == other.slots.len()
            && (0..self.slots.len()).all(|i| self.value(i) == other.value(i))
    }
}

impl std::fmt::Debug for Values {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Values")
            .field("info", &self.info)
            .field("slots", &self.to_slots())
            .finish()
    }
}

impl Values {
    /// All start values of the table.
    pub fn start(info: &'static ModelInfo) -> Self {
        let starts = info
            .variables
            .iter()
            .map(|v| Value::start_of(v, info))
            .collect();
        Self::from_values(info, starts)
    }

    /// From one value per variable, of the variables' types (checked by the callers).
    fn from_values(info: &'static ModelInfo, values: Vec<Value>) -> Self {
        let mut strings = Vec::new();
        let slots = values
            .into_iter()
            .map(|v| match v {
                Value::Real(x) => Slot::real(x),
                Value::Integer(x) => Slot::int(Kind::Integer, x),
                Value::Enumeration(x) => Slot::int(Kind::Enumeration, x),
                Value::Boolean(b) => Slot {
                    bits: u64::from(b),
                    kind: Kind::Boolean,
                },
                Value::String(s) => {
                    strings.push(s);
                    Slot {
                        bits: (strings.len() - 1) as u64,
                        kind: Kind::String,
                    }
                }
            })
            .collect();
        Self {
            info,
            slots,
            strings,
        }
    }

    /// Rebuilds from raw slots (a deserialized FMU state), checking that they
    /// fit the table.
    pub(crate) fn from_slots(info: &'static ModelInfo, slots: Vec<Value>) -> Result<Self, String> {
        if slots.len() != info.variables.len() {
            return Err(format!(
                "{} values for {} variables",
                slots.len(),
                info.variables.len()
            ));
        }
        for (v, s) in info.variables.iter().zip(&slots) {
            if !s.matches(&v.ty) {
                return Err(format!("value of `{}` has the wrong type", v.name));
            }
        }
        Ok(Self::from_values(info, slots))
    }

    /// Whether the parameters (`causality="parameter"`) of `self` and
    /// `other`, of the same table, are equal bit for bit (Reals by their
    /// bits, so `-0.0` differs from `0.0`): what a model is built from,
    /// with the experiment (the test of [`crate::Model::reuse`]).
    pub fn same_parameters(&self, other: &Values) -> bool {
        std::ptr::eq(self.info, other.info)
            && self.slots.len() == other.slots.len()
            && self
                .info
                .variables
                .iter()
                .enumerate()
                .filter(|(_, v)| v.causality == fmi_schema::Causality::Parameter)
                .all(|(i, _)| {
                    let (a, b) = (self.slots[i], other.slots[i]);
                    a.kind == b.kind
                        && match a.kind {
                            Kind::String => {
                                self.strings[a.bits as usize] == other.strings[b.bits as usize]
                            }
                            _ => a.bits == b.bits,
                        }
                })
    }

    /// One value per variable, by value reference (the serialized form).
    pub(crate) fn to_slots(&self) -> Vec<Value> {
        (0..self.slots.len()).map(|i| self.value(i)).collect()
    }

    /// The table these values belong to.
    pub fn info(&self) -> &'static ModelInfo {
        self.info
    }

    /// The value at index `i` of the slots (a value reference).
    fn value(&self, i: usize) -> Value {
        let s = self.slots[i];
        match s.kind {
            Kind::Real => Value::Real(s.as_f64()),
            Kind::Integer => Value::Integer(s.as_i32()),
            Kind::Enumeration => Value::Enumeration(s.as_i32()),
            Kind::Boolean => Value::Boolean(s.bits != 0),
            Kind::String => Value::String(self.strings[s.bits as usize].clone()),
        }
    }

    /// The value of value reference `vr`.
    pub fn get(&self, vr: u32) -> Option<Value> {
        ((vr as usize) < self.slots.len()).then(|| self.value(vr as usize))
    }

    // The layer's typed accessors by value reference: `None` (or no change)
    // for an unknown reference or another type, which the layer has ruled out
    // by its checks before; they never panic.

    /// Sets the Reals at `vrs` to `xs`, for `fmi2SetReal` (all known Reals,
    /// checked before). The loop stops at a reference that is not, which the
    /// checks rule out: an exit that also keeps the compiler from unrolling
    /// a loop that mostly runs once or twice. Inlined into the instance's
    /// get and set (across the crate boundary): 15 instructions per
    /// co-simulation step with `get_reals`.
    #[inline(always)]
    pub(crate) fn put_reals(&mut self, vrs: &[u32], xs: &[f64]) {
        let slots = &mut self.slots[..];
        for (&vr, &x) in vrs.iter().zip(xs) {
            match slots.get_mut(vr as usize) {
                Some(s) if s.kind == Kind::Real => s.bits = x.to_bits(),
                _ => break,
            }
        }
    }

    /// Copies the Reals at `vrs` to `out`, for `fmi2GetReal` (as
    /// [`put_reals`](Self::put_reals)).
    #[inline(always)]
    pub(crate) fn get_reals(&self, vrs: &[u32], out: &mut [f64]) {
        let slots = &self.slots[..];
        for i in 0..vrs.len().min(out.len()) {
            match slots.get(vrs[i] as usize) {
                Some(s) if s.kind == Kind::Real => out[i] = s.as_f64(),
                _ => break,
            }
        }
    }

    /// The Integer or Enumeration at `vr` (both are Integers to FMI).
    pub(crate) fn integer_of(&self, vr: u32) -> Option<i32> {
        match self.slots.get(vr as usize) {
            Some(s) if matches!(s.kind, Kind::Integer | Kind::Enumeration) => Some(s.as_i32()),
            _ => None,
        }
    }

    /// Sets the Integer or Enumeration at `vr`.
    pub(crate) fn put_integer(&mut self, vr: u32, x: i32) {
        if let Some(s) = self.slots.get_mut(vr as usize)
            && matches!(s.kind, Kind::Integer | Kind::Enumeration)
        {
            *s = Slot::int(s.kind, x);
        }
    }

    /// The Boolean at `vr`.
    pub(crate) fn boolean_of(&self, vr: u32) -> Option<bool> {
        match self.slots.get(vr as usize) {
            Some(s) if s.kind == Kind::Boolean => Some(s.bits != 0),
            _ => None,
        }
    }

    /// Sets the Boolean at `vr`.
    pub(crate) fn put_boolean(&mut self, vr: u32, x: bool) {
        if let Some(s) = self.slots.get_mut(vr as usize)
            && s.kind == Kind::Boolean
        {
            s.bits = u64::from(x);
        }
    }

    /// The String at `vr`.
    pub(crate) fn string_of(&self, vr: u32) -> Option<&str> {
        match self.slots.get(vr as usize) {
            Some(s) if s.kind == Kind::String => Some(&self.strings[s.bits as usize]),
            _ => None,
        }
    }

    /// Sets the String at `vr`.
    pub(crate) fn put_string(&mut self, vr: u32, x: &str) {
        if let Some(s) = self.slots.get(vr as usize)
            && s.kind == Kind::String
        {
            x.clone_into(&mut self.strings[s.bits as usize]);
        }
    }

    /// The slot of handle `vr`, which the handle's constructor checked to
    /// be of `kind` in the table these values are built from.
    fn slot(&self, vr: u32, kind: Kind) -> Slot {
        let s = self.slots[vr as usize];
        debug_assert_eq!(s.kind, kind);
        s
    }

    fn slot_mut(&mut self, vr: u32, kind: Kind) -> &mut Slot {
        let s = &mut self.slots[vr as usize];
        debug_assert_eq!(s.kind, kind);
        s
    }

    /// The number of variables (value references `0..len`).
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// `true` for a table without variables.
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// The Real `var`.
    pub fn real(&self, var: RealVar) -> f64 {
        self.slot(var.0, Kind::Real).as_f64()
    }

    /// The Reals `vars`, in their order. One range check for all (the
    /// handles are constants, so is their largest reference) instead of one
    /// per handle: a model reads its inputs this way on every step.
    pub fn reals<const N: usize>(&self, vars: [RealVar; N]) -> [f64; N] {
        let end = vars.iter().fold(0, |end, var| end.max(var.0 as usize + 1));
        let slots = &self.slots[..end];
        vars.map(|var| {
            let s = slots[var.0 as usize];
            debug_assert_eq!(s.kind, Kind::Real);
            s.as_f64()
        })
    }

    /// Sets the Reals `vars` to their values, with one range check for all
    /// (as [`reals`](Self::reals)): a model writes its outputs this way.
    pub fn set_reals<const N: usize>(&mut self, vars: [(RealVar, f64); N]) {
        let end = vars
            .iter()
            .fold(0, |end, (var, _)| end.max(var.0 as usize + 1));
        let slots = &mut self.slots[..end];
        for (var, x) in vars {
            let s = &mut slots[var.0 as usize];
            debug_assert_eq!(s.kind, Kind::Real);
            s.bits = x.to_bits();
        }
    }

    /// Sets the Real `var` (no causality or range check: for the model's own
    /// outputs, and for tests that set parameters directly).
    pub fn set_real(&mut self, var: RealVar, x: f64) {
        self.slot_mut(var.0, Kind::Real).bits = x.to_bits();
    }

    /// The Integer `var`.
    pub fn integer(&self, var: IntegerVar) -> i32 {
        self.slot(var.0, Kind::Integer).as_i32()
    }

    /// Sets the Integer `var`.
    pub fn set_integer(&mut self, var: IntegerVar, x: i32) {
        self.slot_mut(var.0, Kind::Integer).bits = Slot::int(Kind::Integer, x).bits;
    }

    /// The Boolean `var`.
    pub fn boolean(&self, var: BooleanVar) -> bool {
        self.slot(var.0, Kind::Boolean).bits != 0
    }

    /// Sets the Boolean `var`.
    pub fn set_boolean(&mut self, var: BooleanVar, x: bool) {
        self.slot_mut(var.0, Kind::Boolean).bits = u64::from(x);
    }

    /// The String `var`.
    pub fn string(&self, var: StringVar) -> &str {
        &self.strings[self.slot(var.0, Kind::String).bits as usize]
    }

    /// Sets the String `var`.
    pub fn set_string(&mut self, var: StringVar, x: &str) {
        let i = self.slot(var.0, Kind::String).bits as usize;
        x.clone_into(&mut self.strings[i]);
    }

    /// The item of the Enumeration `var`; an [`UnknownItem`] naming the
    /// variable and the allowed items if its value is none (the layer
    /// refuses such values on set, so this is for values from elsewhere,
    /// never a fallback to some item).
    pub fn enumeration<E: Enumeration>(&self, var: EnumVar<E>) -> Result<E, UnknownItem> {
        let value = self.slot(var.vr, Kind::Enumeration).as_i32();
        E::from_value(value).ok_or_else(|| UnknownItem {
            variable: self.info.variables[var.vr as usize].name,
            value,
            allowed: E::TYPE.allowed(),
        })
    }

    /// Sets the Enumeration `var` to `item`.
    pub fn set_enumeration<E: Enumeration>(&mut self, var: EnumVar<E>, item: E) {
        *self.slot_mut(var.vr, Kind::Enumeration) = Slot::int(Kind::Enumeration, item.value());
    }
}

/// An Enumeration variable holding a value that is not an item of its type.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownItem {
    /// The variable's name.
    pub variable: &'static str,
    /// The value it holds.
    pub value: i32,
    /// The items of its type, `"1 = a, 2 = b"`.
    pub allowed: String,
}

impl std::fmt::Display for UnknownItem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "invalid value {} for `{}`: allowed {}",
            self.value, self.variable, self.allowed
        )
    }
}

impl std::error::Error for UnknownItem {}

// ------------------------------------------------------------------ handles
//
// A model reads and writes its variables through typed handles, one
// constant per variable, built from the table by name at compile time:
//
//     pub const MASS: RealVar = RealVar::named(VARIABLES, "mass");
//
// A name that is not in the table, or a variable of another type, fails
// the build (a panic in const evaluation), so the accessors of [`Values`]
// are an indexed load or store that cannot name a missing variable.

/// A Real variable of a table (see the handles above).
///
/// A misspelt name does not build:
///
/// ```compile_fail
/// use fmi_runtime::RealVar;
/// use fmi_schema::Variable;
/// const VARS: &[Variable] = &[Variable::parameter_real("mass", 1.0, "", "Mass, > 0.")];
/// const MASS: RealVar = RealVar::named(VARS, "mas");
/// let _ = MASS;
/// ```
///
/// nor does a handle of another type:
///
/// ```compile_fail
/// use fmi_runtime::IntegerVar;
/// use fmi_schema::Variable;
/// const VARS: &[Variable] = &[Variable::parameter_real("mass", 1.0, "", "Mass, > 0.")];
/// const MASS: IntegerVar = IntegerVar::named(VARS, "mass");
/// let _ = MASS;
/// ```
///
/// while the right one does:
///
/// ```
/// use fmi_runtime::RealVar;
/// use fmi_schema::Variable;
/// const VARS: &[Variable] = &[Variable::parameter_real("mass", 1.0, "", "Mass, > 0.")];
/// const MASS: RealVar = RealVar::named(VARS, "mass");
/// assert_eq!(MASS.vr(), 0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RealVar(u32);

/// An Integer variable of a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IntegerVar(u32);

/// A Boolean variable of a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BooleanVar(u32);

/// A String variable of a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StringVar(u32);

/// An Enumeration variable of a table whose type is `E`'s.
#[derive(Debug, PartialEq, Eq)]
pub struct EnumVar<E> {
    vr: u32,
    item: PhantomData<E>,
}

impl<E> Clone for EnumVar<E> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<E> Copy for EnumVar<E> {}

/// `a == b` in const evaluation.
const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The position of `name` in `vars`; a panic (in a constant: a build
/// error) if there is none.
const fn position(vars: &[Variable], name: &str) -> usize {
    let mut i = 0;
    while i < vars.len() {
        if same(vars[i].name, name) {
            return i;
        }
        i += 1;
    }
    panic!("no variable of that name in the table")
}

/// The value reference at position `i` if the variable there has the
/// handle's type (`is`); else a panic (in a constant: a build error).
const fn typed(i: usize, is: bool) -> u32 {
    if !is {
        panic!("the variable of that name has another type");
    }
    i as u32
}

macro_rules! handle {
    ($Var:ident, $pattern:pat, $what:literal) => {
        impl $Var {
            #[doc = concat!("The ", $what, " `name` of the table `vars` (a build error in a constant if there is none).")]
            pub const fn named(vars: &[Variable], name: &str) -> Self {
                let i = position(vars, name);
                Self(typed(i, matches!(vars[i].ty, $pattern)))
            }

            #[doc = concat!("The ", $what, " `name` of `info`, found at run time; `None` if there is none of that type.")]
            pub fn of(info: &ModelInfo, name: &str) -> Option<Self> {
                let vr = info.vr(name)?;
                matches!(info.variables[vr as usize].ty, $pattern).then_some(Self(vr))
            }

            /// Its value reference.
            pub const fn vr(self) -> u32 {
                self.0
            }
        }
    };
}

handle!(RealVar, VarType::Real { .. }, "Real");
handle!(IntegerVar, VarType::Integer { .. }, "Integer");
handle!(BooleanVar, VarType::Boolean { .. }, "Boolean");
handle!(StringVar, VarType::String { .. }, "String");

impl<E: Enumeration> EnumVar<E> {
    /// The Enumeration `name` of the table `vars`, of `E`'s type (a build
    /// error in a constant if there is none).
    pub const fn named(vars: &[Variable], name: &str) -> Self {
        let i = position(vars, name);
        let is = match vars[i].ty {
            VarType::Enumeration { type_name, .. } => same(type_name, E::TYPE.name),
            _ => false,
        };
        Self {
            vr: typed(i, is),
            item: PhantomData,
        }
    }

    /// The Enumeration `name` of `info` of `E`'s type, found at run time.
    pub fn of(info: &ModelInfo, name: &str) -> Option<Self> {
        let vr = info.vr(name)?;
        matches!(info.variables[vr as usize].ty,
            VarType::Enumeration { type_name, .. } if type_name == E::TYPE.name)
        .then_some(Self {
            vr,
            item: PhantomData,
        })
    }

    /// Its value reference.
    pub const fn vr(self) -> u32 {
        self.vr
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_schema::DefaultExperiment;

    fmi_schema::enumeration! {
        /// A test type.
        enum Colour = "colour", "A colour" {
            Red = "red", "Red",
            Green = "green", "Green",
        }
    }

    const VARS: &[Variable] = &[
        Variable::parameter_real("gain", 2.0, "", "A gain."),
        Variable::parameter_enumeration(
            "colour",
            Colour::TYPE.name,
            Colour::Green.item_name(),
            "A colour.",
        ),
        Variable::parameter_string("label", "hi", "A label."),
        Variable::output_integer("count", "A count."),
    ];

    static INFO: ModelInfo = ModelInfo::new(
        "T",
        "A table",
        VARS,
        &[Colour::TYPE],
        &[],
        DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 0.1,
        },
    );

    const GAIN: RealVar = RealVar::named(VARS, "gain");
    const COLOUR: EnumVar<Colour> = EnumVar::named(VARS, "colour");
    const LABEL: StringVar = StringVar::named(VARS, "label");
    const COUNT: IntegerVar = IntegerVar::named(VARS, "count");

    #[test]
    fn handles_are_the_positions_in_the_table() {
        assert_eq!(
            (GAIN.vr(), COLOUR.vr(), LABEL.vr(), COUNT.vr()),
            (0, 1, 2, 3)
        );
        assert_eq!(RealVar::of(&INFO, "gain"), Some(GAIN));
        assert_eq!(RealVar::of(&INFO, "count"), None, "an Integer");
        assert_eq!(EnumVar::<Colour>::of(&INFO, "colour"), Some(COLOUR));
        assert_eq!(IntegerVar::of(&INFO, "nothing"), None);
    }

    #[test]
    fn values_read_and_write_through_handles() {
        let mut v = Values::start(&INFO);
        assert_eq!(v.real(GAIN), 2.0);
        assert_eq!(v.enumeration(COLOUR), Ok(Colour::Green));
        assert_eq!(v.string(LABEL), "hi");
        v.set_real(GAIN, -3.5);
        v.set_enumeration(COLOUR, Colour::Red);
        v.set_string(LABEL, "ho");
        v.set_integer(COUNT, 7);
        assert_eq!(v.get(0), Some(Value::Real(-3.5)));
        assert_eq!(v.get(1), Some(Value::Enumeration(1)));
        assert_eq!(v.get(2), Some(Value::String("ho".into())));
        assert_eq!(v.integer(COUNT), 7);
    }

    #[test]
    fn a_value_that_is_no_item_is_an_error_naming_the_variable_and_the_items() {
        let mut v = Values::start(&INFO);
        v.put_integer(COLOUR.vr(), 3);
        let e = v.enumeration(COLOUR).unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid value 3 for `colour`: allowed 1 = red, 2 = green"
        );
    }

    #[test]
    fn the_generated_type_lists_the_items_in_value_order() {
        assert_eq!(Colour::TYPE.name, "colour");
        let names: Vec<_> = Colour::TYPE.items.iter().map(|i| i.name).collect();
        assert_eq!(names, ["red", "green"]);
        assert_eq!(Colour::Green.value(), 2);
        assert_eq!(Colour::Green.name(), "green");
        assert_eq!(Colour::from_name("green"), Some(Colour::Green));
        assert_eq!(Colour::from_value(0), None);
        assert_eq!(Colour::from_value(i32::MIN), None);
        assert_eq!(Colour::from_value(3), None);
    }
}
