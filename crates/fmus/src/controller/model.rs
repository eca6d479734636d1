//! The `TimeOptimalController` model: the glue from its variables to the
//! control mathematics (`rtoc::control`).
//!
//! * Closed-loop structures (Examples 11, 12, the boundary layer): a
//!   [`ClosedLoop`] evaluated from the current inputs whenever outputs are
//!   read (direct feedthrough), committed once per `fmi2DoStep`.
//! * Open-loop structures (Examples 9, 10): an [`OpenLoop`] profile planned
//!   at `fmi2ExitInitializationMode` for `start_position`/`start_velocity`
//!   and the target inputs' values at that moment, output by simulation
//!   time (the exact mean over the step on a proportional actuator).
//!
//! The sampling period `h` the controller predicts with is `sample_period`
//! when it is positive, else the size of the last communication step; before
//! the first step without `sample_period` the continuous-time law is output.

use serde::{Deserialize, Serialize};

use super::variables::var;
use crate::params;
use crate::types;
use fmi2_export::{Experiment, Logger, Model, ModelError, ModelInfo, Values};
use rtoc::control::controller::{
    Actuator, ClosedLoop, ControllerParams, Decision, InputError, Inputs,
};
use rtoc::control::decision::Rule;
use rtoc::control::law::{LawParams, Structure, VelocityLimit};
use rtoc::control::openloop::{OpenLoop, OpenLoopKind, OpenLoopParams};
use rtoc::control::oracle::Mechanics;
use rtoc::error::{ParamError, non_negative};
use rtoc::plant::process::FrictionProcess;

/// An open-loop profile and the time it starts at.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Plan {
    profile: OpenLoop,
    start_time: f64,
}

/// The `TimeOptimalController` model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    force_max: f64,
    /// The closed loop; for the open-loop structures it only classifies the
    /// state (region, reached) and counts the sign changes.
    closed: ClosedLoop,
    plan: Option<Plan>,
    actuator: Actuator,
    sample_period: Option<f64>,
    last_step: Option<f64>,
    /// The last decision and what it was computed for: `fmi2DoStep`
    /// commits the decision the master read, without evaluating the law
    /// again.
    kept: Option<Kept>,
}

/// A decision and the time it was made for (the inputs are the current
/// ones: the layer computes the outputs again after every set; the period is
/// the current one: it only changes in `fmi2DoStep`, which drops the kept
/// decision).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Kept {
    time: f64,
    decision: Decision,
}

/// A model error from an input the controller cannot act on (out of line:
/// the hot path only passes the decision on).
#[cold]
#[inline(never)]
fn input_failed(e: InputError) -> ModelError {
    e.into()
}

fn rule(v: &Values) -> Result<Rule, ParamError> {
    let (p, q) = (v.real(var::LOSS_P), v.real(var::LOSS_Q));
    Ok(match params::item(v, var::RULE)? {
        types::Rule::Bayes => Rule::Bayes { p, q },
        types::Rule::MinimaxNoOvershoot => Rule::MinimaxNoOvershoot,
        types::Rule::MinimaxNoSliding => Rule::MinimaxNoSliding,
        types::Rule::Minimax => Rule::Minimax { p, q },
        types::Rule::Fixed => Rule::Fixed(v.real(var::NU_HAT_FIXED)),
    })
}

enum Kind {
    Closed(Structure),
    Open(OpenLoopKind),
}

fn structure(v: &Values) -> Result<Kind, ParamError> {
    use types::Structure as S;
    Ok(match params::item(v, var::STRUCTURE)? {
        S::OpenLoopExpectedControl => Kind::Open(OpenLoopKind::ExpectedControl),
        S::OpenLoopExpectedSwitching => Kind::Open(OpenLoopKind::ExpectedSwitching),
        S::ClosedLoopBangBang => Kind::Closed(Structure::BangBang),
        S::ClosedLoopContinuous => Kind::Closed(Structure::Continuous),
        S::ClosedLoopBoundaryLayer => Kind::Closed(Structure::BoundaryLayer),
    })
}

impl Controller {
    #[inline(always)]
    fn inputs(&self, v: &Values) -> Inputs {
        Inputs {
            position: v.real(var::POSITION),
            velocity: v.real(var::VELOCITY),
            target_position: v.real(var::TARGET_POSITION),
            target_velocity: v.real(var::TARGET_VELOCITY),
        }
    }

    fn period(&self) -> Option<f64> {
        self.sample_period.or(self.last_step)
    }

