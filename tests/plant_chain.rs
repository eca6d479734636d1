//! The drive chain of the plant (docs/design.md section 1, "Dead time" and
//! "Sensors"): the dead time against the undelayed plant shifted in time
//! and against the closed form, its independence of the communication
//! steps, and the sensors' statistics, quantisation and reproducibility.

use rtoc::density::{Density, DensityKind, Support};
use rtoc::friction::FrictionShape;
use rtoc::plant::{Plant, PlantParams, ProcessKind};

/// The force signal is constant on cells of this length (s).
const CELL: f64 = 0.01;

fn params(nu_min: f64, nu_max: f64) -> PlantParams {
    let d = Density::new(Support::new(nu_min, nu_max).unwrap(), DensityKind::Uniform).unwrap();
    PlantParams::new(d)
}

/// The force of cell `j`: pushes both ways, below and above the holding
/// threshold of a level of 0.3, so the body slides, stops, sticks and reverses.
fn cell_force(j: usize) -> f64 {
    0.95 * (0.9 * j as f64).sin() + 0.1
}

/// The communication points of a master stepping by `h` that never steps
/// over a cell boundary: `(t, cell)` pairs up to `cells` cells; the cell
/// boundaries are computed as `j·CELL` whatever `h` is.
fn points(h: f64, cells: usize) -> Vec<(f64, usize)> {
    let mut v = Vec::new();
    for j in 0..cells {
        let start = j as f64 * CELL;
        let end = (j + 1) as f64 * CELL;
        let mut i = 0;
        loop {
            let t = start + i as f64 * h;
            // no step shorter than a nanosecond before the boundary
            if t >= end - 1e-9 {
                break;
            }
            v.push((t, j));
            i += 1;
        }
    }
    v.push((cells as f64 * CELL, cells));
    v
}

/// Runs `plant` through `points` with the cell forces held.
fn drive(plant: &mut Plant, points: &[(f64, usize)]) {
    for w in points.windows(2) {
        let ((_, j), (t1, _)) = (w[0], w[1]);
        plant.step_to(cell_force(j), t1).unwrap();
    }
}

#[test]
fn a_force_step_through_a_dead_time_is_the_closed_form_shifted() {
    // u = 0.8 from t = 0 against Coulomb friction 0.3: at rest until T_d,
    // then x = a (u − ν) (t − T_d)² / 2, exactly, with the breakpoint
    // inside a step of 1 ms
    let mut p = params(0.3, 0.3);
    p.mass = 2.0;
    p.force_max = 3.0;
    p.dead_time = 0.0123;
    let a = 1.5 * (0.8 - 0.3);
    let mut plant = Plant::new(&p).unwrap();
    for k in 0..200 {
        let t = k as f64 * 1e-3;
        let out = plant.outputs(2.4);
        let s = (t - p.dead_time).max(0.0);
        assert!((out.position - 0.5 * a * s * s).abs() < 1e-15, "t = {t}");
        assert!((out.velocity - a * s).abs() < 1e-14, "t = {t}");
        // before the input arrives the body is held and the force does
        // not feed through
        if t < p.dead_time {
            assert!(out.stuck && out.acceleration == 0.0, "t = {t}");
        } else {
            assert!((out.acceleration - a).abs() < 1e-15, "t = {t}");
        }
        plant.step_to(2.4, (k + 1) as f64 * 1e-3).unwrap();
    }
}

#[test]
fn a_dead_time_shifts_the_undelayed_plant() {
    // Coulomb friction at a constant level: the delayed plant at t is the
    // undelayed one at t − T_d (the undelayed one is stepped to exactly
    // those times, with the same force signal)
    let dead_time = 0.0137;
    let cells = 60;
    let mut p = params(0.3, 0.3);
    let mut plain = Plant::new(&p).unwrap();
    p.dead_time = dead_time;
    let mut delayed = Plant::new(&p).unwrap();
    let h = 1e-3;
    // the undelayed plant's points: cell boundaries and t_k − T_d
    let mut shifted: Vec<(f64, usize)> = (0..=cells).map(|j| (j as f64 * CELL, j)).collect();
    let n = (cells as f64 * CELL / h).round() as usize;
    for k in 0..=n {
        let t = k as f64 * h - dead_time;
        if t > 0.0 && t < cells as f64 * CELL {
            shifted.push((t, (t / CELL).floor() as usize));
        }
    }
    shifted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut moved = false;
    let mut next = 1;
    for k in 0..n {
        let t = k as f64 * h;
        let j = ((t + 1e-12) / CELL).floor() as usize;
        delayed.step_to(cell_force(j), (k + 1) as f64 * h).unwrap();
        let target = (k + 1) as f64 * h - dead_time;
        if target <= 0.0 {
            assert_eq!((delayed.position(), delayed.velocity()), (0.0, 0.0));
            continue;
        }
        while next < shifted.len() && shifted[next].0 <= target {
            plain
                .step_to(cell_force(shifted[next - 1].1), shifted[next].0)
                .unwrap();
            next += 1;
        }
        assert_eq!(plain.time(), target);
        let (dx, dv) = (
            delayed.position() - plain.position(),
            delayed.velocity() - plain.velocity(),
        );
        assert!(dx.abs() < 1e-12 && dv.abs() < 1e-12, "t = {t}: {dx}, {dv}");
        moved |= plain.velocity() != 0.0;
    }
    assert!(moved && plain.stop_count() >= 2, "a real motion");
}

