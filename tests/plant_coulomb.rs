//! Coulomb friction at a constant level against hand-computed kinematics
//! (docs/design.md section 1): closed forms, the end state within 1e-12 relative,
//! for h = 1e-3, h = 0.05 and an uneven step sequence.
//!
//! Every reference is `x = x0 + v0·t + a·t²/2`, `v = v0 + a·t` with the
//! acceleration of the phase written out by hand: `a = a_max·(u − ν·σ)`,
//! `a_max = force_max/mass = 5 N / 2 kg = 2.5 m/s²`, `ν = 0.3`, `s = 1.2`.

use rtoc::density::{Density, DensityKind, Support};
use rtoc::plant::{Plant, PlantParams};

const A_MAX: f64 = 2.5;
const FORCE_MAX: f64 = 5.0;
const NU: f64 = 0.3;
const S: f64 = 1.2;

fn plant(nu: f64, x0: f64, v0: f64) -> Plant {
    let density = Density::new(Support::new(nu, nu).unwrap(), DensityKind::Uniform).unwrap();
    let mut p = PlantParams::new(density);
    p.mass = 2.0;
    p.force_max = FORCE_MAX;
    p.stiction = S;
    p.position_start = x0;
    p.velocity_start = v0;
    Plant::new(&p).unwrap()
}

/// Steps of `h` up to `total` (the last one shortened).
fn even(h: f64, total: f64) -> Vec<f64> {
    let n = (total / h).round() as usize;
    vec![h; n]
}

/// A deterministic uneven sequence of steps summing to `total`: sizes from
/// 1e-5 to 0.09, in no particular order.
fn uneven(total: f64) -> Vec<f64> {
    let sizes: [f64; 8] = [0.0131, 0.00071, 0.0899, 0.002, 1e-5, 0.047, 0.0333, 0.0005];
    let mut steps = Vec::new();
    let mut t = 0.0;
    let mut i = 0;
    while t < total {
        let h = sizes[i % sizes.len()].min(total - t);
        if h < 1e-12 {
            break;
        }
        steps.push(h);
        t += h;
        i += 1;
    }
    steps
}

fn sequences(total: f64) -> Vec<(&'static str, Vec<f64>)> {
    vec![
        ("h = 1e-3", even(1e-3, total)),
        ("h = 0.05", even(0.05, total)),
        ("uneven", uneven(total)),
    ]
}

fn run(mut p: Plant, force: f64, steps: &[f64]) -> Plant {
    for &h in steps {
        p.step(force, h).unwrap();
    }
    p
}

fn close(x: f64, reference: f64, what: &str) {
    let err = (x - reference).abs();
    assert!(
        err <= 1e-12 * reference.abs().max(1e-3),
        "{what}: {x} vs {reference} (error {err:e})"
    );
}

#[test]
fn stuck_below_breakaway_does_not_move_a_bit() {
    // |u| = 0.35 <= s·ν = 0.36: held, though above the sliding friction ν.
    let x0 = 0.123_456_789_012_345_67;
    for (name, steps) in sequences(2.0) {
        for force in [0.35 * FORCE_MAX, -0.35 * FORCE_MAX, 0.0] {
            let p = run(plant(NU, x0, 0.0), force, &steps);
            assert_eq!(p.position().to_bits(), x0.to_bits(), "{name}");
            assert_eq!(p.velocity().to_bits(), 0.0f64.to_bits(), "{name}");
            let o = p.outputs(force);
            assert!(o.stuck && o.acceleration == 0.0 && o.friction_force == force);
        }
    }
}

#[test]
fn slides_from_rest_above_breakaway() {
    // u = 0.8 > 0.36: a = 2.5·(0.8 − 0.3) = 1.25 m/s² from t = 0.
    let (x0, a) = (-0.4, A_MAX * (0.8 - NU)); // 1.25 m/s²
    for (name, steps) in sequences(1.5) {
        let p = run(plant(NU, x0, 0.0), 0.8 * FORCE_MAX, &steps);
        let t = p.time();
        close(p.position(), x0 + 0.5 * a * t * t, name);
        close(p.velocity(), a * t, name);
        assert!((t - 1.5).abs() < 1e-12);
        // and the mirror image
        let q = run(plant(NU, x0, 0.0), -0.8 * FORCE_MAX, &steps);
        close(q.position(), x0 - 0.5 * a * t * t, name);
        close(q.velocity(), -a * t, name);
    }
}

