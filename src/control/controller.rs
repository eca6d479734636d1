//! The sampled-data closed-loop controller (docs/design.md sections 4, 5 and 7).
//!
//! A co-simulation controller sees the state only at communication points
//! and its output is held over the step. This wraps a continuous-time
//! [`Law`] so that it is exact at the step it runs at:
//!
//! * `actuator = on_off`: the law sampled as it is, values −1, 0, +1 only —
//!   the paper's ±1 actuator of Examples 10-11, with its chattering on
//!   sliding trajectories (Fig. 5).
//! * `actuator = proportional` (any `u` in `[−1, 1]`): the controller
//!   predicts the step with its own model ([`Model`]: `ν̂`, the assumed
//!   shape, `a_max`).
//!   - Bang-bang: when the law would switch inside the step, the output is
//!     the duty cycle that makes the model end the step exactly on the
//!     switching surface it was heading for (the switching curve, or the
//!     velocity limit `|x2| = b`), so the switch lands where it should and
//!     the following steps run along the curve with the held `σ`. A
//!     sliding estimate `ν̂ < ν` thereby shows as a fractional control
//!     instead of chattering.
//!   - Banded laws: the step average of the continuous law along the
//!     model's trajectory (midpoint rule, with the midpoint state to the
//!     rule's own order: see [`Model::midpoint`]).
//!   - Arrival: in the step where the model can bring the velocity to the
//!     target velocity and the position within `position_tolerance` of the
//!     target, it outputs the control that does exactly that.
//!   - Terminal mode: once inside the tolerances the target is `reached`
//!     (latched until the target changes); a rest target is held by
//!     nulling the remaining velocity in one step, then `u = 0`, which
//!     stiction holds — with no friction at all too; a moving target is
//!     followed with the friction-compensating cruise control `ν̂·f(w_f)`
//!     plus a one-step velocity correction.
//!
//! Evaluation is pure ([`ClosedLoop::evaluate`]: the FMU calls it whenever
//! outputs are read, so a master that sets inputs and reads outputs gets no
//! extra delay); the memory (latch, switch counter) changes only in
//! [`ClosedLoop::commit`], once per communication step.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::adaptive::{Adaptive, AdaptiveMemory};
use super::family::LevelFamily;
use super::geometry::Part;
pub use super::inputs::Inputs;
use super::law::{Law, LawParams, LawValue, Structure};
use super::load::AccelRange;
use super::model::Model;
use super::posterior::{Estimator, LoadSummary, Summary};
use super::region::Region;
use crate::bound;
use crate::error::{Key, ParamError, ParamResult, positive};
use crate::numerics::root::brent_with;

/// What the actuator can produce.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Actuator {
    /// Any `u ∈ [−1, 1]`.
    Proportional,
    /// Only −1, 0, +1.
    OnOff,
}

/// Validated settings of the sampled controller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ControllerParams {
    /// The law and its model data.
    pub law: LawParams,
    /// The actuator.
    pub actuator: Actuator,
    /// `position_tolerance` (m), `> 0`.
    pub position_tolerance: f64,
    /// `velocity_tolerance` (m/s), `> 0`.
    pub velocity_tolerance: f64,
}

/// What the controller does in a step (for logging and tests).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// The law, held for the step.
    Law,
    /// A switch inside the step, honoured by the duty cycle.
    Switch,
    /// The step reaches the target.
    Arrive,
    /// Holding a reached rest target.
    Hold,
    /// Cruising after a reached moving target.
    Cruise,
    /// No force while a lagged drive's force decays and the body stops
    /// (the drive chain, docs/design.md section 10).
    Release,
}

/// The controller's answer at one communication point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Decision {
    /// The control `u ∈ [−1, 1]`.
    pub u: f64,
    /// The region of the state (`Target` once reached).
    pub region: Region,
    /// `true` once the target has been reached (latched).
    pub reached: bool,
    /// The number of sign changes of `u` including this one.
    pub switch_count: u64,
    /// What the step does.
    pub mode: Mode,
}

/// A rest target held long enough ignores a fitted velocity within this
/// many of its standard errors (the adaptive estimate on noisy
/// readings): a reading beyond 3σ comes every 370 steps, beyond 5σ about
/// once in 3.5 million.
const HELD: f64 = 5.0;

/// The sign of `u` for the sign-change count: values below `1e-12` (the
/// rounding residue of nulling a velocity, for instance) count as zero.
fn sign_of(u: f64) -> f64 {
    if u > 1e-12 {
        1.0
    } else if u < -1e-12 {
        -1.0
    } else {
        0.0
    }
}

/// `x.is_finite()` as one comparison, `|x| <= f64::MAX`: every evaluation
/// checks its inputs, and `is_finite` (and `|x| < inf`, which the compiler
/// turns into it) becomes a test of the exponent bits of about ten
/// instructions.
#[inline(always)]
fn finite(x: f64) -> bool {
    x.abs() <= f64::MAX
}

/// An input the controller cannot act on.
#[derive(Debug, Clone, PartialEq)]
pub struct InputError(pub ParamError);

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl std::error::Error for InputError {}

/// The target that was reached.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Latch {
    position: f64,
    velocity: f64,
    time: f64,
}

