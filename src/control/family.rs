//! The switching curves of every level of an interval, for an estimate that
//! changes every step (the adaptive estimate, docs/design.md section 9).
//!
//! Coulomb, Coulomb + viscous and Stribeck friction with exponent 2 have
//! their distance functions in closed form ([`Distance::closed_form`]): a
//! curve for any level costs a few flops. For the other Stribeck exponents
//! the tables of section 2 are built once, at levels spaced [`SPACING`]
//! apart across the interval (braking `μ = ν` and driving `μ = −ν`), and a
//! level between two of them is interpolated harmonically in the distance
//! ([`Distance::between`]), sharing the two tables. Accuracy: relative
//! error of the distance below `2e-6` at spacing 0.01 for the shapes of the
//! tests (`c` in `[0.3, 0.9]`, exponents 0.5 to 3), against the quadrature
//! of the definition; a curve position error of 2 µm per metre of braking
//! distance.

use std::sync::Arc;

use serde::{Deserialize, Serialize};

use super::curves::Distance;
use super::geometry::Level;
use crate::friction::FrictionShape;

/// Spacing of the tabulated levels.
pub const SPACING: f64 = 0.01;

/// The curves of the levels of an interval.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LevelFamily {
    shape: FrictionShape,
    a_max: f64,
    /// Tables at `lo + i·step` (`None`: closed forms).
    grid: Option<Grid>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Grid {
    lo: f64,
    step: f64,
    brake: Vec<Arc<Distance>>,
    drive: Vec<Arc<Distance>>,
}

impl LevelFamily {
    /// The curves of the levels in `[lo, hi]` (`−1 < lo <= hi < 1`).
    pub fn new(shape: &FrictionShape, a_max: f64, lo: f64, hi: f64) -> Self {
        let grid = Level::closed_form(shape, lo, a_max).is_none().then(|| {
            let n = (((hi - lo) / SPACING).ceil() as usize).max(1);
            let step = (hi - lo) / n as f64;
            let at = |i: usize| if i == n { hi } else { lo + i as f64 * step };
            Grid {
                lo,
                step,
                brake: (0..=n)
                    .map(|i| Arc::new(Distance::new(shape, at(i), a_max)))
                    .collect(),
                drive: (0..=n)
                    .map(|i| Arc::new(Distance::new(shape, -at(i), a_max)))
                    .collect(),
            }
        });
        Self {
            shape: *shape,
            a_max,
            grid,
        }
    }

    /// Moves the two levels `a.0`, `b.0` to the curves of the levels `a.1`,
    /// `b.1` at `a_max` ([`level_at`](Self::level_at)): `false`, and both
    /// unchanged, where either is outside the tabulated interval. Closed
    /// forms are written in place ([`Level::set_closed_form`]): for the
    /// estimate that moves every step, building two new levels and moving
    /// them into the law copied some 900 bytes of curves a step and ran
    /// their drop glue.
    pub fn set_levels(&self, a: (&mut Level, f64), b: (&mut Level, f64), a_max: f64) -> bool {
        if self.grid.is_none() {
            // the shape has closed forms at every level: neither fails
            return a.0.set_closed_form(&self.shape, a.1, a_max)
                && b.0.set_closed_form(&self.shape, b.1, a_max);
        }
        let (Some(la), Some(lb)) = (self.level_at(a.1, a_max), self.level_at(b.1, a_max)) else {
            return false;
        };
        *a.0 = la;
        *b.0 = lb;
        true
    }

    /// The curves of level `nu` at the family's `a_max`; `None` outside the
    /// tabulated interval.
    pub fn level(&self, nu: f64) -> Option<Level> {
        self.level_at(nu, self.a_max)
    }

