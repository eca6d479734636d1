//! The rank map `G(y) = H⁻¹(Φ(y))` (docs/design.md section 1, "Friction-level
//! processes"): a standard normal `y` to the level of the same rank under
//! the density `h`, so a Gaussian process mapped through `G` has exactly the
//! marginal `h`.
//!
//! [`Density::from_gaussian`] is exact but costs a root-find per call (and
//! one sum over all samples per iteration for the empirical density). The
//! processes call `G` inside the integrator's right-hand side, so it is
//! tabulated once, at construction, on `y ∈ [−8, 8]` with 1024 equal cells
//! and evaluated by monotone cubic Hermite interpolation. The slopes at the
//! nodes are the exact derivatives `G'(y) = φ(y) / h(G(y))` where those are
//! finite (so the interpolant is 4th-order accurate: about `1e-10·|G''''|`,
//! measured below 1e-9 for the parametric families and 2e-8 for a kernel
//! estimate of 5 samples on a support of width 0.4),
//! with the Fritsch–Carlson estimate where `h` vanishes or is infinite, then
//! limited (Fritsch–Carlson, `α² + β² <= 9`) so the interpolant is monotone
//! like `G` itself. Beyond `|y| = 8` (probability `1.2e-15`) the exact
//! mapping is used; it joins the table continuously at the end nodes.

use std::sync::Arc;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::density::{Density, std_normal_pdf};

/// Half-width of the tabulated range of `y`.
const Y_MAX: f64 = 8.0;
/// Number of table cells.
const CELLS: usize = 1024;
const DY: f64 = 2.0 * Y_MAX / CELLS as f64;
const INV_DY: f64 = CELLS as f64 / (2.0 * Y_MAX);

/// An immutable value shared between clones (clone = reference count), and
/// (de)serialised by value, so a deserialised process owns its own copy.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Shared<T>(pub(crate) Arc<T>);

impl<T> std::ops::Deref for Shared<T> {
    type Target = T;
    fn deref(&self) -> &T {
        &self.0
    }
}

impl<T: Serialize> Serialize for Shared<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.0.as_ref().serialize(s)
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Shared<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        T::deserialize(d).map(|t| Shared(Arc::new(t)))
    }
}

/// The density and, when the process needs `G` on a hot path, its table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Table {
    density: Density,
    /// `G` at the nodes `y_i = −Y_MAX + i·DY` (empty: not tabulated).
    values: Vec<f64>,
    /// `G'` at the nodes, monotonicity-limited.
    slopes: Vec<f64>,
}

/// `G(y) = H⁻¹(Φ(y))` for one density; cheap to clone.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct RankMap(Shared<Table>);

impl RankMap {
    /// The exact map only (a process that evaluates `G` once).
    pub(crate) fn exact(density: &Density) -> Self {
        Self(Shared(Arc::new(Table {
            density: density.clone(),
            values: Vec::new(),
            slopes: Vec::new(),
        })))
    }

    /// The tabulated map (a process that evaluates `G` in the integrator).
    pub(crate) fn tabulated(density: &Density) -> Self {
        let values: Vec<f64> = (0..=CELLS)
            .map(|i| in_support(density, density.from_gaussian(node(i))))
            .scan(f64::NEG_INFINITY, |last, v| {
                // `G` is non-decreasing; keep the table so to the last bit.
                *last = v.max(*last);
                Some(*last)
            })
            .collect();
        let slopes = limited_slopes(density, &values);
        Self(Shared(Arc::new(Table {
            density: density.clone(),
            values,
            slopes,
        })))
    }

    /// The density `h`.
    pub(crate) fn density(&self) -> &Density {
        &self.0.density
    }

    /// `G(y)`.
    #[inline]
    pub(crate) fn eval(&self, y: f64) -> f64 {
        let t = &self.0;
        let s = (y + Y_MAX) * INV_DY;
        if t.values.is_empty() {
            return in_support(&t.density, t.density.from_gaussian(y));
        }
        if !(0.0..CELLS as f64).contains(&s) {
            // The tails, exactly; kept monotone across the table's ends
            // (the exact map rounds `Φ(y)` to 1 there).
            let v = in_support(&t.density, t.density.from_gaussian(y));
            return if y > 0.0 {
                v.max(t.values[CELLS])
            } else {
                v.min(t.values[0])
            };
        }
        let i = s as usize;
        let (v0, v1) = (t.values[i], t.values[i + 1]);
        // A limited Hermite cubic stays in [v0, v1] up to rounding; the clamp
        // removes the rounding (the level must never leave the support).
        hermite(s - i as f64, v0, v1, DY * t.slopes[i], DY * t.slopes[i + 1]).clamp(v0, v1)
    }
}

