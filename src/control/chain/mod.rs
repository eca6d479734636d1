//! The drive chain between the controller and the body, and its
//! compensation (docs/design.md section 10).
//!
//! In a drive the command reaches the body after a dead time `d`
//! (fieldbus, computation) and through the current loop, a first-order lag
//! `T_a`; the position comes from an encoder and the velocity from a noisy
//! sensor or not at all. A law that acts on the readings as if they were
//! the state at the instant its output takes effect limit-cycles. A
//! [`Chain`] stands between the readings and the [`ClosedLoop`]:
//!
//! 1. **Estimate** ([`filter`]): when the readings are noisy or there is no
//!    velocity sensor, a Kalman filter on position, velocity and a level
//!    correction, predicting with the chain's model under the commands
//!    already issued; with exact readings the readings are the state.
//! 2. **Predict** over the dead time ([`axis`]): the estimate is run
//!    forward with the commands issued during the last `d` seconds, which
//!    are still on their way, to the instant `t + d` where the new command
//!    takes effect; the lagged force is part of the state.
//! 3. **Lead state** (lag): with Coulomb friction and a constant direction
//!    of motion, `y = x + T_a·v` obeys `y'' = a_max·(u − ν·sign v)`
//!    exactly — the lag-free double integrator under the *command* — so the
//!    law acts on `(y, y')`, `y' = v + T_a·v'`, and its switch lands where
//!    the lagged force has to switch. The target becomes `p_f + T_a·w_f`.
//! 4. **Release** (lag, rest targets): when `y` has arrived the body still
//!    moves (`v = T_a·|v'|`); at the last step from which the body still
//!    stops short of the target, the command drops to zero (with the
//!    adaptive estimate, to a braking force inside the holding band), the
//!    force decays to it while the body stops, then the law takes over
//!    again on the resting state (which holds it, or corrects what is left).
//! 5. **Adaptive estimate** (`adaptation = posterior`): its evidence is the
//!    readings themselves, not the estimate, with the impulse `∫F dt` of
//!    the delayed and lagged force over each step in place of the command
//!    (`ClosedLoop::commit_behind_chain`); the filter's level correction
//!    is kept relative to the moving `ν̂`.
//!
//! With no dead time, no lag and exact readings the chain is not used at
//! all: the closed loop is exactly the ideal one.

pub mod axis;
pub mod filter;
pub mod lagfit;
pub mod law;
pub mod membership;

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use self::axis::{Axis, AxisState};
use self::filter::{Estimate, Noise, Readings};
use self::lagfit::{LagFit, StepReadings};
use self::law::{Phase, StopLaw};
use self::membership::{Anchor, Membership, READING_BOUND, narrow};
use super::controller::{Actuator, ClosedLoop, Decision, InputError, Mode};
use super::inputs::Inputs;
use super::region::Region;
use crate::bound;
use crate::error::{Key, ParamError, ParamResult, non_negative};

/// The longest dead time and lag the chain model accepts (s).
pub const CHAIN_TIME_MAX: f64 = 1.0;
/// How far short of the target a release aims, in position tolerances
/// (the stop comes sooner; the rest of the tolerance absorbs the model's
/// error).
const RELEASE_SHORT: f64 = 0.5;
/// The braking force a release keeps with the adaptive estimate, as a
/// fraction of the lower credible bound of the holding force (the margin
/// keeps the resting body held).
const RELEASE_HOLD: f64 = 0.8;
/// Exact readings of a speed at most this (m/s) are a body at rest (the
/// plant's velocity creeps to zero when the force is a hair below the
/// level).
const REST_SPEED: f64 = 4e-9;
/// How much lower a level the chain's law brakes on with noisy readings.
const NOISE_MARGIN: f64 = 0.01;
/// The most communication steps a dead time may span.
pub const DEAD_TIME_STEPS_MAX: f64 = 1000.0;

/// What the controller is told about the chain (docs/design.md section 10).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ChainParams {
    /// `dead_time` `d` (s), `0 <= d <= 1`.
    pub dead_time: f64,
    /// `actuator_time_constant` `T_a` (s), `0 <= T_a <= 1`.
    pub actuator_time_constant: f64,
    /// `position_noise`: the standard deviation of a position reading (m), `>= 0`.
    pub position_noise: f64,
    /// `velocity_noise`: the standard deviation of a velocity reading (m/s), `>= 0`.
    pub velocity_noise: f64,
    /// `velocity_input`: `false` = no velocity sensor (the input is ignored).
    pub velocity_input: bool,
}

impl ChainParams {
    /// The ideal chain: no dead time, no lag, exact readings of both.
    pub const IDEAL: Self = Self {
        dead_time: 0.0,
        actuator_time_constant: 0.0,
        position_noise: 0.0,
        velocity_noise: 0.0,
        velocity_input: true,
    };

