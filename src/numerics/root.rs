//! Safeguarded scalar root finding: Brent's method on a bracket.

/// Why a root could not be found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RootError {
    /// `f(a)` and `f(b)` have the same strict sign.
    NotBracketed {
        /// Value at the left end.
        fa: f64,
        /// Value at the right end.
        fb: f64,
    },
    /// `f` returned NaN.
    NotFinite,
    /// The iteration budget was spent; the best point so far.
    NoConvergence(f64),
}

impl std::fmt::Display for RootError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NotBracketed { fa, fb } => {
                write!(f, "root not bracketed (f(a) = {fa}, f(b) = {fb})")
            }
            Self::NotFinite => write!(f, "function value is not a number"),
            Self::NoConvergence(x) => write!(f, "no convergence (best x = {x})"),
        }
    }
}

/// Brent's method: a root of `f` in `[a, b]` where `f(a)·f(b) <= 0`, to an
/// interval width of `2·(xtol + 4·eps·|x|)`. Combines inverse quadratic
/// interpolation and secant steps with bisection, so it never does worse
/// than bisection.
pub fn brent<F: FnMut(f64) -> f64>(
    mut f: F,
    a: f64,
    b: f64,
    xtol: f64,
    max_iter: usize,
) -> Result<f64, RootError> {
    let fa = f(a);
    let fb = f(b);
    brent_with(&mut f, a, b, fa, fb, xtol, max_iter)
}

/// [`brent`] with the end values already known.
pub fn brent_with<F: FnMut(f64) -> f64>(
    f: &mut F,
    mut a: f64,
    mut b: f64,
    mut fa: f64,
    mut fb: f64,
    xtol: f64,
    max_iter: usize,
) -> Result<f64, RootError> {
    if fa.is_nan() || fb.is_nan() {
        return Err(RootError::NotFinite);
    }
    if fa == 0.0 {
        return Ok(a);
    }
    if fb == 0.0 {
        return Ok(b);
    }
    if fa.signum() == fb.signum() {
        return Err(RootError::NotBracketed { fa, fb });
    }
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for _ in 0..max_iter {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(b);
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b);
        if fb.is_nan() {
            return Err(RootError::NotFinite);
        }
    }
    Err(RootError::NoConvergence(b))
}

/// Expands `[a, b]` geometrically to the right until `f` changes sign, at
/// most `max_doublings` times. Returns the bracket and its end values.
pub fn bracket_right<F: FnMut(f64) -> f64>(
    f: &mut F,
    a: f64,
    mut b: f64,
    max_doublings: usize,
) -> Option<(f64, f64, f64, f64)> {
    let fa = f(a);
    let mut lo = a;
    let mut flo = fa;
    for _ in 0..max_doublings {
        let fb = f(b);
        if fb.is_nan() {
            return None;
        }
        if fb == 0.0 || fb.signum() != flo.signum() {
            return Some((lo, b, flo, fb));
        }
        lo = b;
        flo = fb;
        b = a + 2.0 * (b - a);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_roots_of_smooth_and_flat_functions() {
        let r = brent(|x| x * x - 2.0, 0.0, 2.0, 1e-15, 100).unwrap();
        assert!((r - 2f64.sqrt()).abs() < 1e-14);
        let r = brent(|x: f64| (x - 1.0).powi(3), 0.0, 3.0, 1e-14, 200).unwrap();
        assert!((r - 1.0).abs() < 1e-4);
        let r = brent(|x: f64| x.cos() - x, 0.0, 1.0, 1e-15, 100).unwrap();
        assert!((r.cos() - r).abs() < 1e-15);
    }

    #[test]
    fn reports_missing_bracket_and_nan() {
        assert!(matches!(
            brent(|x| x * x + 1.0, -1.0, 1.0, 1e-12, 50),
            Err(RootError::NotBracketed { .. })
        ));
        assert_eq!(
            brent(|_| f64::NAN, 0.0, 1.0, 1e-12, 50),
            Err(RootError::NotFinite)
        );
    }

    #[test]
    fn brackets_by_doubling() {
        let mut f = |x: f64| x - 37.0;
        let (a, b, fa, fb) = bracket_right(&mut f, 0.0, 1.0, 20).unwrap();
        assert!(fa < 0.0 && fb >= 0.0 && a < 37.0 && b >= 37.0);
    }
}
