//! The friction-level processes (docs/design.md section 1): reproducibility, support,
//! marginal density (Kolmogorov–Smirnov) and autocorrelation.
//!
//! Statistical tests draw independent realisations (one per seed) and use
//! fixed seeds, so they are deterministic; their thresholds are the
//! critical values at level 0.001 (the suite would fail by chance once in a
//! thousand seed choices, not once in a thousand runs).

use rtoc::density::{Density, DensityKind, Support, std_normal_cdf};
use rtoc::friction::FrictionShape;
use rtoc::plant::{FrictionProcess, Plant, PlantParams, ProcessKind};

/// `K⁻¹(0.999)` of the Kolmogorov distribution: `P(√n·D_n > 1.9495) = 0.001`.
const KS_CRITICAL_0_001: f64 = 1.9495;

fn support() -> Support {
    Support::new(0.1, 0.5).unwrap()
}

fn densities() -> Vec<Density> {
    [
        DensityKind::Uniform,
        DensityKind::TruncatedNormal {
            mean: 0.2,
            std: 0.1,
        },
        DensityKind::Beta { a: 2.0, b: 5.0 },
        DensityKind::Triangular { mode: 0.4 },
    ]
    .into_iter()
    .map(|k| Density::new(support(), k).unwrap())
    .collect()
}

fn kinds() -> [ProcessKind; 3] {
    [
        ProcessKind::Constant,
        ProcessKind::Ou { tau: 0.25 },
        ProcessKind::Position { ell: 0.3 },
    ]
}

/// The one-sample Kolmogorov–Smirnov statistic `D_n = sup |F_n − H|`.
fn ks_statistic(mut samples: Vec<f64>, cdf: impl Fn(f64) -> f64) -> f64 {
    samples.sort_by(f64::total_cmp);
    let n = samples.len() as f64;
    samples
        .iter()
        .enumerate()
        .map(|(i, &x)| {
            let h = cdf(x);
            (h - i as f64 / n).max((i + 1) as f64 / n - h)
        })
        .fold(0.0, f64::max)
}

#[test]
fn ks_statistic_is_right_on_a_known_case() {
    // samples at the midpoints of n equal bins of U(0,1): D = 1/(2n)
    let s: Vec<f64> = (0..10).map(|i| (i as f64 + 0.5) / 10.0).collect();
    assert!((ks_statistic(s, |x| x) - 0.05).abs() < 1e-15);
    // all mass at 0.9: D = 0.9
    assert!((ks_statistic(vec![0.9; 5], |x| x) - 0.9).abs() < 1e-15);
}

#[test]
fn marginal_is_the_density_for_every_process() {
    // V at a fixed off-grid time (t = 0.7313 s) and position, across 2000
    // independent seeds.
    let n = 2000;
    for density in densities() {
        for kind in kinds() {
            let base = FrictionProcess::new(kind, &density, 0, 0.0).unwrap();
            let samples: Vec<f64> = (0..n)
                .map(|seed| base.reseeded(1000 + seed).level(0.7313, 0.4217))
                .collect();
            assert!(samples.iter().all(|v| support().contains(*v)));
            let d = ks_statistic(samples, |v| density.cdf(v));
            let crit = KS_CRITICAL_0_001 / (n as f64).sqrt();
            assert!(d < crit, "{kind:?} {density:?}: D = {d} >= {crit}");
        }
    }
}

#[test]
fn ou_marginal_holds_between_grid_points() {
    // The renormalised interpolation keeps Y(t) ~ N(0, 1) at every t: test
    // the score itself at the middle of a grid cell (the worst case of plain
    // linear interpolation, whose variance there is 1 − (1 − ρ)/2).
    let n = 4000;
    let tau = 0.25;
    let mid = 10.5 * tau / 32.0;
    let density = Density::new(support(), DensityKind::Uniform).unwrap();
    let base = FrictionProcess::new(ProcessKind::Ou { tau }, &density, 0, 0.0).unwrap();
    let ys: Vec<f64> = (0..n)
        .map(|s| base.reseeded(s).gaussian(mid, 0.0))
        .collect();
    let d = ks_statistic(ys.clone(), std_normal_cdf);
    assert!(d < KS_CRITICAL_0_001 / (n as f64).sqrt(), "D = {d}");
    let var = ys.iter().map(|y| y * y).sum::<f64>() / n as f64;
    // sd of the variance estimate: √(2/n) = 0.022
    assert!(
        (var - 1.0).abs() < 4.0 * (2.0 / n as f64).sqrt(),
        "var {var}"
    );
}

#[test]
fn ou_autocorrelation_decays_with_tau() {
    // corr(Y(t0), Y(t0 + lag)) = exp(−lag/τ), estimated over 4000 seeds;
    // sd of a sample correlation ≈ (1 − ρ²)/√n. Off-grid lags carry the
    // interpolation's bias, at most 1/(4·32) < 0.008 (module docs).
    let (n, tau) = (4000, 0.2);
    let density = Density::new(support(), DensityKind::Uniform).unwrap();
    let base = FrictionProcess::new(ProcessKind::Ou { tau }, &density, 0, 0.0).unwrap();
    let delta = tau / 32.0;
    let t0 = 3.0 * tau + 0.37 * delta;
    let lags = [
        (8.0 * delta, true),
        (16.0 * delta, true),
        (32.0 * delta, true),
        (64.0 * delta, true),
        (0.29 * tau, false),
        (0.777 * tau, false),
        (1.51 * tau, false),
    ];
    for (lag, on_grid) in lags {
        let pairs: Vec<(f64, f64)> = (0..n)
            .map(|s| {
                let mut p = base.reseeded(5000 + s);
                (p.gaussian(t0, 0.0), p.gaussian(t0 + lag, 0.0))
            })
            .collect();
        let r = correlation(&pairs);
        let rho = (-lag / tau).exp();
        let bias = if on_grid { 0.0 } else { 1.0 / 128.0 };
        let tol = 4.0 * (1.0 - rho * rho) / (n as f64).sqrt() + bias;
        assert!((r - rho).abs() < tol, "lag {lag}: {r} vs {rho} (tol {tol})");
    }
}

