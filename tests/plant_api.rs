//! The plant's edge: typed errors naming each invalid parameter, refused
//! steps that leave the state alone, and the outputs' conventions.

use rtoc::density::{Density, DensityKind, Support};
use rtoc::friction::FrictionShape;
use rtoc::plant::{Plant, PlantParams, ProcessKind, StepError};

fn base() -> PlantParams {
    let d = Density::new(Support::new(0.2, 0.4).unwrap(), DensityKind::Uniform).unwrap();
    PlantParams::new(d)
}

fn error_name(p: &PlantParams) -> &'static str {
    Plant::new(p).unwrap_err().name
}

#[test]
fn every_invalid_parameter_is_named() {
    type Edit = fn(&mut PlantParams, f64);
    let cases: &[(&str, Edit, &[f64])] = &[
        (
            "mass",
            |p, v| p.mass = v,
            &[0.0, -1.0, f64::NAN, f64::INFINITY],
        ),
        ("force_max", |p, v| p.force_max = v, &[0.0, -3.0, f64::NAN]),
        (
            "position_start",
            |p, v| p.position_start = v,
            &[f64::NAN, f64::INFINITY],
        ),
        (
            "velocity_start",
            |p, v| p.velocity_start = v,
            &[f64::NAN, f64::NEG_INFINITY],
        ),
        ("stiction", |p, v| p.stiction = v, &[-0.1, f64::NAN]),
        (
            "actuator_time_constant",
            |p, v| p.actuator_time_constant = v,
            &[-1e-3, f64::NAN],
        ),
        (
            "tolerance",
            |p, v| p.tolerance = v,
            &[0.0, -1e-9, f64::NAN, 1e-16, 0.5],
        ),
        (
            "start_time",
            |p, v| p.start_time = v,
            &[f64::NAN, f64::INFINITY],
        ),
        (
            "tau",
            |p, v| p.process = ProcessKind::Ou { tau: v },
            &[0.0, -1.0, f64::NAN, 1e-9, 5e-324],
        ),
        (
            "ell",
            |p, v| p.process = ProcessKind::Position { ell: v },
            &[0.0, f64::INFINITY, 1e-8],
        ),
    ];
    for (name, edit, values) in cases {
        for &v in *values {
            let mut p = base();
            edit(&mut p, v);
            assert_eq!(error_name(&p), *name, "{name} = {v}");
        }
    }
    // a finite mass and force limit whose ratio overflows
    let mut p = base();
    p.mass = 1e-300;
    p.force_max = 1e300;
    assert_eq!(error_name(&p), "force_max");
    assert!(Plant::new(&p).unwrap_err().to_string().contains("1e300"));
    // shapes built from their fields are re-checked
    let mut p = base();
    p.friction = FrictionShape::Stribeck {
        coulomb_ratio: 0.5,
        stribeck_velocity: -1.0,
        stribeck_exponent: 2.0,
    };
    assert_eq!(error_name(&p), "stribeck_velocity");
    // the support is checked where it is built
    assert_eq!(Support::new(-1.0, 0.3).unwrap_err().name, "nu_min");
    assert_eq!(Support::new(0.3, 1.0).unwrap_err().name, "nu_max");
    assert_eq!(Support::new(0.4, 0.3).unwrap_err().name, "nu_min");
    // messages say what is allowed
    let mut p = base();
    p.mass = -2.0;
    let text = Plant::new(&p).unwrap_err().to_string();
    assert!(
        text.contains("`mass`") && text.contains("0 < mass"),
        "{text}"
    );
}

#[test]
fn refused_steps_are_typed_and_change_nothing() {
    let mut p = base();
    p.velocity_start = 0.3;
    p.process = ProcessKind::Ou { tau: 0.1 };
    let mut plant = Plant::new(&p).unwrap();
    plant.step(0.5, 0.01).unwrap();
    let before = plant.clone();
    for f in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(matches!(
            plant.step(f, 0.01),
            Err(StepError::NonFiniteForce { .. })
        ));
    }
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            plant.step(0.5, h),
            Err(StepError::InvalidStepSize { .. })
        ));
    }
    let t = plant.time();
    for t_end in [t, t - 1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            plant.step_to(0.5, t_end),
            Err(StepError::InvalidStepSize { .. })
        ));
    }
    assert_eq!(plant, before);
    // step_to lands on the given time exactly
    plant.step_to(0.5, 0.0300000001).unwrap();
    assert_eq!(plant.time(), 0.0300000001);
    let text = plant.step(f64::NAN, 0.01).unwrap_err().to_string();
    assert!(text.contains("`force`"), "{text}");
}

#[test]
fn lag_makes_outputs_independent_of_the_new_input() {
    let mut p = base();
    p.actuator_time_constant = 0.05;
    p.velocity_start = 0.5;
    let plant = Plant::new(&p).unwrap();
    // applied force starts at 0: the input shows only after a step
    assert_eq!(plant.outputs(0.9), plant.outputs(-0.9));
    // without lag it is direct feedthrough
    p.actuator_time_constant = 0.0;
    let direct = Plant::new(&p).unwrap();
    assert_ne!(
        direct.outputs(0.9).acceleration,
        direct.outputs(-0.9).acceleration
    );
}

#[test]
fn negative_zero_start_is_at_rest() {
    let mut p = base();
    p.velocity_start = -0.0;
    let plant = Plant::new(&p).unwrap();
    assert_eq!(plant.velocity().to_bits(), 0.0f64.to_bits());
    assert!(plant.outputs(0.0).stuck);
}

#[test]
fn unsaturated_force_is_applied_as_given() {
    // u = 3 (three times force_max), ν = 0.3: a = a_max(3 − 0.3)
    let d = Density::new(Support::new(0.3, 0.3).unwrap(), DensityKind::Uniform).unwrap();
    let mut p = PlantParams::new(d);
    p.force_max = 2.0;
    let mut plant = Plant::new(&p).unwrap();
    plant.step(6.0, 0.1).unwrap();
    assert!((plant.velocity() - 2.0 * 2.7 * 0.1).abs() < 1e-14);
}
