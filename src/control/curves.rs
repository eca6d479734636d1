//! Switching curves `K+(ν)`, `K−(ν)` (docs/design.md section 2, Theorem 8, [45]-[46]).
//!
//! Every shape here is odd, `f(z) = sign(z)·g(|z|)`, so both curves reduce to
//! one *distance function* of the speed `w = |x2|`:
//!
//! ```text
//! D(w; μ) = (1/a_max) ∫_0^w ζ / (1 + μ·g(ζ)) dζ
//! ```
//!
//! the distance covered while the speed changes between 0 and `w` under the
//! acceleration magnitude `a_max·(1 + μ·g)`. Braking (control against the
//! motion, friction `ν` helping) is `μ = ν`; driving (control along the
//! motion, friction `ν` opposing) is `μ = −ν`. Then
//! `k+(x2; ν) = D(−x2; ν)` for `x2 < 0` and `k−(x2; ν) = −D(x2; ν)` for
//! `x2 > 0`.
//!
//! * Coulomb: `D = w² / (2 a_max (1 + μ))` [45]-[46].
//! * Coulomb + bounded viscous: closed form (a logarithm, with a series where
//!   it would cancel), then a parabola beyond the saturation speed.
//! * Stribeck: the ratio `R = D / (w²/(2 a_max))` is a smooth function of
//!   `S = (w/z_s)^δ` (it is `2∫_0^1 t·φ(S t^δ) dt` with `φ` smooth), so it is
//!   tabulated once on a uniform grid in `S` by adaptive Gauss–Kronrod and
//!   evaluated by cubic Hermite interpolation with exact slopes; the grid is
//!   refined until the midpoint error is below `1e-11` relative. Beyond the
//!   table `g` equals `c` to machine precision and `D` is a parabola.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::friction::FrictionShape;
use crate::numerics::quad::{gk15, integrate};

/// Relative accuracy the Stribeck table is built to (checked at midpoints).
const TABLE_RTOL: f64 = 1e-11;
/// Beyond `S = (w/z_s)^δ = 40` the Stribeck term `e^{−S}` is below `5e-18`.
const S_MAX: f64 = 40.0;

/// The distance function `D(w; μ)` of one friction shape, level and `a_max`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Distance {
    a_max: f64,
    mu: f64,
    kind: DistanceKind,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
enum DistanceKind {
    /// `w² · half_inv`, `half_inv = 1/(2(1+μ))`.
    Parabola { half_inv: f64 },
    /// `g = min(1, c + k w)`: `A = 1 + μc`, `B = μk`, saturation speed `w_sat`,
    /// `d_sat = D·a_max` at `w_sat`, `tail = 1/(2(1+μ))`.
    Viscous {
        a: f64,
        b: f64,
        w_sat: f64,
        d_sat: f64,
        tail: f64,
    },
    /// Hermite table of `R(S)` on `S = i·ds`.
    Stribeck(StribeckTable),
    /// Stribeck with exponent 2 in closed form ([`Distance::closed_form`]):
    /// `A = 1 + μc`, `B = μ(1 − c)`, `z_s²`.
    StribeckSquare { a: f64, b: f64, zs2: f64 },
    /// Between two distance functions of the same shape at levels
    /// `μ_lo < μ < μ_hi` ([`Distance::between`]): harmonic in `D`, weight
    /// `lambda` of `hi`.
    Between {
        lo: Arc<Distance>,
        hi: Arc<Distance>,
        lambda: f64,
    },
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct StribeckTable {
    zs: f64,
    delta: f64,
    ds: f64,
    inv_ds: f64,
    /// On each interval `[S_i, S_{i+1}]` the cubic Hermite interpolant of
    /// `R` with its exact end slopes, as a polynomial in
    /// `t = S/ds − i ∈ [0, 1]`: `[c0, c1, c2, c3]` for Horner's rule (one
    /// load of four and three multiply-adds per evaluation).
    poly: Vec<[f64; 4]>,
    /// `D·a_max` and the speed at `S_MAX`, and `1/(2(1+μc))` for the tail.
    d_max: f64,
    w_max: f64,
    tail: f64,
}

impl Distance {
    /// The distance function for `shape`, effective level `mu` (`|μ| < 1`)
    /// and `a_max > 0`. Callers validate `mu` and `a_max` (they are built from
    /// validated parameters).
    pub fn new(shape: &FrictionShape, mu: f64, a_max: f64) -> Self {
        debug_assert!(mu.abs() < 1.0 && a_max > 0.0);
        let kind = match *shape {
            FrictionShape::Coulomb => DistanceKind::Parabola {
                half_inv: half_inv(mu),
            },
            FrictionShape::CoulombViscous {
                coulomb_ratio: c,
                viscous_k: k,
            } => viscous(c, k, mu),
            FrictionShape::Stribeck {
                coulomb_ratio,
                stribeck_velocity,
                stribeck_exponent,
            } => DistanceKind::Stribeck(StribeckTable::build(
                coulomb_ratio,
                stribeck_velocity,
                stribeck_exponent,
                mu,
            )),
        };
        Self { a_max, mu, kind }
    }

