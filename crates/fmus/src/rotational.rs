//! The rotational twins `TimeOptimalControllerRotational` and
//! `RandomFrictionPlantRotational`: the same mathematics and glue as the two
//! FMUs, with the names, units and descriptions of a rotary axis.
//!
//! The equations do not care whether `x1` is a position or an angle:
//! `J x1'' = T`, with inertia `J` and torque `T`, is `m x1'' = F` with other
//! units. So a twin is *data*: [`ROTARY`] maps each translational variable
//! name to its rotational name, unit and description, and [`rotate`] applies
//! it to a table. The value references stay the positions in the table, so
//! the glue's handles ([`crate::controller::variables::var`], ...) reach the
//! same slots in a twin, and [`Rotational`] runs the translational model
//! unchanged behind the rotational table. The glue fails by the core's
//! keys (the translational names, [`crate::failure`]); [`Rotational`]
//! renders each key by its rotational [`name`], so a message of a twin
//! names the twin's variables.
//!
//! An entry whose translational name is in neither table is harmless (it
//! renames nothing); a variable of a table with a length, force or mass
//! unit and no entry fails the tests (`every_dimensional_variable_is_mapped`).

use std::sync::LazyLock;

use fmi_runtime::{Experiment, Logger, Model, ModelError, Values};
use fmi_schema::{Dependencies, ModelInfo, Unit, Variable};

use crate::controller::{self, Controller};
use crate::failure::{Failure, Keyed};
use crate::plant::{self, Plant};

/// One translational variable's rotational name, unit and description.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rotary {
    /// The name in the translational tables.
    pub translational: &'static str,
    /// The name in the rotational twins (the same where the name says nothing of the axis).
    pub name: &'static str,
    /// The rotational unit (`""` for dimensionless).
    pub unit: &'static str,
    /// The description in rotary words.
    pub description: &'static str,
    /// The controller's description where it differs from the plant's:
    /// the drive chain's parameters describe the plant's chain in the
    /// plant and what the controller is told in the controller (`""` =
    /// the same).
    pub told: &'static str,
}

const fn rotary(
    translational: &'static str,
    name: &'static str,
    unit: &'static str,
    description: &'static str,
) -> Rotary {
    Rotary {
        translational,
        name,
        unit,
        description,
        told: "",
    }
}

/// An entry of the drive chain: the plant's description, then the
/// controller's.
const fn chain(
    translational: &'static str,
    name: &'static str,
    unit: &'static str,
    description: &'static str,
    told: &'static str,
) -> Rotary {
    Rotary {
        told,
        ..rotary(translational, name, unit, description)
    }
}

