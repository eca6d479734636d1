//! The switching curve through a general target `x_f = (p_f, w_f)`
//! (docs/design.md section 5, paper [60] and Figs. 10-11), in the target frame.
//!
//! Coordinates are relative to the target position, `x1 ← x1 − p_f`, and a
//! target with `w_f < 0` is handled by the mirror image `x → −x` (the caller
//! mirrors), so here `w = w_f >= 0`. The curve has up to three parts:
//!
//! * [`Part::Above`], `x2 > w`, reached with `u = −1`:
//!   `X(x2) = −(D_brake(x2) − D_brake(w))`;
//! * [`Part::Below`], `0 <= x2 <= w` (only for `w > 0`), reached with
//!   `u = +1`: `X(x2) = −(D_drive(w) − D_drive(x2))`;
//! * [`Part::Reverse`], `x2 < 0`, reached with `u = +1`, continuing `Below`
//!   through its crossing `c = X_Below(0)` of the `x1` axis:
//!   `X(x2) = c + D_brake(−x2)`.
//!
//! For a rest target (`w = 0`) `Above` is `K−` and `Reverse` is `K+`
//! [45]-[46]. Each part has its own level: for a rest target both use `ν̂`;
//! for a moving target `Above` uses `ν̂1 = ν−` [39], `Below` `ν̂2 = ν+` [40]
//! and `Reverse` `ν̂3` from the decision rule [44].

use serde::{Deserialize, Serialize};

use super::curves::Distance;
use crate::friction::FrictionShape;

/// One part of the three-part switching curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Part {
    /// `x2 > w`: braking towards the target velocity with `u = −1`.
    Above,
    /// `0 <= x2 <= w`: driving up to the target velocity with `u = +1`.
    Below,
    /// `x2 < 0`: stopping the reverse motion with `u = +1`.
    Reverse,
}

impl Part {
    /// The part that contains velocity `x2` for target velocity `w >= 0`.
    #[inline]
    pub fn of(x2: f64, w: f64) -> Self {
        if x2 < 0.0 {
            Self::Reverse
        } else if x2 > w || w == 0.0 {
            Self::Above
        } else {
            Self::Below
        }
    }

    /// The control `σ` that moves the state along this part of the curve.
    #[inline]
    pub fn sigma(self) -> f64 {
        match self {
            Self::Above => -1.0,
            Self::Below | Self::Reverse => 1.0,
        }
    }
}

/// The braking and driving distance functions of one friction level.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Level {
    nu: f64,
    brake: Distance,
    drive: Distance,
}

impl Level {
    /// The distance functions of level `nu` (`|ν| < 1`).
    pub fn new(shape: &FrictionShape, nu: f64, a_max: f64) -> Self {
        Self {
            nu,
            brake: Distance::new(shape, nu, a_max),
            drive: Distance::new(shape, -nu, a_max),
        }
    }

    /// The distance functions of level `nu` in closed form, where the shape
    /// has one ([`Distance::closed_form`]): for a level that changes every
    /// step.
    pub fn closed_form(shape: &FrictionShape, nu: f64, a_max: f64) -> Option<Self> {
        Some(Self {
            nu,
            brake: Distance::closed_form(shape, nu, a_max)?,
            drive: Distance::closed_form(shape, -nu, a_max)?,
        })
    }

    /// Moves these curves to level `nu` in closed form, in place (the
    /// values of [`closed_form`](Self::closed_form)): `false`, and
    /// unchanged, where the shape has none.
    pub fn set_closed_form(&mut self, shape: &FrictionShape, nu: f64, a_max: f64) -> bool {
        // whether a shape has closed forms does not depend on the level:
        // both succeed or neither (and then nothing changed)
        if !(self.brake.set_closed_form(shape, nu, a_max)
            && self.drive.set_closed_form(shape, -nu, a_max))
        {
            return false;
        }
        self.nu = nu;
        true
    }

    /// A level from its braking (`μ = ν`) and driving (`μ = −ν`) distances.
    pub fn from_distances(nu: f64, brake: Distance, drive: Distance) -> Self {
        debug_assert!(brake.mu() == nu && drive.mu() == -nu);
        Self { nu, brake, drive }
    }