    /// The distance function without a table, where it has a closed form:
    /// Coulomb, Coulomb + viscous, and Stribeck with exponent 2, where with
    /// `z = w²/z_s²`, `A = 1 + μc`, `B = μ(1 − c)`:
    ///
    /// ```text
    /// D(w; μ) = z_s²/(2 a_max A) · [z + ln(1 + B·(e^{−z} − 1)/(1 + μ))]
    /// ```
    ///
    /// (`∫ dz/(A + B e^{−z})`, to rounding). Built in a few flops, so a
    /// switching curve can follow an estimate that changes every step (the
    /// adaptive estimate, docs/design.md section 9). `None` for the other
    /// Stribeck exponents.
    pub fn closed_form(shape: &FrictionShape, mu: f64, a_max: f64) -> Option<Self> {
        debug_assert!(mu.abs() < 1.0 && a_max > 0.0);
        match *shape {
            FrictionShape::Coulomb | FrictionShape::CoulombViscous { .. } => {
                Some(Self::new(shape, mu, a_max))
            }
            FrictionShape::Stribeck {
                coulomb_ratio: c,
                stribeck_velocity: zs,
                stribeck_exponent: 2.0,
            } => {
                let (a, b, zs2) = stribeck_square(c, zs, mu);
                Some(Self {
                    a_max,
                    mu,
                    kind: DistanceKind::StribeckSquare { a, b, zs2 },
                })
            }
            FrictionShape::Stribeck { .. } => None,
        }
    }

    /// Moves this distance function to level `mu` in closed form, in place
    /// (the values of [`closed_form`](Self::closed_form)); `false`, and
    /// unchanged, where the shape has none. The closed forms of Coulomb and
    /// of Stribeck friction with exponent 2 already in place change their
    /// numbers only: for the estimate that moves every step, building a
    /// whole distance function (a hundred bytes, for the tables' variant)
    /// and moving it in cost more than its few flops.
    #[inline]
    pub fn set_closed_form(&mut self, shape: &FrictionShape, mu: f64, a_max: f64) -> bool {
        match (&mut self.kind, shape) {
            (DistanceKind::Parabola { half_inv: h }, FrictionShape::Coulomb) => *h = half_inv(mu),
            (
                DistanceKind::StribeckSquare { a, b, zs2 },
                &FrictionShape::Stribeck {
                    coulomb_ratio: c,
                    stribeck_velocity: zs,
                    stribeck_exponent: 2.0,
                },
            ) => (*a, *b, *zs2) = stribeck_square(c, zs, mu),
            _ => match Self::closed_form(shape, mu, a_max) {
                Some(d) => *self = d,
                None => return false,
            },
        }
        self.mu = mu;
        self.a_max = a_max;
        true
    }

    /// The distance function at level `mu` between two of the same shape
    /// and `a_max` at levels `lo.mu() <= mu <= hi.mu()`, interpolated
    /// harmonically: `1/D = (1 − λ)/D_lo + λ/D_hi`, `λ = (μ − μ_lo)/(μ_hi − μ_lo)`.
    /// Exact where `g` is constant (`1/D` is then linear in `μ`), so its
    /// error comes only from the variation of `g` and is second order in
    /// the levels' spacing (for a stated and tested accuracy see
    /// [`super::family`]). For a level that changes every step where no
    /// closed form exists: the two tables are shared, not copied.
    pub fn between(lo: &Arc<Distance>, hi: &Arc<Distance>, mu: f64) -> Self {
        let span = hi.mu - lo.mu;
        let lambda = if span > 0.0 {
            ((mu - lo.mu) / span).clamp(0.0, 1.0)
        } else {
            0.0
        };
        Self {
            a_max: lo.a_max,
            mu,
            kind: DistanceKind::Between {
                lo: Arc::clone(lo),
                hi: Arc::clone(hi),
                lambda,
            },
        }
    }

