//! The lag from the readings (docs/design.md section 10): a mis-told
//! `actuator_time_constant` found from the first motion.
//!
//! With exact readings and Coulomb friction, each step on which the body
//! slides one way changes the velocity by exactly
//! `Δv = a_max·(∫F dt − ν·sign(v)·h)`, and the impulse `∫F dt` follows
//! from the commands issued and the lag. So for the right lag every such
//! step gives the same level `z = sign(v)·(∫F dt − Δv/a_max)/h`; for a
//! wrong one `z` drifts as the force rises (it leads or trails the true
//! force). The fit runs the force under a grid of lags around the told
//! one, from half to twice it in twelfths of an octave, and keeps for
//! each the mean and variance of `z`. After a few sliding steps a lag
//! whose variance is a hundredth of the told lag's or less replaces it
//! (refined by a parabola through the variances of the neighbours); the
//! fit stops after [`STEPS`] sliding steps.
//!
//! For each lag it also keeps the largest force a body at rest withstood,
//! so that the level a resting body proves can be taken again for the
//! lag found.
//!
//! With a mass known only to a range (docs/design.md section 11) `a_max`
//! is not known either, and a wrong `a_max` makes `z` drift with the force
//! as a wrong lag does. Then each lag's fit is the regression of
//! `y = sign(v)·Δv/(a·h)` on `x = sign(v)·∫F dt/h` with an intercept
//! (`y = ρ·x − ρ·ν`, `ρ = a_max/a` for a fixed `a`), and its variance is
//! the regression's residual one: for the right lag it vanishes whatever
//! the mass.

use serde::{Deserialize, Serialize};

/// The lags tried: `T·2^((j − 12)/12)`, `j = 0..=24`.
pub const CANDIDATES: usize = 25;
/// The told lag's index.
const TOLD: usize = 12;
/// Candidates per octave.
const PER_OCTAVE: f64 = 12.0;
/// Sliding steps before a lag may replace the told one.
const STEPS_MIN: u32 = 5;
/// Sliding steps after which the fit stops.
pub const STEPS: u32 = 20;
/// A lag replaces the told one when its variance of `z` is at most this
/// share of the told lag's.
const RATIO: f64 = 0.01;
/// Below this variance of `z` the told lag explains the readings.
const FLOOR: f64 = 1e-10;

/// The running fit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LagFit {
    /// The force under each lag at the last readings.
    pub forces: [f64; CANDIDATES],
    /// `Σz` per lag.
    sum: [f64; CANDIDATES],
    /// `Σz²` per lag.
    sum_sq: [f64; CANDIDATES],
    /// The largest force a body at rest withstood, per lag.
    pub withstood: [f64; CANDIDATES],
    /// Sliding steps seen.
    steps: u32,
    /// A mass known to a range: the regression's sums, per lag.
    #[serde(default)]
    regression: Option<Regression>,
}

/// The sums of the regression of `y` on `x` per lag (`y` is the same for
/// every lag).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Regression {
    /// The fixed `a` the velocity changes are divided by.
    a: f64,
    sx: [f64; CANDIDATES],
    sxx: [f64; CANDIDATES],
    sxy: [f64; CANDIDATES],
    sy: f64,
    syy: f64,
}

/// One step's evidence.
#[derive(Debug, Clone, Copy)]
pub struct StepReadings {
    /// The velocity readings at the step's ends (m/s).
    pub v0: f64,
    /// See `v0`.
    pub v1: f64,
    /// `true` when the body rested over the whole step.
    pub at_rest: bool,
    /// The step (s).
    pub h: f64,
}

/// The fractional index of a lag `ratio` times the told one.
pub fn index(ratio: f64) -> f64 {
    (TOLD as f64 + PER_OCTAVE * ratio.log2()).clamp(0.0, (CANDIDATES - 1) as f64)
}

/// The ratio of candidate `j` to the told lag.
pub fn ratio(j: usize) -> f64 {
    2f64.powf((j as f64 - TOLD as f64) / PER_OCTAVE)
}

