//! The event-located integration (Stribeck, Coulomb + viscous, the lag, the
//! `ou` and `position` processes) against independent references:
//! quadratures of the equations of motion (Gauss–Kronrod, not the ODE
//! solver), closed forms, and the closed-form Coulomb step itself.

use rtoc::density::{Density, DensityKind, Support};
use rtoc::friction::FrictionShape;
use rtoc::numerics::quad::integrate as quad;
use rtoc::plant::{Plant, PlantParams, ProcessKind};

const FORCE_MAX: f64 = 5.0;
const MASS: f64 = 2.0;
const A_MAX: f64 = FORCE_MAX / MASS;

fn params(nu_min: f64, nu_max: f64, shape: FrictionShape) -> PlantParams {
    let density =
        Density::new(Support::new(nu_min, nu_max).unwrap(), DensityKind::Uniform).unwrap();
    let mut p = PlantParams::new(density);
    p.mass = MASS;
    p.force_max = FORCE_MAX;
    p.friction = shape;
    p
}

fn stribeck() -> FrictionShape {
    FrictionShape::stribeck(0.4, 0.1, 2.0).unwrap()
}

fn viscous() -> FrictionShape {
    FrictionShape::coulomb_viscous(0.5, 2.0).unwrap()
}

fn run(p: &mut Plant, force: f64, steps: &[f64]) {
    for &h in steps {
        p.step(force, h).unwrap();
    }
}

fn steps_of(h: f64, total: f64) -> Vec<f64> {
    vec![h; (total / h).round() as usize]
}

fn uneven(total: f64) -> Vec<f64> {
    let sizes: [f64; 6] = [0.0173, 0.0009, 0.061, 0.0041, 2e-5, 0.033];
    let (mut v, mut t, mut i) = (Vec::new(), 0.0, 0);
    while total - t > 1e-12 {
        let h = sizes[i % sizes.len()].min(total - t);
        v.push(h);
        t += h;
        i += 1;
    }
    v
}

/// `∫ f` on `[a, b]` to 1e-13 with breakpoints.
fn q(f: impl FnMut(f64) -> f64, a: f64, b: f64, breaks: &[f64]) -> f64 {
    let r = quad(f, a, b, breaks, 1e-15, 1e-13, 20_000);
    assert!(r.converged, "quadrature did not converge");
    r.value
}

#[test]
fn coasting_distance_and_time_to_stop_match_quadrature() {
    // u = 0 from speed w: dv/dt = −a·ν·g(v), so the time to stop is
    // ∫_0^w dv/(a ν g(v)) and the distance ∫_0^w v dv/(a ν g(v)).
    let (nu, w) = (0.3, 0.8);
    for (shape, breaks) in [(stribeck(), vec![]), (viscous(), vec![0.25])] {
        let t_stop = q(|v| 1.0 / (A_MAX * nu * shape.magnitude(v)), 0.0, w, &breaks);
        let dist = q(|v| v / (A_MAX * nu * shape.magnitude(v)), 0.0, w, &breaks);
        let total = (t_stop + 0.5).ceil();
        for steps in [steps_of(1e-3, total), steps_of(0.05, total), uneven(total)] {
            let mut p = params(nu, nu, shape);
            p.velocity_start = w;
            let mut plant = Plant::new(&p).unwrap();
            run(&mut plant, 0.0, &steps);
            assert_eq!(plant.velocity().to_bits(), 0.0f64.to_bits());
            assert!(
                (plant.position() - dist).abs() < 1e-8,
                "{shape:?}: {} vs {dist}",
                plant.position()
            );
            assert_eq!(plant.stop_count(), 1);
            // the stop instant: moving 1e-6 s before it, at rest 1e-6 s after
            let mut before = Plant::new(&p).unwrap();
            before.step(0.0, t_stop - 1e-6).unwrap();
            assert!(before.velocity() > 0.0, "{shape:?} stopped early");
            let mut after = Plant::new(&p).unwrap();
            after.step(0.0, t_stop + 1e-6).unwrap();
            assert_eq!(after.velocity(), 0.0, "{shape:?} stopped late");
        }
    }
}

