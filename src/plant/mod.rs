//! The random-friction plant: friction-level processes and exact stick-slip integration.
//!
//! One degree of freedom under a held force and uncertain friction
//! (docs/design.md section 1, paper [18]-[19]):
//!
//! ```text
//! x1' = x2,    x2' ∈ a_max·(u − V(t)·F(x2)),    a_max = force_max/mass,  u = F_applied/force_max
//! ```
//!
//! `F(z) = f(z)` for `z ≠ 0` ([`FrictionShape`]) and the set `[−s, s]` at
//! rest; `V` is a [`FrictionProcess`]. The plant applies the force it is
//! given (through the optional lag): **no saturation** at `force_max`, so
//! `|u| > 1` is simulated as given; limiting the force is the controller's
//! business.
//!
//! # Stick and slip
//! At rest the body is held while `|u| <= hold(V)`,
//! `hold(V) = max(s, f(0+))·max(V, 0)`, and breaks away as soon as `|u|`
//! exceeds it. The `max(s, f(0+))` is the Filippov resolution for a
//! stiction factor below the sliding friction at zero speed: with
//! `s·V < |u| <= f(0+)·V` a body set in motion would decelerate at once, so
//! it stays at rest instead of chattering; for `s >= f(0+)` (the physical
//! case, and the default `s = 1` for every shape) it is `s·max(V, 0)`
//! (docs/design.md section 1). A moving body that reaches zero velocity
//! stops there (velocity exactly `0.0`) and then obeys the same rule: it
//! sticks, or slides off in the direction of `u` (a reversal).
//!
//! **Negative levels** (`V < 0`, allowed by the support `(−1, 1)`) model a
//! friction that pushes along the motion: at rest with `V <= 0` the holding
//! threshold is `0`, so any `u ≠ 0` breaks away (and `u = 0` stays at
//! rest); while sliding the "friction" accelerates the body.
//!
//! # Integration
//! Coulomb friction with the `constant` process and no lag has
//! piecewise-constant acceleration and is stepped in closed form
//! ([`coulomb`]); everything else goes through Dormand–Prince 5(4) with
//! event location ([`integrate`], [`crate::numerics::ode`]) at the relative
//! tolerance `tolerance` with absolute tolerances `tolerance·v_ref` (m/s)
//! and `tolerance·v_ref·1 s` (m), `v_ref = min(a_max·1 s, the shape's
//! speed scale)` (`stribeck_velocity`, the knee `(1 − c)/k` of the viscous
//! shape), so that slow creep near a stop is resolved as finely as the
//! shape varies. The end state of a step does not depend on how the
//! master slices time beyond that tolerance (the `ou` grid, the stops and
//! the breakaways are located in absolute time).
//!
//! # Drive chain: dead time and sensors
//! Between the `force` input and the lag, an optional dead time `T_d`
//! (`dead_time`, [`delay`]): the lag's input at `t` is the input held at
//! `t − T_d`, `0` before `start_time + T_d`. A step is split where the
//! delayed input changes and each piece is integrated as above (closed form
//! for Coulomb, the lag carried across the pieces), so the dead time is
//! exact for any communication step. The sensors ([`sensor`]) read the
//! state at each communication point: `measured_position` with white
//! Gaussian noise and the encoder's quantisation, `measured_velocity` with
//! white Gaussian noise, drawn from their own stream of the seed; `position`
//! and `velocity` stay the true state. With `dead_time`,
//! `encoder_resolution`, `position_noise` and `velocity_noise` all `0` the
//! plant is the plant without them, bit for bit.
//!
//! # Outputs
//! `friction_force` is defined by `mass·acceleration = applied − friction_force`:
//! `force_max·V·f(x2)` while sliding, the applied force itself while
//! stuck (the stiction balances it). See [`Plant::outputs`].
//!
//! # Example
//! ```
//! use rtoc::density::{Density, DensityKind, Support};
//! use rtoc::friction::FrictionShape;
//! use rtoc::plant::{Plant, PlantParams, ProcessKind};
//!
//! let density = Density::new(Support::new(0.2, 0.4)?, DensityKind::Uniform)?;
//! let mut params = PlantParams::new(density);
//! params.friction = FrictionShape::stribeck(0.5, 0.05, 2.0)?;
//! params.process = ProcessKind::Ou { tau: 0.1 };
//! params.seed = 42;
//! let mut plant = Plant::new(&params)?; // typed, named errors
//! let oracle_view = plant.process().clone(); // the realisation, in advance
//! let out = plant.outputs(0.0); // before the first step: at rest, held
//! assert!(out.stuck && out.velocity == 0.0);
//! for k in 1..=100 {
//!     plant.step_to(0.8, k as f64 * 1e-3)?; // 0.8 N held for 1 ms
//! }
//! let out = plant.outputs(0.8);
//! assert!(out.velocity > 0.0 && out.nu == oracle_view.clone().level(0.1, out.position));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod actuator;
mod coulomb;
mod delay;
mod integrate;
pub mod process;
mod rank_map;
mod sensor;

