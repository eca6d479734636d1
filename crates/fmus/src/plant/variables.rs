//! The variable table of `RandomFrictionPlant` (docs/design.md section 6): the single
//! source of truth of its interface. The value reference of a variable is its
//! position here; append new variables at the end.

use crate::types::{Density, FrictionModel, Process};
use crate::{DEFAULT_EXPERIMENT, UNITS, shared};
use fmi_schema::{Enumeration, ModelInfo, Variable};

/// The variables, value reference = position.
pub const VARIABLES: &[Variable] = &[
    // Input.
    Variable::input_real(
        "force",
        0.0,
        "N",
        "Actuator force F on the body (N), held over the communication step; connect the controller's force. u = force/force_max.",
    ),
    // Outputs: the state has no direct feedthrough from the force; the acceleration has.
    Variable::output_real("position", "m", "Position x1 of the body (m).").depends_on(&[]),
    Variable::output_real("velocity", "m/s", "Velocity x2 of the body (m/s).").depends_on(&[]),
    Variable::output_real(
        "acceleration",
        "m/s2",
        "Acceleration x2' (m/s2) under the current force: a_max (u - V f(x2)) while sliding, 0 while stuck.",
    )
    .depends_on(&["force"]),
    Variable::output_real(
        "friction_force",
        "N",
        "Friction force on the body (N), opposing the motion: -force_max V f(velocity) while sliding; while stuck, the static reaction that balances the force.",
    )
    .depends_on(&["force"]),
    Variable::output_real("nu", "", "The current friction level V(t), in [nu_min, nu_max].").depends_on(&[]),
    Variable::output_boolean(
        "stuck",
        "True while the body is at rest and held by stiction (|u| <= stiction max(V, 0)).",
    )
    .depends_on(&["force"]),
    // Parameters.
    shared::MASS,
    shared::FORCE_MAX,
    Variable::parameter_real("position_start", 0.0, "m", "Initial position x1(0) (m)."),
    Variable::parameter_real("velocity_start", 0.0, "m/s", "Initial velocity x2(0) (m/s)."),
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
    shared::PROCESS,
    shared::TAU,
    shared::ELL,
    Variable::parameter_integer(
        "seed",
        1,
        "Seed (>= 0) of the friction-level process: the same seed gives the same realisation whatever the communication step.",
    )
    .min(0.0),
    Variable::parameter_real(
        "actuator_time_constant",
        0.0,
        "s",
        "Time constant T_a (s), >= 0, of a first-order lag T_a F' = force - F between the force input and the body; 0 = no lag.",
    )
    .min(0.0),
    Variable::parameter_real(
        "tolerance",
        1e-9,
        "",
        "Relative tolerance of the integrator and its event location, 1e-14 <= tolerance <= 0.1; 0 = the tolerance the master gives the experiment (fmi2SetupExperiment, fmi3EnterInitializationMode) when it defines one, else 1e-9.",
    )
    .min(0.0)
    .max(rtoc::plant::TOLERANCE_MAX),
    // The drive chain: dead time and sensors.
    Variable::parameter_real(
        "dead_time",
        0.0,
        "s",
        "Dead time T_d (s), 0 <= T_d <= 1, before the actuator lag: the force acting at t is the force input held at t - T_d; 0 before start time + T_d (the drive was off before the simulation); 0 = none.",
    )
    .min(0.0)
    .max(rtoc::plant::DEAD_TIME_MAX),
    Variable::parameter_real(
        "encoder_resolution",
        0.0,
        "m",
        "Resolution r (m), >= 0, of the position encoder: measured_position is rounded to the nearest multiple of r (error within +-r/2); 0 = no quantisation.",
    )
    .min(0.0),
    Variable::parameter_real(
        "position_noise",
        0.0,
        "m",
        "Standard deviation (m), >= 0, of the white Gaussian noise on measured_position (added before the quantisation), one draw per communication point from the seed; 0 = none.",
    )
    .min(0.0),
    Variable::parameter_real(
        "velocity_noise",
        0.0,
        "m/s",
        "Standard deviation (m/s), >= 0, of the white Gaussian noise on measured_velocity, one draw per communication point from the seed; 0 = none.",
    )
    .min(0.0),
    // Sensor outputs: readings of the state, no direct feedthrough.
    Variable::output_real(
        "measured_position",
        "m",
        "The encoder's reading of the position (m): position plus noise (position_noise), quantised to encoder_resolution; equal to position with exact sensors. Connect it to the controller's position.",
    )
    .depends_on(&[]),
    Variable::output_real(
        "measured_velocity",
        "m/s",
        "The reading of the velocity (m/s): velocity plus noise (velocity_noise); equal to velocity with exact sensors. Connect it to the controller's velocity.",
    )
    .depends_on(&[]),
];

/// The model description of `RandomFrictionPlant`.
pub static INFO: ModelInfo = ModelInfo::new(
    "RandomFrictionPlant",
    "A mass on a guideway with random friction: x1' = x2, x2' in a_max (u - V(t) F(x2)), with stiction, friction-level process V and friction shape F, integrated exactly across stick-slip transitions.",
    VARIABLES,
    &[FrictionModel::TYPE, Density::TYPE, Process::TYPE],
    UNITS,
    DEFAULT_EXPERIMENT,
);

/// The variables the glue reads and writes, as handles checked against
/// [`VARIABLES`] when the crate is built (a misspelt or retyped name does
/// not compile).
pub mod var {
    use super::VARIABLES as T;
    use crate::params::Shared;
    use fmi_runtime::{BooleanVar, RealVar};

    /// `force`.
    pub const FORCE: RealVar = RealVar::named(T, "force");
    /// `position`.
    pub const POSITION: RealVar = RealVar::named(T, "position");
    /// `velocity`.
    pub const VELOCITY: RealVar = RealVar::named(T, "velocity");
    /// `acceleration`.
    pub const ACCELERATION: RealVar = RealVar::named(T, "acceleration");
    /// `friction_force`.
    pub const FRICTION_FORCE: RealVar = RealVar::named(T, "friction_force");
    /// `nu`.
    pub const NU: RealVar = RealVar::named(T, "nu");
    /// `stuck`.
    pub const STUCK: BooleanVar = BooleanVar::named(T, "stuck");
    /// `position_start`.
    pub const POSITION_START: RealVar = RealVar::named(T, "position_start");
    /// `velocity_start`.
    pub const VELOCITY_START: RealVar = RealVar::named(T, "velocity_start");
    /// `actuator_time_constant`.
    pub const ACTUATOR_TIME_CONSTANT: RealVar = RealVar::named(T, "actuator_time_constant");
    /// `tolerance`.
    pub const TOLERANCE: RealVar = RealVar::named(T, "tolerance");
    /// `dead_time`.
    pub const DEAD_TIME: RealVar = RealVar::named(T, "dead_time");
    /// `encoder_resolution`.
    pub const ENCODER_RESOLUTION: RealVar = RealVar::named(T, "encoder_resolution");
    /// `position_noise`.
    pub const POSITION_NOISE: RealVar = RealVar::named(T, "position_noise");
    /// `velocity_noise`.
    pub const VELOCITY_NOISE: RealVar = RealVar::named(T, "velocity_noise");
    /// `measured_position`.
    pub const MEASURED_POSITION: RealVar = RealVar::named(T, "measured_position");
    /// `measured_velocity`.
    pub const MEASURED_VELOCITY: RealVar = RealVar::named(T, "measured_velocity");
    /// The parameters shared with the controller.
    pub const SHARED: Shared = Shared::of(T);
}
