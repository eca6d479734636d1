//! The switching region `Q = Q+ ∪ {0} ∪ Q−` and the sets `R+`, `R−`
//! (Theorem 8, [21]-[24]), for a support `[ν−, ν+]` and a general target.

use serde::{Deserialize, Serialize};

use super::geometry::{CurveLevels, Part};

/// Where a state lies; the integer is the controller FMU's `region` output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Region {
    /// `R−`: right of the switching region; the time-optimal control starts with `−1` [25].
    RMinus = -2,
    /// `Q−`: inside the region, on the `u = −1` side [22].
    QMinus = -1,
    /// The target (within the tolerances).
    Target = 0,
    /// `Q+`: inside the region, on the `u = +1` side [21].
    QPlus = 1,
    /// `R+`: left of the switching region; the time-optimal control starts with `+1` [26].
    RPlus = 2,
}

impl Region {
    /// The FMU's integer code.
    pub fn code(self) -> i32 {
        self as i32
    }

    /// The region of the mirrored state `−x`.
    pub fn mirrored(self) -> Self {
        match self {
            Self::RMinus => Self::RPlus,
            Self::QMinus => Self::QPlus,
            Self::Target => Self::Target,
            Self::QPlus => Self::QMinus,
            Self::RPlus => Self::RMinus,
        }
    }

    /// The first control of the time-optimal manoeuvre from this region
    /// (Theorem 8): `+1` on `R+ ∪ Q+`, `−1` on `R− ∪ Q−`, `0` at the target.
    pub fn time_optimal_sign(self) -> f64 {
        match self {
            Self::RMinus | Self::QMinus => -1.0,
            Self::Target => 0.0,
            Self::QPlus | Self::RPlus => 1.0,
        }
    }
}

/// Classifies the target-frame state `(x1, x2)` (target velocity `w >= 0`)
/// against the curves of the two extreme levels `ν−` and `ν+`. `Q` is the
/// closed band between them on each part [21]-[22]; `R+` is left of it and
/// `R−` right of it [23]-[24]. The target itself is decided by the caller
/// (tolerances).
#[inline(always)]
pub fn classify(lo: &CurveLevels<'_>, hi: &CurveLevels<'_>, x1: f64, x2: f64, w: f64) -> Region {
    let part = Part::of(x2, w);
    let (a, b) = (lo.at(part, x2, w), hi.at(part, x2, w));
    let (left, right) = if a <= b { (a, b) } else { (b, a) };
    if x1 < left {
        Region::RPlus
    } else if x1 > right {
        Region::RMinus
    } else if part.sigma() > 0.0 {
        Region::QPlus
    } else {
        Region::QMinus
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::control::geometry::Level;
    use crate::friction::FrictionShape;
    use proptest::prelude::*;

    proptest! {
        /// The classification agrees with the closed-form Coulomb curves [45]-[46].
        #[test]
        fn agrees_with_the_curves(x1 in -3.0f64..3.0, x2 in -3.0f64..3.0, nlo in -0.5f64..0.3, dn in 0.0f64..0.5) {
            let nhi = nlo + dn;
            let s = FrictionShape::Coulomb;
            let (l, h) = (Level::new(&s, nlo, 1.0), Level::new(&s, nhi, 1.0));
            let r = classify(&CurveLevels::uniform(&l), &CurveLevels::uniform(&h), x1, x2, 0.0);
            let (kp_lo, kp_hi) = (x2 * x2 / (2.0 * (1.0 + nlo)), x2 * x2 / (2.0 * (1.0 + nhi)));
            let expected = if x2 < 0.0 {
                if x1 < kp_hi { Region::RPlus } else if x1 > kp_lo { Region::RMinus } else { Region::QPlus }
            } else if x1 < -kp_lo { Region::RPlus } else if x1 > -kp_hi { Region::RMinus } else { Region::QMinus };
            // skip points within rounding of a boundary
            let near = [kp_lo, kp_hi, -kp_lo, -kp_hi].iter().any(|k| (x1 - k).abs() < 1e-12);
            if !near {
                prop_assert_eq!(r, expected);
            }
        }
    }

    #[test]
    fn mirror_and_signs() {
        assert_eq!(Region::RPlus.mirrored(), Region::RMinus);
        assert_eq!(Region::QMinus.time_optimal_sign(), -1.0);
        assert_eq!(Region::RMinus.code(), -2);
    }
}
