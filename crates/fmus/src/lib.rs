//! The two FMUs: variable tables and glue to the mathematics.
//!
//! Each FMU is a module with its variable table (`variables.rs`, the single
//! source of truth of its interface, docs/design.md section 6) and its model (`model.rs`,
//! the glue from variables to the mathematics). What both FMUs share is
//! declared once here, so that a parameter means the same thing, with the
//! same name, unit and start value, in both: the units, the friction and
//! density parameters, and (in [`types`]) the enumeration types, as Rust
//! enums. [`rotational`] makes the rotational twins of both FMUs from the
//! same tables and glue, by a mapping of names, units and descriptions.

pub mod controller;
pub mod failure;
pub mod params;
pub mod plant;
pub mod rotational;
pub mod types;

use fmi_schema::{ModelInfo, Unit};

/// Both FMUs.
pub fn all() -> [&'static ModelInfo; 2] {
    [&controller::variables::INFO, &plant::variables::INFO]
}

/// The units of both FMUs (`UnitDefinitions`).
pub const UNITS: &[Unit] = &[
    Unit {
        name: "m",
        kg: 0,
        m: 1,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "m/s",
        kg: 0,
        m: 1,
        s: -1,
        rad: 0,
    },
    Unit {
        name: "m/s2",
        kg: 0,
        m: 1,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "N",
        kg: 1,
        m: 1,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "kg",
        kg: 1,
        m: 0,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "s",
        kg: 0,
        m: 0,
        s: 1,
        rad: 0,
    },
    Unit {
        name: "s/m",
        kg: 0,
        m: -1,
        s: 1,
        rad: 0,
    },
];

/// The simulated span and communication step both FMUs suggest.
pub const DEFAULT_EXPERIMENT: fmi_schema::DefaultExperiment = fmi_schema::DefaultExperiment {
    start_time: 0.0,
    stop_time: 5.0,
    step_size: 1e-3,
};

/// The variables both FMUs declare, identical in name, type, unit, start and meaning.
///
/// Declared ranges (`min`, `max`) are exactly what the core accepts where
/// the bound is inclusive. FMI 2.0 has only inclusive bounds, so a bound
/// the core excludes (`0 < mass`, `-1 < nu_min`) is not declared at all and
/// is stated in the description instead: declaring `min="0"` would promise
/// a value the core refuses, and the nearest accepted double
/// (`4.9e-324`, `-0.9999999999999999`) reads as noise in a tool's dialog
/// and says less than the description. The core's error at
/// `fmi2ExitInitializationMode` names the variable and the exclusive
/// bound. `crates/fmus/tests/declared_ranges.rs` checks every bound.
pub mod shared {
    use crate::types::{Density, FrictionModel, Process};
    use fmi_schema::{Enumeration, Variable};

    /// `mass`.
    pub const MASS: Variable = Variable::parameter_real(
        "mass",
        1.0,
        "kg",
        "Mass m of the moving body (kg), 0 < mass. With force_max it sets the largest acceleration a_max = force_max/mass.",
    );

    /// `force_max`.
    pub const FORCE_MAX: Variable = Variable::parameter_real(
        "force_max",
        1.0,
        "N",
        "Actuator force limit (N), 0 < force_max: the force at u = +-1. Friction is a fraction of it: friction force = force_max V f(velocity).",
    );

    /// `friction_model`.
    pub const FRICTION_MODEL: Variable = Variable::parameter_enumeration(
        "friction_model",
        FrictionModel::TYPE.name,
        FrictionModel::Coulomb.item_name(),
        "Friction shape f(velocity): coulomb (sign), stribeck (peak 1 at rest falling to coulomb_ratio) or coulomb_viscous (coulomb_ratio + viscous_k|velocity|, at most 1).",
    );

