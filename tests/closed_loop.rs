//! Sampled closed loops of the controller with the plant: the law is
//! evaluated every `h`, its output held, the plant advanced exactly;
//! results are checked against the Theorem 8 oracle and against the
//! paper's stated behaviours.

use rtoc::control::controller::{Actuator, ClosedLoop, ControllerParams, Inputs};
use rtoc::control::law::{LawParams, Structure, VelocityLimit};
use rtoc::control::oracle::{Mechanics, coulomb_constant};
use rtoc::density::{Density, DensityKind, Support};
use rtoc::friction::FrictionShape;
use rtoc::plant::{Plant, PlantParams};

/// One closed-loop run.
#[derive(Debug)]
struct Run {
    /// First communication time at which the controller reports `reached`.
    arrival: Option<f64>,
    /// Largest excursion past the target position, along the direction of
    /// the move (m); 0 if it never passes.
    overshoot: f64,
    /// Sign changes of u up to arrival.
    switches: u64,
    /// Steps with 0 < |u| < 1 before arrival.
    fractional_steps: usize,
    /// Largest |velocity| seen.
    max_speed: f64,
    /// |position − target| and |velocity − target_velocity| at the end.
    final_error: (f64, f64),
    /// `true` if the state left the tolerances after arrival.
    left_after_arrival: bool,
}

struct Setup {
    structure: Structure,
    actuator: Actuator,
    shape: FrictionShape,
    mass: f64,
    force_max: f64,
    support: (f64, f64),
    nu_hat: f64,
    offset: f64,
    limit: Option<VelocityLimit>,
    tol: (f64, f64),
}

impl Setup {
    fn new(nu_hat: f64) -> Self {
        Self {
            structure: Structure::BangBang,
            actuator: Actuator::Proportional,
            shape: FrictionShape::Coulomb,
            mass: 1.0,
            force_max: 1.0,
            support: (0.1, 0.5),
            nu_hat,
            offset: 0.1,
            limit: None,
            tol: (1e-3, 1e-3),
        }
    }

    fn controller(&self) -> ClosedLoop {
        ClosedLoop::new(ControllerParams {
            law: LawParams {
                structure: self.structure,
                shape: self.shape,
                a_max: self.force_max / self.mass,
                support: Support::new(self.support.0, self.support.1).unwrap(),
                nu_hat: self.nu_hat,
                nu_tilde_offset: self.offset,
                velocity_limit: self.limit,
            },
            actuator: self.actuator,
            position_tolerance: self.tol.0,
            velocity_tolerance: self.tol.1,
        })
        .unwrap()
    }

    fn plant(&self, nu: f64, start: (f64, f64)) -> Plant {
        let density = Density::new(Support::new(nu, nu).unwrap(), DensityKind::Uniform).unwrap();
        let mut p = PlantParams::new(density);
        p.mass = self.mass;
        p.force_max = self.force_max;
        p.friction = self.shape;
        p.position_start = start.0;
        p.velocity_start = start.1;
        p.tolerance = 1e-12;
        Plant::new(&p).unwrap()
    }

    fn run(&self, nu: f64, start: (f64, f64), target: (f64, f64), h: f64, t_max: f64) -> Run {
        let mut ctrl = self.controller();
        let mut plant = self.plant(nu, start);
        let dir = (target.0 - start.0).signum();
        let mut run = Run {
            arrival: None,
            overshoot: 0.0,
            switches: 0,
            fractional_steps: 0,
            max_speed: 0.0,
            final_error: (0.0, 0.0),
            left_after_arrival: false,
        };
        let n = (t_max / h).round() as usize;
        for k in 0..=n {
            let t = k as f64 * h;
            let inputs = Inputs {
                position: plant.position(),
                velocity: plant.velocity(),
                target_position: target.0 + target.1 * t * 0.0,
                target_velocity: target.1,
            };
            let d = ctrl.evaluate(t, &inputs, Some(h)).unwrap();
            assert!(d.u.abs() <= 1.0, "|u| > 1 at t = {t}: {}", d.u);
            let in_box = (inputs.position - target.0).abs() <= self.tol.0
                && (inputs.velocity - target.1).abs() <= self.tol.1;
            if run.arrival.is_none() {
                if d.reached {
                    run.arrival = Some(t);
                    run.switches = d.switch_count;
                } else if d.u.abs() > 0.0 && d.u.abs() < 1.0 - 1e-12 {
                    run.fractional_steps += 1;
                }
                run.overshoot = run.overshoot.max(dir * (inputs.position - target.0));
            } else if target.1 == 0.0 && !in_box {
                run.left_after_arrival = true;
            }
            run.max_speed = run.max_speed.max(inputs.velocity.abs());
            run.final_error = (
                (inputs.position - target.0).abs(),
                (inputs.velocity - target.1).abs(),
            );
            if target.1 != 0.0 && run.arrival.is_some() {
                break;
            }
            ctrl.commit(t, &inputs, &d);
            plant.step(d.u * self.force_max, h).unwrap();
        }
        run
    }
}

