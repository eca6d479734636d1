//! A minimal native co-simulation driver of one built FMU, for counting the
//! instructions of one co-simulation step with callgrind (`cargo xtask
//! bench` runs it under `valgrind --tool=callgrind` with two step counts and
//! takes the difference, so start-up and set-up cancel out).
//!
//! ```text
//! step_cost <case> <steps> [dry]   (libraries from $RTOC_FMU_LIB_DIR, default target/release)
//! ```
//!
//! A step is what a master does per communication point: set the inputs
//! (`fmi2SetReal`), read the outputs (`fmi2GetReal`), `fmi2DoStep`. The
//! controller cases feed it the state of a tiny built-in double integrator
//! (so it sees a real manoeuvre), the plant cases a force switching every
//! 0.25 s. `dry` runs the driver's own loop without FMI calls (its cost is
//! reported separately).

use std::ffi::{CString, c_char, c_int, c_uint, c_void};
use std::hint::black_box;

use fmi_runtime::RealVar;
use fmi_schema::{Enumeration, ModelInfo};
use rtoc::control::chain::axis::{Axis, AxisState};
use rtoc_fmus::controller::variables::var as cv;
use rtoc_fmus::plant::variables::var as pv;
use rtoc_fmus::types::{Adaptation, FrictionModel, Process, Rule, Structure};

type Comp = *mut c_void;
#[repr(C)]
struct Callbacks {
    logger: *const c_void,
    allocate: *const c_void,
    free: *const c_void,
    step_finished: *const c_void,
    env: *mut c_void,
}

struct Fmu {
    _lib: libloading::Library,
    c: Comp,
    set_real: unsafe extern "C" fn(Comp, *const c_uint, usize, *const f64) -> c_int,
    get_real: unsafe extern "C" fn(Comp, *const c_uint, usize, *mut f64) -> c_int,
    do_step: unsafe extern "C" fn(Comp, f64, f64, c_int) -> c_int,
}

impl Fmu {
    /// Loads `lib` for `info`, sets `reals` and `enums` (value reference,
    /// value), initialises.
    unsafe fn load(
        lib: &str,
        info: &'static ModelInfo,
        reals: &[(RealVar, f64)],
        enums: &[(u32, i32)],
        bools: &[(u32, c_int)],
    ) -> Self {
        // SAFETY: `path` is an FMU library of this project built for the driver: each symbol is the FMI 2.0 function of that name with the signature written here.
        unsafe {
            let lib = libloading::Library::new(lib).expect("load the FMU library");
            let instantiate: libloading::Symbol<
                unsafe extern "C" fn(
                    *const c_char,
                    c_int,
                    *const c_char,
                    *const c_char,
                    *const Callbacks,
                    c_int,
                    c_int,
                ) -> Comp,
            > = lib.get(b"fmi2Instantiate").expect("symbol");
            let setup: libloading::Symbol<
                unsafe extern "C" fn(Comp, c_int, f64, f64, c_int, f64) -> c_int,
            > = lib.get(b"fmi2SetupExperiment").expect("symbol");
            let enter: libloading::Symbol<unsafe extern "C" fn(Comp) -> c_int> =
                lib.get(b"fmi2EnterInitializationMode").expect("symbol");
            let exit: libloading::Symbol<unsafe extern "C" fn(Comp) -> c_int> =
                lib.get(b"fmi2ExitInitializationMode").expect("symbol");
            let set_int: libloading::Symbol<
                unsafe extern "C" fn(Comp, *const c_uint, usize, *const c_int) -> c_int,
            > = lib.get(b"fmi2SetInteger").expect("symbol");
            let callbacks = Box::leak(Box::new(Callbacks {
                logger: std::ptr::null(),
                allocate: std::ptr::null(),
                free: std::ptr::null(),
                step_finished: std::ptr::null(),
                env: std::ptr::null_mut(),
            }));
            let name = CString::new("bench").expect("name");
            let guid = CString::new(info.guid()).expect("guid");
            let c = instantiate(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                std::ptr::null(),
                callbacks,
                0,
                0,
            );
            assert!(!c.is_null(), "fmi2Instantiate failed");
            assert_eq!(setup(c, 0, 0.0, 0.0, 0, 0.0), 0);
            assert_eq!(enter(c), 0);
            for (var, x) in reals {
                let set_real: libloading::Symbol<
                    unsafe extern "C" fn(Comp, *const c_uint, usize, *const f64) -> c_int,
                > = lib.get(b"fmi2SetReal").expect("symbol");
                assert_eq!(set_real(c, &var.vr(), 1, x), 0, "set {var:?}");
            }
            for (vr, item) in enums {
                assert_eq!(set_int(c, vr, 1, item), 0, "set {vr}");
            }
            let set_bool: libloading::Symbol<
                unsafe extern "C" fn(Comp, *const c_uint, usize, *const c_int) -> c_int,
            > = lib.get(b"fmi2SetBoolean").expect("symbol");
            for (vr, b) in bools {
                assert_eq!(set_bool(c, vr, 1, b), 0, "set {vr}");
            }
            assert_eq!(exit(c), 0, "fmi2ExitInitializationMode");
            let set_real = *lib.get(b"fmi2SetReal").expect("symbol");
            let get_real = *lib.get(b"fmi2GetReal").expect("symbol");
            let do_step = *lib.get(b"fmi2DoStep").expect("symbol");
            Self {
                _lib: lib,
                c,
                set_real,
                get_real,
                do_step,
            }
        }
    }
}

