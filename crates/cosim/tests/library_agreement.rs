//! The closed loop through the two `.fmu` files (loaded by the `fmi` crate)
//! against the library-level simulation of the same loop: `rtoc`'s
//! `ClosedLoop` evaluated and committed at each communication point and its
//! `Plant` stepped to the next one, built from the same parameters. Every
//! recorded sample must agree to 1e-12.

mod common;

use cosim::{Sample, Scenario, Trajectory};
use rtoc::control::controller::{Actuator, ClosedLoop, ControllerParams, Inputs};
use rtoc::control::decision::Rule;
use rtoc::control::law::{LawParams, Structure, VelocityLimit};
use rtoc::density::{Density, DensityKind, Support};
use rtoc::friction::FrictionShape;
use rtoc::plant::process::ProcessKind;
use rtoc::plant::{Plant, PlantParams};

/// One case, in the library's terms; [`Case::scenario`] says the same in
/// the FMUs' variable names.
#[derive(Clone)]
struct Case {
    name: &'static str,
    structure: Structure,
    actuator: Actuator,
    friction: FrictionShape,
    mass: f64,
    force_max: f64,
    /// The controller's support (and density: uniform).
    support: (f64, f64),
    /// The plant's support and process.
    plant_support: (f64, f64),
    process: ProcessKind,
    seed: u64,
    rule: Rule,
    offset: f64,
    limit: (f64, f64),
    start: (f64, f64),
    target: (f64, f64),
    h: f64,
    sample_period: f64,
    stop: f64,
}

impl Case {
    fn new(name: &'static str) -> Self {
        Self {
            name,
            structure: Structure::BangBang,
            actuator: Actuator::Proportional,
            friction: FrictionShape::Coulomb,
            mass: 1.0,
            force_max: 1.0,
            support: (0.2, 0.4),
            plant_support: (0.3, 0.3),
            process: ProcessKind::Constant,
            seed: 1,
            rule: Rule::Fixed(0.3),
            offset: 0.1,
            limit: (0.0, 0.0),
            start: (0.0, 0.0),
            target: (1.0, 0.0),
            h: 1e-3,
            sample_period: 0.0,
            stop: 6.0,
        }
    }

    fn scenario(&self) -> Scenario {
        Scenario::new(self.name, self.h, self.stop)
            .structure(self.structure)
            .actuator(self.actuator)
            .controller("sample_period", self.sample_period)
            .both("mass", self.mass)
            .both("force_max", self.force_max)
            .controller("nu_min", self.support.0)
            .controller("nu_max", self.support.1)
            .controller("density", "uniform")
            .plant("nu_min", self.plant_support.0)
            .plant("nu_max", self.plant_support.1)
            .plant("density", "uniform")
            .plant("seed", i64::try_from(self.seed).unwrap())
            .plant("stiction", 1.0)
            .plant("tolerance", 1e-10)
            .controller("nu_tilde_offset", self.offset)
            .controller("velocity_limit", self.limit.0)
            .controller("velocity_limit_tilde", self.limit.1)
            .controller("position_tolerance", 1e-3)
            .controller("velocity_tolerance", 1e-3)
            .start(self.start.0, self.start.1)
            .target(self.target.0, self.target.1)
            .friction(self.friction)
            .process(self.process)
            .rule(self.rule)
    }

    fn density(support: (f64, f64)) -> Density {
        Density::new(
            Support::new(support.0, support.1).unwrap(),
            DensityKind::Uniform,
        )
        .unwrap()
    }

    fn controller(&self) -> ClosedLoop {
        let density = Self::density(self.support);
        ClosedLoop::new(ControllerParams {
            law: LawParams {
                structure: self.structure,
                shape: self.friction,
                a_max: self.force_max / self.mass,
                support: density.support(),
                nu_hat: self.rule.estimate(&density).unwrap(),
                nu_tilde_offset: self.offset,
                velocity_limit: VelocityLimit::from_parameters(self.limit.0, self.limit.1).unwrap(),
            },
            actuator: self.actuator,
            position_tolerance: 1e-3,
            velocity_tolerance: 1e-3,
        })
        .unwrap()
    }

    fn plant(&self) -> Plant {
        let mut p = PlantParams::new(Self::density(self.plant_support));
        p.mass = self.mass;
        p.force_max = self.force_max;
        p.position_start = self.start.0;
        p.velocity_start = self.start.1;
        p.friction = self.friction;
        p.stiction = 1.0;
        p.process = self.process;
        p.seed = self.seed;
        p.tolerance = 1e-10;
        Plant::new(&p).unwrap()
    }

