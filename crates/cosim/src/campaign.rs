//! The loop of a campaign: batches of closed loops of the two FMUs, one
//! row of measurements per run, as `rtoc_campaign`'s fmpy loop measures
//! them (`tools/python/rtoc_campaign/loop.py`), call for call, so that both
//! give the same rows bit for bit.
//!
//! The exchange is the master's ([`crate::master`]): at each communication
//! point `t_k = k·h` the plant's sensor readings (`measured_position`,
//! `measured_velocity`) to the controller, its `force` (direct
//! feedthrough) to the plant, then `fmi2DoStep` of the controller and of
//! the plant from `t_k` by `h`. The measurements see the plant's true
//! state, with the controller's tolerances:
//!
//! * `T`: the settling time, the communication point from which the state
//!   stays within `position_tolerance` and `velocity_tolerance` of the
//!   target up to the end of the run; a run ends at `stop_time`, or earlier
//!   once the state has stayed inside for `hold` seconds (`hold = 0`:
//!   never). Not inside at the end: not settled, `T` = NaN.
//! * `overshoot`: the largest excursion past the target position (in the
//!   direction of the move) beyond `position_tolerance`, `>= 0`.
//! * `sign_changes`: sign changes of `u` (zeros skipped) up to the first
//!   arrival (the whole run if it never arrives).
//!
//! A run the FMUs refuse (a value at `fmi2ExitInitializationMode`, an
//! error in a step) gives a row whose `error` names the FMU and says what
//! it logged, its measurements NaN: the batch goes on with the next run on
//! fresh instances.
//!
//! Instances are kept across the runs of a batch ([`Reuse`]): an FMU
//! initialised with the parameters of the run before has its state saved,
//! and the runs after it with those parameters set that state instead of
//! initialising (the controller's parameters vary by grid point only, so
//! most runs of a task reuse its curves); other parameters reset the
//! instance (`fmi2Reset`) and initialise it. `cargo xtask bench campaign`
//! measures the three ways.

use std::time::Instant;

use rtoc::control::oracle::{Mechanics, chain_bound};
use rtoc::friction::FrictionShape;

use crate::error::{Error, Result};
use crate::master::Fmus;
use crate::messages;
use crate::slave::{Fmu, Slave, State};
use crate::value::Value;

/// How a batch treats instances from one run to the next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reuse {
    /// A new instance per run (`fmi2Instantiate` .. `fmi2FreeInstance`), as
    /// the fmpy loop does.
    Fresh,
    /// One instance per FMU, `fmi2Reset` and initialised again per run.
    Reset,
    /// As `Reset`, but an FMU's state is saved after an initialisation with
    /// the parameters of the run before, and set again (`fmi2SetFMUstate`)
    /// for the runs after it with those parameters.
    SavedState,
}

/// The settings shared by the runs of a batch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// The communication step `h` (s).
    pub step: f64,
    /// A run ends here at the latest (s); also the experiment's stop time.
    pub stop_time: f64,
    /// ... or once the state has stayed within the tolerances this long (s).
    pub hold: f64,
}

/// One run: the start values of each FMU, set in this order (enumerations
/// by item name).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Run {
    /// `TimeOptimalController`'s.
    pub controller: Vec<(String, Value)>,
    /// `RandomFrictionPlant`'s.
    pub plant: Vec<(String, Value)>,
}

/// What a run gave.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The plant's friction level after its initialisation.
    pub nu: f64,
    /// The controller's estimate after its initialisation.
    pub nu_hat: f64,
    /// The settling time (s), NaN if not settled.
    pub t: f64,
    /// The largest excursion past the target beyond the tolerance (m).
    pub overshoot: f64,
    /// Sign changes of `u` up to the first arrival; -1 for a failed run.
    pub sign_changes: i64,
    /// Inside the tolerances at the end of the run.
    pub settled: bool,
    /// When the run ended (s).
    pub end_time: f64,
    /// Empty, or what the FMU that refused the run logged.
    pub error: String,
    /// Wall-clock seconds of the run.
    pub wall_time: f64,
}