    /// `true` for the ideal chain (nothing to compensate).
    pub fn is_ideal(&self) -> bool {
        *self == Self::IDEAL
    }

    /// The parameters not at their ideal value, in the order of the table,
    /// with their values as a message shows them.
    pub fn non_ideal(&self) -> impl Iterator<Item = (&'static str, String)> {
        [
            ("dead_time", self.dead_time),
            ("actuator_time_constant", self.actuator_time_constant),
            ("position_noise", self.position_noise),
            ("velocity_noise", self.velocity_noise),
        ]
        .into_iter()
        .filter(|(_, x)| *x != 0.0)
        .map(|(name, x)| (name, x.to_string()))
        .chain((!self.velocity_input).then(|| ("velocity_input", "false".to_string())))
    }

    /// `true` when the force reaches the body late or lagged (a dead time
    /// or a lag): noisy readings alone the adaptive estimate fits itself,
    /// this needs the chain.
    pub fn delays_the_force(&self) -> bool {
        self.dead_time > 0.0 || self.actuator_time_constant > 0.0
    }

    /// `true` when the readings need a filter.
    pub fn needs_filter(&self) -> bool {
        self.position_noise > 0.0 || self.velocity_noise > 0.0 || !self.velocity_input
    }

    /// Checks the ranges.
    pub fn validate(&self) -> ParamResult<()> {
        for (name, value) in [
            ("dead_time", self.dead_time),
            ("actuator_time_constant", self.actuator_time_constant),
        ] {
            non_negative(name, value)?;
            if value > CHAIN_TIME_MAX {
                return Err(ParamError::real(
                    name,
                    value,
                    bound![
                        "0 <= ",
                        Key(name),
                        format!(
                            " <= {CHAIN_TIME_MAX} s (the controller predicts the chain with its \
                             own model, open loop over this time)"
                        )
                    ],
                ));
            }
        }
        non_negative("position_noise", self.position_noise)?;
        non_negative("velocity_noise", self.velocity_noise)?;
        if !self.velocity_input && self.position_noise == 0.0 {
            return Err(ParamError::new(
                "position_noise",
                0.0,
                bound![
                    Key("position_noise"),
                    " > 0 with ",
                    Key("velocity_input"),
                    " = false: the ",
                    Key("velocity"),
                    " is estimated from the ",
                    Key("position"),
                    " input, and the filter needs its noise (for an encoder of resolution r, \
                     r/sqrt(12))"
                ],
            ));
        }
        Ok(())
    }
}

/// What the chain remembers between communication points.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChainMemory {
    /// The commands issued, `(time, u)`, each held until the next; the
    /// oldest is the one in effect `d` before the last estimate.
    issued: VecDeque<(f64, f64)>,
    /// The estimate at the last communication point.
    estimate: Option<Estimate>,
    /// Releasing the force after the lead state arrived (lag, rest target):
    /// the direction of the motion it stops (±1), 0 when not releasing.
    releasing: f64,
    /// The target input at the last communication point, `(time,
    /// target_position)`: whether the target moves with its velocity or is
    /// a point to pass.
    target: Option<(f64, f64)>,
    /// The phase of the chain's law and its direction of motion.
    phase: (Phase, f64),
    /// The levels the position readings leave (the adaptive estimate with
    /// noisy or quantised positions), if in use.
    membership: Option<Membership>,
    /// The lag of the chain's model (s): the told one, or the one the
    /// readings showed.
    lag: f64,
    /// The fit of the lag to the readings (exact readings, the chain's
    /// law), while it runs.
    lag_fit: Option<Box<LagFit>>,
    /// The readings at the last communication point, `(time, position,
    /// velocity)`.
    readings: Option<(f64, f64, f64)>,
    /// The level a body seen at rest has proved (exact readings): at rest
    /// over a step the friction held the largest force of that step,
    /// `ν >= max|F| / max(s, f(0+))`.
    proved_level: f64,
}

/// The chain between the readings and the closed loop.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    params: ChainParams,
    /// `max(s, f(0+))`: a body at rest is held while `|F|` is at most this
    /// times the level.
    hold_ratio: f64,
    noise: Noise,
    /// The variance of the level correction at the start: the support's.
    level_variance: f64,
    memory: ChainMemory,
}

