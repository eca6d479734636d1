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

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::variables::var;
use crate::failure::{Failure, Keyed};
use crate::params;
use crate::types;
use fmi_runtime::{Experiment, Logger, Model, Values};
use fmi_schema::ModelInfo;
use rtoc::bound;
use rtoc::control::chain::{Chain, ChainMemory, ChainParams, Step};
use rtoc::control::controller::{
    Actuator, ClosedLoop, ControllerParams, Decision, InputError, Inputs, Memory as LoopMemory,
};
use rtoc::control::decision::Rule;
use rtoc::control::law::{LawParams, Structure, VelocityLimit};
use rtoc::control::load::{AccelRange, MassSupport};
use rtoc::control::openloop::{OpenLoop, OpenLoopKind, OpenLoopParams};
use rtoc::control::oracle::Mechanics;
use rtoc::control::posterior::{self, AdaptationParams, Estimator, Memory as LevelMemory};
use rtoc::error::{Key, ParamError, non_negative, positive};
use rtoc::plant::process::{FrictionProcess, ProcessKind};

/// An open-loop profile (shared: it never changes once planned), the time
/// it starts at and the target it was planned for.
#[derive(Clone, Debug, PartialEq)]
struct Plan {
    profile: Arc<OpenLoop>,
    start_time: f64,
    /// The target inputs' values at initialisation.
    target: (f64, f64),
}

/// The `TimeOptimalController` model.
#[derive(Clone, Debug, PartialEq)]
pub struct Controller {
    force_max: f64,
    /// The closed loop; for the open-loop structures it only classifies the
    /// state (region, reached) and counts the sign changes.
    closed: ClosedLoop,
    plan: Option<Plan>,
    /// The drive chain's compensation (docs/design.md section 10), when
    /// the chain is not ideal.
    chain: Option<Chain>,
    actuator: Actuator,
    sample_period: Option<f64>,
    last_step: Option<f64>,
    /// The prior's mean and standard deviation (`nu_mean`, `nu_std`
    /// without adaptation).
    prior_moments: (f64, f64),
    /// The told mass and its support (`mass_mean`, `mass_std`: the
    /// support's moments without what the adaptive estimate learns).
    mass: MassSupport,
    /// The last decision and what it was made from, so that `fmi2DoStep`
    /// commits the decision the master read without evaluating the law a
    /// second time. Measured (`cargo xtask bench`, instructions per step):
    /// bang-bang with Coulomb friction 1076 without it, 831 with it; the
    /// boundary layer with Stribeck friction 2615 and 1599. Used only for
    /// the same inputs (bit for bit), period and time; derived, so not part
    /// of the FMU state.
    memo: Option<Memo>,
    /// `true` once the constant outputs of a loop without adaptation
    /// (`nu_hat`, `nu_mean`, `nu_std`) are written.
    estimate_shown: bool,
    /// `true` once the constant outputs of a mass the estimate does not
    /// learn (`mass_mean`, `mass_std`) are written.
    mass_shown: bool,
    /// The drive chain's evaluation behind the memo's decision, if there
    /// is a chain (what `fmi2DoStep` commits, and the estimates shown).
    chain_step: Option<Box<Step>>,
}

/// A decision and what it was made from.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Memo {
    time: f64,
    inputs: Inputs,
    period: Option<f64>,
    decision: Decision,
}

impl Memo {
    /// Whether this decision is the one for `inputs` (the same bits),
    /// `period` and `time` (the master's communication point and the
    /// instance's clock may differ in the last bits: t + h against the next
    /// point).
    fn answers(&self, time: f64, inputs: &Inputs, period: Option<f64>) -> bool {
        // field by field: an array of the bits each would be built on the stack
        let same = |a: f64, b: f64| a.to_bits() == b.to_bits();
        let (m, i) = (&self.inputs, inputs);
        same(m.position, i.position)
            && same(m.velocity, i.velocity)
            && same(m.target_position, i.target_position)
            && same(m.target_velocity, i.target_velocity)
            && self.period.map(f64::to_bits) == period.map(f64::to_bits)
            && (self.time - time).abs() <= 1e-12 * time.abs().max(1.0)
    }
}

