//! The closed-loop control laws in continuous time (docs/design.md sections 4-5).
//!
//! * [`Structure::BangBang`] — Example 11 [47]: `+1` left of the switching
//!   curve of `ν̂`, `−1` right of it, `0` at the target; with a velocity
//!   limit `b`, [59]: `−1` for `x2 >= b`, `+1` for `x2 <= −b`.
//! * [`Structure::Continuous`] — Example 12 [48]-[49], exactly as the paper
//!   states it: inside the band between the curves of `ν̂` (inner) and
//!   `ν̃ = ν̂ − nu_tilde_offset` (outer) the control is
//!   `σ·(1 − (ν̂ − ν̃)·ρ)`, `ρ` going linearly from 0 on the inner curve to 1 on
//!   the outer one, `σ` the control that moves along the curve; outside the
//!   band it is Example 11's. It jumps at the outer curve.
//! * [`Structure::BoundaryLayer`] — *this project's extension, not in the
//!   paper*: the same band, with the control going linearly from the value
//!   beyond the outer curve to the value beyond the inner one (`−1` to `+1`
//!   on `Q+`), so `u` is continuous everywhere except at the target.
//!
//! The banded laws take the velocity limit as `u = min(law, r(x2))` for
//! `x2 >= 0` (mirrored below), `r = 1` below `b̃`, `−1` above `b`, linear
//! between (docs/design.md section 5).
//!
//! Everything is evaluated in the target frame: `x1 − p_f`, and mirrored so
//! the target velocity is `>= 0` (see [`super::geometry`]).
//!
//! A mass known only to a range ([`Law::with_range`], docs/design.md
//! section 11): the estimate's curves take the `a_max` of the rule
//! ([`LawParams::a_max`]); the parts of a moving target's curve above and
//! below `w_f`, which guarantee the passing speed, and the switching region
//! take the box: `(a−, ν−)` and `(a−, ν+)` for the parts (the heaviest
//! mass), `(a−, ν−)` to `(a+, ν+)` for the region (every mass and level).

use serde::{Deserialize, Serialize};

use super::family::LevelFamily;
use super::geometry::{CurveLevels, Level, Part};
use super::load::AccelRange;
use super::region::{Region, classify};
use crate::bound;
use crate::density::Support;
use crate::error::{Key, ParamError, ParamResult};
use crate::friction::FrictionShape;

/// The closed-loop structures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Structure {
    /// Example 11: bang-bang on the switching curve of `ν̂` [47].
    BangBang,
    /// Example 12: the paper's "continuous" (bob-sled) band law [48]-[49].
    Continuous,
    /// The boundary-layer band law (this project's extension).
    BoundaryLayer,
}

impl Structure {
    /// `true` for the structures with a band between `ν̂` and `ν̃`.
    pub fn is_banded(self) -> bool {
        !matches!(self, Self::BangBang)
    }
}

/// The velocity limit `b` and its ramp start `b̃ <= b` (docs/design.md section 5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VelocityLimit {
    /// `b` (m/s), `> 0`.
    pub b: f64,
    /// `b̃` (m/s), `0 < b̃ <= b`; `b̃ = b` is a hard limit.
    pub b_tilde: f64,
}

impl VelocityLimit {
    /// From the FMU parameters: `velocity_limit` (0 = none) and
    /// `velocity_limit_tilde` (0 = same as `velocity_limit`).
    pub fn from_parameters(b: f64, b_tilde: f64) -> ParamResult<Option<Self>> {
        crate::error::non_negative("velocity_limit", b)?;
        crate::error::non_negative("velocity_limit_tilde", b_tilde)?;
        if b == 0.0 {
            if b_tilde != 0.0 {
                return Err(ParamError::new(
                    "velocity_limit_tilde",
                    b_tilde,
                    bound!["0 when ", Key("velocity_limit"), " = 0 (no limit)"],
                ));
            }
            return Ok(None);
        }
        let b_tilde = if b_tilde == 0.0 { b } else { b_tilde };
        if b_tilde > b {
            return Err(ParamError::new(
                "velocity_limit_tilde",
                b_tilde,
                bound![
                    "0 <= ",
                    Key("velocity_limit_tilde"),
                    " <= ",
                    Key("velocity_limit"),
                    format!(" = {b}")
                ],
            ));
        }
        Ok(Some(Self { b, b_tilde }))
    }