/// The sampled-data closed-loop controller (Examples 11-12, the boundary
/// layer, with velocity limit and general target). Cheap to clone: the
/// law's curves are shared.
#[derive(Debug, Clone, PartialEq)]
pub struct ClosedLoop {
    law: Arc<Law>,
    actuator: Actuator,
    position_tolerance: f64,
    velocity_tolerance: f64,
    latch: Option<Latch>,
    last_sign: f64,
    switch_count: u64,
    /// The adaptive estimate (docs/design.md section 9), if any.
    adaptive: Option<Box<Adaptive>>,
    /// Behind a drive chain ([`set_behind_chain`](Self::set_behind_chain)).
    behind_chain: bool,
}

/// The memory of a [`ClosedLoop`] ([`ClosedLoop::memory`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Memory {
    latch: Option<Latch>,
    last_sign: f64,
    switch_count: u64,
    /// What the adaptive estimate learned, if adapting.
    adaptive: Option<AdaptiveMemory>,
}

/// The state in the target frame, mirrored so that `w >= 0`.
#[derive(Debug, Clone, Copy)]
struct Frame {
    m: f64,
    x1: f64,
    x2: f64,
    w: f64,
    /// The standard error of the fitted velocity `x2` (0 without adaptation).
    se: f64,
}

impl ClosedLoop {
    /// Validates the settings and builds the curves.
    pub fn new(params: ControllerParams) -> ParamResult<Self> {
        positive("position_tolerance", params.position_tolerance)?;
        positive("velocity_tolerance", params.velocity_tolerance)?;
        if params.actuator == Actuator::OnOff && params.law.structure != Structure::BangBang {
            return Err(ParamError::new(
                "actuator",
                "on_off",
                "proportional for closed_loop_continuous and closed_loop_boundary_layer \
                 (their control takes every value in [-1, 1])",
            ));
        }
        Ok(Self {
            law: Arc::new(Law::new(params.law)?),
            actuator: params.actuator,
            position_tolerance: params.position_tolerance,
            velocity_tolerance: params.velocity_tolerance,
            latch: None,
            last_sign: 0.0,
            switch_count: 0,
            adaptive: None,
            behind_chain: false,
        })
    }

    /// The closed loop for a mass known only to the range `range` of
    /// `a_max` (docs/design.md section 11), which holds the law's `a_max`
    /// (the one its rule picks, [`super::decision::Rule::acceleration`]):
    /// the region and a moving target's parts above and below `w_f` take
    /// the box ([`Law::with_range`]). Give the adaptive estimate the same
    /// range ([`Estimator::with_mass_range`]).
    pub fn with_mass_range(mut self, range: AccelRange) -> ParamResult<Self> {
        let law = (*self.law).clone().with_range(range)?;
        self.law = Arc::new(law);
        Ok(self)
    }

    /// The closed loop with the adaptive estimate (docs/design.md section
    /// 9): `ν̂` then follows the posterior of the level, its curves from a
    /// [`LevelFamily`] over the support (and the band's outer levels); with
    /// a mass known to a range ([`with_mass_range`](Self::with_mass_range))
    /// the curves' `a_max` follows the posterior of the pair.
    pub fn with_adaptation(mut self, estimator: Estimator) -> ParamResult<Self> {
        let p = self.law.params();
        let off = if p.structure.is_banded() {
            p.nu_tilde_offset
        } else {
            0.0
        };
        let s = p.support;
        let family = LevelFamily::new(&p.shape, p.a_max, s.nu_min - off, s.nu_max);
        let adaptive = Adaptive::new(estimator, family);
        let (nu_hat, a_hat) = (adaptive.summary().nu_hat, adaptive.load().a_hat);
        if !Arc::make_mut(&mut self.law).set_estimate(adaptive.family(), nu_hat, a_hat) {
            return Err(ParamError::new(
                "adaptation",
                "posterior",
                "a support and band inside (-1, 1)",
            ));
        }
        self.adaptive = Some(Box::new(adaptive));
        Ok(self)
    }

    /// Puts the closed loop behind a drive chain (docs/design.md section
    /// 10): its inputs are the chain's estimate, and the adaptive estimate,
    /// if any, no longer fits the inputs but learns from the readings the
    /// chain gives it ([`commit_behind_chain`](Self::commit_behind_chain)).
    pub(crate) fn set_behind_chain(&mut self) {
        self.behind_chain = true;
    }

    /// Forgets what the adaptive estimate learned, if adapting (the
    /// evidence was read through a drive chain's model that turned out
    /// wrong).
    pub(crate) fn forget_evidence(&mut self) {
        if let Some(a) = self.adaptive.as_deref_mut() {
            a.forget();
            let (nu_hat, a_hat) = (a.summary().nu_hat, a.load().a_hat);
            Arc::make_mut(&mut self.law).set_estimate(a.family(), nu_hat, a_hat);
        }
    }

    /// The adaptive estimate's posterior summary, if adapting.
    pub fn posterior(&self) -> Option<&Summary> {
        self.adaptive.as_deref().map(Adaptive::summary)
    }

    /// What the adaptive estimate says of the mass, if adapting
    /// (docs/design.md section 11).
    pub fn load(&self) -> Option<&LoadSummary> {
        self.adaptive.as_deref().map(Adaptive::load)
    }