    /// `coulomb_ratio`.
    pub const COULOMB_RATIO: Variable = Variable::parameter_real(
        "coulomb_ratio",
        0.5,
        "",
        "Coulomb share c of the shape: the high-speed value of f for stribeck (0 < c <= 1), its value at rest for coulomb_viscous (0 <= c <= 1). Unused by coulomb.",
    )
    .min(0.0)
    .max(1.0);

    /// `stribeck_velocity`.
    pub const STRIBECK_VELOCITY: Variable = Variable::parameter_real(
        "stribeck_velocity",
        0.1,
        "m/s",
        "Stribeck velocity z_s (m/s), > 0: the speed over which static friction falls to Coulomb friction (stribeck only).",
    );

    /// `stribeck_exponent`.
    pub const STRIBECK_EXPONENT: Variable = Variable::parameter_real(
        "stribeck_exponent",
        2.0,
        "",
        "Stribeck exponent delta, > 0: f = sign(z)(c + (1 - c) exp(-(|z|/z_s)^delta)); 2 = Gaussian fall (stribeck only).",
    );

    /// `viscous_k`.
    pub const VISCOUS_K: Variable = Variable::parameter_real(
        "viscous_k",
        1.0,
        "s/m",
        "Viscous slope k (s/m), >= 0: f = sign(z) min(1, c + k|z|) (coulomb_viscous only).",
    )
    .min(0.0);

    /// `stiction`.
    pub const STICTION: Variable = Variable::parameter_real(
        "stiction",
        1.0,
        "",
        "Stiction factor s, >= 0: at rest the body stays stuck while |u| <= s max(V, 0) and breaks away once |u| exceeds it; 1 = static friction equal to the peak sliding friction.",
    )
    .min(0.0);

    /// `nu_min`.
    pub const NU_MIN: Variable = Variable::parameter_real(
        "nu_min",
        0.2,
        "",
        "Lower bound nu- of the friction level V (friction force / force_max at f = 1), -1 < nu_min <= nu_max.",
    );

    /// `nu_max`.
    pub const NU_MAX: Variable = Variable::parameter_real(
        "nu_max",
        0.4,
        "",
        "Upper bound nu+ of the friction level V, nu_min <= nu_max < 1.",
    );

    /// `density`.
    pub const DENSITY: Variable = Variable::parameter_enumeration(
        "density",
        Density::TYPE.name,
        Density::Uniform.item_name(),
        "Density h of the friction level on [nu_min, nu_max]: uniform, truncated_normal (density_mean, density_std), beta (beta_a, beta_b), triangular (triangular_mode) or empirical (density_samples).",
    );

    /// `density_mean`.
    pub const DENSITY_MEAN: Variable = Variable::parameter_real(
        "density_mean",
        0.3,
        "",
        "Mean of the normal before truncation to [nu_min, nu_max] (truncated_normal only).",
    );

    /// `density_std`.
    pub const DENSITY_STD: Variable = Variable::parameter_real(
        "density_std",
        0.05,
        "",
        "Standard deviation of the normal before truncation, > 0 (truncated_normal only).",
    );

    /// `beta_a`.
    pub const BETA_A: Variable = Variable::parameter_real(
        "beta_a",
        2.0,
        "",
        "Shape parameter a of the beta density, > 0 (beta only).",
    );

    /// `beta_b`.
    pub const BETA_B: Variable = Variable::parameter_real(
        "beta_b",
        2.0,
        "",
        "Shape parameter b of the beta density, > 0 (beta only).",
    );

    /// `triangular_mode`.
    pub const TRIANGULAR_MODE: Variable = Variable::parameter_real(
        "triangular_mode",
        0.3,
        "",
        "Mode of the triangular density, nu_min <= triangular_mode <= nu_max (triangular only).",
    );

    /// `density_samples`.
    pub const DENSITY_SAMPLES: Variable = Variable::parameter_string(
        "density_samples",
        "",
        "Observed friction levels for the empirical density: comma-separated numbers in [nu_min, nu_max], at least two, e.g. \"0.25, 0.31, 0.29\" (empirical only).",
    );