fn oracle_time(s: &Setup, nu: f64, start: (f64, f64), target: (f64, f64)) -> f64 {
    let mech = Mechanics {
        a_max: s.force_max / s.mass,
        shape: s.shape,
        stiction: 1.0,
    };
    coulomb_constant(&mech, nu, start, target)
        .unwrap()
        .t_arrival
}

#[test]
fn known_level_is_time_optimal_at_one_millisecond() {
    let h = 1e-3;
    let starts = [
        ((0.0, 0.0), (1.0, 0.0)),
        ((0.0, 0.0), (-1.0, 0.0)),
        ((0.0, 0.5), (1.0, 0.0)),  // moving towards the target
        ((0.0, -0.5), (1.0, 0.0)), // moving away from it
        ((2.0, 1.0), (0.0, 0.0)),  // too fast: overshoot is unavoidable
        ((-0.3, 0.0), (0.2, 0.0)),
    ];
    for (mass, force_max) in [(1.0, 1.0), (2.5, 10.0), (0.5, 0.2)] {
        for nu in [0.0, 0.2, 0.45] {
            let mut s = Setup::new(nu);
            s.mass = mass;
            s.force_max = force_max;
            s.support = (0.0, 0.5);
            for (start, target) in starts {
                let t_star = oracle_time(&s, nu, start, target);
                let r = s.run(nu, start, target, h, 3.0 * t_star + 1.0);
                let t = r.arrival.unwrap_or_else(|| {
                    panic!("no arrival: m={mass} F={force_max} nu={nu} {start:?}: {r:?}")
                });
                assert!(
                    (t - t_star).abs() <= 0.005 * t_star + 3.0 * h,
                    "m={mass} F={force_max} nu={nu} {start:?}->{target:?}: T = {t}, T* = {t_star}"
                );
                assert!(
                    !r.left_after_arrival,
                    "drifted out of the target: nu={nu} {start:?} {r:?}"
                );
                assert!(
                    r.final_error.0 <= s.tol.0 && r.final_error.1 <= s.tol.1,
                    "{r:?}"
                );
                if nu > 0.0 {
                    // held by stiction: at rest exactly, u = 0
                    assert_eq!(r.final_error.1, 0.0, "not at rest: nu={nu} {start:?} {r:?}");
                }
            }
        }
    }
}

#[test]
fn frictionless_target_is_held_without_limit_cycle() {
    let h = 1e-3;
    let s = Setup {
        support: (0.0, 0.0),
        ..Setup::new(0.0)
    };
    let r = s.run(0.0, (0.0, 0.0), (1.0, 0.0), h, 10.0);
    assert!(r.arrival.is_some(), "{r:?}");
    assert!(!r.left_after_arrival, "{r:?}");
    assert_eq!(r.final_error.1, 0.0, "velocity not nulled: {r:?}");
    assert!(r.switches <= 1, "{r:?}");
}

#[test]
fn on_off_estimate_too_high_overshoots_but_arrives() {
    // Fig. 4: ν̂ > ν
    let mut s = Setup::new(0.45);
    s.actuator = Actuator::OnOff;
    s.tol = (2e-3, 2e-3);
    let r = s.run(0.15, (0.0, 0.0), (1.0, 0.0), 1e-3, 30.0);
    assert!(r.arrival.is_some(), "{r:?}");
    assert!(r.overshoot > 0.01, "no overshoot: {r:?}");
}

#[test]
fn on_off_estimate_too_low_slides_without_overshoot() {
    // Fig. 5: ν̂ < ν — chattering along the curve, many sign changes
    let mut s = Setup::new(0.15);
    s.actuator = Actuator::OnOff;
    s.tol = (2e-3, 2e-3);
    let r = s.run(0.45, (0.0, 0.0), (1.0, 0.0), 1e-3, 30.0);
    assert!(r.arrival.is_some(), "{r:?}");
    assert!(r.overshoot <= s.tol.0, "overshoot {r:?}");
    assert!(r.switches >= 20, "no chattering: {r:?}");
}

#[test]
fn proportional_sliding_is_a_fractional_control() {
    let s = Setup::new(0.15);
    let r = s.run(0.45, (0.0, 0.0), (1.0, 0.0), 1e-3, 30.0);
    assert!(r.arrival.is_some(), "{r:?}");
    assert!(r.overshoot <= s.tol.0, "{r:?}");
    assert!(r.switches <= 2, "chattering: {r:?}");
    assert!(r.fractional_steps >= 100, "{r:?}");
}