/// One evaluation: the decision and what [`Chain::commit`] keeps of it.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// The decision (its `u` is the command issued now).
    pub decision: Decision,
    /// The state the law used at the instant the command takes effect:
    /// the estimate, predicted over the dead time.
    pub predicted: AxisState,
    /// The inputs the closed loop was given (the lead state with a lag).
    fed: Inputs,
    /// The time the closed loop was given (`t + d`).
    fed_time: f64,
    estimate: Estimate,
    releasing: f64,
    /// The target input it was evaluated for.
    target_position: f64,
    /// The readings (for the adaptive estimate's evidence).
    readings: Inputs,
    /// `∫F dt` of the force that reached the body since the last
    /// communication point (computed only for the adaptive estimate).
    impulse: f64,
    /// The level proved by a body seen at rest, this step included.
    proved_level: f64,
    /// The phase of the chain's law after this step.
    phase: (Phase, f64),
    /// The levels the position readings leave, after this step.
    membership: Option<Membership>,
    /// The lag of the chain's model after this step, and its fit.
    lag: (f64, Option<Box<LagFit>>),
    /// The level the chain's law steers by: the closed loop's `ν̂` raised
    /// to the level a body at rest proved, or the lowest level the
    /// position readings leave (less a margin).
    pub level: f64,
}

impl Step {
    /// The levels the position readings leave, if they are in use.
    pub fn levels(&self) -> Option<membership::Interval> {
        self.membership.filter(|m| !m.failed).map(|m| m.levels)
    }
}

impl Chain {
    /// A chain for the closed loop `closed` (its `a_max` gives the filter's
    /// scales), which it puts behind itself: the closed loop's inputs are
    /// then the chain's estimate.
    pub fn new(params: ChainParams, closed: &mut ClosedLoop) -> ParamResult<Self> {
        params.validate()?;
        closed.set_behind_chain();
        let law = closed.law().params();
        let width = law.support.nu_max - law.support.nu_min;
        let a = law.a_max;
        let (tol_x, _) = closed.tolerances();
        // The model errs by the level's uncertainty, `a·Δν`, mostly as a
        // constant the level correction absorbs; the white part is what
        // the shape and the readings' rounding leave.
        let noise = Noise {
            position: params.position_noise.powi(2).max((1e-3 * tol_x).powi(2)),
            velocity: params
                .velocity_input
                .then(|| params.velocity_noise.powi(2).max(1e-18)),
            acceleration: (0.01 * a).powi(2) * 1e-2,
            level: (0.02 * width.max(0.01)).powi(2),
        };
        // the positions' set of levels: the adaptive estimate learns the
        // level from it; without adaptation it proves what a body at rest
        // withstood
        let membership = (params.position_noise > 0.0
            && params.actuator_time_constant > 0.0
            && law.shape.is_coulomb()
            && closed.actuator() == Actuator::Proportional)
            .then(|| Membership::new(law.support.nu_min, law.support.nu_max));
        Ok(Self {
            params,
            hold_ratio: law.shape.limit_at_zero().max(1.0),
            noise,
            level_variance: (width.max(0.01)).powi(2) / 12.0,
            memory: ChainMemory {
                issued: VecDeque::new(),
                estimate: None,
                releasing: 0.0,
                target: None,
                phase: (Phase::Free, 0.0),
                membership,
                lag: params.actuator_time_constant,
                lag_fit: (!params.needs_filter()
                    && params.actuator_time_constant > 0.0
                    && law.shape.is_coulomb()
                    && closed.actuator() == Actuator::Proportional)
                    .then(|| {
                        // a mass known to a range: the fit regresses on the
                        // impulse (docs/design.md section 11)
                        let range = closed.law().range();
                        Box::new(if range.is_point() {
                            LagFit::new(0.0)
                        } else {
                            LagFit::for_mass_range(0.0, range.lo)
                        })
                    }),
                readings: None,
                proved_level: 0.0,
            },
        })
    }

    /// `true` when the adaptive estimate of `closed` learns the level from
    /// the position readings behind this chain (docs/design.md section 10):
    /// noisy or quantised positions, a lag and Coulomb friction, the chain's
    /// own law. Without a velocity sensor it is the only way to learn it.
    pub fn learns_from_positions(params: &ChainParams, closed: &ClosedLoop) -> bool {
        closed.posterior().is_some()
            && params.position_noise > 0.0
            && params.actuator_time_constant > 0.0
            && closed.law().params().shape.is_coulomb()
            && closed.actuator() == Actuator::Proportional
    }

    /// The chain of a plant whose stiction factor is `stiction` (`s >= 0`,
    /// the plant's default `1`): a body at rest is held while `|F| <=
    /// max(s, f(0+))·ν`, which is what a body seen at rest proves.
    pub fn with_stiction(mut self, stiction: f64) -> ParamResult<Self> {
        non_negative("stiction", stiction)?;
        self.hold_ratio = self.hold_ratio.max(stiction);
        Ok(self)
    }