    /// The same distance function for another `a_max`: `D` scales as
    /// `1/a_max` (a mass known to a range, docs/design.md section 11).
    pub fn at_a_max(mut self, a_max: f64) -> Self {
        debug_assert!(a_max > 0.0);
        self.a_max = a_max;
        self
    }

    /// The effective level `μ`.
    pub fn mu(&self) -> f64 {
        self.mu
    }

    /// `a_max` (m/s²).
    pub fn a_max(&self) -> f64 {
        self.a_max
    }

    /// `D(w; μ)` in metres, for a speed `w >= 0` (m/s).
    ///
    /// Small enough to inline for Coulomb friction, the common case; the
    /// other shapes' evaluations are calls.
    #[inline(always)]
    pub fn at(&self, w: f64) -> f64 {
        let d = match &self.kind {
            DistanceKind::Parabola { half_inv } => w * w * half_inv,
            other => other.scaled(w),
        };
        d / self.a_max
    }

    /// The acceleration magnitude `a_max·(1 + μ·g(w))` that defines the
    /// curve, at speed `w` (m/s²): `dD/dw = w / that`.
    pub fn acceleration(&self, shape: &FrictionShape, w: f64) -> f64 {
        self.a_max * (1.0 + self.mu * shape.magnitude(w))
    }
}

impl DistanceKind {
    /// `D·a_max` at speed `w`, for the shapes without a parabola.
    #[inline(never)]
    fn scaled(&self, w: f64) -> f64 {
        match self {
            DistanceKind::Parabola { half_inv } => w * w * half_inv,
            DistanceKind::Viscous {
                a,
                b,
                w_sat,
                d_sat,
                tail,
            } => {
                if w <= *w_sat {
                    viscous_integral(*a, *b, w)
                } else {
                    d_sat + (w * w - w_sat * w_sat) * tail
                }
            }
            DistanceKind::Stribeck(t) => t.at(w),
            DistanceKind::Between { lo, hi, lambda } => {
                if w == 0.0 {
                    return 0.0;
                }
                let (dl, dh) = (lo.kind.scaled(w), hi.kind.scaled(w));
                1.0 / ((1.0 - lambda) / dl + lambda / dh)
            }
            DistanceKind::StribeckSquare { a, b, zs2 } => {
                let z = w * w / zs2;
                // beyond z = 40, e^{−z} < 5e-18 and `exp_m1(−z)` is −1
                // exactly (the bound of `expm1_is_minus_one_beyond_40`)
                let e = if z > 40.0 { -1.0 } else { (-z).exp_m1() };
                0.5 * zs2 / a * (z + (b * e / (a + b)).ln_1p())
            }
        }
    }
}

/// The Coulomb parabola's `1/(2(1+μ))`.
fn half_inv(mu: f64) -> f64 {
    0.5 / (1.0 + mu)
}

/// The closed form of Stribeck friction with exponent 2: `A = 1 + μc`,
/// `B = μ(1 − c)`, `z_s²`.
fn stribeck_square(c: f64, zs: f64, mu: f64) -> (f64, f64, f64) {
    (1.0 + mu * c, mu * (1.0 - c), zs * zs)
}

fn viscous(c: f64, k: f64, mu: f64) -> DistanceKind {
    if k == 0.0 || c >= 1.0 {
        let g = if k == 0.0 { c } else { 1.0 };
        return DistanceKind::Parabola {
            half_inv: 0.5 / (1.0 + mu * g),
        };
    }
    let a = 1.0 + mu * c;
    let b = mu * k;
    let w_sat = (1.0 - c) / k;
    DistanceKind::Viscous {
        a,
        b,
        w_sat,
        d_sat: viscous_integral(a, b, w_sat),
        tail: 0.5 / (1.0 + mu),
    }
}

/// `∫_0^w ζ/(A + Bζ) dζ = (A/B²)·(x − ln(1 + x))`, `x = Bw/A`; the series
/// `x²/2 − x³/3 + …` where the logarithm would cancel.
fn viscous_integral(a: f64, b: f64, w: f64) -> f64 {
    let x = b * w / a;
    if x.abs() < 0.1 {
        // (A/B²)·Σ_{n>=2} (−1)^n x^n / n = (w²/A)·Σ_{n>=2} (−1)^n x^(n−2) / n
        let mut sum = 0.0;
        let mut term = 1.0;
        for n in 2..24 {
            sum += term / n as f64;
            term *= -x;
        }
        w * w / a * sum
    } else {
        a / (b * b) * (x - x.ln_1p())
    }
}

impl StribeckTable {
    fn build(c: f64, zs: f64, delta: f64, mu: f64) -> Self {
        let phi = |s: f64| 1.0 / (1.0 + mu * (c + (1.0 - c) * (-s).exp()));
        let mut n = 256usize;
        loop {
            let t = Self::tabulate(c, zs, delta, mu, n, &phi);
            if n >= 1 << 16 || t.midpoint_error(c, mu) <= TABLE_RTOL {
                return t;
            }
            n *= 2;
        }
    }