    /// The law.
    pub fn law(&self) -> &Law {
        &self.law
    }

    /// The estimate `ν̂` in use.
    pub fn nu_hat(&self) -> f64 {
        self.law.params().nu_hat
    }

    /// `(position_tolerance, velocity_tolerance)`.
    pub fn tolerances(&self) -> (f64, f64) {
        (self.position_tolerance, self.velocity_tolerance)
    }

    /// The number of committed sign changes of `u`.
    pub fn switch_count(&self) -> u64 {
        self.switch_count
    }

    /// `true` while a reached target is latched.
    pub fn has_reached(&self) -> bool {
        self.latch.is_some()
    }

    /// The memory: what the loop remembers from its committed steps (the
    /// latch, the last sign, the counter), all of its state that the
    /// parameters do not determine.
    pub fn memory(&self) -> Memory {
        Memory {
            latch: self.latch,
            last_sign: self.last_sign,
            switch_count: self.switch_count,
            adaptive: self.adaptive.as_deref().map(Adaptive::memory),
        }
    }

    /// Puts back a [`memory`](Self::memory) taken from a loop built with the
    /// same parameters: this one then continues as that one would.
    pub fn restore(&mut self, memory: Memory) {
        self.latch = memory.latch;
        self.last_sign = memory.last_sign;
        self.switch_count = memory.switch_count;
        if let (Some(a), Some(m)) = (self.adaptive.as_deref_mut(), memory.adaptive) {
            a.restore(m);
            let (nu_hat, a_hat) = (a.summary().nu_hat, a.load().a_hat);
            Arc::make_mut(&mut self.law).set_estimate(a.family(), nu_hat, a_hat);
        }
    }

    /// Forgets the latch and the counter (a new manoeuvre).
    pub fn reset(&mut self) {
        self.latch = None;
        self.last_sign = 0.0;
        self.switch_count = 0;
    }

    /// Every input finite, else an error naming the first that is not.
    #[inline]
    pub(crate) fn check(inputs: &Inputs) -> Result<(), InputError> {
        let Inputs {
            position,
            velocity,
            target_position,
            target_velocity,
        } = *inputs;
        if finite(position)
            && finite(velocity)
            && finite(target_position)
            && finite(target_velocity)
        {
            return Ok(());
        }
        Self::not_finite(inputs)
    }

    /// The error of [`check`](Self::check), naming the first input that is
    /// not finite.
    #[cold]
    fn not_finite(inputs: &Inputs) -> Result<(), InputError> {
        for (name, v) in [
            ("position", inputs.position),
            ("velocity", inputs.velocity),
            ("target_position", inputs.target_position),
            ("target_velocity", inputs.target_velocity),
        ] {
            if !v.is_finite() {
                return Err(InputError(ParamError::new(name, v, "a finite number")));
            }
        }
        Ok(())
    }

    #[inline(always)]
    fn frame(&self, inp: &Inputs) -> Result<Frame, InputError> {
        self.frame_with(inp, 0.0)
    }

    #[inline(always)]
    fn frame_with(&self, inp: &Inputs, se: f64) -> Result<Frame, InputError> {
        Self::check(inp)?;
        if let Some(lim) = self.law.params().velocity_limit
            && inp.target_velocity.abs() >= lim.b
        {
            return Err(InputError(ParamError::new(
                "target_velocity",
                inp.target_velocity,
                bound![
                    "|",
                    Key("target_velocity"),
                    "| < ",
                    Key("velocity_limit"),
                    format!(" = {}", lim.b)
                ],
            )));
        }
        Ok(Frame {
            se,
            ..Self::frame_of(inp)
        })
    }

    /// The target frame of `inp` without the checks.
    #[inline(always)]
    fn frame_of(inp: &Inputs) -> Frame {
        let m = if inp.target_velocity < 0.0 { -1.0 } else { 1.0 };
        Frame {
            m,
            x1: m * (inp.position - inp.target_position),
            x2: m * inp.velocity,
            w: m * inp.target_velocity,
            se: 0.0,
        }
    }

    /// `true` when the latch belongs to this target: the same target
    /// velocity, and the same target position or one that moved with it.
    fn latched(&self, time: f64, inp: &Inputs) -> bool {
        let (p, w) = (inp.target_position, inp.target_velocity);
        self.latch.is_some_and(|l| {
            l.velocity == w
                && (l.position == p
                    || (p - (l.position + l.velocity * (time - l.time))).abs()
                        <= self.position_tolerance)
        })
    }

    /// The controller's model for target velocity `w >= 0` (frame).
    fn model(&self, w: f64) -> Model {
        let p = self.law.params();
        let inner = self.law.inner(w);
        Model {
            a_max: p.a_max,
            // a moving target's parts above and below w_f: their curves'
            // a_max (Law::model_a_max)
            a_moving: self.law.moving_a_max(),
            shape: p.shape,
            // the levels of the inner curve's parts (Law::model_level)
            levels: [inner.reverse.nu(), inner.below.nu(), inner.above.nu()],
            w,
        }
    }