/// Drives the controller `fmu` (or, without one, a stand-in law) with a
/// double integrator with Coulomb friction 0.3 (and stiction), restarted
/// every 2.5 s so that every step is part of a manoeuvre or of holding the
/// target. With `CHAIN` the force acts through the chain the controller is
/// told: 10 steps late and through a 20 ms lag (exact over a step); a
/// separate instantiation, so that the other cases' loop has none of it.
fn drive<const CHAIN: bool>(
    fmu: Option<&Fmu>,
    ins: &[u32; 2],
    outs: &[u32; 1],
    steps: usize,
    h: f64,
) -> f64 {
    let (mut x1, mut x2, mut force) = (0.0f64, 0.0f64, 0.0f64);
    let mut line = [0.0f64; 10];
    let mut applied = 0.0f64;
    let decay = (-h / 0.02f64).exp();
    for k in 0..steps {
        let t = k as f64 * h;
        if let Some(f) = fmu {
            let mut out = [0.0];
            // SAFETY: a live instance; the arrays have the lengths passed.
            unsafe {
                (f.set_real)(f.c, ins.as_ptr(), 2, [x1, x2].as_ptr());
                (f.get_real)(f.c, outs.as_ptr(), 1, out.as_mut_ptr());
                (f.do_step)(f.c, t, h, 1);
            }
            force = out[0];
        } else {
            force = black_box(if x1 < 0.5 { 1.0 } else { -1.0 });
        }
        if CHAIN {
            // a ring of the last ten commands
            let command = std::mem::replace(&mut line[k % 10], force);
            let start = applied;
            applied = command + (applied - command) * decay;
            force = 0.5 * (start + applied);
        }
        // Coulomb friction of 0.3 (force_max = mass = 1): stiction holds
        // the body at rest while |force| <= 0.3, and a step in which
        // friction would reverse the velocity ends at rest
        if x2 != 0.0 || force.abs() > 0.3 {
            let dir = if x2 != 0.0 {
                x2.signum()
            } else {
                force.signum()
            };
            let a = force - 0.3 * dir;
            let v = x2 + a * h;
            if v * dir < 0.0 {
                let t = -x2 / a;
                x1 += x2 * t + 0.5 * a * t * t;
                x2 = 0.0;
            } else {
                x1 += x2 * h + 0.5 * a * h * h;
                x2 = v;
            }
        }
        if k % 2500 == 2499 {
            (x1, x2) = (0.0, 0.0);
        }
    }
    force
}