/// The mapping from the translational variables to the rotational ones, for
/// both FMUs (a name means the same in both). Variables without an entry
/// (dimensionless parameters and outputs whose description says nothing of
/// the axis) keep their name, unit and description.
pub const ROTARY: &[Rotary] = &[
    // The state, the target and the actuation.
    rotary(
        "position",
        "angle",
        "rad",
        "Angle x1 of the shaft (rad): the plant's output, the controller's measured input; connect the plant's angle to the controller's.",
    ),
    rotary(
        "velocity",
        "angular_velocity",
        "rad/s",
        "Angular velocity x2 of the shaft (rad/s): the plant's output, the controller's measured input; connect the plant's angular_velocity to the controller's.",
    ),
    rotary(
        "target_position",
        "target_angle",
        "rad",
        "Target angle p_f (rad). Changing it starts a new manoeuvre.",
    ),
    rotary(
        "target_velocity",
        "target_angular_velocity",
        "rad/s",
        "Target angular velocity w_f (rad/s) when passing target_angle; 0 = come to rest there [60].",
    ),
    rotary(
        "force",
        "torque",
        "N.m",
        "Torque on the shaft (N.m), u torque_max, held over the communication step: the controller's demand (output), the plant's actuator torque (input); connect the controller's torque to the plant's.",
    ),
    rotary(
        "acceleration",
        "angular_acceleration",
        "rad/s2",
        "Angular acceleration x2' (rad/s2) under the current torque: a_max (u - V f(x2)) while slipping, 0 while stuck.",
    ),
    rotary(
        "friction_force",
        "friction_torque",
        "N.m",
        "Friction torque on the shaft (N.m), opposing the rotation: -torque_max V f(angular velocity) while slipping; while stuck, the static reaction that balances the torque.",
    ),
    rotary(
        "u",
        "u",
        "",
        "Normalised control u = torque/torque_max in [-1, 1], held over the communication step; on a proportional actuator the step-average of the switched control.",
    ),
    rotary(
        "region",
        "region",
        "",
        "Where the state is (Theorem 8): -2 = R- (right of the switching region, u = -1), -1 = Q- (switching region, angular velocity > 0), 0 = at the target, 1 = Q+ (switching region, angular velocity < 0), 2 = R+ (left of it, u = +1).",
    ),
    rotary(
        "reached",
        "reached",
        "",
        "True while the state is within angle_tolerance and angular_velocity_tolerance of the target; the controller then holds it there.",
    ),
    rotary(
        "stuck",
        "stuck",
        "",
        "True while the shaft is at rest and held by stiction (|u| <= stiction max(V, 0)).",
    ),
    // The mechanics and the friction.
    rotary(
        "mass",
        "inertia",
        "kg.m2",
        "Moment of inertia J of the rotating parts about the axis (kg.m2), 0 < inertia. With torque_max it sets the largest angular acceleration a_max = torque_max/inertia.",
    ),
    rotary(
        "mass_min",
        "inertia_min",
        "kg.m2",
        "Smallest moment of inertia the load may have (kg.m2), 0 < inertia_min <= inertia: with inertia_max the support of a load known only to a range (a payload, a gearbox); the rule then works over the inertia and the level (minimax_no_overshoot brakes for the largest inertia and the lowest level) and adaptation = posterior learns both. 0 = inertia (the inertia is known).",
    ),
    rotary(
        "mass_max",
        "inertia_max",
        "kg.m2",
        "Largest moment of inertia the load may have (kg.m2), inertia <= inertia_max < inf (see inertia_min); 0 = inertia (the inertia is known).",
    ),
    rotary(
        "mass_mean",
        "inertia_mean",
        "kg.m2",
        "Posterior mean of the moment of inertia (kg.m2): with inertia_min < inertia_max and adaptation = posterior at a constant level, learnt from the angular velocity readings; otherwise the mean of the inertia uniform on its support (inertia itself when it is known).",
    ),
    rotary(
        "mass_std",
        "inertia_std",
        "kg.m2",
        "Posterior standard deviation of the moment of inertia (kg.m2), as inertia_mean (0 when the inertia is known).",
    ),
    rotary(
        "force_max",
        "torque_max",
        "N.m",
        "Actuator torque limit (N.m), 0 < torque_max: the torque at u = +-1. Friction is a fraction of it: friction torque = torque_max V f(angular velocity).",
    ),
    rotary(
        "friction_model",
        "friction_model",
        "",
        "Friction shape f(angular velocity): coulomb (sign), stribeck (peak 1 at rest falling to coulomb_ratio) or coulomb_viscous (coulomb_ratio + viscous_k|angular velocity|, at most 1).",
    ),
    rotary(
        "stribeck_velocity",
        "stribeck_velocity",
        "rad/s",
        "Stribeck angular velocity z_s (rad/s), > 0: the speed over which static friction falls to Coulomb friction (stribeck only).",
    ),
    rotary(
        "viscous_k",
        "viscous_k",
        "s/rad",
        "Viscous slope k (s/rad), >= 0: f = sign(z) min(1, c + k|z|), z the angular velocity (coulomb_viscous only).",
    ),
    rotary(
        "stiction",
        "stiction",
        "",
        "Stiction factor s, >= 0: at rest the shaft stays stuck while |u| <= s max(V, 0) and breaks away once |u| exceeds it; 1 = static friction equal to the peak slipping friction.",
    ),
    rotary(
        "nu_min",
        "nu_min",
        "",
        "Lower bound nu- of the friction level V (friction torque / torque_max at f = 1), -1 < nu_min <= nu_max.",
    ),
    rotary(
        "process",
        "process",
        "",
        "Friction-level process V(t): constant (one draw from the density at initialisation), ou (stationary with marginal density h, correlation time tau) or position (varies with the angle of the shaft, correlation angle ell).",
    ),
    rotary(
        "ell",
        "ell",
        "rad",
        "Correlation angle of the process that varies with the angle (rad), >= 1e-5 (process = position only).",
    ),
    // The controller's limits, tolerances and open-loop start.
    rotary(
        "velocity_limit",
        "velocity_limit",
        "rad/s",
        "Angular velocity limit b (rad/s), >= 0: u = -1 above b, +1 below -b [56]-[59]; 0 = no limit.",
    ),
    rotary(
        "velocity_limit_tilde",
        "velocity_limit_tilde",
        "rad/s",
        "Soft angular velocity limit b_tilde (rad/s), 0 <= b_tilde <= b: between b_tilde and b the control ramps to -+1, so the cruise speed settles without chattering; 0 = same as velocity_limit (a hard limit).",
    ),
    rotary(
        "position_tolerance",
        "angle_tolerance",
        "rad",
        "Arrival tolerance on the angle (rad), > 0: the target is reached within it.",
    ),
    rotary(
        "velocity_tolerance",
        "angular_velocity_tolerance",
        "rad/s",
        "Arrival tolerance on the angular velocity (rad/s), > 0.",
    ),
    rotary(
        "start_position",
        "start_angle",
        "rad",
        "Start angle x1(0) (rad) for which the open-loop structures plan their control.",
    ),
    rotary(
        "start_velocity",
        "start_angular_velocity",
        "rad/s",
        "Start angular velocity x2(0) (rad/s) for which the open-loop structures plan their control.",
    ),
    rotary(
        "adaptation",
        "adaptation",
        "",
        "Adaptive estimate: none (nu_hat fixed before the manoeuvre by the rule, the paper's method) or posterior (the rule applied to the posterior of the level given the angular velocity readings, every step; closed-loop structures, any rule but fixed; behind a dead time or a lag it models the torque that reaches the shaft; it needs a speed sensor, velocity_input = true).",
    ),
    rotary(
        "adaptation_noise",
        "adaptation_noise",
        "rad/s",
        "Standard deviation (rad/s), > 0, of an angular velocity reading as the adaptive estimate assumes it when angular_velocity_noise is 0: a small model noise for exact readings (a noisy sensor is described by angular_velocity_noise).",
    ),
    // The plant's start and lag.
    rotary(
        "position_start",
        "angle_start",
        "rad",
        "Initial angle x1(0) (rad).",
    ),
    rotary(
        "velocity_start",
        "angular_velocity_start",
        "rad/s",
        "Initial angular velocity x2(0) (rad/s).",
    ),
    chain(
        "actuator_time_constant",
        "actuator_time_constant",
        "s",
        "Time constant T_a (s), >= 0, of a first-order lag T_a T' = torque - T between the torque input and the shaft; 0 = no lag.",
        "Time constant T_a (s), 0 <= T_a <= 1, of the drive's first-order torque lag (current loop) T_a T' = torque - T: the controller switches so that the lagged torque switches where the law wants; 0 = none.",
    ),
    chain(
        "dead_time",
        "dead_time",
        "s",
        "Dead time d (s), 0 <= d <= 1: the torque on the shaft at t follows the torque input set at t - d (then the lag, if any); before the start time plus d it is 0; 0 = none.",
        "Dead time d (s), 0 <= d <= 1 and at most 1000 communication steps, between the torque output and the torque on the shaft (fieldbus cycle, computation): the controller predicts the state at the instant its output takes effect; 0 = none.",
    ),
    rotary(
        "velocity_input",
        "velocity_input",
        "",
        "True: the angular_velocity input is a reading of the shaft's speed. False: the axis has no speed sensor, the angular_velocity input is ignored and the speed is estimated from the angles (needs angle_noise > 0).",
    ),
    // Sensor and estimator variables.
    rotary(
        "encoder_resolution",
        "encoder_resolution",
        "rad",
        "Resolution of the angle encoder (rad), >= 0: the measured angle is quantised to multiples of it; 0 = exact.",
    ),
    rotary(
        "measured_position",
        "measured_angle",
        "rad",
        "The angle as measured (rad): the true angle with the sensor's noise and quantisation.",
    ),
    rotary(
        "measured_velocity",
        "measured_angular_velocity",
        "rad/s",
        "The angular velocity as measured (rad/s): the true angular velocity with the sensor's noise.",
    ),
    rotary(
        "position_estimate",
        "angle_estimate",
        "rad",
        "The angle (rad) the law acts on: the estimate from the readings, predicted to the instant the output takes effect (the angle input itself in the ideal loop and with adaptation = posterior on noisy readings alone).",
    ),
    rotary(
        "velocity_estimate",
        "angular_velocity_estimate",
        "rad/s",
        "The angular velocity (rad/s) the law acts on: the estimate from the readings, predicted to the instant the output takes effect (the angular_velocity input itself in the ideal loop and with adaptation = posterior on noisy readings alone, whose fitted angular_velocity is internal).",
    ),
    chain(
        "position_noise",
        "angle_noise",
        "rad",
        "Standard deviation of the angle sensor's noise (rad), >= 0; 0 = exact readings.",
        "Standard deviation (rad), >= 0, of the angle input as a reading (sensor noise; for an encoder of resolution r include r/sqrt(12)): > 0 turns on the state estimator; 0 = exact.",
    ),
    chain(
        "velocity_noise",
        "angular_velocity_noise",
        "rad/s",
        "Standard deviation of the angular velocity sensor's noise (rad/s), >= 0; 0 = exact readings.",
        "Standard deviation (rad/s), >= 0, of the angular_velocity input as a reading: > 0 turns on the state estimator (with adaptation = posterior, the adaptive estimate's likelihood of the readings instead of adaptation_noise); 0 = exact.",
    ),
];

