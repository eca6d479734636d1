//! The standard scenario set (documented in `docs/benchmarks.md`).
//!
//! One plant throughout: `mass` 1 kg, `force_max` 1 N (`a_max` = 1 m/s²),
//! Coulomb friction, `stiction` 1, a friction level in the support
//! `[0.2, 0.4]` with a uniform density that the controllers know, but not the
//! level itself: constant levels spread over the support, and the `ou`
//! (`tau` = 0.5 s) and `position` (`ell` = 0.3 m) processes with three seeds
//! each. Starts at rest over 0.2, 1 and 3 m, moving towards and away from the
//! target, both directions; rest and moving targets; sampled at 1 ms and 10
//! ms; first-order actuator lags of 5, 20 and 50 ms. The plant's drive
//! chain (dead time, encoder, sensor noise) is off in every scenario here:
//! the controllers read the true state.

use rtoc::control::chain::ChainParams;
use rtoc::control::load::{AccelRange, MassSupport};
use rtoc::density::{Density, DensityKind, Support};
use rtoc::error::ParamResult;
use rtoc::friction::FrictionShape;
use rtoc::plant::process::ProcessKind;
use rtoc::plant::{Plant, PlantParams};
use serde::Serialize;

/// Position and velocity tolerances of the standard scenarios (m, m/s).
pub const TOLERANCE: (f64, f64) = (1e-3, 1e-3);
/// The support every controller is told.
pub const SUPPORT: (f64, f64) = (0.2, 0.4);
/// Constant levels spread across the support.
pub const LEVELS: [f64; 5] = [0.2, 0.25, 0.3, 0.35, 0.4];

/// The friction level of a scenario.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum LevelSpec {
    /// A constant level.
    Constant(f64),
    /// The `ou` process with a seed.
    Ou {
        /// Correlation time (s).
        tau: f64,
        /// Seed.
        seed: u64,
    },
    /// The `position` process with a seed.
    Position {
        /// Correlation length (m).
        ell: f64,
        /// Seed.
        seed: u64,
    },
}

/// One manoeuvre.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scenario {
    /// The group it is reported in.
    pub group: &'static str,
    /// `(position, velocity)` at the start.
    pub start: (f64, f64),
    /// `(target_position, target_velocity)`.
    pub target: (f64, f64),
    /// Communication step (s).
    pub h: f64,
    /// The plant's friction level.
    pub level: LevelSpec,
    /// Actuator lag of the plant (s), 0 = none.
    pub lag: f64,
    /// The plant's friction shape.
    pub shape: FrictionShape,
    /// The plant's `dead_time` (s), 0 = none.
    pub dead_time: f64,
    /// The plant's `encoder_resolution` (m), 0 = none.
    pub encoder_resolution: f64,
    /// The plant's `position_noise` (m, standard deviation), 0 = none.
    pub position_noise: f64,
    /// The plant's `velocity_noise` (m/s, standard deviation), 0 = none.
    pub velocity_noise: f64,
    /// What the controller is told about the chain (dead time, lag,
    /// readings): the ideal chain everywhere but in the drive-loop groups.
    pub told: ChainParams,
    /// `mass` (kg; the rotary servo axis: its inertia, kg·m²): the plant's.
    pub mass: f64,
    /// What the controller is told of the mass: `mass`, and the support
    /// `mass_min`, `mass_max` (the plant's mass, known, everywhere but in
    /// the groups of a load known to a range).
    pub told_mass: MassSupport,
    /// `force_max` (N; the rotary servo axis: its torque, N·m).
    pub force_max: f64,
    /// Position and velocity tolerances (m, m/s).
    pub tolerance: (f64, f64),
    /// The unit of length in the report (`m`, or `rad`: the rotary servo
    /// axis, whose quantities map one to one onto the translational ones).
    pub unit: &'static str,
}

impl Scenario {
    /// `a_max = force_max / mass` (m/s²) of the plant.
    pub fn a_max(&self) -> f64 {
        self.force_max / self.mass
    }

    /// The `a_max` of the mass the controller is told, and its range over
    /// the support it is told.
    pub fn told_a_max(&self) -> (f64, AccelRange) {
        self.told_mass
            .accel(self.force_max)
            .expect("a valid mass support")
    }