    /// The library-level loop, sampled as the FMUs are: the controller
    /// predicts with `sample_period`, else with the last step (none before
    /// the first); the plant is stepped to `t + h`.
    fn library(&self) -> Vec<Sample> {
        let mut ctrl = self.controller();
        let mut plant = self.plant();
        let n = (self.stop / self.h).round() as u64;
        let mut out = Vec::new();
        for k in 0..=n {
            let t = k as f64 * self.h;
            let inputs = Inputs {
                position: plant.position(),
                velocity: plant.velocity(),
                target_position: self.target.0,
                target_velocity: self.target.1,
            };
            let h = if self.sample_period > 0.0 {
                Some(self.sample_period)
            } else {
                (k > 0).then_some(self.h)
            };
            let d = ctrl.evaluate(t, &inputs, h).unwrap();
            out.push(Sample {
                t,
                position: inputs.position,
                velocity: inputs.velocity,
                u: d.u,
                force: d.u * self.force_max,
                region: d.region.code(),
                reached: d.reached,
                nu: plant.nu(),
                switch_count: i32::try_from(d.switch_count).unwrap(),
            });
            if k == n {
                break;
            }
            ctrl.commit(t, &inputs, &d);
            plant.step_to(d.u * self.force_max, t + self.h).unwrap();
        }
        out
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12
}

fn assert_agree(name: &str, fmu: &Trajectory, lib: &[Sample]) {
    assert_eq!(fmu.samples.len(), lib.len(), "{name}: number of samples");
    for (a, b) in fmu.samples.iter().zip(lib) {
        let same = close(a.t, b.t)
            && close(a.position, b.position)
            && close(a.velocity, b.velocity)
            && close(a.u, b.u)
            && close(a.force, b.force)
            && close(a.nu, b.nu)
            && a.region == b.region
            && a.reached == b.reached
            && a.switch_count == b.switch_count;
        assert!(
            same,
            "{name}: at t = {}\n FMUs:    {a:?}\n library: {b:?}",
            b.t
        );
    }
}

/// Runs a case both ways; returns the FMU trajectory for further checks.
fn check(case: &Case) -> Trajectory {
    let fmu = cosim::simulate(common::fmus(), &case.scenario()).unwrap();
    assert_agree(case.name, &fmu, &case.library());
    fmu
}

#[test]
fn known_level_bang_bang() {
    let run = check(&Case::new("known level"));
    // not a trivial run: it arrives, with one switch
    assert!(run.arrival().is_some_and(|t| t > 1.5 && t < 2.5));
    assert_eq!(run.sign_changes(), 1);
}

#[test]
fn known_level_with_a_sample_period_and_other_units() {
    let mut c = Case::new("sample period, 2.5 kg, 10 N");
    c.mass = 2.5;
    c.force_max = 10.0;
    c.sample_period = 2e-3;
    c.h = 2e-3;
    c.start = (0.3, -0.5);
    c.target = (-0.4, 0.0);
    assert!(check(&c).arrival().is_some());
}

#[test]
fn on_off_estimate_too_high_and_too_low() {
    for (name, nu_hat, nu) in [("too high", 0.4, 0.2), ("too low", 0.2, 0.4)] {
        let mut c = Case::new(name);
        c.actuator = Actuator::OnOff;
        c.rule = Rule::Fixed(nu_hat);
        c.plant_support = (nu, nu);
        c.stop = 8.0;
        let run = check(&c);
        assert!(run.sign_changes() >= 2, "{name}: {}", run.sign_changes());
    }
}

#[test]
fn banded_structures_with_bayes_and_minimax() {
    for (structure, rule) in [
        (Structure::Continuous, Rule::Bayes { p: 1.0, q: 3.0 }),
        (Structure::BoundaryLayer, Rule::MinimaxNoOvershoot),
        (Structure::BoundaryLayer, Rule::Minimax { p: 2.0, q: 1.0 }),
    ] {
        let mut c = Case::new("banded");
        c.structure = structure;
        c.rule = rule;
        c.plant_support = (0.35, 0.35);
        assert!(check(&c).arrival().is_some(), "{structure:?} {rule:?}");
    }
}

#[test]
fn velocity_limits() {
    for (structure, limit) in [
        (Structure::BangBang, (0.5, 0.0)),
        (Structure::BoundaryLayer, (0.5, 0.4)),
    ] {
        let mut c = Case::new("velocity limit");
        c.structure = structure;
        c.limit = limit;
        c.target = (2.0, 0.0);
        c.stop = 8.0;
        let run = check(&c);
        assert!(
            run.max_speed() <= 0.5 + 2e-3,
            "{structure:?}: {}",
            run.max_speed()
        );
    }
}

#[test]
fn moving_target() {
    let mut c = Case::new("moving target");
    c.support = (0.3, 0.3);
    c.target = (1.0, 0.3);
    c.stop = 4.0;
    assert!(check(&c).arrival().is_some());
}

#[test]
fn stribeck_friction_and_random_processes() {
    let mut c = Case::new("stribeck, ou");
    c.friction = FrictionShape::stribeck(0.5, 0.1, 2.0).unwrap();
    c.plant_support = (0.2, 0.4);
    c.process = ProcessKind::Ou { tau: 0.5 };
    c.seed = 7;
    c.rule = Rule::MinimaxNoOvershoot;
    c.structure = Structure::BoundaryLayer;
    check(&c);
    let mut c = Case::new("viscous, position");
    c.friction = FrictionShape::coulomb_viscous(0.5, 2.0).unwrap();
    c.plant_support = (0.2, 0.4);
    c.process = ProcessKind::Position { ell: 0.3 };
    c.seed = 3;
    check(&c);
}
