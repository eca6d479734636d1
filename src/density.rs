//! Densities `h` of the friction level on its support `[nu_min, nu_max]`
//! (docs/design.md section 3): uniform, truncated normal, beta, triangular, and an
//! empirical density (a Gaussian kernel density estimate of samples given by
//! the user, renormalised to the support). Each has a CDF `H` and a quantile
//! `H⁻¹`; the Bayes rule [44] is a quantile, and the plant's processes map
//! Gaussian variables through `H⁻¹(Φ(·))`.

use serde::{Deserialize, Serialize};
use statrs::function::{beta as sbeta, erf};

use crate::bound;
use crate::error::{Bound, Key, ParamError, ParamResult, Piece, positive};
use crate::numerics::root::brent;

/// The support of the friction level, `-1 < nu_min <= nu_max < 1` [Theorem 8 (A)].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Support {
    /// `ν−`, the least friction level.
    pub nu_min: f64,
    /// `ν+`, the greatest friction level.
    pub nu_max: f64,
}

/// `-1 < nu_min <= nu_max < 1`, and the `nu_max` given when it is what
/// `nu_min` exceeds.
fn support_bound(nu_max: Option<f64>) -> Bound {
    let mut pieces = vec![
        Piece::from("-1 < "),
        Key("nu_min").into(),
        " <= ".into(),
        Key("nu_max").into(),
        " < 1".into(),
    ];
    if let Some(v) = nu_max {
        pieces.extend([" (".into(), Key("nu_max").into(), format!(" = {v})").into()]);
    }
    pieces.into()
}

impl Support {
    /// A validated support.
    pub fn new(nu_min: f64, nu_max: f64) -> ParamResult<Self> {
        if !(nu_min.is_finite() && nu_min > -1.0 && nu_min < 1.0) {
            return Err(ParamError::new("nu_min", nu_min, support_bound(None)));
        }
        if !(nu_max.is_finite() && nu_max > -1.0 && nu_max < 1.0) {
            return Err(ParamError::new("nu_max", nu_max, support_bound(None)));
        }
        if nu_min > nu_max {
            return Err(ParamError::new(
                "nu_min",
                nu_min,
                support_bound(Some(nu_max)),
            ));
        }
        Ok(Self { nu_min, nu_max })
    }

    /// `ν+ − ν−`.
    pub fn width(&self) -> f64 {
        self.nu_max - self.nu_min
    }

    /// `true` when the level is known exactly (`ν− = ν+`).
    pub fn is_point(&self) -> bool {
        self.nu_min == self.nu_max
    }

    /// `true` when `nu` lies in `[ν−, ν+]`.
    pub fn contains(&self, nu: f64) -> bool {
        (self.nu_min..=self.nu_max).contains(&nu)
    }
}

/// The family of the density and its parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum DensityKind {
    /// Uniform on the support.
    Uniform,
    /// A normal density (`density_mean`, `density_std`) truncated to the support.
    TruncatedNormal {
        /// Mean of the untruncated normal.
        mean: f64,
        /// Standard deviation of the untruncated normal, `> 0`.
        std: f64,
    },
    /// A beta density with shapes (`beta_a`, `beta_b`) scaled to the support.
    Beta {
        /// First shape, `> 0`.
        a: f64,
        /// Second shape, `> 0`.
        b: f64,
    },
    /// A triangular density with its mode (`triangular_mode`) in the support.
    Triangular {
        /// The mode, `nu_min <= mode <= nu_max`.
        mode: f64,
    },
    /// A Gaussian kernel density estimate of `samples` (`density_samples`),
    /// renormalised to the support, bandwidth by Silverman's rule.
    Empirical {
        /// The observed levels, each inside the support.
        samples: Vec<f64>,
    },
}

/// Cached constants of a validated density.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
enum Shape {
    Point,
    Uniform,
    /// Standardised bounds `α, β`; `upper` selects the complementary form,
    /// `z` is the mass `Φ(β) − Φ(α)` (or `Q(α) − Q(β)`).
    TruncatedNormal {
        mean: f64,
        std: f64,
        alpha: f64,
        beta: f64,
        upper: bool,
        z: f64,
    },
    Beta {
        a: f64,
        b: f64,
        ln_beta: f64,
    },
    Triangular {
        mode: f64,
    },
    /// Kernel centres, bandwidth, and the kernel mass inside the support.
    Empirical {
        samples: Vec<f64>,
        bandwidth: f64,
        mass: f64,
    },
}

