//! Probe: the drive chain's compensation on the standard rest-to-rest moves.
use bench::contender::{Contender, Policy, TOLERANCE};
use bench::metrics::t_star;
use bench::scenario::{LevelSpec, Scenario};
use rand_core::{Rng, SeedableRng};
use rtoc::control::chain::{Chain, ChainParams};
use rtoc::control::controller::{Actuator, Inputs};
use rtoc::control::decision::Rule;
use rtoc::control::law::Structure;
use rtoc::friction::FrictionShape;

fn normal(rng: &mut impl Rng) -> f64 {
    let u1 = ((rng.next_u64() >> 11) as f64 + 0.5) * 2f64.powi(-53);
    let u2 = ((rng.next_u64() >> 11) as f64 + 0.5) * 2f64.powi(-53);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

fn main() {
    let args: Vec<f64> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap())
        .collect();
    // dead, lag_plant, lag_told, pos_noise, vel_noise, encoder, velocity_input, structure(0 bl,1 bb)
    let (dead, lag, lag_told, pn, vn, enc, vin, st) = (
        args[0],
        args[1],
        args[2],
        args[3],
        args[4],
        args[5],
        args[6] != 0.0,
        args[7],
    );
    let h = 1e-3;
    let structure = if st == 0.0 {
        Structure::BoundaryLayer
    } else {
        Structure::BangBang
    };
    let off = if st == 0.0 { 0.1 } else { 0.0 };
    let contender = Contender::closed(
        "c",
        structure,
        Actuator::Proportional,
        Rule::MinimaxNoOvershoot,
        off,
    );
    let mut ratios = vec![];
    let mut worst_sc = 0;
    let mut fails = 0;
    for &nu in &[0.2, 0.25, 0.3, 0.35, 0.4] {
        for &dist in &[0.2, 1.0, 3.0] {
            for &dir in &[1.0, -1.0] {
                let sc = Scenario {
                    group: "probe",
                    start: (0.0, 0.0),
                    target: (dir * dist, 0.0),
                    h,
                    level: LevelSpec::Constant(nu),
                    lag,
                    shape: FrictionShape::Coulomb,
                };
                let ts = t_star(&sc);
                let mut plant = sc.plant().unwrap();
                let Policy::Closed(mut closed) = contender.policy(&sc) else {
                    panic!()
                };
                let params = ChainParams {
                    dead_time: dead,
                    actuator_time_constant: lag_told,
                    position_noise: (pn * pn + enc * enc / 12.0).sqrt(),
                    velocity_noise: vn,
                    velocity_input: vin,
                };
                let mut chain = Chain::new(params, &closed).unwrap();
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(
                    (nu * 1000.0 + dist * 10.0 + dir) as u64,
                );
                let nd = (dead / h).round() as usize;
                let mut line = std::collections::VecDeque::from(vec![0.0; nd]);
                let n = ((4.0 * ts + 2.0) / h) as usize;
                let (mut settling, mut inside_prev, mut signs, mut last) = (None, false, 0, 0.0);
                let mut arrived = false;
                let mut overshoot: f64 = 0.0;
                for k in 0..=n {
                    let t = k as f64 * h;
                    let (x, v) = (plant.position(), plant.velocity());
                    let inside = (x - sc.target.0).abs() <= TOLERANCE.0 && v.abs() <= TOLERANCE.1;
                    if inside && !inside_prev {
                        settling = Some(t);
                    }
                    if !inside {
                        settling = None;
                    }
                    if inside {
                        arrived = true;
                    }
                    inside_prev = inside;
                    if !arrived {
                        overshoot = overshoot.max(dir * (x - sc.target.0));
                    }
                    if k == n {
                        break;
                    }
                    let mut xm = x + pn * normal(&mut rng);
                    if enc > 0.0 {
                        xm = (xm / enc).round() * enc;
                    }
                    let vm = v + vn * normal(&mut rng);
                    let inputs = Inputs {
                        position: xm,
                        velocity: vm,
                        target_position: sc.target.0,
                        target_velocity: 0.0,
                    };
                    let step = chain.evaluate(&closed, t, &inputs, Some(h)).unwrap();
                    chain.commit(&mut closed, t, &step);
                    let u = step.decision.u;
                    if std::env::var("TRACE").is_ok()
                        && nu == 0.3
                        && dist == 1.0
                        && dir == 1.0
                        && t > 1.9
                        && t < 2.8
                        && k % 5 == 0
                    {
                        println!(
                            "t {t:.3} x {:.5} v {:.5} u {u:.3} mode {:?} pred x {:.5} v {:.5} F {:.3} fed {:.5}",
                            x - 1.0,
                            v,
                            step.decision.mode,
                            step.predicted.x - 1.0,
                            step.predicted.v,
                            step.predicted.force,
                            step.decision.reached
                        );
                    }
                    if !arrived {
                        let s = if u > 1e-12 {
                            1.0
                        } else if u < -1e-12 {
                            -1.0
                        } else {
                            0.0
                        };
                        if s != 0.0 && last != 0.0 && s != last {
                            signs += 1;
                        }
                        if s != 0.0 {
                            last = s;
                        }
                    }
                    line.push_back(u);
                    let ua = line.pop_front().unwrap();
                    plant.step_to(ua, (k + 1) as f64 * h).unwrap();
                }
                match settling {
                    Some(t) => {
                        let r = t / ts;
                        if ratios.iter().all(|&q| q < r) {
                            worst_sc = ratios.len();
                        }
                        ratios.push(r);
                        if std::env::var("V").is_ok() || signs > 3 || overshoot > 1e-3 {
                            println!(
                                "nu {nu} d {dist} dir {dir}: T/T* {r:.4} signs {signs} overshoot {:.2} mm",
                                overshoot * 1e3
                            );
                        }
                    }
                    None => {
                        fails += 1;
                        println!(
                            "nu {nu} d {dist} dir {dir}: NOT SETTLED signs {signs} x {:.5} v {:.5}",
                            plant.position() - sc.target.0,
                            plant.velocity()
                        );
                    }
                }
            }
        }
    }
    let mean = ratios.iter().sum::<f64>() / ratios.len().max(1) as f64;
    let worst = ratios.iter().cloned().fold(0.0, f64::max);
    println!("mean {mean:.4} worst {worst:.4} (#{worst_sc}) failures {fails}");
}