    /// The parameters.
    pub fn params(&self) -> &ChainParams {
        &self.params
    }

    /// The memory (part of an FMU state).
    pub fn memory(&self) -> ChainMemory {
        self.memory.clone()
    }

    /// Puts back a [`memory`](Self::memory).
    pub fn restore(&mut self, memory: ChainMemory) {
        self.memory = memory;
    }

    /// The chain's model at the closed loop's estimate `ν̂` plus the
    /// filter's correction `δν`, and at least the level `proved` by a body
    /// seen at rest.
    fn axis(&self, closed: &ClosedLoop, correction: f64, proved: f64, lag: f64) -> Axis {
        let law = closed.law().params();
        Axis {
            a_max: law.a_max,
            shape: law.shape,
            nu: (closed.nu_hat() + correction).max(proved),
            lag,
            stick: 0.0,
        }
    }

    /// The commands in effect from `t0` to `t1` (each issued command acts
    /// `d` later), as `(u, duration)` pieces in order.
    fn pieces(&self, t0: f64, t1: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let d = self.params.dead_time;
        let issued = &self.memory.issued;
        let mut t = t0;
        // the command in effect at t: the last issued at or before t − d
        let mut i = issued.partition_point(|&(ti, _)| ti <= t - d);
        std::iter::from_fn(move || {
            while t < t1 && i <= issued.len() {
                let u = if i == 0 { 0.0 } else { issued[i - 1].1 };
                let until = issued.get(i).map_or(t1, |&(ti, _)| (ti + d).min(t1));
                i += 1;
                if until > t {
                    let piece = (u, until - t);
                    t = until;
                    return Some(piece);
                }
            }
            None
        })
    }

    /// Runs `s` from `t0` to `t1` under the commands in effect there.
    fn run(&self, axis: &Axis, mut s: AxisState, t0: f64, t1: f64) -> AxisState {
        for (u, dt) in self.pieces(t0, t1) {
            s = axis.advance(s, u, dt);
        }
        s
    }

    /// `(∫F dt, F(t1), withstood)` from `t0` to `t1` of the force that
    /// reaches the body, from the force `f0` at `t0`. `withstood`: the
    /// force a body at rest over the interval has proved it withstood,
    /// `|F|` less what its exposure leaves unproved: a body held by less
    /// would have gained the speed `a_max·∫(|F| − hold)⁺ dt`, and rest
    /// (to `REST_SPEED` at both ends) allows `ε = 2·REST_SPEED/a_max` of
    /// that integral. Without a lag a piece of length `δ` at `|u|` proves
    /// `|u| − ε/δ`; with one the force is continuous with `|F'| <= 2/T_a`,
    /// so its peak proves `peak − √(4ε/T_a)`.
    fn impulse(&self, axis: &Axis, mut f0: f64, t0: f64, t1: f64) -> (f64, f64, f64) {
        let eps = 2.0 * REST_SPEED / axis.a_max;
        let (mut total, mut peak, mut withstood) = (0.0, f0.abs(), 0.0f64);
        for (u, dt) in self.pieces(t0, t1) {
            let (piece, f1) = axis.impulse(f0, u, dt);
            total += piece;
            peak = peak.max(f1.abs());
            if axis.lag == 0.0 {
                withstood = withstood.max(u.abs() - eps / dt);
            }
            f0 = f1;
        }
        if axis.lag > 0.0 {
            withstood = peak - (4.0 * eps / axis.lag).sqrt();
        }
        (total, f0, withstood.max(0.0))
    }

    /// The estimate at `time` from the readings `inputs`, the model at the
    /// level `proved` by a body seen at rest or above.
    fn estimate(&self, closed: &ClosedLoop, time: f64, inputs: &Inputs, proved: f64) -> Estimate {
        let readings = Readings {
            position: inputs.position,
            velocity: self.params.velocity_input.then_some(inputs.velocity),
        };
        let Some(last) = self.memory.estimate.filter(|e| e.time <= time) else {
            return Estimate::first(time, readings, &self.noise, self.level_variance);
        };
        let axis = self.axis(closed, last.level_correction, proved, self.memory.lag);
        let state = self.run(&axis, last.state, last.time, time);
        let prior = Estimate {
            time,
            state,
            covariance: filter::predict_covariance(
                &last.covariance,
                &axis,
                last.state.v,
                time - last.time,
                &self.noise,
            ),
            ..last
        };
        let mut estimate = filter::update(&prior, readings, &self.noise);
        if !self.params.needs_filter() && inputs.velocity.abs() <= REST_SPEED {
            // exact readings of a resting body
            estimate.state.v = 0.0;
        }
        estimate
    }

