//! Adaptive Gauss–Kronrod quadrature (7-point Gauss, 15-point Kronrod).
//!
//! Global adaptive bisection: the interval with the largest error estimate
//! is split until the summed estimate meets `max(abs_tol, rel_tol·|I|)`.
//! Used at initialisation (switching-curve tables) and as the independent
//! high-precision reference in tests.

/// Kronrod nodes on `[0, 1]` (the rule is symmetric), outermost first.
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights matching [`XGK`].
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
/// Gauss weights for the nodes `XGK[1], XGK[3], XGK[5], XGK[7]`.
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// Result of an adaptive integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quadrature {
    /// The integral.
    pub value: f64,
    /// The estimated absolute error.
    pub error: f64,
    /// `true` when the tolerance was met within the interval budget.
    pub converged: bool,
}

/// One 15-point Kronrod panel on `[a, b]`: (Kronrod value, |Kronrod − Gauss|).
pub fn gk15<F: FnMut(f64) -> f64>(f: &mut F, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut k = WGK[7] * fc;
    let mut g = WG[3] * fc;
    for i in 0..7 {
        let dx = h * XGK[i];
        let s = f(c - dx) + f(c + dx);
        k += WGK[i] * s;
        if i % 2 == 1 {
            g += WG[i / 2] * s;
        }
    }
    (k * h, ((k - g) * h).abs())
}

/// Integrates `f` over `[a, b]` adaptively to `max(abs_tol, rel_tol·|I|)`,
/// with at most `max_panels` panels. `breaks` are interior points where `f`
/// is not smooth (they start as panel edges).
pub fn integrate<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    breaks: &[f64],
    abs_tol: f64,
    rel_tol: f64,
    max_panels: usize,
) -> Quadrature {
    if a == b {
        return Quadrature {
            value: 0.0,
            error: 0.0,
            converged: true,
        };
    }
    let (lo, hi, sign) = if a < b { (a, b, 1.0) } else { (b, a, -1.0) };
    let mut edges = vec![lo];
    edges.extend(breaks.iter().copied().filter(|&x| x > lo && x < hi));
    edges.push(hi);
    edges.sort_by(f64::total_cmp);
    // (left, right, value, error)
    let mut panels: Vec<(f64, f64, f64, f64)> = edges
        .windows(2)
        .map(|w| {
            let (v, e) = gk15(&mut f, w[0], w[1]);
            (w[0], w[1], v, e)
        })
        .collect();
    loop {
        let value: f64 = panels.iter().map(|p| p.2).sum();
        let error: f64 = panels.iter().map(|p| p.3).sum();
        let tol = abs_tol.max(rel_tol * value.abs());
        if error <= tol || panels.len() >= max_panels {
            return Quadrature {
                value: sign * value,
                error,
                converged: error <= tol,
            };
        }
        let (worst, _) = panels
            .iter()
            .enumerate()
            .max_by(|x, y| x.1.3.total_cmp(&y.1.3))
            .expect("at least one panel");
        let (l, r, _, _) = panels.swap_remove(worst);
        let m = 0.5 * (l + r);
        if m <= l || m >= r {
            // The panel cannot be split further in floating point.
            return Quadrature {
                value: sign * value,
                error,
                converged: false,
            };
        }
        let (v1, e1) = gk15(&mut f, l, m);
        let (v2, e2) = gk15(&mut f, m, r);
        panels.push((l, m, v1, e1));
        panels.push((m, r, v2, e2));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomials_up_to_degree_22_are_exact_on_one_panel() {
        let (v, _) = gk15(&mut |x: f64| x.powi(22), 0.0, 1.0);
        assert!((v - 1.0 / 23.0).abs() < 1e-15);
    }

    #[test]
    fn smooth_and_kinked_integrands_meet_the_tolerance() {
        let q = integrate(f64::exp, 0.0, 3.0, &[], 0.0, 1e-14, 1000);
        assert!(q.converged);
        assert!((q.value - (3.0f64.exp() - 1.0)).abs() < 1e-12);
        let q = integrate(|x: f64| (x - 0.3).abs(), 0.0, 1.0, &[0.3], 0.0, 1e-14, 1000);
        assert!((q.value - (0.045 + 0.245)).abs() < 1e-15);
        // reversed limits change the sign
        let q = integrate(|x: f64| x, 1.0, 0.0, &[], 0.0, 1e-14, 10);
        assert!((q.value + 0.5).abs() < 1e-15);
    }

    #[test]
    fn singular_endpoint_converges_by_bisection() {
        // ∫0^1 x^-1/2 dx = 2
        let q = integrate(|x: f64| 1.0 / x.sqrt(), 0.0, 1.0, &[], 0.0, 1e-10, 5000);
        assert!((q.value - 2.0).abs() < 1e-8, "{q:?}");
    }
}