const fn unit(name: &'static str, kg: i32, m: i32, s: i32, rad: i32) -> Unit {
    Unit {
        name,
        kg,
        m,
        s,
        rad,
    }
}

/// The units of both twins (`UnitDefinitions`): the radian is a base unit
/// of FMI, so `rad/s` is not `1/s`.
pub const UNITS: &[Unit] = &[
    unit("rad", 0, 0, 0, 1),
    unit("rad/s", 0, 0, -1, 1),
    unit("rad/s2", 0, 0, -2, 1),
    unit("N.m", 1, 2, -2, 0),
    unit("kg.m2", 1, 2, 0, 0),
    unit("s", 0, 0, 1, 0),
    unit("s/rad", 0, 0, 1, -1),
];

/// The entry of the translational variable `name`.
pub fn entry(translational: &str) -> Option<&'static Rotary> {
    ROTARY.iter().find(|r| r.translational == translational)
}

/// The rotational name of the translational variable `name` (itself when
/// the mapping keeps it).
pub fn name(translational: &str) -> &str {
    entry(translational).map_or(translational, |r| r.name)
}

/// The rotational row of a translational one.
fn rotate_variable(v: &Variable, told: bool) -> Variable {
    let mut out = *v;
    if let Some(r) = entry(v.name) {
        out.name = r.name;
        out.unit = (!r.unit.is_empty()).then_some(r.unit);
        out.description = if told && !r.told.is_empty() {
            r.told
        } else {
            r.description
        };
    }
    if let Dependencies::Inputs(inputs) = v.dependencies {
        let renamed: Vec<&'static str> = inputs
            .iter()
            .map(|n| entry(n).map_or(*n, |r| r.name))
            .collect();
        out.dependencies = Dependencies::Inputs(Vec::leak(renamed));
    }
    out
}