    /// The level `ν`.
    pub fn nu(&self) -> f64 {
        self.nu
    }

    /// The `a_max` of its distance functions (m/s²).
    pub fn a_max(&self) -> f64 {
        self.brake.a_max()
    }

    /// Distance to brake from speed `w` to rest (control against the motion).
    #[inline(always)]
    pub fn brake(&self, w: f64) -> f64 {
        self.brake.at(w)
    }

    /// Distance to drive from rest up to speed `w` (control along the motion).
    #[inline(always)]
    pub fn drive(&self, w: f64) -> f64 {
        self.drive.at(w)
    }
}

/// The levels used by the three parts of one curve.
#[derive(Debug, Clone, Copy)]
pub struct CurveLevels<'a> {
    /// Level of [`Part::Above`].
    pub above: &'a Level,
    /// Level of [`Part::Below`].
    pub below: &'a Level,
    /// Level of [`Part::Reverse`].
    pub reverse: &'a Level,
}

impl CurveLevels<'_> {
    /// One level for all parts.
    pub fn uniform(level: &Level) -> CurveLevels<'_> {
        CurveLevels {
            above: level,
            below: level,
            reverse: level,
        }
    }

    /// The curve position `X(x2)` (target frame) on `part`, target velocity `w >= 0`.
    #[inline(always)]
    pub fn at(&self, part: Part, x2: f64, w: f64) -> f64 {
        match part {
            // D(0) = +0 for every shape, and `d - 0.0` is `d`: a rest target
            // needs no second distance.
            Part::Above if w == 0.0 => -self.above.brake(x2),
            Part::Above => -(self.above.brake(x2) - self.above.brake(w)),
            Part::Below => -(self.below.drive(w) - self.below.drive(x2)),
            Part::Reverse => self.crossing(w) + self.reverse.brake(-x2),
        }
    }

    /// The crossing `c` of the `x1` axis: `X_Below(0) = −D_drive(w)`.
    #[inline(always)]
    pub fn crossing(&self, w: f64) -> f64 {
        if w == 0.0 { 0.0 } else { -self.below.drive(w) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rest_target_reduces_to_k_plus_and_k_minus() {
        let shape = FrictionShape::Coulomb;
        let level = Level::new(&shape, 0.25, 2.0);
        let c = CurveLevels::uniform(&level);
        let x2 = 0.8;
        assert_eq!(Part::of(x2, 0.0), Part::Above);
        assert!((c.at(Part::Above, x2, 0.0) + x2 * x2 / (2.0 * 2.0 * 1.25)).abs() < 1e-15);
        assert!((c.at(Part::Reverse, -x2, 0.0) - x2 * x2 / (2.0 * 2.0 * 1.25)).abs() < 1e-15);
    }

    #[test]
    fn moving_target_curve_is_continuous_and_passes_the_target() {
        let shape = FrictionShape::stribeck(0.6, 0.1, 2.0).unwrap();
        let (lo, hi, mid) = (
            Level::new(&shape, 0.1, 1.0),
            Level::new(&shape, 0.4, 1.0),
            Level::new(&shape, 0.25, 1.0),
        );
        let c = CurveLevels {
            above: &lo,
            below: &hi,
            reverse: &mid,
        };
        let w = 0.5;
        // through the target
        assert_eq!(c.at(Part::Above, w, w), 0.0);
        assert_eq!(c.at(Part::Below, w, w), 0.0);
        // continuous at x2 = 0 and x2 = w
        let eps = 1e-9;
        assert!((c.at(Part::Below, 0.0, w) - c.at(Part::Reverse, -eps, w)).abs() < 1e-8);
        assert!((c.at(Part::Above, w + eps, w) - c.at(Part::Below, w - eps, w)).abs() < 1e-8);
        // Coulomb check of the crossing: driving distance w²/(2a(1−ν2))
        let coul = Level::new(&FrictionShape::Coulomb, 0.4, 1.0);
        let cc = CurveLevels::uniform(&coul);
        assert!((cc.crossing(w) + w * w / (2.0 * 0.6)).abs() < 1e-15);
    }
}