impl Row {
    fn failed(error: String, wall: Instant) -> Self {
        Self {
            nu: f64::NAN,
            nu_hat: f64::NAN,
            t: f64::NAN,
            overshoot: f64::NAN,
            sign_changes: -1,
            settled: false,
            end_time: f64::NAN,
            error,
            wall_time: wall.elapsed().as_secs_f64(),
        }
    }
}

/// Why a run failed: the FMU and, when in the loop, the time.
struct Refusal {
    fmu: String,
    at: Option<f64>,
    error: Box<Error>,
}

impl Refusal {
    /// `"<FMU>: <its messages>"`, or `"<FMU> at t = <t> s: ..."` in the
    /// loop; the master's own error where the FMU logged nothing.
    fn message(self, logged: &[(String, String)]) -> String {
        let said: Vec<&str> = logged
            .iter()
            .filter(|(instance, _)| *instance == self.fmu)
            .map(|(_, m)| m.as_str())
            .collect();
        let said = if said.is_empty() {
            self.error.to_string()
        } else {
            said.join("; ")
        };
        match self.at {
            None => format!("{}: {said}", self.fmu),
            Some(t) => format!("{} at t = {t:.6} s: {said}", self.fmu),
        }
    }
}

/// One FMU's instance in a batch, and its state after an initialisation
/// with parameters that repeat.
struct Kept<'a> {
    fmu: &'a Fmu,
    slave: Option<Slave<'a>>,
    saved: Option<State>,
    /// The parameters `saved` was initialised with.
    saved_for: Option<Vec<(String, Value)>>,
    /// The parameters of the last initialisation.
    last: Option<Vec<(String, Value)>>,
}

impl<'a> Kept<'a> {
    fn new(fmu: &'a Fmu) -> Self {
        Self {
            fmu,
            slave: None,
            saved: None,
            saved_for: None,
            last: None,
        }
    }

    /// The instance initialised with `values` for `settings`.
    fn start(
        &mut self,
        values: &[(String, Value)],
        settings: &Settings,
        reuse: Reuse,
    ) -> Result<&mut Slave<'a>> {
        let fmu = self.fmu;
        let name = fmu.name();
        if reuse == Reuse::SavedState
            && self.saved_for.as_deref() == Some(values)
            && let (Some(slave), Some(state)) = (self.slave.as_mut(), self.saved.as_ref())
        {
            slave.restore_state(state)?;
            return Ok(self.slave.as_mut().expect("just used"));
        }
        self.saved_for = None;
        let slave = match (reuse, self.slave.take()) {
            (Reuse::Reset | Reuse::SavedState, Some(mut s)) => {
                s.reset()?;
                s
            }
            _ => {
                // a new instance drops the states the old one saved
                self.saved = None;
                fmu.instantiate(name)?
            }
        };
        let slave = self.slave.insert(slave);
        slave.enter_initialization(None, 0.0, Some(settings.stop_time))?;
        for (name, value) in values {
            slave.set(name, value)?;
        }
        slave.exit_initialization()?;
        // saved once the parameters repeat: a plant whose seed changes with
        // every run is never saved (a save costs a copy of the instance)
        if reuse == Reuse::SavedState {
            if self.last.as_deref() == Some(values) {
                slave.save_state(&mut self.saved)?;
                self.saved_for = self.last.take();
            } else {
                self.last = Some(values.to_vec());
            }
        }
        Ok(slave)
    }

    /// After a refused run: the instance cannot go on.
    fn discard(&mut self) {
        self.slave = None;
        self.saved = None;
        self.saved_for = None;
        self.last = None;
    }

    /// After a run, unless the instance is kept.
    fn finish(&mut self, reuse: Reuse) {
        if reuse == Reuse::Fresh {
            self.discard();
        }
    }
}

/// Runs of the two FMUs, instances kept across runs as `reuse` says.
pub struct Batch<'a> {
    controller: Kept<'a>,
    plant: Kept<'a>,
    reuse: Reuse,
}