use serde::{Deserialize, Serialize};

use self::actuator::ForceProfile;
use self::coulomb::CoulombStep;
pub use self::delay::DEAD_TIME_MAX;
use self::delay::DelayLine;
use self::integrate::{Kinematics, Motion};
pub use self::process::{FrictionProcess, ProcessKind};
use self::sensor::Sensors;
use crate::bound;
use crate::density::Density;
use crate::error::{Key, ParamError, ParamResult, finite, in_closed, non_negative, positive};
use crate::friction::FrictionShape;
use crate::numerics::ode::{OdeError, Options};

/// The least relative tolerance the integrator can honour in `f64`.
pub const TOLERANCE_MIN: f64 = 1e-14;
/// The largest relative tolerance that still means something.
pub const TOLERANCE_MAX: f64 = 0.1;

/// The parameters of the plant, with their FMU names (docs/design.md section 6).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    /// `mass` (kg), `> 0`.
    pub mass: f64,
    /// `force_max` (N), `> 0`: the force at `u = ±1`.
    pub force_max: f64,
    /// `position_start` (m).
    pub position_start: f64,
    /// `velocity_start` (m/s).
    pub velocity_start: f64,
    /// The friction shape `f` (`friction_model` and its parameters).
    pub friction: FrictionShape,
    /// `stiction` `s >= 0`.
    pub stiction: f64,
    /// The density `h` of the level on `[nu_min, nu_max]` (`density` and its parameters).
    pub density: Density,
    /// `process` with `tau` or `ell`.
    pub process: ProcessKind,
    /// `seed`.
    pub seed: u64,
    /// `actuator_time_constant` `T_a >= 0` (s), `0` = no lag.
    pub actuator_time_constant: f64,
    /// `tolerance`: relative tolerance of the integrator, `1e-14 <= tolerance <= 0.1`.
    pub tolerance: f64,
    /// The start time (s) of the simulation (`fmi2SetupExperiment`).
    pub start_time: f64,
    /// `dead_time` `T_d` (s), `0 <= T_d <= 1` ([`DEAD_TIME_MAX`]), `0` =
    /// none: the force acting at `t` (before the lag) is the input held at
    /// `t − T_d`, and `0` before `start_time + T_d`.
    #[serde(default)]
    pub dead_time: f64,
    /// `encoder_resolution` `r >= 0` (m): `measured_position` is rounded to
    /// the nearest multiple of `r`; `0` = no quantisation.
    #[serde(default)]
    pub encoder_resolution: f64,
    /// `position_noise` `σ_x >= 0` (m): the standard deviation of the white
    /// Gaussian noise on `measured_position` (before the quantisation).
    #[serde(default)]
    pub position_noise: f64,
    /// `velocity_noise` `σ_v >= 0` (m/s): the standard deviation of the
    /// white Gaussian noise on `measured_velocity`.
    #[serde(default)]
    pub velocity_noise: f64,
}

impl PlantParams {
    /// The FMU's start values (`mass = 1`, `force_max = 1`, at rest at 0,
    /// Coulomb, `s = 1`, `constant`, seed 1, no lag, `tolerance = 1e-9`, no
    /// dead time, exact sensors) with the given density.
    pub fn new(density: Density) -> Self {
        Self {
            mass: 1.0,
            force_max: 1.0,
            position_start: 0.0,
            velocity_start: 0.0,
            friction: FrictionShape::Coulomb,
            stiction: 1.0,
            density,
            process: ProcessKind::Constant,
            seed: 1,
            actuator_time_constant: 0.0,
            tolerance: 1e-9,
            start_time: 0.0,
            dead_time: 0.0,
            encoder_resolution: 0.0,
            position_noise: 0.0,
            velocity_noise: 0.0,
        }
    }
}