    /// The set of levels after the position reading at `time`, and the
    /// model's state at its lowest level (`None` before a rest to start
    /// from, or once the readings contradicted the model): `None` when
    /// not in use.
    fn membership(
        &self,
        closed: &ClosedLoop,
        time: f64,
        inputs: &Inputs,
        estimate: &Estimate,
    ) -> Option<(Membership, Option<AxisState>)> {
        let mut m = self.memory.membership?;
        if m.failed {
            return Some((m, None));
        }
        let Some(anchor) = m.anchor.filter(|a| a.time <= time) else {
            // a rest to start from: the filter's
            if estimate.state.v == 0.0 {
                m.anchor = Some(Anchor {
                    time,
                    position: inputs.position,
                    force: estimate.state.force,
                });
            }
            return Some((m, None));
        };
        let base = self.axis(closed, 0.0, 0.0, self.memory.lag);
        let start = AxisState {
            x: anchor.position,
            v: 0.0,
            force: anchor.force,
        };
        let at = |nu: f64| self.run(&Axis { nu, ..base }, start, anchor.time, time);
        let window = 2.0 * READING_BOUND * self.params.position_noise;
        // the model at the ends of the interval: carried on from the last
        // readings, or from the anchor
        let (lo_state, hi_state) = match m.ends.filter(|e| e.time <= time) {
            Some(e) => {
                let carried = |nu: f64, s| self.run(&Axis { nu, ..base }, s, e.time, time);
                (carried(m.levels.lo, e.lo), carried(m.levels.hi, e.hi))
            }
            None => (at(m.levels.lo), at(m.levels.hi)),
        };
        // the direction of the motion: the lowest level moves first
        let dir = if lo_state.x != anchor.position {
            (lo_state.x - anchor.position).signum()
        } else {
            (inputs.position - anchor.position).signum()
        };
        // without adaptation only a rest proves a level: while the readings
        // stay at the anchor's
        let proves_only = closed.posterior().is_none();
        let resting = (inputs.position - anchor.position).abs() <= window;
        let levels = if dir == 0.0 || (proves_only && !resting) {
            Some(m.levels)
        } else {
            let ends = (dir * lo_state.x, dir * hi_state.x);
            narrow(m.levels, dir * inputs.position, window, ends, |nu| {
                dir * at(nu).x
            })
        };
        let Some(levels) = levels else {
            // (without adaptation the levels are only a lower bound: kept)
            m.failed = !proves_only;
            return Some((m, None));
        };
        let lo_state = if levels.lo == m.levels.lo {
            lo_state
        } else {
            at(levels.lo)
        };
        let hi_state = if levels.hi == m.levels.hi {
            hi_state
        } else {
            at(levels.hi)
        };
        m.levels = levels;
        m.ends = Some(membership::Ends {
            time,
            lo: lo_state,
            hi: hi_state,
        });
        // at rest (and every higher level with it): the next motion starts
        // here; without adaptation a rest in the filter's estimate after a
        // motion
        let rests = if proves_only {
            !resting && estimate.state.v == 0.0
        } else {
            lo_state.v == 0.0
        };
        if rests {
            let force = if proves_only {
                estimate.state.force
            } else {
                lo_state.force
            };
            m.anchor = Some(Anchor {
                time,
                position: inputs.position,
                force,
            });
            let rest = AxisState {
                x: inputs.position,
                v: 0.0,
                force,
            };
            m.ends = Some(membership::Ends {
                time,
                lo: rest,
                hi: rest,
            });
        }
        Some((m, (!proves_only).then_some(lo_state)))
    }