impl<'a> Batch<'a> {
    /// A batch of `fmus`, the FMUs' messages captured for the rows.
    pub fn new(fmus: &'a Fmus, reuse: Reuse) -> Self {
        messages::capture();
        Self {
            controller: Kept::new(&fmus.controller),
            plant: Kept::new(&fmus.plant),
            reuse,
        }
    }

    /// One run's row.
    pub fn run(&mut self, settings: &Settings, run: &Run) -> Row {
        let wall = Instant::now();
        messages::clear();
        let result = self.measure(settings, run);
        let row = match result {
            Ok(mut row) => {
                row.wall_time = wall.elapsed().as_secs_f64();
                row
            }
            Err(refusal) => {
                self.controller.discard();
                self.plant.discard();
                Row::failed(refusal.message(&messages::take()), wall)
            }
        };
        self.controller.finish(self.reuse);
        self.plant.finish(self.reuse);
        row
    }

    fn measure(&mut self, settings: &Settings, run: &Run) -> std::result::Result<Row, Refusal> {
        let reuse = self.reuse;
        let refused = |fmu: &Fmu, at: Option<f64>| {
            let fmu = fmu.name().to_owned();
            move |error| Refusal {
                fmu,
                at,
                error: Box::new(error),
            }
        };
        let (cf, pf) = (self.controller.fmu, self.plant.fmu);
        let c = self
            .controller
            .start(&run.controller, settings, reuse)
            .map_err(refused(cf, None))?;
        let p = self
            .plant
            .start(&run.plant, settings, reuse)
            .map_err(refused(pf, None))?;
        let Probe {
            target,
            ptol,
            vtol,
            x0,
            nu,
            nu_hat,
            refs,
        } = Probe::read(c, p).map_err(refused(cf, None))?;
        let direction = if target >= x0 { 1.0 } else { -1.0 };
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let n_steps = (settings.stop_time / settings.step + 1e-9).floor() as u64;
        let (step, hold) = (settings.step, settings.hold);
        let mut entered: Option<f64> = None;
        let mut arrived = false;
        let mut excursion = f64::NEG_INFINITY;
        let (mut last_sign, mut changes) = (0.0, 0i64);
        let mut t = 0.0;
        let mut x = [0.0; 4];
        let mut fu = [0.0; 2];
        for k in 0..=n_steps {
            #[allow(clippy::cast_precision_loss)]
            let tk = k as f64 * step; // computed, never accumulated
            t = tk;
            p.get_real(&refs.plant_out, &mut x)
                .map_err(refused(pf, Some(t)))?;
            c.set_real(&refs.controller_in, &x[2..])
                .map_err(refused(cf, Some(t)))?;
            c.get_real(&refs.controller_out, &mut fu)
                .map_err(refused(cf, Some(t)))?;
            let (e1, x2, u) = (x[0] - target, x[1], fu[1]);
            if direction * e1 > excursion {
                excursion = direction * e1;
            }
            if -ptol <= e1 && e1 <= ptol && -vtol <= x2 && x2 <= vtol {
                arrived = true;
                let since = *entered.get_or_insert(t);
                if hold > 0.0 && t - since >= hold - 1e-12 {
                    break;
                }
            } else {
                entered = None;
                if !arrived && u != 0.0 {
                    let sign = if u > 0.0 { 1.0 } else { -1.0 };
                    if sign != last_sign {
                        changes += i64::from(last_sign != 0.0);
                        last_sign = sign;
                    }
                }
            }
            if k == n_steps {
                break;
            }
            p.set_real(&refs.plant_in, &fu[..1])
                .map_err(refused(pf, Some(t)))?;
            c.do_step(t, step).map_err(refused(cf, Some(t)))?;
            p.do_step(t, step).map_err(refused(pf, Some(t)))?;
        }
        let settled = entered.is_some();
        Ok(Row {
            nu,
            nu_hat,
            t: entered.unwrap_or(f64::NAN),
            overshoot: (excursion - ptol).max(0.0),
            sign_changes: changes,
            settled,
            end_time: t,
            error: String::new(),
            wall_time: 0.0,
        })
    }
}