    /// The control at time `time` for `inputs`, with sampling period `h`
    /// (`None` before the first step when no `sample_period` is given: the
    /// continuous-time law is output). Pure: call it as often as needed.
    pub fn evaluate(
        &self,
        time: f64,
        inputs: &Inputs,
        h: Option<f64>,
    ) -> Result<Decision, InputError> {
        // adapting: the law sees the model-fitted velocity (behind a drive
        // chain the inputs are the chain's estimate already)
        let fitted;
        let (inputs, se) = match &self.adaptive {
            Some(a) if !self.behind_chain => {
                fitted = Self::fit(a, time, inputs)?;
                (&fitted.0, fitted.1)
            }
            _ => (inputs, 0.0),
        };
        let f = self.frame_with(inputs, se)?;
        let in_box =
            f.x1.abs() <= self.position_tolerance && (f.x2 - f.w).abs() <= self.velocity_tolerance;
        let mut latched = self.latched(time, inputs);
        // A held rest target that was pushed well out of the tolerances is
        // controlled again (hysteresis of a factor 2).
        // Held long enough for friction to have stopped what the latch
        // allowed, a fitted velocity within its noise (the adaptive
        // estimate on noisy readings: `se` is 0 otherwise) is a resting
        // body's.
        let noise = if latched && f.se > 0.0 && self.at_rest_since_latch(time) {
            HELD * f.se
        } else {
            0.0
        };
        if latched
            && f.w == 0.0
            && (f.x1.abs() > 2.0 * self.position_tolerance
                || f.x2.abs() > (2.0 * self.velocity_tolerance).max(noise))
        {
            latched = false;
        }
        let h = h.filter(|h| *h > 0.0 && finite(*h));
        let (u, mode, region) = if latched || in_box {
            let (u, mode) = if latched && f.x2.abs() <= noise {
                (0.0, Mode::Hold)
            } else {
                self.terminal(&f, h)
            };
            (u, mode, Region::Target)
        } else {
            match (self.actuator, h) {
                (Actuator::OnOff, _) | (Actuator::Proportional, None) => {
                    let u = self.law.control(f.x1, f.x2, f.w).u;
                    (u, Mode::Law, self.region_of(&f))
                }
                (Actuator::Proportional, Some(h)) => {
                    let (u, mode) = self.proportional(&f, h);
                    (u, mode, self.region_of(&f))
                }
            }
        };
        Ok(self.decision(f.m * u, region, latched || in_box, mode))
    }

    /// `true` when the latch is old enough for friction at the support's
    /// lowest level to have stopped a body latched at up to twice the
    /// velocity tolerance, with no force (never without friction).
    #[cold]
    fn at_rest_since_latch(&self, time: f64) -> bool {
        let p = self.law.params();
        // the heaviest mass of the support: the weakest friction stop
        let stop = self.law.range().lo * p.support.nu_min * p.shape.limit_at_zero();
        self.latch
            .is_some_and(|l| stop > 0.0 && time - l.time > 2.0 * self.velocity_tolerance / stop)
    }

    /// The region of a frame state for the support (mirrored back).
    #[inline(always)]
    fn region_of(&self, f: &Frame) -> Region {
        Self::mirrored(f, self.law.region(f.x1, f.x2, f.w))
    }

    /// A region of the frame, mirrored back.
    #[inline(always)]
    fn mirrored(f: &Frame, r: Region) -> Region {
        if f.m < 0.0 { r.mirrored() } else { r }
    }

    /// The decision for a control `u` chosen elsewhere (the open-loop
    /// structures): region, `reached` and the sign-change count of `u`.
    pub fn observe(&self, time: f64, inputs: &Inputs, u: f64) -> Result<Decision, InputError> {
        let f = self.frame(inputs)?;
        let in_box =
            f.x1.abs() <= self.position_tolerance && (f.x2 - f.w).abs() <= self.velocity_tolerance;
        let reached = in_box || self.latched(time, inputs);
        let region = if reached {
            Region::Target
        } else {
            self.region_of(&f)
        };
        Ok(self.decision(u, region, reached, Mode::Law))
    }

    /// The decision for a command `u` a drive chain's law chose for the
    /// state `inputs` (its region, and the sign-change count of `u`).
    pub(crate) fn decided(
        &self,
        inputs: &Inputs,
        u: f64,
        reached: bool,
        mode: Mode,
    ) -> Result<Decision, InputError> {
        let f = self.frame(inputs)?;
        let region = if reached {
            Region::Target
        } else {
            self.region_of(&f)
        };
        Ok(self.decision(u, region, reached, mode))
    }

    /// The actuator.
    pub fn actuator(&self) -> Actuator {
        self.actuator
    }

    fn decision(&self, u: f64, region: Region, reached: bool, mode: Mode) -> Decision {
        // A sign change: `sign_of(u)` and the last sign (−1, 0 or +1) both
        // non-zero and opposite, which is one product: `|u| > 1e-12` with
        // the sign opposite to a non-zero last sign.
        let switched = u * self.last_sign < -1e-12;
        Decision {
            u,
            region,
            reached,
            switch_count: self.switch_count + u64::from(switched),
            mode,
        }
    }

