//! The Gauss-Seidel closed loop of `TimeOptimalController` and
//! `RandomFrictionPlant`, or of their rotational twins ([`Axis`]).
//!
//! At each communication point `t = k·h` (computed, never accumulated):
//! plant outputs → controller inputs → controller force (the controller
//! has direct feedthrough, so it answers the state just set) → plant input
//! → `fmi2DoStep` of both from `t` by `h`. The controller reads the plant's
//! sensors (`measured_position`, `measured_velocity`: the true state when
//! they are exact); the trajectory records the true state. The value
//! references of the exchanged variables are resolved once, so a step is
//! ten FMI calls and no allocation.

use std::path::Path;

use crate::error::{Error, Result};
use crate::scenario::Scenario;
use crate::slave::{Fmu, Slave};
use crate::trajectory::{Sample, Trajectory};
use crate::value::Value;

/// Which pair of FMUs a master drives: the translational ones or their
/// rotational twins (the same variables under rotary names, the same value
/// references).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// `TimeOptimalController` and `RandomFrictionPlant`: a mass on a line.
    Translational,
    /// `TimeOptimalControllerRotational` and `RandomFrictionPlantRotational`:
    /// a shaft (`mass` is `inertia`, `force` is `torque`, ...).
    Rotational,
}

impl Axis {
    /// The name in this pair's FMUs of the translational variable
    /// `translational` (itself for the translational pair, and for the
    /// names the twins keep).
    pub fn name(self, translational: &str) -> &str {
        match self {
            Self::Translational => translational,
            Self::Rotational => rtoc_fmus::rotational::name(translational),
        }
    }
}

/// The two FMUs, loaded once and instantiated as often as needed (from any
/// thread: instances share nothing).
#[derive(Debug)]
pub struct Fmus {
    /// `TimeOptimalController` (or its rotational twin).
    pub controller: Fmu,
    /// `RandomFrictionPlant` (or its rotational twin).
    pub plant: Fmu,
    /// Which pair: a scenario's translational names are renamed for it.
    pub axis: Axis,
}

impl Fmus {
    /// Loads `TimeOptimalController.fmu` and `RandomFrictionPlant.fmu` from `dir`.
    pub fn load(dir: impl AsRef<Path>) -> Result<Self> {
        let dir = dir.as_ref();
        Ok(Self {
            controller: Fmu::load(dir.join("TimeOptimalController.fmu"))?,
            plant: Fmu::load(dir.join("RandomFrictionPlant.fmu"))?,
            axis: Axis::Translational,
        })
    }

    /// Loads the rotational twins `TimeOptimalControllerRotational.fmu` and
    /// `RandomFrictionPlantRotational.fmu` from `dir`. Scenarios keep their
    /// translational names (`mass`, `position_noise`, `target_position`):
    /// the loop renames them ([`Axis::name`]), so one scenario runs on
    /// either pair.
    pub fn load_rotational(dir: impl AsRef<Path>) -> Result<Self> {
        let dir = dir.as_ref();
        Ok(Self {
            controller: Fmu::load(dir.join("TimeOptimalControllerRotational.fmu"))?,
            plant: Fmu::load(dir.join("RandomFrictionPlantRotational.fmu"))?,
            axis: Axis::Rotational,
        })
    }

    /// Loads them from [`crate::fmu_dir`] (where `cargo xtask build` puts them).
    pub fn load_default() -> Result<Self> {
        Self::load(crate::fmu_dir())
    }
}

/// Value references of the exchanged variables.
#[derive(Debug, Clone, Copy)]
struct Refs {
    /// plant `position`, `velocity`, `nu`, `measured_position`, `measured_velocity`
    plant_out: [u32; 5],
    /// plant `force`
    plant_in: [u32; 1],
    /// controller `position`, `velocity`
    controller_in: [u32; 2],
    /// controller `u`, `force`
    controller_real: [u32; 2],
    /// controller `region`, `switch_count`
    controller_integer: [u32; 2],
    /// controller `reached`
    controller_boolean: [u32; 1],
}

impl Refs {
    fn resolve(fmus: &Fmus) -> Result<Self> {
        let (c, p) = (&fmus.controller, &fmus.plant);
        let n = |name: &'static str| fmus.axis.name(name);
        Ok(Self {
            plant_out: [
                p.vr(n("position"))?,
                p.vr(n("velocity"))?,
                p.vr(n("nu"))?,
                p.vr(n("measured_position"))?,
                p.vr(n("measured_velocity"))?,
            ],
            plant_in: [p.vr(n("force"))?],
            controller_in: [c.vr(n("position"))?, c.vr(n("velocity"))?],
            controller_real: [c.vr(n("u"))?, c.vr(n("force"))?],
            controller_integer: [c.vr(n("region"))?, c.vr(n("switch_count"))?],
            controller_boolean: [c.vr(n("reached"))?],
        })
    }
}

