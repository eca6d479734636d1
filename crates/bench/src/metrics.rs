//! One manoeuvre and what is measured on it.

use rtoc::control::oracle::{Mechanics, ShootingOptions, chain_bound, coulomb_constant, shoot};
use serde::Serialize;

use crate::contender::Contender;
use crate::scenario::{LevelSpec, Scenario};

/// What one manoeuvre gave.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    /// The time-optimal time `T*` of this realisation (s).
    pub t_star: f64,
    /// The physical bound `T_bound` of the plant's drive chain for this
    /// realisation (s): rest-to-rest moves at a constant level, Coulomb.
    pub t_bound: Option<f64>,
    /// The first time inside the tolerances (s), if any.
    pub arrival: Option<f64>,
    /// The time from which the state stays inside the tolerances until the
    /// end of the run (rest targets; the crossing time for moving targets).
    pub settling: Option<f64>,
    /// `true` if it is inside the tolerances at the end of the run.
    pub settled: bool,
    /// Largest excursion past the target position along the move (m).
    pub overshoot: f64,
    /// Sign changes of `u` up to arrival (or the end).
    pub sign_changes: u32,
    /// Total variation `Σ|u_k − u_{k−1}|` up to arrival (or the end).
    pub total_variation: f64,
}

impl Outcome {
    /// `T / T*` with `T` the settling time, if it settled.
    pub fn ratio(&self) -> Option<f64> {
        self.settling.map(|t| t / self.t_star)
    }

    /// `T / T_bound`, if it settled and the bound is known.
    pub fn bound_ratio(&self) -> Option<f64> {
        self.settling.zip(self.t_bound).map(|(t, b)| t / b)
    }
}

/// The physical bound `T_bound` of the scenario's realisation behind the
/// plant's dead time and lag (rest-to-rest, constant level, Coulomb).
pub fn t_bound(sc: &Scenario) -> Option<f64> {
    let LevelSpec::Constant(nu) = sc.level else {
        return None;
    };
    if sc.start.1 != 0.0 || sc.target.1 != 0.0 || !sc.shape.is_coulomb() {
        return None;
    }
    let mech = Mechanics {
        a_max: sc.a_max(),
        shape: sc.shape,
        stiction: 1.0,
    };
    chain_bound(&mech, nu, sc.lag, sc.dead_time, sc.target.0 - sc.start.0)
        .ok()
        .map(|b| b.t_bound)
}

/// The oracle's `T*` for the scenario's realisation.
pub fn t_star(sc: &Scenario) -> f64 {
    let mech = Mechanics {
        a_max: sc.a_max(),
        shape: sc.shape,
        stiction: 1.0,
    };
    match sc.level {
        LevelSpec::Constant(nu) if sc.shape.is_coulomb() => {
            coulomb_constant(&mech, nu, sc.start, sc.target)
                .expect("reachable")
                .t_arrival
        }
        LevelSpec::Constant(nu) => {
            shoot(
                &mech,
                &mut |_, _| nu,
                sc.start,
                sc.target,
                ShootingOptions::default(),
            )
            .expect("reachable")
            .t_arrival
        }
        _ => {
            let mut realisation = sc.plant().expect("valid plant").process().clone();
            shoot(
                &mech,
                &mut realisation,
                sc.start,
                sc.target,
                ShootingOptions::default(),
            )
            .expect("reachable")
            .t_arrival
        }
    }
}

/// Runs `contender` on `sc` (with the precomputed `t_star`).
pub fn run(contender: &Contender, sc: &Scenario, t_star: f64) -> Outcome {
    let mut plant = sc.plant().expect("valid plant");
    let mut policy = contender.policy(sc);
    let t_max = 4.0 * t_star + 2.0;
    let n = (t_max / sc.h).ceil() as usize;
    let dir = if sc.target.1 != 0.0 {
        sc.target.1.signum()
    } else {
        (sc.target.0 - sc.start.0).signum()
    };
    let mut out = Outcome {
        t_star,
        t_bound: t_bound(sc),
        arrival: None,
        settling: None,
        settled: false,
        overshoot: 0.0,
        sign_changes: 0,
        total_variation: 0.0,
    };
    let (mut last_u, mut last_sign) = (0.0, 0.0);
    let mut was_inside = false;
    for k in 0..=n {
        let t = k as f64 * sc.h;
        // the metrics see the true state, the controller the sensors'
        // readings (the true state itself with the sensors off)
        let x = (plant.position(), plant.velocity());
        let measured = plant.measured();
        let inside = (x.0 - sc.target.0).abs() <= sc.tolerance.0
            && (x.1 - sc.target.1).abs() <= sc.tolerance.1;
        if inside && !was_inside {
            out.settling = Some(t);
        }
        was_inside = inside;
        out.settled = inside;
        if out.arrival.is_none() {
            out.overshoot = out.overshoot.max(dir * (x.0 - sc.target.0));
            if inside {
                out.arrival = Some(t);
                if sc.target.1 != 0.0 {
                    break;
                }
            }
        }
        if k == n {
            break;
        }
        let u = policy.control(t, measured, sc.target, sc.h);
        if out.arrival.is_none() {
            out.total_variation += (u - last_u).abs();
            let sign = if u > 0.0 {
                1.0
            } else if u < 0.0 {
                -1.0
            } else {
                0.0
            };
            if sign != 0.0 && last_sign != 0.0 && sign != last_sign {
                out.sign_changes += 1;
            }
            if sign != 0.0 {
                last_sign = sign;
            }
            last_u = u;
        }
        plant
            .step_to(u * sc.force_max, (k + 1) as f64 * sc.h)
            .expect("plant step");
    }
    if !out.settled {
        out.settling = None;
    }
    out.overshoot = (out.overshoot - sc.tolerance.0).max(0.0);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::standard;

    /// The bang-bang/Bayes contender on the first rest-to-rest move.
    fn first() -> (Contender, Scenario) {
        let c = Contender::standard().remove(0);
        let sc = standard().remove(0);
        (c, sc)
    }

    #[test]
    fn the_controller_reads_the_sensors_and_the_metrics_the_truth() {
        let (c, sc) = first();
        let exact = run(&c, &sc, t_star(&sc));
        assert!(exact.settled);
        // an encoder far coarser than the position tolerance: the
        // controller sees the grid, so it controls differently, and the
        // metrics still judge the true state
        let coarse = Scenario {
            encoder_resolution: 0.05,
            ..sc.clone()
        };
        let o = run(&c, &coarse, t_star(&coarse));
        assert_ne!(o, exact);
        // the readings are on the 5 cm grid, the overshoot is not: it is
        // the true position's (an excursion of 1 mm + overshoot)
        let excursion = (o.overshoot + sc.tolerance.0) / 0.05;
        assert!(o.overshoot > 0.0 && (excursion - excursion.round()).abs() > 0.01);
        // the drive chain off: the same outcome, bit for bit
        let off = Scenario {
            dead_time: 0.0,
            encoder_resolution: 0.0,
            position_noise: 0.0,
            velocity_noise: 0.0,
            ..sc.clone()
        };
        assert_eq!(run(&c, &off, t_star(&off)), exact);
    }
}