#[test]
fn accelerating_stribeck_matches_quadrature_of_speed() {
    // From rest under u = 0.9 > s·ν = 0.5: dv/dt = a(u − ν g(v)) > 0, so the
    // time to reach speed v is ∫_0^v dz / (a(u − ν g(z))).
    let (nu, u) = (0.5, 0.9);
    let shape = stribeck();
    let v_target = 0.3;
    let t_reach = q(
        |z| 1.0 / (A_MAX * (u - nu * shape.magnitude(z))),
        0.0,
        v_target,
        &[],
    );
    let x_reach = q(
        |z| z / (A_MAX * (u - nu * shape.magnitude(z))),
        0.0,
        v_target,
        &[],
    );
    let p = params(nu, nu, shape);
    let mut plant = Plant::new(&p).unwrap();
    run(&mut plant, u * FORCE_MAX, &[t_reach]);
    assert!(
        (plant.velocity() - v_target).abs() < 1e-8,
        "{}",
        plant.velocity()
    );
    assert!((plant.position() - x_reach).abs() < 1e-8);
}

#[test]
fn end_state_does_not_depend_on_the_step_sequence() {
    // Stick-slip under a force that alternates sign every 0.4 s, for every
    // shape, process and the lag: the states at t = 0.4·k agree across
    // step sequences within a small multiple of the tolerance (1e-9; the
    // largest difference measured over these cases is 8e-9).
    let cases: Vec<(FrictionShape, ProcessKind, f64)> = vec![
        (stribeck(), ProcessKind::Constant, 0.0),
        (viscous(), ProcessKind::Constant, 0.0),
        (stribeck(), ProcessKind::Ou { tau: 0.05 }, 0.0),
        (FrictionShape::Coulomb, ProcessKind::Ou { tau: 0.2 }, 0.0),
        (
            FrictionShape::Coulomb,
            ProcessKind::Position { ell: 0.05 },
            0.0,
        ),
        (stribeck(), ProcessKind::Position { ell: 0.1 }, 0.02),
        (FrictionShape::Coulomb, ProcessKind::Constant, 0.03),
        (viscous(), ProcessKind::Ou { tau: 0.1 }, 0.01),
    ];
    for (shape, process, lag) in cases {
        let mut p = params(0.2, 0.45, shape);
        p.process = process;
        p.actuator_time_constant = lag;
        p.stiction = 1.2;
        let reference = {
            let mut r = p.clone();
            r.tolerance = 1e-12;
            r
        };
        let mut plants: Vec<(String, Plant, Vec<f64>)> = vec![
            (
                "1e-12, h = 1e-3".into(),
                Plant::new(&reference).unwrap(),
                steps_of(1e-3, 0.4),
            ),
            (
                "h = 1e-3".into(),
                Plant::new(&p).unwrap(),
                steps_of(1e-3, 0.4),
            ),
            (
                "h = 0.05".into(),
                Plant::new(&p).unwrap(),
                steps_of(0.05, 0.4),
            ),
            ("h = 0.4".into(), Plant::new(&p).unwrap(), vec![0.4]),
            ("uneven".into(), Plant::new(&p).unwrap(), uneven(0.4)),
        ];
        for k in 0..5 {
            let force = if k % 2 == 0 { 0.8 } else { -0.6 } * FORCE_MAX;
            for (_, plant, steps) in plants.iter_mut() {
                run(plant, force, steps);
            }
            let (x_ref, v_ref) = (plants[0].1.position(), plants[0].1.velocity());
            for (name, plant, _) in &plants[1..] {
                let (dx, dv) = (plant.position() - x_ref, plant.velocity() - v_ref);
                assert!(
                    dx.abs() < 3e-8 && dv.abs() < 3e-8,
                    "{shape:?} {process:?} lag {lag}, {name}, t = {}: dx {dx:e} dv {dv:e}",
                    plant.time()
                );
                assert_eq!(
                    plant.velocity() == 0.0,
                    v_ref == 0.0,
                    "{name}: stuck differs"
                );
            }
        }
    }
}

