//! The declared ranges of the model descriptions say exactly what the core
//! accepts. For every Real and Integer parameter of both FMUs, the bounds
//! the core enforces are written down here (from the core's documented
//! checks, independently of the tables): an inclusive bound must be the
//! declared `min`/`max`, and the model's initialisation must accept the
//! value at it and refuse the next one beyond it, naming the variable; an
//! exclusive bound must not be declared (FMI 2.0 has only inclusive ones,
//! see `rtoc_fmus::shared`), and the initialisation must refuse the value
//! at it and accept one just inside. Bounds that depend on other
//! parameters are not declared and are checked by the core's own tests.

use fmi_runtime::{Experiment, IntegerVar, Logger, Model, RealVar, Values};
use fmi_schema::{Causality, ModelInfo, VarType};
use rtoc_fmus::controller::Controller;
use rtoc_fmus::controller::variables::var as cv;
use rtoc_fmus::plant::Plant;
use rtoc_fmus::plant::variables::var as pv;
use rtoc_fmus::types::{Density, FrictionModel, Process, Rule, Structure};

#[derive(Clone, Copy, Debug, PartialEq)]
enum Bound {
    /// The core accepts the value itself.
    Incl(f64),
    /// As `Incl`, but only the refusal beyond it is probed here: accepting
    /// the bound itself takes minutes in a debug build (the open loop's
    /// Monte Carlo with a process of correlation time 1e-5 s); the plant's
    /// probe runs the same core check at the bound.
    InclRefusedBeyond(f64),
    /// The core refuses the value itself, accepts all just inside.
    Excl(f64),
    /// No bound on this side.
    Free,
    /// A bound set by other parameters (`nu_min <= nu_max`, ...).
    Joint,
}

use Bound::{Excl, Free, Incl, InclRefusedBeyond, Joint};

/// Settings that make a parameter matter (its structure, shape, ...).
type Context = fn(&mut Values);

fn none(_: &mut Values) {}