/// A model error from an input the controller cannot act on (out of line:
/// the hot path only passes the decision on).
#[cold]
#[inline(never)]
fn input_failed(e: InputError) -> Failure {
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

/// The adaptive estimate's settings for `adaptation = posterior`, or
/// `None` for `none`. `credibility` and `adaptation_noise` are checked
/// whatever the setting.
fn adaptation(
    v: &Values,
    kind: &Kind,
    rule: Rule,
    prior: &rtoc::density::Density,
    (a_max, range): (f64, AccelRange),
    shape: rtoc::friction::FrictionShape,
) -> Result<Option<Estimator>, ParamError> {
    let (credibility, noise) = (v.real(var::CREDIBILITY), v.real(var::ADAPTATION_NOISE));
    posterior::check(credibility, noise)?;
    if params::item(v, var::ADAPTATION)? == types::Adaptation::None {
        return Ok(None);
    }
    if matches!(kind, Kind::Open(_)) {
        return Err(ParamError::new(
            "adaptation",
            "posterior",
            "none for the open-loop structures (their control is planned before the motion)",
        ));
    }
    let memory = match var::SHARED.process(v)? {
        ProcessKind::Constant => LevelMemory::Constant,
        ProcessKind::Ou { tau } => LevelMemory::Ou {
            tau: positive("tau", tau)?,
        },
        ProcessKind::Position { ell } => LevelMemory::Position {
            ell: positive("ell", ell)?,
        },
    };
    Estimator::new(AdaptationParams {
        prior: prior.clone(),
        rule,
        credibility,
        // a noisy velocity reading: its noise is the likelihood's
        noise: match v.real(var::VELOCITY_NOISE) {
            n if n > 0.0 => n,
            _ => noise,
        },
        memory,
        a_max,
        shape,
    })
    .and_then(|e| e.with_mass_range(range))
    .map(Some)
}

impl Controller {
    #[inline(always)]
    fn inputs(&self, v: &Values) -> Inputs {
        let [position, velocity, target_position, target_velocity] = v.reals([
            var::POSITION,
            var::VELOCITY,
            var::TARGET_POSITION,
            var::TARGET_VELOCITY,
        ]);
        Inputs {
            position,
            velocity,
            target_position,
            target_velocity,
        }
    }

    fn period(&self) -> Option<f64> {
        self.sample_period.or(self.last_step)
    }

    /// The decision at `time` for the current inputs: what the outputs
    /// show and what `fmi2DoStep` commits.
    #[inline(always)]
    fn decide(&mut self, inputs: &Inputs, time: f64) -> Result<Decision, Failure> {
        let inputs = *inputs;
        let period = self.period();
        if let Some(m) = &self.memo
            && m.answers(time, &inputs, period)
        {
            return Ok(m.decision);
        }
        let d = match &self.plan {
            None if self.chain.is_some() => self.chained(time, &inputs, period),
            None => self.closed.evaluate(time, &inputs, period),
            Some(plan) => self.planned(plan, time, &inputs, period),
        };
        let decision = d.map_err(input_failed)?;
        self.memo = Some(Memo {
            time,
            inputs,
            period,
            decision,
        });
        Ok(decision)
    }

    /// The decision through the drive chain, its step kept for the commit.
    #[inline(never)]
    fn chained(
        &mut self,
        time: f64,
        inputs: &Inputs,
        h: Option<f64>,
    ) -> Result<Decision, InputError> {
        let Some(chain) = &self.chain else {
            return self.closed.evaluate(time, inputs, h);
        };
        let step = chain.evaluate(&self.closed, time, inputs, h)?;
        let decision = step.decision;
        match &mut self.chain_step {
            Some(kept) => **kept = step,
            None => self.chain_step = Some(Box::new(step)),
        }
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

    /// The drive chain the parameters describe: `None` for the ideal one.
    fn chain(
        v: &Values,
        kind: &Kind,
        closed: &mut ClosedLoop,
    ) -> Result<Option<Chain>, ParamError> {
        let params = ChainParams {
            dead_time: v.real(var::DEAD_TIME),
            actuator_time_constant: v.real(var::ACTUATOR_TIME_CONSTANT),
            position_noise: v.real(var::POSITION_NOISE),
            velocity_noise: v.real(var::VELOCITY_NOISE),
            velocity_input: v.boolean(var::VELOCITY_INPUT),
        };
        params.validate()?;
        if params.is_ideal() {
            return Ok(None);
        }
        if matches!(kind, Kind::Open(_))
            && let Some((name, value)) = params.non_ideal().next()
        {
            return Err(ParamError::new(
                name,
                value,
                bound![
                    "0 (true for ",
                    Key("velocity_input"),
                    ") with an open-loop structure: only the closed-loop structures compensate \
                     the drive chain"
                ],
            ));
        }
        if closed.posterior().is_some() {
            // without a velocity sensor the level is learnt from the
            // positions, by the chain's law (a lag, Coulomb friction)
            if !params.velocity_input && !Chain::learns_from_positions(&params, closed) {
                return Err(ParamError::new(
                    "velocity_input",
                    "false",
                    bound![
                        "true with ",
                        Key("adaptation"),
                        " = posterior, unless ",
                        Key("actuator_time_constant"),
                        " > 0 and ",
                        Key("friction_model"),
                        " = coulomb (the level is then learnt from the ",
                        Key("position"),
                        " readings)"
                    ],
                ));
            }
            // noisy readings alone it fits itself, without the chain
            if !params.delays_the_force() {
                return Ok(None);
            }
        }
        Chain::new(params, closed).map(Some)
    }

    fn open_loop(
        v: &Values,
        experiment: &Experiment,
        log: &Logger,
        kind: OpenLoopKind,
        closed: &ClosedLoop,
        mechanics: Mechanics,
        actuator: Actuator,
    ) -> Result<Plan, Failure> {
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
        let samples = usize::try_from(samples).map_err(|_| {
            ParamError::new("mc_samples", samples, bound![Key("mc_samples"), " >= 1"])
        })?;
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
            profile: Arc::new(profile),
            start_time: experiment.start_time,
            target,
        })
    }
}