    /// The plant of this scenario.
    pub fn plant(&self) -> ParamResult<Plant> {
        let (lo, hi) = SUPPORT;
        let (support, process, seed) = match self.level {
            LevelSpec::Constant(nu) => (Support::new(nu, nu)?, ProcessKind::Constant, 1),
            LevelSpec::Ou { tau, seed } => (Support::new(lo, hi)?, ProcessKind::Ou { tau }, seed),
            LevelSpec::Position { ell, seed } => {
                (Support::new(lo, hi)?, ProcessKind::Position { ell }, seed)
            }
        };
        let mut p = PlantParams::new(Density::new(support, DensityKind::Uniform)?);
        p.mass = self.mass;
        p.force_max = self.force_max;
        p.friction = self.shape;
        p.position_start = self.start.0;
        p.velocity_start = self.start.1;
        p.process = process;
        p.seed = seed;
        p.actuator_time_constant = self.lag;
        p.dead_time = self.dead_time;
        p.encoder_resolution = self.encoder_resolution;
        p.position_noise = self.position_noise;
        p.velocity_noise = self.velocity_noise;
        Plant::new(&p)
    }

    /// A short label (the drive chain's settings only where they are on).
    pub fn label(&self) -> String {
        let mut label = format!(
            "{} x0=({:+},{:+}) xf=({:+},{:+}) h={}ms lag={}ms {:?}",
            self.group,
            self.start.0,
            self.start.1,
            self.target.0,
            self.target.1,
            self.h * 1e3,
            self.lag * 1e3,
            self.level
        );
        for (name, value, scale, unit) in [
            ("dead", self.dead_time, 1e3, "ms"),
            ("encoder", self.encoder_resolution, 1e6, "um"),
            ("noise_x", self.position_noise, 1e6, "um"),
            ("noise_v", self.velocity_noise, 1e3, "mm/s"),
        ] {
            if value != 0.0 {
                label.push_str(&format!(" {name}={}{unit}", value * scale));
            }
        }
        label
    }
}

/// A move: `(start, target)`, each `(position, velocity)`.
type Move = ((f64, f64), (f64, f64));

fn levels() -> Vec<LevelSpec> {
    LEVELS.iter().map(|&nu| LevelSpec::Constant(nu)).collect()
}

fn processes() -> Vec<LevelSpec> {
    let mut v = Vec::new();
    for seed in 1..=3 {
        v.push(LevelSpec::Ou { tau: 0.5, seed });
        v.push(LevelSpec::Position { ell: 0.3, seed });
    }
    v
}

/// Rest-to-rest moves: 0.2, 1 and 3 m, both directions.
fn rest_to_rest() -> Vec<Move> {
    let mut v = Vec::new();
    for d in [0.2, 1.0, 3.0] {
        v.push(((0.0, 0.0), (d, 0.0)));
        v.push(((0.0, 0.0), (-d, 0.0)));
    }
    v
}

/// Moving starts: towards and away from the target, both directions.
fn moving_starts() -> Vec<Move> {
    vec![
        ((0.0, 0.5), (1.0, 0.0)),
        ((0.0, -0.5), (-1.0, 0.0)),
        ((0.0, -0.5), (1.0, 0.0)),
        ((0.0, 0.5), (-1.0, 0.0)),
    ]
}

/// Moving targets: pass 1 m at ±0.3 m/s, from rest.
fn moving_targets() -> Vec<Move> {
    vec![((0.0, 0.0), (1.0, 0.3)), ((0.0, 0.0), (-1.0, -0.3))]
}

fn product(
    group: &'static str,
    moves: &[Move],
    levels: &[LevelSpec],
    h: f64,
    lag: f64,
) -> Vec<Scenario> {
    let mut v = Vec::new();
    for &(start, target) in moves {
        for &level in levels {
            v.push(Scenario {
                group,
                start,
                target,
                h,
                level,
                lag,
                shape: FrictionShape::Coulomb,
                dead_time: 0.0,
                encoder_resolution: 0.0,
                position_noise: 0.0,
                velocity_noise: 0.0,
                told: ChainParams::IDEAL,
                mass: 1.0,
                told_mass: MassSupport::known(1.0),
                force_max: 1.0,
                tolerance: TOLERANCE,
                unit: "m",
            });
        }
    }
    v
}

