//! The `RandomFrictionPlant` model: the glue from its variables to the
//! random-friction plant (`rtoc::plant`).
//!
//! The outputs are those of the plant at the current time under the current
//! `force` input (acceleration, friction force and `stuck` feed through
//! directly when there is no actuator lag). `fmi2DoStep` integrates exactly
//! to `currentCommunicationPoint + h` with the input held, so the plant's
//! clock is the master's and never drifts.

use serde::{Deserialize, Serialize};

use crate::params;
use fmi2_export::{Experiment, Logger, Model, ModelError, ModelInfo, Values};
use rtoc::error::{finite, non_negative, positive};
use rtoc::plant::{Memory as CoreMemory, Plant as Core, PlantParams};

/// The integrator tolerance when neither `tolerance` nor the master sets one.
const DEFAULT_TOLERANCE: f64 = 1e-9;

/// Value references of the variables read or written every step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Refs {
    force: u32,
    position: u32,
    velocity: u32,
    acceleration: u32,
    friction_force: u32,
    nu: u32,
    stuck: u32,
}

impl Refs {
    fn resolve(info: &ModelInfo) -> Self {
        let vr = |name: &str| {
            info.vr(name)
                .unwrap_or_else(|| panic!("`{name}` missing from the table"))
        };
        Self {
            force: vr("force"),
            position: vr("position"),
            velocity: vr("velocity"),
            acceleration: vr("acceleration"),
            friction_force: vr("friction_force"),
            nu: vr("nu"),
            stuck: vr("stuck"),
        }
    }
}

/// The `RandomFrictionPlant` model.
#[derive(Clone, Debug, PartialEq)]
pub struct Plant {
    core: Core,
    refs: Refs,
    stops: u64,
}

/// The memory of the plant: the core's (its state) and the stops logged.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantMemory {
    core: CoreMemory,
    stops: u64,
}

impl Model for Plant {
    type Memory = PlantMemory;

    fn info() -> &'static ModelInfo {
        &super::variables::INFO
    }

    fn memory(&self) -> PlantMemory {
        PlantMemory {
            core: self.core.memory(),
            stops: self.stops,
        }
    }

    fn restore(
        v: &Values,
        experiment: &Experiment,
        memory: PlantMemory,
        log: &Logger,
    ) -> Result<Self, ModelError> {
        let mut plant = Self::initialize(v, experiment, log)?;
        plant.core.restore(memory.core);
        plant.stops = memory.stops;
        Ok(plant)
    }

    fn initialize(v: &Values, experiment: &Experiment, log: &Logger) -> Result<Self, ModelError> {
        let density = params::density(v)?;
        let mut p = PlantParams::new(density);
        p.mass = positive("mass", v.real("mass"))?;
        p.force_max = positive("force_max", v.real("force_max"))?;
        // The core divides by a_max = force_max/mass without checking it.
        params::a_max(p.mass, p.force_max)?;
        p.position_start = finite("position_start", v.real("position_start"))?;
        p.velocity_start = finite("velocity_start", v.real("velocity_start"))?;
        p.friction = params::friction_shape(v)?;
        p.stiction = non_negative("stiction", v.real("stiction"))?;
        p.process = params::process(v)?;
        p.seed = params::seed(v)?;
        p.actuator_time_constant =
            non_negative("actuator_time_constant", v.real("actuator_time_constant"))?;
        let tolerance = non_negative("tolerance", v.real("tolerance"))?;
        p.tolerance = if tolerance > 0.0 {
            tolerance
        } else {
            experiment
                .tolerance
                .filter(|t| *t > 0.0)
                .unwrap_or(DEFAULT_TOLERANCE)
        };
        p.start_time = experiment.start_time;
        let core = Core::new(&p)?;
        log.event(&format!(
            "plant ready: a_max = {} m/s2, nu(t0) = {}, integrator tolerance {}",
            core.a_max(),
            core.nu(),
            p.tolerance
        ));
        Ok(Self {
            core,
            refs: Refs::resolve(Self::info()),
            stops: 0,
        })
    }

    fn calculate_outputs(
        &mut self,
        v: &mut Values,
        _time: f64,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        let r = self.refs;
        let out = self.core.outputs(v.real_at(r.force));
        v.set_real_at(r.position, out.position);
        v.set_real_at(r.velocity, out.velocity);
        v.set_real_at(r.acceleration, out.acceleration);
        // The variable is the friction force *on the body* (its description):
        // mass·acceleration = force + friction_force.
        v.set_real_at(r.friction_force, -out.friction_force);
        v.set_real_at(r.nu, out.nu);
        v.set_boolean_at(r.stuck, out.stuck);
        Ok(())
    }

    fn do_step(
        &mut self,
        v: &mut Values,
        time: f64,
        step: f64,
        log: &Logger,
    ) -> Result<(), ModelError> {
        let force = v.real_at(self.refs.force);
        self.core.step_to(force, time + step)?;
        let stops = self.core.stop_count();
        if stops > self.stops {
            log.event(&format!("t = {}: the body came to rest", time + step));
            self.stops = stops;
        }
        Ok(())
    }
}