    /// Makes `decision` (evaluated at `time` for `inputs`) the memory of
    /// this communication point: the latch and the sign-change counter.
    #[inline]
    pub fn commit(&mut self, time: f64, inputs: &Inputs, decision: &Decision) {
        if self.adaptive.is_some() {
            self.learn(time, inputs, None, decision.u, inputs);
        }
        self.commit_decision(time, inputs, decision);
    }

    /// [`commit`](Self::commit) behind a drive chain: the decision was made
    /// for the chain's estimate `fed` at `time`,
    /// and the adaptive estimate, if any, learns from the `readings` taken
    /// at `read_at` (none without a velocity sensor), with `impulse` = `∫F dt` of the force that reached the
    /// body since the last readings (`fed` gives the frame of its braking
    /// latch and horizon).
    pub(crate) fn commit_behind_chain(
        &mut self,
        time: f64,
        fed: &Inputs,
        decision: &Decision,
        read_at: f64,
        readings: Option<&Inputs>,
        impulse: f64,
    ) {
        if let Some(readings) = readings.filter(|_| self.adaptive.is_some()) {
            self.learn(read_at, readings, Some(impulse), decision.u, fed);
        }
        self.commit_decision(time, fed, decision);
    }

    /// The latch and the sign-change counter of a committed decision.
    #[inline(always)]
    fn commit_decision(&mut self, time: f64, inputs: &Inputs, decision: &Decision) {
        self.switch_count = decision.switch_count;
        let sign = sign_of(decision.u);
        if sign != 0.0 {
            self.last_sign = sign;
        }
        if decision.reached {
            if !self.latched(time, inputs) {
                self.latch = Some(Latch {
                    position: inputs.target_position,
                    velocity: inputs.target_velocity,
                    time,
                });
            }
        } else {
            self.latch = None;
        }
    }

    /// The inputs with the model-fitted velocity and its standard error
    /// (adapting; out of line, so that the loop without adaptation keeps
    /// nothing for it).
    #[inline(never)]
    fn fit(a: &Adaptive, time: f64, inputs: &Inputs) -> Result<(Inputs, f64), InputError> {
        Self::check(inputs)?;
        Ok(a.fitted(time, inputs))
    }

    /// Adds the step's reading and control to the adaptive estimate and
    /// moves the law's estimate to the new `ν̂` (out of line, as [`fit`](Self::fit)).
    /// `frame`: the state of the braking latch and horizon (the readings'
    /// own, or a drive chain's estimate).
    #[inline(never)]
    fn learn(&mut self, time: f64, inputs: &Inputs, impulse: Option<f64>, u: f64, frame: &Inputs) {
        let Some(a) = self.adaptive.as_deref_mut() else {
            return;
        };
        let f = Self::frame_of(frame);
        let a_max = self.law.params().a_max;
        let (nu_hat, a_hat) = a.commit(time, inputs, impulse, u, (f.x1, f.x2, f.w), a_max);
        // copies the law only while an FMU state shares it
        Arc::make_mut(&mut self.law).set_estimate(a.family(), nu_hat, a_hat);
    }

    /// The terminal mode: hold a rest target, cruise with a moving one.
    fn terminal(&self, f: &Frame, h: Option<f64>) -> (f64, Mode) {
        // Holding and cruising use the one estimate ν̂ (docs/design.md section 5:
        // `ν̂·f(w_f)`): the part levels ν̂1 < ν̂2 on either side of w_f would
        // make the velocity correction alternate every step.
        let model = || Model {
            levels: [self.nu_hat(); 3],
            a_moving: self.law.params().a_max,
            ..self.model(f.w)
        };
        let mode = if f.w == 0.0 { Mode::Hold } else { Mode::Cruise };
        let u = match (self.actuator, h) {
            (Actuator::OnOff, _) => {
                if f.w == 0.0 {
                    0.0
                } else if f.x2 < f.w {
                    1.0
                } else {
                    0.0
                }
            }
            (Actuator::Proportional, None) => {
                if f.w == 0.0 {
                    0.0
                } else {
                    model().velocity_control(f.w, f.w, 1.0)
                }
            }
            (Actuator::Proportional, Some(h)) => {
                // A rest target: once friction alone stops the body within
                // the step, u = 0 and stiction holds it; else null the
                // velocity in one step.
                if f.w == 0.0 && (f.x2 == 0.0 || model().advance((f.x1, f.x2), 0.0, h).1 == 0.0) {
                    0.0
                } else {
                    model().velocity_control(f.x2, f.w, h)
                }
            }
        };
        (u.clamp(-1.0, 1.0), mode)
    }

