//! Typed parameter errors.
//!
//! Every invalid parameter of the library is reported as a [`ParamError`] that
//! names the parameter with its public (FMU) name, the value received and the
//! allowed range. The FMUs log the `Display` form verbatim.

use std::fmt;

/// An invalid parameter: which one, what it was, what is allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    /// The parameter's public name (the FMU variable name where there is one).
    pub name: String,
    /// The offending value, formatted.
    pub value: String,
    /// The allowed range or set, in words (for example `"0 < mass < inf"`).
    pub allowed: String,
}

impl ParamError {
    /// A new error for parameter `name` with value `value` outside `allowed`.
    pub fn new(
        name: impl Into<String>,
        value: impl fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        Self {
            name: name.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// A real value for a message: plain for ordinary magnitudes, scientific
/// (`1e300`, `1e-12`) for very large or very small ones, so a message never
/// carries 300 digits.
pub fn show(x: f64) -> String {
    let a = x.abs();
    if x.is_finite() && a != 0.0 && !(1e-4..1e15).contains(&a) {
        format!("{x:e}")
    } else {
        x.to_string()
    }
}

impl ParamError {
    /// A new error for the real parameter `name` (value shown with [`show`]).
    pub fn real(name: impl Into<String>, value: f64, allowed: impl Into<String>) -> Self {
        Self::new(name, show(value), allowed)
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "invalid value {} for `{}`: allowed {}",
            self.value, self.name, self.allowed
        )
    }
}

impl std::error::Error for ParamError {}

/// Shorthand for results of parameter validation.
pub type ParamResult<T> = Result<T, ParamError>;

/// Checks that `value` is finite.
pub fn finite(name: &str, value: f64) -> ParamResult<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParamError::real(name, value, "a finite number"))
    }
}

/// Checks `0 < value < inf`.
pub fn positive(name: &str, value: f64) -> ParamResult<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ParamError::real(name, value, format!("0 < {name} < inf")))
    }
}

/// Checks `0 <= value < inf`.
pub fn non_negative(name: &str, value: f64) -> ParamResult<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ParamError::real(name, value, format!("0 <= {name} < inf")))
    }
}

/// Checks `lo <= value <= hi` (and finiteness).
pub fn in_closed(name: &str, value: f64, lo: f64, hi: f64) -> ParamResult<f64> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(ParamError::new(
            name,
            value,
            format!("{lo} <= {name} <= {hi}"),
        ))
    }
}

/// `a_max = force_max / mass` (m/s²), the largest acceleration of the
/// mechanics, from `mass` and `force_max`: the one check of the three, used
/// by the plant and by the controller's model of it. `mass` and
/// `force_max` can each be valid while their ratio overflows to `inf` or
/// underflows to 0 (or a subnormal) in `f64`; the error then names
/// `force_max` and gives the mass.
pub fn a_max(mass: f64, force_max: f64) -> ParamResult<f64> {
    let mass = positive("mass", mass)?;
    let force_max = positive("force_max", force_max)?;
    let a = force_max / mass;
    if is_a_max(a) {
        Ok(a)
    } else {
        Err(ParamError::real(
            "force_max",
            force_max,
            format!(
                "force_max/mass = a_max with {:e} <= a_max < inf (mass = {mass:e} gives a_max = {a:e})",
                f64::MIN_POSITIVE
            ),
        ))
    }
}

/// Checks an `a_max` given directly (the laws' parameter) as [`a_max`] does.
pub fn acceleration_limit(a: f64) -> ParamResult<f64> {
    if is_a_max(a) {
        Ok(a)
    } else {
        Err(ParamError::real(
            "a_max",
            a,
            format!("{:e} <= a_max = force_max/mass < inf", f64::MIN_POSITIVE),
        ))
    }
}

/// A value the mechanics can divide by and square: positive, finite and
/// normal (a subnormal `a_max` makes its reciprocal `inf`).
fn is_a_max(a: f64) -> bool {
    a.is_normal() && a > 0.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn message_names_parameter_value_and_range() {
        let e = positive("mass", -2.0).unwrap_err();
        let text = e.to_string();
        assert!(text.contains("`mass`"), "{text}");
        assert!(text.contains("-2"), "{text}");
        assert!(text.contains("0 < mass < inf"), "{text}");
    }

    #[test]
    fn huge_and_tiny_values_are_shown_in_scientific_notation() {
        assert_eq!(show(1e300), "1e300");
        assert_eq!(show(-2.5e-12), "-2.5e-12");
        assert_eq!(show(0.25), "0.25");
        assert_eq!(show(0.0), "0");
        assert!(
            positive("mass", -1e300)
                .unwrap_err()
                .to_string()
                .contains("-1e300")
        );
    }

    #[test]
    fn a_max_names_mass_and_force_max_when_their_ratio_leaves_f64() {
        assert_eq!(a_max(2.0, 4.0).unwrap(), 2.0);
        assert_eq!(a_max(0.0, 1.0).unwrap_err().name, "mass");
        assert_eq!(a_max(1.0, -1.0).unwrap_err().name, "force_max");
        for (mass, force_max) in [(1e-300, 1e300), (1e300, 1e-300), (1e300, 1e-10)] {
            let e = a_max(mass, force_max).unwrap_err();
            assert_eq!(e.name, "force_max");
            assert!(e.allowed.contains("force_max/mass"), "{e}");
            assert!(e.allowed.contains(&format!("mass = {mass:e}")), "{e}");
        }
        assert_eq!(acceleration_limit(2.0), Ok(2.0));
        for a in [0.0, -1.0, 1e-310, f64::INFINITY, f64::NAN] {
            assert_eq!(acceleration_limit(a).unwrap_err().name, "a_max", "{a}");
        }
    }

    #[test]
    fn non_finite_values_are_rejected_everywhere() {
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert!(finite("x", v).is_err());
            assert!(positive("x", v).is_err());
            assert!(non_negative("x", v).is_err());
            assert!(in_closed("x", v, -1.0, 1.0).is_err());
        }
    }
}
