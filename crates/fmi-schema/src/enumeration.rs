//! FMI Enumeration types as Rust enums.
//!
//! A model declares each of its Enumeration types once, with
//! [`enumeration!`](macro@crate::enumeration): the Rust enum, the type's name and
//! description and each item's name and description. The table's
//! [`EnumerationType`] (and so the model description's `SimpleType`) is
//! generated from it ([`Enumeration::TYPE`]), the model reads the variable
//! as the enum (the runtime's `Values::enumeration`), and
//! masters and tests name items through it instead of repeating strings.
//! Item values are 1, 2, ... in declaration order (FMI 2.0 section 2.2.3):
//! append new items at the end to keep the values of the others.

use super::table::EnumerationType;

/// A Rust enum standing for one FMI Enumeration type; implemented by
/// [`enumeration!`](macro@crate::enumeration).
pub trait Enumeration: Copy + Eq + std::fmt::Debug + 'static {
    /// The type as the table declares it: name, description, items in
    /// value order.
    const TYPE: EnumerationType;

    /// Every item, in value order.
    const ALL: &'static [Self];

    /// The item's value (1, 2, ...).
    fn value(self) -> i32;

    /// The item of `value`, `None` if there is none.
    fn from_value(value: i32) -> Option<Self> {
        let i = usize::try_from(value.checked_sub(1)?).ok()?;
        Self::ALL.get(i).copied()
    }

    /// The item's name (part of the public contract).
    fn name(self) -> &'static str {
        Self::TYPE.items[self.value() as usize - 1].name
    }

    /// The item's description.
    fn description(self) -> &'static str {
        Self::TYPE.items[self.value() as usize - 1].description
    }

    /// The item called `name`, `None` if there is none.
    fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|e| e.name() == name)
    }
}

/// Declares a Rust enum for an FMI Enumeration type and implements
/// [`Enumeration`] for it:
///
/// ```
/// fmi_schema::enumeration! {
///     /// How y is formed.
///     pub enum Mode = "mode", "How y is formed" {
///         Add = "add", "y = gain x + offset",
///         Multiply = "multiply", "y = gain x offset",
///     }
/// }
/// use fmi_schema::Enumeration;
/// assert_eq!(Mode::TYPE.name, "mode");
/// assert_eq!((Mode::Multiply.value(), Mode::Multiply.name()), (2, "multiply"));
/// assert_eq!(Mode::from_value(1), Some(Mode::Add));
/// assert_eq!(Mode::from_name("divide"), None);
/// ```
///
/// The enum also gets a `const fn item_name`, for the start values of a
/// table (which is built in const evaluation).
#[macro_export]
macro_rules! enumeration {
    (
        $(#[$meta:meta])*
        $vis:vis enum $Enum:ident = $type_name:literal, $type_description:literal {
            $($Item:ident = $name:literal, $description:literal),+ $(,)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        $vis enum $Enum {
            $(#[doc = concat!("`", $name, "`: ", $description)] $Item),+
        }

        impl $Enum {
            /// The item's name, in const evaluation (see [`Enumeration::name`]).
            pub const fn item_name(self) -> &'static str {
                match self {
                    $(Self::$Item => $name),+
                }
            }
        }

        impl $crate::Enumeration for $Enum {
            const TYPE: $crate::EnumerationType = $crate::EnumerationType {
                name: $type_name,
                description: $type_description,
                items: &[$($crate::EnumItem { name: $name, description: $description }),+],
            };

            const ALL: &'static [Self] = &[$(Self::$Item),+];

            fn value(self) -> i32 {
                // a fieldless enum's discriminants are 0, 1, ... in order
                self as i32 + 1
            }
        }
    };
}