    /// `process`.
    pub const PROCESS: Variable = Variable::parameter_enumeration(
        "process",
        Process::TYPE.name,
        Process::Constant.item_name(),
        "Friction-level process V(t): constant (one draw from the density at initialisation), ou (stationary with marginal density h, correlation time tau) or position (varies along the guideway, correlation length ell).",
    );

    /// `tau`.
    pub const TAU: Variable = Variable::parameter_real(
        "tau",
        1.0,
        "s",
        "Correlation time of the ou process (s), >= 1e-5 (process = ou only).",
    )
    .min(rtoc::plant::process::TAU_MIN);

    /// `ell`.
    pub const ELL: Variable = Variable::parameter_real(
        "ell",
        0.5,
        "m",
        "Correlation length of the position process (m), >= 1e-5 (process = position only).",
    )
    .min(rtoc::plant::process::ELL_MIN);
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use super::*;
    use fmi_runtime::{Instance, Logger, Model, Status};
    use fmi_schema::description::Variables;
    use fmi_schema::xml::fmi2::model_description;
    use fmi_schema::{Standard, VarType};

    #[test]
    fn the_tables_are_valid() {
        for info in all() {
            assert_eq!(
                info.check(),
                Vec::<String>::new(),
                "{}",
                info.model_identifier
            );
        }
    }

    #[test]
    fn the_committed_model_descriptions_are_current() {
        for info in rotational::all() {
            let path = format!(
                "{}/../../modelDescription/{}.xml",
                env!("CARGO_MANIFEST_DIR"),
                info.model_identifier
            );
            let committed = std::fs::read_to_string(&path).unwrap_or_default();
            assert!(
                committed == model_description(info),
                "{path} differs from the variable table of {}: run `cargo xtask gen` (or `cargo xtask build`) and commit the result",
                info.model_identifier
            );
        }
        type Description = fn(&ModelInfo) -> String;
        let fronts: [(&str, Description); 2] = [
            ("", model_description),
            ("fmi3/", fmi_schema::xml::fmi3::model_description),
        ];
        for info in all() {
            for (dir, description) in fronts {
                let path = format!(
                    "{}/../../modelDescription/{dir}{}.xml",
                    env!("CARGO_MANIFEST_DIR"),
                    info.model_identifier
                );
                let committed = std::fs::read_to_string(&path).unwrap_or_default();
                assert!(
                    committed == description(info),
                    "{path} differs from the variable table of {}: run `cargo xtask gen` (or `cargo xtask build`) and commit the result",
                    info.model_identifier
                );
            }
        }
    }

    /// What the XML says of a variable: causality, type element, unit, description.
    type Parsed = BTreeMap<String, (String, String, Option<String>, String)>;

    fn parse(xml: &str) -> (Parsed, BTreeMap<String, Vec<String>>) {
        let read = Variables::parse(xml).expect("a readable model description");
        let vars = read
            .iter()
            .map(|v| {
                let ty = v.kind.type_name().to_string();
                let description = v.description.clone().unwrap_or_default();
                (
                    v.name.clone(),
                    (v.causality.clone(), ty, v.unit.clone(), description),
                )
            })
            .collect();
        let enums = read
            .enumerations()
            .iter()
            .map(|(t, items)| (t.clone(), items.iter().map(|(n, _)| n.clone()).collect()))
            .collect();
        (vars, enums)
    }