#[test]
fn boundary_layer_with_minimax_never_overshoots() {
    for nu in [0.1, 0.2, 0.3, 0.4, 0.5] {
        for (start, target) in [
            ((0.0, 0.0), (1.0, 0.0)),
            ((0.0, 0.0), (-0.3, 0.0)),
            ((0.0, 0.4), (1.0, 0.0)),
        ] {
            let mut s = Setup::new(0.1);
            s.structure = Structure::BoundaryLayer;
            s.offset = 0.1;
            let r = s.run(nu, start, target, 1e-3, 30.0);
            assert!(r.arrival.is_some(), "nu={nu}: {r:?}");
            assert!(r.overshoot <= s.tol.0, "nu={nu}: {r:?}");
            assert!(r.switches <= 2, "nu={nu}: {r:?}");
        }
    }
}

#[test]
fn velocity_limit_is_held_within_one_step() {
    let h = 1e-3;
    for structure in [
        Structure::BangBang,
        Structure::BoundaryLayer,
        Structure::Continuous,
    ] {
        let mut s = Setup::new(0.3);
        s.structure = structure;
        s.limit = VelocityLimit::from_parameters(0.4, 0.0).unwrap();
        let r = s.run(0.3, (0.0, 0.0), (2.0, 0.0), h, 30.0);
        assert!(r.arrival.is_some(), "{structure:?}: {r:?}");
        let a = s.force_max / s.mass;
        assert!(r.max_speed <= 0.4 + a * h, "{structure:?}: {r:?}");
    }
}

#[test]
fn moving_target_is_passed_at_its_speed() {
    for w in [0.3, -0.3] {
        // a known level: ν̂1 = ν− and ν̂2 = ν+ coincide with ν
        let s = Setup {
            support: (0.3, 0.3),
            ..Setup::new(0.3)
        };
        let target = (1.0, w);
        let r = s.run(0.3, (0.0, 0.0), target, 1e-3, 30.0);
        assert!(r.arrival.is_some(), "{r:?}");
        assert!(
            r.final_error.0 <= s.tol.0 && r.final_error.1 <= s.tol.1,
            "w={w}: {r:?}"
        );
        let t_star = oracle_time(&s, 0.3, (0.0, 0.0), target);
        let t = r.arrival.unwrap();
        assert!(
            (t - t_star).abs() <= 0.005 * t_star + 3e-3,
            "w={w}: T={t} T*={t_star}"
        );
    }
}

#[test]
fn known_level_with_stribeck_friction_is_time_optimal() {
    use rtoc::control::oracle::{ShootingOptions, shoot};
    let h = 1e-3;
    let shape = FrictionShape::stribeck(0.5, 0.1, 2.0).unwrap();
    for nu in [0.2, 0.4] {
        let s = Setup {
            shape,
            support: (nu, nu),
            ..Setup::new(nu)
        };
        let mech = Mechanics {
            a_max: 1.0,
            shape,
            stiction: 1.0,
        };
        for (start, target) in [
            ((0.0, 0.0), (1.0, 0.0)),
            ((0.0, 0.3), (-0.5, 0.0)),
            ((0.0, 0.0), (0.8, 0.25)),
        ] {
            let t_star = shoot(
                &mech,
                &mut |_, _| nu,
                start,
                target,
                ShootingOptions::default(),
            )
            .unwrap()
            .t_arrival;
            let r = s.run(nu, start, target, h, 3.0 * t_star + 1.0);
            let t = r
                .arrival
                .unwrap_or_else(|| panic!("no arrival nu={nu} {start:?}->{target:?}: {r:?}"));
            assert!(
                (t - t_star).abs() <= 0.005 * t_star + 3.0 * h,
                "nu={nu} {start:?}->{target:?}: T = {t}, T* = {t_star}"
            );
        }
    }
}

mod oracle_bound {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        /// No law beats the Theorem 8 oracle for the true level.
        #[test]
        fn no_law_beats_the_oracle(
            x1 in -2.0f64..2.0, x2 in -1.0f64..1.0, nu in 0.0f64..0.5, nu_hat in 0.1f64..0.5,
            structure in 0usize..3, on_off in proptest::bool::ANY,
        ) {
            let structure = [Structure::BangBang, Structure::Continuous, Structure::BoundaryLayer][structure];
            let mut s = Setup::new(nu_hat);
            s.structure = structure;
            s.support = (0.0, 0.5);
            s.offset = 0.05;
            s.actuator = if on_off && structure == Structure::BangBang { Actuator::OnOff } else { Actuator::Proportional };
            s.tol = (1e-5, 1e-5);
            let h = 1e-3;
            let t_star = oracle_time(&s, nu, (x1, x2), (0.0, 0.0));
            let r = s.run(nu, (x1, x2), (0.0, 0.0), h, 3.0 * t_star + 2.0);
            if let Some(t) = r.arrival {
                prop_assert!(t >= t_star - h, "T = {} < T* = {}: {:?}", t, t_star, r);
            }
        }
    }
}