    /// The decision at `time` for the current inputs, kept for the step.
    #[inline(always)]
    fn decide(&mut self, v: &Values, time: f64) -> Result<Decision, ModelError> {
        let inputs = self.inputs(v);
        let period = self.period();
        let d = match &self.plan {
            None => self.closed.evaluate(time, &inputs, period),
            Some(plan) => self.planned(plan, time, &inputs, period),
        };
        let decision = d.map_err(input_failed)?;
        self.kept = Some(Kept { time, decision });
        Ok(decision)
    }

    /// The decision of an open-loop structure: the planned control at
    /// `time`, classified by the closed loop.
    #[inline(never)]
    fn planned(
        &self,
        plan: &Plan,
        time: f64,
        inputs: &Inputs,
        h: Option<f64>,
    ) -> Result<Decision, InputError> {
        let t = time - plan.start_time;
        let u = match (self.actuator, h) {
            (Actuator::Proportional, Some(h)) => plan.profile.average(t, t + h),
            (Actuator::OnOff, Some(h)) => plan.profile.control_at(t + 0.5 * h),
            (_, None) => plan.profile.control_at(t),
        };
        self.closed.observe(time, inputs, u)
    }

    fn open_loop(
        v: &Values,
        experiment: &Experiment,
        log: &Logger,
        kind: OpenLoopKind,
        closed: &ClosedLoop,
        mechanics: Mechanics,
        actuator: Actuator,
    ) -> Result<Plan, ModelError> {
        if kind == OpenLoopKind::ExpectedControl && actuator == Actuator::OnOff {
            return Err(ParamError::new(
                "actuator",
                "on_off",
                "proportional for open_loop_expected_control (its control takes values inside [-1, 1])",
            )
            .into());
        }
        let samples = v.integer(var::MC_SAMPLES);
        // a negative count is no `usize`; the open loop's parameters reject 0
        let samples = usize::try_from(samples)
            .map_err(|_| ParamError::new("mc_samples", samples, "mc_samples >= 1"))?;
        let s = var::SHARED;
        let density = s.density(v)?;
        let seed = s.seed(v)?;
        let process = FrictionProcess::new(s.process(v)?, &density, seed, experiment.start_time)?;
        let start = (v.real(var::START_POSITION), v.real(var::START_VELOCITY));
        let target = (v.real(var::TARGET_POSITION), v.real(var::TARGET_VELOCITY));
        let start_inputs = Inputs {
            position: start.0,
            velocity: start.1,
            target_position: target.0,
            target_velocity: target.1,
        };
        let start_region = closed
            .observe(experiment.start_time, &start_inputs, 0.0)?
            .region;
        log.event(&format!(
            "open loop: solving {samples} time-optimal realisations from ({}, {}) to ({}, {})",
            start.0, start.1, target.0, target.1
        ));
        let progress = |done: usize, total: usize| {
            if total >= 2000 {
                log.event(&format!("open loop: {done}/{total} realisations"));
            }
        };
        let profile = OpenLoop::new(
            &OpenLoopParams {
                kind,
                mechanics,
                process: &process,
                start,
                target,
                samples,
                seed,
                start_region,
            },
            &progress,
        )?;
        log.event(&format!(
            "open loop: E[t_s] = {} s, E[t_f] = {} s",
            profile.mean_switch(),
            profile.mean_arrival()
        ));
        Ok(Plan {
            profile,
            start_time: experiment.start_time,
        })
    }
}

