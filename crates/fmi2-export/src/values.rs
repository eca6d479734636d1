//! The current values of all variables of an instance.
//!
//! Models read their parameters and inputs and write their outputs here, by
//! variable name (the names of the table). A name that is not in the table, or
//! an access with the wrong type, is a programming error of the model glue and
//! panics; the layer turns the panic into `fmi2Fatal` and the model's unit
//! tests find it first.

use serde::{Deserialize, Serialize};

use super::table::{ModelInfo, VarType, Variable};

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
/// Stored by type ([`Slot`]s and the Strings apart) rather than as a
/// [`Value`] per variable: the FMI layer and the models' hot paths read and
/// write them by value reference on every step. FMU states are still
/// serialized as a list of [`Value`]s ([`to_slots`](Self::to_slots)).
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
    /// a loop that mostly runs once or twice.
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

    fn index(&self, name: &str) -> usize {
        match self.info.vr(name) {
            Some(vr) => vr as usize,
            None => panic!("no variable `{name}` in {}", self.info.model_identifier),
        }
    }

    /// The slot of `name`, which must be of `kind`; else the panic of the
    /// by-name accessors, naming `what` it should be.
    fn slot_of(&self, name: &str, kind: Kind, what: &str) -> usize {
        let i = self.index(name);
        if self.slots[i].kind != kind {
            panic!("`{name}` is not {what}: {:?}", self.value(i));
        }
        i
    }

    /// The Real `name`.
    pub fn real(&self, name: &str) -> f64 {
        self.slots[self.slot_of(name, Kind::Real, "a Real")].as_f64()
    }

    /// The Integer `name`.
    pub fn integer(&self, name: &str) -> i32 {
        self.slots[self.slot_of(name, Kind::Integer, "an Integer")].as_i32()
    }

    /// The Boolean `name`.
    pub fn boolean(&self, name: &str) -> bool {
        self.slots[self.slot_of(name, Kind::Boolean, "a Boolean")].bits != 0
    }

    /// The String `name`.
    pub fn string(&self, name: &str) -> &str {
        let i = self.slot_of(name, Kind::String, "a String");
        &self.strings[self.slots[i].bits as usize]
    }

    /// The item name of the Enumeration `name` (for a `match` in the glue).
    pub fn enumeration(&self, name: &str) -> &'static str {
        let i = self.index(name);
        let (Kind::Enumeration, VarType::Enumeration { type_name, .. }) =
            (self.slots[i].kind, &self.info.variables[i].ty)
        else {
            panic!("`{name}` is not an Enumeration");
        };
        let value = self.slots[i].as_i32();
        let item = self.info.enumeration(type_name).and_then(|e| e.item(value));
        item.map(|it| it.name)
            .unwrap_or_else(|| panic!("`{name}` holds no item of `{type_name}`: {value}"))
    }

    /// The Real at value reference `vr` (hot paths: resolve the reference
    /// once with [`ModelInfo::vr`]).
    #[inline]
    pub fn real_at(&self, vr: u32) -> f64 {
        match self.slots.get(vr as usize) {
            Some(s) if s.kind == Kind::Real => s.as_f64(),
            _ => self.wrong_type(vr, "a Real"),
        }
    }

    /// Sets the Real at value reference `vr`.
    #[inline]
    pub fn set_real_at(&mut self, vr: u32, x: f64) {
        match self.slots.get_mut(vr as usize) {
            Some(s) if s.kind == Kind::Real => s.bits = x.to_bits(),
            _ => self.wrong_type(vr, "a Real"),
        }
    }

    /// Sets the Boolean at value reference `vr`.
    #[inline]
    pub fn set_boolean_at(&mut self, vr: u32, x: bool) {
        match self.slots.get_mut(vr as usize) {
            Some(s) if s.kind == Kind::Boolean => s.bits = u64::from(x),
            _ => self.wrong_type(vr, "a Boolean"),
        }
    }

    /// The number of variables (value references `0..len`).
    #[inline(always)]
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// `true` for a table without variables.
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// The Real `var` (see [`RealVar`]).
    #[inline(always)]
    pub fn real_of(&self, var: RealVar) -> f64 {
        let s = self.slots[var.0 as usize];
        debug_assert_eq!(s.kind, Kind::Real);
        s.as_f64()
    }

    /// Sets the Real `var`.
    #[inline(always)]
    pub fn set_real_of(&mut self, var: RealVar, x: f64) {
        let s = &mut self.slots[var.0 as usize];
        debug_assert_eq!(s.kind, Kind::Real);
        s.bits = x.to_bits();
    }

    /// Sets the Integer `var`.
    #[inline(always)]
    pub fn set_integer_of(&mut self, var: IntegerVar, x: i32) {
        let s = &mut self.slots[var.0 as usize];
        debug_assert_eq!(s.kind, Kind::Integer);
        s.bits = u64::from(x as u32);
    }

    /// Sets the Boolean `var`.
    #[inline(always)]
    pub fn set_boolean_of(&mut self, var: BooleanVar, x: bool) {
        let s = &mut self.slots[var.0 as usize];
        debug_assert_eq!(s.kind, Kind::Boolean);
        s.bits = u64::from(x);
    }

    /// The panic of the `*_at` accessors (a bug of the model glue), out of
    /// line so that their fast paths keep nothing for its message.
    #[cold]
    #[inline(never)]
    fn wrong_type(&self, vr: u32, what: &str) -> ! {
        match self.get(vr) {
            Some(other) => panic!("value reference {vr} is not {what}: {other:?}"),
            None => panic!("no value reference {vr} in {}", self.info.model_identifier),
        }
    }

    /// Sets the Real `name` (no causality check: for the model's own outputs).
    pub fn set_real(&mut self, name: &str, x: f64) {
        let i = self.slot_of(name, Kind::Real, "a Real");
        self.slots[i] = Slot::real(x);
    }

    /// Sets the Integer `name`.
    pub fn set_integer(&mut self, name: &str, x: i32) {
        let i = self.slot_of(name, Kind::Integer, "an Integer");
        self.slots[i] = Slot::int(Kind::Integer, x);
    }

    /// Sets the Boolean `name`.
    pub fn set_boolean(&mut self, name: &str, x: bool) {
        let i = self.slot_of(name, Kind::Boolean, "a Boolean");
        self.slots[i].bits = u64::from(x);
    }

    /// Sets the String `name`.
    pub fn set_string(&mut self, name: &str, x: &str) {
        let i = self.slot_of(name, Kind::String, "a String");
        x.clone_into(&mut self.strings[self.slots[i].bits as usize]);
    }
}