    /// The curves of level `nu` at `a_max` (a mass known to a range,
    /// docs/design.md section 11): the distance scales as `1/a_max`, so
    /// the tables serve every `a_max`. `None` outside the tabulated
    /// interval.
    pub fn level_at(&self, nu: f64, a_max: f64) -> Option<Level> {
        let Some(g) = &self.grid else {
            return Level::closed_form(&self.shape, nu, a_max);
        };
        let n = g.brake.len() - 1;
        let t = (nu - g.lo) / g.step;
        if !(t >= -1e-9 && t <= n as f64 + 1e-9) {
            return None;
        }
        let i = (t.max(0.0) as usize).min(n.saturating_sub(1));
        let j = (i + 1).min(n);
        // braking: μ = ν rises with i; driving: μ = −ν falls with i
        let brake = Distance::between(&g.brake[i], &g.brake[j], nu).at_a_max(a_max);
        let drive = Distance::between(&g.drive[j], &g.drive[i], -nu).at_a_max(a_max);
        Some(Level::from_distances(nu, brake, drive))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numerics::quad::integrate;

    /// `D(w; μ)` by adaptive quadrature of the definition.
    fn reference(shape: &FrictionShape, mu: f64, a_max: f64, w: f64) -> f64 {
        integrate(
            |z| z / (1.0 + mu * shape.magnitude(z)),
            0.0,
            w,
            &[],
            0.0,
            1e-14,
            20_000,
        )
        .value
            / a_max
    }

    #[test]
    fn interpolated_levels_are_accurate() {
        for (c, zs, delta) in [
            (0.5, 0.1, 1.5),
            (0.3, 0.05, 0.5),
            (0.9, 0.2, 3.0),
            (0.6, 0.1, 1.0),
        ] {
            let shape = FrictionShape::stribeck(c, zs, delta).unwrap();
            let fam = LevelFamily::new(&shape, 1.0, 0.1, 0.4);
            // levels between the grid's, and on it
            for nu in [0.1, 0.1049, 0.2333, 0.31, 0.3999, 0.4] {
                let level = fam.level(nu).unwrap();
                assert_eq!(level.nu(), nu);
                for w in [1e-3, 0.02, 0.1, 0.3, 1.0, 3.0] {
                    for (d, mu) in [(level.brake(w), nu), (level.drive(w), -nu)] {
                        let r = reference(&shape, mu, 1.0, w);
                        assert!(
                            (d - r).abs() <= 2e-6 * r,
                            "c {c} δ {delta} ν {nu} μ {mu} w {w}: {d} vs {r} ({:e})",
                            (d - r) / r
                        );
                    }
                }
            }
            assert!(fam.level(0.45).is_none() && fam.level(0.05).is_none());
        }
    }

    #[test]
    fn levels_set_in_place_are_the_levels_built() {
        // closed forms (Coulomb, Stribeck with exponent 2) written in place,
        // and tables (exponent 1.5) interpolated: the same curves, bit for
        // bit, as `level`; outside the tables both unchanged
        for shape in [
            FrictionShape::Coulomb,
            FrictionShape::stribeck(0.5, 0.1, 2.0).unwrap(),
            FrictionShape::stribeck(0.5, 0.1, 1.5).unwrap(),
        ] {
            let fam = LevelFamily::new(&shape, 2.0, 0.1, 0.4);
            let (mut a, mut b) = (fam.level(0.2).unwrap(), fam.level(0.1).unwrap());
            for (na, nb) in [(0.3137, 0.2137), (0.4, 0.1), (0.25, 0.15)] {
                assert!(fam.set_levels((&mut a, na), (&mut b, nb), 2.0));
                assert_eq!(a, fam.level(na).unwrap());
                assert_eq!(b, fam.level(nb).unwrap());
            }
            if fam.grid.is_some() {
                let before = (a.clone(), b.clone());
                assert!(!fam.set_levels((&mut a, 0.3), (&mut b, 0.05), 2.0));
                assert_eq!((a, b), before);
            }
        }
    }

    #[test]
    fn closed_forms_need_no_tables() {
        let shape = FrictionShape::stribeck(0.5, 0.1, 2.0).unwrap();
        let fam = LevelFamily::new(&shape, 2.0, 0.1, 0.4);
        assert!(fam.grid.is_none());
        let l = fam.level(0.77).unwrap();
        let r = reference(&shape, 0.77, 2.0, 0.5);
        assert!((l.brake(0.5) - r).abs() <= 1e-12 * r);
    }
}
