//! Friction shapes `f` (docs/design.md section 1, paper [4], [17]).
//!
//! The friction force is `force_max · V · f(x2)`, with `V` the friction level
//! and `f` the shape. Every shape here is odd, `f(z) = sign(z)·g(|z|)` with
//! `g: [0, inf) -> [0, 1]`, so `z·f(z) >= 0` and `|f| <= 1` hold by
//! construction. At `z = 0` the shape is the set `[-s, s]` (stiction); that
//! set-valued part is the plant's business, `f` itself returns `0` there and
//! the one-sided limits are [`FrictionShape::limit_at_zero`].

use serde::{Deserialize, Serialize};

use crate::bound;
use crate::error::{Key, ParamError, ParamResult, non_negative, positive};

/// The deterministic factor `f` of the resistance to motion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum FrictionShape {
    /// Dry (Coulomb) friction, `f(z) = sign(z)` [4].
    Coulomb,
    /// Stribeck friction,
    /// `f(z) = sign(z)·(c + (1 − c)·exp(−(|z|/z_s)^δ))`, peak 1 at `z → 0±`.
    Stribeck {
        /// `c` = `coulomb_ratio`, the sliding level relative to the peak, `0 < c <= 1`.
        coulomb_ratio: f64,
        /// `z_s` = `stribeck_velocity` (m/s), `z_s > 0`.
        stribeck_velocity: f64,
        /// `δ` = `stribeck_exponent`, `δ > 0` (2 is Gaussian decay).
        stribeck_exponent: f64,
    },
    /// Coulomb plus bounded viscous friction, `f(z) = sign(z)·min(1, c + k·|z|)`.
    CoulombViscous {
        /// `c` = `coulomb_ratio`, the level at zero speed, `0 <= c <= 1`.
        coulomb_ratio: f64,
        /// `k` = `viscous_k` (s/m), the viscous slope, `k >= 0`.
        viscous_k: f64,
    },
}

impl FrictionShape {
    /// A validated Stribeck shape.
    pub fn stribeck(
        coulomb_ratio: f64,
        stribeck_velocity: f64,
        stribeck_exponent: f64,
    ) -> ParamResult<Self> {
        if !(coulomb_ratio.is_finite() && coulomb_ratio > 0.0 && coulomb_ratio <= 1.0) {
            return Err(ParamError::new(
                "coulomb_ratio",
                coulomb_ratio,
                bound!["0 < ", Key("coulomb_ratio"), " <= 1 for the Stribeck shape"],
            ));
        }
        positive("stribeck_velocity", stribeck_velocity)?;
        positive("stribeck_exponent", stribeck_exponent)?;
        Ok(Self::Stribeck {
            coulomb_ratio,
            stribeck_velocity,
            stribeck_exponent,
        })
    }

    /// A validated Coulomb + bounded viscous shape.
    pub fn coulomb_viscous(coulomb_ratio: f64, viscous_k: f64) -> ParamResult<Self> {
        if !(coulomb_ratio.is_finite() && (0.0..=1.0).contains(&coulomb_ratio)) {
            return Err(ParamError::new(
                "coulomb_ratio",
                coulomb_ratio,
                bound![
                    "0 <= ",
                    Key("coulomb_ratio"),
                    " <= 1 for the Coulomb + viscous shape"
                ],
            ));
        }
        non_negative("viscous_k", viscous_k)?;
        Ok(Self::CoulombViscous {
            coulomb_ratio,
            viscous_k,
        })
    }

    /// Re-checks the parameters of a shape built directly from its fields.
    pub fn validate(&self) -> ParamResult<()> {
        match *self {
            Self::Coulomb => Ok(()),
            Self::Stribeck {
                coulomb_ratio,
                stribeck_velocity,
                stribeck_exponent,
            } => Self::stribeck(coulomb_ratio, stribeck_velocity, stribeck_exponent).map(|_| ()),
            Self::CoulombViscous {
                coulomb_ratio,
                viscous_k,
            } => Self::coulomb_viscous(coulomb_ratio, viscous_k).map(|_| ()),
        }
    }

    /// `true` for pure Coulomb friction, whose switching curves and motion
    /// have closed forms.
    pub fn is_coulomb(&self) -> bool {
        matches!(self, Self::Coulomb)
    }

