//! Physical invariants of the plant over random parameters and inputs:
//! no sign change of the velocity without a stop, stuck ⇒
//! velocity exactly 0, no creep at rest, bounded friction, dissipation.

use proptest::prelude::*;
use rtoc::density::{Density, DensityKind, Support};
use rtoc::friction::FrictionShape;
use rtoc::plant::{Plant, PlantParams, ProcessKind};

fn shape() -> impl Strategy<Value = FrictionShape> {
    prop_oneof![
        Just(FrictionShape::Coulomb),
        (0.2f64..=1.0, 0.01f64..0.5, 0.5f64..3.0)
            .prop_map(|(c, zs, d)| FrictionShape::stribeck(c, zs, d).unwrap()),
        (0.0f64..=1.0, 0.0f64..10.0)
            .prop_map(|(c, k)| FrictionShape::coulomb_viscous(c, k).unwrap()),
    ]
}

fn process() -> impl Strategy<Value = ProcessKind> {
    prop_oneof![
        Just(ProcessKind::Constant),
        (0.01f64..1.0).prop_map(|tau| ProcessKind::Ou { tau }),
        (0.01f64..1.0).prop_map(|ell| ProcessKind::Position { ell }),
    ]
}

prop_compose! {
    fn params()(
        friction in shape(),
        process in process(),
        stiction in 0.0f64..2.0,
        nu_min in -0.3f64..0.7,
        width in prop_oneof![Just(0.0), 0.0f64..0.25],
        lag in prop_oneof![Just(0.0), 0.001f64..0.1],
        mass in 0.1f64..10.0,
        force_max in 0.1f64..100.0,
        v0 in prop_oneof![Just(0.0), -2.0f64..2.0],
        x0 in -1.0f64..1.0,
        seed in any::<u64>(),
    ) -> PlantParams {
        let support = Support::new(nu_min, (nu_min + width).min(0.95)).unwrap();
        let mut p = PlantParams::new(Density::new(support, DensityKind::Uniform).unwrap());
        p.friction = friction;
        p.process = process;
        p.stiction = stiction;
        p.actuator_time_constant = lag;
        p.mass = mass;
        p.force_max = force_max;
        p.velocity_start = v0;
        p.position_start = x0;
        p.seed = seed;
        p
    }
}

fn inputs() -> impl Strategy<Value = Vec<(f64, f64)>> {
    prop::collection::vec((prop_oneof![Just(0.0), -1.5f64..1.5], 1e-4f64..0.05), 1..30)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn stick_slip_invariants(p in params(), steps in inputs()) {
        let mut plant = Plant::new(&p).unwrap();
        let support = p.density.support();
        let hold_ratio = p.stiction.max(p.friction.limit_at_zero());
        for (u, h) in steps {
            let force = u * p.force_max;
            let (x_before, v_before, stops_before) =
                (plant.position(), plant.velocity(), plant.stop_count());
            plant.step(force, h).unwrap();
            let (x, v) = (plant.position(), plant.velocity());
            let o = plant.outputs(force);
            prop_assert!(support.contains(o.nu), "nu {} outside the support", o.nu);
            // stuck ⇒ velocity exactly +0.0
            if o.stuck {
                prop_assert_eq!(v.to_bits(), 0.0f64.to_bits());
                prop_assert_eq!(o.acceleration, 0.0);
            }
            // a velocity changes sign only through a stop
            if v_before * v < 0.0 {
                prop_assert!(plant.stop_count() > stops_before, "{v_before} -> {v} without a stop");
            }
            // at rest before and after without a stop in between: no creep
            if v_before == 0.0 && v == 0.0 && plant.stop_count() == stops_before {
                prop_assert_eq!(x.to_bits(), x_before.to_bits());
            }
            // friction bounds
            let nu_abs = o.nu.abs();
            if o.stuck {
                prop_assert!(o.friction_force.abs() <= p.force_max * nu_abs * hold_ratio * (1.0 + 1e-12) + 1e-300);
            } else {
                prop_assert!(o.friction_force.abs() <= p.force_max * nu_abs * (1.0 + 1e-12));
            }
            // Newton: mass·a = applied − friction
            let applied = if p.actuator_time_constant == 0.0 { force } else { plant.applied_force() };
            let residual = p.mass * o.acceleration - (applied - o.friction_force);
            prop_assert!(residual.abs() <= 1e-12 * (applied.abs() + o.friction_force.abs() + 1.0));
            // dissipation: without a force and with V >= 0 the speed never grows
            if u == 0.0 && p.actuator_time_constant == 0.0 && support.nu_min >= 0.0 {
                prop_assert!(v.abs() <= v_before.abs() * (1.0 + 1e-12) + 1e-15, "{v_before} -> {v}");
            }
        }
    }

    #[test]
    fn replay_after_serialisation_is_bit_identical(p in params(), steps in inputs()) {
        let mut a = Plant::new(&p).unwrap();
        let half = steps.len() / 2;
        for &(u, h) in &steps[..half] {
            a.step(u * p.force_max, h).unwrap();
        }
        let bytes = postcard::to_allocvec(&a).unwrap();
        let mut b: Plant = postcard::from_bytes(&bytes).unwrap();
        prop_assert_eq!(&a, &b);
        let mut c = a.clone();
        for &(u, h) in &steps[half..] {
            a.step(u * p.force_max, h).unwrap();
            b.step(u * p.force_max, h).unwrap();
            c.step(u * p.force_max, h).unwrap();
            prop_assert_eq!(a.position().to_bits(), b.position().to_bits());
            prop_assert_eq!(a.velocity().to_bits(), b.velocity().to_bits());
            prop_assert_eq!(a.nu().to_bits(), b.nu().to_bits());
            prop_assert_eq!(&a, &c);
        }
    }
}