#[test]
fn position_field_covariance_is_gaussian_in_distance() {
    // E[W(x)W(x + d)] = exp(−d²/(2ℓ²)) over realisations.
    let (n, ell) = (4000, 0.3);
    let density = Density::new(support(), DensityKind::Uniform).unwrap();
    let base = FrictionProcess::new(ProcessKind::Position { ell }, &density, 0, 0.0).unwrap();
    for d in [0.1, 0.3, 0.6] {
        let pairs: Vec<(f64, f64)> = (0..n)
            .map(|s| {
                let mut p = base.reseeded(9000 + s);
                (p.gaussian(0.0, 1.3), p.gaussian(0.0, 1.3 + d))
            })
            .collect();
        let r = correlation(&pairs);
        let rho = (-d * d / (2.0 * ell * ell)).exp();
        let tol = 4.0 * (1.0 - rho * rho).max(0.05) / (n as f64).sqrt();
        assert!((r - rho).abs() < tol, "d {d}: {r} vs {rho}");
    }
}

fn correlation(pairs: &[(f64, f64)]) -> f64 {
    let n = pairs.len() as f64;
    let (ma, mb) = pairs
        .iter()
        .fold((0.0, 0.0), |(a, b), &(x, y)| (a + x / n, b + y / n));
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for &(x, y) in pairs {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    sab / (saa * sbb).sqrt()
}

#[test]
fn same_seed_same_realisation_for_any_step_sequence() {
    // The level the plant sees after any step sequence is the process
    // evaluated directly at the plant's time and position, and the process
    // is not altered by the queries the integrator made.
    for kind in [
        ProcessKind::Ou { tau: 0.05 },
        ProcessKind::Position { ell: 0.1 },
    ] {
        let density = Density::new(support(), DensityKind::Beta { a: 2.0, b: 3.0 }).unwrap();
        let mut p = PlantParams::new(density);
        p.process = kind;
        p.seed = 123;
        p.friction = FrictionShape::stribeck(0.5, 0.05, 2.0).unwrap();
        p.velocity_start = 0.3;
        let sequences: [&[f64]; 3] = [&[1e-3; 100], &[0.05, 0.05], &[0.013, 0.0007, 0.0863]];
        let fresh = Plant::new(&p).unwrap().process().clone();
        for steps in sequences {
            let mut plant = Plant::new(&p).unwrap();
            let mut r = fresh.clone();
            for _ in 0..20 {
                for &h in steps {
                    plant.step(0.45, h).unwrap();
                }
                assert_eq!(
                    plant.nu(),
                    r.level(plant.time(), plant.position()),
                    "{kind:?}"
                );
            }
            // after use, the plant's process is the same function as a
            // fresh one: at earlier, current and later times, to the bit
            let (mut used, mut new) = (plant.process().clone(), fresh.clone());
            for i in (0..300).rev() {
                let (t, x) = (i as f64 * 0.0071, 0.3 - i as f64 * 0.004);
                assert_eq!(used.level(t, x), new.level(t, x), "{kind:?}");
            }
        }
    }
}

#[test]
fn different_seeds_differ_and_stay_in_the_support() {
    for density in densities() {
        for kind in kinds() {
            let mut a = FrictionProcess::new(kind, &density, 1, 0.0).unwrap();
            let mut b = a.reseeded(2);
            let mut differ = false;
            for i in 0..2000 {
                let (t, x) = (i as f64 * 0.0037, i as f64 * 0.0011 - 1.0);
                let (va, vb) = (a.level(t, x), b.level(t, x));
                assert!(support().contains(va) && support().contains(vb));
                differ |= va != vb;
            }
            assert!(differ, "{kind:?}");
        }
    }
}

#[test]
fn reseeding_equals_constructing() {
    let density = Density::new(support(), DensityKind::Triangular { mode: 0.2 }).unwrap();
    for kind in kinds() {
        let mut a = FrictionProcess::new(kind, &density, 31, 0.0).unwrap();
        let mut b = FrictionProcess::new(kind, &density, 30, 0.0)
            .unwrap()
            .reseeded(31);
        for i in 0..100 {
            let (t, x) = (i as f64 * 0.021, i as f64 * 0.013);
            assert_eq!(a.level(t, x), b.level(t, x));
        }
    }
}

#[test]
fn ou_realisation_starts_at_the_start_time() {
    // The grid is anchored at the start time: the same seed started at
    // t0 = 3 s is the same path shifted by 3 s.
    let density = Density::new(support(), DensityKind::Uniform).unwrap();
    let kind = ProcessKind::Ou { tau: 0.1 };
    let mut a = FrictionProcess::new(kind, &density, 8, 0.0).unwrap();
    let mut b = FrictionProcess::new(kind, &density, 8, 3.0).unwrap();
    for i in 0..50 {
        let t = i as f64 * 0.0125;
        assert!((a.level(t, 0.0) - b.level(3.0 + t, 0.0)).abs() < 1e-12);
    }
}
