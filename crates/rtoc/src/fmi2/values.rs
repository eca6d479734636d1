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

/// The values of all variables of one instance, indexed by value reference.
#[derive(Clone, Debug)]
pub struct Values {
    info: &'static ModelInfo,
    slots: Vec<Value>,
}

impl PartialEq for Values {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.info, other.info) && self.slots == other.slots
    }
}

impl Values {
    /// All start values of the table.
    pub fn start(info: &'static ModelInfo) -> Self {
        let slots = info
            .variables
            .iter()
            .map(|v| Value::start_of(v, info))
            .collect();
        Self { info, slots }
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
        Ok(Self { info, slots })
    }

    pub(crate) fn slots(&self) -> &[Value] {
        &self.slots
    }

    /// The slots, for the layer's writes (by value reference, checked against
    /// the table before).
    pub(crate) fn slots_mut(&mut self) -> &mut [Value] {
        &mut self.slots
    }

    /// The table these values belong to.
    pub fn info(&self) -> &'static ModelInfo {
        self.info
    }

    /// The value of value reference `vr`.
    pub fn get(&self, vr: u32) -> Option<&Value> {
        self.slots.get(vr as usize)
    }

    pub(crate) fn get_mut(&mut self, vr: u32) -> Option<&mut Value> {
        self.slots.get_mut(vr as usize)
    }

    fn index(&self, name: &str) -> usize {
        match self.info.vr(name) {
            Some(vr) => vr as usize,
            None => panic!("no variable `{name}` in {}", self.info.model_identifier),
        }
    }

    fn slot(&self, name: &str) -> &Value {
        &self.slots[self.index(name)]
    }

    fn slot_mut(&mut self, name: &str) -> &mut Value {
        let i = self.index(name);
        &mut self.slots[i]
    }

    /// The Real `name`.
    pub fn real(&self, name: &str) -> f64 {
        match self.slot(name) {
            Value::Real(x) => *x,
            other => panic!("`{name}` is not a Real: {other:?}"),
        }
    }

    /// The Integer `name`.
    pub fn integer(&self, name: &str) -> i32 {
        match self.slot(name) {
            Value::Integer(x) => *x,
            other => panic!("`{name}` is not an Integer: {other:?}"),
        }
    }

    /// The Boolean `name`.
    pub fn boolean(&self, name: &str) -> bool {
        match self.slot(name) {
            Value::Boolean(x) => *x,
            other => panic!("`{name}` is not a Boolean: {other:?}"),
        }
    }

    /// The String `name`.
    pub fn string(&self, name: &str) -> &str {
        match self.slot(name) {
            Value::String(x) => x,
            other => panic!("`{name}` is not a String: {other:?}"),
        }
    }

    /// The item name of the Enumeration `name` (for a `match` in the glue).
    pub fn enumeration(&self, name: &str) -> &'static str {
        let i = self.index(name);
        let (Value::Enumeration(value), VarType::Enumeration { type_name, .. }) =
            (&self.slots[i], &self.info.variables[i].ty)
        else {
            panic!("`{name}` is not an Enumeration");
        };
        let item = self
            .info
            .enumeration(type_name)
            .and_then(|e| e.item(*value));
        item.map(|it| it.name)
            .unwrap_or_else(|| panic!("`{name}` holds no item of `{type_name}`: {value}"))
    }

    /// The Real at value reference `vr` (hot paths: resolve the reference
    /// once with [`ModelInfo::vr`]).
    #[inline]
    pub fn real_at(&self, vr: u32) -> f64 {
        match self.slots.get(vr as usize) {
            Some(Value::Real(x)) => *x,
            _ => self.wrong_type(vr, "a Real"),
        }
    }

    /// Sets the Real at value reference `vr`.
    #[inline]
    pub fn set_real_at(&mut self, vr: u32, x: f64) {
        match self.slots.get_mut(vr as usize) {
            Some(Value::Real(slot)) => *slot = x,
            _ => self.wrong_type(vr, "a Real"),
        }
    }

    /// Sets the Integer at value reference `vr`.
    #[inline]
    pub fn set_integer_at(&mut self, vr: u32, x: i32) {
        match self.slots.get_mut(vr as usize) {
            Some(Value::Integer(slot)) => *slot = x,
            _ => self.wrong_type(vr, "an Integer"),
        }
    }

    /// Sets the Boolean at value reference `vr`.
    #[inline]
    pub fn set_boolean_at(&mut self, vr: u32, x: bool) {
        match self.slots.get_mut(vr as usize) {
            Some(Value::Boolean(slot)) => *slot = x,
            _ => self.wrong_type(vr, "a Boolean"),
        }
    }

    /// The panic of the `*_at` accessors (a bug of the model glue), out of
    /// line so that their fast paths keep nothing for its message.
    #[cold]
    #[inline(never)]
    fn wrong_type(&self, vr: u32, what: &str) -> ! {
        match self.slots.get(vr as usize) {
            Some(other) => panic!("value reference {vr} is not {what}: {other:?}"),
            None => panic!("no value reference {vr} in {}", self.info.model_identifier),
        }
    }

    /// Sets the Real `name` (no causality check: for the model's own outputs).
    pub fn set_real(&mut self, name: &str, x: f64) {
        match self.slot_mut(name) {
            Value::Real(slot) => *slot = x,
            other => panic!("`{name}` is not a Real: {other:?}"),
        }
    }

    /// Sets the Integer `name`.
    pub fn set_integer(&mut self, name: &str, x: i32) {
        match self.slot_mut(name) {
            Value::Integer(slot) => *slot = x,
            other => panic!("`{name}` is not an Integer: {other:?}"),
        }
    }

    /// Sets the Boolean `name`.
    pub fn set_boolean(&mut self, name: &str, x: bool) {
        match self.slot_mut(name) {
            Value::Boolean(slot) => *slot = x,
            other => panic!("`{name}` is not a Boolean: {other:?}"),
        }
    }

    /// Sets the String `name`.
    pub fn set_string(&mut self, name: &str, x: &str) {
        match self.slot_mut(name) {
            Value::String(slot) => x.clone_into(slot),
            other => panic!("`{name}` is not a String: {other:?}"),
        }
    }
}
