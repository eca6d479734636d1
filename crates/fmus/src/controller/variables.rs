//! The variable table of `TimeOptimalController` (docs/design.md section 6): the single
//! source of truth of its interface. The value reference of a variable is its
//! position here; append new variables at the end.
//!
//! The plant parameters (mass, force limit, friction shape, level bounds,
//! density, process) are the controller's *model* of the plant: the same
//! names and meanings as in `RandomFrictionPlant`, so that a user can set
//! both FMUs from one parameter set, or deliberately mismatch them.

use crate::{DEFAULT_EXPERIMENT, UNITS, shared, types};
use fmi2_export::{EnumItem, EnumerationType, ModelInfo, Variable};

/// `structure`: the control structures of the paper's section 4.
pub const STRUCTURE: EnumerationType = EnumerationType {
    name: "structure",
    description: "Control structure (paper section 4)",
    items: &[
        EnumItem {
            name: "open_loop_expected_control",
            description: "Example 9: open loop, the expected value of the time-optimal controls of mc_samples realisations (needs actuator = proportional)",
        },
        EnumItem {
            name: "open_loop_expected_switching",
            description: "Example 10: open loop bang-bang, switching at the expected switching time and stopping at the expected arrival time",
        },
        EnumItem {
            name: "closed_loop_bang_bang",
            description: "Example 11: closed-loop bang-bang on the switching curve of the estimate nu_hat",
        },
        EnumItem {
            name: "closed_loop_continuous",
            description: "Example 12: closed loop, continuous control in the band between the nu_hat and nu_tilde curves (needs actuator = proportional)",
        },
        EnumItem {
            name: "closed_loop_boundary_layer",
            description: "Extension (not in the paper): control going linearly from -1 to +1 across the band, continuous, no overshoot, no chattering (needs actuator = proportional)",
        },
    ],
};

/// `rule`: the decision rules for the estimate nu_hat (Example 11).
pub const RULE: EnumerationType = EnumerationType {
    name: "rule",
    description: "Decision rule for the friction-level estimate nu_hat (paper Example 11)",
    items: &[
        EnumItem {
            name: "bayes",
            description: "Bayes: the quantile of order loss_p/(loss_p + loss_q) of the density [44]",
        },
        EnumItem {
            name: "minimax_no_overshoot",
            description: "Minimax, over-regulation forbidden: nu_hat = nu_min (sliding, never overshoot) [39]",
        },
        EnumItem {
            name: "minimax_no_sliding",
            description: "Minimax, under-estimation forbidden: nu_hat = nu_max (overshoot, never slide) [40]",
        },
        EnumItem {
            name: "minimax",
            description: "Minimax with both losses finite: nu_hat = (loss_p nu_max + loss_q nu_min)/(loss_p + loss_q) [37]",
        },
        EnumItem {
            name: "fixed",
            description: "nu_hat = nu_hat_fixed, given by the user",
        },
    ],
};

/// `actuator`: what the actuator can apply (docs/design.md section 7).
pub const ACTUATOR: EnumerationType = EnumerationType {
    name: "actuator",
    description: "Actuator type: what values of u it can apply",
    items: &[
        EnumItem {
            name: "proportional",
            description: "Any u in [-1, 1]: a switch inside a step is applied as the step-average (duty cycle), so it lands on time",
        },
        EnumItem {
            name: "on_off",
            description: "Only u = -1, 0, +1: the paper's +-1 actuator, with its chattering",
        },
    ],
};

/// `adaptation`: whether the estimate learns the level during the
/// manoeuvre (docs/design.md section 9).
pub const ADAPTATION: EnumerationType = EnumerationType {
    name: "adaptation",
    description: "Adaptive estimate of the friction level (beyond the paper)",
    items: &[
        EnumItem {
            name: "none",
            description: "nu_hat from the rule and the prior density, fixed before the manoeuvre (the paper's method)",
        },
        EnumItem {
            name: "posterior",
            description: "nu_hat from the rule applied to the posterior of the level given the velocity readings, updated every step (closed-loop structures, rule other than fixed)",
        },
    ],
};

/// The variables, value reference = position.
pub static VARIABLES: &[Variable] = &[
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
        "structure",
        "closed_loop_bang_bang",
        "Control structure: open_loop_expected_control (Ex. 9), open_loop_expected_switching (Ex. 10), closed_loop_bang_bang (Ex. 11), closed_loop_continuous (Ex. 12) or closed_loop_boundary_layer (extension).",
    ),
    Variable::parameter_enumeration(
        "actuator",
        "actuator",
        "proportional",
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
        "rule",
        "bayes",
        "Decision rule for nu_hat: bayes, minimax_no_overshoot (nu_min), minimax_no_sliding (nu_max), minimax or fixed (nu_hat_fixed).",
    ),
    Variable::parameter_real(
        "loss_p",
        1.0,
        "",
        "Loss weight p > 0 of an estimate that is too low (sliding, slower arrival) [36].",
    )
    .min(0.0),
    Variable::parameter_real(
        "loss_q",
        1.0,
        "",
        "Loss weight q > 0 of an estimate that is too high (over-regulation, overshoot) [36].",
    )
    .min(0.0),
    Variable::parameter_real(
        "nu_hat_fixed",
        0.3,
        "",
        "The estimate nu_hat for rule = fixed, -1 < nu_hat_fixed < 1.",
    )
    .min(-1.0)
    .max(1.0),
    Variable::parameter_real(
        "nu_tilde_offset",
        0.1,
        "",
        "Band width nu_hat - nu_tilde > 0 of the continuous structures, grows with the plant's delay (Ex. 12); needs nu_tilde > -1.",
    )
    .min(0.0),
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
    )
    .min(0.0),
    Variable::parameter_real(
        "velocity_tolerance",
        1e-3,
        "m/s",
        "Arrival tolerance on the velocity (m/s), > 0.",
    )
    .min(0.0),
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
        "Seed of the random generator of the realisations (open-loop structures): the same seed gives the same control.",
    ),
    // The adaptive estimate (docs/design.md section 9).
    Variable::parameter_enumeration(
        "adaptation",
        "adaptation",
        "none",
        "Adaptive estimate: none (nu_hat fixed before the manoeuvre by the rule, the paper's method) or posterior (the rule applied to the posterior of the level given the velocity readings, every step; closed-loop structures, any rule but fixed).",
    ),
    Variable::parameter_real(
        "credibility",
        0.999,
        "",
        "Level of the posterior's credible bounds, 0.5 < credibility < 1 (adaptation = posterior): minimax_no_overshoot takes the lower bound, so the estimate stays below the true level with this probability; minimax_no_sliding the upper.",
    )
    .min(0.5)
    .max(1.0),
    Variable::parameter_real(
        "adaptation_noise",
        1e-4,
        "m/s",
        "Standard deviation (m/s), > 0, of a velocity reading as the adaptive estimate assumes it: the sensor's noise, or a small model noise when the readings are exact.",
    )
    .min(0.0),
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
];

/// The model description of `TimeOptimalController`.
pub static INFO: ModelInfo = ModelInfo::new(
    "TimeOptimalController",
    "Random time-optimal control (Kulczycki) of a mass with uncertain friction: a sampled feedback law with direct feedthrough from position and velocity to the force demand, or an open-loop profile.",
    VARIABLES,
    &[
        STRUCTURE,
        types::FRICTION_MODEL,
        types::DENSITY,
        RULE,
        types::PROCESS,
        ACTUATOR,
        ADAPTATION,
    ],
    UNITS,
    DEFAULT_EXPERIMENT,
);