/// One parameter: where it matters, and its lower and upper bound.
type Range = (&'static str, Context, Bound, Bound);

const CONTROLLER: &[Range] = &[
    ("sample_period", none, Incl(0.0), Free),
    ("mass", none, Excl(0.0), Free),
    ("force_max", none, Excl(0.0), Free),
    (
        "coulomb_ratio",
        |v| v.set_enumeration(cv::SHARED.friction_model, FrictionModel::CoulombViscous),
        Incl(0.0),
        Incl(1.0),
    ),
    ("stribeck_velocity", stribeck_c, Excl(0.0), Free),
    ("stribeck_exponent", stribeck_c, Excl(0.0), Free),
    (
        "viscous_k",
        |v| v.set_enumeration(cv::SHARED.friction_model, FrictionModel::CoulombViscous),
        Incl(0.0),
        Free,
    ),
    ("stiction", open_loop, Incl(0.0), Free),
    ("nu_min", none, Excl(-1.0), Joint),
    ("nu_max", none, Joint, Excl(1.0)),
    ("density_mean", normal_c, Joint, Joint),
    ("density_std", normal_c, Excl(0.0), Free),
    (
        "beta_a",
        |v| v.set_enumeration(cv::SHARED.density, Density::Beta),
        Excl(0.0),
        Free,
    ),
    (
        "beta_b",
        |v| v.set_enumeration(cv::SHARED.density, Density::Beta),
        Excl(0.0),
        Free,
    ),
    ("triangular_mode", none, Joint, Joint),
    ("loss_p", none, Excl(0.0), Free),
    ("loss_q", none, Excl(0.0), Free),
    (
        "nu_hat_fixed",
        |v| v.set_enumeration(cv::RULE, Rule::Fixed),
        Excl(-1.0),
        Excl(1.0),
    ),
    (
        "nu_tilde_offset",
        |v| v.set_enumeration(cv::STRUCTURE, Structure::ClosedLoopBoundaryLayer),
        Excl(0.0),
        Joint,
    ),
    ("velocity_limit", none, Incl(0.0), Free),
    (
        "velocity_limit_tilde",
        |v| v.set_real(cv::VELOCITY_LIMIT, 1.0),
        Incl(0.0),
        Joint,
    ),
    ("position_tolerance", none, Excl(0.0), Free),
    ("velocity_tolerance", none, Excl(0.0), Free),
    ("start_position", open_loop, Free, Free),
    ("start_velocity", open_loop, Free, Free),
    (
        "tau",
        |v| {
            open_loop(v);
            v.set_enumeration(cv::SHARED.process, Process::Ou);
        },
        InclRefusedBeyond(rtoc::plant::process::TAU_MIN),
        Free,
    ),
    (
        "ell",
        |v| {
            open_loop(v);
            v.set_enumeration(cv::SHARED.process, Process::Position);
        },
        InclRefusedBeyond(rtoc::plant::process::ELL_MIN),
        Free,
    ),
    ("mc_samples", open_loop, Incl(1.0), Free),
    ("seed", none, Incl(0.0), Free),
    // checked whatever `adaptation` is
    ("credibility", none, Excl(0.5), Excl(1.0)),
    ("adaptation_noise", none, Excl(0.0), Free),
    // the drive chain the controller is told
    ("dead_time", none, Incl(0.0), Incl(1.0)),
    ("actuator_time_constant", none, Incl(0.0), Incl(1.0)),
    ("position_noise", none, Incl(0.0), Free),
    ("velocity_noise", none, Incl(0.0), Free),
];

const PLANT: &[Range] = &[
    ("mass", none, Excl(0.0), Free),
    ("force_max", none, Excl(0.0), Free),
    ("position_start", none, Free, Free),
    ("velocity_start", none, Free, Free),
    (
        "coulomb_ratio",
        |v| v.set_enumeration(pv::SHARED.friction_model, FrictionModel::CoulombViscous),
        Incl(0.0),
        Incl(1.0),
    ),
    ("stribeck_velocity", stribeck_p, Excl(0.0), Free),
    ("stribeck_exponent", stribeck_p, Excl(0.0), Free),
    (
        "viscous_k",
        |v| v.set_enumeration(pv::SHARED.friction_model, FrictionModel::CoulombViscous),
        Incl(0.0),
        Free,
    ),
    ("stiction", none, Incl(0.0), Free),
    ("nu_min", none, Excl(-1.0), Joint),
    ("nu_max", none, Joint, Excl(1.0)),
    (
        "density_mean",
        |v| v.set_enumeration(pv::SHARED.density, Density::TruncatedNormal),
        Joint,
        Joint,
    ),
    (
        "density_std",
        |v| v.set_enumeration(pv::SHARED.density, Density::TruncatedNormal),
        Excl(0.0),
        Free,
    ),
    (
        "beta_a",
        |v| v.set_enumeration(pv::SHARED.density, Density::Beta),
        Excl(0.0),
        Free,
    ),
    (
        "beta_b",
        |v| v.set_enumeration(pv::SHARED.density, Density::Beta),
        Excl(0.0),
        Free,
    ),
    ("triangular_mode", none, Joint, Joint),
    (
        "tau",
        |v| v.set_enumeration(pv::SHARED.process, Process::Ou),
        Incl(rtoc::plant::process::TAU_MIN),
        Free,
    ),
    (
        "ell",
        |v| v.set_enumeration(pv::SHARED.process, Process::Position),
        Incl(rtoc::plant::process::ELL_MIN),
        Free,
    ),
    ("seed", none, Incl(0.0), Free),
    ("actuator_time_constant", none, Incl(0.0), Free),
    // 0 stands for the default; (0, 1e-14) is refused too (a hole no
    // min/max can declare; the description states it)
    (
        "tolerance",
        none,
        Incl(0.0),
        Incl(rtoc::plant::TOLERANCE_MAX),
    ),
    (
        "dead_time",
        none,
        Incl(0.0),
        Incl(rtoc::plant::DEAD_TIME_MAX),
    ),
    ("encoder_resolution", none, Incl(0.0), Free),
    ("position_noise", none, Incl(0.0), Free),
    ("velocity_noise", none, Incl(0.0), Free),
];

fn stribeck_c(v: &mut Values) {
    v.set_enumeration(cv::SHARED.friction_model, FrictionModel::Stribeck);
}

fn stribeck_p(v: &mut Values) {
    v.set_enumeration(pv::SHARED.friction_model, FrictionModel::Stribeck);
}

fn normal_c(v: &mut Values) {
    v.set_enumeration(cv::SHARED.density, Density::TruncatedNormal);
}

/// An open-loop structure with few realisations (start, stiction, the
/// process and the sample count only matter there).
fn open_loop(v: &mut Values) {
    v.set_enumeration(cv::STRUCTURE, Structure::OpenLoopExpectedSwitching);
    v.set_integer(cv::MC_SAMPLES, 4);
}

/// The initialisation's error for `name` = `x` in `context`, if any.
fn initialise<M: Model>(name: &str, context: Context, x: f64) -> Option<String> {
    let info = M::info();
    let mut v = Values::start(info);
    context(&mut v);
    if let Some(var) = RealVar::of(info, name) {
        v.set_real(var, x);
    } else {
        let var = IntegerVar::of(info, name).expect("a Real or Integer parameter");
        v.set_integer(var, x as i32);
    }
    M::initialize(&v, &Experiment::default(), &Logger::silent())
        .err()
        .map(|e| e.to_string())
}

/// The next representable value beyond `x` in direction `dir` (an Integer's
/// next integer).
fn beyond(x: f64, dir: f64, integer: bool) -> f64 {
    match (integer, dir > 0.0) {
        (true, _) => x + dir,
        (false, true) => x.next_up(),
        (false, false) => x.next_down(),
    }
}

/// A value just inside an exclusive bound `x`, towards `dir`: close, yet far
/// enough that a derived quantity (`a_max = force_max/mass`) stays normal.
fn inside(x: f64, dir: f64) -> f64 {
    x + dir * 1e-9 * x.abs().max(1.0)
}

fn check<M: Model>(ranges: &[Range]) {
    let info: &ModelInfo = M::info();
    let id = info.model_identifier;
    let numeric = info.variables.iter().filter(|v| {
        v.causality == Causality::Parameter
            && matches!(v.ty, VarType::Real { .. } | VarType::Integer { .. })
    });
    for v in numeric {
        let Some(&(name, context, lo, hi)) = ranges.iter().find(|r| r.0 == v.name) else {
            panic!("{id}: `{}` has no expected range here", v.name);
        };
        let integer = matches!(v.ty, VarType::Integer { .. });
        for (bound, declared, dir, side) in [(lo, v.min, -1.0, "min"), (hi, v.max, 1.0, "max")] {
            let what = format!("{id}: {side} of `{name}`");
            match bound {
                Incl(x) | InclRefusedBeyond(x) => {
                    assert_eq!(declared, Some(x), "{what}: declared");
                    if matches!(bound, Incl(_)) {
                        assert_eq!(initialise::<M>(name, context, x), None, "{what}: at {x}");
                    }
                    let past = beyond(x, dir, integer);
                    let e = initialise::<M>(name, context, past);
                    let e = e.unwrap_or_else(|| panic!("{what}: {past} accepted"));
                    assert!(e.contains(&format!("`{name}`")), "{what}: {e}");
                }
                Excl(x) => {
                    assert_eq!(declared, None, "{what}: an exclusive bound is not declared");
                    let e = initialise::<M>(name, context, x);
                    let e = e.unwrap_or_else(|| panic!("{what}: {x} accepted"));
                    assert!(e.contains(&format!("`{name}`")), "{what}: {e}");
                    let near = inside(x, -dir);
                    assert_eq!(
                        initialise::<M>(name, context, near),
                        None,
                        "{what}: at {near}"
                    );
                }
                Free | Joint => assert_eq!(declared, None, "{what}: declared"),
            }
        }
    }
    for r in ranges {
        assert!(info.vr(r.0).is_some(), "{id}: `{}` is no variable", r.0);
    }
}

#[test]
fn the_controller_declares_what_its_core_accepts() {
    check::<Controller>(CONTROLLER);
}

#[test]
fn the_plant_declares_what_its_core_accepts() {
    check::<Plant>(PLANT);
}