impl LagFit {
    /// No readings yet, the force `f0` under every lag.
    pub fn new(f0: f64) -> Self {
        Self {
            forces: [f0; CANDIDATES],
            sum: [0.0; CANDIDATES],
            sum_sq: [0.0; CANDIDATES],
            withstood: [0.0; CANDIDATES],
            steps: 0,
            regression: None,
        }
    }

    /// No readings yet, for a mass known only to a range: the velocity
    /// changes are divided by the fixed `a` (any `a_max` of the range).
    pub fn for_mass_range(f0: f64, a: f64) -> Self {
        Self {
            regression: Some(Regression {
                a,
                sx: [0.0; CANDIDATES],
                sxx: [0.0; CANDIDATES],
                sxy: [0.0; CANDIDATES],
                sy: 0.0,
                syy: 0.0,
            }),
            ..Self::new(f0)
        }
    }

    /// `true` once the fit has stopped.
    pub fn done(&self) -> bool {
        self.steps >= STEPS
    }

    /// The fit after a step: `impulse(j)` gives `(∫F dt, the force at the
    /// end, the force a body at rest withstood)` of the step under candidate `j` from its force.
    pub fn update(
        &self,
        a_max: f64,
        r: StepReadings,
        mut impulse: impl FnMut(usize, f64) -> (f64, f64, f64),
    ) -> Self {
        let mut next = *self;
        let slides = r.v0 != 0.0 && r.v1 != 0.0 && r.v0.signum() == r.v1.signum();
        let dir = r.v1.signum();
        let y = next
            .regression
            .as_ref()
            .map(|g| dir * (r.v1 - r.v0) / (g.a * r.h));
        for j in 0..CANDIDATES {
            let (i, f1, withstood) = impulse(j, self.forces[j]);
            next.forces[j] = f1;
            match (&mut next.regression, y) {
                (Some(g), Some(y)) if slides => {
                    let x = dir * i / r.h;
                    g.sx[j] += x;
                    g.sxx[j] += x * x;
                    g.sxy[j] += x * y;
                }
                _ if slides => {
                    let z = dir * (i - (r.v1 - r.v0) / a_max) / r.h;
                    next.sum[j] += z;
                    next.sum_sq[j] += z * z;
                }
                _ => {}
            }
            if r.at_rest {
                next.withstood[j] = next.withstood[j].max(withstood);
            }
        }
        if let (Some(g), Some(y)) = (&mut next.regression, y)
            && slides
        {
            g.sy += y;
            g.syy += y * y;
        }
        next.steps += u32::from(slides);
        next
    }

    /// The variance of `z` per lag (with a mass known to a range, the
    /// regression's residual variance).
    fn variance(&self, j: usize) -> f64 {
        let n = f64::from(self.steps);
        if let Some(g) = &self.regression {
            let vx = g.sxx[j] / n - (g.sx[j] / n).powi(2);
            let vy = g.syy / n - (g.sy / n).powi(2);
            let cxy = g.sxy[j] / n - g.sx[j] * g.sy / (n * n);
            return if vx > 0.0 {
                (vy - cxy * cxy / vx).max(0.0)
            } else {
                vy.max(0.0)
            };
        }
        (self.sum_sq[j] / n - (self.sum[j] / n).powi(2)).max(0.0)
    }

    /// The lag the readings show, as `(ratio to the told lag, the
    /// fractional index)`: `None` while the told lag explains them.
    pub fn found(&self) -> Option<(f64, f64)> {
        if self.steps < STEPS_MIN {
            return None;
        }
        let var: [f64; CANDIDATES] = std::array::from_fn(|j| self.variance(j));
        let best = (0..CANDIDATES).min_by(|&a, &b| var[a].total_cmp(&var[b]))?;
        let told = var[TOLD];
        if told <= FLOOR || var[best] > RATIO * told {
            return None;
        }
        // the parabola through the best and its neighbours
        let offset = if best > 0 && best + 1 < CANDIDATES {
            let (l, c, r) = (var[best - 1], var[best], var[best + 1]);
            let curvature = l - 2.0 * c + r;
            if curvature > 0.0 {
                (0.5 * (l - r) / curvature).clamp(-0.5, 0.5)
            } else {
                0.0
            }
        } else {
            0.0
        };
        let index = best as f64 + offset;
        Some((2f64.powf((index - TOLD as f64) / PER_OCTAVE), index))
    }