/// The memory of the controller: the closed loop's, the last step size
/// and, for an open loop, the target it was planned for (the profile is
/// planned again from it, the parameters and the seed).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerMemory {
    closed: LoopMemory,
    last_step: Option<f64>,
    planned_target: Option<(f64, f64)>,
    /// The drive chain's memory (issued commands, the estimate), if any.
    chain: Option<ChainMemory>,
}

impl Model for Controller {
    type Memory = ControllerMemory;

    fn info() -> &'static ModelInfo {
        &super::variables::INFO
    }

    fn memory(&self) -> ControllerMemory {
        ControllerMemory {
            closed: self.closed.memory(),
            last_step: self.last_step,
            planned_target: self.plan.as_ref().map(|p| p.target),
            chain: self.chain.as_ref().map(Chain::memory),
        }
    }

    /// The same parameters: the curves, the chain's tables and an open
    /// loop's profile are this model's (shared); an open loop planned for
    /// another target is planned again (`restore`).
    fn reuse(&self, _v: &Values, memory: ControllerMemory) -> Result<Self, ControllerMemory> {
        let planned = |p: &Plan| {
            let (a, b) = (
                p.target,
                memory.planned_target.unwrap_or((f64::NAN, f64::NAN)),
            );
            a.0.to_bits() == b.0.to_bits() && a.1.to_bits() == b.1.to_bits()
        };
        if self.plan.as_ref().is_some_and(|p| !planned(p))
            || self.plan.is_none() != memory.planned_target.is_none()
        {
            return Err(memory);
        }
        let mut controller = self.clone();
        controller.put_back(memory);
        Ok(controller)
    }

    crate::translational_calls!();
}