/// The end state of the cell signal communicated at `h`.
fn end_state(p: &PlantParams, h: f64, cells: usize) -> (f64, f64, u64) {
    let mut plant = Plant::new(p).unwrap();
    drive(&mut plant, &points(h, cells));
    (plant.position(), plant.velocity(), plant.stop_count())
}

fn assert_step_size_independent(label: &str, p: &PlantParams, tol: f64) {
    let cells = 50;
    let reference = end_state(p, CELL, cells);
    assert!(reference.2 >= 2, "{label}: stops and reversals on the way");
    for h in [1e-3, 2.5e-3, 0.37e-3] {
        let (x1, x2, stops) = end_state(p, h, cells);
        assert!(
            (x1 - reference.0).abs() <= tol && (x2 - reference.1).abs() <= tol,
            "{label}, h = {h}: ({x1}, {x2}) against ({}, {})",
            reference.0,
            reference.1
        );
        assert_eq!(stops, reference.2, "{label}, h = {h}");
    }
}

#[test]
fn the_dead_time_does_not_depend_on_the_communication_steps() {
    // Coulomb at a constant level: the closed form on every piece, exact
    // up to rounding
    for dead_time in [0.0073, CELL, 0.0251] {
        let mut p = params(0.3, 0.3);
        p.dead_time = dead_time;
        assert_step_size_independent(&format!("Coulomb, T_d = {dead_time}"), &p, 1e-12);
    }
    // with the lag the integrator runs, at its tolerance
    let mut p = params(0.3, 0.3);
    p.dead_time = 0.0073;
    p.actuator_time_constant = 0.02;
    p.tolerance = 1e-10;
    assert_step_size_independent("Coulomb, lag 20 ms, T_d = 7.3 ms", &p, 1e-8);
    // and with a Stribeck shape and an ou level
    let mut p = params(0.2, 0.4);
    p.friction = FrictionShape::stribeck(0.5, 0.05, 2.0).unwrap();
    p.process = ProcessKind::Ou { tau: 0.05 };
    p.seed = 9;
    p.dead_time = 0.0123;
    p.actuator_time_constant = 0.005;
    p.tolerance = 1e-10;
    assert_step_size_independent("Stribeck, ou, lag 5 ms, T_d = 12.3 ms", &p, 1e-8);
}

#[test]
fn the_lag_runs_on_the_delayed_input() {
    // u = 0.8 through T_d and T_a against ν = 0.3: the applied force is
    // 0.8 (1 − exp(−(t − T_d)/T_a)) after T_d; the body breaks away when
    // it reaches 0.3 (stiction 1)
    let mut p = params(0.3, 0.3);
    p.dead_time = 0.004;
    p.actuator_time_constant = 0.01;
    let mut plant = Plant::new(&p).unwrap();
    for k in 1..=40 {
        plant.step_to(0.8, k as f64 * 1e-3).unwrap();
        let s = (plant.time() - p.dead_time).max(0.0);
        let expected = 0.8 * (1.0 - (-s / 0.01).exp());
        assert!((plant.applied_force() - expected).abs() < 1e-14);
        let breakaway = p.dead_time - 0.01 * (1.0f64 - 0.3 / 0.8).ln();
        assert_eq!(plant.velocity() > 0.0, plant.time() > breakaway + 1e-9);
    }
}