    /// A per-lag quantity at a fractional index, linearly interpolated.
    pub fn at(values: &[f64; CANDIDATES], index: f64) -> f64 {
        let lo = (index.floor().max(0.0) as usize).min(CANDIDATES - 1);
        let hi = (lo + 1).min(CANDIDATES - 1);
        let w = index - lo as f64;
        values[lo] * (1.0 - w) + values[hi] * w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A body of `a_max` `a` sliding under `u = 1` with the true lag
    /// `t_true` (level 0.3) for 20 steps, read by `fit` told the lag
    /// `t_told` and the `a_max` `a_told`: the lag it finds.
    fn slide(mut fit: LagFit, t_told: f64, t_true: f64, a: f64, a_told: f64) -> Option<(f64, f64)> {
        let (nu, h) = (0.3, 1e-3);
        let (mut v, mut f) = (0.1, 0.5);
        for _ in 0..20 {
            // the true step, in closed form
            let e = -(-h / t_true).exp_m1();
            let i = h - (f - 1.0) * t_true * (-h / t_true).exp_m1();
            let v1 = v + a * (i - nu * h);
            let f1 = 1.0 - (1.0 - f) * (1.0 - e);
            let r = StepReadings {
                v0: v,
                v1,
                at_rest: false,
                h,
            };
            fit = fit.update(a_told, r, |j, f0| {
                let t = t_told * ratio(j);
                let i = h + (f0 - 1.0) * t * -(-h / t).exp_m1();
                (i, 1.0 + (f0 - 1.0) * (-h / t).exp(), 0.0)
            });
            (v, f) = (v1, f1);
        }
        fit.found()
    }

    /// A body sliding under `u = 1` with the true lag `t_true` (a_max 1,
    /// level 0.3): the fit finds it from the told `t_told`.
    fn fit(t_told: f64, t_true: f64) -> Option<(f64, f64)> {
        slide(LagFit::new(0.5), t_told, t_true, 1.0, 1.0)
    }

    /// As [`fit`], the plant's `a_max` `a` unknown to the fit (a mass
    /// known to a range), the fit regressing on the impulse (the `a_max`
    /// passed is not used).
    fn fit_range(t_told: f64, t_true: f64, a: f64) -> Option<(f64, f64)> {
        slide(
            LagFit::for_mass_range(0.5, 0.9),
            t_told,
            t_true,
            a,
            f64::NAN,
        )
    }

    #[test]
    fn with_a_mass_range_the_lag_is_found_whatever_the_mass() {
        // a 10 % heavier or lighter load than the fit's `a` assumes: z
        // drifts as under a wrong lag, the regression does not
        for a in [1.0 / 1.1, 1.0, 1.0 / 0.9] {
            assert_eq!(fit_range(0.035, 0.035, a), None, "a {a}");
            let (r, _) = fit_range(0.035, 0.05, a).unwrap();
            assert!(
                (0.035 * r - 0.05).abs() < 0.05 * 0.05,
                "a {a}: {}",
                0.035 * r
            );
        }
        // the fit of a known a_max, told the wrong one, finds a wrong lag
        // or none: the regression is needed
        let wrong = |t_told: f64, t_true: f64| slide(LagFit::new(0.5), t_told, t_true, 1.1, 1.0);
        assert!(
            wrong(0.035, 0.05).is_none_or(|(r, _)| (0.035 * r - 0.05).abs() > 0.05 * 0.05),
            "{:?}",
            wrong(0.035, 0.05)
        );
    }

    #[test]
    fn a_mis_told_lag_is_found_and_a_right_one_kept() {
        assert_eq!(fit(0.035, 0.035), None);
        let (r, _) = fit(0.035, 0.05).unwrap();
        assert!((0.035 * r - 0.05).abs() < 0.05 * 0.05, "{}", 0.035 * r);
        let (r, _) = fit(0.05, 0.03).unwrap();
        assert!((0.05 * r - 0.03).abs() < 0.05 * 0.03, "{}", 0.05 * r);
    }
}