impl Keyed for Controller {
    fn restore_keyed(
        v: &Values,
        experiment: &Experiment,
        memory: ControllerMemory,
        log: &Logger,
    ) -> Result<Self, Failure> {
        let mut planned = v.clone();
        if let Some((position, velocity)) = memory.planned_target {
            planned.set_real(var::TARGET_POSITION, position);
            planned.set_real(var::TARGET_VELOCITY, velocity);
        }
        let mut controller = Self::initialize_keyed(&planned, experiment, log)?;
        controller.put_back(memory);
        Ok(controller)
    }

    fn initialize_keyed(
        v: &Values,
        experiment: &Experiment,
        log: &Logger,
    ) -> Result<Self, Failure> {
        let s = var::SHARED;
        let force_max = v.real(s.force_max);
        let mass = MassSupport::from_parameters(
            v.real(s.mass),
            v.real(var::MASS_MIN),
            v.real(var::MASS_MAX),
        )?;
        let (a_max, range) = mass.accel(force_max)?;
        let shape = s.friction_shape(v)?;
        let density = s.density(v)?;
        let nu_hat = rule(v)?.estimate(&density)?;
        let kind = structure(v)?;
        if matches!(kind, Kind::Open(_)) && !mass.is_point() {
            let (name, value) = if mass.min != mass.mass {
                ("mass_min", v.real(var::MASS_MIN))
            } else {
                ("mass_max", v.real(var::MASS_MAX))
            };
            return Err(ParamError::real(
                name,
                value,
                bound![
                    "0 or ",
                    Key("mass"),
                    format!(" = {} with an open-loop structure (a known ", mass.mass),
                    Key("mass"),
                    ": its plan draws realisations of the level for the told ",
                    Key("mass"),
                    ")"
                ],
            )
            .into());
        }
        let estimator = adaptation(v, &kind, rule(v)?, &density, (a_max, range), shape)?;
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
                // the told mass's, or the one the rule picks from its support
                a_max: rule(v)?.acceleration(a_max, range),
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
        })?
        .with_mass_range(range)?;
        let mut closed = match estimator {
            None => closed,
            Some(e) => {
                log.event("adaptation: nu_hat follows the posterior of the level");
                closed.with_adaptation(e)?
            }
        };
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
        let chain = Self::chain(v, &kind, &mut closed)?;
        log.event(&format!("nu_hat = {nu_hat}"));
        Ok(Self {
            force_max,
            closed,
            plan,
            chain,
            actuator,
            sample_period: (sample_period > 0.0).then_some(sample_period),
            last_step: None,
            prior_moments: posterior::moments(&density),
            mass,
            memo: None,
            estimate_shown: false,
            mass_shown: false,
            chain_step: None,
        })
    }

    fn calculate_outputs_keyed(
        &mut self,
        v: &mut Values,
        time: f64,
        _log: &Logger,
    ) -> Result<(), Failure> {
        let inputs = self.inputs(v);
        let d = self.decide(&inputs, time)?;
        let (x, x2) = match &self.chain_step {
            Some(step) => (step.predicted.x, step.predicted.v),
            None => (inputs.position, inputs.velocity),
        };
        v.set_reals([
            (var::U, d.u),
            (var::FORCE, d.u * self.force_max),
            (var::POSITION_ESTIMATE, x),
            (var::VELOCITY_ESTIMATE, x2),
        ]);
        // the estimate's outputs change only while adapting: without
        // adaptation they are written once
        if !self.estimate_shown {
            let step = self.chain_step.as_deref();
            // the levels the position readings leave, as a uniform density
            let (mean, std) = match (step.and_then(Step::levels), self.closed.posterior()) {
                (Some(l), _) => (0.5 * (l.lo + l.hi), (l.hi - l.lo) / 12f64.sqrt()),
                (None, Some(s)) => (s.mean, s.std),
                (None, None) => self.prior_moments,
            };
            v.set_reals([
                (var::NU_HAT, step.map_or(self.closed.nu_hat(), |s| s.level)),
                (var::NU_MEAN, mean),
                (var::NU_STD, std),
            ]);
            self.estimate_shown = self.closed.posterior().is_none() && self.chain.is_none();
        }
        // the mass's outputs change only while the adaptive estimate learns
        // it (a support): else they are written once
        if !self.mass_shown {
            let (mean, std) = match self.closed.load() {
                Some(l) if !self.mass.is_point() => {
                    (self.mass.mass * l.mass.0, self.mass.mass * l.mass.1)
                }
                _ => self.mass.moments(),
            };
            v.set_reals([(var::MASS_MEAN, mean), (var::MASS_STD, std)]);
            self.mass_shown = self.mass.is_point() || self.closed.load().is_none();
        }
        v.set_integer(var::REGION, d.region.code());
        v.set_boolean(var::REACHED, d.reached);
        v.set_integer(
            var::SWITCH_COUNT,
            i32::try_from(d.switch_count).unwrap_or(i32::MAX),
        );
        Ok(())
    }

    fn do_step_keyed(
        &mut self,
        v: &mut Values,
        time: f64,
        step: f64,
        log: &Logger,
    ) -> Result<(), Failure> {
        let inputs = self.inputs(v);
        let d = self.decide(&inputs, time)?;
        if let Some(chain) = &self.chain {
            // the step's own size: the decision used the last one's
            chain.check_step(step).map_err(input_failed)?;
        }
        self.commit(&inputs, time, step, &d, log);
        Ok(())
    }
}

