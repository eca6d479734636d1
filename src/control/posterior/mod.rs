//! The adaptive estimate: the posterior of the friction level during the
//! manoeuvre (docs/design.md section 9; beyond the paper, which fixes `ν̂`
//! before the motion and names an adaptive structure as further work).
//!
//! **Likelihood.** While the body moves in one direction the velocity
//! readings of a *motion segment* follow the controller's own model,
//!
//! ```text
//! y_j = v0 + A_j − ν·B_j + n_j,   A_j = a_max Σ h_i u_i,   B_j = a_max Σ h_i f̄_i
//! ```
//!
//! (`u_i` the controller's own output over step `i`, `f̄_i` the mean friction
//! shape along it by Simpson's rule on the readings, `n_j` independent
//! reading noise of standard deviation `σ`, `v0` the unknown velocity at the
//! segment's start). The likelihood is that of the *readings*, not of
//! independent differences `Δy`: neighbouring differences share a reading's
//! noise, and treating them as independent leaves the posterior about `√N`
//! too wide. With `v0` integrated out under a flat prior, the segment's
//! likelihood is Gaussian in `ν` with precision
//! `(S_BB − S_B²/W)/σ²` and precision·mean `−(S_rB − S_r S_B/W)/σ²`, where
//! `r_j = y_j − A_j` and `W, S_r, S_B, S_BB, S_rB` are running sums: a
//! handful of numbers per segment, tens of flops per step. Closed segments
//! add their precision and precision·mean to the evidence.
//!
//! **Stuck steps.** A step counts only when both its readings show motion in
//! the same direction, beyond `3σ` from rest. A step at rest, a breakaway
//! or a stop says nothing about `ν` through this model (sticking only says
//! `|u| <= ν·f(0+)`, which is uninformative for a controller that pushes
//! with more than any level of the support); it ends the segment and adds
//! nothing, so the estimate is not biased by when the body happens to stop.
//!
//! **Posterior.** Prior density `h` on `[ν−, ν+]` times the Gaussian
//! likelihood `N(m, s²)`:
//!
//! * uniform and truncated-normal priors: a normal truncated to the support,
//!   in closed form (the standard normal CDF and its inverse; for a
//!   likelihood many `s` outside the support, the truncated exponential it
//!   tends to, relative error `O(s²/d²)`, `d` the distance to the support);
//! * beta, triangular and empirical priors: the product on 128 cells of the
//!   window of the support where the likelihood is within `e^{−18}` of its
//!   largest value there (`m ± 6s` inside the support; 18 decay lengths at
//!   the nearer end when `m` lies beyond it), midpoint rule: mean and standard
//!   deviation within 0.5 % of a posterior standard deviation, the CDF at a
//!   quantile within 0.005 (tested against adaptive quadrature). The same
//!   grid serves the first steps of the normal priors, while the likelihood
//!   is wider than the support (the closed form would cancel there).
//!
//! **Rules** applied to the posterior: `bayes` its quantile of order
//! `p/(p+q)`; `minimax_no_overshoot` its lower credible bound, the quantile
//! of order `1 − credibility`; `minimax_no_sliding` the upper bound (order
//! `credibility`); `minimax` the finite-loss combination of the two bounds,
//! `(p·upper + q·lower)/(p + q)` [37]; `fixed` is not adapted.
//!
//! **Time-varying levels.** For the `ou` process (correlation time `τ`) and
//! the `position` process (correlation length `ℓ`) the level is tracked by a
//! Kalman filter of `(velocity, level)`: the level an Ornstein–Uhlenbeck
//! process with the prior's mean `μ` and variance `σ_p²`, autocorrelation
//! `e^{−h/τ}` over a step (`e^{−|Δx|/ℓ}` along the path), the velocity the
//! model's above, the readings with noise `σ`. It forgets toward the prior
//! (at rest the level's estimate relaxes to `μ`, its variance to `σ_p²`);
//! without forgetting it is the batch posterior above with the prior's
//! moments as a normal prior (tested). Its normal, truncated to the
//! support, is the posterior of the current level (the prior enters
//! through its mean and variance only). The braking decision needs the level *while braking*, not now: the
//! estimate is taken from the predictive distribution of the mean level over
//! the time `T` left to stop (the distance left, for `position`): with the
//! posterior mean `m_t` and variance `s_t²`, the prior's mean `μ` and
//! variance `σ_p²`, and `x = T/τ`,
//!
//! ```text
//! mean = μ + (m_t − μ)·g,   g = (1 − e^{−x})/x
//! var  = g² s_t² + σ_p² (2x − 3 + 4e^{−x} − e^{−2x})/x²
//! ```
//!
//! (the mean and variance of the average of an Ornstein–Uhlenbeck path
//! started from the current level), a normal truncated to the support.
//!
//! **A mass known to a range** (docs/design.md section 11). The same
//! readings are linear in the pair `(ρ, τ) = (a/a_told, ρ·ν)`:
//! `y_j = v0 + ρ·A_j − τ·B_j`, so each segment also keeps `ΣA`, `ΣA²`,
//! `ΣAB` and `Σ r·A`, and the likelihood is a Gaussian of the pair whose
//! information is the 2 × 2 matrix of the centred sums
//! (`[[S̃_AA, −S̃_AB], [−S̃_AB, S̃_BB]]`, vector `(S̃_rA + S̃_AA, −S̃_rB − S̃_AB)`);
//! with `ρ = 1` it is the level's above. The posterior is the prior (the
//! mass uniform on its support) times that Gaussian on the box, and the
//! rules take a point of it ([`super::pair`]): `minimax_no_overshoot` the
//! lowest point of the credible set (the heaviest mass the readings allow,
//! with its level), `minimax_no_sliding` the highest, `minimax` their
//! combination, `bayes` the mass at its posterior mean with the level's
//! quantile of order `p/(p + q)` at that mass. Time-varying levels do not
//! learn the mass: their filter runs at the heaviest mass of the support
//! (the worst case).