/// The main set (no actuator lag).
pub fn standard() -> Vec<Scenario> {
    let mut v = Vec::new();
    v.extend(product(
        "rest-to-rest, 1 ms",
        &rest_to_rest(),
        &levels(),
        1e-3,
        0.0,
    ));
    v.extend(product(
        "moving start, 1 ms",
        &moving_starts(),
        &levels(),
        1e-3,
        0.0,
    ));
    v.extend(product(
        "rest-to-rest, 10 ms",
        &rest_to_rest(),
        &levels(),
        1e-2,
        0.0,
    ));
    v.extend(product(
        "moving start, 10 ms",
        &moving_starts(),
        &levels(),
        1e-2,
        0.0,
    ));
    v.extend(product(
        "moving target, 1 ms",
        &moving_targets(),
        &levels(),
        1e-3,
        0.0,
    ));
    v.extend(product(
        "ou and position processes, 1 ms",
        &[((0.0, 0.0), (1.0, 0.0)), ((0.0, 0.0), (-1.0, 0.0))],
        &processes(),
        1e-3,
        0.0,
    ));
    let stribeck = FrictionShape::stribeck(0.5, 0.1, 2.0).expect("valid shape");
    let mut s = product(
        "Stribeck, rest-to-rest, 1 ms",
        &rest_to_rest()[..4],
        &levels(),
        1e-3,
        0.0,
    );
    for sc in &mut s {
        sc.shape = stribeck;
    }
    v.extend(s);
    v
}

/// The actuator-lag set: rest-to-rest over 1 m, both directions, three
/// levels, lags of 5, 20 and 50 ms at h = 1 ms.
pub fn lagged() -> Vec<Scenario> {
    let mut v = Vec::new();
    for (lag, group) in [
        (5e-3, "lag 5 ms"),
        (20e-3, "lag 20 ms"),
        (50e-3, "lag 50 ms"),
    ] {
        v.extend(product(
            group,
            &[((0.0, 0.0), (1.0, 0.0)), ((0.0, 0.0), (-1.0, 0.0))],
            &[
                LevelSpec::Constant(0.2),
                LevelSpec::Constant(0.3),
                LevelSpec::Constant(0.4),
            ],
            1e-3,
            lag,
        ));
    }
    v
}

/// One condition of the drive loop: the plant's chain and what the
/// controller is told (docs/benchmarks.md, "The drive loop").
#[derive(Debug, Clone, Copy)]
struct DriveCondition {
    group: &'static str,
    dead_time: f64,
    lag: f64,
    encoder: f64,
    position_noise: f64,
    velocity_noise: f64,
    /// The lag the controller is told, if not the plant's.
    told_lag: Option<f64>,
    /// `false`: an encoder-only axis (no velocity reading).
    velocity_input: bool,
}

const DRIVE: DriveCondition = DriveCondition {
    group: "",
    dead_time: 0.0,
    lag: 0.0,
    encoder: 0.0,
    position_noise: 0.0,
    velocity_noise: 0.0,
    told_lag: None,
    velocity_input: true,
};

/// The drive loop: rest-to-rest moves of 0.2, 1 and 3 m both ways at five
/// levels across the support, 1 ms, through the plant's dead time, lag and
/// sensors, the controller told the chain.
pub fn drive_loop() -> Vec<Scenario> {
    let conditions = [
        DriveCondition {
            group: "drive: velocity noise 1 mm/s, position noise 1 um",
            velocity_noise: 1e-3,
            position_noise: 1e-6,
            ..DRIVE
        },
        DriveCondition {
            group: "drive: encoder 10 um, no velocity sensor",
            encoder: 1e-5,
            velocity_input: false,
            ..DRIVE
        },
        DriveCondition {
            group: "drive: dead time 5 ms",
            dead_time: 5e-3,
            ..DRIVE
        },
        DriveCondition {
            group: "drive: dead time 10 ms",
            dead_time: 10e-3,
            ..DRIVE
        },
        DriveCondition {
            group: "drive: lag 20 ms",
            lag: 20e-3,
            ..DRIVE
        },
        DriveCondition {
            group: "drive: lag 50 ms",
            lag: 50e-3,
            ..DRIVE
        },
        DriveCondition {
            group: "drive: lag 50 ms, told 35 ms",
            lag: 50e-3,
            told_lag: Some(35e-3),
            ..DRIVE
        },
        DriveCondition {
            group: "drive: dead time 10 ms + lag 20 ms + noise + encoder 1 um",
            dead_time: 10e-3,
            lag: 20e-3,
            encoder: 1e-6,
            position_noise: 1e-6,
            velocity_noise: 1e-3,
            ..DRIVE
        },
    ];
    let mut v = Vec::new();
    for c in conditions {
        let told = ChainParams {
            dead_time: c.dead_time,
            actuator_time_constant: c.told_lag.unwrap_or(c.lag),
            // an encoder's rounding is a uniform error of variance r²/12
            position_noise: (c.position_noise.powi(2) + c.encoder.powi(2) / 12.0).sqrt(),
            velocity_noise: if c.velocity_input {
                c.velocity_noise
            } else {
                0.0
            },
            velocity_input: c.velocity_input,
        };
        for sc in product(c.group, &rest_to_rest(), &levels(), 1e-3, c.lag) {
            v.push(Scenario {
                dead_time: c.dead_time,
                encoder_resolution: c.encoder,
                position_noise: c.position_noise,
                velocity_noise: c.velocity_noise,
                told,
                ..sc
            });
        }
    }
    v
}

