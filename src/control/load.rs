//! A load known only to a range (docs/design.md section 11).
//!
//! On a drive the load's mass (a rotary axis: its inertia) is rarely known
//! exactly: a payload, a gearbox, a belt. The controller may be told a
//! support `[mass_min, mass_max]` around the `mass` it is told. Only
//! `a_max = force_max/mass` enters the motion, so the support is the range
//! `[a−, a+] = [force_max/mass_max, force_max/mass_min]` of `a_max`, and
//! with the level's support `[ν−, ν+]` the pair `(a_max, ν)` lies in a box.
//! The decision rules pick a point of it ([`super::decision::Rule::acceleration`]),
//! the adaptive estimate learns the pair ([`super::pair`]).
//!
//! With the support collapsed to the told mass (the default) the range is
//! the one `a_max` and every computation is the one of a known mass.

use serde::{Deserialize, Serialize};

use crate::bound;
use crate::error::{Key, ParamError, ParamResult, positive};

/// The told mass and its support (kg; the rotational twins: the inertia,
/// kg·m²), `0 < min <= mass <= max`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MassSupport {
    /// `mass`: the mass the controller is told.
    pub mass: f64,
    /// `mass_min`.
    pub min: f64,
    /// `mass_max`.
    pub max: f64,
}

impl MassSupport {
    /// A mass known exactly.
    pub fn known(mass: f64) -> Self {
        Self {
            mass,
            min: mass,
            max: mass,
        }
    }

    /// From the FMU parameters `mass`, `mass_min` and `mass_max`, where 0
    /// (their start value) stands for `mass` itself: checks
    /// `0 < mass_min <= mass <= mass_max < inf`, naming the parameter out
    /// of range.
    pub fn from_parameters(mass: f64, mass_min: f64, mass_max: f64) -> ParamResult<Self> {
        let mass = positive("mass", mass)?;
        let or_mass = |x: f64| if x == 0.0 { mass } else { x };
        let (min, max) = (or_mass(mass_min), or_mass(mass_max));
        if !(min.is_finite() && min > 0.0 && min <= mass) {
            return Err(ParamError::real(
                "mass_min",
                mass_min,
                bound![
                    "0 < ",
                    Key("mass_min"),
                    " <= ",
                    Key("mass"),
                    format!(" = {mass} (0 = "),
                    Key("mass"),
                    ": the ",
                    Key("mass"),
                    " is known)"
                ],
            ));
        }
        if !(max.is_finite() && max >= mass) {
            return Err(ParamError::real(
                "mass_max",
                mass_max,
                bound![
                    Key("mass"),
                    format!(" = {mass} <= "),
                    Key("mass_max"),
                    " < inf (0 = ",
                    Key("mass"),
                    ": the ",
                    Key("mass"),
                    " is known)"
                ],
            ));
        }
        Ok(Self { mass, min, max })
    }

    /// `true` when the mass is known (`mass_min = mass_max`).
    pub fn is_point(&self) -> bool {
        self.min == self.max
    }

    /// The range of `a_max = force_max/mass` over the support, and the
    /// told mass's `a_max` (checked as [`crate::error::a_max`] checks it:
    /// the lightest and the heaviest mass's too).
    pub fn accel(&self, force_max: f64) -> ParamResult<(f64, AccelRange)> {
        let told = crate::error::a_max(self.mass, force_max)?;
        if self.is_point() {
            return Ok((told, AccelRange::known(told)));
        }
        let end = |name: &'static str, mass: f64| {
            let a = force_max / mass;
            crate::error::acceleration_limit(a).map_err(|_| {
                ParamError::real(
                    name,
                    mass,
                    bound![
                        Key("force_max"),
                        "/",
                        Key(name),
                        format!(" = a_max with {:e} <= a_max < inf (", f64::MIN_POSITIVE),
                        Key("force_max"),
                        format!(" = {} gives a_max = {a:e})", crate::error::show(force_max))
                    ],
                )
            })
        };
        let lo = end("mass_max", self.max)?;
        let hi = end("mass_min", self.min)?;
        Ok((told, AccelRange { lo, hi }))
    }

    /// The mean and standard deviation of the mass uniform on its support
    /// (what `mass_mean` and `mass_std` show before anything is learnt).
    pub fn moments(&self) -> (f64, f64) {
        if self.is_point() {
            return (self.mass, 0.0);
        }
        (
            0.5 * (self.min + self.max),
            (self.max - self.min) / 12f64.sqrt(),
        )
    }
}

