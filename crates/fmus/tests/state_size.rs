//! Serialized FMU states hold the values and the models' memory, never the
//! tables derived from the parameters: at most 16 kB for every controller
//! structure and plant process, with Coulomb and Stribeck friction, and a
//! deserialized state continues bit for bit as the saved instance, read
//! three ways: into a fresh instance (the model rebuilt), back into the
//! instance it came from (its model reused: no initialisation runs), and
//! into an instance of other parameters (rebuilt, then of the state's).

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use fmi_runtime::{FmuState, Instance, LogTarget, Logger, Model, Status};
use fmi_schema::VarType;
use rtoc_fmus::controller::Controller;
use rtoc_fmus::plant::Plant;

/// The bound on a serialized state (bytes).
const MAX_STATE: usize = 16 * 1024;
/// The communication step (s).
const H: f64 = 1e-3;

fn vr<M: Model>(name: &str) -> u32 {
    M::info()
        .vr(name)
        .unwrap_or_else(|| panic!("`{name}` in the table"))
}

fn set_item<M: Model>(inst: &mut Instance<M>, name: &str, item: &str) {
    let info = M::info();
    let vr = vr::<M>(name);
    let VarType::Enumeration { type_name, .. } = info.variable(vr).unwrap().ty else {
        panic!("`{name}` is an enumeration");
    };
    let value = info.enumeration(type_name).unwrap().value_of(item).unwrap();
    assert_eq!(
        inst.set_integer(&[vr], &[value]),
        Status::OK,
        "{name} = {item}"
    );
}

fn set_real<M: Model>(inst: &mut Instance<M>, name: &str, x: f64) {
    assert_eq!(inst.set_real(&[vr::<M>(name)], &[x]), Status::OK, "{name}");
}

/// A logger that counts the models' initialisations: each logs one event
/// that only `initialize` logs (the controller's estimate, the plant's
/// readiness).
fn counting(builds: &Arc<AtomicUsize>) -> Logger {
    let builds = Arc::clone(builds);
    let target = LogTarget::Rust(Box::new(move |_, _, message: &str| {
        if message.starts_with("nu_hat = ") || message.starts_with("plant ready") {
            builds.fetch_add(1, Ordering::SeqCst);
        }
    }));
    Logger::new(target, "counted", true)
}

/// An instance after `fmi2ExitInitializationMode` with `configure` applied
/// before it, logging to `log`.
fn initialised_with<M: Model>(
    log: Logger,
    configure: impl FnOnce(&mut Instance<M>),
) -> Instance<M> {
    let mut inst = Instance::<M>::new(M::info().guid(), log).unwrap();
    assert_eq!(inst.setup_experiment(None, 0.0, Some(5.0)), Status::OK);
    configure(&mut inst);
    assert_eq!(inst.enter_initialization_mode(), Status::OK);
    assert_eq!(inst.exit_initialization_mode(), Status::OK);
    inst
}

/// Steps `n` from step `from` on, feeding `input(step)` before each step.
fn run<M: Model>(
    inst: &mut Instance<M>,
    from: u32,
    n: u32,
    input: &impl Fn(&mut Instance<M>, u32),
) {
    for k in from..from + n {
        input(inst, k);
        assert_eq!(inst.do_step(f64::from(k) * H, H), Status::OK, "step {k}");
    }
}

