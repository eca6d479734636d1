//! Reading the parameters both FMUs share into the core's validated types:
//! the friction shape, the density of the level, the process and the seed.
//! Every error is the core's [`ParamError`], naming the FMU variable.

use fmi2_export::Values;
use rtoc::density::{Density, DensityKind, Support};
use rtoc::error::{ParamError, ParamResult};
use rtoc::friction::FrictionShape;
use rtoc::plant::process::ProcessKind;

/// `a_max = force_max/mass`, the largest acceleration, which both models
/// divide by. `mass` and `force_max` can each be valid while their ratio
/// overflows to `inf` or underflows to 0 (or a subnormal) in `f64`; the error
/// then names both variables instead of the internal `a_max`.
pub fn a_max(mass: f64, force_max: f64) -> ParamResult<f64> {
    let a = force_max / mass;
    if a.is_normal() && a > 0.0 {
        Ok(a)
    } else {
        Err(ParamError::real(
            "force_max",
            force_max,
            format!(
                "force_max/mass = a_max with {:e} <= a_max < inf (mass = {mass:e} gives a_max = {a:e})",
                f64::MIN_POSITIVE
            ),
        ))
    }
}

/// `friction_model` and its parameters.
pub fn friction_shape(v: &Values) -> ParamResult<FrictionShape> {
    match v.enumeration("friction_model") {
        "coulomb" => Ok(FrictionShape::Coulomb),
        "stribeck" => FrictionShape::stribeck(
            v.real("coulomb_ratio"),
            v.real("stribeck_velocity"),
            v.real("stribeck_exponent"),
        ),
        "coulomb_viscous" => {
            FrictionShape::coulomb_viscous(v.real("coulomb_ratio"), v.real("viscous_k"))
        }
        other => Err(ParamError::new(
            "friction_model",
            other,
            "coulomb, stribeck or coulomb_viscous",
        )),
    }
}

/// `nu_min`, `nu_max`.
pub fn support(v: &Values) -> ParamResult<Support> {
    Support::new(v.real("nu_min"), v.real("nu_max"))
}

/// Parses `density_samples`: comma-separated numbers (spaces allowed).
pub fn parse_samples(text: &str) -> ParamResult<Vec<f64>> {
    text.split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            s.parse::<f64>().map_err(|_| {
                ParamError::new(
                    "density_samples",
                    format!("{s:?}"),
                    "comma-separated decimal numbers, e.g. \"0.25, 0.31, 0.29\"",
                )
            })
        })
        .collect()
}

/// `density` and its parameters on the support.
pub fn density(v: &Values) -> ParamResult<Density> {
    let support = support(v)?;
    let kind = match v.enumeration("density") {
        "uniform" => DensityKind::Uniform,
        "truncated_normal" => DensityKind::TruncatedNormal {
            mean: v.real("density_mean"),
            std: v.real("density_std"),
        },
        "beta" => DensityKind::Beta {
            a: v.real("beta_a"),
            b: v.real("beta_b"),
        },
        "triangular" => DensityKind::Triangular {
            mode: v.real("triangular_mode"),
        },
        "empirical" => DensityKind::Empirical {
            samples: parse_samples(v.string("density_samples"))?,
        },
        other => {
            return Err(ParamError::new(
                "density",
                other,
                "uniform, truncated_normal, beta, triangular or empirical",
            ));
        }
    };
    Density::new(support, kind)
}

/// `process` with `tau` or `ell` (validated by the process constructor).
pub fn process(v: &Values) -> ParamResult<ProcessKind> {
    match v.enumeration("process") {
        "constant" => Ok(ProcessKind::Constant),
        "ou" => Ok(ProcessKind::Ou { tau: v.real("tau") }),
        "position" => Ok(ProcessKind::Position { ell: v.real("ell") }),
        other => Err(ParamError::new(
            "process",
            other,
            "constant, ou or position",
        )),
    }
}

/// `seed`, `0 <= seed`.
pub fn seed(v: &Values) -> ParamResult<u64> {
    let s = v.integer("seed");
    u64::try_from(s).map_err(|_| ParamError::new("seed", s, "0 <= seed <= 2147483647"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_max_names_mass_and_force_max_when_their_ratio_leaves_f64() {
        assert_eq!(a_max(2.0, 4.0).unwrap(), 2.0);
        for (mass, force_max) in [(1e-300, 1e300), (1e300, 1e-300), (1e300, 1e-10)] {
            let e = a_max(mass, force_max).unwrap_err();
            assert_eq!(e.name, "force_max");
            assert!(e.allowed.contains("force_max/mass"), "{e}");
            assert!(e.allowed.contains(&format!("mass = {mass:e}")), "{e}");
        }
    }

    #[test]
    fn samples_parse_and_name_their_errors() {
        assert_eq!(
            parse_samples(" 0.25, 0.31 ,0.29").unwrap(),
            vec![0.25, 0.31, 0.29]
        );
        assert_eq!(parse_samples("").unwrap(), Vec::<f64>::new());
        let e = parse_samples("0.2, abc").unwrap_err();
        assert_eq!(e.name, "density_samples");
        assert!(e.value.contains("abc"));
    }
}