/// The rotational twin of the table `info`: every row renamed by
/// [`ROTARY`], in the same order (so with the same value references), the
/// rotational [`UNITS`], the same enumerations and default experiment;
/// `told` for the controller (the drive chain's descriptions of what it is
/// told).
///
/// The rows are leaked: a twin's table is built once per process, into a
/// `static` (as the translational tables are `static`s).
pub fn rotate(
    info: &ModelInfo,
    model_identifier: &'static str,
    description: &'static str,
    told: bool,
) -> ModelInfo {
    let variables: Vec<Variable> = info
        .variables
        .iter()
        .map(|v| rotate_variable(v, told))
        .collect();
    ModelInfo::new(
        model_identifier,
        description,
        Vec::leak(variables),
        info.enumerations,
        UNITS,
        info.default_experiment,
    )
}

/// A failure of the glue in the twins' names: each key (a translational
/// variable's name) by its rotational name.
fn rotational(failure: Failure) -> ModelError {
    failure.render(name)
}

/// A translational model that has a rotational twin.
pub trait Twin: Keyed {
    /// The twin's table.
    fn rotational_info() -> &'static ModelInfo;
}

static CONTROLLER: LazyLock<ModelInfo> = LazyLock::new(|| {
    rotate(
        &controller::variables::INFO,
        "TimeOptimalControllerRotational",
        "Random time-optimal control (Kulczycki) of a rotary axis with uncertain friction: a sampled feedback law with direct feedthrough from angle and angular velocity to the torque demand, or an open-loop profile.",
        true,
    )
});

