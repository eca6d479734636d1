//! The drive chain's compensation against the exact plant (docs/design.md
//! section 10): a dead time (a delay line of whole communication steps,
//! exact), the plant's own first-order lag, noisy and quantised readings.
//! Each compensated case is checked against the oracle's `T*` of the true
//! level, and the same case uncompensated must fail, so that the tests can
//! tell the difference.

use std::collections::VecDeque;

use rand_core::{Rng, SeedableRng};
use rtoc::control::chain::axis::{Axis, AxisState};
use rtoc::control::chain::{Chain, ChainParams};
use rtoc::control::controller::{Actuator, ClosedLoop, ControllerParams, Inputs};
use rtoc::control::decision::Rule;
use rtoc::control::law::{LawParams, Structure, VelocityLimit};
use rtoc::control::oracle::{Mechanics, ShootingOptions, chain_bound, coulomb_constant, shoot};
use rtoc::control::posterior::{AdaptationParams, Estimator, Memory};
use rtoc::density::{Density, DensityKind, Support};
use rtoc::friction::FrictionShape;
use rtoc::plant::{Plant, PlantParams};

const H: f64 = 1e-3;
const TOL: f64 = 1e-3;

/// What the plant does between the controller and the body.
#[derive(Clone, Copy, Debug)]
struct Drive {
    dead_time: f64,
    lag: f64,
    position_noise: f64,
    velocity_noise: f64,
    encoder: f64,
}

const IDEAL: Drive = Drive {
    dead_time: 0.0,
    lag: 0.0,
    position_noise: 0.0,
    velocity_noise: 0.0,
    encoder: 0.0,
};

