//! The variable table of `TimeOptimalController` (docs/design.md section 6): the single
//! source of truth of its interface. The value reference of a variable is its
//! position here; append new variables at the end.
//!
//! The plant parameters (mass, force limit, friction shape, level bounds,
//! density, process) are the controller's *model* of the plant: the same
//! names and meanings as in `RandomFrictionPlant`, so that a user can set
//! both FMUs from one parameter set, or deliberately mismatch them.

use crate::types::{Actuator, Adaptation, Density, FrictionModel, Process, Rule, Structure};
use crate::{DEFAULT_EXPERIMENT, UNITS, shared};
use fmi_schema::{Enumeration, ModelInfo, Variable};

/// The variables, value reference = position.
pub const VARIABLES: &[Variable] = &[
    // Inputs.
    Variable::input_real("position", 0.0, "m", "Measured position x1 of the body (m); connect the plant's position."),
    Variable::input_real("velocity", 0.0, "m/s", "Measured velocity x2 of the body (m/s); connect the plant's velocity."),
    Variable::input_real(
        "target_position",
        1.0,
        "m",
        "Target position p_f (m). Changing it starts a new manoeuvre.",
    ),
    Variable::input_real(
        "target_velocity",
        0.0,
        "m/s",
        "Target velocity w_f (m/s) when passing target_position; 0 = come to rest there [60].",
    ),
    // Outputs: direct feedthrough from all inputs.
    Variable::output_real(
        "u",
        "",
        "Normalised control u = force/force_max in [-1, 1], held over the communication step; on a proportional actuator the step-average of the switched control.",
    )
    .min(-1.0)
    .max(1.0),
    Variable::output_real("force", "N", "Force demand u force_max (N); connect to the plant's force input."),
    Variable::output_integer(
        "region",
        "Where the state is (Theorem 8): -2 = R- (right of the switching region, u = -1), -1 = Q- (switching region, velocity > 0), 0 = at the target, 1 = Q+ (switching region, velocity < 0), 2 = R+ (left of it, u = +1).",
    )
    .min(-2.0)
    .max(2.0),
    Variable::output_boolean(
        "reached",
        "True while the state is within position_tolerance and velocity_tolerance of the target; the controller then holds it there.",
    ),
    Variable::output_real(
        "nu_hat",
        "",
        "The friction-level estimate nu_hat in use, from the decision rule (dimensionless, in (-1, 1)).",
    ),
    Variable::output_integer("switch_count", "Number of sign changes of u since the start of the simulation.").min(0.0),
    // Parameters: structure and sampling.
    Variable::parameter_enumeration(
        "structure",
        Structure::TYPE.name,
        Structure::ClosedLoopBangBang.item_name(),
        "Control structure: open_loop_expected_control (Ex. 9), open_loop_expected_switching (Ex. 10), closed_loop_bang_bang (Ex. 11), closed_loop_continuous (Ex. 12) or closed_loop_boundary_layer (extension).",
    ),
    Variable::parameter_enumeration(
        "actuator",
        Actuator::TYPE.name,
        Actuator::Proportional.item_name(),
        "Actuator: proportional (any u in [-1, 1]; switches inside a step are applied as duty cycles) or on_off (u in {-1, 0, 1} only).",
    ),
    Variable::parameter_real(
        "sample_period",
        0.0,
        "s",
        "Sample period h (s), >= 0, the controller's prediction horizon before its first step; 0 = the last communication step size.",
    )
    .min(0.0),
    // The controller's model of the plant.
    shared::MASS,
    shared::FORCE_MAX,
    shared::FRICTION_MODEL,
    shared::COULOMB_RATIO,
    shared::STRIBECK_VELOCITY,
    shared::STRIBECK_EXPONENT,
    shared::VISCOUS_K,
    shared::STICTION,
    shared::NU_MIN,
    shared::NU_MAX,
    shared::DENSITY,
    shared::DENSITY_MEAN,
    shared::DENSITY_STD,
    shared::BETA_A,
    shared::BETA_B,
    shared::TRIANGULAR_MODE,
    shared::DENSITY_SAMPLES,
    // The decision rule.
    Variable::parameter_enumeration(
        "rule",
        Rule::TYPE.name,
        Rule::Bayes.item_name(),
        "Decision rule for nu_hat: bayes, minimax_no_overshoot (nu_min), minimax_no_sliding (nu_max), minimax or fixed (nu_hat_fixed).",
    ),
    Variable::parameter_real(
        "loss_p",
        1.0,
        "",
        "Loss weight p > 0 of an estimate that is too low (sliding, slower arrival) [36].",
    ),
    Variable::parameter_real(
        "loss_q",
        1.0,
        "",
        "Loss weight q > 0 of an estimate that is too high (over-regulation, overshoot) [36].",
    ),
    Variable::parameter_real(
        "nu_hat_fixed",
        0.3,
        "",
        "The estimate nu_hat for rule = fixed, -1 < nu_hat_fixed < 1.",
    ),
    Variable::parameter_real(
        "nu_tilde_offset",
        0.1,
        "",
        "Band width nu_hat - nu_tilde > 0 of the continuous structures, grows with the plant's delay (Ex. 12); needs nu_tilde > -1.",
    ),
    // Generalisations (paper section 5) and terminal behaviour.
    Variable::parameter_real(
        "velocity_limit",
        0.0,
        "m/s",
        "Velocity limit b (m/s), >= 0: u = -1 above b, +1 below -b [56]-[59]; 0 = no limit.",
    )
    .min(0.0),
    Variable::parameter_real(
        "velocity_limit_tilde",
        0.0,
        "m/s",
        "Soft velocity limit b_tilde (m/s), 0 <= b_tilde <= b: between b_tilde and b the control ramps to -+1, so the cruise speed settles without chattering; 0 = same as velocity_limit (a hard limit).",
    )
    .min(0.0),
    Variable::parameter_real(
        "position_tolerance",
        1e-3,
        "m",
        "Arrival tolerance on the position (m), > 0: the target is reached within it.",
    ),
    Variable::parameter_real(
        "velocity_tolerance",
        1e-3,
        "m/s",
        "Arrival tolerance on the velocity (m/s), > 0.",
    ),
    // Open-loop structures: the start state and the Monte Carlo realisations.
    Variable::parameter_real(
        "start_position",
        0.0,
        "m",
        "Start position x1(0) (m) for which the open-loop structures plan their control.",
    ),
    Variable::parameter_real(
        "start_velocity",
        0.0,
        "m/s",
        "Start velocity x2(0) (m/s) for which the open-loop structures plan their control.",
    ),
    shared::PROCESS,
    shared::TAU,
    shared::ELL,
    Variable::parameter_integer(
        "mc_samples",
        1000,
        "Number N >= 1 of friction realisations the open-loop structures average over.",
    )
    .min(1.0),
    Variable::parameter_integer(
        "seed",
        1,
        "Seed (>= 0) of the random generator of the realisations (open-loop structures): the same seed gives the same control.",
    )
    .min(0.0),
    // The adaptive estimate (docs/design.md section 9).
    Variable::parameter_enumeration(
        "adaptation",
        Adaptation::TYPE.name,
        Adaptation::None.item_name(),
        "Adaptive estimate: none (nu_hat fixed before the manoeuvre by the rule, the paper's method) or posterior (the rule applied to the posterior of the level given the velocity readings, every step; closed-loop structures, any rule but fixed).",
    ),
    Variable::parameter_real(
        "credibility",
        0.999,
        "",
        "Level of the posterior's credible bounds, 0.5 < credibility < 1 (adaptation = posterior): minimax_no_overshoot takes the lower bound, so the estimate stays below the true level with this probability; minimax_no_sliding the upper.",
    ),
    Variable::parameter_real(
        "adaptation_noise",
        1e-4,
        "m/s",
        "Standard deviation (m/s), > 0, of a velocity reading as the adaptive estimate assumes it when velocity_noise is 0: a small model noise for exact readings (a noisy sensor is described by velocity_noise).",
    ),
    Variable::output_real(
        "nu_mean",
        "",
        "Posterior mean of the friction level (adaptation = posterior; with none, the prior's mean).",
    ),
    Variable::output_real(
        "nu_std",
        "",
        "Posterior standard deviation of the friction level (adaptation = posterior; with none, the prior's).",
    ),
    // The drive chain (docs/design.md section 10).
    Variable::parameter_real(
        "dead_time",
        0.0,
        "s",
        "Dead time d (s), 0 <= d <= 1 and at most 1000 communication steps, between the force output and the force on the body (fieldbus cycle, computation): the controller predicts the state at the instant its output takes effect; 0 = none.",
    )
    .min(0.0)
    .max(rtoc::control::chain::CHAIN_TIME_MAX),
    Variable::parameter_real(
        "actuator_time_constant",
        0.0,
        "s",
        "Time constant T_a (s), 0 <= T_a <= 1, of the drive's first-order force lag (current loop) T_a F' = force - F: the controller switches so that the lagged force switches where the law wants; 0 = none.",
    )
    .min(0.0)
    .max(rtoc::control::chain::CHAIN_TIME_MAX),
    Variable::parameter_real(
        "position_noise",
        0.0,
        "m",
        "Standard deviation (m), >= 0, of the position input as a reading (sensor noise; for an encoder of resolution r include r/sqrt(12)): > 0 turns on the state estimator; 0 = exact.",
    )
    .min(0.0),
    Variable::parameter_real(
        "velocity_noise",
        0.0,
        "m/s",
        "Standard deviation (m/s), >= 0, of the velocity input as a reading: > 0 turns on the state estimator (with adaptation = posterior, the adaptive estimate's likelihood of the readings instead of adaptation_noise); 0 = exact.",
    )
    .min(0.0),
    Variable::parameter_boolean(
        "velocity_input",
        true,
        "True: the velocity input is a velocity reading. False: the axis has no velocity sensor, the velocity input is ignored and the velocity is estimated from the positions (needs position_noise > 0).",
    ),
    Variable::output_real(
        "position_estimate",
        "m",
        "The position (m) the law acts on: the estimate from the readings, predicted to the instant the output takes effect (the position input itself in the ideal loop and with adaptation = posterior on noisy readings alone).",
    ),
    Variable::output_real(
        "velocity_estimate",
        "m/s",
        "The velocity (m/s) the law acts on: the estimate from the readings, predicted to the instant the output takes effect (the velocity input itself in the ideal loop and with adaptation = posterior on noisy readings alone, whose fitted velocity is internal).",
    ),
    // A load known only to a range (docs/design.md section 11).
    Variable::parameter_real(
        "mass_min",
        0.0,
        "kg",
        "Lightest mass the load may have (kg), 0 < mass_min <= mass: with mass_max the support of a load known only to a range (a payload, a gearbox); the rule then works over the mass and the level (minimax_no_overshoot brakes for the heaviest mass and the lowest level) and adaptation = posterior learns both. 0 = mass (the mass is known).",
    )
    .min(0.0),
    Variable::parameter_real(
        "mass_max",
        0.0,
        "kg",
        "Heaviest mass the load may have (kg), mass <= mass_max < inf (see mass_min); 0 = mass (the mass is known).",
    )
    .min(0.0),
    Variable::output_real(
        "mass_mean",
        "kg",
        "Posterior mean of the mass (kg): with mass_min < mass_max and adaptation = posterior at a constant level, learnt from the velocity readings; otherwise the mean of the mass uniform on its support (mass itself when it is known).",
    ),
    Variable::output_real(
        "mass_std",
        "kg",
        "Posterior standard deviation of the mass (kg), as mass_mean (0 when the mass is known).",
    ),
];

