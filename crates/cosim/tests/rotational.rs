//! The master on the rotational twins: one scenario, in translational names,
//! runs on either pair, and since the twins are the same mathematics under
//! rotary names, the two trajectories are the same numbers.

mod common;

use std::sync::OnceLock;

use cosim::{Axis, Fmus, Scenario, simulate};

fn twins() -> &'static Fmus {
    static TWINS: OnceLock<Fmus> = OnceLock::new();
    TWINS.get_or_init(|| {
        Fmus::load_rotational(cosim::fmu_dir()).unwrap_or_else(|e| {
            panic!("{e}\n(the cosim tests run the built FMUs: run `cargo xtask build` first)")
        })
    })
}

#[test]
fn the_twins_rename_the_master_s_variables() {
    assert_eq!(twins().axis, Axis::Rotational);
    assert_eq!(Axis::Rotational.name("mass"), "inertia");
    assert_eq!(Axis::Rotational.name("target_position"), "target_angle");
    assert_eq!(Axis::Rotational.name("position_noise"), "angle_noise");
    assert_eq!(Axis::Rotational.name("nu_min"), "nu_min");
    assert_eq!(Axis::Translational.name("mass"), "mass");
}

#[test]
fn one_scenario_gives_the_same_loop_on_both_pairs() {
    // a geared servo axis on the motor side, through a drive chain, told
    let s = Scenario::new("servo", 1e-3, 0.4)
        .both("mass", 3.8e-4)
        .both("force_max", 1.2)
        .controller("structure", "closed_loop_boundary_layer")
        .controller("rule", "minimax_no_overshoot")
        .controller("position_tolerance", 1e-3)
        .controller("velocity_tolerance", 1e-2)
        .controller("dead_time", 0.004)
        .controller("actuator_time_constant", 0.005)
        .controller("velocity_input", false)
        .controller("position_noise", 1.4e-5)
        .plant("nu_min", 0.3)
        .plant("nu_max", 0.3)
        .plant("dead_time", 0.004)
        .plant("actuator_time_constant", 0.005)
        .plant("encoder_resolution", 4.8e-5)
        .target(5.0 * std::f64::consts::PI, 0.0);
    let linear = simulate(common::fmus(), &s).unwrap();
    let rotary = simulate(twins(), &s).unwrap();
    assert_eq!(linear.samples.len(), rotary.samples.len());
    for (a, b) in linear.samples.iter().zip(&rotary.samples) {
        assert_eq!(a.position.to_bits(), b.position.to_bits(), "t = {}", a.t);
        assert_eq!(a.velocity.to_bits(), b.velocity.to_bits(), "t = {}", a.t);
        assert_eq!(a.force.to_bits(), b.force.to_bits(), "t = {}", a.t);
    }
    assert!(rotary.arrival().is_some(), "the told servo axis arrives");
}
