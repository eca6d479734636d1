//! Typed parameter errors.
//!
//! Every invalid parameter of the library is reported as a [`ParamError`]:
//! the parameter's key (its name in the core, which is also the
//! translational FMUs' variable name), the value received and the allowed
//! range as a [`Bound`], whose words keep the other parameters they mention
//! as keys. The core knows no FMU: a user of it renders the error in its own
//! names ([`ParamError::render`]); `Display` renders the keys themselves.

use std::fmt;

/// One piece of a [`Bound`]: words, or a parameter named by its key.
#[derive(Debug, Clone, PartialEq)]
pub enum Piece {
    /// Words (and numbers) as they are shown.
    Text(String),
    /// A parameter, shown by the name its user gives the key.
    Key(&'static str),
}

/// A parameter's key inside [`bound!`](crate::bound): `Key("mass")`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Key(pub &'static str);

impl From<Key> for Piece {
    fn from(key: Key) -> Self {
        Self::Key(key.0)
    }
}

impl From<&str> for Piece {
    fn from(text: &str) -> Self {
        Self::Text(text.to_owned())
    }
}

impl From<String> for Piece {
    fn from(text: String) -> Self {
        Self::Text(text)
    }
}

/// The allowed range or set of a parameter (for example `0 < mass < inf`):
/// words, and the parameters they refer to as keys, so that each user of
/// the core names them in its own variables.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Bound(Vec<Piece>);

impl Bound {
    /// The pieces, in order.
    pub fn pieces(&self) -> &[Piece] {
        &self.0
    }

    /// The keys of the parameters the bound refers to, in order.
    pub fn keys(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.0.iter().filter_map(|p| match p {
            Piece::Key(k) => Some(*k),
            Piece::Text(_) => None,
        })
    }

    /// The bound in words, each key shown as `name` names it.
    pub fn render(&self, name: impl Fn(&'static str) -> &'static str) -> String {
        let mut out = String::new();
        for piece in &self.0 {
            match piece {
                Piece::Text(t) => out.push_str(t),
                Piece::Key(k) => out.push_str(name(k)),
            }
        }
        out
    }
}

impl From<Vec<Piece>> for Bound {
    fn from(pieces: Vec<Piece>) -> Self {
        Self(pieces)
    }
}

impl From<&str> for Bound {
    fn from(text: &str) -> Self {
        Self(vec![text.into()])
    }
}

impl From<String> for Bound {
    fn from(text: String) -> Self {
        Self(vec![text.into()])
    }
}

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(core))
    }
}

/// A [`Bound`] from its pieces: words (`&str`, `String`) and keys
/// ([`Key`]), as in `bound!["0 < ", Key("mass"), " < inf"]`.
#[macro_export]
macro_rules! bound {
    ($($piece:expr),* $(,)?) => {
        $crate::error::Bound::from(vec![$($crate::error::Piece::from($piece)),*])
    };
}

/// The core's own names: each key as it is.
fn core(key: &'static str) -> &'static str {
    key
}

/// An invalid parameter: which one, what it was, what is allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamError {
    /// The parameter's key (its name in the core).
    pub name: &'static str,
    /// The offending value, formatted.
    pub value: String,
    /// The allowed range or set.
    pub allowed: Bound,
}

impl ParamError {
    /// A new error for parameter `name` with value `value` outside `allowed`.
    pub fn new(name: &'static str, value: impl fmt::Display, allowed: impl Into<Bound>) -> Self {
        Self {
            name,
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// The message, each key (the parameter's and those of the bound)
    /// shown as `name` names it.
    pub fn render(&self, name: impl Fn(&'static str) -> &'static str) -> String {
        format!(
            "invalid value {} for `{}`: allowed {}",
            self.value,
            name(self.name),
            self.allowed.render(name)
        )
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
    pub fn real(name: &'static str, value: f64, allowed: impl Into<Bound>) -> Self {
        Self::new(name, show(value), allowed)
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(core))
    }
}

impl std::error::Error for ParamError {}

/// Shorthand for results of parameter validation.
pub type ParamResult<T> = Result<T, ParamError>;

/// Checks that `value` is finite.
pub fn finite(name: &'static str, value: f64) -> ParamResult<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParamError::real(name, value, "a finite number"))
    }
}

/// Checks `0 < value < inf`.
pub fn positive(name: &'static str, value: f64) -> ParamResult<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ParamError::real(
            name,
            value,
            bound!["0 < ", Key(name), " < inf"],
        ))
    }
}

/// Checks `0 <= value < inf`.
pub fn non_negative(name: &'static str, value: f64) -> ParamResult<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(ParamError::real(
            name,
            value,
            bound!["0 <= ", Key(name), " < inf"],
        ))
    }
}

/// Checks `lo <= value <= hi` (and finiteness).
pub fn in_closed(name: &'static str, value: f64, lo: f64, hi: f64) -> ParamResult<f64> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        Err(ParamError::new(
            name,
            value,
            bound![format!("{lo} <= "), Key(name), format!(" <= {hi}")],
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
            bound![
                Key("force_max"),
                "/",
                Key("mass"),
                format!(" = a_max with {:e} <= a_max < inf (", f64::MIN_POSITIVE),
                Key("mass"),
                format!(" = {mass:e} gives a_max = {a:e})"),
            ],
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
            bound![
                format!("{:e} <= a_max = ", f64::MIN_POSITIVE),
                Key("force_max"),
                "/",
                Key("mass"),
                " < inf",
            ],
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
    fn a_bound_keeps_the_parameters_it_names_as_keys() {
        let e = a_max(1e300, 1e-10).unwrap_err();
        assert_eq!(
            e.allowed.keys().collect::<Vec<_>>(),
            ["force_max", "mass", "mass"]
        );
        let upper = |k: &'static str| if k == "mass" { "inertia" } else { k };
        let text = e.render(upper);
        assert!(text.contains("force_max/inertia = a_max"), "{text}");
        assert!(!text.contains("mass"), "{text}");
        assert_eq!(
            positive("mass", 0.0).unwrap_err().render(upper),
            "invalid value 0 for `inertia`: allowed 0 < inertia < inf"
        );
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
            let allowed = e.allowed.to_string();
            assert!(allowed.contains("force_max/mass"), "{e}");
            assert!(allowed.contains(&format!("mass = {mass:e}")), "{e}");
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