    /// The magnitude `g(w) = |f(w)|` for a speed `w >= 0`; at `w = 0` the
    /// one-sided limit `g(0+)`.
    #[inline]
    pub fn magnitude(&self, speed: f64) -> f64 {
        match *self {
            Self::Coulomb => 1.0,
            Self::Stribeck {
                coulomb_ratio: c,
                stribeck_velocity: zs,
                stribeck_exponent: delta,
            } => {
                let r = speed / zs;
                // δ = 2 is the common case: avoid `powf`.
                let p = if delta == 2.0 { r * r } else { r.powf(delta) };
                c + (1.0 - c) * (-p).exp()
            }
            Self::CoulombViscous {
                coulomb_ratio: c,
                viscous_k: k,
            } => (c + k * speed).min(1.0),
        }
    }

    /// `f(z)`; `0` at `z = 0`, where the shape is set-valued (stiction).
    #[inline]
    pub fn f(&self, z: f64) -> f64 {
        if z > 0.0 {
            self.magnitude(z)
        } else if z < 0.0 {
            -self.magnitude(-z)
        } else {
            0.0
        }
    }

    /// The one-sided limit `f(0+)` (and `f(0−) = −f(0+)`).
    pub fn limit_at_zero(&self) -> f64 {
        self.magnitude(0.0)
    }

    /// Speeds `w > 0` where `g` is not smooth (quadrature breakpoints).
    pub fn kinks(&self) -> Option<f64> {
        match *self {
            Self::CoulombViscous {
                coulomb_ratio: c,
                viscous_k: k,
            } if k > 0.0 && c < 1.0 => Some((1.0 - c) / k),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn coulomb_is_sign() {
        let f = FrictionShape::Coulomb;
        assert_eq!(f.f(2.5), 1.0);
        assert_eq!(f.f(-1e-300), -1.0);
        assert_eq!(f.f(0.0), 0.0);
        assert_eq!(f.limit_at_zero(), 1.0);
    }

    #[test]
    fn stribeck_peak_and_sliding_level() {
        let f = FrictionShape::stribeck(0.4, 0.1, 2.0).unwrap();
        assert!((f.limit_at_zero() - 1.0).abs() < 1e-15);
        // exp(-(1)^2) at z = z_s
        let expected = 0.4 + 0.6 * (-1.0f64).exp();
        assert!((f.f(0.1) - expected).abs() < 1e-15);
        assert!((f.f(10.0) - 0.4).abs() < 1e-15);
        assert!((f.f(-0.1) + expected).abs() < 1e-15);
        // a non-Gaussian exponent goes through powf
        let g = FrictionShape::stribeck(0.4, 0.1, 1.0).unwrap();
        assert!((g.f(0.2) - (0.4 + 0.6 * (-2.0f64).exp())).abs() < 1e-15);
    }

    #[test]
    fn viscous_saturates() {
        let f = FrictionShape::coulomb_viscous(0.5, 2.0).unwrap();
        assert_eq!(f.f(0.1), 0.7);
        assert_eq!(f.f(1.0), 1.0);
        assert_eq!(f.kinks(), Some(0.25));
    }

    #[test]
    fn invalid_parameters_are_named() {
        let e = FrictionShape::stribeck(0.0, 0.1, 2.0).unwrap_err();
        assert_eq!(e.name, "coulomb_ratio");
        let e = FrictionShape::stribeck(0.5, -0.1, 2.0).unwrap_err();
        assert_eq!(e.name, "stribeck_velocity");
        let e = FrictionShape::stribeck(0.5, 0.1, f64::NAN).unwrap_err();
        assert_eq!(e.name, "stribeck_exponent");
        let e = FrictionShape::coulomb_viscous(1.5, 1.0).unwrap_err();
        assert_eq!(e.name, "coulomb_ratio");
        let e = FrictionShape::coulomb_viscous(0.5, -1.0).unwrap_err();
        assert_eq!(e.name, "viscous_k");
    }

    proptest! {
        #[test]
        fn shapes_are_odd_bounded_and_dissipative(
            z in -10.0f64..10.0, c in 0.01f64..1.0, zs in 0.001f64..1.0, d in 0.2f64..4.0, k in 0.0f64..10.0
        ) {
            for f in [
                FrictionShape::Coulomb,
                FrictionShape::stribeck(c, zs, d).unwrap(),
                FrictionShape::coulomb_viscous(c, k).unwrap(),
            ] {
                let v = f.f(z);
                prop_assert!(v.abs() <= 1.0);
                prop_assert!(z * v >= 0.0);
                prop_assert_eq!(f.f(-z), -v);
            }
        }
    }
}