/// Saves the state after `before` steps, checks its size, deserializes it
/// into a fresh instance and runs both for `after` more steps: the two must
/// agree bit for bit (the serialized states compared). Then reads it back
/// into the saved instance itself, and into one of other parameters
/// (`other`, a parameter changed before its initialisation), each of which
/// must continue as the saved one did: the first without an
/// initialisation, the second with one.
fn check<M: Model>(
    label: &str,
    configure: impl Fn(&mut Instance<M>),
    other: impl Fn(&mut Instance<M>),
    before: u32,
    after: u32,
    input: impl Fn(&mut Instance<M>, u32),
) -> usize {
    let builds = Arc::new(AtomicUsize::new(0));
    let mut inst = initialised_with::<M>(counting(&builds), &configure);
    assert_eq!(
        builds.load(Ordering::SeqCst),
        1,
        "{label}: one initialisation"
    );
    run(&mut inst, 0, before, &input);
    let bytes = inst.get_fmu_state().unwrap().to_bytes();
    assert!(
        bytes.len() <= MAX_STATE,
        "{label}: a serialized state of {} bytes (at most {MAX_STATE})",
        bytes.len()
    );
    let state = FmuState::<M>::from_bytes(&bytes, &Logger::silent()).unwrap();
    let mut restored = Instance::<M>::new(M::info().guid(), Logger::silent()).unwrap();
    assert_eq!(restored.set_fmu_state(&state), Status::OK);
    assert_eq!(
        restored.get_fmu_state().unwrap().to_bytes(),
        bytes,
        "{label}: restored as saved"
    );
    run(&mut inst, before, after, &input);
    run(&mut restored, before, after, &input);
    let end = inst.get_fmu_state().unwrap().to_bytes();
    assert_eq!(
        restored.get_fmu_state().unwrap().to_bytes(),
        end,
        "{label}: the restored instance continues bit for bit"
    );
    // back into the instance it came from, now `after` steps further: its
    // model is reused, nothing is initialised
    let built = builds.load(Ordering::SeqCst);
    let own = inst.deserialize_fmu_state(&bytes).unwrap();
    assert_eq!(inst.set_fmu_state(&own), Status::OK);
    assert_eq!(
        builds.load(Ordering::SeqCst),
        built,
        "{label}: its own state read back initialises nothing"
    );
    assert_eq!(inst.get_fmu_state().unwrap().to_bytes(), bytes, "{label}");
    run(&mut inst, before, after, &input);
    assert_eq!(
        inst.get_fmu_state().unwrap().to_bytes(),
        end,
        "{label}: its own state read back continues bit for bit"
    );
    // into an instance of other parameters: rebuilt, once
    let mut foreign = initialised_with::<M>(counting(&builds), |i| {
        configure(i);
        other(i);
    });
    let built = builds.load(Ordering::SeqCst);
    let state = foreign.deserialize_fmu_state(&bytes).unwrap();
    assert_eq!(foreign.set_fmu_state(&state), Status::OK);
    assert_eq!(
        builds.load(Ordering::SeqCst),
        built + 1,
        "{label}: a state of other parameters is rebuilt"
    );
    run(&mut foreign, before, after, &input);
    assert_eq!(
        foreign.get_fmu_state().unwrap().to_bytes(),
        end,
        "{label}: a state read into other parameters continues as saved"
    );
    bytes.len()
}

/// Other parameters for a controller: a wider prior.
fn other_controller(i: &mut Instance<Controller>) {
    set_real(i, "nu_max", 0.45);
}

/// Other parameters for a plant: a heavier body.
fn other_plant(i: &mut Instance<Plant>) {
    set_real(i, "mass", 1.5);
}

const STRUCTURES: [&str; 5] = [
    "open_loop_expected_control",
    "open_loop_expected_switching",
    "closed_loop_bang_bang",
    "closed_loop_continuous",
    "closed_loop_boundary_layer",
];

#[test]
fn controller_states_hold_memory_only() {
    for structure in STRUCTURES {
        for friction in ["coulomb", "stribeck"] {
            let label = format!("controller {structure}, {friction}");
            let configure = |i: &mut Instance<Controller>| {
                set_item(i, "structure", structure);
                set_item(i, "friction_model", friction);
                assert_eq!(
                    i.set_integer(&[vr::<Controller>("mc_samples")], &[16]),
                    Status::OK
                );
            };
            // A body moving towards the target, which moves after the
            // start (the open loops keep the target they planned for).
            let size = check(&label, configure, other_controller, 300, 300, |i, k| {
                let t = f64::from(k) * H;
                set_real(i, "position", 0.5 * t * t);
                set_real(i, "velocity", t);
                if k == 100 {
                    set_real(i, "target_position", 1.5);
                }
            });
            println!("{label}: {size} bytes");
        }
    }
}