#[test]
fn coasts_to_rest_then_stays_stuck() {
    // v0 = 1.5 m/s, u = 0.1 along the motion: a = 2.5·(0.1 − 0.3) = −0.5,
    // stop at t_s = 3 s after x0 + v0²/(2·0.5) = x0 + 2.25; then
    // |u| = 0.1 <= 0.36 holds it.
    let x0 = 0.7;
    for (name, steps) in sequences(4.0) {
        let p = run(plant(NU, x0, 1.5), 0.1 * FORCE_MAX, &steps);
        close(p.position(), x0 + 2.25, name);
        assert_eq!(p.velocity().to_bits(), 0.0f64.to_bits(), "{name}");
        assert_eq!(p.stop_count(), 1);
        // before the stop: still on the parabola
        let before: Vec<f64> = even(1e-3, 2.5);
        let q = run(plant(NU, x0, 1.5), 0.1 * FORCE_MAX, &before);
        let t = q.time();
        close(q.position(), x0 + 1.5 * t - 0.25 * t * t, "before the stop");
        close(q.velocity(), 1.5 - 0.5 * t, "before the stop");
    }
}

#[test]
fn reverses_through_zero_velocity_under_a_constant_force() {
    // v0 = 1 m/s against u = −0.8: a1 = 2.5·(−0.8 − 0.3) = −2.75 until the
    // stop at t_s = 1/2.75, x_s = x0 + 1/(2·2.75); |u| = 0.8 > 0.36 so it
    // slides back with a2 = 2.5·(−0.8 + 0.3) = −1.25.
    let x0 = 1.0;
    let (a1, a2) = (A_MAX * (-0.8 - NU), A_MAX * (-0.8 + NU)); // −2.75, −1.25
    let ts = -1.0 / a1;
    let xs = x0 - 1.0 / (2.0 * a1);
    for (name, steps) in sequences(2.0) {
        let p = run(plant(NU, x0, 1.0), -0.8 * FORCE_MAX, &steps);
        let r = p.time() - ts;
        close(p.position(), xs + 0.5 * a2 * r * r, name);
        close(p.velocity(), a2 * r, name);
        assert_eq!(p.stop_count(), 1, "{name}");
    }
    // the stop itself: at t_s the body is at x_s
    let p = run(plant(NU, x0, 1.0), -0.8 * FORCE_MAX, &[ts]);
    close(p.position(), xs, "at the stop");
    assert!(p.velocity().abs() < 1e-15);
}

#[test]
fn negative_level_breaks_away_under_any_force() {
    // ν = −0.2 <= 0: the holding threshold is 0. u = 0.01:
    // a = 2.5·(0.01 + 0.2) = 0.525 m/s²; with u = 0 it stays.
    for (name, steps) in sequences(1.0) {
        let p = run(plant(-0.2, 0.0, 0.0), 0.01 * FORCE_MAX, &steps);
        let t = p.time();
        close(p.position(), 0.5 * 0.525 * t * t, name);
        close(p.velocity(), 0.525 * t, name);
        let q = run(plant(-0.2, 0.0, 0.0), 0.0, &steps);
        assert_eq!(q.position(), 0.0);
        assert_eq!(q.velocity().to_bits(), 0.0f64.to_bits());
    }
}

#[test]
fn outputs_balance_forces() {
    let p = plant(NU, 0.0, 0.5);
    let o = p.outputs(0.2 * FORCE_MAX);
    // mass·a = applied − friction, friction = force_max·ν·sign(v)
    assert!((o.friction_force - FORCE_MAX * NU).abs() < 1e-15);
    assert!((2.0 * o.acceleration - (0.2 * FORCE_MAX - o.friction_force)).abs() < 1e-14);
    assert!(!o.stuck && o.nu == NU);
    // at rest and breaking away: the acceleration of the slide that starts
    let r = plant(NU, 0.0, 0.0).outputs(0.8 * FORCE_MAX);
    assert!(!r.stuck && (r.acceleration - A_MAX * (0.8 - NU)).abs() < 1e-15);
}
