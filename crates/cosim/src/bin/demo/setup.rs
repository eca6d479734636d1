//! One closed loop of the demo in the library's terms, so that the same
//! description gives the scenario the FMUs run and the curves the figures
//! draw (through `rtoc`'s own law).

use cosim::Scenario;
use rtoc::control::controller::Actuator;
use rtoc::control::decision::Rule;
use rtoc::control::law::{Law, LawParams, Structure, VelocityLimit};
use rtoc::density::{Density, DensityKind, Support};
use rtoc::friction::FrictionShape;

/// The communication step of every demo run (s).
pub const STEP: f64 = 1e-3;
/// The longest run (s).
const STOP: f64 = 25.0;
/// How long a run goes on after arrival (s), to show the hold.
const AFTER_ARRIVAL: f64 = 0.5;

/// The plant's friction level.
#[derive(Debug, Clone, Copy)]
pub enum Level {
    /// A known constant `ν` (`nu_min = nu_max = ν` in the plant).
    Known(f64),
    /// One draw from the controller's density (`process = constant`).
    Drawn {
        /// The plant's `seed`.
        seed: i64,
    },
}

/// The controller's default `position_tolerance` (m) and
/// `velocity_tolerance` (m/s).
const TOLERANCE: (f64, f64) = (1e-3, 1e-3);

/// A closed loop (by default mass 1 kg, force limit 1 N, so `a_max = 1` as
/// in the paper; Coulomb friction; `h` = 1 ms).
#[derive(Debug, Clone)]
pub struct Setup {
    pub structure: Structure,
    pub actuator: Actuator,
    /// The controller's support `[ν−, ν+]` (uniform density).
    pub support: (f64, f64),
    pub rule: Rule,
    /// `nu_tilde_offset` `ν̂ − ν̃`.
    pub offset: f64,
    /// `velocity_limit`, `velocity_limit_tilde` (m/s; 0 = none / hard).
    pub limit: (f64, f64),
    pub plant: Level,
    /// `(x1, x2)` at `t = 0`.
    pub start: (f64, f64),
    /// `(p_f, w_f)`.
    pub target: (f64, f64),
    /// `adaptation = posterior` (the rule applied to the posterior of the
    /// level; beyond the paper) instead of `none`.
    pub adaptive: bool,
    /// `mass` (kg; `inertia`, kg.m2, on the rotational twins) and
    /// `force_max` (N; `torque_max`, N.m) on both FMUs.
    pub mass: f64,
    pub force_max: f64,
    /// The controller's `position_tolerance`, `velocity_tolerance`: also
    /// the box a settled state stays in.
    pub tolerance: (f64, f64),
}

impl Setup {
    /// Bang-bang with a known level `ν = ν̂ = 0.3` on the support
    /// `[0.2, 0.4]`, from `start` to rest at the origin.
    pub fn new(start: (f64, f64)) -> Self {
        Self {
            structure: Structure::BangBang,
            actuator: Actuator::Proportional,
            support: (0.2, 0.4),
            rule: Rule::Fixed(0.3),
            offset: 0.1,
            limit: (0.0, 0.0),
            plant: Level::Known(0.3),
            start,
            target: (0.0, 0.0),
            adaptive: false,
            mass: 1.0,
            force_max: 1.0,
            tolerance: TOLERANCE,
        }
    }

    pub fn shape(&self) -> FrictionShape {
        FrictionShape::Coulomb
    }

    pub fn a_max(&self) -> f64 {
        self.force_max / self.mass
    }

    fn density(&self) -> Density {
        let support = Support::new(self.support.0, self.support.1).expect("demo support");
        Density::new(support, DensityKind::Uniform).expect("demo density")
    }

    /// The estimate the controller will use.
    pub fn nu_hat(&self) -> f64 {
        self.rule.estimate(&self.density()).expect("demo rule")
    }

    /// The controller's law, for its curves.
    pub fn law(&self) -> Law {
        Law::new(LawParams {
            structure: self.structure,
            shape: self.shape(),
            a_max: self.a_max(),
            support: self.density().support(),
            nu_hat: self.nu_hat(),
            nu_tilde_offset: self.offset,
            velocity_limit: VelocityLimit::from_parameters(self.limit.0, self.limit.1)
                .expect("demo limit"),
        })
        .expect("demo law")
    }

    /// The same loop as FMU parameters.
    pub fn scenario(&self, name: &str) -> Scenario {
        let s = Scenario::new(name, STEP, STOP)
            .structure(self.structure)
            .actuator(self.actuator)
            .friction(FrictionShape::Coulomb)
            .controller("nu_min", self.support.0)
            .controller("nu_max", self.support.1)
            .controller("nu_tilde_offset", self.offset)
            .controller("velocity_limit", self.limit.0)
            .controller("velocity_limit_tilde", self.limit.1)
            .start(self.start.0, self.start.1)
            .target(self.target.0, self.target.1)
            .stop_after_arrival(AFTER_ARRIVAL)
            .rule(self.rule);
        let s = if self.adaptive {
            s.controller("adaptation", "posterior")
        } else {
            s
        };
        // the paper's axis and the default box are the FMUs' start values
        let s = if (self.mass, self.force_max) == (1.0, 1.0) {
            s
        } else {
            s.both("mass", self.mass).both("force_max", self.force_max)
        };
        let s = if self.tolerance == TOLERANCE {
            s
        } else {
            s.controller("position_tolerance", self.tolerance.0)
                .controller("velocity_tolerance", self.tolerance.1)
        };
        match self.plant {
            Level::Known(nu) => s.plant("nu_min", nu).plant("nu_max", nu),
            Level::Drawn { seed } => s
                .plant("nu_min", self.support.0)
                .plant("nu_max", self.support.1)
                .plant("process", "constant")
                .plant("seed", seed),
        }
    }
}