#[test]
fn dead_time_and_sensors_are_validated_with_names() {
    type Edit = fn(&mut PlantParams, f64);
    let cases: &[(&str, Edit, &[f64], &str)] = &[
        (
            "dead_time",
            |p, v| p.dead_time = v,
            &[-1e-3, 1.0 + 1e-9, 5.0, f64::NAN, f64::INFINITY],
            "0 <= dead_time <= 1",
        ),
        (
            "encoder_resolution",
            |p, v| p.encoder_resolution = v,
            &[-1e-6, f64::NAN, f64::INFINITY],
            "0 <= encoder_resolution < inf",
        ),
        (
            "position_noise",
            |p, v| p.position_noise = v,
            &[-1.0, f64::NAN, f64::INFINITY],
            "0 <= position_noise < inf",
        ),
        (
            "velocity_noise",
            |p, v| p.velocity_noise = v,
            &[-1.0, f64::NAN, f64::NEG_INFINITY],
            "0 <= velocity_noise < inf",
        ),
    ];
    for (name, edit, values, allowed) in cases {
        for &v in *values {
            let mut p = params(0.2, 0.4);
            edit(&mut p, v);
            let e = Plant::new(&p).unwrap_err();
            assert_eq!(e.name, *name, "{name} = {v}");
            assert!(e.to_string().contains(allowed), "{e}");
        }
    }
    let mut p = params(0.2, 0.4);
    p.dead_time = 1.0;
    assert!(Plant::new(&p).is_ok(), "the limit itself is allowed");
}

#[test]
fn the_queue_keeps_only_the_inputs_still_on_their_way() {
    // 10 ms at 1 ms steps with a new force every step: about 11 entries
    let mut p = params(0.3, 0.3);
    p.dead_time = 0.01;
    let mut plant = Plant::new(&p).unwrap();
    for k in 0..5000 {
        let f = if k % 2 == 0 { 0.9 } else { -0.7 } * (1.0 + k as f64 * 1e-4);
        plant.step_to(f, (k + 1) as f64 * 1e-3).unwrap();
    }
    let bytes = postcard::to_allocvec(&plant.memory()).unwrap();
    assert!(
        bytes.len() < 11 * 16 + 100,
        "{} bytes of memory",
        bytes.len()
    );
    // a constant input is one entry
    let mut held = Plant::new(&p).unwrap();
    for k in 0..5000 {
        held.step_to(0.9, (k + 1) as f64 * 1e-3).unwrap();
    }
    assert!(postcard::to_allocvec(&held.memory()).unwrap().len() < 80);
}

#[test]
fn a_refused_step_leaves_the_dead_time_alone_and_a_restored_plant_continues() {
    let mut p = params(0.2, 0.4);
    p.process = ProcessKind::Ou { tau: 0.1 };
    p.dead_time = 0.005;
    p.position_noise = 1e-4;
    p.velocity_noise = 1e-3;
    p.encoder_resolution = 1e-5;
    let mut a = Plant::new(&p).unwrap();
    for k in 0..20 {
        a.step_to(0.9 - 0.1 * k as f64, (k + 1) as f64 * 1e-3)
            .unwrap();
    }
    let saved = a.memory();
    assert!(a.step_to(f64::NAN, 0.021).is_err());
    assert_eq!(a.memory(), saved);
    let mut b = Plant::new(&p).unwrap();
    b.restore(saved);
    for k in 20..60 {
        let f = 0.9 - 0.05 * k as f64;
        a.step_to(f, (k + 1) as f64 * 1e-3).unwrap();
        b.step_to(f, (k + 1) as f64 * 1e-3).unwrap();
        assert_eq!(a.outputs(f), b.outputs(f));
    }
}

