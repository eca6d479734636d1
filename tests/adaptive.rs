//! The adaptive estimate (docs/design.md section 9) in sampled closed loops
//! with the exact plant: the posterior converges to the plant's constant
//! level and stays inside the support, and the move is as fast as the same
//! controller *told* the level (the paper's controller with
//! `ν̂ = ν`, an independent reference), without overshoot; for every
//! friction shape, Stribeck exponents without a closed-form curve included.

use rtoc::control::controller::{Actuator, ClosedLoop, ControllerParams, Inputs};
use rtoc::control::decision::Rule;
use rtoc::control::law::{LawParams, Structure};
use rtoc::control::posterior::{AdaptationParams, Estimator, Memory};
use rtoc::density::{Density, DensityKind, Support};
use rtoc::friction::FrictionShape;
use rtoc::plant::{Plant, PlantParams};

const H: f64 = 1e-3;
const TOL: f64 = 1e-3;

fn controller(shape: FrictionShape, nu_hat: f64, adaptive: bool) -> ClosedLoop {
    let support = Support::new(0.2, 0.4).unwrap();
    let c = ClosedLoop::new(ControllerParams {
        law: LawParams {
            structure: Structure::BangBang,
            shape,
            a_max: 1.0,
            support,
            nu_hat,
            nu_tilde_offset: 0.0,
            velocity_limit: None,
        },
        actuator: Actuator::Proportional,
        position_tolerance: TOL,
        velocity_tolerance: TOL,
    })
    .unwrap();
    if !adaptive {
        return c;
    }
    let prior = Density::new(support, DensityKind::Uniform).unwrap();
    c.with_adaptation(
        Estimator::new(AdaptationParams {
            prior,
            rule: Rule::MinimaxNoOvershoot,
            credibility: 0.999,
            noise: 1e-4,
            memory: Memory::Constant,
            a_max: 1.0,
            shape,
        })
        .unwrap(),
    )
    .unwrap()
}

struct Run {
    arrival: f64,
    overshoot: f64,
    /// (mean, std) half-way through the move, and the lowest/highest ν̂.
    mid: (f64, f64),
    hat_range: (f64, f64),
}

fn run(mut c: ClosedLoop, shape: FrictionShape, nu: f64, d: f64) -> Run {
    let mut p = PlantParams::new(
        Density::new(Support::new(nu, nu).unwrap(), DensityKind::Uniform).unwrap(),
    );
    p.friction = shape;
    let mut plant = Plant::new(&p).unwrap();
    let (mut overshoot, mut mid, mut hat_range) = (0.0f64, (f64::NAN, f64::NAN), (1.0f64, -1.0f64));
    for k in 0..20_000 {
        let t = k as f64 * H;
        let inputs = Inputs {
            position: plant.position(),
            velocity: plant.velocity(),
            target_position: d,
            target_velocity: 0.0,
        };
        overshoot = overshoot.max(d.signum() * (inputs.position - d));
        let dec = c.evaluate(t, &inputs, Some(H)).unwrap();
        if dec.reached {
            return Run {
                arrival: t,
                overshoot,
                mid,
                hat_range,
            };
        }
        c.commit(t, &inputs, &dec);
        if let Some(s) = c.posterior() {
            if mid.0.is_nan() && (inputs.position / d) > 0.5 {
                mid = (s.mean, s.std);
            }
            hat_range = (hat_range.0.min(c.nu_hat()), hat_range.1.max(c.nu_hat()));
        }
        plant.step_to(dec.u, (k + 1) as f64 * H).unwrap();
    }
    panic!("no arrival");
}

#[test]
fn the_adaptive_loop_identifies_the_level_and_moves_as_if_told_it() {
    let shapes = [
        FrictionShape::Coulomb,
        FrictionShape::stribeck(0.5, 0.1, 2.0).unwrap(),
        // no closed-form curve: the interpolated family
        FrictionShape::stribeck(0.6, 0.1, 1.5).unwrap(),
        FrictionShape::coulomb_viscous(0.5, 2.0).unwrap(),
    ];
    for shape in shapes {
        for (nu, d) in [(0.23, 1.0), (0.37, -0.6)] {
            let told = run(controller(shape, nu, false), shape, nu, d);
            let ad = run(controller(shape, 0.2, true), shape, nu, d);
            let (mean, std) = ad.mid;
            // the shape's mean along a step is Simpson's on the readings:
            // a model error of order 1e-6 in the level besides the noise
            assert!(
                (mean - nu).abs() <= 4.0 * std + 1e-5,
                "{shape:?} {nu}: {mean} ± {std}"
            );
            assert!(std < 1e-3, "{shape:?}: {std}");
            assert!(ad.hat_range.0 >= 0.2 && ad.hat_range.1 <= 0.4);
            assert!(ad.overshoot <= TOL, "{shape:?} {nu}: {}", ad.overshoot);
            assert!(
                ad.arrival <= told.arrival * 1.002 + 2.0 * H,
                "{shape:?} {nu} {d}: {} against {} told the level",
                ad.arrival,
                told.arrival
            );
        }
    }
}
