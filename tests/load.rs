//! A load known only to a range (docs/design.md section 11) in sampled
//! closed loops with the exact plant, against the oracle of the true mass
//! and level: no mass and level of the box ends past the tolerance, the
//! switching step's fractional command identifies the pair, and a support
//! collapsed to one mass changes nothing.

use rtoc::control::controller::{Actuator, ClosedLoop, ControllerParams, Inputs, Mode};
use rtoc::control::decision::Rule;
use rtoc::control::law::{LawParams, Structure};
use rtoc::control::load::{AccelRange, MassSupport};
use rtoc::control::oracle::{Mechanics, coulomb_constant};
use rtoc::control::posterior::{AdaptationParams, Estimator, Memory};
use rtoc::density::{Density, DensityKind, Support};
use rtoc::friction::FrictionShape;
use rtoc::plant::{Plant, PlantParams};

const H: f64 = 1e-3;
const TOL: f64 = 1e-3;
/// The told mass and force (a_max 1 m/s²), the support ±10 %.
const TOLD: MassSupport = MassSupport {
    mass: 1.0,
    min: 0.9,
    max: 1.1,
};

/// What the controller is told of the mass.
#[derive(Clone, Copy)]
enum Told {
    /// The support.
    Range,
    /// The told mass only, as if it were known.
    Mass,
}

fn controller(structure: Structure, adaptive: bool, told: Told, noise: f64) -> ClosedLoop {
    let support = Support::new(0.2, 0.4).unwrap();
    let mass = match told {
        Told::Range => TOLD,
        Told::Mass => MassSupport::known(TOLD.mass),
    };
    let (a, range) = mass.accel(1.0).unwrap();
    let rule = Rule::MinimaxNoOvershoot;
    let c = ClosedLoop::new(ControllerParams {
        law: LawParams {
            structure,
            shape: FrictionShape::Coulomb,
            a_max: rule.acceleration(a, range),
            support,
            nu_hat: 0.2,
            nu_tilde_offset: 0.1,
            velocity_limit: None,
        },
        actuator: Actuator::Proportional,
        position_tolerance: TOL,
        velocity_tolerance: TOL,
    })
    .unwrap()
    .with_mass_range(range)
    .unwrap();
    if !adaptive {
        return c;
    }
    let estimator = Estimator::new(AdaptationParams {
        prior: Density::new(support, DensityKind::Uniform).unwrap(),
        rule,
        credibility: 0.999,
        noise,
        memory: Memory::Constant,
        a_max: a,
        shape: FrictionShape::Coulomb,
    })
    .unwrap()
    .with_mass_range(range)
    .unwrap();
    c.with_adaptation(estimator).unwrap()
}

fn plant(mass: f64, nu: f64) -> Plant {
    let mut p = PlantParams::new(
        Density::new(Support::new(nu, nu).unwrap(), DensityKind::Uniform).unwrap(),
    );
    p.mass = mass;
    Plant::new(&p).unwrap()
}

/// `T*` of the true mass and level, rest to rest over `d`.
fn t_star(mass: f64, nu: f64, d: f64) -> f64 {
    let mech = Mechanics {
        a_max: 1.0 / mass,
        shape: FrictionShape::Coulomb,
        stiction: 1.0,
    };
    coulomb_constant(&mech, nu, (0.0, 0.0), (d, 0.0))
        .unwrap()
        .t_arrival
}

struct Run {
    /// The time from which the state stays inside the tolerances.
    settle: Option<f64>,
    /// The largest excursion past the target (m).
    overshoot: f64,
    sign_changes: u32,
}

fn run(mut c: ClosedLoop, mass: f64, nu: f64, d: f64) -> Run {
    let mut plant = plant(mass, nu);
    let t_max = 4.0 * t_star(mass, nu, d) + 1.0;
    let (mut overshoot, mut settle, mut sign, mut changes) = (0.0f64, None, 0.0, 0);
    let mut k = 0;
    loop {
        let t = k as f64 * H;
        let inputs = Inputs {
            position: plant.position(),
            velocity: plant.velocity(),
            target_position: d,
            target_velocity: 0.0,
        };
        overshoot = overshoot.max(d.signum() * (inputs.position - d));
        let inside = (inputs.position - d).abs() <= TOL && inputs.velocity.abs() <= TOL;
        match (inside, settle) {
            (true, None) => settle = Some(t),
            (false, Some(_)) => settle = None,
            _ => {}
        }
        if t > t_max {
            break;
        }
        let dec = c.evaluate(t, &inputs, Some(H)).unwrap();
        c.commit(t, &inputs, &dec);
        if dec.u.abs() > 1e-12 && settle.is_none() {
            if sign != 0.0 && dec.u.signum() != sign {
                changes += 1;
            }
            sign = dec.u.signum();
        }
        plant.step_to(dec.u, (k + 1) as f64 * H).unwrap();
        k += 1;
    }
    Run {
        settle,
        overshoot: (overshoot - TOL).max(0.0),
        sign_changes: changes,
    }
}

/// The corners, the edges' middles and the centre of the box, and two
/// points inside.
fn the_box() -> Vec<(f64, f64)> {
    let mut v = Vec::new();
    for m in [0.9, 1.0, 1.1] {
        for nu in [0.2, 0.3, 0.4] {
            v.push((m, nu));
        }
    }
    v.extend([(0.93, 0.37), (1.07, 0.23)]);
    v
}