    /// docs/design.md section 6: (name, causality, type, unit).
    const CONTROLLER: &[(&str, &str, &str, Option<&str>)] = &[
        ("position", "input", "Real", Some("m")),
        ("velocity", "input", "Real", Some("m/s")),
        ("target_position", "input", "Real", Some("m")),
        ("target_velocity", "input", "Real", Some("m/s")),
        ("u", "output", "Real", None),
        ("force", "output", "Real", Some("N")),
        ("region", "output", "Integer", None),
        ("reached", "output", "Boolean", None),
        ("nu_hat", "output", "Real", None),
        ("switch_count", "output", "Integer", None),
        ("structure", "parameter", "Enumeration", None),
        ("mass", "parameter", "Real", Some("kg")),
        ("force_max", "parameter", "Real", Some("N")),
        ("friction_model", "parameter", "Enumeration", None),
        ("coulomb_ratio", "parameter", "Real", None),
        ("stribeck_velocity", "parameter", "Real", Some("m/s")),
        ("stribeck_exponent", "parameter", "Real", None),
        ("viscous_k", "parameter", "Real", Some("s/m")),
        ("nu_min", "parameter", "Real", None),
        ("nu_max", "parameter", "Real", None),
        ("density", "parameter", "Enumeration", None),
        ("density_mean", "parameter", "Real", None),
        ("density_std", "parameter", "Real", None),
        ("beta_a", "parameter", "Real", None),
        ("beta_b", "parameter", "Real", None),
        ("triangular_mode", "parameter", "Real", None),
        ("density_samples", "parameter", "String", None),
        ("rule", "parameter", "Enumeration", None),
        ("loss_p", "parameter", "Real", None),
        ("loss_q", "parameter", "Real", None),
        ("nu_hat_fixed", "parameter", "Real", None),
        ("nu_tilde_offset", "parameter", "Real", None),
        ("velocity_limit", "parameter", "Real", Some("m/s")),
        ("velocity_limit_tilde", "parameter", "Real", Some("m/s")),
        ("position_tolerance", "parameter", "Real", Some("m")),
        ("velocity_tolerance", "parameter", "Real", Some("m/s")),
        ("actuator", "parameter", "Enumeration", None),
        ("sample_period", "parameter", "Real", Some("s")),
        ("start_position", "parameter", "Real", Some("m")),
        ("start_velocity", "parameter", "Real", Some("m/s")),
        ("process", "parameter", "Enumeration", None),
        ("tau", "parameter", "Real", Some("s")),
        ("ell", "parameter", "Real", Some("m")),
        ("mc_samples", "parameter", "Integer", None),
        ("seed", "parameter", "Integer", None),
        ("adaptation", "parameter", "Enumeration", None),
        ("credibility", "parameter", "Real", None),
        ("adaptation_noise", "parameter", "Real", Some("m/s")),
        ("nu_mean", "output", "Real", None),
        ("nu_std", "output", "Real", None),
        ("mass_min", "parameter", "Real", Some("kg")),
        ("mass_max", "parameter", "Real", Some("kg")),
        ("mass_mean", "output", "Real", Some("kg")),
        ("mass_std", "output", "Real", Some("kg")),
    ];

    /// docs/design.md section 6: (name, causality, type, unit).
    const PLANT: &[(&str, &str, &str, Option<&str>)] = &[
        ("force", "input", "Real", Some("N")),
        ("position", "output", "Real", Some("m")),
        ("velocity", "output", "Real", Some("m/s")),
        ("acceleration", "output", "Real", Some("m/s2")),
        ("friction_force", "output", "Real", Some("N")),
        ("nu", "output", "Real", None),
        ("stuck", "output", "Boolean", None),
        ("mass", "parameter", "Real", Some("kg")),
        ("force_max", "parameter", "Real", Some("N")),
        ("position_start", "parameter", "Real", Some("m")),
        ("velocity_start", "parameter", "Real", Some("m/s")),
        ("friction_model", "parameter", "Enumeration", None),
        ("coulomb_ratio", "parameter", "Real", None),
        ("stribeck_velocity", "parameter", "Real", Some("m/s")),
        ("stribeck_exponent", "parameter", "Real", None),
        ("viscous_k", "parameter", "Real", Some("s/m")),
        ("stiction", "parameter", "Real", None),
        ("nu_min", "parameter", "Real", None),
        ("nu_max", "parameter", "Real", None),
        ("density", "parameter", "Enumeration", None),
        ("density_mean", "parameter", "Real", None),
        ("density_std", "parameter", "Real", None),
        ("beta_a", "parameter", "Real", None),
        ("beta_b", "parameter", "Real", None),
        ("triangular_mode", "parameter", "Real", None),
        ("density_samples", "parameter", "String", None),
        ("process", "parameter", "Enumeration", None),
        ("tau", "parameter", "Real", Some("s")),
        ("ell", "parameter", "Real", Some("m")),
        ("seed", "parameter", "Integer", None),
        ("actuator_time_constant", "parameter", "Real", Some("s")),
        ("tolerance", "parameter", "Real", None),
    ];