    /// The ramp `r(v)` for a speed `v >= 0`: 1 below `b̃`, −1 at and above `b`.
    #[inline]
    pub fn ramp(&self, v: f64) -> f64 {
        if v >= self.b {
            -1.0
        } else if v <= self.b_tilde {
            1.0
        } else {
            1.0 - 2.0 * (v - self.b_tilde) / (self.b - self.b_tilde)
        }
    }
}

/// Validated settings of a closed-loop law.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LawParams {
    /// Which law.
    pub structure: Structure,
    /// The friction shape the controller assumes.
    pub shape: FrictionShape,
    /// `a_max = force_max / mass` (m/s²) of the estimate's curves: the
    /// told mass's, or the one its rule picks from a mass support
    /// ([`super::decision::Rule::acceleration`]).
    pub a_max: f64,
    /// The support `[ν−, ν+]`.
    pub support: Support,
    /// The estimate `ν̂` from the decision rule (`ν̂3` for a moving target).
    pub nu_hat: f64,
    /// `ν̂ − ν̃ > 0` for the banded structures.
    pub nu_tilde_offset: f64,
    /// The velocity limit, if any.
    pub velocity_limit: Option<VelocityLimit>,
}

/// The levels of the inner (`ν̂`) and outer (`ν̃`) curves of one part.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Band {
    inner: Level,
    outer: Level,
}

/// A closed-loop law with its curves built.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Law {
    params: LawParams,
    /// `ν̂` / `ν̃` (rest targets, and `ν̂3` of moving targets).
    estimate: Band,
    /// `ν̂1 = ν−` / `ν̃1 = ν− − offset` (moving targets, above `w_f`).
    above: Band,
    /// `ν̂2 = ν+` / `ν̃2 = ν+ + offset` (moving targets, below `w_f`).
    below: Band,
    /// The support's extremes, for the region output.
    lowest: Level,
    highest: Level,
    /// The `ν̂` whose curves from a family [`set_estimate`](Self::set_estimate)
    /// put in `estimate` (`None`: the curves built with the law), at the
    /// law's `a_max`: an estimate that did not move needs no new curves.
    #[serde(default)]
    followed: Option<f64>,
    /// The range of `a_max` over the mass support ([`with_range`](Self::with_range)).
    range: AccelRange,
}

/// What the law says at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LawValue {
    /// The control in `[−1, 1]`.
    pub u: f64,
    /// The part of the curve the state's velocity belongs to.
    pub part: Part,
    /// The signed horizontal distance `x1 − X̂(x2)` to the inner switching
    /// curve (m): negative on the `+1` side.
    pub switching: f64,
}

impl Law {
    /// Validates `params` and builds the curves.
    pub fn new(params: LawParams) -> ParamResult<Self> {
        crate::error::acceleration_limit(params.a_max)?;
        params.shape.validate()?;
        let s = params.support;
        if !(params.nu_hat.is_finite() && params.nu_hat > -1.0 && params.nu_hat < 1.0) {
            return Err(ParamError::new(
                "nu_hat",
                params.nu_hat,
                bound!["-1 < ", Key("nu_hat"), " < 1"],
            ));
        }
        let off = if params.structure.is_banded() {
            let off = params.nu_tilde_offset;
            let lowest = params.nu_hat.min(s.nu_min);
            let hi_room = 1.0 - s.nu_max;
            let max_off = (lowest + 1.0).min(hi_room);
            if !(off.is_finite() && off > 0.0 && off < max_off) {
                return Err(ParamError::new(
                    "nu_tilde_offset",
                    off,
                    bound![
                        "0 < ",
                        Key("nu_tilde_offset"),
                        format!(" < {max_off} (so that -1 < nu_tilde = "),
                        Key("nu_hat"),
                        " - offset, and ",
                        Key("nu_max"),
                        " + offset < 1 for moving targets)"
                    ],
                ));
            }
            off
        } else {
            0.0
        };
        let shape = params.shape;
        let a = params.a_max;
        let level = |nu: f64| Level::new(&shape, nu, a);
        let band = |inner: f64, outer: f64| Band {
            inner: level(inner),
            outer: level(outer),
        };
        Ok(Self {
            estimate: band(params.nu_hat, params.nu_hat - off),
            above: band(s.nu_min, s.nu_min - off),
            below: band(s.nu_max, s.nu_max + off),
            lowest: level(s.nu_min),
            highest: level(s.nu_max),
            range: AccelRange::known(a),
            params,
            followed: None,
        })
    }