mod distribution;
mod estimator;
mod evidence;
mod filter;

pub use self::distribution::{Grid, Posterior, TruncatedNormal};
pub use self::estimator::{
    AdaptationParams, Estimator, Fit, LoadSummary, Memory, Summary, check, moments, ou_average,
    time_to_go,
};
pub use self::evidence::Evidence;

#[cfg(test)]
mod tests {
    use super::distribution::TAIL;
    use super::*;
    use crate::control::decision::Rule;
    use crate::density::DensityKind;
    use crate::density::{Density, Support};
    use crate::friction::FrictionShape;
    use crate::numerics::quad::integrate;
    use proptest::prelude::*;

    fn support() -> Support {
        Support::new(0.2, 0.4).unwrap()
    }

    fn prior(kind: DensityKind) -> Density {
        Density::new(support(), kind).unwrap()
    }

    fn kinds() -> Vec<DensityKind> {
        vec![
            DensityKind::Uniform,
            DensityKind::TruncatedNormal {
                mean: 0.28,
                std: 0.05,
            },
            DensityKind::Beta { a: 2.0, b: 3.0 },
            DensityKind::Triangular { mode: 0.33 },
            DensityKind::Empirical {
                samples: vec![0.22, 0.25, 0.3, 0.31, 0.36],
            },
        ]
    }

    fn estimator(kind: DensityKind, rule: Rule, memory: Memory) -> Estimator {
        Estimator::new(AdaptationParams {
            prior: prior(kind),
            rule,
            credibility: 0.999,
            noise: 1e-3,
            memory,
            a_max: 1.0,
            shape: FrictionShape::Coulomb,
        })
        .unwrap()
    }

