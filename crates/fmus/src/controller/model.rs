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

use crate::params;
use fmi2_export::{
    BooleanVar, Experiment, IntegerVar, Logger, Model, ModelError, ModelInfo, RealVar, Values,
};
use rtoc::control::controller::{
    Actuator, ClosedLoop, ControllerParams, Decision, InputError, Inputs,
};
use rtoc::control::decision::Rule;
use rtoc::control::law::{LawParams, Structure, VelocityLimit};
use rtoc::control::openloop::{OpenLoop, OpenLoopKind, OpenLoopParams};
use rtoc::control::oracle::Mechanics;
use rtoc::control::posterior::{self, AdaptationParams, Estimator, Memory};
use rtoc::error::{ParamError, non_negative, positive};
use rtoc::plant::process::{FrictionProcess, ProcessKind};

/// The variables read or written every step, checked once for their type.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Refs {
    position: RealVar,
    velocity: RealVar,
    target_position: RealVar,
    target_velocity: RealVar,
    u: RealVar,
    force: RealVar,
    region: IntegerVar,
    reached: BooleanVar,
    nu_hat: RealVar,
    switch_count: IntegerVar,
}

impl Refs {
    /// The variables by name, checked for their type.
    #[cfg(test)]
    fn resolve(info: &ModelInfo) -> Self {
        fn found<T>(var: Option<T>, name: &str) -> T {
            var.unwrap_or_else(|| panic!("`{name}` missing from the table or of another type"))
        }
        let real = |name: &str| found(RealVar::of(info, name), name);
        Self {
            position: real("position"),
            velocity: real("velocity"),
            target_position: real("target_position"),
            target_velocity: real("target_velocity"),
            u: real("u"),
            force: real("force"),
            region: found(IntegerVar::of(info, "region"), "region"),
            reached: found(BooleanVar::of(info, "reached"), "reached"),
            nu_hat: real("nu_hat"),
            switch_count: found(IntegerVar::of(info, "switch_count"), "switch_count"),
        }
    }
}

/// The variables read or written every step: the table's first ten (their
/// value references are part of the model description; the tests check
/// these against the table). Constants, so that one length check covers
/// every access.
const REFS: Refs = Refs {
    position: RealVar::known(0),
    velocity: RealVar::known(1),
    target_position: RealVar::known(2),
    target_velocity: RealVar::known(3),
    u: RealVar::known(4),
    force: RealVar::known(5),
    region: IntegerVar::known(6),
    reached: BooleanVar::known(7),
    nu_hat: RealVar::known(8),
    switch_count: IntegerVar::known(9),
};

/// The posterior's outputs (appended to the table after the adaptive
/// estimate's parameters; the tests check them against the table).
const NU_MEAN: RealVar = RealVar::known(49);
const NU_STD: RealVar = RealVar::known(50);

/// The number of variables [`REFS`] covers.
const HOT: usize = 10;

/// Panics unless `v` holds the [`REFS`] (it always does: the values are
/// built from the same table): checked once so that the accesses after it
/// need no bounds check of their own.
#[inline(always)]
fn holds_refs(v: &Values) {
    if v.len() < HOT {
        too_few_variables(v.len());
    }
}

#[cold]
#[inline(never)]
fn too_few_variables(n: usize) -> ! {
    panic!("{n} values for the controller's {HOT} step variables")
}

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
    /// The prior's mean and standard deviation (`nu_mean`, `nu_std`
    /// without adaptation).
    prior_moments: (f64, f64),
    /// The last decision and what it was made from, so that `fmi2DoStep`
    /// commits the decision the master read without evaluating the law a
    /// second time: measured, the second evaluation costs 480 of 1076
    /// instructions per step (bang-bang, Coulomb) and 1300 of 2615
    /// (boundary layer, Stribeck). Used only for the same inputs, period and
    /// time; derived, so not part of the FMU state.
    #[serde(skip)]
    memo: Option<Memo>,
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
        let bits = |i: &Inputs| {
            [i.position, i.velocity, i.target_position, i.target_velocity].map(f64::to_bits)
        };
        bits(&self.inputs) == bits(inputs)
            && self.period.map(f64::to_bits) == period.map(f64::to_bits)
            && (self.time - time).abs() <= 1e-12 * time.abs().max(1.0)
    }
}