    /// The law for a mass known only to a range of `a_max`
    /// (docs/design.md section 11), which must contain the estimate's
    /// `a_max`: a moving target's parts above and below `w_f` take the
    /// heaviest mass, the region the whole box. A range of one `a_max`
    /// changes nothing.
    pub fn with_range(mut self, range: AccelRange) -> ParamResult<Self> {
        crate::error::acceleration_limit(range.lo)?;
        crate::error::acceleration_limit(range.hi)?;
        range.check_holds(self.params.a_max)?;
        if range.is_point() {
            return Ok(self);
        }
        let (shape, s) = (self.params.shape, self.params.support);
        let off = self.band_offset();
        let at = |nu: f64, a: f64| Level::new(&shape, nu, a);
        self.above = Band {
            inner: at(s.nu_min, range.lo),
            outer: at(s.nu_min - off, range.lo),
        };
        self.below = Band {
            inner: at(s.nu_max, range.lo),
            outer: at(s.nu_max + off, range.lo),
        };
        self.lowest = at(s.nu_min, range.lo);
        self.highest = at(s.nu_max, range.hi);
        self.range = range;
        Ok(self)
    }

    /// The range of `a_max` over the mass support.
    pub fn range(&self) -> AccelRange {
        self.range
    }

    /// `ν̂ − ν̃` of the banded structures, 0 for bang-bang.
    fn band_offset(&self) -> f64 {
        if self.params.structure.is_banded() {
            self.params.nu_tilde_offset
        } else {
            0.0
        }
    }

    /// Moves the estimate `ν̂` (rest targets, and `ν̂3` of moving targets)
    /// and its band's outer level to `nu_hat`, and their curves' `a_max`
    /// to `a_max` (in the law's range), with the curves of `family` (the
    /// adaptive estimate, docs/design.md sections 9 and 12). Returns
    /// `false`, changing nothing, where the family does not cover the
    /// levels or `nu_hat` is out of `(−1, 1)` with its band.
    pub fn set_estimate(&mut self, family: &LevelFamily, nu_hat: f64, a_max: f64) -> bool {
        debug_assert!(
            self.range.contains(a_max),
            "{a_max} outside {:?}",
            self.range
        );
        let off = self.band_offset();
        if !(nu_hat.abs() < 1.0 && (nu_hat - off) > -1.0) {
            return false;
        }
        if self.followed == Some(nu_hat) && self.params.a_max == a_max {
            return true;
        }
        let Band { inner, outer } = &mut self.estimate;
        if !family.set_levels((inner, nu_hat), (outer, nu_hat - off), a_max) {
            return false;
        }
        self.params.nu_hat = nu_hat;
        self.params.a_max = a_max;
        self.followed = Some(nu_hat);
        true
    }

    /// The settings.
    pub fn params(&self) -> &LawParams {
        &self.params
    }