    /// The decision at `time` for the readings `inputs` (pure).
    pub fn evaluate(
        &self,
        closed: &ClosedLoop,
        time: f64,
        inputs: &Inputs,
        h: Option<f64>,
    ) -> Result<Step, InputError> {
        // without a velocity sensor the velocity input is ignored
        let inputs = Inputs {
            velocity: if self.params.velocity_input {
                inputs.velocity
            } else {
                0.0
            },
            ..*inputs
        };
        ClosedLoop::check(&inputs)?;
        if let Some(h) = h {
            self.check_step(h)?;
        }
        let last = self.memory.estimate.filter(|e| e.time <= time);
        // exact readings at rest at both ends of the step (to REST_SPEED,
        // and a position that moved no more): the friction held what the
        // step's force proves (`impulse`)
        let at_rest = last.is_some_and(|l| l.time < time)
            && self.memory.readings.is_some_and(|(t, x, v)| {
                !self.params.needs_filter()
                    && t < time
                    && v.abs() <= REST_SPEED
                    && inputs.velocity.abs() <= REST_SPEED
                    && (inputs.position - x).abs() <= REST_SPEED * (time - t)
            });
        let law = closed.law().params();
        // the lag the readings show (exact readings, while the fit runs)
        let told = self.params.actuator_time_constant;
        let lag_fit = match (self.memory.lag_fit.as_deref(), last, self.memory.readings) {
            (Some(fit), Some(_), Some((t0, _, v0))) if !fit.done() && t0 < time => {
                let rest = |v: f64| if v.abs() <= REST_SPEED { 0.0 } else { v };
                let r = StepReadings {
                    v0: rest(v0),
                    v1: rest(inputs.velocity),
                    at_rest,
                    h: time - t0,
                };
                let base = self.axis(closed, 0.0, 0.0, told);
                Some(fit.update(law.a_max, r, |j, f0| {
                    let axis = Axis {
                        lag: told * lagfit::ratio(j),
                        ..base
                    };
                    self.impulse(&axis, f0, t0, time)
                }))
            }
            (fit, ..) => fit.copied(),
        };
        // (a lag within 2 % of the model's is kept: a switch forgets the
        // adaptive estimate's evidence)
        let found = lag_fit
            .and_then(|f| f.found())
            .filter(|(r, _)| (told * r - self.memory.lag).abs() > 0.02 * self.memory.lag);
        let lag = found.map_or(self.memory.lag, |(r, _)| told * r);
        // the force at the last readings under that lag
        let switched = lag != self.memory.lag;
        let f_last = match (self.memory.lag_fit.as_deref(), found) {
            (Some(fit), Some((_, index))) if switched => LagFit::at(&fit.forces, index),
            _ => last.map_or(0.0, |l| l.state.force),
        };
        let (impulse, _, withstood) = match last {
            Some(l) => self.impulse(&self.axis(closed, 0.0, 0.0, lag), f_last, l.time, time),
            None => (0.0, 0.0, 0.0),
        };
        // The level a body at rest proves (not with the adaptive estimate,
        // which learns the level itself; and never beyond the support,
        // which a mis-told chain could give): while the lag is fitted, the
        // largest force withstood under the lag found.
        let proof = |withstood: f64| (withstood / self.hold_ratio).min(law.support.nu_max);
        let proved_level = match (lag_fit, last) {
            _ if closed.posterior().is_some() => 0.0,
            (Some(fit), Some(_)) if !fit.done() => {
                proof(LagFit::at(&fit.withstood, lagfit::index(lag / told)))
            }
            (_, Some(_)) if at_rest => self.memory.proved_level.max(proof(withstood)),
            _ => self.memory.proved_level,
        };
        let mut estimate = self.estimate(closed, time, &inputs, proved_level);
        if let (true, Some(fit), Some((_, index))) = (switched, lag_fit, found) {
            estimate.state.force = LagFit::at(&fit.forces, index);
        }
        let d = self.params.dead_time;
        let w = inputs.target_velocity;
        let stop_law = h.filter(|_| {
            lag > 0.0
                && w == 0.0
                && closed.law().params().shape.is_coulomb()
                && closed.actuator() == Actuator::Proportional
        });
        // The prediction takes the best estimate of the level: the
        // posterior's mean where the level is learnt, else the filter's
        // correction of the rule's estimate. The chain's law steers at the
        // level of the rule (a lower credible bound with the adaptive
        // estimate), at least the level proved.
        // With the position readings' set of levels, both run on its lowest
        // level, from the model's state at that level (the adaptive
        // estimate); without adaptation a rest in the readings proves a
        // level as a rest in exact readings does.
        let membership = self.membership(closed, time, &inputs, &estimate);
        let proved_level = match membership {
            Some((m, None)) if closed.posterior().is_none() => {
                proved_level.max(m.braking_level().min(law.support.nu_max))
            }
            _ => proved_level,
        };
        let tracked = membership.and_then(|(m, s)| s.map(|s| (m, s)));
        let mean_a = closed.load().map(|l| l.a_mean);
        let (axis, law_axis, state) = match (tracked, closed.posterior()) {
            (Some((m, s)), _) => {
                let axis = Axis {
                    nu: m.braking_level(),
                    ..self.axis(closed, 0.0, 0.0, lag)
                };
                // a body at rest is held as the lowest level holds it
                let law = Axis {
                    stick: m.levels.lo - axis.nu,
                    ..axis
                };
                (axis, law, s)
            }
            (None, Some(p)) if stop_law.is_some() => (
                // the prediction at the posterior's mean (with a mass
                // known to a range, the mean pair: docs/design.md section 11)
                Axis {
                    nu: p.mean.max(proved_level),
                    a_max: mean_a.unwrap_or(law.a_max),
                    ..self.axis(closed, 0.0, proved_level, lag)
                },
                self.axis(closed, 0.0, proved_level, lag),
                estimate.state,
            ),
            _ => (
                self.axis(closed, estimate.level_correction, proved_level, lag),
                self.axis(closed, 0.0, proved_level, lag),
                estimate.state,
            ),
        };
        let predicted = self.run(&axis, state, time, time + d);
        // a target that moves with its velocity is where it will be when the
        // command acts; a fixed point to pass at `w` stays where it is
        let target = if self.target_moves(closed, time, &inputs) {
            inputs.target_position + w * d
        } else {
            inputs.target_position
        };
        let fed_time = time + d;
        let mut releasing = 0.0;
        let mut phase = (Phase::Free, 0.0);
        let (fed, decision) = if let Some(h) = stop_law {
            // the chain's own law on the predicted state
            let (tolerance, velocity_tolerance) = closed.tolerances();
            // noisy readings through the filter: the law brakes on a level
            // a little lower, so that the estimate's errors do not end the
            // move past the target or with the force still braking (the
            // positions' model state is no estimate of that kind)
            let margin = if self.params.needs_filter() && tracked.is_none() {
                NOISE_MARGIN
            } else {
                0.0
            };
            let law = StopLaw {
                axis: Axis {
                    nu: (law_axis.nu - margin).max(0.0),
                    stick: margin.min(law_axis.nu.max(0.0)),
                    ..law_axis
                },
                target,
                tolerance,
                velocity_tolerance,
                held: closed.has_reached(),
                h,
                last: self.memory.issued.back().map_or(0.0, |&(_, u)| u),
                phase: self.memory.phase,
                speed_limit: closed.law().params().velocity_limit.map(|l| l.b),
                guess: Default::default(),
            };
            let c = law.command(&predicted);
            phase = c.phase;
            let fed = Inputs {
                position: predicted.x,
                velocity: predicted.v,
                target_position: target,
                target_velocity: 0.0,
            };
            (fed, closed.decided(&fed, c.u, c.reached, c.mode)?)
        } else {
            let fed = if lag > 0.0 {
                Inputs {
                    position: predicted.x + lag * predicted.v,
                    velocity: predicted.v + lag * axis.acceleration(predicted.v, predicted.force),
                    target_position: target + lag * w,
                    target_velocity: w,
                }
            } else {
                Inputs {
                    position: predicted.x,
                    velocity: predicted.v,
                    target_position: target,
                    target_velocity: w,
                }
            };
            // a release lasts while the body moves the way it did when the
            // release began (a velocity that turns with noise has stopped)
            releasing = if predicted.v * self.memory.releasing > 0.0 {
                self.memory.releasing
            } else {
                0.0
            };
            let decision = if releasing != 0.0 {
                self.release(closed, releasing)
            } else {
                let decision = closed.evaluate(fed_time, &fed, h)?;
                if lag > 0.0
                    && w == 0.0
                    && predicted.v != 0.0
                    && (decision.reached
                        || h.is_some_and(|h| {
                            self.release_now(closed, &axis, &predicted, target, decision.u, h)
                        }))
                {
                    releasing = predicted.v.signum();
                    self.release(closed, releasing)
                } else {
                    decision
                }
            };
            (fed, decision)
        };
        Ok(Step {
            decision,
            predicted,
            fed,
            fed_time,
            estimate,
            releasing,
            target_position: inputs.target_position,
            readings: inputs,
            impulse,
            proved_level,
            phase,
            membership: membership.map(|(m, _)| m),
            // a fit that has stopped is of no more use
            lag: (lag, lag_fit.filter(|f| !f.done()).map(Box::new)),
            level: law_axis.nu,
        })
    }