#[test]
fn integrated_coulomb_matches_the_closed_form() {
    // The `ou` process on a point support is a constant level, but goes
    // through the integrator: it must reproduce the closed-form step.
    let mut closed = params(0.3, 0.3, FrictionShape::Coulomb);
    closed.velocity_start = 1.0;
    closed.stiction = 1.2;
    let mut integrated = closed.clone();
    integrated.process = ProcessKind::Ou { tau: 0.1 };
    let (mut a, mut b) = (
        Plant::new(&closed).unwrap(),
        Plant::new(&integrated).unwrap(),
    );
    for (force, n) in [(-0.8, 700), (0.2, 300), (0.9, 500), (0.0, 2000)] {
        for _ in 0..n {
            a.step(force * FORCE_MAX, 1e-3).unwrap();
            b.step(force * FORCE_MAX, 1e-3).unwrap();
            assert!((a.position() - b.position()).abs() < 1e-9);
            assert!((a.velocity() - b.velocity()).abs() < 1e-9);
            assert_eq!(a.velocity() == 0.0, b.velocity() == 0.0);
        }
    }
    assert_eq!(a.stop_count(), b.stop_count());
}

#[test]
fn lagged_breakaway_and_slide_match_the_closed_form() {
    // T_a F' = F_in − F from F = 0, Coulomb at ν: breakaway when
    // F/force_max = s·ν, i.e. t_b = −T_a ln(1 − s ν / U), U = F_in/force_max;
    // then v = a[(U − ν)(t − t_b) − U T_a (e^{−t_b/T_a} − e^{−t/T_a})].
    let (nu, s, ta, big_u) = (0.3, 1.2, 0.05, 0.8);
    let mut p = params(nu, nu, FrictionShape::Coulomb);
    p.stiction = s;
    p.actuator_time_constant = ta;
    let tb = -ta * (1.0 - s * nu / big_u).ln();
    let v = |t: f64| {
        A_MAX * ((big_u - nu) * (t - tb) - big_u * ta * ((-tb / ta).exp() - (-t / ta).exp()))
    };
    let x = |t: f64| {
        let e = (-tb / ta).exp();
        A_MAX
            * ((big_u - nu) * (t - tb).powi(2) / 2.0
                - big_u * ta * (e * (t - tb) - ta * (e - (-t / ta).exp())))
    };
    for steps in [steps_of(1e-3, 0.3), steps_of(0.05, 0.3), uneven(0.3)] {
        let mut plant = Plant::new(&p).unwrap();
        for &h in &steps {
            plant.step(big_u * FORCE_MAX, h).unwrap();
            let t = plant.time();
            if t < tb {
                assert_eq!(plant.velocity(), 0.0);
                assert_eq!(plant.position(), 0.0);
            } else {
                assert!((plant.velocity() - v(t)).abs() < 1e-9, "t = {t}");
                assert!((plant.position() - x(t)).abs() < 1e-9, "t = {t}");
            }
        }
        let applied = big_u * FORCE_MAX * (1.0 - (-plant.time() / ta).exp());
        assert!((plant.applied_force() - applied).abs() < 1e-12);
    }
}

#[test]
fn ou_sliding_matches_quadrature_of_the_level() {
    // Coulomb, sliding forwards all the time (u = 0.9 > ν+): x2' = a(u − V(t)),
    // so x2(T) = v0 + a∫(u − V) and x1(T) = x0 + v0 T + a∫(T − t)(u − V(t)) dt.
    let mut p = params(0.1, 0.6, FrictionShape::Coulomb);
    p.process = ProcessKind::Ou { tau: 0.2 };
    p.velocity_start = 0.5;
    p.seed = 77;
    let mut plant = Plant::new(&p).unwrap();
    let realisation = plant.process().clone();
    let total = 1.3;
    run(&mut plant, 0.9 * FORCE_MAX, &uneven(total));
    let t_end = plant.time();
    // the grid of the process: smooth in between
    let grid: Vec<f64> = (1..)
        .map(|k| k as f64 * 0.2 / 32.0)
        .take_while(|&t| t < t_end)
        .collect();
    let mut v_int = 0.0;
    let mut x_int = 0.0;
    let mut a = 0.0;
    for &b in grid.iter().chain(std::iter::once(&t_end)) {
        let mut r1 = realisation.clone();
        let mut r2 = realisation.clone();
        v_int += q(|t| 0.9 - r1.level(t, 0.0), a, b, &[]);
        x_int += q(|t| (t_end - t) * (0.9 - r2.level(t, 0.0)), a, b, &[]);
        a = b;
    }
    let v_ref = 0.5 + A_MAX * v_int;
    let x_ref = 0.5 * t_end + A_MAX * x_int;
    assert!(
        (plant.velocity() - v_ref).abs() < 1e-8,
        "{} vs {v_ref}",
        plant.velocity()
    );
    assert!(
        (plant.position() - x_ref).abs() < 1e-8,
        "{} vs {x_ref}",
        plant.position()
    );
}