    /// docs/design.md section 6, the enumeration types and their items.
    const ENUMERATIONS: &[(&str, &[&str])] = &[
        (
            "structure",
            &[
                "open_loop_expected_control",
                "open_loop_expected_switching",
                "closed_loop_bang_bang",
                "closed_loop_continuous",
                "closed_loop_boundary_layer",
            ],
        ),
        (
            "friction_model",
            &["coulomb", "stribeck", "coulomb_viscous"],
        ),
        (
            "density",
            &[
                "uniform",
                "truncated_normal",
                "beta",
                "triangular",
                "empirical",
            ],
        ),
        (
            "rule",
            &[
                "bayes",
                "minimax_no_overshoot",
                "minimax_no_sliding",
                "minimax",
                "fixed",
            ],
        ),
        ("process", &["constant", "ou", "position"]),
        ("actuator", &["proportional", "on_off"]),
        ("adaptation", &["none", "posterior"]),
    ];

    #[test]
    fn every_variable_of_spec_section_6_is_in_the_xml() {
        for (info, expected) in [
            (&controller::variables::INFO, CONTROLLER),
            (&plant::variables::INFO, PLANT),
        ] {
            let (vars, enums) = parse(&model_description(info));
            for &(name, causality, ty, unit) in expected {
                let id = info.model_identifier;
                let Some((c, t, u, d)) = vars.get(name) else {
                    panic!("{id}: `{name}` missing");
                };
                assert_eq!((c.as_str(), t.as_str()), (causality, ty), "{id}: `{name}`");
                assert_eq!(u.as_deref(), unit, "{id}: unit of `{name}`");
                assert!(
                    d.len() > 20,
                    "{id}: `{name}` needs a real description, has {d:?}"
                );
            }
            for (t, items) in enums {
                let spec = ENUMERATIONS
                    .iter()
                    .find(|(n, _)| *n == t)
                    .expect("an enumeration of the interface");
                assert_eq!(items, spec.1, "items of `{t}`");
            }
        }
    }

    #[test]
    fn start_values_are_the_specified_defaults() {
        let real = |info: &'static ModelInfo, name: &str| match info
            .variable(info.vr(name).unwrap())
            .unwrap()
            .ty
        {
            VarType::Real { start } => start.unwrap(),
            _ => panic!("{name}"),
        };
        let item = |info: &'static ModelInfo, name: &str| match info
            .variable(info.vr(name).unwrap())
            .unwrap()
            .ty
        {
            VarType::Enumeration { start, .. } => start.unwrap(),
            _ => panic!("{name}"),
        };
        let c = &controller::variables::INFO;
        for (name, x) in [
            ("target_position", 1.0),
            ("mass", 1.0),
            ("force_max", 1.0),
            ("coulomb_ratio", 0.5),
            ("stribeck_velocity", 0.1),
            ("stribeck_exponent", 2.0),
            ("viscous_k", 1.0),
            ("nu_min", 0.2),
            ("nu_max", 0.4),
            ("density_mean", 0.3),
            ("density_std", 0.05),
            ("beta_a", 2.0),
            ("beta_b", 2.0),
            ("triangular_mode", 0.3),
            ("loss_p", 1.0),
            ("loss_q", 1.0),
            ("nu_hat_fixed", 0.3),
            ("nu_tilde_offset", 0.1),
            ("velocity_limit", 0.0),
            ("position_tolerance", 1e-3),
            ("velocity_tolerance", 1e-3),
            ("sample_period", 0.0),
            ("tau", 1.0),
            ("ell", 0.5),
        ] {
            assert_eq!(real(c, name), x, "{name}");
        }
        for (name, x) in [
            ("structure", "closed_loop_bang_bang"),
            ("friction_model", "coulomb"),
            ("density", "uniform"),
            ("rule", "bayes"),
            ("actuator", "proportional"),
            ("process", "constant"),
        ] {
            assert_eq!(item(c, name), x, "{name}");
        }
        let p = &plant::variables::INFO;
        for (name, x) in [
            ("force", 0.0),
            ("stiction", 1.0),
            ("actuator_time_constant", 0.0),
            ("tolerance", 1e-9),
        ] {
            assert_eq!(real(p, name), x, "{name}");
        }
        for info in all() {
            let d = info.default_experiment;
            assert_eq!((d.start_time, d.stop_time, d.step_size), (0.0, 5.0, 1e-3));
        }
    }