/// The range `[lo, hi]` of `a_max` (m/s²) over the mass support: `lo` the
/// heaviest mass's, `hi` the lightest's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AccelRange {
    /// `force_max/mass_max`.
    pub lo: f64,
    /// `force_max/mass_min`.
    pub hi: f64,
}

impl AccelRange {
    /// One `a_max`: the mass is known.
    pub fn known(a_max: f64) -> Self {
        Self {
            lo: a_max,
            hi: a_max,
        }
    }

    /// `true` when the range is one `a_max`.
    pub fn is_point(&self) -> bool {
        self.lo == self.hi
    }

    /// `true` when `a` lies in the range.
    pub fn contains(&self, a: f64) -> bool {
        a >= self.lo && a <= self.hi
    }

    /// `Ok` when the range is ordered and holds the told `a_max` `a`; else
    /// the error naming `a_max` and the range in the masses' keys.
    pub fn check_holds(&self, a: f64) -> ParamResult<()> {
        if self.lo <= self.hi && self.contains(a) {
            return Ok(());
        }
        Err(ParamError::real(
            "a_max",
            a,
            bound![
                Key("force_max"),
                "/",
                Key("mass_max"),
                format!(" = {} <= a_max <= ", self.lo),
                Key("force_max"),
                "/",
                Key("mass_min"),
                format!(" = {}", self.hi)
            ],
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zero_stands_for_the_mass_and_the_order_is_checked() {
        assert_eq!(
            MassSupport::from_parameters(2.0, 0.0, 0.0).unwrap(),
            MassSupport::known(2.0)
        );
        let s = MassSupport::from_parameters(2.0, 1.8, 2.2).unwrap();
        assert_eq!((s.min, s.max), (1.8, 2.2));
        assert!(!s.is_point());
        for (min, max, name) in [
            (2.1, 0.0, "mass_min"),
            (-1.0, 0.0, "mass_min"),
            (f64::NAN, 0.0, "mass_min"),
            (0.0, 1.9, "mass_max"),
            (0.0, f64::INFINITY, "mass_max"),
            (0.0, -3.0, "mass_max"),
        ] {
            let e = MassSupport::from_parameters(2.0, min, max).unwrap_err();
            assert_eq!(e.name, name, "{min} {max}: {e}");
            assert!(e.allowed.to_string().contains("mass = 2"), "{e}");
        }
        assert_eq!(
            MassSupport::from_parameters(0.0, 0.0, 0.0)
                .unwrap_err()
                .name,
            "mass"
        );
    }

    #[test]
    fn the_range_of_a_max_is_the_force_over_the_masses() {
        let s = MassSupport::from_parameters(2.0, 1.6, 2.5).unwrap();
        let (told, r) = s.accel(4.0).unwrap();
        assert_eq!(told, 2.0);
        assert_eq!((r.lo, r.hi), (4.0 / 2.5, 4.0 / 1.6));
        assert!(r.contains(told) && !r.is_point());
        let (told, r) = MassSupport::known(2.0).accel(4.0).unwrap();
        assert_eq!(r, AccelRange::known(told));
        // an end of the support whose a_max leaves f64 is named
        let e = MassSupport::from_parameters(1.0, 1e-300, 0.0)
            .unwrap()
            .accel(1e10)
            .unwrap_err();
        assert_eq!(e.name, "mass_min", "{e}");
        assert!(e.allowed.to_string().contains("force_max/mass_min"), "{e}");
        let e = MassSupport::from_parameters(1.0, 0.0, 1e300)
            .unwrap()
            .accel(1e-10)
            .unwrap_err();
        assert_eq!(e.name, "mass_max", "{e}");
        let (mean, std) = s.moments();
        assert!((mean - 2.05).abs() < 1e-15 && (std - 0.9 / 12f64.sqrt()).abs() < 1e-15);
    }
}