/// Why a step was refused or failed. The plant's state is unchanged.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepError {
    /// The input `force` is NaN or infinite.
    NonFiniteForce {
        /// The value received.
        force: f64,
    },
    /// The communication step size is not a positive finite number.
    InvalidStepSize {
        /// The value received.
        h: f64,
    },
    /// The integrator could not meet its tolerance.
    Integrator(OdeError),
    /// More stick/slip switches in one step than any real motion has.
    TooManySwitches {
        /// Where it happened.
        time: f64,
    },
}

impl std::fmt::Display for StepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NonFiniteForce { force } => non_finite_force(*force).fmt(f),
            Self::InvalidStepSize { h } => write!(
                f,
                "invalid communication step size {h}: allowed 0 < step size < inf"
            ),
            Self::Integrator(e) => write!(f, "plant integration failed: {e}"),
            Self::TooManySwitches { time } => {
                write!(
                    f,
                    "more than 100000 stick/slip switches in one step at t = {time}"
                )
            }
        }
    }
}

/// The input `force` that is NaN or infinite.
fn non_finite_force(force: f64) -> ParamError {
    ParamError::new("force", force, "a finite number")
}

impl StepError {
    /// The invalid input as a parameter error, by its key (`force`), where
    /// the error is one.
    pub fn as_param(&self) -> Option<ParamError> {
        match *self {
            Self::NonFiniteForce { force } => Some(non_finite_force(force)),
            _ => None,
        }
    }
}

impl std::error::Error for StepError {}

/// The FMU outputs at the current time under a given input.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantOutputs {
    /// `position` `x1` (m).
    pub position: f64,
    /// `velocity` `x2` (m/s); exactly `0.0` at rest.
    pub velocity: f64,
    /// `acceleration` (m/s²) at this instant under this input.
    pub acceleration: f64,
    /// `friction_force` (N): `mass·acceleration = applied − friction_force`.
    pub friction_force: f64,
    /// `nu`: the current level `V`.
    pub nu: f64,
    /// `stuck`: at rest and held by stiction under this input.
    pub stuck: bool,
    /// `measured_position` (m): the encoder's reading of `position`, with
    /// its noise and quantisation; `position` itself with exact sensors.
    pub measured_position: f64,
    /// `measured_velocity` (m/s): the reading of `velocity` with its noise;
    /// `velocity` itself with exact sensors.
    pub measured_velocity: f64,
}

/// The validated constants of the motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Config {
    mass: f64,
    force_max: f64,
    a_max: f64,
    shape: FrictionShape,
    stiction: f64,
    /// `max(s, f(0+))`.
    hold_ratio: f64,
    actuator_time_constant: f64,
    /// `T_d`, `0` = none.
    dead_time: f64,
    sensors: Sensors,
    rtol: f64,
    atol: [f64; 2],
}

/// The random-friction plant: state, parameters and friction realisation.
/// `Clone + Serialize + Deserialize` (an FMU state is a clone or its
/// serialisation; a restored copy replays bit-identically).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    config: Config,
    process: FrictionProcess,
    t: f64,
    x1: f64,
    x2: f64,
    /// `F`, the force applied to the body (the lag's state).
    applied: f64,
    /// `V(t, x1)`, cached for [`Plant::outputs`].
    nu: f64,
    /// The integrator's last step size (a start value, not a result).
    h_hint: f64,
    /// Stops (moving to rest) so far.
    stops: u64,
    /// The inputs still to reach the body through the dead time.
    delay: DelayLine,
    /// Communication steps so far: the index of the current communication
    /// point (the sensors' draws are addressed by it).
    points: u64,
}

/// The memory of a [`Plant`] ([`Plant::memory`]): its state, everything
/// the parameters do not determine (the friction realisation is a pure
/// function of the seed, time and position, the sensors' noise of the seed
/// and the point count).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Memory {
    t: f64,
    x1: f64,
    x2: f64,
    applied: f64,
    nu: f64,
    h_hint: f64,
    stops: u64,
    delay: DelayLine,
    points: u64,
}