/// Regressions found by the fmpy suite (moving targets, soft velocity limit).
mod regressions {
    use super::*;

    fn cruise_sign_changes(
        s: &Setup,
        nu: f64,
        start: (f64, f64),
        target: (f64, f64),
        h: f64,
    ) -> (Option<f64>, u64) {
        let mut ctrl = s.controller();
        let mut plant = s.plant(nu, start);
        let mut arrival = None;
        let (mut last, mut changes) = (0.0f64, 0u64);
        for k in 0..(10.0 / h) as usize {
            let t = k as f64 * h;
            let inputs = Inputs {
                position: plant.position(),
                velocity: plant.velocity(),
                target_position: target.0,
                target_velocity: target.1,
            };
            let d = ctrl.evaluate(t, &inputs, Some(h)).unwrap();
            if arrival.is_none() && d.reached {
                arrival = Some(t);
            }
            if arrival.is_some_and(|ta| t > ta + 0.05) {
                if d.u.signum() != last.signum() && last != 0.0 {
                    changes += 1;
                }
                last = d.u;
            }
            ctrl.commit(t, &inputs, &d);
            plant.step(d.u, h).unwrap();
        }
        (arrival, changes)
    }

    #[test]
    fn the_cruise_after_a_moving_target_does_not_limit_cycle() {
        for nu in [0.1, 0.3] {
            let s = Setup {
                support: (0.1, 0.5),
                ..Setup::new(0.3)
            };
            let (arrival, changes) = cruise_sign_changes(&s, nu, (0.0, 0.0), (1.0, 0.3), 1e-3);
            assert!(arrival.is_some(), "nu={nu}");
            assert!(
                changes <= 1,
                "nu={nu}: {changes} sign changes while cruising"
            );
        }
    }

    #[test]
    fn backing_up_before_a_fast_target_arrives_on_time() {
        let nu = 0.2;
        let s = Setup {
            support: (nu, nu),
            ..Setup::new(nu)
        };
        let target = (1.0, 1.5);
        let r = s.run(nu, (0.0, 0.0), target, 1e-3, 10.0);
        let t_star = oracle_time(&s, nu, (0.0, 0.0), target);
        let t = r.arrival.unwrap_or_else(|| panic!("no arrival: {r:?}"));
        assert!(
            (t - t_star).abs() <= 0.005 * t_star + 3e-3,
            "T = {t}, T* = {t_star}"
        );
    }

    #[test]
    fn a_start_beyond_the_target_arrives_with_the_level_at_the_top_of_the_support() {
        let s = Setup {
            support: (0.1, 0.5),
            ..Setup::new(0.3)
        };
        let r = s.run(0.5, (2.0, 0.0), (1.0, 0.3), 1e-3, 10.0);
        assert!(r.arrival.is_some(), "{r:?}");
    }

    #[test]
    fn the_soft_velocity_limit_holds_with_a_known_step() {
        let mut s = Setup {
            support: (0.2, 0.2),
            ..Setup::new(0.2)
        };
        s.structure = Structure::BoundaryLayer;
        s.limit = VelocityLimit::from_parameters(0.5, 0.4).unwrap();
        let ctrl = s.controller();
        let inputs = Inputs {
            position: 0.0,
            velocity: 0.45,
            target_position: 5.0,
            target_velocity: 0.0,
        };
        // r(0.45) = 0: the ramp's value, with and without a known step
        assert!(ctrl.evaluate(0.0, &inputs, None).unwrap().u.abs() < 1e-12);
        assert!(ctrl.evaluate(0.0, &inputs, Some(1e-3)).unwrap().u.abs() < 0.05);
        // and the cruise settles inside (b̃, b) where r(x2) = ν
        let r = s.run(0.2, (0.0, 0.0), (5.0, 0.0), 1e-3, 30.0);
        assert!(r.arrival.is_some(), "{r:?}");
        let cruise = 0.4 + (1.0 - 0.2) * (0.5 - 0.4) / 2.0;
        assert!(r.max_speed <= cruise + 1e-3 && r.max_speed > 0.4, "{r:?}");
    }
}