/// A standard normal draw (Box–Muller).
fn normal(rng: &mut impl Rng) -> f64 {
    let mut uniform = || ((rng.next_u64() >> 11) as f64 + 0.5) * 2f64.powi(-53);
    let (u1, u2) = (uniform(), uniform());
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// The plant's parameters at the constant level `nu` (start values
/// otherwise).
fn plant_params(nu: f64) -> PlantParams {
    PlantParams::new(Density::new(Support::new(nu, nu).unwrap(), DensityKind::Uniform).unwrap())
}

/// The adaptive estimate on the support [0.2, 0.4], uniform, with the lower
/// credible bound of 0.999; `noise`: the velocity readings' (0: exact
/// readings, a model noise of 1e-4 m/s).
fn estimator(noise: f64, shape: FrictionShape) -> Estimator {
    Estimator::new(AdaptationParams {
        prior: Density::new(Support::new(0.2, 0.4).unwrap(), DensityKind::Uniform).unwrap(),
        rule: Rule::MinimaxNoOvershoot,
        credibility: 0.999,
        noise: if noise > 0.0 { noise } else { 1e-4 },
        memory: Memory::Constant,
        a_max: 1.0,
        shape,
    })
    .unwrap()
}

fn closed_loop(
    structure: Structure,
    offset: f64,
    limit: Option<(f64, f64)>,
    shape: FrictionShape,
) -> ClosedLoop {
    ClosedLoop::new(ControllerParams {
        law: LawParams {
            structure,
            shape,
            a_max: 1.0,
            support: Support::new(0.2, 0.4).unwrap(),
            // the minimax estimate without overshoot
            nu_hat: 0.2,
            nu_tilde_offset: offset,
            velocity_limit: limit.map(|(b, b_tilde)| VelocityLimit { b, b_tilde }),
        },
        actuator: Actuator::Proportional,
        position_tolerance: TOL,
        velocity_tolerance: TOL,
    })
    .unwrap()
}

/// What a run gave.
#[derive(Debug)]
struct Run {
    /// Settling time over `T*`, if it settled and stayed.
    ratio: Option<f64>,
    /// Sign changes of `u` before the body first entered the tolerances.
    sign_changes: u32,
    /// Nonzero commands issued 0.1 s or more after settling.
    kicks: u32,
    /// The first entry into the tolerances over `T*`.
    arrival: Option<f64>,
    /// The largest position error after the arrival (m).
    after: f64,
    /// The adaptive estimate's mean and `ν̂` at the end (the posterior's,
    /// or the middle of the positions' set of levels and the law's level).
    posterior: Option<(f64, f64)>,
    /// The physical bound `T_bound` of the chain over `T*` (rest targets,
    /// Coulomb friction).
    bound: Option<f64>,
}

/// A move from rest at 0 to `distance`, the target moving at
/// `target_velocity` from there (0 = a rest target), with an optional
/// velocity limit.
#[derive(Clone, Copy, Debug)]
struct Move {
    structure: Structure,
    nu: f64,
    distance: f64,
    target_velocity: f64,
    /// `(b, b̃)`.
    velocity_limit: Option<(f64, f64)>,
    /// The friction shape of the plant and of the controller's model.
    shape: FrictionShape,
    /// With the adaptive estimate (`adaptation = posterior`, the lower
    /// credible bound; its noise the told `velocity_noise`, else 1e-4 m/s).
    adaptive: bool,
}

/// A rest-to-rest move of `distance` at level `nu` through `drive`, the
/// controller told `told` (`None`: the ideal closed loop on the raw readings).
fn run(
    structure: Structure,
    nu: f64,
    distance: f64,
    drive: Drive,
    told: Option<ChainParams>,
) -> Run {
    let m = Move {
        structure,
        nu,
        distance,
        target_velocity: 0.0,
        velocity_limit: None,
        shape: FrictionShape::Coulomb,
        adaptive: false,
    };
    run_move(m, drive, told).0
}

/// [`run`] for any [`Move`]; also the largest speed.
fn run_move(m: Move, drive: Drive, told: Option<ChainParams>) -> (Run, f64) {
    let Move {
        structure,
        nu,
        distance,
        target_velocity: w,
        velocity_limit,
        shape,
        adaptive,
    } = m;
    let mut params = plant_params(nu);
    params.actuator_time_constant = drive.lag;
    params.friction = shape;
    let mut plant = Plant::new(&params).unwrap();
    let mech = Mechanics {
        a_max: 1.0,
        shape,
        stiction: 1.0,
    };
    let t_star = if shape.is_coulomb() {
        coulomb_constant(&mech, nu, (0.0, 0.0), (distance, w))
            .unwrap()
            .t_arrival
    } else {
        shoot(
            &mech,
            &mut |_, _| nu,
            (0.0, 0.0),
            (distance, w),
            ShootingOptions::default(),
        )
        .unwrap()
        .t_arrival
    };
    // the banded laws need an offset; the boundary layer's usual 0.1
    let offset = if structure == Structure::BangBang {
        0.0
    } else {
        0.1
    };
    let mut closed = closed_loop(structure, offset, velocity_limit, shape);
    if adaptive {
        let noise = told.map_or(0.0, |t| t.velocity_noise);
        closed = closed.with_adaptation(estimator(noise, shape)).unwrap();
    }
    let mut chain = told.map(|p| Chain::new(p, &mut closed).unwrap());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(distance.to_bits() ^ nu.to_bits());
    let mut line: VecDeque<f64> = vec![0.0; (drive.dead_time / H).round() as usize].into();
    let n = ((4.0 * t_star + 2.0) / H) as usize;
    let (mut settled_at, mut arrived, mut signs, mut last, mut kicks) = (None, false, 0, 0.0, 0);
    let mut top_speed: f64 = 0.0;
    let (mut first, mut after) = (None, 0.0f64);
    // the chain's estimate of the level at the end: the positions' set of
    // levels where it steers the law, and the law's level
    let mut levels = None;
    for k in 0..=n {
        let t = k as f64 * H;
        let (x, v) = (plant.position(), plant.velocity());
        top_speed = top_speed.max(v.abs());
        let target = distance + w * t;
        let inside = (x - target).abs() <= TOL && (v - w).abs() <= TOL;
        match (inside, settled_at) {
            (true, None) => settled_at = Some(t),
            (false, _) => settled_at = None,
            _ => {}
        }
        arrived |= inside;
        if arrived {
            first.get_or_insert(t);
            after = after.max((x - target).abs());
        }
        if k == n {
            break;
        }
        let mut reading = x + drive.position_noise * normal(&mut rng);
        if drive.encoder > 0.0 {
            reading = (reading / drive.encoder).round() * drive.encoder;
        }
        let inputs = Inputs {
            position: reading,
            velocity: v + drive.velocity_noise * normal(&mut rng),
            target_position: target,
            target_velocity: w,
        };
        let u = match chain.as_mut() {
            Some(chain) => {
                let step = chain.evaluate(&closed, t, &inputs, Some(H)).unwrap();
                levels = step.levels().map(|l| (0.5 * (l.lo + l.hi), step.level));
                if std::env::var("CHAIN_TRACE").is_ok() && k % 10 == 0 {
                    eprintln!(
                        "t {t:.3} x-p {:.5} v {:.4} u {:.3} {:?} pred v {:.4} F {:.3}",
                        x - target,
                        v,
                        step.decision.u,
                        step.decision.mode,
                        step.predicted.v,
                        step.predicted.force
                    );
                }
                chain.commit(&mut closed, t, &step);
                step.decision.u
            }
            None => {
                let d = closed.evaluate(t, &inputs, Some(H)).unwrap();
                closed.commit(t, &inputs, &d);
                d.u
            }
        };
        let sign = if u.abs() <= 1e-12 { 0.0 } else { u.signum() };
        if !arrived && sign != 0.0 {
            signs += u32::from(last != 0.0 && sign != last);
            last = sign;
        }
        // a push once the body has rested inside the tolerances for 0.1 s
        if w == 0.0 && settled_at.is_some_and(|s| t > s + 0.1) && sign != 0.0 {
            kicks += 1;
        }
        line.push_back(u);
        plant
            .step_to(line.pop_front().unwrap(), (k + 1) as f64 * H)
            .unwrap();
    }
    let run = Run {
        ratio: settled_at.map(|t| t / t_star),
        sign_changes: signs,
        kicks,
        arrival: first.map(|t| t / t_star),
        after,
        posterior: levels.or(closed.posterior().map(|s| (s.mean, s.nu_hat))),
        bound: (w == 0.0 && shape.is_coulomb()).then(|| {
            chain_bound(&mech, nu, drive.lag, drive.dead_time, distance)
                .unwrap()
                .t_bound
                / t_star
        }),
    };
    (run, top_speed)
}

fn told(drive: Drive) -> ChainParams {
    ChainParams {
        dead_time: drive.dead_time,
        actuator_time_constant: drive.lag,
        position_noise: (drive.position_noise.powi(2) + drive.encoder.powi(2) / 12.0).sqrt(),
        velocity_noise: drive.velocity_noise,
        velocity_input: true,
    }
}

/// Compensated, every case settles near the time-optimal time with few
/// switches; uncompensated, the same case does not settle in the window or
/// chatters.
fn compensated_and_not(drive: Drive, told: ChainParams, ratio_max: f64) {
    for structure in [Structure::BoundaryLayer, Structure::BangBang] {
        for (nu, distance) in [(0.2, 1.0), (0.4, 0.2), (0.3, -1.0)] {
            let good = run(structure, nu, distance, drive, Some(told));
            let r = good.ratio.unwrap_or(f64::INFINITY);
            assert!(
                r <= ratio_max && good.sign_changes <= 3 && good.kicks == 0,
                "{structure:?} nu {nu} {distance} m, {drive:?}: {good:?}"
            );
            if (nu, distance) == (0.2, 1.0) {
                let bad = run(structure, nu, distance, drive, None);
                assert!(
                    bad.ratio.is_none_or(|r| r > ratio_max) || bad.sign_changes > 3,
                    "uncompensated {structure:?}, {drive:?}: {bad:?}"
                );
            }
        }
    }
}

#[test]
fn a_dead_time_is_predicted_over() {
    let drive = Drive {
        dead_time: 0.01,
        ..IDEAL
    };
    compensated_and_not(drive, told(drive), 1.07);
}

#[test]
fn a_lag_switches_through_the_lead_state() {
    let drive = Drive { lag: 0.05, ..IDEAL };
    compensated_and_not(drive, told(drive), 1.17);
}

#[test]
fn noisy_readings_neither_chatter_nor_kick_a_held_body() {
    let drive = Drive {
        velocity_noise: 1e-3,
        position_noise: 1e-6,
        ..IDEAL
    };
    compensated_and_not(drive, told(drive), 1.05);
}

#[test]
fn an_encoder_only_axis_estimates_its_velocity() {
    let drive = Drive {
        encoder: 1e-5,
        velocity_noise: 1.0, // the ignored input carries rubbish
        ..IDEAL
    };
    let told = ChainParams {
        velocity_input: false,
        velocity_noise: 0.0,
        ..told(drive)
    };
    compensated_and_not(drive, told, 1.05);
}

#[test]
fn the_whole_chain_at_once() {
    let drive = Drive {
        dead_time: 0.01,
        lag: 0.02,
        position_noise: 1e-6,
        velocity_noise: 1e-3,
        encoder: 1e-6,
    };
    compensated_and_not(drive, told(drive), 1.11);
}

/// The lead state `y = x + T_a·v` of a body sliding under Coulomb friction
/// obeys the lag-free double integrator under the command: `y'' = a·(u − ν)`.
#[test]
fn the_lead_state_is_a_double_integrator_under_the_command() {
    let axis = Axis {
        a_max: 2.0,
        shape: FrictionShape::Coulomb,
        nu: 0.3,
        lag: 0.04,
        stick: 0.0,
    };
    let lead = |s: AxisState| {
        let acc = axis.a_max * (s.force - axis.nu);
        (s.x + axis.lag * s.v, s.v + axis.lag * acc)
    };
    let s0 = AxisState {
        x: 0.0,
        v: 0.5,
        force: 0.7,
    };
    for u in [-1.0, 0.2, 1.0] {
        let (y0, dy0) = lead(s0);
        for t in [0.01, 0.05, 0.1] {
            let s = axis.advance(s0, u, t);
            assert!(s.v > 0.0);
            let (y, dy) = lead(s);
            let acc = axis.a_max * (u - axis.nu);
            assert!((dy - (dy0 + acc * t)).abs() < 1e-12, "u {u} t {t}");
            assert!((y - (y0 + dy0 * t + 0.5 * acc * t * t)).abs() < 1e-12);
        }
    }
}

/// The chain's model under the issued commands is the plant: with the
/// level known, the prediction over the dead time lands on the plant's
/// state `d` later.
#[test]
fn the_prediction_over_the_dead_time_is_the_plant_later() {
    let (nu, lag, d) = (0.3, 0.03, 0.01);
    let mut params = plant_params(nu);
    params.actuator_time_constant = lag;
    let mut plant = Plant::new(&params).unwrap();
    let axis = Axis {
        a_max: 1.0,
        shape: FrictionShape::Coulomb,
        nu,
        lag,
        stick: 0.0,
    };
    // commands on a 1 ms grid, delayed by 10 steps; the model from the
    // plant's state at t (force tracked) with the commands in flight
    let commands: Vec<f64> = (0..400).map(|k| if k < 250 { 1.0 } else { -0.6 }).collect();
    let delayed = |k: usize| if k >= 10 { commands[k - 10] } else { 0.0 };
    let mut force = 0.0;
    for k in 0..300 {
        if k == 240 {
            let mut s = AxisState {
                x: plant.position(),
                v: plant.velocity(),
                force,
            };
            let mut probe = plant.clone();
            for j in 0..10 {
                s = axis.advance(s, delayed(k + j), H);
                probe
                    .step_to(delayed(k + j), (k + j + 1) as f64 * H)
                    .unwrap();
            }
            assert!(
                (s.x - probe.position()).abs() < 1e-9,
                "{} vs {}",
                s.x,
                probe.position()
            );
            assert!((s.v - probe.velocity()).abs() < 1e-8);
            assert!(d == 10.0 * H);
        }
        force = axis.force_after(force, delayed(k), H);
        plant.step_to(delayed(k), (k + 1) as f64 * H).unwrap();
    }
}

/// Every closed-loop structure gets the compensation: the continuous law
/// (Example 12) too, told a lag and a dead time, does what it does in the
/// ideal loop, later by about the chain's times.
#[test]
fn the_continuous_law_is_compensated_too() {
    let drive = Drive {
        dead_time: 0.005,
        lag: 0.02,
        ..IDEAL
    };
    for (nu, distance) in [(0.2, 1.0), (0.4, -1.0)] {
        let m = Move {
            structure: Structure::Continuous,
            nu,
            distance,
            target_velocity: 0.0,
            velocity_limit: None,
            shape: FrictionShape::Coulomb,
            adaptive: false,
        };
        let (ideal, _) = run_move(m, IDEAL, None);
        let (good, _) = run_move(m, drive, Some(told(drive)));
        let (r, r0) = (good.ratio.unwrap_or(f64::INFINITY), ideal.ratio.unwrap());
        assert!(
            r <= r0 + 0.06 && good.sign_changes <= ideal.sign_changes + 3,
            "nu {nu}: {good:?} against the ideal loop's {ideal:?}"
        );
    }
}

/// The velocity limit acts on the lead state, whose velocity the body's
/// approaches from below: the body never runs faster than the limit (by
/// more than the velocity tolerance), and the move settles as in the ideal
/// loop, later by about the lag and the dead time.
#[test]
fn the_velocity_limit_holds_through_the_chain() {
    let drive = Drive {
        dead_time: 0.01,
        lag: 0.05,
        ..IDEAL
    };
    // a hard limit for the bang-bang, a ramp from 0.7 for the boundary
    // layer (whose hard limit chatters in the ideal loop too)
    for (structure, limit) in [
        (Structure::BangBang, (0.8, 0.8)),
        (Structure::BoundaryLayer, (0.8, 0.7)),
    ] {
        let m = Move {
            structure,
            nu: 0.3,
            distance: 3.0,
            target_velocity: 0.0,
            velocity_limit: Some(limit),
            shape: FrictionShape::Coulomb,
            adaptive: false,
        };
        let (ideal, _) = run_move(m, IDEAL, None);
        let (good, top) = run_move(m, drive, Some(told(drive)));
        assert!(top <= 0.8 + TOL, "{structure:?}: top speed {top}");
        let (r, r0) = (good.ratio.unwrap(), ideal.ratio.unwrap());
        assert!(
            r <= r0 + 0.05 && good.sign_changes <= ideal.sign_changes + 1,
            "{structure:?}: {good:?} against the ideal loop's {ideal:?}"
        );
    }
}

/// A moving target is caught and followed through the chain: the arrival
/// within a few hundredths of `T*` of the ideal loop's, and the body
/// following the target within 2 mm from then on.
#[test]
fn a_moving_target_is_followed_through_the_chain() {
    let chains = [
        Drive {
            dead_time: 0.01,
            ..IDEAL
        },
        Drive { lag: 0.02, ..IDEAL },
        Drive {
            position_noise: 1e-6,
            velocity_noise: 1e-3,
            ..IDEAL
        },
    ];
    for structure in [Structure::BoundaryLayer, Structure::BangBang] {
        let m = Move {
            structure,
            nu: 0.3,
            distance: 1.0,
            target_velocity: 0.3,
            velocity_limit: None,
            shape: FrictionShape::Coulomb,
            adaptive: false,
        };
        let (ideal, _) = run_move(m, IDEAL, None);
        for drive in chains {
            let (good, _) = run_move(m, drive, Some(told(drive)));
            let (a, a0) = (good.arrival.unwrap(), ideal.arrival.unwrap());
            assert!(
                a <= a0 + 0.03 && good.after <= 2e-3,
                "{structure:?}, {drive:?}: {good:?} against the ideal loop's {ideal:?}"
            );
        }
    }
}

/// Stribeck friction: the lead state is exact only up to the shape's slope
/// (docs/design.md section 10); the compensated loop still settles near
/// the ideal loop's time with few switches.
#[test]
fn stribeck_friction_through_the_chain() {
    let drive = Drive {
        dead_time: 0.005,
        lag: 0.02,
        position_noise: 1e-6,
        velocity_noise: 1e-3,
        encoder: 0.0,
    };
    for structure in [Structure::BoundaryLayer, Structure::BangBang] {
        for (nu, distance) in [(0.2, 1.0), (0.4, -0.2)] {
            let m = Move {
                structure,
                nu,
                distance,
                target_velocity: 0.0,
                velocity_limit: None,
                shape: FrictionShape::stribeck(0.5, 0.05, 2.0).unwrap(),
                adaptive: false,
            };
            let (ideal, _) = run_move(m, IDEAL, None);
            let (good, _) = run_move(m, drive, Some(told(drive)));
            let (r, r0) = (good.ratio.unwrap_or(f64::INFINITY), ideal.ratio.unwrap());
            assert!(
                r <= r0 + 0.06 && good.sign_changes <= ideal.sign_changes + 2 && good.kicks == 0,
                "{structure:?} nu {nu} {distance} m: {good:?} against the ideal loop's {ideal:?}"
            );
        }
    }
}

/// A target given as a fixed point to pass at a velocity (the target
/// position input does not move) stays where it is through the dead time:
/// the body passes it at the target velocity, as in the ideal loop.
#[test]
fn a_point_to_pass_is_not_moved_by_the_dead_time() {
    let (nu, p_f, w, d) = (0.2, 1.0, 0.3, 0.01);
    let mut params = plant_params(nu);
    params.dead_time = d;
    let mut plant = Plant::new(&params).unwrap();
    let mut closed = closed_loop(Structure::BoundaryLayer, 0.1, None, FrictionShape::Coulomb);
    let told = ChainParams {
        dead_time: d,
        ..ChainParams::IDEAL
    };
    let mut chain = Chain::new(told, &mut closed).unwrap();
    let mut crossing = None;
    for k in 0..5000 {
        let t = k as f64 * H;
        let (x, v) = (plant.position(), plant.velocity());
        if x >= p_f {
            crossing = Some(v);
            break;
        }
        let inputs = Inputs {
            position: x,
            velocity: v,
            target_position: p_f,
            target_velocity: w,
        };
        let step = chain.evaluate(&closed, t, &inputs, Some(H)).unwrap();
        chain.commit(&mut closed, t, &step);
        plant.step_to(step.decision.u, (k + 1) as f64 * H).unwrap();
    }
    let v = crossing.expect("the body passes the point");
    assert!((v - w).abs() <= 2.0 * TOL, "passes at {v} m/s");
}

/// The adaptive estimate reads noisy readings itself: its likelihood is of
/// the velocity readings with their noise, and the law acts on the
/// model-fitted velocity. It comes within a percent of `T*`, does not
/// overshoot, and does not push a held body.
#[test]
fn the_adaptive_estimate_on_noisy_readings() {
    let drive = Drive {
        position_noise: 1e-6,
        velocity_noise: 1e-3,
        ..IDEAL
    };
    for (nu, distance) in [(0.2, 1.0), (0.4, -0.2), (0.3, 3.0)] {
        let mut params = plant_params(nu);
        params.position_noise = drive.position_noise;
        params.velocity_noise = drive.velocity_noise;
        params.seed = 7;
        let mut plant = Plant::new(&params).unwrap();
        let mech = Mechanics {
            a_max: 1.0,
            shape: FrictionShape::Coulomb,
            stiction: 1.0,
        };
        let t_star = coulomb_constant(&mech, nu, (0.0, 0.0), (distance, 0.0))
            .unwrap()
            .t_arrival;
        let estimator = estimator(drive.velocity_noise, FrictionShape::Coulomb);
        let mut closed = closed_loop(Structure::BoundaryLayer, 0.1, None, FrictionShape::Coulomb)
            .with_adaptation(estimator)
            .unwrap();
        let (mut settled_at, mut overshoot, mut kicks) = (None, 0.0f64, 0);
        let n = ((2.0 * t_star + 1.0) / H) as usize;
        for k in 0..=n {
            let t = k as f64 * H;
            let (x, v) = (plant.position(), plant.velocity());
            overshoot = overshoot.max((x - distance) * distance.signum());
            let inside = (x - distance).abs() <= TOL && v.abs() <= TOL;
            match (inside, settled_at) {
                (true, None) => settled_at = Some(t),
                (false, _) => settled_at = None,
                _ => {}
            }
            let (xm, vm) = plant.measured();
            let inputs = Inputs {
                position: xm,
                velocity: vm,
                target_position: distance,
                target_velocity: 0.0,
            };
            let d = closed.evaluate(t, &inputs, Some(H)).unwrap();
            closed.commit(t, &inputs, &d);
            if settled_at.is_some_and(|s| t > s + 0.1) && d.u.abs() > 1e-12 {
                kicks += 1;
            }
            plant.step_to(d.u, (k + 1) as f64 * H).unwrap();
        }
        let r = settled_at.map_or(f64::INFINITY, |t| t / t_star);
        assert!(
            r <= 1.01 && overshoot <= TOL && kicks == 0,
            "nu {nu}, {distance} m: T/T* {r}, overshoot {overshoot}, {kicks} pushes"
        );
    }
}

/// Behind a dead time and a lag the adaptive estimate learns from the
/// readings with the delayed and lagged force: its posterior mean ends at
/// the true level, `ν̂` (the lower credible bound) stays at or below it,
/// and the move is no slower than the non-adaptive minimax (which assumes
/// the lowest level, or what a body at rest proved), clearly faster at the
/// higher levels under noise, within a step or two of the physical bound
/// with exact readings, without overshoot and without pushing a held body.
#[test]
fn the_adaptive_estimate_behind_the_chain() {
    let lag = Drive { lag: 0.05, ..IDEAL };
    let combined = Drive {
        dead_time: 0.01,
        lag: 0.02,
        position_noise: 1e-6,
        velocity_noise: 1e-3,
        encoder: 1e-6,
    };
    // exact readings: within a step or two of the physical bound, with
    // the two sign changes of its arcs (+1, −1, +1)
    for (drive, ratio_max, signs_max) in [(lag, 1.12, 2), (combined, 1.07, 6)] {
        for structure in [Structure::BoundaryLayer, Structure::BangBang] {
            for (nu, distance) in [(0.2, 1.0), (0.4, 0.2), (0.3, -1.0)] {
                let m = Move {
                    structure,
                    nu,
                    distance,
                    target_velocity: 0.0,
                    velocity_limit: None,
                    shape: FrictionShape::Coulomb,
                    adaptive: true,
                };
                let (a, _) = run_move(m, drive, Some(told(drive)));
                let fixed = run(structure, nu, distance, drive, Some(told(drive)));
                let case = format!("{structure:?} nu {nu} {distance} m, {drive:?}: {a:?}");
                let (r, r_fixed) = (a.ratio.unwrap_or(f64::INFINITY), fixed.ratio.unwrap());
                assert!(r <= ratio_max && a.sign_changes <= signs_max, "{case}");
                if drive.position_noise == 0.0 {
                    let bound = a.bound.unwrap();
                    // the box is entered before the stop: at most the time
                    // friction takes to stop the velocity tolerance, and a step
                    let mech = Mechanics {
                        a_max: 1.0,
                        shape: FrictionShape::Coulomb,
                        stiction: 1.0,
                    };
                    let t_star = coulomb_constant(&mech, nu, (0.0, 0.0), (distance, 0.0))
                        .unwrap()
                        .t_arrival;
                    let early = (TOL / (2.0 * nu) + H) / t_star;
                    assert!(r >= bound - early && r <= 1.01 * bound + 2.0 * H, "{case}");
                }
                assert!(a.kicks == 0 && a.after <= TOL, "{case}");
                assert!(r <= r_fixed + 1e-3, "{case}: the non-adaptive {fixed:?}");
                // with exact readings a body at rest under the rising force
                // proves the level to the non-adaptive law too: both reach
                // the bound; under noise only the adaptive estimate learns it
                if nu >= 0.3 && drive.position_noise > 0.0 {
                    assert!(r <= r_fixed - 0.005, "{case}: the non-adaptive {fixed:?}");
                }
                let (mean, nu_hat) = a.posterior.unwrap();
                assert!((mean - nu).abs() <= 0.005 && nu_hat <= nu + 1e-3, "{case}");
            }
        }
    }
}