/// The model description of `TimeOptimalController`.
pub static INFO: ModelInfo = ModelInfo::new(
    "TimeOptimalController",
    "Random time-optimal control (Kulczycki) of a mass with uncertain friction: a sampled feedback law with direct feedthrough from position and velocity to the force demand, or an open-loop profile.",
    VARIABLES,
    &[
        Structure::TYPE,
        FrictionModel::TYPE,
        Density::TYPE,
        Rule::TYPE,
        Process::TYPE,
        Actuator::TYPE,
        Adaptation::TYPE,
    ],
    UNITS,
    DEFAULT_EXPERIMENT,
);

/// The variables the glue reads and writes, as handles checked against
/// [`VARIABLES`] when the crate is built (a misspelt or retyped name does
/// not compile).
pub mod var {
    use super::VARIABLES as T;
    use crate::params::Shared;
    use crate::types::{Actuator, Adaptation, Rule, Structure};
    use fmi_runtime::{BooleanVar, EnumVar, IntegerVar, RealVar};

    /// `position`.
    pub const POSITION: RealVar = RealVar::named(T, "position");
    /// `velocity`.
    pub const VELOCITY: RealVar = RealVar::named(T, "velocity");
    /// `target_position`.
    pub const TARGET_POSITION: RealVar = RealVar::named(T, "target_position");
    /// `target_velocity`.
    pub const TARGET_VELOCITY: RealVar = RealVar::named(T, "target_velocity");
    /// `u`.
    pub const U: RealVar = RealVar::named(T, "u");
    /// `force`.
    pub const FORCE: RealVar = RealVar::named(T, "force");
    /// `region`.
    pub const REGION: IntegerVar = IntegerVar::named(T, "region");
    /// `reached`.
    pub const REACHED: BooleanVar = BooleanVar::named(T, "reached");
    /// `nu_hat`.
    pub const NU_HAT: RealVar = RealVar::named(T, "nu_hat");
    /// `switch_count`.
    pub const SWITCH_COUNT: IntegerVar = IntegerVar::named(T, "switch_count");
    /// `structure`.
    pub const STRUCTURE: EnumVar<Structure> = EnumVar::named(T, "structure");
    /// `actuator`.
    pub const ACTUATOR: EnumVar<Actuator> = EnumVar::named(T, "actuator");
    /// `sample_period`.
    pub const SAMPLE_PERIOD: RealVar = RealVar::named(T, "sample_period");
    /// `rule`.
    pub const RULE: EnumVar<Rule> = EnumVar::named(T, "rule");
    /// `loss_p`.
    pub const LOSS_P: RealVar = RealVar::named(T, "loss_p");
    /// `loss_q`.
    pub const LOSS_Q: RealVar = RealVar::named(T, "loss_q");
    /// `nu_hat_fixed`.
    pub const NU_HAT_FIXED: RealVar = RealVar::named(T, "nu_hat_fixed");
    /// `nu_tilde_offset`.
    pub const NU_TILDE_OFFSET: RealVar = RealVar::named(T, "nu_tilde_offset");
    /// `velocity_limit`.
    pub const VELOCITY_LIMIT: RealVar = RealVar::named(T, "velocity_limit");
    /// `velocity_limit_tilde`.
    pub const VELOCITY_LIMIT_TILDE: RealVar = RealVar::named(T, "velocity_limit_tilde");
    /// `position_tolerance`.
    pub const POSITION_TOLERANCE: RealVar = RealVar::named(T, "position_tolerance");
    /// `velocity_tolerance`.
    pub const VELOCITY_TOLERANCE: RealVar = RealVar::named(T, "velocity_tolerance");
    /// `start_position`.
    pub const START_POSITION: RealVar = RealVar::named(T, "start_position");
    /// `start_velocity`.
    pub const START_VELOCITY: RealVar = RealVar::named(T, "start_velocity");
    /// `mc_samples`.
    pub const MC_SAMPLES: IntegerVar = IntegerVar::named(T, "mc_samples");
    /// `adaptation`.
    pub const ADAPTATION: EnumVar<Adaptation> = EnumVar::named(T, "adaptation");
    /// `credibility`.
    pub const CREDIBILITY: RealVar = RealVar::named(T, "credibility");
    /// `adaptation_noise`.
    pub const ADAPTATION_NOISE: RealVar = RealVar::named(T, "adaptation_noise");
    /// `nu_mean`.
    pub const NU_MEAN: RealVar = RealVar::named(T, "nu_mean");
    /// `nu_std`.
    pub const NU_STD: RealVar = RealVar::named(T, "nu_std");
    /// `dead_time`.
    pub const DEAD_TIME: RealVar = RealVar::named(T, "dead_time");
    /// `actuator_time_constant`.
    pub const ACTUATOR_TIME_CONSTANT: RealVar = RealVar::named(T, "actuator_time_constant");
    /// `position_noise`.
    pub const POSITION_NOISE: RealVar = RealVar::named(T, "position_noise");
    /// `velocity_noise`.
    pub const VELOCITY_NOISE: RealVar = RealVar::named(T, "velocity_noise");
    /// `velocity_input`.
    pub const VELOCITY_INPUT: BooleanVar = BooleanVar::named(T, "velocity_input");
    /// `position_estimate`.
    pub const POSITION_ESTIMATE: RealVar = RealVar::named(T, "position_estimate");
    /// `velocity_estimate`.
    pub const VELOCITY_ESTIMATE: RealVar = RealVar::named(T, "velocity_estimate");
    /// `mass_min`.
    pub const MASS_MIN: RealVar = RealVar::named(T, "mass_min");
    /// `mass_max`.
    pub const MASS_MAX: RealVar = RealVar::named(T, "mass_max");
    /// `mass_mean`.
    pub const MASS_MEAN: RealVar = RealVar::named(T, "mass_mean");
    /// `mass_std`.
    pub const MASS_STD: RealVar = RealVar::named(T, "mass_std");
    /// The parameters shared with the plant.
    pub const SHARED: Shared = Shared::of(T);
}