    /// `true` when the force has to be released now: braking one more
    /// step with `u` and releasing then would stop the body short of the
    /// target (by more than a fifth of the position tolerance), while the
    /// force decays to zero. Checked only while braking towards the target
    /// at a speed the lag can still stop (`|v| < 4·a_max·(T_a + h)`).
    fn release_now(
        &self,
        closed: &ClosedLoop,
        axis: &Axis,
        s: &AxisState,
        target: f64,
        u: f64,
        h: f64,
    ) -> bool {
        let dir = s.v.signum();
        let braking = u * dir < 0.0 && (target - s.x) * dir > 0.0;
        let lag = axis.lag;
        if !braking || s.v.abs() >= 4.0 * axis.a_max * (lag + h) || axis.nu <= 0.0 {
            return false;
        }
        // with no force the body stops within |v|/(a·ν) after the force
        // has decayed (a few T_a)
        let horizon = 6.0 * lag + s.v.abs() / (axis.a_max * axis.nu);
        let release = Self::release_u(closed, dir);
        let next = axis.advance(*s, u, h);
        let later = axis.advance(next, release, horizon);
        let (tol, _) = closed.tolerances();
        later.v == 0.0 && (later.x - target) * dir < -RELEASE_SHORT * tol
    }

    /// The command of a release. With the adaptive estimate, a braking
    /// force of [`RELEASE_HOLD`] times the lower credible bound of the
    /// holding force: the force leaves the full braking level, so that it
    /// is inside the holding band when the body stops, and keeps braking
    /// meanwhile, so that the stop comes sooner than with no force (lag
    /// 50 ms: about 5 ms a move). Without it, no force: a level known only
    /// to lie in the support leaves the stop too uncertain for a force that
    /// still brakes (it stops short, and the correction costs sign changes).
    fn release_u(closed: &ClosedLoop, dir: f64) -> f64 {
        match closed.posterior() {
            None => 0.0,
            Some(s) => {
                let shape = closed.law().params().shape;
                -dir * RELEASE_HOLD * s.lower.max(0.0) * shape.limit_at_zero()
            }
        }
    }