/// A running closed loop.
#[derive(Debug)]
pub struct ClosedLoop<'a> {
    controller: Slave<'a>,
    plant: Slave<'a>,
    refs: Refs,
    step: f64,
    k: u64,
}

impl<'a> ClosedLoop<'a> {
    /// Instantiates both FMUs, sets the scenario's parameters and target,
    /// and initialises them (`fmi2ExitInitializationMode`, where bad
    /// parameters are refused).
    pub fn new(fmus: &'a Fmus, scenario: &Scenario) -> Result<Self> {
        if !(scenario.step.is_finite() && scenario.step > 0.0) {
            return Err(Error::Scenario(format!(
                "`{}`: step = {} must be > 0",
                scenario.name, scenario.step
            )));
        }
        let stop = Some(scenario.stop_time);
        let mut controller = fmus.controller.instantiate("controller")?;
        controller.enter_initialization(scenario.tolerance, 0.0, stop)?;
        let axis = fmus.axis;
        for (name, value) in &scenario.controller {
            controller.set(axis.name(name), value)?;
        }
        let target = [
            (axis.name("target_position"), scenario.target_position),
            (axis.name("target_velocity"), scenario.target_velocity),
        ];
        for (name, value) in target {
            controller.set(name, &Value::Real(value))?;
        }
        let mut plant = fmus.plant.instantiate("plant")?;
        plant.enter_initialization(scenario.tolerance, 0.0, stop)?;
        for (name, value) in &scenario.plant {
            plant.set(axis.name(name), value)?;
        }
        controller.exit_initialization()?;
        plant.exit_initialization()?;
        Ok(Self {
            controller,
            plant,
            refs: Refs::resolve(fmus)?,
            step: scenario.step,
            k: 0,
        })
    }

    /// The current communication point `k·h`.
    #[inline]
    pub fn time(&self) -> f64 {
        #[allow(clippy::cast_precision_loss)]
        let k = self.k as f64;
        k * self.step
    }

    /// The exchange at the current point: the plant's readings to the
    /// controller, then the controller's answer. Does not advance time.
    #[inline]
    pub fn exchange(&mut self) -> Result<Sample> {
        let r = &self.refs;
        let mut state = [0.0; 5];
        self.plant.get_real(&r.plant_out, &mut state)?;
        self.controller.set_real(&r.controller_in, &state[3..])?;
        let mut real = [0.0; 2];
        self.controller.get_real(&r.controller_real, &mut real)?;
        let mut integer = [0; 2];
        self.controller
            .get_integer(&r.controller_integer, &mut integer)?;
        let mut boolean = [0; 1];
        self.controller
            .get_boolean(&r.controller_boolean, &mut boolean)?;
        Ok(Sample {
            t: self.time(),
            position: state[0],
            velocity: state[1],
            u: real[0],
            force: real[1],
            region: integer[0],
            reached: boolean[0] != 0,
            nu: state[2],
            switch_count: integer[1],
        })
    }

    /// Applies the controller's force of `sample` to the plant and steps
    /// both FMUs by `h`.
    #[inline]
    pub fn advance(&mut self, sample: &Sample) -> Result<()> {
        self.plant.set_real(&self.refs.plant_in, &[sample.force])?;
        let t = self.time();
        self.controller.do_step(t, self.step)?;
        self.plant.do_step(t, self.step)?;
        self.k += 1;
        Ok(())
    }

    /// The controller instance (for reading other outputs).
    pub fn controller(&mut self) -> &mut Slave<'a> {
        &mut self.controller
    }

    /// The plant instance.
    pub fn plant(&mut self) -> &mut Slave<'a> {
        &mut self.plant
    }

    /// Runs to the scenario's stop time (or `after_arrival` past the
    /// arrival), recording every communication point, then terminates both.
    pub fn run(mut self, scenario: &Scenario) -> Result<Trajectory> {
        let n = scenario.steps();
        let mut samples = Vec::with_capacity(usize::try_from(n + 1).unwrap_or(0));
        let mut arrival = None;
        for k in 0..=n {
            let s = self.exchange()?;
            samples.push(s);
            if s.reached && arrival.is_none() {
                arrival = Some(s.t);
            }
            let done = matches!((arrival, scenario.after_arrival), (Some(a), Some(after)) if s.t >= a + after);
            if k == n || done {
                break;
            }
            self.advance(&s)?;
        }
        self.controller.terminate()?;
        self.plant.terminate()?;
        Ok(Trajectory {
            scenario: scenario.name.clone(),
            samples,
        })
    }
}

/// Runs `scenario` on fresh instances of `fmus`.
pub fn simulate(fmus: &Fmus, scenario: &Scenario) -> Result<Trajectory> {
    ClosedLoop::new(fmus, scenario)?.run(scenario)
}
