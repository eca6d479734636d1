//! The `RandomFrictionPlant` model: the glue from its variables to the
//! random-friction plant (`rtoc::plant`).
//!
//! The outputs are those of the plant at the current time under the current
//! `force` input (acceleration, friction force and `stuck` feed through
//! directly when there is neither an actuator lag nor a dead time), and the
//! sensors' readings `measured_position`, `measured_velocity` of the state
//! at this communication point. `fmi2DoStep` integrates exactly
//! to `currentCommunicationPoint + h` with the input held, so the plant's
//! clock is the master's and never drifts.

use serde::{Deserialize, Serialize};

use super::variables::var;
use crate::failure::{Failure, Keyed};
use fmi_runtime::{Experiment, Logger, Model, Values};
use fmi_schema::ModelInfo;
use rtoc::plant::{Memory as CoreMemory, Plant as Core, PlantParams};

/// The integrator tolerance when neither `tolerance` nor the master sets one.
const DEFAULT_TOLERANCE: f64 = 1e-9;

/// The `RandomFrictionPlant` model.
#[derive(Clone, Debug, PartialEq)]
pub struct Plant {
    core: Core,
    stops: u64,
}

/// The memory of the plant: the core's (its state, with the inputs still
/// on their way through the dead time) and the stops logged.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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

    /// The same parameters: the friction process (its realisation's
    /// tables) is this plant's; its caches hold the same values.
    fn reuse(&self, _v: &Values, memory: PlantMemory) -> Result<Self, PlantMemory> {
        let mut plant = self.clone();
        plant.core.restore(memory.core);
        plant.stops = memory.stops;
        Ok(plant)
    }

    crate::translational_calls!();
}

impl Keyed for Plant {
    fn restore_keyed(
        v: &Values,
        experiment: &Experiment,
        memory: PlantMemory,
        log: &Logger,
    ) -> Result<Self, Failure> {
        let mut plant = Self::initialize_keyed(v, experiment, log)?;
        plant.core.restore(memory.core);
        plant.stops = memory.stops;
        Ok(plant)
    }

    fn initialize_keyed(
        v: &Values,
        experiment: &Experiment,
        log: &Logger,
    ) -> Result<Self, Failure> {
        // The variables to the core's parameters, which `Core::new` validates.
        let s = var::SHARED;
        let mut p = PlantParams::new(s.density(v)?);
        p.mass = v.real(s.mass);
        p.force_max = v.real(s.force_max);
        p.position_start = v.real(var::POSITION_START);
        p.velocity_start = v.real(var::VELOCITY_START);
        p.friction = s.friction_shape(v)?;
        p.stiction = v.real(s.stiction);
        p.process = s.process(v)?;
        p.seed = s.seed(v)?;
        p.actuator_time_constant = v.real(var::ACTUATOR_TIME_CONSTANT);
        p.dead_time = v.real(var::DEAD_TIME);
        p.encoder_resolution = v.real(var::ENCODER_RESOLUTION);
        p.position_noise = v.real(var::POSITION_NOISE);
        p.velocity_noise = v.real(var::VELOCITY_NOISE);
        // 0 = the master's tolerance or the default (the table's min is 0)
        let tolerance = v.real(var::TOLERANCE);
        p.tolerance = if tolerance == 0.0 {
            experiment
                .tolerance
                .filter(|t| *t > 0.0)
                .unwrap_or(DEFAULT_TOLERANCE)
        } else {
            tolerance
        };
        p.start_time = experiment.start_time;
        let core = Core::new(&p)?;
        // The events name no unit or body: the rotational twin logs them
        // as they are (its errors are rendered in its names, crate::rotational).
        log.event(&format!(
            "plant ready: a_max = {}, nu(t0) = {}, integrator tolerance {}",
            core.a_max(),
            core.nu(),
            p.tolerance
        ));
        Ok(Self { core, stops: 0 })
    }

    fn calculate_outputs_keyed(
        &mut self,
        v: &mut Values,
        _time: f64,
        _log: &Logger,
    ) -> Result<(), Failure> {
        let out = self.core.outputs(v.real(var::FORCE));
        v.set_real(var::POSITION, out.position);
        v.set_real(var::VELOCITY, out.velocity);
        v.set_real(var::ACCELERATION, out.acceleration);
        // The variable is the friction force *on the body* (its description):
        // mass·acceleration = force + friction_force.
        v.set_real(var::FRICTION_FORCE, -out.friction_force);
        v.set_real(var::NU, out.nu);
        v.set_boolean(var::STUCK, out.stuck);
        v.set_real(var::MEASURED_POSITION, out.measured_position);
        v.set_real(var::MEASURED_VELOCITY, out.measured_velocity);
        Ok(())
    }

    fn do_step_keyed(
        &mut self,
        v: &mut Values,
        time: f64,
        step: f64,
        log: &Logger,
    ) -> Result<(), Failure> {
        let force = v.real(var::FORCE);
        self.core.step_to(force, time + step)?;
        let stops = self.core.stop_count();
        if stops > self.stops {
            log.event(&format!("t = {}: at rest (x2 = 0)", time + step));
            self.stops = stops;
        }
        Ok(())
    }
}
