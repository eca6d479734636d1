//! The log categories every FMU declares (`LogCategories`), with their
//! descriptions in the words of each standard.

use std::ffi::CStr;

use super::standard::Standard;

/// A message category.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    /// `logEvents`.
    Events = 0,
    /// `logStatusWarning`.
    StatusWarning = 1,
    /// `logStatusError`.
    StatusError = 2,
    /// `logStatusFatal`.
    StatusFatal = 3,
    /// `logAll`.
    All = 4,
}

impl Category {
    /// Every category, in declaration (and bit) order.
    pub const ALL: [Category; 5] = [
        Category::Events,
        Category::StatusWarning,
        Category::StatusError,
        Category::StatusFatal,
        Category::All,
    ];

    /// The declared name, passed to `SetDebugLogging` and to the logger.
    pub fn name(self) -> &'static str {
        // `to_str` cannot fail on these ASCII literals.
        self.c_name().to_str().unwrap_or_default()
    }

    /// The declared name as a C string, for the logger callbacks.
    pub fn c_name(self) -> &'static CStr {
        match self {
            Category::Events => c"logEvents",
            Category::StatusWarning => c"logStatusWarning",
            Category::StatusError => c"logStatusError",
            Category::StatusFatal => c"logStatusFatal",
            Category::All => c"logAll",
        }
    }

    /// The category named `name`.
    pub fn named(name: &str) -> Option<Category> {
        Category::ALL.into_iter().find(|c| c.name() == name)
    }

    /// What it reports, naming the statuses as `standard` spells them.
    pub fn description(self, standard: Standard) -> String {
        let p = standard.prefix();
        match self {
            Category::Events => {
                "Events of the model: switches, arrivals, initialisation summaries.".to_string()
            }
            Category::StatusWarning => format!("Calls that returned {p}Warning, with the reason."),
            Category::StatusError => format!(
                "Calls that returned {p}Error, with the reason (always logged while any logging is on)."
            ),
            Category::StatusFatal => {
                format!("Calls that returned {p}Fatal (a contained panic), with the reason.")
            }
            Category::All => "Everything above.".to_string(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_standard_names_its_own_statuses() {
        let two = Category::StatusError.description(Standard::Fmi2);
        let three = Category::StatusError.description(Standard::Fmi3);
        assert!(two.starts_with("Calls that returned fmi2Error,"), "{two}");
        assert!(
            three.starts_with("Calls that returned fmi3Error,"),
            "{three}"
        );
        for c in Category::ALL {
            assert_eq!(Category::named(c.name()), Some(c));
            assert!(!c.description(Standard::Fmi3).contains("fmi2"));
        }
    }
}
