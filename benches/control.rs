//! Compute cost of the control mathematics: one switching-curve
//! evaluation, one law evaluation, one sampled controller decision.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use rtoc::control::controller::{Actuator, ClosedLoop, ControllerParams, Inputs};
use rtoc::control::curves::SwitchingCurve;
use rtoc::control::law::{Law, LawParams, Structure};
use rtoc::density::Support;
use rtoc::friction::FrictionShape;

fn law_params(structure: Structure, shape: FrictionShape) -> LawParams {
    LawParams {
        structure,
        shape,
        a_max: 1.0,
        support: Support::new(0.2, 0.4).unwrap(),
        nu_hat: 0.3,
        nu_tilde_offset: 0.1,
        velocity_limit: None,
    }
}

fn curves(c: &mut Criterion) {
    let stribeck = FrictionShape::stribeck(0.5, 0.1, 2.0).unwrap();
    let viscous = FrictionShape::coulomb_viscous(0.5, 2.0).unwrap();
    let mut g = c.benchmark_group("switching_curve");
    for (name, shape) in [
        ("coulomb", FrictionShape::Coulomb),
        ("stribeck", stribeck),
        ("coulomb_viscous", viscous),
    ] {
        let curve = SwitchingCurve::new(&shape, 0.3, 1.0);
        // a spread of speeds, so the table lookups are not all in one cell
        let speeds: Vec<f64> = (0..64).map(|i| 0.003 + 0.02 * i as f64).collect();
        g.bench_function(name, |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) & 63;
                black_box(curve.k_minus(black_box(speeds[i])))
            })
        });
    }
    g.finish();
    c.bench_function("switching_curve/stribeck_build", |b| {
        b.iter(|| SwitchingCurve::new(&stribeck, black_box(0.3), 1.0))
    });
}

fn laws(c: &mut Criterion) {
    let stribeck = FrictionShape::stribeck(0.5, 0.1, 2.0).unwrap();
    let mut g = c.benchmark_group("law");
    for (name, structure, shape) in [
        (
            "bang_bang_coulomb",
            Structure::BangBang,
            FrictionShape::Coulomb,
        ),
        ("continuous_stribeck", Structure::Continuous, stribeck),
        (
            "boundary_layer_stribeck",
            Structure::BoundaryLayer,
            stribeck,
        ),
    ] {
        let law = Law::new(law_params(structure, shape)).unwrap();
        g.bench_function(name, |b| {
            b.iter(|| black_box(law.control(black_box(-0.2), black_box(0.5), 0.0)))
        });
    }
    g.finish();
}

fn controller(c: &mut Criterion) {
    let stribeck = FrictionShape::stribeck(0.5, 0.1, 2.0).unwrap();
    let mut g = c.benchmark_group("controller_decision");
    for (name, structure, shape) in [
        (
            "bang_bang_coulomb",
            Structure::BangBang,
            FrictionShape::Coulomb,
        ),
        (
            "boundary_layer_stribeck",
            Structure::BoundaryLayer,
            stribeck,
        ),
    ] {
        let ctrl = ClosedLoop::new(ControllerParams {
            law: law_params(structure, shape),
            actuator: Actuator::Proportional,
            position_tolerance: 1e-3,
            velocity_tolerance: 1e-3,
        })
        .unwrap();
        // a state well inside R+ (no switch in the step), one on the curve
        // (braking along it: the law holds over the step) and one just left
        // of it (the switch falls inside the step: the duty cycle that
        // lands on the curve)
        let on = -0.5f64.powi(2) / 2.6;
        for (case, x) in [
            ("cruise", (-0.6, 0.3)),
            ("switch", (on, 0.5)),
            ("landing", (on - 1e-4, 0.5)),
        ] {
            let inputs = Inputs {
                position: x.0,
                velocity: x.1,
                target_position: 0.0,
                target_velocity: 0.0,
            };
            g.bench_function(format!("{name}/{case}"), |b| {
                b.iter(|| black_box(ctrl.evaluate(0.0, black_box(&inputs), Some(1e-3)).unwrap()))
            });
        }
    }
    g.finish();
}

fn open_loop(c: &mut Criterion) {
    use rtoc::control::openloop::{OpenLoop, OpenLoopKind, OpenLoopParams};
    use rtoc::control::oracle::Mechanics;
    use rtoc::control::region::Region;
    use rtoc::density::{Density, DensityKind};
    use rtoc::plant::process::{FrictionProcess, ProcessKind};
    let density = Density::new(Support::new(0.1, 0.5).unwrap(), DensityKind::Uniform).unwrap();
    let mut g = c.benchmark_group("open_loop_init");
    g.sample_size(10);
    for (name, kind, samples) in [
        ("coulomb_constant_10000", ProcessKind::Constant, 10_000),
        ("coulomb_ou_10000", ProcessKind::Ou { tau: 0.5 }, 10_000),
    ] {
        let process = FrictionProcess::new(kind, &density, 1, 0.0).unwrap();
        let p = OpenLoopParams {
            kind: OpenLoopKind::ExpectedControl,
            mechanics: Mechanics {
                a_max: 1.0,
                shape: FrictionShape::Coulomb,
                stiction: 1.0,
            },
            process: &process,
            start: (0.0, 0.0),
            target: (1.0, 0.0),
            samples,
            seed: 1,
            start_region: Region::RPlus,
        };
        g.bench_function(name, |b| {
            b.iter(|| OpenLoop::new(black_box(&p), &|_, _| {}).unwrap())
        });
    }
    g.finish();
}

criterion_group!(benches, curves, laws, controller, open_loop);
criterion_main!(benches);