    /// The inner (`ν̂`) curves for target velocity `w >= 0`.
    pub fn inner(&self, w: f64) -> CurveLevels<'_> {
        if w == 0.0 {
            CurveLevels::uniform(&self.estimate.inner)
        } else {
            CurveLevels {
                above: &self.above.inner,
                below: &self.below.inner,
                reverse: &self.estimate.inner,
            }
        }
    }

    /// The outer (`ν̃`) curves for target velocity `w >= 0`.
    pub fn outer(&self, w: f64) -> CurveLevels<'_> {
        if w == 0.0 {
            CurveLevels::uniform(&self.estimate.outer)
        } else {
            CurveLevels {
                above: &self.above.outer,
                below: &self.below.outer,
                reverse: &self.estimate.outer,
            }
        }
    }

    /// The level the controller's own model uses on `part`: the level of
    /// the inner curve there, so that the curve is the model's trajectory.
    pub fn model_level(&self, part: Part, w: f64) -> f64 {
        let c = self.inner(w);
        match part {
            Part::Above => c.above.nu(),
            Part::Below => c.below.nu(),
            Part::Reverse => c.reverse.nu(),
        }
    }

    /// The `a_max` the controller's own model uses on `part`: that of the
    /// inner curve there (docs/design.md section 11: a moving target's
    /// parts above and below `w_f` take the heaviest mass).
    pub fn model_a_max(&self, part: Part, w: f64) -> f64 {
        let c = self.inner(w);
        match part {
            Part::Above => c.above.a_max(),
            Part::Below => c.below.a_max(),
            Part::Reverse => c.reverse.a_max(),
        }
    }

    /// The `a_max` of a moving target's parts above and below `w_f` (the
    /// estimate's own but for a mass known to a range: the heaviest mass).
    #[inline]
    pub fn moving_a_max(&self) -> f64 {
        self.above.inner.a_max()
    }

    /// The band offset `|ν̂ − ν̃|` on every part (the same on all).
    fn offset(&self) -> f64 {
        self.params.nu_tilde_offset
    }

    /// The control at target-frame state `(x1, x2)`, target velocity
    /// `w >= 0`, *without* the velocity limit. At the target point itself
    /// it is `0` for a rest target and the curve's `σ` otherwise.
    #[inline]
    pub fn unlimited(&self, x1: f64, x2: f64, w: f64) -> LawValue {
        self.unlimited_on(x1, x2, w, self.band(x2, w))
    }

    /// [`unlimited`](Self::unlimited) with the [`band`](Self::band) at
    /// `(x2, w)` given (a caller that has it already: the curves then cost
    /// nothing more).
    #[inline]
    pub fn unlimited_on(&self, x1: f64, x2: f64, w: f64, band: (f64, f64)) -> LawValue {
        let part = Part::of(x2, w);
        let LawValue {
            u: bang,
            part,
            switching,
        } = self.bang_on(x1, x2, w, part, band.0);
        let sigma = part.sigma();
        let inner = x1 - switching;
        let u = match self.params.structure {
            Structure::BangBang => bang,
            Structure::Continuous | Structure::BoundaryLayer => {
                let outer = band.1;
                let (lo, hi) = if inner <= outer {
                    (inner, outer)
                } else {
                    (outer, inner)
                };
                if x1 < lo || x1 > hi || hi == lo {
                    bang
                } else if self.params.structure == Structure::Continuous {
                    // [49]: 1 on the inner curve, 1 − (ν̂ − ν̃) on the outer one.
                    let rho = (x1 - inner) / (outer - inner);
                    sigma * (1.0 - self.offset() * rho)
                } else {
                    // boundary layer: +1 at the left edge, −1 at the right edge
                    1.0 - 2.0 * (x1 - lo) / (hi - lo)
                }
            }
        };
        LawValue { u, part, switching }
    }

    /// The band `(inner, outer)` curve positions at velocity `x2` (equal
    /// for bang-bang).
    #[inline]
    pub fn band(&self, x2: f64, w: f64) -> (f64, f64) {
        let part = Part::of(x2, w);
        let inner = self.inner(w).at(part, x2, w);
        if self.params.structure.is_banded() {
            (inner, self.outer(w).at(part, x2, w))
        } else {
            (inner, inner)
        }
    }

    /// Example 11's bang-bang control on the inner curve, whatever the
    /// structure (no velocity limit).
    #[inline(always)]
    pub fn bang(&self, x1: f64, x2: f64, w: f64) -> LawValue {
        let part = Part::of(x2, w);
        self.bang_on(x1, x2, w, part, self.inner(w).at(part, x2, w))
    }

    /// [`bang`](Self::bang) with the inner curve's position `curve` at `x2`
    /// on `part` given.
    #[inline(always)]
    fn bang_on(&self, x1: f64, x2: f64, w: f64, part: Part, curve: f64) -> LawValue {
        let switching = x1 - curve;
        // Within rounding of the curve the state is on it and moves along it
        // with σ: a switching function of ±1e-16 must not flip the control.
        let on_curve = switching.abs() <= 1e-12 * (1.0 + curve.abs());
        let u = if w == 0.0 && x2 == 0.0 && x1 == 0.0 {
            0.0
        } else if on_curve {
            part.sigma()
        } else if switching < 0.0 {
            1.0
        } else {
            -1.0
        };
        LawValue { u, part, switching }
    }

    /// The control with the velocity limit applied ([59] for bang-bang, the
    /// ramp `r` for the banded laws).
    #[inline]
    pub fn control(&self, x1: f64, x2: f64, w: f64) -> LawValue {
        self.control_on(x1, x2, w, self.band(x2, w))
    }

    /// [`control`](Self::control) with the [`band`](Self::band) at
    /// `(x2, w)` given.
    #[inline]
    pub fn control_on(&self, x1: f64, x2: f64, w: f64, band: (f64, f64)) -> LawValue {
        let mut v = self.unlimited_on(x1, x2, w, band);
        if let Some(lim) = self.params.velocity_limit {
            v.u = self.limit(&lim, v.u, x2);
        }
        v
    }

    /// Applies the velocity limit to a law value at velocity `x2`.
    #[inline]
    pub fn limit(&self, lim: &VelocityLimit, u: f64, x2: f64) -> f64 {
        match self.params.structure {
            Structure::BangBang => {
                if x2 >= lim.b {
                    -1.0
                } else if x2 <= -lim.b {
                    1.0
                } else {
                    u
                }
            }
            _ => {
                if x2 >= 0.0 {
                    u.min(lim.ramp(x2))
                } else {
                    u.max(-lim.ramp(-x2))
                }
            }
        }
    }

    /// The region of a target-frame state for the support `[ν−, ν+]`
    /// (the target itself is decided by the caller).
    #[inline]
    pub fn region(&self, x1: f64, x2: f64, w: f64) -> Region {
        let lo = CurveLevels::uniform(&self.lowest);
        let hi = CurveLevels::uniform(&self.highest);
        classify(&lo, &hi, x1, x2, w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn params(structure: Structure) -> LawParams {
        LawParams {
            structure,
            shape: FrictionShape::Coulomb,
            a_max: 1.0,
            support: Support::new(0.2, 0.4).unwrap(),
            nu_hat: 0.3,
            nu_tilde_offset: 0.1,
            velocity_limit: None,
        }
    }

    #[test]
    fn bang_bang_is_example_11() {
        let law = Law::new(params(Structure::BangBang)).unwrap();
        let k = |x2: f64| x2 * x2 / (2.0 * 1.3);
        // x2 > 0: −1 on and right of K−, +1 left of it [47]
        assert_eq!(law.control(-k(1.0) - 1e-9, 1.0, 0.0).u, 1.0);
        assert_eq!(law.control(-k(1.0) + 1e-9, 1.0, 0.0).u, -1.0);
        assert_eq!(law.control(-k(1.0), 1.0, 0.0).u, -1.0);
        // x2 < 0: +1 on and left of K+
        assert_eq!(law.control(k(1.0), -1.0, 0.0).u, 1.0);
        assert_eq!(law.control(k(1.0) + 1e-9, -1.0, 0.0).u, -1.0);
        assert_eq!(law.control(0.0, 0.0, 0.0).u, 0.0);
        assert_eq!(law.control(-0.1, 0.0, 0.0).u, 1.0);
        assert_eq!(law.control(0.1, 0.0, 0.0).u, -1.0);
    }

    #[test]
    fn continuous_is_example_12_as_stated() {
        let law = Law::new(params(Structure::Continuous)).unwrap();
        // Q+: x2 < 0, band between x2²/(2·1.3) (ν̂) and x2²/(2·1.2) (ν̃)
        let (inner, outer) = (1.0 / 2.6, 1.0 / 2.4);
        assert!((law.control(inner, -1.0, 0.0).u - 1.0).abs() < 1e-15);
        assert!((law.control(outer, -1.0, 0.0).u - 0.9).abs() < 1e-12);
        let mid = 0.5 * (inner + outer);
        assert!((law.control(mid, -1.0, 0.0).u - 0.95).abs() < 1e-12);
        assert_eq!(law.control(outer + 1e-9, -1.0, 0.0).u, -1.0);
        // Q−: the mirror image −z(−x1, −x2)
        assert!((law.control(-mid, 1.0, 0.0).u + 0.95).abs() < 1e-12);
    }

    #[test]
    fn boundary_layer_goes_from_minus_one_to_plus_one() {
        let law = Law::new(params(Structure::BoundaryLayer)).unwrap();
        let (inner, outer) = (1.0 / 2.6, 1.0 / 2.4);
        assert!((law.control(inner, -1.0, 0.0).u - 1.0).abs() < 1e-12);
        assert!((law.control(outer, -1.0, 0.0).u + 1.0).abs() < 1e-12);
        assert!(law.control(0.5 * (inner + outer), -1.0, 0.0).u.abs() < 1e-12);
    }

    #[test]
    fn velocity_limits() {
        let mut p = params(Structure::BangBang);
        p.velocity_limit = VelocityLimit::from_parameters(0.5, 0.0).unwrap();
        let law = Law::new(p).unwrap();
        assert_eq!(law.control(-10.0, 0.5, 0.0).u, -1.0);
        assert_eq!(law.control(-10.0, 0.49, 0.0).u, 1.0);
        assert_eq!(law.control(10.0, -0.5, 0.0).u, 1.0);
        let mut p = params(Structure::BoundaryLayer);
        p.velocity_limit = VelocityLimit::from_parameters(0.5, 0.4).unwrap();
        let law = Law::new(p).unwrap();
        assert!((law.control(-10.0, 0.45, 0.0).u - 0.0).abs() < 1e-12);
        assert!((law.control(10.0, -0.45, 0.0).u - 0.0).abs() < 1e-12);
    }

    #[test]
    fn invalid_settings_are_named() {
        assert_eq!(
            VelocityLimit::from_parameters(0.5, 0.6).unwrap_err().name,
            "velocity_limit_tilde"
        );
        assert_eq!(
            VelocityLimit::from_parameters(-0.5, 0.0).unwrap_err().name,
            "velocity_limit"
        );
        assert_eq!(
            VelocityLimit::from_parameters(0.0, 0.2).unwrap_err().name,
            "velocity_limit_tilde"
        );
        let mut p = params(Structure::Continuous);
        p.nu_tilde_offset = 0.0;
        assert_eq!(Law::new(p.clone()).unwrap_err().name, "nu_tilde_offset");
        p.nu_tilde_offset = 0.7; // nu_max + 0.7 > 1
        assert_eq!(Law::new(p.clone()).unwrap_err().name, "nu_tilde_offset");
        p.nu_tilde_offset = f64::NAN;
        assert_eq!(Law::new(p).unwrap_err().name, "nu_tilde_offset");
    }

    /// One law per structure and limit setting, built once (Stribeck tables).
    fn stribeck_laws() -> &'static Vec<Law> {
        static LAWS: std::sync::OnceLock<Vec<Law>> = std::sync::OnceLock::new();
        LAWS.get_or_init(|| {
            let mut v = Vec::new();
            for structure in [
                Structure::BangBang,
                Structure::Continuous,
                Structure::BoundaryLayer,
            ] {
                for limit in [None, VelocityLimit::from_parameters(1.5, 1.2).unwrap()] {
                    let mut p = params(structure);
                    p.shape = FrictionShape::stribeck(0.6, 0.2, 2.0).unwrap();
                    p.velocity_limit = limit;
                    v.push(Law::new(p).unwrap());
                }
            }
            v
        })
    }

    proptest! {
        /// |u| <= 1 everywhere; the banded laws are continuous inside the band.
        #[test]
        fn bounded_and_continuous_in_band(
            x1 in -2.0f64..2.0, x2 in -2.0f64..2.0, w in 0.0f64..1.0, i in 0usize..6,
        ) {
            let law = &stribeck_laws()[i];
            let structure = law.params().structure;
            let v = law.control(x1, x2, w);
            prop_assert!(v.u.abs() <= 1.0);
            if structure.is_banded() {
                let part = Part::of(x2, w);
                let (i, o) = (law.inner(w).at(part, x2, w), law.outer(w).at(part, x2, w));
                let (lo, hi) = (i.min(o), i.max(o));
                let eps = 1e-9 * (hi - lo);
                if x1 > lo + eps && x1 < hi - eps && Part::of(x2, w) == part {
                    let u2 = law.unlimited(x1 + eps, x2, w).u;
                    let u1 = law.unlimited(x1, x2, w).u;
                    prop_assert!((u2 - u1).abs() < 1e-6, "{} vs {}", u1, u2);
                }
            }
        }
    }
}