/// A model error from an input the controller cannot act on (out of line:
/// the hot path only passes the decision on).
#[cold]
#[inline(never)]
fn input_failed(e: InputError) -> ModelError {
    e.into()
}

fn rule(v: &Values) -> Result<Rule, ParamError> {
    let (p, q) = (v.real("loss_p"), v.real("loss_q"));
    Ok(match v.enumeration("rule") {
        "bayes" => Rule::Bayes { p, q },
        "minimax_no_overshoot" => Rule::MinimaxNoOvershoot,
        "minimax_no_sliding" => Rule::MinimaxNoSliding,
        "minimax" => Rule::Minimax { p, q },
        "fixed" => Rule::Fixed(v.real("nu_hat_fixed")),
        other => {
            return Err(ParamError::new(
                "rule",
                other,
                "bayes, minimax_no_overshoot, minimax_no_sliding, minimax or fixed",
            ));
        }
    })
}

enum Kind {
    Closed(Structure),
    Open(OpenLoopKind),
}

fn structure(v: &Values) -> Result<Kind, ParamError> {
    Ok(match v.enumeration("structure") {
        "open_loop_expected_control" => Kind::Open(OpenLoopKind::ExpectedControl),
        "open_loop_expected_switching" => Kind::Open(OpenLoopKind::ExpectedSwitching),
        "closed_loop_bang_bang" => Kind::Closed(Structure::BangBang),
        "closed_loop_continuous" => Kind::Closed(Structure::Continuous),
        "closed_loop_boundary_layer" => Kind::Closed(Structure::BoundaryLayer),
        other => {
            return Err(ParamError::new(
                "structure",
                other,
                "one of the structure enumeration's items",
            ));
        }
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
    a_max: f64,
    shape: rtoc::friction::FrictionShape,
) -> Result<Option<Estimator>, ParamError> {
    let (credibility, noise) = (v.real("credibility"), v.real("adaptation_noise"));
    posterior::check(credibility, noise)?;
    if v.enumeration("adaptation") != "posterior" {
        return Ok(None);
    }
    if matches!(kind, Kind::Open(_)) {
        return Err(ParamError::new(
            "adaptation",
            "posterior",
            "none for the open-loop structures (their control is planned before the motion)",
        ));
    }
    let memory = match params::process(v)? {
        ProcessKind::Constant => Memory::Constant,
        ProcessKind::Ou { tau } => Memory::Ou {
            tau: positive("tau", tau)?,
        },
        ProcessKind::Position { ell } => Memory::Position {
            ell: positive("ell", ell)?,
        },
    };
    Estimator::new(AdaptationParams {
        prior: prior.clone(),
        rule,
        credibility,
        noise,
        memory,
        a_max,
        shape,
    })
    .map(Some)
}

impl Controller {
    #[inline(always)]
    fn inputs(&self, v: &Values) -> Inputs {
        holds_refs(v);
        Inputs {
            position: v.real_of(REFS.position),
            velocity: v.real_of(REFS.velocity),
            target_position: v.real_of(REFS.target_position),
            target_velocity: v.real_of(REFS.target_velocity),
        }
    }

    fn period(&self) -> Option<f64> {
        self.sample_period.or(self.last_step)
    }

    /// The decision at `time` for the current inputs: what the outputs
    /// show and what `fmi2DoStep` commits.
    #[inline(always)]
    fn decide(&mut self, v: &Values, time: f64) -> Result<Decision, ModelError> {
        let inputs = self.inputs(v);
        let period = self.period();
        if let Some(m) = &self.memo
            && m.answers(time, &inputs, period)
        {
            return Ok(m.decision);
        }
        let d = match &self.plan {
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
        let samples = v.integer("mc_samples");
        let samples = usize::try_from(samples)
            .ok()
            .filter(|n| *n >= 1)
            .ok_or_else(|| ParamError::new("mc_samples", samples, "1 <= mc_samples"))?;
        let density = params::density(v)?;
        let seed = params::seed(v)?;
        let process =
            FrictionProcess::new(params::process(v)?, &density, seed, experiment.start_time)?;
        let start = (v.real("start_position"), v.real("start_velocity"));
        let target = (v.real("target_position"), v.real("target_velocity"));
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
        let mass = positive("mass", v.real("mass"))?;
        let force_max = positive("force_max", v.real("force_max"))?;
        let a_max = params::a_max(mass, force_max)?;
        let shape = params::friction_shape(v)?;
        let density = params::density(v)?;
        let nu_hat = rule(v)?.estimate(&density)?;
        let kind = structure(v)?;
        let estimator = adaptation(v, &kind, rule(v)?, &density, a_max, shape)?;
        let actuator = match v.enumeration("actuator") {
            "on_off" => Actuator::OnOff,
            _ => Actuator::Proportional,
        };
        let sample_period = non_negative("sample_period", v.real("sample_period"))?;
        // checked whatever the structure: a bad value is an error even where unused
        params::seed(v)?;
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
                nu_tilde_offset: v.real("nu_tilde_offset"),
                velocity_limit: VelocityLimit::from_parameters(
                    v.real("velocity_limit"),
                    v.real("velocity_limit_tilde"),
                )?,
            },
            actuator: if matches!(kind, Kind::Open(_)) {
                Actuator::Proportional
            } else {
                actuator
            },
            position_tolerance: v.real("position_tolerance"),
            velocity_tolerance: v.real("velocity_tolerance"),
        })?;
        let closed = match estimator {
            None => closed,
            Some(e) => {
                log.event("adaptation: nu_hat follows the posterior of the level");
                closed.with_adaptation(e)?
            }
        };
        let plan = match kind {
            Kind::Closed(_) => None,
            Kind::Open(k) => {
                let stiction = non_negative("stiction", v.real("stiction"))?;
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
            prior_moments: posterior::moments(&density),
            memo: None,
        })
    }

    fn calculate_outputs(
        &mut self,
        v: &mut Values,
        time: f64,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        holds_refs(v);
        let d = self.decide(v, time)?;
        let r = REFS;
        v.set_real_of(r.u, d.u);
        v.set_real_of(r.force, d.u * self.force_max);
        v.set_integer_of(r.region, d.region.code());
        v.set_boolean_of(r.reached, d.reached);
        v.set_real_of(r.nu_hat, self.closed.nu_hat());
        let (mean, std) = match self.closed.posterior() {
            Some(s) => (s.mean, s.std),
            None => self.prior_moments,
        };
        v.set_real_of(NU_MEAN, mean);
        v.set_real_of(NU_STD, std);
        v.set_integer_of(
            r.switch_count,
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
        let d = self.decide(v, time)?;
        self.commit(v, time, step, &d, log);
        Ok(())
    }
}

impl Controller {
    /// Makes `d`, the decision for the step from `time`, the closed loop's
    /// memory (the latch and the sign-change count).
    fn commit(&mut self, v: &Values, time: f64, step: f64, d: &Decision, log: &Logger) {
        let inputs = self.inputs(v);
        let closed = &mut self.closed;
        if d.switch_count > closed.switch_count() {
            Self::log_switch(log, time, d);
        }
        let was_reached = closed.has_reached();
        closed.commit(time, &inputs, d);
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

    /// The constant value references are the table's.
    #[test]
    fn refs_are_the_tables() {
        assert_eq!(Refs::resolve(Controller::info()), REFS);
        let info = Controller::info();
        assert_eq!(RealVar::of(info, "nu_mean"), Some(NU_MEAN));
        assert_eq!(RealVar::of(info, "nu_std"), Some(NU_STD));
        assert!(Controller::info().variables.len() >= HOT);
    }
}