#[test]
fn no_mass_and_level_in_the_box_ends_past_the_tolerance() {
    for (mass, nu) in the_box() {
        for d in [1.0, -0.2] {
            let best = t_star(mass, nu, d);
            for (label, c, worst) in [
                (
                    "minimax, bang-bang",
                    controller(Structure::BangBang, false, Told::Range, 1e-4),
                    1.08,
                ),
                (
                    "minimax, boundary layer",
                    controller(Structure::BoundaryLayer, false, Told::Range, 1e-4),
                    1.08,
                ),
                (
                    "adaptive, bang-bang",
                    controller(Structure::BangBang, true, Told::Range, 1e-4),
                    1.01,
                ),
            ] {
                let r = run(c, mass, nu, d);
                let what = format!("{label}, mass {mass}, level {nu}, move {d}");
                assert_eq!(r.overshoot, 0.0, "{what}: past the target");
                let t = r.settle.unwrap_or_else(|| panic!("{what}: not settled"));
                // the box is entered up to a step before the exact arrival
                assert!(t >= best - H, "{what}: {t} beats the oracle's {best}");
                assert!(t <= worst * best, "{what}: {t} against {best}");
                assert!(
                    r.sign_changes <= 3,
                    "{what}: {} sign changes",
                    r.sign_changes
                );
            }
        }
    }
}

#[test]
fn told_the_mass_only_a_heavier_load_overshoots() {
    // the reference of the test above can fail: the same loops told only
    // the mass end past the target with a load 10 % heavier
    for adaptive in [false, true] {
        let c = controller(Structure::BangBang, adaptive, Told::Mass, 1e-4);
        let r = run(c, 1.1, 0.2, 1.0);
        assert!(r.overshoot > 0.01, "adaptive {adaptive}: {} m", r.overshoot);
    }
}

#[test]
fn the_switching_step_identifies_the_pair() {
    // exact readings, told so (a small reading noise): while only u = +1
    // has been seen the law runs at the heaviest end of the ridge
    // a·(1 − ν) = const inside the box; the fractional command of the
    // switching step gives the pair
    for (mass, nu) in [(1.08, 0.26), (0.92, 0.35), (1.0, 0.3), (1.1, 0.2)] {
        let mut c = controller(Structure::BangBang, true, Told::Range, 1e-8);
        let mut plant = plant(mass, nu);
        let (a, d) = (1.0 / mass, 1.0);
        let mut switched = None;
        for k in 0..5_000 {
            let t = k as f64 * H;
            let inputs = Inputs {
                position: plant.position(),
                velocity: plant.velocity(),
                target_position: d,
                target_velocity: 0.0,
            };
            let dec = c.evaluate(t, &inputs, Some(H)).unwrap();
            c.commit(t, &inputs, &dec);
            let s = *c.posterior().unwrap();
            let l = *c.load().unwrap();
            if switched.is_none() && k > 10 {
                // the ridge's heaviest end: ρ(1 − ν) = a(1 − ν_true)
                let drive = a * (1.0 - nu);
                let heaviest = (1.0f64 / 1.1).max(drive / (1.0 - 0.2));
                assert!(
                    (l.a_hat - heaviest).abs() <= 1e-3 * heaviest,
                    "mass {mass}: a_hat {} before the switch, the ridge's end {heaviest}",
                    l.a_hat
                );
            }
            if let Some(at) = switched
                && k == at + 1
            {
                // the switching step's reading is in: the pair
                assert!(
                    (l.a_hat - a).abs() <= 1e-3 * a && (s.nu_hat - nu).abs() <= 1e-3,
                    "mass {mass}, level {nu}: ({}, {})",
                    l.a_hat,
                    s.nu_hat
                );
                assert!(
                    (l.mass.0 - mass).abs() <= 1e-3 * mass,
                    "mass {mass}: {:?}",
                    l.mass
                );
                assert!((s.mean - nu).abs() <= 1e-3, "level {nu}: {}", s.mean);
                break;
            }
            if switched.is_none() && dec.mode == Mode::Switch {
                assert!(dec.u.abs() < 1.0, "a fractional command: {}", dec.u);
                switched = Some(k);
            }
            plant.step_to(dec.u, (k + 1) as f64 * H).unwrap();
        }
        assert!(switched.is_some(), "mass {mass}: no switching step");
    }
}

#[test]
fn a_support_of_one_mass_changes_nothing() {
    let known = AccelRange::known(1.0);
    let plain = |adaptive: bool| {
        let support = Support::new(0.2, 0.4).unwrap();
        let c = ClosedLoop::new(ControllerParams {
            law: LawParams {
                structure: Structure::BangBang,
                shape: FrictionShape::Coulomb,
                a_max: 1.0,
                support,
                nu_hat: 0.2,
                nu_tilde_offset: 0.1,
                velocity_limit: None,
            },
            actuator: Actuator::Proportional,
            position_tolerance: TOL,
            velocity_tolerance: TOL,
        })
        .unwrap();
        let e = Estimator::new(AdaptationParams {
            prior: Density::new(support, DensityKind::Uniform).unwrap(),
            rule: Rule::MinimaxNoOvershoot,
            credibility: 0.999,
            noise: 1e-4,
            memory: Memory::Constant,
            a_max: 1.0,
            shape: FrictionShape::Coulomb,
        })
        .unwrap();
        (c, e, adaptive)
    };
    for adaptive in [false, true] {
        let (c, e, _) = plain(adaptive);
        let (c1, e1) = (
            c.clone().with_mass_range(known).unwrap(),
            e.clone().with_mass_range(known).unwrap(),
        );
        assert_eq!(c1, c);
        assert_eq!(e1, e);
    }
    // a range that does not hold the law's a_max is refused
    let (c, e, _) = plain(true);
    let off = AccelRange { lo: 1.1, hi: 1.2 };
    assert_eq!(c.with_mass_range(off).unwrap_err().name, "a_max");
    assert_eq!(e.with_mass_range(off).unwrap_err().name, "a_max");
}