/// Drives the controller `fmu` through the servo axis of the benchmark
/// (inertia 3.8e-4 kg·m², torque 1.2 N·m, Coulomb level 0.3, stiction 1,
/// the command through a 10 ms dead time and a 20 ms lag, integrated
/// exactly): moves of 15.7 rad back and forth, the next one started as
/// soon as the body rests within 1 mrad of the target, so that every step
/// is part of a move. `readings`: `0` exact, `1` a 17-bit encoder alone,
/// `2` the encoder and a speed sensor (noise 0.01 rad/s, a fixed
/// sequence).
fn drive_servo(fmu: Option<&Fmu>, ins: &[u32; 3], outs: &[u32; 1], steps: usize, readings: u8) {
    let h = 1e-3;
    let plant = Axis {
        a_max: 1.2 / 3.8e-4,
        shape: rtoc::friction::FrictionShape::Coulomb,
        nu: 0.3,
        lag: 0.02,
        stick: 0.0,
    };
    let encoder = 2.0 * std::f64::consts::PI / 131_072.0;
    let mut s = AxisState {
        x: 0.0,
        v: 0.0,
        force: 0.0,
    };
    let mut line = [0.0f64; 10];
    let mut target = 15.7;
    // `STEP_COST_TRACE`: print the true state and the command every step
    let trace = std::env::var_os("STEP_COST_TRACE").is_some();
    // a fixed sequence of the sensor's noise (a linear congruential
    // generator, uniform with the standard deviation 0.01 rad/s)
    let mut seed = 12345u64;
    let mut noise = || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.01 * 12f64.sqrt()
    };
    for k in 0..steps {
        let t = k as f64 * h;
        if s.v == 0.0 && (s.x - target).abs() <= 1e-3 {
            target = if target == 0.0 { 15.7 } else { 0.0 };
        }
        let measured = match readings {
            0 => (s.x, s.v),
            1 => ((s.x / encoder).round() * encoder, 0.0),
            _ => ((s.x / encoder).round() * encoder, s.v + noise()),
        };
        let u = match fmu {
            Some(f) => {
                let mut out = [0.0];
                // SAFETY: `f.c` is a live instance of the loaded library, and
                // the arrays hold as many values as the counts passed.
                unsafe {
                    (f.set_real)(
                        f.c,
                        ins.as_ptr(),
                        3,
                        [measured.0, measured.1, target].as_ptr(),
                    );
                    (f.get_real)(f.c, outs.as_ptr(), 1, out.as_mut_ptr());
                    (f.do_step)(f.c, t, h, 1);
                }
                out[0] / 1.2
            }
            None => black_box(if s.x < target { 1.0 } else { -1.0 }),
        };
        if trace {
            println!("{k} {:.6} {:.5} {u:.5} {target}", s.x, s.v);
        }
        // the dead time: ten steps
        let command = std::mem::replace(&mut line[k % 10], u);
        s = plant.advance(s, command, h);
    }
    black_box(s.x);
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let case = args
        .get(1)
        .map(String::as_str)
        .unwrap_or("controller_coulomb_bang_bang");
    let steps: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let dry = args.get(3).is_some_and(|s| s == "dry");
    let started = std::time::Instant::now();
    let dir = std::env::var("RTOC_FMU_LIB_DIR").unwrap_or_else(|_| "target/release".into());
    let h = 1e-3;
    let controller = &rtoc_fmus::controller::variables::INFO;
    let plant = &rtoc_fmus::plant::variables::INFO;
    match case {
        "controller_coulomb_bang_bang"
        | "controller_stribeck_boundary_layer"
        | "controller_coulomb_bang_bang_adaptive"
        | "controller_stribeck_boundary_layer_adaptive"
        | "controller_coulomb_bang_bang_drive_chain"
        | "controller_coulomb_boundary_layer_drive_chain"
        | "controller_coulomb_bang_bang_adaptive_drive_chain"
        | "controller_coulomb_bang_bang_load"
        | "controller_coulomb_bang_bang_adaptive_load" => {
            let lib = format!("{dir}/libfmu_controller.so");
            let stribeck = case.contains("stribeck");
            let structure = if stribeck || case.contains("boundary_layer") {
                Structure::ClosedLoopBoundaryLayer
            } else {
                Structure::ClosedLoopBangBang
            };
            let mut enums = vec![(cv::STRUCTURE.vr(), structure.value())];
            if stribeck {
                enums.push((
                    cv::SHARED.friction_model.vr(),
                    FrictionModel::Stribeck.value(),
                ));
            }
            // a load known to +-10 % (docs/design.md section 11)
            let load = case.ends_with("_load");
            if stribeck || case.contains("adaptive") || load {
                enums.push((cv::RULE.vr(), Rule::MinimaxNoOvershoot.value()));
            }
            if case.contains("adaptive") {
                enums.push((cv::ADAPTATION.vr(), Adaptation::Posterior.value()));
            }
            let chain = case.ends_with("drive_chain");
            if chain {
                enums.push((cv::RULE.vr(), Rule::MinimaxNoOvershoot.value()));
            }
            let mut reals = vec![(cv::SAMPLE_PERIOD, h), (cv::TARGET_POSITION, 1.0)];
            if load {
                reals.extend([(cv::MASS_MIN, 0.9), (cv::MASS_MAX, 1.1)]);
            }
            if chain {
                // 10 ms dead time, 20 ms lag, noisy readings: every part on
                reals.extend([
                    (cv::DEAD_TIME, 0.01),
                    (cv::ACTUATOR_TIME_CONSTANT, 0.02),
                    (cv::POSITION_NOISE, 1e-6),
                    (cv::VELOCITY_NOISE, 1e-3),
                ]);
            }
            // SAFETY: `lib` is the controller library built by `cargo xtask bench`.
            let fmu = (!dry).then(|| unsafe { Fmu::load(&lib, controller, &reals, &enums, &[]) });
            let ins = [cv::POSITION.vr(), cv::VELOCITY.vr()];
            let outs = [cv::FORCE.vr()];
            // a double integrator with Coulomb friction 0.3 (and stiction),
            // restarted every 2.5 s so that every step is part of a manoeuvre
            // or of holding the target
            let force = if chain {
                drive::<true>(fmu.as_ref(), &ins, &outs, steps, h)
            } else {
                drive::<false>(fmu.as_ref(), &ins, &outs, steps, h)
            };
            black_box(force);
        }
        "controller_servo_adaptive"
        | "controller_servo_adaptive_encoder"
        | "controller_servo_adaptive_encoder_speed"
        | "controller_servo_minimax" => {
            let lib = format!("{dir}/libfmu_controller.so");
            let readings = if case.ends_with("encoder") {
                1
            } else if case.ends_with("speed") {
                2
            } else {
                0
            };
            let mut enums = vec![
                (
                    cv::STRUCTURE.vr(),
                    Structure::ClosedLoopBoundaryLayer.value(),
                ),
                (cv::RULE.vr(), Rule::MinimaxNoOvershoot.value()),
            ];
            if case.contains("adaptive") {
                enums.push((cv::ADAPTATION.vr(), Adaptation::Posterior.value()));
            }
            let encoder_noise = 2.0 * std::f64::consts::PI / 131_072.0 / 12f64.sqrt();
            let mut reals = vec![
                (cv::SAMPLE_PERIOD, h),
                (cv::SHARED.mass, 3.8e-4),
                (cv::SHARED.force_max, 1.2),
                (cv::POSITION_TOLERANCE, 1e-3),
                (cv::VELOCITY_TOLERANCE, 1e-2),
                (cv::DEAD_TIME, 0.01),
                (cv::ACTUATOR_TIME_CONSTANT, 0.02),
            ];
            if readings > 0 {
                reals.push((cv::POSITION_NOISE, encoder_noise));
            }
            if readings == 2 {
                reals.push((cv::VELOCITY_NOISE, 0.01));
            }
            let mut bools = vec![];
            if readings == 1 {
                bools.push((cv::VELOCITY_INPUT.vr(), 0));
            }
            // SAFETY: `lib` is the controller library built by `cargo xtask bench`.
            let fmu =
                (!dry).then(|| unsafe { Fmu::load(&lib, controller, &reals, &enums, &bools) });
            let ins = [
                cv::POSITION.vr(),
                cv::VELOCITY.vr(),
                cv::TARGET_POSITION.vr(),
            ];
            let outs = [cv::FORCE.vr()];
            drive_servo(fmu.as_ref(), &ins, &outs, steps, readings);
        }
        "plant_coulomb_constant" | "plant_stribeck_ou" => {
            let lib = format!("{dir}/libfmu_plant.so");
            let stribeck = case.contains("stribeck");
            let mut enums = vec![];
            let mut reals = vec![];
            if stribeck {
                let shared = pv::SHARED;
                enums.push((shared.friction_model.vr(), FrictionModel::Stribeck.value()));
                enums.push((shared.process.vr(), Process::Ou.value()));
                reals.push((shared.tau, 0.1));
            }
            // SAFETY: `lib` is the plant library built by `cargo xtask bench`.
            let fmu = (!dry).then(|| unsafe { Fmu::load(&lib, plant, &reals, &enums, &[]) });
            let ins = [pv::FORCE.vr()];
            let outs = [pv::POSITION.vr(), pv::VELOCITY.vr()];
            let mut sum = 0.0;
            for k in 0..steps {
                let t = k as f64 * h;
                let force = if (k / 250) % 2 == 0 { 0.8 } else { -0.8 };
                if let Some(f) = &fmu {
                    let mut out = [0.0; 2];
                    // SAFETY: a live instance; the arrays have the lengths passed.
                    unsafe {
                        (f.set_real)(f.c, ins.as_ptr(), 1, &force);
                        (f.get_real)(f.c, outs.as_ptr(), 2, out.as_mut_ptr());
                        (f.do_step)(f.c, t, h, 1);
                    }
                    sum += out[0];
                } else {
                    sum += black_box(force);
                }
            }
            black_box(sum);
        }
        other => panic!("unknown case {other}"),
    }
    if std::env::var_os("STEP_COST_TIME").is_some() {
        // wall-clock time per step, set-up included (negligible for long runs)
        println!(
            "{:.1} ns per step",
            started.elapsed().as_nanos() as f64 / steps as f64
        );
    }
}