/// A variable of the table checked once to be a Real, for the models' hot
/// paths: [`Values::real_of`] and [`Values::set_real_of`] are an indexed
/// load or store (bounds-checked) without the type test of
/// [`Values::real_at`]. Made only by [`RealVar::of`], from the table the
/// values are built from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RealVar(u32);

/// A variable checked once to be an Integer (see [`RealVar`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IntegerVar(u32);

/// A variable checked once to be a Boolean (see [`RealVar`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BooleanVar(u32);

/// The value reference of `name` in `info` if it has the type `is`.
fn typed(info: &ModelInfo, name: &str, is: fn(&VarType) -> bool) -> Option<u32> {
    let vr = info.vr(name)?;
    is(&info.variables[vr as usize].ty).then_some(vr)
}

impl RealVar {
    /// The Real `name` of `info`; `None` if there is none of that type.
    pub fn of(info: &ModelInfo, name: &str) -> Option<Self> {
        typed(info, name, |t| matches!(t, VarType::Real { .. })).map(Self)
    }

    /// The Real at value reference `vr` of a table known at compile time,
    /// for a constant: the model's tests check it against the table with
    /// [`of`](Self::of) (a wrong one reads another variable's bits, or is
    /// out of bounds and panics; it is never unsafe).
    pub const fn known(vr: u32) -> Self {
        Self(vr)
    }
}

impl IntegerVar {
    /// The Integer `name` of `info`; `None` if there is none of that type.
    pub fn of(info: &ModelInfo, name: &str) -> Option<Self> {
        typed(info, name, |t| matches!(t, VarType::Integer { .. })).map(Self)
    }

    /// As [`RealVar::known`].
    pub const fn known(vr: u32) -> Self {
        Self(vr)
    }
}

impl BooleanVar {
    /// The Boolean `name` of `info`; `None` if there is none of that type.
    pub fn of(info: &ModelInfo, name: &str) -> Option<Self> {
        typed(info, name, |t| matches!(t, VarType::Boolean { .. })).map(Self)
    }

    /// As [`RealVar::known`].
    pub const fn known(vr: u32) -> Self {
        Self(vr)
    }
}