    /// Brute force: the posterior `h(ν)·exp(−p(ν − m)²/2)` by adaptive
    /// quadrature: (CDF at `x`, mean, std).
    fn brute(d: &Density, m: f64, s: f64, x: f64) -> (f64, f64, f64) {
        let sup = d.support();
        // scaled by the likelihood's largest value on the support
        let near = m.clamp(sup.nu_min, sup.nu_max);
        let c = ((near - m) / s).powi(2);
        let f = |v: f64| d.pdf(v) * (-0.5 * (((v - m) / s).powi(2) - c)).exp();
        let q = |g: &dyn Fn(f64) -> f64, a: f64, b: f64| {
            // breaks across the likelihood's peak, so that a narrow one
            // (s down to 1e-4) is resolved on every side
            let breaks: Vec<f64> = [
                -12.0, -8.0, -5.0, -3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0, 5.0, 8.0, 12.0,
            ]
            .into_iter()
            .map(|k| near + k * s)
            .chain([0.33])
            .filter(|t| *t > a && *t < b)
            .collect();
            integrate(g, a, b, &breaks, 0.0, 1e-11, 4000).value
        };
        let z = q(&f, sup.nu_min, sup.nu_max);
        let mean = q(&|v| v * f(v), sup.nu_min, sup.nu_max) / z;
        let var = q(&|v| (v - mean).powi(2) * f(v), sup.nu_min, sup.nu_max) / z;
        (q(&f, sup.nu_min, x) / z, mean, var.sqrt())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// The posterior of every prior against brute-force quadrature of
        /// prior × likelihood: moments and CDF, and the quantile inverts it.
        #[test]
        fn posterior_is_bayes_by_quadrature(
            k in 0usize..5, m in 0.1f64..0.5, log_s in -4.0f64..-0.5, q in 0.001f64..0.999,
        ) {
            let kind = kinds()[k].clone();
            let est = estimator(kind, Rule::MinimaxNoOvershoot, Memory::Constant);
            let s = 10f64.powf(log_s);
            let p = 1.0 / (s * s);
            let post = est.posterior_of(p, p * m);
            let nu = post.quantile(q);
            let (cdf, mean, std) = brute(&est.params.prior, m, s, nu);
            // truncated normal: to rounding (its exponential-tail form
            // beyond 8 std: to O(1/α²)); grid: 128 cells
            let sup = support();
            let far = (sup.nu_min - m).max(m - sup.nu_max) / s;
            let (tm, tc) = match post {
                Posterior::Normal(_) if far > TAIL => (3.0 / (far * far), 3.0 / (far * far)),
                // the quadrature's own error where the mass sits within a
                // few std of an edge: 7e-7 std at m = 0.19907, s = 2.4e-4
                // (the closed form agrees with 40-digit arithmetic to 1e-13)
                Posterior::Normal(_) => (2e-6, 1e-7),
                _ => (5e-3, 5e-3),
            };
            prop_assert!((post.mean() - mean).abs() <= tm * std + 1e-12, "mean {} vs {}", post.mean(), mean);
            prop_assert!((post.std() - std).abs() <= 10.0 * tm * std + 1e-12, "std {} vs {}", post.std(), std);
            prop_assert!((cdf - q).abs() <= tc, "cdf at the quantile {} vs {}", cdf, q);
            prop_assert!(support().contains(nu));
        }
    }

    #[test]
    fn far_likelihoods_give_the_truncated_exponential() {
        // N(0.1, 0.005²) on [0.2, 0.4]: 20 std below the support
        let t = TruncatedNormal::new(support(), 0.1, 0.005);
        let (cdf, mean, std) = brute(&prior(DensityKind::Uniform), 0.1, 0.005, t.quantile(0.5));
        assert!((cdf - 0.5).abs() < 0.01, "{cdf}");
        assert!(
            (t.mean() - mean).abs() < 0.01 * std,
            "{} vs {mean}",
            t.mean()
        );
        assert!((t.std() - std).abs() < 0.02 * std);
    }