static PLANT: LazyLock<ModelInfo> = LazyLock::new(|| {
    rotate(
        &plant::variables::INFO,
        "RandomFrictionPlantRotational",
        "A rotary axis with random friction: x1' = x2, x2' in a_max (u - V(t) F(x2)) with x1 the angle and a_max = torque_max/inertia, with stiction, friction-level process V and friction shape F, integrated exactly across stick-slip transitions.",
        false,
    )
});

impl Twin for Controller {
    fn rotational_info() -> &'static ModelInfo {
        &CONTROLLER
    }
}

impl Twin for Plant {
    fn rotational_info() -> &'static ModelInfo {
        &PLANT
    }
}

/// Both twins, controller first (as [`crate::all`]).
pub fn all() -> [&'static ModelInfo; 2] {
    [Controller::rotational_info(), Plant::rotational_info()]
}

/// The rotational twin of the model `M`: `M` itself behind `M`'s
/// rotational table, its failures rendered in the twin's names.
#[derive(Clone, Debug, PartialEq)]
pub struct Rotational<M>(M);

impl<M: Twin> Model for Rotational<M> {
    type Memory = M::Memory;

    fn info() -> &'static ModelInfo {
        M::rotational_info()
    }

    fn initialize(
        values: &Values,
        experiment: &Experiment,
        log: &Logger,
    ) -> Result<Self, ModelError> {
        M::initialize_keyed(values, experiment, log)
            .map(Self)
            .map_err(rotational)
    }

    fn memory(&self) -> Self::Memory {
        self.0.memory()
    }

    fn restore(
        values: &Values,
        experiment: &Experiment,
        memory: Self::Memory,
        log: &Logger,
    ) -> Result<Self, ModelError> {
        M::restore_keyed(values, experiment, memory, log)
            .map(Self)
            .map_err(rotational)
    }

    fn reuse(&self, values: &Values, memory: Self::Memory) -> Result<Self, Self::Memory> {
        self.0.reuse(values, memory).map(Self)
    }

    #[inline]
    fn calculate_outputs(
        &mut self,
        values: &mut Values,
        time: f64,
        log: &Logger,
    ) -> Result<(), ModelError> {
        self.0
            .calculate_outputs_keyed(values, time, log)
            .map_err(rotational)
    }

    #[inline]
    fn do_step(
        &mut self,
        values: &mut Values,
        time: f64,
        step: f64,
        log: &Logger,
    ) -> Result<(), ModelError> {
        self.0
            .do_step_keyed(values, time, step, log)
            .map_err(rotational)
    }
}

/// The `TimeOptimalControllerRotational` FMU's model.
pub type ControllerRotational = Rotational<Controller>;