impl Plant {
    /// Validates `p` and builds the plant at `p.start_time`, at rest
    /// applied force `0`.
    pub fn new(p: &PlantParams) -> ParamResult<Self> {
        let config = Config::new(p)?;
        finite("position_start", p.position_start)?;
        finite("velocity_start", p.velocity_start)?;
        finite("start_time", p.start_time)?;
        let mut process = FrictionProcess::new(p.process, &p.density, p.seed, p.start_time)?;
        let nu = process.level(p.start_time, p.position_start);
        Ok(Self {
            config,
            process,
            t: p.start_time,
            x1: p.position_start,
            // −0.0 is at rest too; report it as 0.0
            x2: p.velocity_start + 0.0,
            applied: 0.0,
            nu,
            h_hint: 0.0,
            stops: 0,
            delay: DelayLine::default(),
            points: 0,
        })
    }

    /// The memory: the state of the motion, the actuator, the dead time
    /// and the integrator, the stop count and the communication point.
    pub fn memory(&self) -> Memory {
        Memory {
            t: self.t,
            x1: self.x1,
            x2: self.x2,
            applied: self.applied,
            nu: self.nu,
            h_hint: self.h_hint,
            stops: self.stops,
            delay: self.delay.clone(),
            points: self.points,
        }
    }

    /// Puts back a [`memory`](Self::memory) taken from a plant built with
    /// the same parameters: this one then continues bit for bit as that one
    /// would (the friction process's caches are filled again on demand, to
    /// the same values).
    pub fn restore(&mut self, memory: Memory) {
        let Memory {
            t,
            x1,
            x2,
            applied,
            nu,
            h_hint,
            stops,
            delay,
            points,
        } = memory;
        (self.t, self.x1, self.x2) = (t, x1, x2);
        (self.applied, self.nu, self.h_hint, self.stops) = (applied, nu, h_hint, stops);
        (self.delay, self.points) = (delay, points);
    }

    /// The current time (s).
    pub fn time(&self) -> f64 {
        self.t
    }

    /// `x1` (m).
    pub fn position(&self) -> f64 {
        self.x1
    }

    /// `x2` (m/s).
    pub fn velocity(&self) -> f64 {
        self.x2
    }

    /// The force applied to the body (N) at the end of the last step: the
    /// (delayed) input without lag, the lag's state with it.
    pub fn applied_force(&self) -> f64 {
        self.applied
    }

    /// `(measured_position, measured_velocity)` at the current
    /// communication point: the sensors' readings of the state (the state
    /// itself with exact sensors). The same at every call until the next
    /// step.
    pub fn measured(&self) -> (f64, f64) {
        self.config.sensors.measure(self.x1, self.x2, self.points)
    }

    /// The current level `V`.
    pub fn nu(&self) -> f64 {
        self.nu
    }

    /// How many times the body has come to rest from a motion so far (a
    /// velocity changes sign only through one of these).
    pub fn stop_count(&self) -> u64 {
        self.stops
    }

    /// The friction realisation (clone it to know the future in advance).
    pub fn process(&self) -> &FrictionProcess {
        &self.process
    }

    /// `a_max = force_max / mass` (m/s²).
    pub fn a_max(&self) -> f64 {
        self.config.a_max
    }

    /// The holding threshold on `|u|` at rest for a level `nu`:
    /// `max(s, f(0+))·max(nu, 0)` (module docs).
    pub fn holding_threshold(&self, nu: f64) -> f64 {
        self.config.hold_ratio * nu.max(0.0)
    }

    /// The applied force if `force_in` were set now: the input itself
    /// without lag or dead time (direct feedthrough), the input of `T_d`
    /// ago with a dead time and no lag, the lag's state with it.
    fn applied_now(&self, force_in: f64) -> f64 {
        let c = &self.config;
        if c.actuator_time_constant != 0.0 {
            self.applied
        } else if c.dead_time != 0.0 {
            self.delay.at(self.t, c.dead_time)
        } else {
            force_in
        }
    }