    /// The proportional actuator's step (not yet at the target). The
    /// model ([`model`](Self::model)) is built where a prediction is made:
    /// most steps make none.
    fn proportional(&self, f: &Frame, h: f64) -> (f64, Mode) {
        if let Some(u) = self.arrival(f, h) {
            return (u, Mode::Arrive);
        }
        let (u, mode) = match self.law.params().structure {
            Structure::BangBang => self.bang_bang_step(f, h),
            Structure::Continuous | Structure::BoundaryLayer => {
                // Where the band is thinner than one step's travel (near the
                // target) the sampling cannot resolve it: the banded law then
                // acts as the bang-bang law on its inner curve.
                let (inner, outer) = self.law.band(f.x2, f.w);
                let travel = f.x2.abs() * h + self.law.params().a_max * h * h;
                if (outer - inner).abs() < 2.0 * travel {
                    let (u, mode) = self.bang_bang_step(f, h);
                    // the soft velocity limit still applies (docs/design.md section 5)
                    let u = match self.law.params().velocity_limit {
                        Some(lim) => self.law.limit(&lim, u, f.x2),
                        None => u,
                    };
                    (u, mode)
                } else {
                    // the law with its velocity ramp, averaged over the step
                    let u0 = self.law.control_on(f.x1, f.x2, f.w, (inner, outer)).u;
                    let mid = self.model(f.w).midpoint((f.x1, f.x2), u0, 0.5 * h);
                    (self.law.control(mid.0, mid.1, f.w).u, Mode::Law)
                }
            }
        };
        let (u, mode) = self.velocity_cap(f, h, u, mode);
        match &self.adaptive {
            Some(a) => (
                a.guard(&self.model(f.w), (f.x1, f.x2), f.w, f.se, h, u)
                    .clamp(-1.0, 1.0),
                mode,
            ),
            None => (u, mode),
        }
    }

    /// The control that makes this step end at the target velocity with the
    /// position within tolerance, when the actuator allows it.
    fn arrival(&self, f: &Frame, h: f64) -> Option<f64> {
        let p = self.law.params();
        let dv = (f.w - f.x2).abs();
        // cheap pre-check: the velocity change must fit in one step
        if dv > 2.0 * p.a_max * h {
            return None;
        }
        let model = self.model(f.w);
        let u = model.velocity_control(f.x2, f.w, h);
        if u.is_nan() || u.abs() > 1.0 {
            return None;
        }
        let (x1, _) = model.advance((f.x1, f.x2), u, h);
        (x1.abs() <= self.position_tolerance).then_some(u)
    }

    /// Bang-bang with the duty cycle that lands on the switching curve.
    #[inline(always)]
    fn bang_bang_step(&self, f: &Frame, h: f64) -> (f64, Mode) {
        let v0 = self.law.bang(f.x1, f.x2, f.w);
        let u0 = v0.u;
        if u0 == 0.0 {
            return (0.0, Mode::Law);
        }
        // Just right of part 2 of a moving target's curve (too close to
        // reach w_f with the level ν̂2 = ν+) the law says: go back round.
        // When the true level is ν+ itself any rounding puts the state
        // there, and no control can bring it back. A shift of the curve
        // that only costs a velocity error at the target within half the
        // velocity tolerance is accepted instead: full +1 along the curve.
        if v0.part == Part::Below && v0.switching > 0.0 {
            let below = self.law.inner(f.w).below;
            let v_low = (f.w - 0.5 * self.velocity_tolerance).max(0.0);
            if v0.switching <= below.drive(f.w) - below.drive(v_low) {
                return (1.0, Mode::Law);
            }
        }
        if f.x2 == 0.0 {
            // At rest a duty cycle is no use: one that the true friction
            // holds (it may exceed the model's) would keep the body at rest
            // for ever.
            return (u0, Mode::Law);
        }
        let a_max = self.law.params().a_max;
        if Self::along_curve(f, &v0, a_max, h) {
            return (u0, Mode::Law);
        }
        let model = self.model(f.w);
        let nu_max = model.levels.iter().fold(0.0f64, |m, l| m.max(l.abs()));
        if Self::no_switch_within(f, &v0, (model.a_smallest(), a_max), nu_max, h) {
            return (u0, Mode::Law);
        }
        self.switch_within(f, &model, h, &v0)
    }

    /// `true` when the law's control `v0.u` at `f` is the control `σ` that
    /// moves along the curve's part and no control can take the velocity
    /// off that part within the step `h`: then the law holds for the whole
    /// step and the end-of-step prediction need not be made.
    ///
    /// The part is a trajectory of the model under `σ` (the model uses the
    /// part's level), and the model's velocity equation does not involve
    /// `x1`, so its trajectory under `σ` from `f` is the part shifted by the
    /// switching function `x1 − X(x2)`, which therefore keeps its value and
    /// sign through the step. The part cannot change: the velocity moves by
    /// less than `3·a_max·h` (see [`no_switch_within`](Self::no_switch_within)),
    /// and is farther than that from `0` and from `w`.
    #[inline(always)]
    fn along_curve(f: &Frame, v0: &LawValue, a_max: f64, h: f64) -> bool {
        let dv = 3.0 * a_max * h;
        v0.u == v0.part.sigma() && f.x2.abs() > dv && (f.x2 - f.w).abs() > dv
    }