impl Model for Controller {
    fn info() -> &'static ModelInfo {
        &super::variables::INFO
    }

    fn initialize(v: &Values, experiment: &Experiment, log: &Logger) -> Result<Self, ModelError> {
        let s = var::SHARED;
        let force_max = v.real(s.force_max);
        let a_max = rtoc::error::a_max(v.real(s.mass), force_max)?;
        let shape = s.friction_shape(v)?;
        let density = s.density(v)?;
        let nu_hat = rule(v)?.estimate(&density)?;
        let kind = structure(v)?;
        let actuator = Actuator::from(params::item(v, var::ACTUATOR)?);
        let sample_period = non_negative("sample_period", v.real(var::SAMPLE_PERIOD))?;
        // checked whatever the structure: a bad value is an error even where unused
        s.seed(v)?;
        let law_structure = match kind {
            Kind::Closed(s) => s,
            // the open loops use the Example 11 curves to classify the state
            Kind::Open(_) => Structure::BangBang,
        };
        let closed = ClosedLoop::new(ControllerParams {
            law: LawParams {
                structure: law_structure,
                shape,
                a_max,
                support: density.support(),
                nu_hat,
                nu_tilde_offset: v.real(var::NU_TILDE_OFFSET),
                velocity_limit: VelocityLimit::from_parameters(
                    v.real(var::VELOCITY_LIMIT),
                    v.real(var::VELOCITY_LIMIT_TILDE),
                )?,
            },
            actuator: if matches!(kind, Kind::Open(_)) {
                Actuator::Proportional
            } else {
                actuator
            },
            position_tolerance: v.real(var::POSITION_TOLERANCE),
            velocity_tolerance: v.real(var::VELOCITY_TOLERANCE),
        })?;
        let plan = match kind {
            Kind::Closed(_) => None,
            Kind::Open(k) => {
                let stiction = non_negative("stiction", v.real(s.stiction))?;
                let mechanics = Mechanics {
                    a_max,
                    shape,
                    stiction,
                };
                Some(Self::open_loop(
                    v, experiment, log, k, &closed, mechanics, actuator,
                )?)
            }
        };
        log.event(&format!("nu_hat = {nu_hat}"));
        Ok(Self {
            force_max,
            closed,
            plan,
            actuator,
            sample_period: (sample_period > 0.0).then_some(sample_period),
            last_step: None,
            kept: None,
        })
    }

    fn calculate_outputs(
        &mut self,
        v: &mut Values,
        time: f64,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        let d = self.decide(v, time)?;
        v.set_real(var::U, d.u);
        v.set_real(var::FORCE, d.u * self.force_max);
        v.set_integer(var::REGION, d.region.code());
        v.set_boolean(var::REACHED, d.reached);
        v.set_real(var::NU_HAT, self.closed.nu_hat());
        v.set_integer(
            var::SWITCH_COUNT,
            i32::try_from(d.switch_count).unwrap_or(i32::MAX),
        );
        Ok(())
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        time: f64,
        step: f64,
        log: &Logger,
    ) -> Result<(), ModelError> {
        if !self.holds_decision(time) {
            self.decide_again(v, time)?;
        }
        debug_assert_eq!(
            self.kept.map(|k| k.decision),
            self.decide(v, time).ok(),
            "outputs computed for the current inputs before the step"
        );
        self.commit(v, time, step, log);
        Ok(())
    }
}

impl Controller {
    /// Whether the kept decision is the one `fmi2DoStep` at `time` commits:
    /// the one the master read. The layer computes the outputs for the
    /// current inputs before every step (see [`Model::calculate_outputs`]),
    /// so a decision kept for this time was made for these inputs and this
    /// period; a step from another time is decided afresh.
    #[inline(always)]
    fn holds_decision(&self, time: f64) -> bool {
        // The master's communication point and the instance's clock may
        // differ in the last bit (t + h against the next point).
        self.kept
            .is_some_and(|k| k.time == time || (k.time - time).abs() <= 1e-12 * time.abs().max(1.0))
    }

    /// [`decide`](Self::decide), out of line for the rare step that needs it.
    #[inline(never)]
    fn decide_again(&mut self, v: &Values, time: f64) -> Result<(), ModelError> {
        self.decide(v, time).map(|_| ())
    }

    /// Makes the kept decision the closed loop's memory of this step (the
    /// latch and the sign-change count), in place.
    #[inline(always)]
    fn commit(&mut self, v: &Values, time: f64, step: f64, log: &Logger) {
        let Self {
            kept,
            closed,
            last_step,
            ..
        } = self;
        if let Some(k) = kept {
            let d = &k.decision;
            if d.switch_count > closed.switch_count() {
                Self::log_switch(log, time, d);
            }
            let was_reached = closed.has_reached();
            // the target is only needed to latch a reached one
            let (target_position, target_velocity) = if d.reached {
                (v.real(var::TARGET_POSITION), v.real(var::TARGET_VELOCITY))
            } else {
                (0.0, 0.0)
            };
            closed.commit_target(time, target_position, target_velocity, d);
            if closed.has_reached() && !was_reached {
                Self::log_reached(log, time, target_position, target_velocity);
            }
        }
        *kept = None;
        *last_step = Some(step);
    }

    #[cold]
    #[inline(never)]
    fn log_switch(log: &Logger, time: f64, d: &Decision) {
        log.event(&format!(
            "t = {time}: u changes sign to {} (switch {})",
            d.u, d.switch_count
        ));
    }

    #[cold]
    #[inline(never)]
    fn log_reached(log: &Logger, time: f64, target_position: f64, target_velocity: f64) {
        log.event(&format!(
            "t = {time}: target ({target_position}, {target_velocity}) reached"
        ));
    }
}