/// The closed-form quantiles can round a hair outside the support.
#[inline]
fn in_support(density: &Density, v: f64) -> f64 {
    let s = density.support();
    v.clamp(s.nu_min, s.nu_max)
}

#[inline]
fn node(i: usize) -> f64 {
    -Y_MAX + i as f64 * DY
}

/// The cubic Hermite interpolant on a unit cell (`m0`, `m1` scaled to it).
#[inline]
fn hermite(th: f64, v0: f64, v1: f64, m0: f64, m1: f64) -> f64 {
    let d = v1 - v0;
    // v0 + θ·(m0 + θ·((3d − 2m0 − m1) + θ·(m0 + m1 − 2d)))
    v0 + th * (m0 + th * ((3.0 * d - 2.0 * m0 - m1) + th * (m0 + m1 - 2.0 * d)))
}

/// Exact slopes where finite, three-point estimates elsewhere, then the
/// Fritsch–Carlson limiter per cell.
fn limited_slopes(density: &Density, values: &[f64]) -> Vec<f64> {
    let secant: Vec<f64> = values.windows(2).map(|w| (w[1] - w[0]) / DY).collect();
    let mut m: Vec<f64> = (0..values.len())
        .map(|i| {
            let pdf = density.pdf(values[i]);
            let exact = std_normal_pdf(node(i)) / pdf;
            if pdf > 0.0 && exact.is_finite() {
                exact
            } else {
                let l = secant[i.saturating_sub(1)];
                let r = secant[i.min(secant.len() - 1)];
                if l * r > 0.0 {
                    2.0 * l * r / (l + r)
                } else {
                    0.0
                }
            }
        })
        .collect();
    for (k, &d) in secant.iter().enumerate() {
        if d == 0.0 {
            m[k] = 0.0;
            m[k + 1] = 0.0;
            continue;
        }
        let (a, b) = (m[k] / d, m[k + 1] / d);
        let r2 = a * a + b * b;
        if r2 > 9.0 {
            let tau = 3.0 / r2.sqrt();
            m[k] = tau * a * d;
            m[k + 1] = tau * b * d;
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::density::{DensityKind, Support};

    fn kinds() -> Vec<DensityKind> {
        vec![
            DensityKind::Uniform,
            DensityKind::TruncatedNormal {
                mean: 0.25,
                std: 0.1,
            },
            DensityKind::Beta { a: 2.0, b: 5.0 },
            DensityKind::Beta { a: 0.5, b: 0.5 },
            DensityKind::Triangular { mode: 0.1 },
            DensityKind::Empirical {
                samples: vec![0.2, 0.22, 0.3, 0.31, 0.45],
            },
        ]
    }

    #[test]
    fn table_matches_the_exact_map_and_is_monotone() {
        let s = Support::new(0.1, 0.5).unwrap();
        for kind in kinds() {
            let d = Density::new(s, kind.clone()).unwrap();
            let g = RankMap::tabulated(&d);
            let mut last = f64::NEG_INFINITY;
            let mut worst: f64 = 0.0;
            for j in 0..20_000 {
                let y = -9.0 + 18.0 * (j as f64 + 0.37) / 20_000.0;
                let v = g.eval(y);
                assert!(v >= last, "{kind:?}: not monotone at y = {y}");
                assert!(s.contains(v), "{kind:?}: {v} outside the support");
                last = v;
                // Beyond |y| = 6 (probability 2e-9) the reference itself
                // loses digits: it inverts `H` at `Φ(y)`, rounded near 1.
                if y.abs() <= 6.0 {
                    worst = worst.max((v - d.from_gaussian(y)).abs());
                }
            }
            // 1e-7 of the support width (1e-9 for the smooth families; the
            // kernel estimate has narrow bumps): far below sampling error.
            assert!(worst < 4e-8, "{kind:?}: max error {worst:e}");
        }
    }

    #[test]
    fn point_support_is_constant_and_exact_map_is_exact() {
        let d = Density::new(Support::new(0.3, 0.3).unwrap(), DensityKind::Uniform).unwrap();
        assert_eq!(RankMap::tabulated(&d).eval(1.3), 0.3);
        let u = Density::new(Support::new(0.1, 0.5).unwrap(), DensityKind::Uniform).unwrap();
        assert_eq!(RankMap::exact(&u).eval(0.7), u.from_gaussian(0.7));
    }
}