/// The `RandomFrictionPlantRotational` FMU's model.
pub type PlantRotational = Rotational<Plant>;

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_runtime::{Instance, Status};

    fn pairs() -> [(&'static ModelInfo, &'static ModelInfo); 2] {
        let [c, p] = crate::all();
        let [rc, rp] = all();
        [(c, rc), (p, rp)]
    }

    #[test]
    fn the_twins_tables_are_valid() {
        for (_, twin) in pairs() {
            assert_eq!(
                twin.check(),
                Vec::<String>::new(),
                "{}",
                twin.model_identifier
            );
        }
    }

    #[test]
    fn every_dimensional_variable_is_mapped() {
        // A unit with a length, a force or a mass in it needs a rotational
        // name, unit and description; `s` alone does not.
        let dimensional = |u: &str| u.contains('m') || u.contains('N') || u.contains("kg");
        for (info, _) in pairs() {
            for v in info.variables {
                if let Some(u) = v.unit.filter(|u| dimensional(u)) {
                    assert!(
                        entry(v.name).is_some(),
                        "{}: `{}` ({u}) has no entry in rotational::ROTARY",
                        info.model_identifier,
                        v.name
                    );
                }
            }
        }
    }

    #[test]
    fn the_mapping_is_consistent() {
        for (i, r) in ROTARY.iter().enumerate() {
            let t = r.translational;
            assert!(
                ROTARY[..i].iter().all(|o| o.translational != t),
                "`{t}` twice"
            );
            assert!(
                ROTARY[..i].iter().all(|o| o.name != r.name),
                "`{}` twice",
                r.name
            );
            assert!(
                r.unit.is_empty() || UNITS.iter().any(|u| u.name == r.unit),
                "`{t}`: unit {}",
                r.unit
            );
            // a rotational name is never another variable's translational
            // name, so translating a message twice changes nothing
            assert!(
                r.name == t || entry(r.name).is_none(),
                "`{}` is also a translational name",
                r.name
            );
        }
        for (info, twin) in pairs() {
            for (v, w) in info.variables.iter().zip(twin.variables) {
                if let Some(r) = entry(v.name) {
                    assert_eq!(
                        v.unit.is_none(),
                        r.unit.is_empty(),
                        "`{}`: a dimensionless variable stays dimensionless",
                        v.name
                    );
                }
                assert_eq!(
                    (v.ty, v.causality, v.variability, v.initial, v.min, v.max),
                    (w.ty, w.causality, w.variability, w.initial, w.min, w.max),
                    "`{}`: only names, units and descriptions change",
                    v.name
                );
            }
        }
    }

    #[test]
    fn the_twins_keep_the_value_references_and_take_the_rotational_names() {
        for (info, twin) in pairs() {
            assert_eq!(info.variables.len(), twin.variables.len());
            for (vr, v) in info.variables.iter().enumerate() {
                assert_eq!(twin.variables[vr].name, name(v.name));
            }
        }
        let c = Controller::rotational_info();
        let p = Plant::rotational_info();
        for (name, unit) in [
            ("angle", Some("rad")),
            ("angular_velocity", Some("rad/s")),
            ("torque", Some("N.m")),
            ("inertia", Some("kg.m2")),
            ("torque_max", Some("N.m")),
            ("stribeck_velocity", Some("rad/s")),
            ("viscous_k", Some("s/rad")),
            ("angle_tolerance", Some("rad")),
            ("nu_min", None),
        ] {
            let v = c.variable(c.vr(name).expect(name)).unwrap();
            assert_eq!(v.unit, unit, "{name}");
        }
        for name in [
            "torque",
            "angle",
            "angular_velocity",
            "angular_acceleration",
            "friction_torque",
            "angle_start",
            "angular_velocity_start",
        ] {
            assert!(p.vr(name).is_some(), "{name}");
        }
        let acc = p.variable(p.vr("angular_acceleration").unwrap()).unwrap();
        assert_eq!(acc.dependencies, Dependencies::Inputs(&["torque"]));
        assert_ne!(c.guid(), crate::controller::variables::INFO.guid());
        assert_ne!(p.guid(), crate::plant::variables::INFO.guid());
    }

    #[test]
    fn the_descriptions_speak_of_a_rotary_axis() {
        for (info, twin) in pairs() {
            let items: Vec<&str> = info
                .enumerations
                .iter()
                .flat_map(|e| e.items.iter().map(|i| i.name))
                .collect();
            let texts = twin
                .variables
                .iter()
                .map(|v| (v.name, v.description))
                .chain([("(the model)", twin.description)]);
            for (n, d) in texts {
                for unit in ["(m)", "(m/s", "(N)", "(kg)", "s/m)"] {
                    assert!(
                        !d.contains(unit),
                        "{}: `{n}` says {unit}: {d}",
                        twin.model_identifier
                    );
                }
                let d = d
                    .replace("ngular velocity", "ngular_velocity")
                    .replace("ngular acceleration", "ngular_acceleration");
                for word in d.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_')) {
                    let renamed = name(word) != word && !items.contains(&word);
                    let linear = ["body", "guideway", "mass", "force"];
                    assert!(
                        !renamed && !linear.contains(&word),
                        "{}: `{n}` says `{word}`: {d}",
                        twin.model_identifier
                    );
                }
            }
        }
    }

    #[test]
    fn messages_name_the_rotational_variables() {
        let message = |e: rtoc::ParamError| Failure::from(e).render(name).to_string();
        assert_eq!(
            message(rtoc::error::positive("mass", 0.0).unwrap_err()),
            "invalid value 0 for `inertia`: allowed 0 < inertia < inf"
        );
        let e = rtoc::error::a_max(1e300, 1e-10).unwrap_err();
        assert!(
            message(e).contains("torque_max/inertia = a_max"),
            "the bound's keys are renamed, a_max is no variable"
        );
        let e = rtoc::control::load::MassSupport::from_parameters(2.0, 3.0, 0.0).unwrap_err();
        assert_eq!(
            message(e),
            "invalid value 3 for `inertia_min`: allowed 0 < inertia_min <= inertia = 2 \
             (0 = inertia: the inertia is known)"
        );
        // words that name no variable stay, however they are spelt
        let e = rtoc::error::ParamError::new("nu_min", 0.5, "the force is a word here");
        assert_eq!(
            message(e),
            "invalid value 0.5 for `nu_min`: allowed the force is a word here"
        );
    }

    #[test]
    fn a_twin_runs_the_same_trajectory_and_reports_in_its_names() {
        fn run<M: Model>(mass: f64) -> (Vec<f64>, Vec<String>) {
            let messages = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
            let sink = messages.clone();
            let log = Logger::new(
                fmi_runtime::LogTarget::Rust(Box::new(move |_, _, m| {
                    sink.lock().unwrap().push(m.to_string())
                })),
                "twin",
                true,
            );
            let mut inst = Instance::<M>::new(M::info().guid(), log).unwrap();
            assert_eq!(inst.setup_experiment(None, 0.0, None), Status::OK);
            assert_eq!(inst.enter_initialization_mode(), Status::OK);
            let mass_vr = crate::controller::variables::var::SHARED.mass.vr();
            assert_eq!(inst.set_real(&[mass_vr], &[mass]), Status::OK);
            let mut out = Vec::new();
            if inst.exit_initialization_mode() == Status::OK {
                for n in 0..50 {
                    let x = f64::from(n) * 1e-3;
                    assert_eq!(inst.set_real(&[0, 1], &[x, 0.1]), Status::OK);
                    assert_eq!(inst.do_step(x, 1e-3), Status::OK);
                    out.push(inst.values().real(crate::controller::variables::var::FORCE));
                }
            }
            let messages = messages.lock().unwrap().clone();
            (out, messages)
        }
        let (a, _) = run::<Controller>(2.0);
        let (b, _) = run::<ControllerRotational>(2.0);
        assert_eq!(a, b);
        let (_, messages) = run::<ControllerRotational>(0.0);
        assert!(
            messages
                .iter()
                .any(|m| m.contains("`inertia`") && m.contains("0 < inertia")),
            "{messages:#?}"
        );
        assert!(
            !messages.iter().any(|m| m.contains("mass")),
            "{messages:#?}"
        );
    }
}
