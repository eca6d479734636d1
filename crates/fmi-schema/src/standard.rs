//! The two FMI standards the tables are written for, and what their texts
//! call things: each writer and message asks here instead of rewriting a
//! text of the other standard.

use super::table::VarType;

/// An FMI standard (Co-Simulation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Standard {
    /// FMI 2.0.
    Fmi2,
    /// FMI 3.0.
    Fmi3,
}

impl Standard {
    /// Both, 2.0 first.
    pub const ALL: [Standard; 2] = [Standard::Fmi2, Standard::Fmi3];

    /// `"2.0"` or `"3.0"` (the `fmiVersion` attribute).
    pub fn version(self) -> &'static str {
        match self {
            Standard::Fmi2 => "2.0",
            Standard::Fmi3 => "3.0",
        }
    }

    /// The prefix of its C names, `"fmi2"` or `"fmi3"`.
    pub fn prefix(self) -> &'static str {
        match self {
            Standard::Fmi2 => "fmi2",
            Standard::Fmi3 => "fmi3",
        }
    }

    /// What it calls the token that ties a model description to its binary:
    /// `guid` (FMI 2.0 section 2.2.1) or `instantiationToken` (FMI 3.0
    /// section 2.4.1). Both carry [`ModelInfo::guid`](crate::ModelInfo::guid).
    pub fn token_name(self) -> &'static str {
        match self {
            Standard::Fmi2 => "GUID",
            Standard::Fmi3 => "instantiationToken",
        }
    }

    /// The element of a variable of type `ty` (FMI 2.0: the element inside
    /// a `ScalarVariable`; FMI 3.0: the variable's own element).
    pub fn type_name(self, ty: &VarType) -> &'static str {
        match (self, ty) {
            (Standard::Fmi2, VarType::Real { .. }) => "Real",
            (Standard::Fmi2, VarType::Integer { .. }) => "Integer",
            (Standard::Fmi3, VarType::Real { .. }) => "Float64",
            (Standard::Fmi3, VarType::Integer { .. }) => "Int32",
            (_, VarType::Boolean { .. }) => "Boolean",
            (_, VarType::String { .. }) => "String",
            (_, VarType::Enumeration { .. }) => "Enumeration",
        }
    }
}