/// One condition of the servo axis: the chain and the readings.
#[derive(Debug, Clone, Copy)]
struct ServoCondition {
    group: &'static str,
    lag: f64,
    dead_time: f64,
    /// The lag the controller is told, if not the plant's.
    told_lag: Option<f64>,
    /// `true`: an encoder (2π/2^17 rad).
    encoder: bool,
    /// `false`: no velocity sensor.
    velocity_input: bool,
    /// The speed sensor's noise (rad/s), 0 = exact.
    velocity_noise: f64,
}

/// The servo axis' encoder: 17 bits a turn (rad).
pub const SERVO_ENCODER: f64 = 2.0 * std::f64::consts::PI / 131_072.0;
/// The servo axis' inertia (kg·m²) and torque (N·m).
pub const SERVO_MECHANICS: (f64, f64) = (3.8e-4, 1.2);
/// The servo axis' tolerances (rad, rad/s).
pub const SERVO_TOLERANCE: (f64, f64) = (1e-3, 1e-2);

/// The conditions of a servo grid: for each chain `(lag, dead time,
/// groups)` exact readings, an encoder alone, and an encoder with a speed
/// sensor (0.01 rad/s).
fn servo_conditions(chains: &[(f64, f64, [&'static str; 3])]) -> Vec<ServoCondition> {
    let exact = ServoCondition {
        group: "",
        lag: 0.0,
        dead_time: 0.0,
        told_lag: None,
        encoder: false,
        velocity_input: true,
        velocity_noise: 0.0,
    };
    let mut conditions = Vec::new();
    for &(lag, dead_time, names) in chains {
        let chain = ServoCondition {
            lag,
            dead_time,
            ..exact
        };
        conditions.push(ServoCondition {
            group: names[0],
            ..chain
        });
        conditions.push(ServoCondition {
            group: names[1],
            encoder: true,
            velocity_input: false,
            ..chain
        });
        conditions.push(ServoCondition {
            group: names[2],
            encoder: true,
            velocity_noise: 0.01,
            ..chain
        });
    }
    conditions
}

/// The scenarios of a servo grid: every condition on every axis
/// `(inertia, torque)`, moves of `distances` both ways from rest at the
/// constant `levels`, 1 ms, the encoder of resolution `encoder` (rad)
/// where a condition has one; the controller told the axis' inertia.
fn servo_scenarios(
    conditions: &[ServoCondition],
    axes: &[(f64, f64)],
    distances: &[f64],
    levels: &[f64],
    encoder: f64,
) -> Vec<Scenario> {
    let moves: Vec<Move> = distances
        .iter()
        .flat_map(|&d| [((0.0, 0.0), (d, 0.0)), ((0.0, 0.0), (-d, 0.0))])
        .collect();
    let levels: Vec<LevelSpec> = levels.iter().map(|&nu| LevelSpec::Constant(nu)).collect();
    let mut v = Vec::new();
    for &(mass, force_max) in axes {
        for c in conditions {
            let encoder = if c.encoder { encoder } else { 0.0 };
            let told = ChainParams {
                dead_time: c.dead_time,
                actuator_time_constant: c.told_lag.unwrap_or(c.lag),
                position_noise: encoder / 12f64.sqrt(),
                velocity_noise: if c.velocity_input {
                    c.velocity_noise
                } else {
                    0.0
                },
                velocity_input: c.velocity_input,
            };
            for sc in product(c.group, &moves, &levels, 1e-3, c.lag) {
                v.push(Scenario {
                    dead_time: c.dead_time,
                    encoder_resolution: encoder,
                    velocity_noise: c.velocity_noise,
                    told,
                    mass,
                    told_mass: MassSupport::known(mass),
                    force_max,
                    tolerance: SERVO_TOLERANCE,
                    unit: "rad",
                    ..sc
                });
            }
        }
    }
    v
}

/// The servo axis (docs/benchmarks.md, "The servo axis"): a rotary axis
/// of inertia 3.8e-4 kg·m² and torque 1.2 N·m (`a_max` 3158 rad/s²),
/// moves of 3.9, 15.7 and 62.8 rad both ways at the levels 0.2, 0.3 and
/// 0.4, 1 ms, behind chains of (lag, dead time) (2, 2), (5, 4), (20, 10)
/// and (50, 10) ms, with exact readings, an encoder alone, or an encoder
/// and a speed sensor; and the (50, 10) chain told a lag of 35 ms.
pub fn servo_axis() -> Vec<Scenario> {
    let mut conditions = servo_conditions(&[
        (2e-3, 2e-3, SERVO_GROUPS[0]),
        (5e-3, 4e-3, SERVO_GROUPS[1]),
        (20e-3, 10e-3, SERVO_GROUPS[2]),
        (50e-3, 10e-3, SERVO_GROUPS[3]),
    ]);
    conditions.push(ServoCondition {
        group: SERVO_MISTOLD,
        lag: 50e-3,
        dead_time: 10e-3,
        told_lag: Some(35e-3),
        encoder: false,
        velocity_input: true,
        velocity_noise: 0.0,
    });
    servo_scenarios(
        &conditions,
        &[SERVO_MECHANICS],
        &[3.9, 15.7, 62.8],
        &[0.2, 0.3, 0.4],
        SERVO_ENCODER,
    )
}

/// Servo axes off the benchmark's grid, to check that the servo axis'
/// results are physics, not tuning: two other axes (inertia 1e-3 kg·m²
/// with 0.5 N·m, `a_max` 500 rad/s²; 5e-5 kg·m² with 1.6 N·m, 32000
/// rad/s²), moves of 1.3, 7.1 and 40 rad both ways at the levels 0.22,
/// 0.31 and 0.38, behind chains of (10, 3) and (35, 6) ms, with exact
/// readings, a coarser encoder (2^15 counts a turn) alone, or that
/// encoder and a speed sensor.
pub fn servo_other_grid() -> Vec<Scenario> {
    let conditions = servo_conditions(&[
        (10e-3, 3e-3, SERVO_OTHER_GROUPS[0]),
        (35e-3, 6e-3, SERVO_OTHER_GROUPS[1]),
    ]);
    servo_scenarios(
        &conditions,
        &[(1e-3, 0.5), (5e-5, 1.6)],
        &[1.3, 7.1, 40.0],
        &[0.22, 0.31, 0.38],
        2.0 * std::f64::consts::PI / 32_768.0,
    )
}

/// The groups of [`servo_other_grid`].
pub const SERVO_OTHER_GROUPS: [[&str; 3]; 2] = [
    [
        "servo, other axes: lag 10 ms + dead time 3 ms, exact readings",
        "servo, other axes: lag 10 ms + dead time 3 ms, encoder only",
        "servo, other axes: lag 10 ms + dead time 3 ms, encoder + speed sensor",
    ],
    [
        "servo, other axes: lag 35 ms + dead time 6 ms, exact readings",
        "servo, other axes: lag 35 ms + dead time 6 ms, encoder only",
        "servo, other axes: lag 35 ms + dead time 6 ms, encoder + speed sensor",
    ],
];

/// The servo axis' groups per chain: exact readings, an encoder alone, an
/// encoder and a speed sensor.
pub const SERVO_GROUPS: [[&str; 3]; 4] = [
    [
        "servo: lag 2 ms + dead time 2 ms, exact readings",
        "servo: lag 2 ms + dead time 2 ms, encoder only",
        "servo: lag 2 ms + dead time 2 ms, encoder + speed sensor",
    ],
    [
        "servo: lag 5 ms + dead time 4 ms, exact readings",
        "servo: lag 5 ms + dead time 4 ms, encoder only",
        "servo: lag 5 ms + dead time 4 ms, encoder + speed sensor",
    ],
    [
        "servo: lag 20 ms + dead time 10 ms, exact readings",
        "servo: lag 20 ms + dead time 10 ms, encoder only",
        "servo: lag 20 ms + dead time 10 ms, encoder + speed sensor",
    ],
    [
        "servo: lag 50 ms + dead time 10 ms, exact readings",
        "servo: lag 50 ms + dead time 10 ms, encoder only",
        "servo: lag 50 ms + dead time 10 ms, encoder + speed sensor",
    ],
];
/// The servo axis' group with a mis-told lag.
pub const SERVO_MISTOLD: &str = "servo: lag 50 ms told 35 ms + dead time 10 ms, exact readings";

/// The plant's mass against the told one in the groups of a load known to
/// a range.
pub const MASS_FACTORS: [f64; 3] = [0.9, 1.0, 1.1];
/// The support the controller is told there, relative to the told mass.
pub const MASS_SUPPORT: (f64, f64) = (0.9, 1.1);

/// A load known to a range (docs/benchmarks.md, "A load known to a
/// range"): the rest-to-rest moves of 0.2, 1 and 3 m both ways at the
/// levels 0.2, 0.3 and 0.4, 1 ms, the plant's mass 0.9, 1 and 1.1 of the
/// told 1 kg, the controller told the support `mass ± 10 %`; `T*` is the
/// true mass's and level's.
pub fn load_range() -> Vec<Scenario> {
    let levels: Vec<LevelSpec> = [0.2, 0.3, 0.4].map(LevelSpec::Constant).to_vec();
    let mut v = Vec::new();
    for factor in MASS_FACTORS {
        for sc in product(LOAD_GROUP, &rest_to_rest(), &levels, 1e-3, 0.0) {
            v.push(with_load(sc, factor));
        }
    }
    v
}

/// The group of [`load_range`].
pub const LOAD_GROUP: &str = "load known to +-10 %: rest-to-rest, 1 ms";

/// `sc` with the plant's mass `factor` times the told one, the support
/// [`MASS_SUPPORT`] told.
fn with_load(sc: Scenario, factor: f64) -> Scenario {
    let told = sc.mass;
    Scenario {
        mass: told * factor,
        told_mass: MassSupport {
            mass: told,
            min: told * MASS_SUPPORT.0,
            max: told * MASS_SUPPORT.1,
        },
        ..sc
    }
}

/// The servo axis with a load known to a range: the exact-readings
/// groups of [`servo_axis`] (every chain, and the lag told wrong), the
/// plant's inertia 0.9, 1 and 1.1 of the told one, the support
/// `inertia ± 10 %` told.
pub fn servo_load_range() -> Vec<Scenario> {
    let exact: Vec<&str> = SERVO_GROUPS
        .iter()
        .map(|g| g[0])
        .chain([SERVO_MISTOLD])
        .collect();
    let mut v = Vec::new();
    for sc in servo_axis() {
        if let Some(i) = exact.iter().position(|g| *g == sc.group) {
            for factor in MASS_FACTORS {
                v.push(Scenario {
                    group: SERVO_LOAD_GROUPS[i],
                    ..with_load(sc.clone(), factor)
                });
            }
        }
    }
    v
}

/// The groups of [`servo_load_range`], one per chain.
pub const SERVO_LOAD_GROUPS: [&str; 5] = [
    "servo, load known to +-10 %: lag 2 ms + dead time 2 ms, exact readings",
    "servo, load known to +-10 %: lag 5 ms + dead time 4 ms, exact readings",
    "servo, load known to +-10 %: lag 20 ms + dead time 10 ms, exact readings",
    "servo, load known to +-10 %: lag 50 ms + dead time 10 ms, exact readings",
    "servo, load known to +-10 %: lag 50 ms told 35 ms + dead time 10 ms, exact readings",
];
