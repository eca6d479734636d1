//! Cost of one 1 ms communication step of the plant (docs/benchmarks.md,
//! section "Plant step").
//!
//! Two kinds of measurement:
//! * `single/...`: one step from a fixed state (the state is cloned outside
//!   the timing), for a given motion (sliding, stuck, a stop inside the step);
//! * `trajectory/...`: 1000 consecutive 1 ms steps under a force that
//!   switches sign every 0.25 s (so the body accelerates, stops, reverses
//!   and sticks like in a closed loop); the time per step is the reported
//!   time divided by 1000 (criterion prints it as elements/s).

use std::hint::black_box;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use rtoc::density::{Density, DensityKind, Support};
use rtoc::friction::FrictionShape;
use rtoc::plant::{Plant, PlantParams, ProcessKind};

const H: f64 = 1e-3;

fn params(shape: FrictionShape, process: ProcessKind, nu: (f64, f64)) -> PlantParams {
    let d = Density::new(Support::new(nu.0, nu.1).unwrap(), DensityKind::Uniform).unwrap();
    let mut p = PlantParams::new(d);
    p.mass = 2.0;
    p.force_max = 10.0;
    p.friction = shape;
    p.process = process;
    p.stiction = 1.2;
    p.seed = 11;
    p
}

fn stribeck() -> FrictionShape {
    FrictionShape::stribeck(0.5, 0.05, 2.0).unwrap()
}

fn at(p: &PlantParams, velocity: f64) -> Plant {
    let mut q = p.clone();
    q.velocity_start = velocity;
    Plant::new(&q).unwrap()
}

fn single(c: &mut Criterion, name: &str, plant: Plant, force: f64) {
    c.bench_function(&format!("single/{name}"), |b| {
        b.iter_batched_ref(
            || plant.clone(),
            |p| p.step(black_box(force), H).unwrap(),
            BatchSize::SmallInput,
        )
    });
}

fn trajectory(c: &mut Criterion, name: &str, plant: Plant) {
    let mut g = c.benchmark_group("trajectory");
    g.throughput(Throughput::Elements(1000));
    g.bench_function(name, |b| {
        b.iter_batched_ref(
            || plant.clone(),
            |p| {
                for k in 0..1000 {
                    let u = if (k / 250) % 2 == 0 { 0.8 } else { -0.1 };
                    p.step(black_box(u * 10.0), H).unwrap();
                }
            },
            BatchSize::SmallInput,
        )
    });
    g.finish();
}

fn benches(c: &mut Criterion) {
    let coulomb = params(FrictionShape::Coulomb, ProcessKind::Constant, (0.3, 0.3));
    single(c, "coulomb_constant_sliding", at(&coulomb, 0.5), 2.0);
    single(c, "coulomb_constant_stuck", at(&coulomb, 0.0), 2.0);
    // 4 mm/s against u = −0.8: a = 5·(−0.8 − 0.3) = −5.5 m/s², a stop after
    // 0.73 ms, then the slide back (|u| = 0.8 > s·ν = 0.36)
    single(
        c,
        "coulomb_constant_stop_reverse",
        at(&coulomb, 0.004),
        -8.0,
    );

    let ou = params(stribeck(), ProcessKind::Ou { tau: 0.1 }, (0.2, 0.4));
    single(c, "stribeck_ou_sliding", at(&ou, 0.5), 2.0);
    single(c, "stribeck_ou_stuck", at(&ou, 0.0), 1.0);
    // 1 mm/s against u = −0.1: a stop after about 0.5 ms, then stuck
    single(c, "stribeck_ou_stop", at(&ou, 0.001), -1.0);

    let constant = params(stribeck(), ProcessKind::Constant, (0.3, 0.3));
    single(c, "stribeck_constant_sliding", at(&constant, 0.5), 2.0);
    let position = params(stribeck(), ProcessKind::Position { ell: 0.2 }, (0.2, 0.4));
    single(c, "stribeck_position_sliding", at(&position, 0.5), 2.0);
    let mut lag = coulomb.clone();
    lag.actuator_time_constant = 0.01;
    single(c, "coulomb_constant_lag_sliding", at(&lag, 0.5), 2.0);

    trajectory(c, "coulomb_constant", at(&coulomb, 0.0));
    trajectory(c, "stribeck_ou", at(&ou, 0.0));
    trajectory(c, "stribeck_position", at(&position, 0.0));
}

criterion_group!(plant, benches);
criterion_main!(plant);