    /// `R_i`, `R'_i` on `n` intervals of `[0, S_MAX]`, from a cumulative
    /// Gauss–Kronrod integral of `ζ·φ` in the speed variable.
    fn tabulate(c: f64, zs: f64, delta: f64, mu: f64, n: usize, phi: &impl Fn(f64) -> f64) -> Self {
        let ds = S_MAX / n as f64;
        let speed = |s: f64| zs * s.powf(1.0 / delta);
        let integrand = |z: f64| z * phi((z / zs).powf(delta));
        let mut r = Vec::with_capacity(n + 1);
        let mut dr = Vec::with_capacity(n + 1);
        // R(0) = φ(0) = 1/(1+μ); R'(0) = 2φ'(0)/(2+δ), φ'(0) = μ(1−c)/(1+μ)².
        r.push(phi(0.0));
        dr.push(2.0 * mu * (1.0 - c) / ((1.0 + mu).powi(2) * (2.0 + delta)));
        let mut d = 0.0;
        let mut w_prev = 0.0;
        for i in 1..=n {
            let s = i as f64 * ds;
            let w = speed(s);
            d += segment(&integrand, w_prev, w);
            w_prev = w;
            let ri = d / (0.5 * w * w);
            r.push(ri);
            // dR/dS = (2/(δS))·(φ(S) − R(S))
            dr.push(2.0 / (delta * s) * (phi(s) - ri));
        }
        // the Hermite cubic on [S_i, S_i+1] with values r and slopes
        // m = R'·ds at its ends: r0 + m0·t + (3(r1 − r0) − 2m0 − m1)·t²
        // + (2(r0 − r1) + m0 + m1)·t³
        let poly = (0..n)
            .map(|i| {
                let (r0, r1) = (r[i], r[i + 1]);
                let (m0, m1) = (dr[i] * ds, dr[i + 1] * ds);
                [
                    r0,
                    m0,
                    3.0 * (r1 - r0) - 2.0 * m0 - m1,
                    2.0 * (r0 - r1) + m0 + m1,
                ]
            })
            .collect();
        Self {
            zs,
            delta,
            ds,
            inv_ds: 1.0 / ds,
            d_max: d,
            w_max: w_prev,
            tail: 0.5 / (1.0 + mu * c),
            poly,
        }
    }

    /// Largest relative error of `D` at the interval midpoints, against an
    /// independent adaptive quadrature from zero.
    fn midpoint_error(&self, c: f64, mu: f64) -> f64 {
        let (zs, delta) = (self.zs, self.delta);
        let phi = |s: f64| 1.0 / (1.0 + mu * (c + (1.0 - c) * (-s).exp()));
        let n = self.poly.len();
        let stride = (n / 64).max(1);
        let mut worst: f64 = 0.0;
        for i in (0..n).step_by(stride) {
            let w = zs * ((i as f64 + 0.5) * self.ds).powf(1.0 / delta);
            let exact = integrate(
                |z| z * phi((z / zs).powf(delta)),
                0.0,
                w,
                &[],
                0.0,
                1e-14,
                4000,
            )
            .value;
            worst = worst.max((self.at(w) - exact).abs() / exact);
        }
        worst
    }