impl Controller {
    /// Puts back the memory of a saved state, into a model of the saved
    /// one's parameters, and clears what was derived from the steps before
    /// (the memo, the chain's kept step, whether the estimate is shown): as
    /// after `initialize`.
    fn put_back(&mut self, memory: ControllerMemory) {
        self.closed.restore(memory.closed);
        if let (Some(chain), Some(m)) = (self.chain.as_mut(), memory.chain) {
            chain.restore(m);
        }
        self.last_step = memory.last_step;
        self.memo = None;
        self.estimate_shown = false;
        self.chain_step = None;
    }

    /// Makes `d`, the decision for the step from `time`, the closed loop's
    /// memory (the latch and the sign-change count).
    fn commit(&mut self, inputs: &Inputs, time: f64, step: f64, d: &Decision, log: &Logger) {
        let closed = &mut self.closed;
        if d.switch_count > closed.switch_count() {
            Self::log_switch(log, time, d);
        }
        let was_reached = closed.has_reached();
        // decide() has just evaluated the chain's step for these inputs
        match (&mut self.chain, &self.chain_step) {
            (Some(chain), Some(s)) => chain.commit(closed, time, s),
            _ => closed.commit(time, inputs, d),
        }
        if closed.has_reached() && !was_reached {
            Self::log_reached(log, time, inputs.target_position, inputs.target_velocity);
        }
        self.last_step = Some(step);
        // the closed loop's memory changed
        self.memo = None;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// `fmi2DoStep` commits the decision for the inputs it steps with, even
    /// when the outputs were last computed for others: the controls −1 (from
    /// rest beyond the target) then +1 (from rest before it) are one sign
    /// change, whatever +1 was computed before the first step.
    #[test]
    fn a_step_commits_the_decision_for_its_inputs() {
        let log = Logger::silent();
        let mut v = Values::start(Controller::info());
        v.set_real(var::SAMPLE_PERIOD, 1e-3);
        v.set_real(var::TARGET_POSITION, 1.0);
        let mut c = Controller::initialize(&v, &Experiment::default(), &log).unwrap();
        let outputs_at = |c: &mut Controller, v: &mut Values, position: f64, time: f64| {
            v.set_real(var::POSITION, position);
            c.calculate_outputs(v, time, &log).unwrap();
            (v.real(var::U), v.integer(var::SWITCH_COUNT))
        };
        assert_eq!(outputs_at(&mut c, &mut v, 0.0, 0.0), (1.0, 0));
        v.set_real(var::POSITION, 2.0);
        c.do_step(&mut v, 0.0, 1e-3, &log).unwrap();
        assert_eq!(outputs_at(&mut c, &mut v, 0.0, 1e-3), (1.0, 1));
    }
}