#[test]
fn ou_breakaway_happens_when_the_level_drops_below_the_force() {
    // At rest under |u| = 0.36 with s = 1.2: held while V(t) >= 0.3. The
    // breakaway time is the first t with V(t) < 0.3 on the realisation;
    // after it x2(t) = a∫_{t_b}^t (u − V) until the first stop.
    let mut p = params(0.2, 0.45, FrictionShape::Coulomb);
    p.process = ProcessKind::Ou { tau: 0.3 };
    p.stiction = 1.2;
    let u = 0.36;
    let mut tested = 0;
    for seed in 0..20 {
        p.seed = seed;
        let mut plant = Plant::new(&p).unwrap();
        let mut r = plant.process().clone();
        // the reference breakaway: scan V at 1e-5 s, then bisect
        let (mut tb, dt) = (None, 1e-5);
        let mut t = 0.0;
        while t < 2.0 {
            if 1.2 * r.level(t, 0.0) < u {
                let (mut lo, mut hi) = (t - dt, t);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if 1.2 * r.level(mid, 0.0) < u {
                        hi = mid
                    } else {
                        lo = mid
                    }
                }
                tb = Some(hi);
                break;
            }
            t += dt;
        }
        let Some(tb) = tb else { continue };
        if tb == 0.0 {
            continue;
        }
        tested += 1;
        // step in 1 ms: at rest up to t_b, moving right after it
        let mut t_prev = 0.0;
        loop {
            plant.step(u * FORCE_MAX, 1e-3).unwrap();
            let t = plant.time();
            if t < tb - 1e-9 {
                assert_eq!(
                    plant.velocity(),
                    0.0,
                    "seed {seed}: moved at {t} < t_b = {tb}"
                );
                assert_eq!(plant.position(), 0.0);
            } else if t_prev >= tb + 1e-9 {
                break;
            } else {
                // the step that contains t_b: reference by quadrature up to
                // the end of the step (V < u/s just after t_b keeps a > 0
                // for a while; 1 ms is well inside that on these seeds)
                let mut r1 = r.clone();
                let v_ref = A_MAX * q(|s| u - r1.level(s, 0.0), tb, t, &[]);
                if v_ref > 0.0 && plant.stop_count() == 0 {
                    assert!(
                        (plant.velocity() - v_ref).abs() < 1e-9,
                        "seed {seed}: v {} vs {v_ref}",
                        plant.velocity()
                    );
                }
            }
            t_prev = t;
        }
    }
    assert!(tested >= 5, "only {tested} seeds break away inside 2 s");
}

#[test]
fn position_field_sliding_obeys_the_energy_relation() {
    // Sliding forwards in the field V(x1): d(x2²/2)/dx1 = a(u − V(x1)), so
    // x2(T)² = v0² + 2a∫_{x0}^{x1(T)} (u − V(x)) dx whatever the time history.
    let mut p = params(0.1, 0.5, FrictionShape::Coulomb);
    p.process = ProcessKind::Position { ell: 0.2 };
    p.velocity_start = 0.3;
    p.position_start = -0.4;
    p.seed = 5;
    let u = 0.7;
    for steps in [steps_of(1e-3, 1.0), uneven(1.0)] {
        let mut plant = Plant::new(&p).unwrap();
        let mut r = plant.process().clone();
        run(&mut plant, u * FORCE_MAX, &steps);
        let e = 2.0 * A_MAX * q(|x| u - r.level(0.0, x), -0.4, plant.position(), &[]);
        let v_ref = (0.09 + e).sqrt();
        assert!(
            (plant.velocity() - v_ref).abs() < 1e-8,
            "{} vs {v_ref}",
            plant.velocity()
        );
    }
}