    #[inline]
    fn at(&self, w: f64) -> f64 {
        if w >= self.w_max {
            return self.d_max + (w * w - self.w_max * self.w_max) * self.tail;
        }
        let q = w / self.zs;
        let s = if self.delta == 2.0 {
            q * q
        } else {
            q.powf(self.delta)
        };
        let x = s * self.inv_ds;
        // `as u32`: the same index as `as usize` for any x below 2^32 (the
        // table has at most 2^16 intervals), in fewer instructions
        let i = (x as u32 as usize).min(self.poly.len() - 1);
        let t = x - i as f64;
        let [c0, c1, c2, c3] = self.poly[i];
        let ratio = c0 + t * (c1 + t * (c2 + t * c3));
        0.5 * w * w * ratio
    }
}

/// `∫_a^b f`: one Kronrod panel when it is accurate, adaptive otherwise.
fn segment(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let mut g = |z: f64| f(z);
    let (v, e) = gk15(&mut g, a, b);
    if e <= 1e-15 * v.abs() {
        v
    } else {
        integrate(f, a, b, &[], 0.0, 1e-15, 2000).value
    }
}

/// The switching curves `K+(ν)` and `K−(ν)` of one level `ν` [45]-[46].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SwitchingCurve {
    nu: f64,
    braking: Distance,
}

impl SwitchingCurve {
    /// The curves for level `nu` (`|ν| < 1`), `shape` and `a_max > 0`.
    pub fn new(shape: &FrictionShape, nu: f64, a_max: f64) -> Self {
        Self {
            nu,
            braking: Distance::new(shape, nu, a_max),
        }
    }

    /// The level `ν` of this curve.
    pub fn nu(&self) -> f64 {
        self.nu
    }

    /// `k+(x2; ν)` for `x2 <= 0`: the position from which `u ≡ +1` brings the
    /// state to the origin.
    #[inline]
    pub fn k_plus(&self, x2: f64) -> f64 {
        self.braking.at(-x2)
    }

    /// `k−(x2; ν)` for `x2 >= 0`: the position from which `u ≡ −1` brings the
    /// state to the origin.
    #[inline]
    pub fn k_minus(&self, x2: f64) -> f64 {
        -self.braking.at(x2)
    }

    /// The curve through the origin on the half plane of `x2`: `k+` for
    /// `x2 < 0`, `k−` for `x2 > 0`, `0` at `x2 = 0`.
    #[inline]
    pub fn at(&self, x2: f64) -> f64 {
        if x2 < 0.0 {
            self.k_plus(x2)
        } else {
            self.k_minus(x2)
        }
    }