/// The adaptive estimate's memory (its evidence and summary) is part of
/// the state, and small: the posterior is a handful of sums, not a density.
#[test]
fn adaptive_controller_states_hold_memory_only() {
    for structure in ["closed_loop_bang_bang", "closed_loop_boundary_layer"] {
        for (friction, process) in [
            ("coulomb", "constant"),
            ("stribeck", "constant"),
            ("coulomb", "ou"),
        ] {
            let label = format!("adaptive controller {structure}, {friction}, {process}");
            let configure = |i: &mut Instance<Controller>| {
                set_item(i, "structure", structure);
                set_item(i, "friction_model", friction);
                set_item(i, "process", process);
                set_item(i, "rule", "minimax_no_overshoot");
                set_item(i, "adaptation", "posterior");
            };
            // a body accelerating with friction of level 0.3 under u = +1:
            // the evidence grows every step
            let size = check(&label, configure, other_controller, 300, 300, |i, k| {
                let t = f64::from(k) * H;
                set_real(i, "position", 0.35 * t * t);
                set_real(i, "velocity", 0.7 * t);
            });
            println!("{label}: {size} bytes");
        }
    }
}

/// The drive chain's memory (the commands in flight over the dead time,
/// the filter's estimate) is part of the state: 10 ms of dead time at
/// 1 ms steps, a lag and noisy readings.
#[test]
fn drive_chain_controller_states_hold_memory_only() {
    for structure in ["closed_loop_bang_bang", "closed_loop_boundary_layer"] {
        for friction in ["coulomb", "stribeck"] {
            let label = format!("drive-chain controller {structure}, {friction}");
            let configure = |i: &mut Instance<Controller>| {
                set_item(i, "structure", structure);
                set_item(i, "friction_model", friction);
                set_real(i, "dead_time", 0.01);
                set_real(i, "actuator_time_constant", 0.02);
                set_real(i, "position_noise", 1e-6);
                set_real(i, "velocity_noise", 1e-3);
                set_real(i, "target_position", 1.0);
            };
            let size = check(&label, configure, other_controller, 300, 300, |i, k| {
                let t = f64::from(k) * H;
                // readings with a deterministic ripple as noise
                set_real(i, "position", 0.35 * t * t + 1e-6 * (7.0 * t).sin());
                set_real(i, "velocity", 0.7 * t + 1e-3 * (13.0 * t).cos());
            });
            println!("{label}: {size} bytes");
        }
    }
}

#[test]
fn plant_states_hold_memory_only() {
    for process in ["constant", "ou", "position"] {
        for friction in ["coulomb", "stribeck"] {
            let label = format!("plant {process}, {friction}");
            let configure = |i: &mut Instance<Plant>| {
                set_item(i, "process", process);
                set_item(i, "friction_model", friction);
                set_real(i, "tau", 0.01);
                set_real(i, "ell", 0.05);
            };
            let size = check(&label, configure, other_plant, 300, 300, |i, k| {
                // Pushes that move the body, stop it and move it back.
                let u = if (k / 150) % 2 == 0 { 1.0 } else { -1.0 };
                set_real(i, "force", u);
            });
            println!("{label}: {size} bytes");
        }
    }
}

/// The inputs on their way through the dead time are part of the state:
/// 10 ms at 1 ms steps with a new force every step keeps about 11 of them.
/// The sensors add their point counter only.
#[test]
fn plant_states_with_a_dead_time_stay_small() {
    for friction in ["coulomb", "stribeck"] {
        let label = format!("plant with a dead time of 10 ms, {friction}");
        let configure = |i: &mut Instance<Plant>| {
            set_item(i, "friction_model", friction);
            set_real(i, "dead_time", 0.01);
            set_real(i, "actuator_time_constant", 0.005);
            set_real(i, "encoder_resolution", 1e-5);
            set_real(i, "position_noise", 1e-5);
            set_real(i, "velocity_noise", 1e-4);
        };
        let size = check(&label, configure, other_plant, 300, 300, |i, k| {
            // a force that changes at every step, and moves the body back and forth
            let u = if (k / 150) % 2 == 0 { 1.0 } else { -1.0 };
            set_real(i, "force", u * (1.0 + 1e-3 * f64::from(k % 7)));
        });
        println!("{label}: {size} bytes");
        // the plant's state without the dead time, plus 11 entries of 16 bytes
        assert!(size < 1000, "{label}: {size} bytes");
    }
}