    /// The drive chain's parameters: the plant's chain and what the
    /// controller is told about it.
    const DRIVE_CHAIN: [&str; 4] = [
        "dead_time",
        "actuator_time_constant",
        "position_noise",
        "velocity_noise",
    ];

    #[test]
    fn shared_names_mean_the_same_in_both_fmus() {
        let (c, p) = (&controller::variables::INFO, &plant::variables::INFO);
        let mut shared = 0;
        for v in c
            .variables
            .iter()
            .filter(|v| v.causality == fmi_schema::Causality::Parameter)
        {
            let Some(w) = p.variables.iter().find(|w| w.name == v.name) else {
                continue;
            };
            shared += 1;
            if v.name == "seed" {
                assert_eq!(v.ty, w.ty);
                continue;
            }
            if DRIVE_CHAIN.contains(&v.name) {
                // the plant has the chain, the controller is told it: the
                // same quantity, unit and default, described for each side
                assert_eq!(
                    (v.ty, v.unit, v.min, v.causality),
                    (w.ty, w.unit, w.min, w.causality),
                    "`{}` differs between the FMUs",
                    v.name
                );
                continue;
            }
            assert_eq!(v, w, "`{}` differs between the FMUs", v.name);
        }
        assert!(shared >= 20, "{shared}");
    }

    fn run<M: Model>(steps: u32) -> Instance<M> {
        let mut inst = Instance::<M>::new(M::info().guid(), Logger::silent()).unwrap();
        assert_eq!(inst.setup_experiment(None, 0.0, Some(5.0)), Status::OK);
        assert_eq!(inst.enter_initialization_mode(), Status::OK);
        assert_eq!(inst.exit_initialization_mode(), Status::OK);
        for n in 0..steps {
            assert_eq!(inst.do_step(f64::from(n) * 1e-3, 1e-3), Status::OK);
        }
        inst
    }

    #[test]
    fn both_models_run_with_their_defaults() {
        let c = run::<controller::Controller>(10);
        assert_eq!(
            c.values().real(controller::variables::var::U),
            1.0,
            "from rest at 0 towards 1: accelerate"
        );
        assert_eq!(c.values().real(controller::variables::var::FORCE), 1.0);
        let p = run::<plant::Plant>(10);
        assert_eq!(p.values().real(plant::variables::var::POSITION), 0.0);
        assert!(p.values().boolean(plant::variables::var::STUCK));
    }

    #[test]
    fn the_parameter_reference_lists_every_variable() {
        for info in all() {
            let (md, html) = (
                fmi_schema::docs::markdown(info),
                fmi_schema::docs::html(info, Standard::Fmi2),
            );
            for v in info.variables {
                assert!(md.contains(&format!("`{}`", v.name)), "{}", v.name);
                assert!(
                    html.contains(&format!("<code>{}</code>", v.name)),
                    "{}",
                    v.name
                );
            }
        }
    }
}