/// A validated density `h` on a [`Support`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Density {
    support: Support,
    shape: Shape,
}

/// `Φ(x)`, the standard normal CDF.
pub fn std_normal_cdf(x: f64) -> f64 {
    0.5 * erf::erfc(-x / std::f64::consts::SQRT_2)
}

/// `Q(x) = 1 − Φ(x)`, without cancellation for large `x`.
pub fn std_normal_sf(x: f64) -> f64 {
    0.5 * erf::erfc(x / std::f64::consts::SQRT_2)
}

/// `φ(x)`, the standard normal density.
pub fn std_normal_pdf(x: f64) -> f64 {
    (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt()
}

/// `Φ⁻¹(p)` for `0 < p < 1`.
pub fn std_normal_quantile(p: f64) -> f64 {
    -std::f64::consts::SQRT_2 * erf::erfc_inv(2.0 * p)
}

impl Density {
    /// Validates `kind` on `support`.
    pub fn new(support: Support, kind: DensityKind) -> ParamResult<Self> {
        let (lo, hi) = (support.nu_min, support.nu_max);
        let shape = if support.is_point() {
            // A known level: every family collapses to the point mass, but
            // its own parameters must still be sane.
            Self::check_kind(&support, &kind)?;
            Shape::Point
        } else {
            Self::check_kind(&support, &kind)?;
            match kind {
                DensityKind::Uniform => Shape::Uniform,
                DensityKind::TruncatedNormal { mean, std } => {
                    let alpha = (lo - mean) / std;
                    let beta = (hi - mean) / std;
                    let upper = alpha > 0.0;
                    let z = if upper {
                        std_normal_sf(alpha) - std_normal_sf(beta)
                    } else {
                        std_normal_cdf(beta) - std_normal_cdf(alpha)
                    };
                    if z.is_nan() || z <= 1e-300 {
                        return Err(ParamError::new(
                            "density_mean",
                            mean,
                            "a mean within about 37 standard deviations of the support",
                        ));
                    }
                    Shape::TruncatedNormal {
                        mean,
                        std,
                        alpha,
                        beta,
                        upper,
                        z,
                    }
                }
                DensityKind::Beta { a, b } => Shape::Beta {
                    a,
                    b,
                    ln_beta: sbeta::ln_beta(a, b),
                },
                DensityKind::Triangular { mode } => Shape::Triangular { mode },
                DensityKind::Empirical { samples } => {
                    let bandwidth = silverman_bandwidth(&samples, support.width());
                    let mass = samples
                        .iter()
                        .map(|&c| {
                            std_normal_cdf((hi - c) / bandwidth)
                                - std_normal_cdf((lo - c) / bandwidth)
                        })
                        .sum::<f64>()
                        / samples.len() as f64;
                    Shape::Empirical {
                        samples,
                        bandwidth,
                        mass,
                    }
                }
            }
        };
        Ok(Self { support, shape })
    }

    fn check_kind(support: &Support, kind: &DensityKind) -> ParamResult<()> {
        match kind {
            DensityKind::Uniform => Ok(()),
            DensityKind::TruncatedNormal { mean, std } => {
                if !mean.is_finite() {
                    return Err(ParamError::new("density_mean", mean, "a finite number"));
                }
                positive("density_std", *std).map(|_| ())
            }
            DensityKind::Beta { a, b } => {
                positive("beta_a", *a)?;
                positive("beta_b", *b).map(|_| ())
            }
            DensityKind::Triangular { mode } => {
                if mode.is_finite() && support.contains(*mode) {
                    Ok(())
                } else {
                    Err(ParamError::new(
                        "triangular_mode",
                        mode,
                        bound![
                            Key("nu_min"),
                            " <= ",
                            Key("triangular_mode"),
                            " <= ",
                            Key("nu_max"),
                            format!(" ({} .. {})", support.nu_min, support.nu_max)
                        ],
                    ))
                }
            }
            DensityKind::Empirical { samples } => {
                if samples.len() < 2 {
                    return Err(ParamError::new(
                        "density_samples",
                        format!("{} level(s)", samples.len()),
                        "at least two comma-separated levels for the empirical density",
                    ));
                }
                for &s in samples {
                    if !(s.is_finite() && support.contains(s)) {
                        return Err(ParamError::new(
                            "density_samples",
                            s,
                            format!(
                                "levels inside the support [{}, {}]",
                                support.nu_min, support.nu_max
                            ),
                        ));
                    }
                }
                Ok(())
            }
        }
    }

    /// The support `[ν−, ν+]`.
    pub fn support(&self) -> Support {
        self.support
    }

    /// The density `h(ν)` (0 outside the support; infinite at a point mass).
    pub fn pdf(&self, nu: f64) -> f64 {
        let (lo, hi) = (self.support.nu_min, self.support.nu_max);
        if nu < lo || nu > hi {
            return 0.0;
        }
        let w = hi - lo;
        match &self.shape {
            Shape::Point => f64::INFINITY,
            Shape::Uniform => 1.0 / w,
            Shape::TruncatedNormal { mean, std, z, .. } => {
                std_normal_pdf((nu - mean) / std) / (std * z)
            }
            Shape::Beta { a, b, ln_beta } => {
                let y = (nu - lo) / w;
                ((a - 1.0) * y.ln() + (b - 1.0) * (1.0 - y).ln() - ln_beta).exp() / w
            }
            Shape::Triangular { mode } => {
                if nu <= *mode && *mode > lo {
                    2.0 * (nu - lo) / (w * (mode - lo))
                } else {
                    2.0 * (hi - nu) / (w * (hi - mode))
                }
            }
            Shape::Empirical {
                samples,
                bandwidth,
                mass,
            } => {
                samples
                    .iter()
                    .map(|&c| std_normal_pdf((nu - c) / bandwidth))
                    .sum::<f64>()
                    / (samples.len() as f64 * bandwidth * mass)
            }
        }
    }

    /// The CDF `H(ν)`.
    pub fn cdf(&self, nu: f64) -> f64 {
        let (lo, hi) = (self.support.nu_min, self.support.nu_max);
        if nu < lo {
            return 0.0;
        }
        if nu >= hi {
            return 1.0;
        }
        let w = hi - lo;
        let p = match &self.shape {
            Shape::Point => 1.0,
            Shape::Uniform => (nu - lo) / w,
            Shape::TruncatedNormal {
                mean,
                std,
                alpha,
                upper,
                z,
                ..
            } => {
                let x = (nu - mean) / std;
                if *upper {
                    (std_normal_sf(*alpha) - std_normal_sf(x)) / z
                } else {
                    (std_normal_cdf(x) - std_normal_cdf(*alpha)) / z
                }
            }
            Shape::Beta { a, b, .. } => sbeta::beta_reg(*a, *b, ((nu - lo) / w).clamp(0.0, 1.0)),
            Shape::Triangular { mode } => {
                if nu <= *mode {
                    (nu - lo).powi(2) / (w * (mode - lo))
                } else {
                    1.0 - (hi - nu).powi(2) / (w * (hi - mode))
                }
            }
            Shape::Empirical {
                samples,
                bandwidth,
                mass,
            } => {
                samples
                    .iter()
                    .map(|&c| {
                        std_normal_cdf((nu - c) / bandwidth) - std_normal_cdf((lo - c) / bandwidth)
                    })
                    .sum::<f64>()
                    / (samples.len() as f64 * mass)
            }
        };
        p.clamp(0.0, 1.0)
    }

    /// The quantile `H⁻¹(p)`, `0 <= p <= 1`: the least `ν` with `H(ν) >= p`
    /// (`ν−` at `p = 0`, `ν+` at `p = 1`).
    pub fn quantile(&self, p: f64) -> f64 {
        let (lo, hi) = (self.support.nu_min, self.support.nu_max);
        if p.is_nan() {
            return f64::NAN;
        }
        if p <= 0.0 {
            return lo;
        }
        if p >= 1.0 {
            return hi;
        }
        let w = hi - lo;
        let guess = match &self.shape {
            Shape::Point => return lo,
            Shape::Uniform => return lo + p * w,
            Shape::Triangular { mode } => {
                let pm = (mode - lo) / w;
                return if p <= pm {
                    lo + (p * w * (mode - lo)).sqrt()
                } else {
                    hi - ((1.0 - p) * w * (hi - mode)).sqrt()
                };
            }
            Shape::TruncatedNormal {
                mean,
                std,
                alpha,
                beta,
                upper,
                z,
            } => {
                let x = if *upper {
                    -std_normal_quantile(std_normal_sf(*alpha) - p * z)
                } else {
                    std_normal_quantile(std_normal_cdf(*alpha) + p * z)
                };
                (mean + std * x.clamp(*alpha, *beta)).clamp(lo, hi)
            }
            Shape::Beta { a, b, .. } => lo + w * sbeta::inv_beta_reg(*a, *b, p),
            Shape::Empirical { .. } => f64::NAN,
        };
        self.polish_quantile(p, guess)
    }

    /// Refines a quantile guess to full precision with Brent's method on the
    /// CDF, in a bracket around the guess (the whole support when the guess
    /// is unusable).
    fn polish_quantile(&self, p: f64, guess: f64) -> f64 {
        let (lo, hi) = (self.support.nu_min, self.support.nu_max);
        let g = |x: f64| self.cdf(x) - p;
        let (mut a, mut b) = (lo, hi);
        if guess.is_finite() {
            let d = 1e-6 * (hi - lo);
            let (ga, gb) = ((guess - d).max(lo), (guess + d).min(hi));
            if g(ga) <= 0.0 && g(gb) >= 0.0 {
                a = ga;
                b = gb;
            }
        }
        brent(g, a, b, 1e-15 * (1.0 + lo.abs().max(hi.abs())), 200).unwrap_or(guess)
    }

    /// The density's Gaussian factor on its support, `(mean, precision)`:
    /// precision 0 for the uniform density, `1/std²` for the truncated
    /// normal, `None` for the other families (and a point). A Gaussian
    /// likelihood times such a density is again a normal truncated to the
    /// support (the adaptive estimate's posterior in closed form).
    pub fn gaussian_factor(&self) -> Option<(f64, f64)> {
        match &self.shape {
            Shape::Uniform => Some((0.5 * (self.support.nu_min + self.support.nu_max), 0.0)),
            Shape::TruncatedNormal { mean, std, .. } => Some((*mean, 1.0 / (std * std))),
            _ => None,
        }
    }

    /// The mean `E[V]` (numerical for the beta/empirical cases via the
    /// quantile function would be slow; closed forms where they exist).
    pub fn mean(&self) -> f64 {
        let (lo, hi) = (self.support.nu_min, self.support.nu_max);
        let w = hi - lo;
        match &self.shape {
            Shape::Point => lo,
            Shape::Uniform => 0.5 * (lo + hi),
            Shape::TruncatedNormal {
                mean,
                std,
                alpha,
                beta,
                z,
                ..
            } => mean + std * (std_normal_pdf(*alpha) - std_normal_pdf(*beta)) / z,
            Shape::Beta { a, b, .. } => lo + w * a / (a + b),
            Shape::Triangular { mode } => (lo + hi + mode) / 3.0,
            Shape::Empirical { .. } => {
                crate::numerics::quad::integrate(|x| x * self.pdf(x), lo, hi, &[], 0.0, 1e-13, 2000)
                    .value
            }
        }
    }

    /// `H⁻¹(Φ(y))`: the level with the same rank as the standard normal `y`.
    /// Uses the upper tail for `y > 0` so extreme `y` keep their precision.
    pub fn from_gaussian(&self, y: f64) -> f64 {
        let (lo, hi) = (self.support.nu_min, self.support.nu_max);
        match &self.shape {
            Shape::Point => lo,
            Shape::Uniform => {
                if y > 0.0 {
                    hi - std_normal_sf(y) * (hi - lo)
                } else {
                    lo + std_normal_cdf(y) * (hi - lo)
                }
            }
            _ => self.quantile(std_normal_cdf(y)),
        }
    }
}

/// Silverman's rule of thumb, `0.9·min(σ, IQR/1.34)·n^(−1/5)`, with a floor
/// of 1 % of the support width (a single sample or equal samples).
fn silverman_bandwidth(samples: &[f64], width: f64) -> f64 {
    let n = samples.len() as f64;
    let mean = samples.iter().sum::<f64>() / n;
    let var = samples.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    let mut sorted = samples.to_vec();
    sorted.sort_by(f64::total_cmp);
    let q = |p: f64| {
        let pos = p * (n - 1.0);
        let i = pos.floor() as usize;
        let j = (i + 1).min(sorted.len() - 1);
        sorted[i] + (pos - i as f64) * (sorted[j] - sorted[i])
    };
    let iqr = q(0.75) - q(0.25);
    let spread = if iqr > 0.0 {
        var.sqrt().min(iqr / 1.34)
    } else {
        var.sqrt()
    };
    (0.9 * spread * n.powf(-0.2)).max(0.01 * width)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::quad::integrate;

    fn support() -> Support {
        Support::new(0.1, 0.5).unwrap()
    }

    fn all_kinds() -> Vec<DensityKind> {
        vec![
            DensityKind::Uniform,
            DensityKind::TruncatedNormal {
                mean: 0.25,
                std: 0.1,
            },
            DensityKind::TruncatedNormal {
                mean: 0.9,
                std: 0.05,
            },
            DensityKind::Beta { a: 2.0, b: 5.0 },
            DensityKind::Beta { a: 0.5, b: 0.5 },
            DensityKind::Triangular { mode: 0.2 },
            DensityKind::Triangular { mode: 0.1 },
            DensityKind::Empirical {
                samples: vec![0.2, 0.22, 0.3, 0.31, 0.45],
            },
        ]
    }

    #[test]
    fn support_is_validated_with_names() {
        assert_eq!(Support::new(-1.0, 0.5).unwrap_err().name, "nu_min");
        assert_eq!(Support::new(0.0, 1.0).unwrap_err().name, "nu_max");
        assert_eq!(Support::new(0.5, 0.4).unwrap_err().name, "nu_min");
        assert_eq!(Support::new(f64::NAN, 0.4).unwrap_err().name, "nu_min");
        assert!(Support::new(0.3, 0.3).unwrap().is_point());
    }

    #[test]
    fn density_parameters_are_validated_with_names() {
        let s = support();
        let bad = [
            (
                DensityKind::TruncatedNormal {
                    mean: 0.3,
                    std: 0.0,
                },
                "density_std",
            ),
            (
                DensityKind::TruncatedNormal {
                    mean: f64::INFINITY,
                    std: 0.1,
                },
                "density_mean",
            ),
            (
                DensityKind::TruncatedNormal {
                    mean: 100.0,
                    std: 0.01,
                },
                "density_mean",
            ),
            (DensityKind::Beta { a: -1.0, b: 1.0 }, "beta_a"),
            (
                DensityKind::Beta {
                    a: 1.0,
                    b: f64::NAN,
                },
                "beta_b",
            ),
            (DensityKind::Triangular { mode: 0.6 }, "triangular_mode"),
            (
                DensityKind::Empirical { samples: vec![] },
                "density_samples",
            ),
            (
                DensityKind::Empirical {
                    samples: vec![0.2, 0.7],
                },
                "density_samples",
            ),
        ];
        for (kind, name) in bad {
            assert_eq!(
                Density::new(s, kind.clone()).unwrap_err().name,
                name,
                "{kind:?}"
            );
        }
    }

    /// Kinds whose pdf is bounded, so plain quadrature applies.
    fn bounded_kinds() -> Vec<DensityKind> {
        all_kinds()
            .into_iter()
            .filter(|k| !matches!(k, DensityKind::Beta { a, b } if *a < 1.0 || *b < 1.0))
            .collect()
    }

    #[test]
    fn pdf_integrates_to_one_and_cdf_is_its_integral() {
        for kind in bounded_kinds() {
            let d = Density::new(support(), kind.clone()).unwrap();
            for x in [0.15, 0.2, 0.33, 0.47] {
                let q = integrate(|v| d.pdf(v), 0.1, x, &[0.2], 0.0, 1e-12, 4000);
                assert!(
                    (q.value - d.cdf(x)).abs() < 1e-8,
                    "{kind:?} at {x}: {} vs {}",
                    q.value,
                    d.cdf(x)
                );
            }
            assert_eq!(d.cdf(0.5), 1.0);
            assert_eq!(d.cdf(0.0), 0.0);
        }
    }

    #[test]
    fn quantile_inverts_cdf_to_full_precision() {
        for kind in all_kinds() {
            let d = Density::new(support(), kind.clone()).unwrap();
            for i in 1..100 {
                let p = i as f64 / 100.0;
                let x = d.quantile(p);
                assert!((d.cdf(x) - p).abs() < 1e-12, "{kind:?} p={p} x={x}");
            }
            assert_eq!(d.quantile(0.0), 0.1);
            assert_eq!(d.quantile(1.0), 0.5);
        }
    }

    #[test]
    fn closed_form_quantiles() {
        let s = support();
        let w = 0.4;
        // uniform
        let d = Density::new(s, DensityKind::Uniform).unwrap();
        assert!((d.quantile(0.25) - 0.2).abs() < 1e-15);
        // beta(2, 1): H(y) = y², quantile sqrt(p)
        let d = Density::new(s, DensityKind::Beta { a: 2.0, b: 1.0 }).unwrap();
        for p in [0.01, 0.3, 0.5, 0.9, 0.999] {
            assert!(
                (d.quantile(p) - (0.1 + w * p.sqrt())).abs() < 1e-14,
                "p={p}"
            );
        }
        // beta(1, 2): quantile 1 − sqrt(1 − p)
        let d = Density::new(s, DensityKind::Beta { a: 1.0, b: 2.0 }).unwrap();
        for p in [0.01, 0.3, 0.5, 0.9] {
            assert!((d.quantile(p) - (0.1 + w * (1.0 - (1.0 - p).sqrt()))).abs() < 1e-14);
        }
        // beta(1/2, 1/2) is the arcsine law: H(y) = (2/π)·asin(sqrt(y))
        let d = Density::new(s, DensityKind::Beta { a: 0.5, b: 0.5 }).unwrap();
        for p in [0.01, 0.3, 0.5, 0.9] {
            let y = (p * std::f64::consts::FRAC_PI_2).sin().powi(2);
            assert!((d.quantile(p) - (0.1 + w * y)).abs() < 1e-13, "p={p}");
        }
        assert!((d.mean() - 0.3).abs() < 1e-15);
        // symmetric triangular: median at the mode
        let d = Density::new(s, DensityKind::Triangular { mode: 0.3 }).unwrap();
        assert!((d.quantile(0.5) - 0.3).abs() < 1e-15);
        assert!((d.quantile(0.125) - (0.1 + (0.125f64 * 0.4 * 0.2).sqrt())).abs() < 1e-15);
        // truncated normal symmetric about the centre of the support: median = mean
        let d = Density::new(
            s,
            DensityKind::TruncatedNormal {
                mean: 0.3,
                std: 0.07,
            },
        )
        .unwrap();
        assert!((d.quantile(0.5) - 0.3).abs() < 1e-14);
        // far-away mean (upper branch) still exact: the CDF at the quantile
        let d = Density::new(
            s,
            DensityKind::TruncatedNormal {
                mean: 2.0,
                std: 0.1,
            },
        )
        .unwrap();
        let x = d.quantile(0.5);
        assert!((d.cdf(x) - 0.5).abs() < 1e-12 && x > 0.45);
        // a point support is deterministic
        let d = Density::new(
            Support::new(0.3, 0.3).unwrap(),
            DensityKind::Beta { a: 2.0, b: 2.0 },
        )
        .unwrap();
        assert_eq!(d.quantile(0.77), 0.3);
        assert_eq!(d.mean(), 0.3);
    }

    #[test]
    fn means_match_quadrature() {
        for kind in bounded_kinds() {
            let d = Density::new(support(), kind.clone()).unwrap();
            let q = integrate(|v| v * d.pdf(v), 0.1, 0.5, &[0.2], 0.0, 1e-13, 4000);
            assert!((q.value - d.mean()).abs() < 1e-8, "{kind:?}");
        }
    }

    #[test]
    fn gaussian_mapping_keeps_ranks_and_tails() {
        let d = Density::new(support(), DensityKind::Uniform).unwrap();
        assert!((d.from_gaussian(0.0) - 0.3).abs() < 1e-15);
        assert!(d.from_gaussian(9.0) <= 0.5 && d.from_gaussian(9.0) > 0.5 - 1e-15);
        assert!(d.from_gaussian(-3.0) > 0.1);
        let t = Density::new(support(), DensityKind::Triangular { mode: 0.2 }).unwrap();
        assert!((t.cdf(t.from_gaussian(0.7)) - std_normal_cdf(0.7)).abs() < 1e-14);
    }
}