/// The readings minus the truth at `n` communication points of a body
/// held at rest (stuck: the truth is constant).
fn noise_samples(p: &PlantParams, n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut plant = Plant::new(p).unwrap();
    let (mut ex, mut ev) = (Vec::new(), Vec::new());
    for k in 0..n {
        let out = plant.outputs(0.0);
        ex.push(out.measured_position - out.position);
        ev.push(out.measured_velocity - out.velocity);
        plant.step_to(0.0, (k + 1) as f64 * 1e-3).unwrap();
    }
    (ex, ev)
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn std(x: &[f64]) -> f64 {
    let m = mean(x);
    (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
}

fn correlation(x: &[f64], y: &[f64]) -> f64 {
    let (mx, my) = (mean(x), mean(y));
    let c: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    let sy: f64 = y.iter().map(|b| (b - my).powi(2)).sum();
    c / (sx * sy).sqrt()
}

#[test]
fn the_sensor_noise_is_white_with_the_declared_deviations() {
    let n = 20_000;
    let mut p = params(0.2, 0.4);
    p.position_start = 0.4;
    p.position_noise = 2e-4;
    p.velocity_noise = 3e-3;
    for seed in [1, 2, 77] {
        p.seed = seed;
        let (ex, ev) = noise_samples(&p, n);
        let root_n = (n as f64).sqrt();
        // 4.5 standard errors: a wrong value fails, a right one fails once
        // in about 150000 runs
        for (e, sigma, name) in [(&ex, 2e-4, "position"), (&ev, 3e-3, "velocity")] {
            assert!(
                mean(e).abs() < 4.5 * sigma / root_n,
                "{name} mean, seed {seed}"
            );
            let rel = std(e) / sigma - 1.0;
            assert!(
                rel.abs() < 4.5 / (2.0 * n as f64).sqrt(),
                "{name} std {rel}, seed {seed}"
            );
            let lag1 = correlation(&e[..n - 1], &e[1..]);
            assert!(
                lag1.abs() < 4.5 / root_n,
                "{name} lag-1 {lag1}, seed {seed}"
            );
            // Gaussian: about 95.45 % within two deviations
            let inside = e.iter().filter(|v| v.abs() < 2.0 * sigma).count() as f64 / n as f64;
            let se = (0.9545f64 * 0.0455 / n as f64).sqrt();
            assert!(
                (inside - 0.9545).abs() < 4.5 * se,
                "{name} within 2 sigma {inside}"
            );
        }
        let cross = correlation(&ex, &ev);
        assert!(
            cross.abs() < 4.5 / root_n,
            "position and velocity noise independent"
        );
    }
}

#[test]
fn the_encoder_quantises_to_the_nearest_multiple() {
    let r = 1e-3;
    let mut p = params(0.3, 0.3);
    p.encoder_resolution = r;
    p.velocity_start = 0.77;
    let mut plant = Plant::new(&p).unwrap();
    let mut seen = std::collections::BTreeSet::new();
    for k in 0..2000 {
        let out = plant.outputs(0.0);
        let steps = out.measured_position / r;
        assert!((steps - steps.round()).abs() < 1e-9, "a multiple of r");
        assert!((out.measured_position - out.position).abs() <= 0.5 * r * (1.0 + 1e-9));
        assert_eq!(out.measured_velocity, out.velocity, "no velocity noise");
        seen.insert(steps.round() as i64);
        plant.step_to(0.0, (k + 1) as f64 * 1e-3).unwrap();
    }
    // the body coasts 0.77²/(2·0.3) ≈ 0.99 m: every millimetre shows
    assert!(seen.len() > 900, "{} distinct readings", seen.len());
    // with noise too the readings stay on the grid
    p.position_noise = 3e-3;
    let mut plant = Plant::new(&p).unwrap();
    for k in 0..500 {
        let m = plant.outputs(0.0).measured_position / r;
        assert!((m - m.round()).abs() < 1e-9);
        plant.step_to(0.0, (k + 1) as f64 * 1e-3).unwrap();
    }
}

/// `(measured_position, measured_velocity, position, velocity, nu)` along
/// a run with the cell forces communicated at 1 ms.
fn trace(p: &PlantParams) -> Vec<[f64; 5]> {
    let mut plant = Plant::new(p).unwrap();
    let pts = points(1e-3, 30);
    let mut v = Vec::new();
    for w in pts.windows(2) {
        let ((_, j), (t1, _)) = (w[0], w[1]);
        let f = cell_force(j);
        let out = plant.outputs(f);
        // reading again at the same point gives the same values
        assert_eq!(plant.outputs(f), out);
        assert_eq!(
            plant.measured(),
            (out.measured_position, out.measured_velocity)
        );
        v.push([
            out.measured_position,
            out.measured_velocity,
            out.position,
            out.velocity,
            out.nu,
        ]);
        plant.step_to(f, t1).unwrap();
    }
    v
}

#[test]
fn readings_are_reproducible_and_leave_the_friction_realisation_alone() {
    let mut p = params(0.2, 0.4);
    p.process = ProcessKind::Ou { tau: 0.05 };
    p.seed = 5;
    let exact = trace(&p);
    // exact sensors read the true state, bit for bit
    for r in &exact {
        assert_eq!(r[0].to_bits(), r[2].to_bits());
        assert_eq!(r[1].to_bits(), r[3].to_bits());
    }
    p.position_noise = 1e-3;
    p.velocity_noise = 1e-2;
    p.encoder_resolution = 1e-4;
    let noisy = trace(&p);
    assert_eq!(noisy, trace(&p), "the same seed reads the same values");
    for (a, b) in exact.iter().zip(&noisy) {
        assert_eq!(a[2..], b[2..], "the true state and the level do not change");
    }
    assert!(
        exact
            .iter()
            .zip(&noisy)
            .all(|(a, b)| a[0] != b[0] || a[1] != b[1])
    );
    p.seed = 6;
    let other = trace(&p);
    assert_ne!(
        other[10][..2],
        noisy[10][..2],
        "another seed reads other noise"
    );
}

#[test]
fn a_plant_without_the_chain_is_the_plant_bit_for_bit() {
    // The end states and a hash of every output along 700 steps of 0.37 ms,
    // recorded with the plant before it had a dead time and sensors:
    // Coulomb at a constant level (closed form), Stribeck with an ou level
    // and a lag, Coulomb with a position level (the integrator).
    let golden: [(u64, u64, u64, u64); 3] = [
        (
            0x3f6cbae4ef2c50a5,
            0x3fa28adada5ef2a0,
            2,
            0x24e3f37678b0fcd2,
        ),
        (
            0x3f704156fb97c69f,
            0x3fa4e93b63210e3f,
            2,
            0xecd0d688cd64f394,
        ),
        (
            0x3f66cd20665f69bb,
            0x3fa06117b20167fa,
            2,
            0x3816f2d65541ec36,
        ),
    ];
    for (case, expected) in golden.iter().enumerate() {
        let mut p = if case == 0 {
            params(0.3, 0.3)
        } else {
            params(0.2, 0.4)
        };
        if case == 1 {
            p.friction = FrictionShape::stribeck(0.5, 0.05, 2.0).unwrap();
            p.process = ProcessKind::Ou { tau: 0.05 };
            p.actuator_time_constant = 0.003;
            p.seed = 4;
        }
        if case == 2 {
            p.process = ProcessKind::Position { ell: 0.05 };
            p.seed = 8;
        }
        let mut plant = Plant::new(&p).unwrap();
        let mut hash = 0u64;
        for k in 0..700u32 {
            let f = 0.95 * (0.013 * f64::from(k)).sin() + 0.1;
            let o = plant.outputs(f);
            assert_eq!(o.measured_position.to_bits(), o.position.to_bits());
            assert_eq!(o.measured_velocity.to_bits(), o.velocity.to_bits());
            hash = hash.rotate_left(7)
                ^ o.position.to_bits()
                ^ o.velocity.to_bits().rotate_left(3)
                ^ o.acceleration.to_bits().rotate_left(11);
            plant.step_to(f, f64::from(k + 1) * 0.37e-3).unwrap();
        }
        let got = (
            plant.position().to_bits(),
            plant.velocity().to_bits(),
            plant.stop_count(),
            hash,
        );
        assert_eq!(got, *expected, "case {case}");
    }
}

/// A dead time of whole communication steps puts each breakpoint of the
/// delayed input at the end of a later step, up to rounding: the integrated
/// shapes step across it (no piece of 1e-20 s), at the dead times where
/// rounding lands just before the step's end and just after.
#[test]
fn a_dead_time_of_whole_steps_with_an_integrated_shape() {
    for shape in [
        FrictionShape::stribeck(0.5, 0.05, 2.0).unwrap(),
        FrictionShape::coulomb_viscous(0.3, 2.0).unwrap(),
    ] {
        for dead_time in [0.01, 0.014, 0.019, 0.003, 0.007] {
            let mut p = params(0.2, 0.2);
            p.friction = shape;
            p.dead_time = dead_time;
            let mut plant = Plant::new(&p).unwrap();
            // the times as a master sums them, and as it multiplies them
            let mut t = 0.0;
            for k in 0..200 {
                let force = if k < 120 { 1.0 } else { -1.0 };
                t += 1e-3;
                plant
                    .step_to(force, t)
                    .unwrap_or_else(|e| panic!("{shape:?}, d = {dead_time}, step {k}: {e}"));
            }
            let mut q = Plant::new(&p).unwrap();
            for k in 0..200 {
                let force = if k < 120 { 1.0 } else { -1.0 };
                q.step_to(force, (k + 1) as f64 * 1e-3)
                    .unwrap_or_else(|e| panic!("{shape:?}, d = {dead_time}, step {k}: {e}"));
            }
            assert!(plant.velocity() > 0.0);
        }
    }
}