    /// Readings of one move at constant level: exact Coulomb velocities plus
    /// optional noise; `u` from a schedule.
    fn run(est: &Estimator, nu: f64, noise: &[f64], h: f64) -> Evidence {
        let mut e = Evidence::default();
        let (mut x, mut v) = (0.0, 0.3);
        for (k, n) in noise.iter().enumerate() {
            let t = k as f64 * h;
            let u = if k < noise.len() / 2 { 1.0 } else { -1.0 };
            est.observe(&mut e, t, v + n, x);
            est.applied(&mut e, t, v + n, x, u);
            let a = u - nu * v.signum();
            x += v * h + 0.5 * a * h * h;
            v += a * h;
        }
        e
    }

    /// A tiny generator of normal noise (Box–Muller on a LCG): the tests
    /// need no statistics beyond the mean and spread.
    fn noise(n: usize, sigma: f64, seed: u64) -> Vec<f64> {
        let mut s = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let mut next = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        (0..n)
            .map(|_| {
                let (a, b) = (next(), next());
                sigma * (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
            })
            .collect()
    }

    #[test]
    fn exact_readings_identify_the_level() {
        let est = estimator(
            DensityKind::Uniform,
            Rule::MinimaxNoOvershoot,
            Memory::Constant,
        );
        let e = run(&est, 0.3137, &[0.0; 200], 1e-3);
        let s = est.summary(&e, 0.0);
        assert!((s.mean - 0.3137).abs() < 1e-9, "{}", s.mean);
        // readings j = 0..199 with B_j = j·h: std = σ/sqrt(Σ(B − B̄)²),
        // Σ(B − B̄)² = h² n(n² − 1)/12 (the support is 90 std away)
        let n = 200.0f64;
        let std = 1e-3 / (1e-6 * n * (n * n - 1.0) / 12.0).sqrt();
        assert!((s.std - std).abs() < 1e-9 * std, "{} vs {std}", s.std);
        assert!(s.lower < 0.3137 && s.lower > 0.3137 - 4.0 * s.std);
        assert!((s.nu_hat - s.lower).abs() < 1e-15);
    }

    #[test]
    fn noisy_readings_converge_and_the_std_is_honest() {
        // 200 runs: the standardised error (mean − ν)/std is about N(0, 1)
        let est = estimator(
            DensityKind::Uniform,
            Rule::Bayes { p: 1.0, q: 1.0 },
            Memory::Constant,
        );
        let mut z = Vec::new();
        let mut stds = Vec::new();
        for seed in 0..200 {
            let e = run(&est, 0.3, &noise(400, 1e-3, seed), 1e-3);
            let s = est.summary(&e, 0.0);
            z.push((s.mean - 0.3) / s.std);
            stds.push(s.std);
        }
        let n = z.len() as f64;
        let m = z.iter().sum::<f64>() / n;
        let v = z.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n;
        assert!(m.abs() < 0.25, "bias {m}");
        assert!((v.sqrt() - 1.0).abs() < 0.2, "spread {}", v.sqrt());
        // the std shrinks with more readings
        let short = est
            .summary(&run(&est, 0.3, &noise(100, 1e-3, 1), 1e-3), 0.0)
            .std;
        assert!(short > 2.0 * stds[1], "{short} vs {}", stds[1]);
    }

    #[test]
    fn the_segment_likelihood_is_the_readings_marginal_by_quadrature() {
        // ν ↦ ∫ exp(−Σ (r_j − v0 + ν B_j)²/2σ²) dv0 by quadrature, against
        // the Gaussian of the running sums, for a short noisy segment
        let est = estimator(
            DensityKind::Uniform,
            Rule::MinimaxNoOvershoot,
            Memory::Constant,
        );
        let nz = noise(12, 1e-3, 7);
        let e = run(&est, 0.3, &nz, 1e-2);
        let (p, l) = est.likelihood(&e);
        // the readings and their A, B again
        let (mut x, mut v, h) = (0.0f64, 0.3f64, 1e-2);
        let (mut a, mut b) = (0.0, 0.0);
        let mut rows = Vec::new();
        for (k, n) in nz.iter().enumerate() {
            let u = if k < 6 { 1.0 } else { -1.0 };
            rows.push((v + n - a, b));
            a += h * u;
            b += h; // Coulomb, moving forward
            let acc = u - 0.3;
            x += v * h;
            v += acc * h;
        }
        let _ = x;
        let s2 = 1e-6;
        let log_marginal = |nu: f64| {
            let f = |v0: f64| {
                (-rows
                    .iter()
                    .map(|(r, bb)| (r - v0 + nu * bb).powi(2))
                    .sum::<f64>()
                    / (2.0 * s2)
                    + 60.0)
                    .exp()
            };
            integrate(f, 0.28, 0.34, &[0.3], 0.0, 1e-13, 20000)
                .value
                .ln()
        };
        let base = log_marginal(0.3);
        for nu in [0.29, 0.295, 0.305, 0.31] {
            let quad = log_marginal(nu) - base;
            let gauss = -0.5 * p * (nu * nu - 0.09) + l * (nu - 0.3);
            assert!(
                (quad - gauss).abs() < 1e-6 * (1.0 + quad.abs()),
                "{nu}: {quad} vs {gauss}"
            );
        }
    }

    #[test]
    fn the_shape_kept_from_the_last_step_changes_nothing() {
        // Stribeck friction (the shape an `exp`), constant and ou levels:
        // observing with the shape at the last reading kept gives the
        // evidence observed without it, bit for bit
        for memory in [Memory::Constant, Memory::Ou { tau: 0.1 }] {
            let est = Estimator::new(AdaptationParams {
                shape: FrictionShape::stribeck(0.5, 0.1, 2.0).unwrap(),
                ..estimator(DensityKind::Uniform, Rule::MinimaxNoOvershoot, memory)
                    .params
                    .clone()
            })
            .unwrap();
            let nz = noise(300, 1e-3, 13);
            let (mut kept, mut fresh) = (Evidence::default(), Evidence::default());
            let (mut x, mut v) = (0.0, 0.3);
            for (k, n) in nz.iter().enumerate() {
                let t = k as f64 * 1e-3;
                let u = if k < 150 { 1.0 } else { -1.0 };
                est.observe(&mut kept, t, v + n, x);
                fresh.shape_at = None;
                est.observe(&mut fresh, t, v + n, x);
                est.applied(&mut kept, t, v + n, x, u);
                est.applied(&mut fresh, t, v + n, x, u);
                assert_eq!(
                    Evidence {
                        shape_at: None,
                        ..kept
                    },
                    Evidence {
                        shape_at: None,
                        ..fresh
                    },
                    "step {k}"
                );
                x += v * 1e-3;
                v += (u - 0.3) * 1e-3;
            }
            assert!(kept.shape_at.is_some());
        }
    }

    #[test]
    fn stuck_steps_add_nothing() {
        let est = estimator(
            DensityKind::Uniform,
            Rule::MinimaxNoOvershoot,
            Memory::Constant,
        );
        let mut e = Evidence::default();
        for k in 0..50 {
            let t = k as f64 * 1e-3;
            est.observe(&mut e, t, 0.0, 0.0);
            est.applied(&mut e, t, 0.0, 0.0, 0.1);
        }
        assert_eq!(est.likelihood(&e), (0.0, 0.0));
        let s = est.summary(&e, 0.0);
        assert!((s.mean - 0.3).abs() < 1e-12);
    }

    #[test]
    fn rules_on_the_posterior() {
        let e = run(
            &estimator(
                DensityKind::Uniform,
                Rule::MinimaxNoOvershoot,
                Memory::Constant,
            ),
            0.3,
            &noise(300, 1e-3, 3),
            1e-3,
        );
        let at = |rule| estimator(DensityKind::Uniform, rule, Memory::Constant).summary(&e, 0.0);
        let lo = at(Rule::MinimaxNoOvershoot);
        let hi = at(Rule::MinimaxNoSliding);
        let med = at(Rule::Bayes { p: 1.0, q: 1.0 });
        let mm = at(Rule::Minimax { p: 1.0, q: 3.0 });
        let est = estimator(
            DensityKind::Uniform,
            Rule::MinimaxNoOvershoot,
            Memory::Constant,
        );
        let post = est.posterior(&e);
        assert!((post.cdf(lo.nu_hat) - 0.001).abs() < 1e-9);
        assert!((post.cdf(hi.nu_hat) - 0.999).abs() < 1e-9);
        assert!((post.cdf(med.nu_hat) - 0.5).abs() < 1e-9);
        assert!((mm.nu_hat - (hi.nu_hat + 3.0 * lo.nu_hat) / 4.0).abs() < 1e-15);
        assert!(lo.nu_hat < med.nu_hat && med.nu_hat < hi.nu_hat);
    }

    #[test]
    fn bad_settings_are_named() {
        let base = AdaptationParams {
            prior: prior(DensityKind::Uniform),
            rule: Rule::MinimaxNoOvershoot,
            credibility: 0.999,
            noise: 1e-4,
            memory: Memory::Constant,
            a_max: 1.0,
            shape: FrictionShape::Coulomb,
        };
        for c in [0.5, 1.0, f64::NAN, 0.2] {
            let p = AdaptationParams {
                credibility: c,
                ..base.clone()
            };
            assert_eq!(Estimator::new(p).unwrap_err().name, "credibility");
        }
        for n in [0.0, -1.0, f64::INFINITY] {
            let p = AdaptationParams {
                noise: n,
                ..base.clone()
            };
            assert_eq!(Estimator::new(p).unwrap_err().name, "adaptation_noise");
        }
        let p = AdaptationParams {
            rule: Rule::Fixed(0.3),
            ..base.clone()
        };
        assert_eq!(Estimator::new(p).unwrap_err().name, "adaptation");
        let p = AdaptationParams {
            rule: Rule::Bayes { p: 0.0, q: 1.0 },
            ..base
        };
        assert_eq!(Estimator::new(p).unwrap_err().name, "loss_p");
    }

    #[test]
    fn forgetting_returns_to_the_prior() {
        let est = estimator(
            DensityKind::Uniform,
            Rule::MinimaxNoOvershoot,
            Memory::Ou { tau: 0.05 },
        );
        let mut e = run(&est, 0.35, &[0.0; 100], 1e-3);
        let before = est.summary(&e, 0.0);
        assert!((before.mean - 0.35).abs() < 4.0 * before.std, "{before:?}");
        // two seconds at rest: 40 τ
        for k in 0..2000 {
            let t = 0.1 + k as f64 * 1e-3;
            est.observe(&mut e, t, 0.0, 0.0);
            est.applied(&mut e, t, 0.0, 0.0, 0.0);
        }
        let after = est.summary(&e, 0.0);
        assert!((after.mean - 0.3).abs() < 1e-6, "{}", after.mean);
        let var = est.prior_std * est.prior_std;
        assert!((e.filter.pnn - var).abs() < 1e-6 * var);
    }

    #[test]
    fn the_filter_without_forgetting_is_the_batch_posterior() {
        // τ → ∞: the Kalman filter of (v, ν) with the prior's moments as its
        // initial level must give the batch regression's Gaussian times
        // that normal prior, for noisy readings of two segments
        let batch = estimator(
            DensityKind::Uniform,
            Rule::MinimaxNoOvershoot,
            Memory::Constant,
        );
        let filter = estimator(
            DensityKind::Uniform,
            Rule::MinimaxNoOvershoot,
            Memory::Ou { tau: 1e15 },
        );
        let nz = noise(300, 1e-3, 5);
        let (eb, ef) = (run(&batch, 0.27, &nz, 1e-3), run(&filter, 0.27, &nz, 1e-3));
        let (p, l) = batch.likelihood(&eb);
        let p0 = 1.0 / (batch.prior_std * batch.prior_std);
        let (prec, mean) = (p + p0, (l + p0 * batch.prior_mean) / (p + p0));
        let k = &ef.filter;
        assert!(
            (k.nu - mean).abs() < 1e-6 * prec.sqrt().recip(),
            "{} vs {mean}",
            k.nu
        );
        assert!(
            (k.pnn * prec - 1.0).abs() < 1e-6,
            "{} vs {}",
            k.pnn,
            1.0 / prec
        );
    }

    #[test]
    fn ou_average_matches_quadrature() {
        // the mean of e^{−t} over [0, x]; the variance of the average of a
        // unit OU given its start: (1/x²) ∫∫ (e^{−|s−t|} − e^{−s−t}) ds dt
        for x in [1e-4, 0.01, 0.3, 2.0, 15.0] {
            let (g, own) = ou_average(x);
            let g_q = integrate(|t: f64| (-t).exp(), 0.0, x, &[], 0.0, 1e-14, 1000).value / x;
            assert!((g - g_q).abs() < 1e-10, "{x}: {g} vs {g_q}");
            let inner = |s: f64| {
                integrate(
                    |t: f64| (-(s - t).abs()).exp() - (-s - t).exp(),
                    0.0,
                    x,
                    &[s],
                    0.0,
                    1e-13,
                    1000,
                )
                .value
            };
            let own_q = integrate(inner, 0.0, x, &[], 0.0, 1e-11, 1000).value / (x * x);
            assert!(
                (own - own_q).abs() < 1e-8 * (1.0 + own_q),
                "{x}: {own} vs {own_q}"
            );
        }
    }

    #[test]
    fn time_to_go_is_the_coulomb_optimum() {
        // from rest, distance d: T = sqrt(2d (1/a1 + 1/a2))·… closed form
        let (a, nu, d): (f64, f64, f64) = (2.0, 0.3, 1.0);
        let (a1, a2) = (a * (1.0 - nu), a * (1.0 + nu));
        let vp = (2.0 * d / (1.0 / a1 + 1.0 / a2)).sqrt();
        assert!((time_to_go(d, 0.0, a, nu) - (vp / a1 + vp / a2)).abs() < 1e-12);
        // on the braking curve: the braking time
        let v = 0.8;
        let db = v * v / (2.0 * a2);
        assert!((time_to_go(db, v, a, nu) - v / a2).abs() < 1e-12);
        // moving away: first stop, then the move from rest from farther
        let t = time_to_go(d, -0.5, a, nu);
        let d2 = d + 0.25 / (2.0 * a2);
        let vp2 = (2.0 * d2 / (1.0 / a1 + 1.0 / a2)).sqrt();
        assert!((t - (0.5 / a2 + vp2 / a1 + vp2 / a2)).abs() < 1e-12);
    }

    #[test]
    fn the_fitted_velocity_filters_the_noise() {
        let est = estimator(
            DensityKind::Uniform,
            Rule::MinimaxNoOvershoot,
            Memory::Constant,
        );
        let nz = noise(301, 1e-3, 11);
        let e = run(&est, 0.3, &nz[..300], 1e-3);
        // the true velocity at k = 300 (the schedule brakes from k = 150)
        let mut v = 0.3f64;
        for k in 0..300 {
            v += if k < 150 { 1.0 - 0.3 } else { -1.0 - 0.3 } * 1e-3;
        }
        let Some(last) = e.last else { panic!() };
        let x = last.position;
        let fit = est.fitted(&e, 0.3, v + nz[300], x);
        assert!(
            (fit.velocity - v).abs() < 4.0 * fit.se,
            "{} vs {v}, se {}",
            fit.velocity,
            fit.se
        );
        assert!(fit.se < 0.3e-3, "{}", fit.se);
    }
}