    /// The outputs at the current time with `force_in` as the input (call
    /// after setting the input, before stepping).
    pub fn outputs(&self, force_in: f64) -> PlantOutputs {
        let c = &self.config;
        let applied = self.applied_now(force_in);
        let u = applied / c.force_max;
        let nu = self.nu;
        let (acceleration, friction_force, stuck) = if self.x2 == 0.0 {
            if u.abs() <= self.holding_threshold(nu) || !u.is_finite() {
                (0.0, applied, true)
            } else {
                // breaking away now, along u
                let friction = c.force_max * nu * u.signum() * c.shape.limit_at_zero();
                ((applied - friction) / c.mass, friction, false)
            }
        } else {
            let friction = c.force_max * nu * c.shape.f(self.x2);
            ((applied - friction) / c.mass, friction, false)
        };
        let (measured_position, measured_velocity) = self.measured();
        PlantOutputs {
            position: self.x1,
            velocity: self.x2,
            acceleration,
            friction_force,
            nu,
            stuck,
            measured_position,
            measured_velocity,
        }
    }

    /// Advances by one communication step of length `h` with `force_in`
    /// held, to `time() + h`. On error the state is unchanged.
    pub fn step(&mut self, force_in: f64, h: f64) -> Result<(), StepError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(StepError::InvalidStepSize { h });
        }
        self.advance(force_in, self.t + h, h)
    }

    /// Advances to the time `t_end > time()` with `force_in` held. The FMU
    /// glue passes `currentCommunicationPoint + communicationStepSize`, so
    /// the plant's clock is the master's (no drift from summing steps).
    pub fn step_to(&mut self, force_in: f64, t_end: f64) -> Result<(), StepError> {
        let h = t_end - self.t;
        if !(t_end.is_finite() && h > 0.0) {
            return Err(StepError::InvalidStepSize { h });
        }
        self.advance(force_in, t_end, h)
    }

    fn advance(&mut self, force_in: f64, t_end: f64, h: f64) -> Result<(), StepError> {
        if !force_in.is_finite() {
            return Err(StepError::NonFiniteForce { force: force_in });
        }
        let mut s = Stretch {
            t: self.t,
            x1: self.x1,
            x2: self.x2,
            applied: self.applied,
            h_hint: self.h_hint,
            stops: 0,
        };
        let dead_time = self.config.dead_time;
        if dead_time == 0.0 {
            self.piece(&mut s, force_in, t_end, h)?;
        } else {
            let pushed = self.delay.push(self.t, force_in);
            if let Err(e) = self.delayed(&mut s, t_end) {
                if pushed {
                    self.delay.undo_push();
                }
                return Err(e);
            }
            self.delay.forget_before(t_end, dead_time);
        }
        self.t = t_end;
        self.x1 = s.x1;
        self.x2 = s.x2;
        self.stops += s.stops;
        self.applied = s.applied;
        self.h_hint = s.h_hint;
        self.nu = self.process.level(self.t, self.x1);
        self.points += 1;
        Ok(())
    }

    /// The step to `t_end` through the dead time: split at the breakpoints
    /// of the delayed input, each piece with its input held (module
    /// [`delay`]).
    fn delayed(&mut self, s: &mut Stretch, t_end: f64) -> Result<(), StepError> {
        let dead_time = self.config.dead_time;
        // A breakpoint that rounding puts a hair before the end of the step
        // (a dead time of whole steps: `t_k + d` against `t_{k+d/h}`) is the
        // end of the step, and a hair after its start is its start: a piece
        // of 1e-20 s is no motion, and the integrator cannot step it.
        let hair = 1e-12 * t_end.abs().max(1.0);
        while s.t < t_end {
            let b = self
                .delay
                .next_breakpoint(s.t, dead_time)
                .filter(|&b| b < t_end - hair)
                .unwrap_or(t_end);
            if b - s.t <= hair && b < t_end {
                s.t = b;
                continue;
            }
            let input = self.delay.at(s.t, dead_time);
            self.piece(s, input, b, b - s.t)?;
        }
        Ok(())
    }

    /// Advances `s` to `t1 = s.t + h` with `input` (the force before the
    /// lag) held: in closed form when it can, else with the event-located
    /// integrator. Commits nothing to the plant (the caller does).
    #[inline]
    fn piece(&mut self, s: &mut Stretch, input: f64, t1: f64, h: f64) -> Result<(), StepError> {
        let c = &self.config;
        let force = ForceProfile::lagged(input, s.applied, s.t, c.actuator_time_constant);
        let (x1, x2, stops) = if self.closed_form(&force) {
            CoulombStep {
                a_max: c.a_max,
                u: input / c.force_max,
                nu: self.nu,
                hold: self.holding_threshold(self.nu),
            }
            .advance(s.x1, s.x2, h)
        } else {
            self.integrate(force, s, t1)?
        };
        s.t = t1;
        s.x1 = x1;
        s.x2 = x2 + 0.0;
        s.stops += stops;
        s.applied = force.at(t1);
        Ok(())
    }

    /// Coulomb friction, a constant level and a constant applied force.
    fn closed_form(&self, force: &ForceProfile) -> bool {
        self.config.shape.is_coulomb() && force.is_constant() && !self.varying_level()
    }

    fn varying_level(&self) -> bool {
        self.process.varies_in_time() || self.process.varies_in_position()
    }

    /// The event-located step from `s` to `t_end`: the new `(x1, x2)` and
    /// the stops on the way; carries the integrator's step size in `s`.
    fn integrate(
        &mut self,
        force: ForceProfile,
        s: &mut Stretch,
        t_end: f64,
    ) -> Result<(f64, f64, u64), StepError> {
        let c = &self.config;
        let nu_min = self.process.density().support().nu_min;
        let mut h_hint = s.h_hint;
        let mut k = Kinematics {
            t: s.t,
            x1: s.x1,
            x2: s.x2,
            stops: 0,
        };
        Motion {
            a_max: c.a_max,
            force_max: c.force_max,
            shape: c.shape,
            hold_ratio: c.hold_ratio,
            nu_min,
            process: &mut self.process,
            force,
            opts: Options::new(c.rtol, c.atol),
        }
        .advance(&mut k, t_end, &mut h_hint)?;
        s.h_hint = h_hint;
        Ok((k.x1, k.x2, k.stops))
    }
}