    /// The rest of [`bang_bang_step`](Self::bang_bang_step), near the
    /// switching curve: the prediction of the step, and the duty cycle when
    /// the law switches inside it.
    #[inline(never)]
    fn switch_within(&self, f: &Frame, model: &Model, h: f64, v0: &LawValue) -> (f64, Mode) {
        let u0 = v0.u;
        let end = model.advance((f.x1, f.x2), u0, h);
        let ve = self.law.bang(end.0, end.1, f.w);
        if ve.u == u0 {
            return (u0, Mode::Law);
        }
        // The switch happens inside the step: find the duty cycle whose end
        // state lies on the switching curve (the switching function rises
        // with u).
        let g = |u: f64| {
            let e = model.advance((f.x1, f.x2), u, h);
            self.law.bang(e.0, e.1, f.w).switching
        };
        let (ga, gb) = (g(-1.0), g(1.0));
        if ga <= 0.0 && gb >= 0.0 {
            // u to 1e-12: far below any actuator's resolution
            let tol = 1e-12;
            let mut gg = g;
            if let Ok(u) = brent_with(&mut gg, -1.0, 1.0, ga, gb, tol, 100) {
                return (u, Mode::Switch);
            }
        }
        // Not landable (for instance a transversal crossing): the step
        // average of the switched control, with the crossing located by
        // bisection on the model.
        let (mut lo, mut hi) = (0.0, h);
        let s0 = v0.switching.signum();
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            let e = model.advance((f.x1, f.x2), u0, mid);
            if self.law.bang(e.0, e.1, f.w).switching.signum() == s0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let tau = 0.5 * (lo + hi);
        ((u0 * tau + ve.u * (h - tau)) / h, Mode::Switch)
    }

    /// `true` when the state `f`, where the law says `v0`, is too far from
    /// the switching curve for any control to bring the model onto it, or
    /// onto another part of it, within a step `h`: then the end-of-step
    /// prediction would find the law unchanged and need not be made. `nu`:
    /// the largest `|ν|` of the model's levels.
    ///
    /// The model's acceleration is at most `a_max·(1 + |ν|) < 3·a_max`
    /// (Runge–Kutta combines values within that bound too), so over the step
    /// the velocity moves by less than `dv = 3·a_max·h`, the position by less
    /// than `(|x2| + dv)·h`, and the curve, whose slope is
    /// `|dX/dx2| = |x2| / (a_max·(1 ± ν·g)) <= (|x2| + dv) / (a_min·(1 − |ν|))`
    /// there, by less than that slope times `dv`. Twice the sum, plus room
    /// for rounding, separates the state from the curve. `(a_min, a_max)`:
    /// the smallest and largest `a_max` of the model's parts.
    #[inline(always)]
    fn no_switch_within(f: &Frame, v0: &LawValue, a: (f64, f64), nu: f64, h: f64) -> bool {
        let (a_min, a_max) = a;
        let dv = 3.0 * a_max * h;
        let speed = f.x2.abs() + dv;
        // the part cannot change: no velocity within dv of 0 or of w
        if f.x2.abs() <= dv || (f.x2 - f.w).abs() <= dv {
            return false;
        }
        let travel = speed * h;
        let shift = speed * dv / (a_min * (1.0 - nu));
        let curve = f.x1 - v0.switching;
        v0.switching.abs() > 2.0 * (travel + shift) + 1e-9 * (1.0 + f.x1.abs() + curve.abs())
    }

    /// The velocity limit for the proportional actuator: the control never
    /// drives the model's velocity past `±b` within the step; at the limit
    /// this is the friction-compensating cruise control of [57]-[58].
    fn velocity_cap(&self, f: &Frame, h: f64, u: f64, mode: Mode) -> (f64, Mode) {
        let p = self.law.params();
        let Some(lim) = p.velocity_limit else {
            return (u, mode);
        };
        let reach = 2.0 * p.a_max * h;
        if f.x2 > lim.b - reach && f.x2 > 0.0 {
            let cap = self.model(f.w).velocity_control(f.x2, lim.b, h);
            if u > cap {
                return (cap.max(-1.0), Mode::Law);
            }
        } else if f.x2 < -lim.b + reach && f.x2 < 0.0 {
            let cap = self.model(f.w).velocity_control(f.x2, -lim.b, h);
            if u < cap {
                return (cap.min(1.0), Mode::Law);
            }
        }
        (u, mode)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::density::Support;
    use crate::friction::FrictionShape;
    use proptest::prelude::*;

    /// Bang-bang closed loops for three shapes, three estimates, two
    /// `a_max`, built once (the Stribeck tables take a while in debug).
    fn closed_loops() -> &'static Vec<ClosedLoop> {
        static LOOPS: std::sync::OnceLock<Vec<ClosedLoop>> = std::sync::OnceLock::new();
        LOOPS.get_or_init(|| {
            let mut v = Vec::new();
            for shape in [
                FrictionShape::Coulomb,
                FrictionShape::stribeck(0.5, 0.05, 2.0).unwrap(),
                FrictionShape::coulomb_viscous(0.3, 2.0).unwrap(),
            ] {
                for nu_hat in [-0.3, 0.3, 0.8] {
                    for a_max in [0.5, 4.0] {
                        let law = LawParams {
                            structure: Structure::BangBang,
                            shape,
                            a_max,
                            support: Support::new(-0.3, 0.8).unwrap(),
                            nu_hat,
                            nu_tilde_offset: 0.0,
                            velocity_limit: None,
                        };
                        v.push(
                            ClosedLoop::new(ControllerParams {
                                law,
                                actuator: Actuator::Proportional,
                                position_tolerance: 1e-3,
                                velocity_tolerance: 1e-3,
                            })
                            .unwrap(),
                        );
                    }
                }
            }
            v
        })
    }