    /// `true` when the target input moved with its velocity since the
    /// last communication point (within the position tolerance), as the
    /// closed loop's latch recognises a moving target.
    fn target_moves(&self, closed: &ClosedLoop, time: f64, inputs: &Inputs) -> bool {
        let w = inputs.target_velocity;
        let (tol, _) = closed.tolerances();
        w != 0.0
            && self.memory.target.is_some_and(|(t0, p0)| {
                inputs.target_position != p0
                    && (inputs.target_position - (p0 + w * (time - t0))).abs() <= tol
            })
    }

    /// Refuses a communication step over which the dead time would span
    /// more than [`DEAD_TIME_STEPS_MAX`] steps (the commands in flight
    /// are memory).
    pub fn check_step(&self, step: f64) -> Result<(), InputError> {
        if self.params.dead_time > DEAD_TIME_STEPS_MAX * step {
            return Err(InputError(ParamError::real(
                "dead_time",
                self.params.dead_time,
                format!("at most {DEAD_TIME_STEPS_MAX} communication steps of {step} s"),
            )));
        }
        Ok(())
    }

    /// The decision of a release step while the body stops.
    fn release(&self, closed: &ClosedLoop, dir: f64) -> Decision {
        Decision {
            u: Self::release_u(closed, dir),
            region: Region::Target,
            reached: false,
            switch_count: closed.switch_count(),
            mode: Mode::Release,
        }
    }

    /// Makes `step` (evaluated at `time`) the memory of this communication
    /// point, and the closed loop's.
    pub fn commit(&mut self, closed: &mut ClosedLoop, time: f64, step: &Step) {
        if step.lag.0 != self.memory.lag {
            // the evidence so far was read through the mis-told lag
            closed.forget_evidence();
        }
        let before = closed.nu_hat();
        // the adaptive estimate's likelihood is of the velocity readings;
        // while the positions' set of levels steers the law, it is the
        // estimate (the posterior would learn only for its own outputs,
        // and a failing set falls back to the prior: the cautious rule)
        let readings =
            (self.params.velocity_input && step.levels().is_none()).then_some(&step.readings);
        closed.commit_behind_chain(
            step.fed_time,
            &step.fed,
            &step.decision,
            time,
            readings,
            step.impulse,
        );
        let mut estimate = step.estimate;
        if closed.posterior().is_some() {
            // the model runs at ν̂ + δν: the correction keeps the level it
            // found when the adaptive estimate moves ν̂
            estimate.level_correction += before - closed.nu_hat();
        }
        let m = &mut self.memory;
        m.estimate = Some(estimate);
        m.releasing = step.releasing;
        m.target = Some((time, step.target_position));
        m.proved_level = step.proved_level;
        m.phase = step.phase;
        m.membership = step.membership;
        (m.lag, m.lag_fit) = step.lag.clone();
        m.readings = Some((time, step.readings.position, step.readings.velocity));
        if m.issued.back().is_some_and(|&(t, _)| t >= time) {
            // the same instant again (a repeated step): the newest decision
            m.issued.retain(|&(t, _)| t < time);
        }
        // a run of equal commands is one entry: the prediction advances
        // over it in one piece
        if m.issued
            .back()
            .is_none_or(|&(_, u)| u.to_bits() != step.decision.u.to_bits())
        {
            m.issued.push_back((time, step.decision.u));
        }
        // the commands since the membership's anchor stay: its model runs
        // from there
        let anchored = m.membership.and_then(|s| s.anchor).map(|a| a.time);
        let horizon = (time - self.params.dead_time).min(anchored.unwrap_or(f64::INFINITY));
        while m.issued.len() >= 2 && m.issued[1].0 <= horizon {
            m.issued.pop_front();
        }
    }
}