/// What a run reads from the initialised FMUs before its loop.
struct Probe {
    target: f64,
    ptol: f64,
    vtol: f64,
    x0: f64,
    nu: f64,
    nu_hat: f64,
    refs: Refs,
}

/// The value references of the exchange.
struct Refs {
    /// plant `position`, `velocity`, `measured_position`, `measured_velocity`
    plant_out: [u32; 4],
    /// plant `force`
    plant_in: [u32; 1],
    /// controller `position`, `velocity`
    controller_in: [u32; 2],
    /// controller `force`, `u`
    controller_out: [u32; 2],
}

impl Probe {
    fn read(c: &mut Slave<'_>, p: &mut Slave<'_>) -> Result<Self> {
        let (cf, pf) = (c.fmu(), p.fmu());
        let refs = Refs {
            plant_out: [
                pf.vr("position")?,
                pf.vr("velocity")?,
                pf.vr("measured_position")?,
                pf.vr("measured_velocity")?,
            ],
            plant_in: [pf.vr("force")?],
            controller_in: [cf.vr("position")?, cf.vr("velocity")?],
            controller_out: [cf.vr("force")?, cf.vr("u")?],
        };
        Ok(Self {
            target: c.real("target_position")?,
            ptol: c.real("position_tolerance")?,
            vtol: c.real("velocity_tolerance")?,
            nu_hat: c.real("nu_hat")?,
            x0: p.real("position_start")?,
            nu: p.real("nu")?,
            refs,
        })
    }
}

/// Runs `runs` through one [`Batch`] of `fmus`.
pub fn run_batch(fmus: &Fmus, settings: &Settings, runs: &[Run], reuse: Reuse) -> Vec<Row> {
    let mut batch = Batch::new(fmus, reuse);
    runs.iter().map(|r| batch.run(settings, r)).collect()
}

/// A plant's friction shape by the FMUs' parameter names.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Friction<'a> {
    /// `friction_model`'s item name: `coulomb`, `stribeck`, `coulomb_viscous`.
    pub model: &'a str,
    /// `coulomb_ratio`.
    pub coulomb_ratio: f64,
    /// `stribeck_velocity` (m/s).
    pub stribeck_velocity: f64,
    /// `stribeck_exponent`.
    pub stribeck_exponent: f64,
    /// `viscous_k` (s/m).
    pub viscous_k: f64,
}

impl Friction<'_> {
    fn shape(&self) -> Option<FrictionShape> {
        Some(match self.model {
            "coulomb" => FrictionShape::Coulomb,
            "stribeck" => FrictionShape::Stribeck {
                coulomb_ratio: self.coulomb_ratio,
                stribeck_velocity: self.stribeck_velocity,
                stribeck_exponent: self.stribeck_exponent,
            },
            "coulomb_viscous" => FrictionShape::CoulombViscous {
                coulomb_ratio: self.coulomb_ratio,
                viscous_k: self.viscous_k,
            },
            _ => return None,
        })
    }
}

/// `T_bound` (s): the least time of a rest-to-rest move over `distance`
/// (m) of the plant behind its dead time and actuator lag (s), at its
/// constant level `nu`: `rtoc::control::oracle::chain_bound` with the
/// plant's `a_max = force_max / mass`, friction shape and stiction. NaN
/// where there is none (the body held by stiction, a move shorter than
/// the least one from breakaway, an unknown shape).
#[allow(clippy::too_many_arguments)]
pub fn t_bound(
    distance: f64,
    mass: f64,
    force_max: f64,
    nu: f64,
    friction: &Friction<'_>,
    stiction: f64,
    lag: f64,
    dead_time: f64,
) -> f64 {
    let Some(shape) = friction.shape() else {
        return f64::NAN;
    };
    let mech = Mechanics {
        a_max: force_max / mass,
        shape,
        stiction,
    };
    chain_bound(&mech, nu, lag, dead_time, distance).map_or(f64::NAN, |b| b.t_bound)
}