    /// Holding a reached rest target (Coulomb friction, `ν̂ = 0.3`,
    /// `a_max = 4`, 1 ms): at rest, or where friction alone stops the body
    /// within the step (deceleration `a_max·ν̂ = 1.2 m/s²`), the control is 0;
    /// else it nulls the velocity in one step, `u = ν̂·sign(x2) − x2/(a_max·h)`
    /// (the Coulomb model's closed form); pushed beyond twice the tolerances
    /// the target is no longer held.
    #[test]
    fn a_reached_rest_target_is_held() {
        let mut cl = closed_loops()[3].clone();
        assert_eq!((cl.nu_hat(), cl.law.params().a_max), (0.3, 4.0));
        cl.latch = Some(Latch {
            position: 0.2,
            velocity: 0.0,
            time: 0.0,
        });
        let h = 1e-3;
        let at = |position: f64, velocity: f64| {
            let inputs = Inputs {
                position: 0.2 + position,
                velocity,
                target_position: 0.2,
                target_velocity: 0.0,
            };
            cl.evaluate(1.0, &inputs, Some(h)).unwrap()
        };
        for (x1, x2, u) in [
            (5e-4, 0.0, 0.0),
            (-1.5e-3, 0.0, 0.0),
            (5e-4, 0.9e-3, 0.0),
            (5e-4, -1.1e-3, 0.0),
            (5e-4, 1.5e-3, 0.3 - 1.5e-3 / (4.0 * h)),
            (-5e-4, -1.9e-3, -0.3 + 1.9e-3 / (4.0 * h)),
        ] {
            let d = at(x1, x2);
            assert!((d.u - u).abs() < 1e-12, "({x1}, {x2}): {} vs {u}", d.u);
            assert_eq!(
                (d.mode, d.region, d.reached),
                (Mode::Hold, Region::Target, true)
            );
        }
        for (x1, x2) in [(2.5e-3, 0.0), (5e-4, 2.5e-3)] {
            let d = at(x1, x2);
            assert!(!d.reached && d.mode != Mode::Hold, "({x1}, {x2}): {d:?}");
        }
    }

    proptest! {
        /// Where the control moves along the curve's part and the part
        /// cannot change, predicting the step finds the switching function
        /// unchanged, and so the law (away from the curve by more than the
        /// prediction's own error, where either control is the curve's).
        #[test]
        fn along_curve_means_the_law_holds(
            x1 in -0.5f64..0.5, x2 in -1.0f64..1.0, w in prop_oneof![Just(0.0), 0.0f64..0.5],
            h in prop_oneof![Just(1e-3), Just(1e-2), 1e-4f64..0.05], i in 0usize..18,
        ) {
            let cl = &closed_loops()[i];
            let f = Frame { m: 1.0, x1, x2, w, se: 0.0 };
            let model = cl.model(w);
            let v0 = cl.law.bang(x1, x2, w);
            if v0.u != 0.0 && ClosedLoop::along_curve(&f, &v0, model.a_largest(), h) {
                let e = model.advance((x1, x2), v0.u, h);
                let ve = cl.law.bang(e.0, e.1, w);
                prop_assert_eq!(ve.part, v0.part);
                // the switching function is carried along unchanged, up to
                // the model's integration error, a small part of the step's
                // travel: none for Coulomb friction (closed form); for the
                // other shapes Runge–Kutta at steps up to 50 ms, whose error
                // is of second order where the step crosses the bounded
                // viscous shape's kink (a percent of the travel at most).
                // Without the invariance it would change by about the travel.
                let travel = x2.abs() * h + 3.0 * model.a_largest() * h * h;
                let share = if cl.law.params().shape.is_coulomb() { 1e-3 } else { 1e-2 };
                let tol = share * travel + 1e-12 * (1.0 + x1.abs());
                prop_assert!((ve.switching - v0.switching).abs() <= tol,
                    "{} -> {}", v0.switching, ve.switching);
                if v0.switching.abs() > tol {
                    prop_assert_eq!(ve.u, v0.u);
                }
            }
        }
    }

    proptest! {
        /// Where the prediction is skipped, making it would have found the
        /// law unchanged at the end of the step, whatever the control.
        #[test]
        fn no_switch_within_means_the_law_holds(
            x1 in -0.5f64..0.5, x2 in -1.0f64..1.0, w in prop_oneof![Just(0.0), 0.0f64..0.5],
            h in prop_oneof![Just(1e-3), Just(1e-2), 1e-4f64..0.05], i in 0usize..18,
            u in -1.0f64..1.0,
        ) {
            let cl = &closed_loops()[i];
            let f = Frame { m: 1.0, x1, x2, w, se: 0.0 };
            let model = cl.model(w);
            let v0 = cl.law.bang(x1, x2, w);
            let nu = model.levels.iter().fold(0.0f64, |m, l| m.max(l.abs()));
            let a = (model.a_smallest(), model.a_largest());
            if v0.u != 0.0 && ClosedLoop::no_switch_within(&f, &v0, a, nu, h) {
                for u in [u, v0.u, -1.0, 1.0] {
                    let e = model.advance((x1, x2), u, h);
                    prop_assert_eq!(cl.law.bang(e.0, e.1, w).u, v0.u, "u = {}", u);
                }
            }
        }
    }
}