/// The state during a step, committed to the plant at its end (a refused
/// or failed step leaves the plant as it was).
#[derive(Debug, Clone, Copy)]
struct Stretch {
    t: f64,
    x1: f64,
    x2: f64,
    /// The force on the body (the lag's state).
    applied: f64,
    h_hint: f64,
    stops: u64,
}

impl Config {
    fn new(p: &PlantParams) -> ParamResult<Self> {
        let a_max = crate::error::a_max(p.mass, p.force_max)?;
        let stiction = non_negative("stiction", p.stiction)?;
        let actuator_time_constant =
            non_negative("actuator_time_constant", p.actuator_time_constant)?;
        let dead_time = in_closed("dead_time", p.dead_time, 0.0, DEAD_TIME_MAX)?;
        let sensors = Sensors::new(
            p.encoder_resolution,
            p.position_noise,
            p.velocity_noise,
            p.seed,
        )?;
        let rtol = tolerance(p.tolerance)?;
        p.friction.validate()?;
        let v_ref = a_max.min(speed_scale(&p.friction));
        Ok(Self {
            mass: p.mass,
            force_max: p.force_max,
            a_max,
            shape: p.friction,
            stiction,
            hold_ratio: stiction.max(p.friction.limit_at_zero()),
            actuator_time_constant,
            dead_time,
            sensors,
            rtol,
            atol: [rtol * v_ref, rtol * v_ref],
        })
    }
}

fn tolerance(value: f64) -> ParamResult<f64> {
    let allowed = bound![
        format!("{TOLERANCE_MIN:e} <= "),
        Key("tolerance"),
        format!(" <= {TOLERANCE_MAX}")
    ];
    positive("tolerance", value)?;
    if (TOLERANCE_MIN..=TOLERANCE_MAX).contains(&value) {
        Ok(value)
    } else {
        Err(ParamError::new("tolerance", value, allowed))
    }
}

/// The speed over which the shape changes (m/s), `inf` for Coulomb.
fn speed_scale(shape: &FrictionShape) -> f64 {
    match *shape {
        FrictionShape::Coulomb => f64::INFINITY,
        FrictionShape::Stribeck {
            stribeck_velocity, ..
        } => stribeck_velocity,
        FrictionShape::CoulombViscous { .. } => shape.kinks().unwrap_or(f64::INFINITY),
    }
}