    /// The underlying distance function.
    pub fn distance(&self) -> &Distance {
        &self.braking
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Independent reference: adaptive quadrature straight from the definition
    /// integral, with the shape's own `f`.
    fn reference_k_plus(shape: &FrictionShape, nu: f64, a_max: f64, x2: f64) -> f64 {
        let breaks: Vec<f64> = shape.kinks().map(|k| -k).into_iter().collect();
        integrate(
            |z| -z / (1.0 - nu * shape.f(z)),
            x2,
            0.0,
            &breaks,
            0.0,
            1e-15,
            20_000,
        )
        .value
            / a_max
    }

    fn reference_k_minus(shape: &FrictionShape, nu: f64, a_max: f64, x2: f64) -> f64 {
        let breaks: Vec<f64> = shape.kinks().into_iter().collect();
        -integrate(
            |z| z / (1.0 + nu * shape.f(z)),
            0.0,
            x2,
            &breaks,
            0.0,
            1e-15,
            20_000,
        )
        .value
            / a_max
    }

    #[test]
    fn stribeck_square_closed_form_is_the_integral() {
        // exponent 2 in closed form against adaptive quadrature of the
        // definition, braking (μ = ν) and driving (μ = −ν), small and large
        // speeds (the log1p form near w = 0, the parabola's regime beyond z_s)
        for (c, zs) in [(0.5, 0.05), (0.8, 0.2), (1.0, 0.1)] {
            let shape = FrictionShape::stribeck(c, zs, 2.0).unwrap();
            for nu in [-0.6, -0.1, 0.2, 0.35, 0.9] {
                for a_max in [0.5, 3.0] {
                    let d = Distance::closed_form(&shape, nu, a_max).unwrap();
                    for w in [1e-6, 1e-3, 0.02, 0.1, 0.5, 2.0, 7.0] {
                        let r = -reference_k_minus(&shape, nu, a_max, w);
                        assert!(
                            (d.at(w) - r).abs() <= 1e-12 * r + 1e-300,
                            "c {c} zs {zs} nu {nu} w {w}: {} vs {r}",
                            d.at(w)
                        );
                    }
                }
            }
        }
        // no closed form for other exponents
        let shape = FrictionShape::stribeck(0.5, 0.05, 1.5).unwrap();
        assert!(Distance::closed_form(&shape, 0.3, 1.0).is_none());
    }

    #[test]
    fn expm1_is_minus_one_beyond_40() {
        // the closed form's shortcut for speeds beyond √40·z_s
        for z in [40.0f64, 40.5, 45.0, 60.0, 200.0, 800.0, 1e6] {
            assert_eq!((-z).exp_m1(), -1.0, "z = {z}");
        }
    }

    #[test]
    fn coulomb_closed_form() {
        let c = SwitchingCurve::new(&FrictionShape::Coulomb, 0.3, 2.0);
        assert_eq!(c.k_plus(-2.0), 4.0 / (2.0 * 2.0 * 1.3));
        assert_eq!(c.k_minus(2.0), -4.0 / (2.0 * 2.0 * 1.3));
        assert_eq!(c.at(0.0), 0.0);
    }

    #[test]
    fn k_plus_decreases_in_nu() {
        let shape = FrictionShape::stribeck(0.5, 0.05, 2.0).unwrap();
        let lo = SwitchingCurve::new(&shape, 0.1, 1.0);
        let hi = SwitchingCurve::new(&shape, 0.6, 1.0);
        for x2 in [-0.01, -0.1, -1.0, -10.0] {
            assert!(hi.k_plus(x2) < lo.k_plus(x2));
            assert!(hi.k_minus(-x2) > lo.k_minus(-x2));
        }
    }

    #[test]
    fn viscous_closed_form_matches_quadrature_across_the_kink() {
        for (c, k, nu) in [
            (0.3, 2.0, 0.4),
            (0.0, 5.0, -0.5),
            (0.9, 1e-6, 0.7),
            (0.5, 1.0, 0.0),
        ] {
            let shape = FrictionShape::coulomb_viscous(c, k).unwrap();
            let curve = SwitchingCurve::new(&shape, nu, 1.5);
            for x2 in [1e-8, 1e-4, 0.01, 0.2, 0.349, 0.351, 1.0, 30.0] {
                let r = reference_k_minus(&shape, nu, 1.5, x2);
                let v = curve.k_minus(x2);
                assert!(
                    ((v - r) / r).abs() < 1e-12,
                    "c={c} k={k} nu={nu} x2={x2}: {v} vs {r}"
                );
                let r = reference_k_plus(&shape, nu, 1.5, -x2);
                assert!(((curve.k_plus(-x2) - r) / r).abs() < 1e-12);
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// Relative error at most 1e-9 against high-precision quadrature at
        /// random points, for random Stribeck shapes and levels.
        #[test]
        fn stribeck_table_matches_quadrature(
            c in 0.05f64..1.0, zs in 0.001f64..1.0, delta in 0.3f64..4.0, nu in -0.9f64..0.9,
            a_max in 0.1f64..100.0, logw in -6.0f64..2.0,
        ) {
            let shape = FrictionShape::stribeck(c, zs, delta).unwrap();
            let curve = SwitchingCurve::new(&shape, nu, a_max);
            let x2 = zs * 10f64.powf(logw);
            let r = reference_k_minus(&shape, nu, a_max, x2);
            let v = curve.k_minus(x2);
            prop_assert!(((v - r) / r).abs() <= 1e-9, "x2={} {} vs {} rel {}", x2, v, r, ((v - r) / r).abs());
            let r = reference_k_plus(&shape, nu, a_max, -x2);
            let v = curve.k_plus(-x2);
            prop_assert!(((v - r) / r).abs() <= 1e-9);
        }
    }
}
