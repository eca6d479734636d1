//! Reading the parameters both FMUs share into the core's types: the
//! friction shape, the density of the level, the process and the seed. The
//! core's constructors validate them; every error is the core's
//! [`ParamError`], naming the parameter by its key (the translational
//! FMU variable's name; [`crate::failure`] renders it in each FMU's names).

use crate::types::{Density, FrictionModel, Process};
use fmi_runtime::{EnumVar, IntegerVar, RealVar, StringVar, Values};
use fmi_schema::{Enumeration, Variable};
use rtoc::bound;
use rtoc::density::{DensityKind, Support};
use rtoc::error::{Key, ParamError, ParamResult};
use rtoc::friction::FrictionShape;
use rtoc::plant::process::ProcessKind;

/// The handles of the parameters both FMUs declare (in each FMU's table at
/// its own value reference), checked against the table when the crate is
/// built.
#[derive(Clone, Copy, Debug)]
pub struct Shared {
    /// `mass`.
    pub mass: RealVar,
    /// `force_max`.
    pub force_max: RealVar,
    /// `friction_model`.
    pub friction_model: EnumVar<FrictionModel>,
    /// `coulomb_ratio`.
    pub coulomb_ratio: RealVar,
    /// `stribeck_velocity`.
    pub stribeck_velocity: RealVar,
    /// `stribeck_exponent`.
    pub stribeck_exponent: RealVar,
    /// `viscous_k`.
    pub viscous_k: RealVar,
    /// `stiction`.
    pub stiction: RealVar,
    /// `nu_min`.
    pub nu_min: RealVar,
    /// `nu_max`.
    pub nu_max: RealVar,
    /// `density`.
    pub density: EnumVar<Density>,
    /// `density_mean`.
    pub density_mean: RealVar,
    /// `density_std`.
    pub density_std: RealVar,
    /// `beta_a`.
    pub beta_a: RealVar,
    /// `beta_b`.
    pub beta_b: RealVar,
    /// `triangular_mode`.
    pub triangular_mode: RealVar,
    /// `density_samples`.
    pub density_samples: StringVar,
    /// `process`.
    pub process: EnumVar<Process>,
    /// `tau`.
    pub tau: RealVar,
    /// `ell`.
    pub ell: RealVar,
    /// `seed`.
    pub seed: IntegerVar,
}

impl Shared {
    /// The shared parameters of the table `vars`.
    pub const fn of(vars: &[Variable]) -> Self {
        Self {
            mass: RealVar::named(vars, "mass"),
            force_max: RealVar::named(vars, "force_max"),
            friction_model: EnumVar::named(vars, "friction_model"),
            coulomb_ratio: RealVar::named(vars, "coulomb_ratio"),
            stribeck_velocity: RealVar::named(vars, "stribeck_velocity"),
            stribeck_exponent: RealVar::named(vars, "stribeck_exponent"),
            viscous_k: RealVar::named(vars, "viscous_k"),
            stiction: RealVar::named(vars, "stiction"),
            nu_min: RealVar::named(vars, "nu_min"),
            nu_max: RealVar::named(vars, "nu_max"),
            density: EnumVar::named(vars, "density"),
            density_mean: RealVar::named(vars, "density_mean"),
            density_std: RealVar::named(vars, "density_std"),
            beta_a: RealVar::named(vars, "beta_a"),
            beta_b: RealVar::named(vars, "beta_b"),
            triangular_mode: RealVar::named(vars, "triangular_mode"),
            density_samples: StringVar::named(vars, "density_samples"),
            process: EnumVar::named(vars, "process"),
            tau: RealVar::named(vars, "tau"),
            ell: RealVar::named(vars, "ell"),
            seed: IntegerVar::named(vars, "seed"),
        }
    }

    /// `friction_model` and its parameters.
    pub fn friction_shape(&self, v: &Values) -> ParamResult<FrictionShape> {
        match item(v, self.friction_model)? {
            FrictionModel::Coulomb => Ok(FrictionShape::Coulomb),
            FrictionModel::Stribeck => FrictionShape::stribeck(
                v.real(self.coulomb_ratio),
                v.real(self.stribeck_velocity),
                v.real(self.stribeck_exponent),
            ),
            FrictionModel::CoulombViscous => {
                FrictionShape::coulomb_viscous(v.real(self.coulomb_ratio), v.real(self.viscous_k))
            }
        }
    }

    /// `density` and its parameters on the support `nu_min`, `nu_max`.
    pub fn density(&self, v: &Values) -> ParamResult<rtoc::density::Density> {
        let support = Support::new(v.real(self.nu_min), v.real(self.nu_max))?;
        let kind = match item(v, self.density)? {
            Density::Uniform => DensityKind::Uniform,
            Density::TruncatedNormal => DensityKind::TruncatedNormal {
                mean: v.real(self.density_mean),
                std: v.real(self.density_std),
            },
            Density::Beta => DensityKind::Beta {
                a: v.real(self.beta_a),
                b: v.real(self.beta_b),
            },
            Density::Triangular => DensityKind::Triangular {
                mode: v.real(self.triangular_mode),
            },
            Density::Empirical => DensityKind::Empirical {
                samples: parse_samples(v.string(self.density_samples))?,
            },
        };
        rtoc::density::Density::new(support, kind)
    }

    /// `process` with `tau` or `ell` (validated by the process constructor).
    pub fn process(&self, v: &Values) -> ParamResult<ProcessKind> {
        Ok(match item(v, self.process)? {
            Process::Constant => ProcessKind::Constant,
            Process::Ou => ProcessKind::Ou {
                tau: v.real(self.tau),
            },
            Process::Position => ProcessKind::Position {
                ell: v.real(self.ell),
            },
        })
    }

    /// `seed`, `0 <= seed`.
    pub fn seed(&self, v: &Values) -> ParamResult<u64> {
        let s = v.integer(self.seed);
        u64::try_from(s)
            .map_err(|_| ParamError::new("seed", s, bound!["0 <= ", Key("seed"), " <= 2147483647"]))
    }
}

/// The item of the Enumeration `var`, or the error naming it and its items.
pub fn item<E: Enumeration>(v: &Values, var: EnumVar<E>) -> ParamResult<E> {
    v.enumeration(var)
        .map_err(|e| ParamError::new(e.variable, e.value, e.allowed))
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

#[cfg(test)]
mod tests {
    use super::*;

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
