//! Decision rules for the estimate `ν̂` (docs/design.md section 3, paper [36]-[44]).
//!
//! The controller does not know the friction level `ν`; it knows its density
//! `h` on `[ν−, ν+]`. With the loss [36] — `p·(ν − ν̂)` when the estimate is
//! too low (sliding, slower) and `q·(ν̂ − ν)` when it is too high
//! (over-regulation, overshoot) — the rules give:
//!
//! * Bayes: the quantile of order `p/(p+q)` of `h` [44];
//! * minimax without overshoot (`q = ∞`): `ν−` [39];
//! * minimax without sliding (`p = ∞`): `ν+` [40];
//! * minimax with both losses finite: `(p ν+ + q ν−)/(p + q)`, where the two
//!   branches of `ℓ_m(ν̂) = max(p(ν+ − ν̂), q(ν̂ − ν−))` [37] meet;
//! * fixed: given by the user.
//!
//! With the mass known only to a range (docs/design.md section 11), each
//! rule also picks the `a_max = force_max/mass` its curves and model take
//! ([`Rule::acceleration`]): the heaviest mass where overshoot is
//! forbidden, the lightest where sliding is, the same weighted combination
//! of the two for finite losses, and the told mass for Bayes (the mass has
//! a range, no density) and for a fixed estimate.

use serde::{Deserialize, Serialize};

use crate::bound;
use crate::density::Density;
use crate::error::{Key, ParamError, ParamResult};

/// How the estimate `ν̂` is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Rule {
    /// Bayes rule [44] with finite losses `p` (`loss_p`) and `q` (`loss_q`).
    Bayes {
        /// Loss per unit of under-estimate.
        p: f64,
        /// Loss per unit of over-estimate.
        q: f64,
    },
    /// Minimax with infinite loss for over-estimates: `ν̂ = ν−` [39].
    MinimaxNoOvershoot,
    /// Minimax with infinite loss for under-estimates: `ν̂ = ν+` [40].
    MinimaxNoSliding,
    /// Minimax with finite losses [37].
    Minimax {
        /// Loss per unit of under-estimate.
        p: f64,
        /// Loss per unit of over-estimate.
        q: f64,
    },
    /// A value given by the user (`nu_hat_fixed`).
    Fixed(f64),
}

/// Checks the losses of the Bayes and finite minimax rules: `0 < p, q < ∞`.
fn check_losses(rule: &str, p: f64, q: f64) -> ParamResult<()> {
    for (name, v) in [("loss_p", p), ("loss_q", q)] {
        if !(v.is_finite() && v > 0.0) {
            let allowed = if v == f64::INFINITY {
                bound![
                    "0 < ",
                    Key(name),
                    " < inf for ",
                    Key("rule"),
                    format!(
                        " `{rule}` (an infinite loss is rule `minimax_no_overshoot` (q = inf) \
                         or `minimax_no_sliding` (p = inf))"
                    )
                ]
            } else {
                bound!["0 < ", Key(name), " < inf"]
            };
            return Err(ParamError::new(name, v, allowed));
        }
    }
    Ok(())
}

impl Rule {
    /// The estimate `ν̂` for the density `h`.
    pub fn estimate(&self, density: &Density) -> ParamResult<f64> {
        let s = density.support();
        match *self {
            Self::Bayes { p, q } => {
                check_losses("bayes", p, q)?;
                Ok(density.quantile(p / (p + q)))
            }
            Self::MinimaxNoOvershoot => Ok(s.nu_min),
            Self::MinimaxNoSliding => Ok(s.nu_max),
            Self::Minimax { p, q } => {
                check_losses("minimax", p, q)?;
                // Weighted mean; exact at the ends when ν− = ν+.
                Ok(((p * s.nu_max + q * s.nu_min) / (p + q)).clamp(s.nu_min, s.nu_max))
            }
            Self::Fixed(nu) => {
                if nu.is_finite() && nu > -1.0 && nu < 1.0 {
                    Ok(nu)
                } else {
                    Err(ParamError::new(
                        "nu_hat_fixed",
                        nu,
                        bound!["-1 < ", Key("nu_hat_fixed"), " < 1"],
                    ))
                }
            }
        }
    }
}

impl Rule {
    /// The `a_max` the rule's curves and model take, for the told mass's
    /// `told` and the range `range` of `a_max` over the mass support
    /// (docs/design.md section 11):
    ///
    /// * `minimax_no_overshoot`: `range.lo`, the heaviest mass: with the
    ///   lowest level `ν−`, the lowest braking deceleration of the box, so
    ///   that no mass and level of the supports end past the target;
    /// * `minimax_no_sliding`: `range.hi`, the lightest mass (with `ν+`);
    /// * `minimax` with losses `p`, `q`: the mass `(p·mass_min +
    ///   q·mass_max)/(p + q)`, the combination [37] gives the level (too
    ///   heavy a mass brakes early, as too low a level does);
    /// * `bayes` and `fixed`: `told` (the mass has a range and no density).
    ///
    /// With a known mass every rule takes `told`.
    pub fn acceleration(&self, told: f64, range: crate::control::load::AccelRange) -> f64 {
        if range.is_point() {
            return told;
        }
        match *self {
            Self::MinimaxNoOvershoot => range.lo,
            Self::MinimaxNoSliding => range.hi,
            Self::Minimax { p, q } => {
                // the masses are force_max/a: their combination in 1/a
                let inv = (p / range.hi + q / range.lo) / (p + q);
                (1.0 / inv).clamp(range.lo, range.hi)
            }
            Self::Bayes { .. } | Self::Fixed(_) => told,
        }
    }
}

/// The minimax loss `ℓ_m(ν̂) = max(p(ν+ − ν̂), q(ν̂ − ν−))` [37].
pub fn minimax_loss(p: f64, q: f64, nu_min: f64, nu_max: f64, nu_hat: f64) -> f64 {
    (p * (nu_max - nu_hat)).max(q * (nu_hat - nu_min))
}

/// The Bayes loss `ℓ_b(ν̂) = ∫ ℓ(ν̂, ν) h(ν) dν` [38], by quadrature.
pub fn bayes_loss(p: f64, q: f64, density: &Density, nu_hat: f64) -> f64 {
    let s = density.support();
    let over = crate::numerics::quad::integrate(
        |v| q * (nu_hat - v) * density.pdf(v),
        s.nu_min,
        nu_hat,
        &[],
        0.0,
        1e-13,
        4000,
    );
    let under = crate::numerics::quad::integrate(
        |v| p * (v - nu_hat) * density.pdf(v),
        nu_hat,
        s.nu_max,
        &[],
        0.0,
        1e-13,
        4000,
    );
    over.value + under.value
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::density::{DensityKind, Support};

    fn uniform() -> Density {
        Density::new(Support::new(0.1, 0.5).unwrap(), DensityKind::Uniform).unwrap()
    }

    #[test]
    fn bayes_is_the_quantile_of_order_p_over_p_plus_q() {
        let d = uniform();
        // uniform: quantile p/(p+q) = 0.1 + 0.4·p/(p+q)
        for (p, q) in [(1.0, 1.0), (1.0, 3.0), (5.0, 1.0)] {
            let v = Rule::Bayes { p, q }.estimate(&d).unwrap();
            assert!((v - (0.1 + 0.4 * p / (p + q))).abs() < 1e-15);
        }
        // triangular with mode at the left end: H(ν) = 1 − ((0.5−ν)/0.4)², median
        let t = Density::new(
            Support::new(0.1, 0.5).unwrap(),
            DensityKind::Triangular { mode: 0.1 },
        )
        .unwrap();
        let v = Rule::Bayes { p: 1.0, q: 1.0 }.estimate(&t).unwrap();
        assert!((v - (0.5 - 0.4 * 0.5f64.sqrt())).abs() < 1e-15);
    }

    #[test]
    fn bayes_minimises_the_expected_loss() {
        let d = Density::new(
            Support::new(0.1, 0.5).unwrap(),
            DensityKind::Beta { a: 2.0, b: 3.0 },
        )
        .unwrap();
        let (p, q) = (2.0, 1.0);
        let best = Rule::Bayes { p, q }.estimate(&d).unwrap();
        let l0 = bayes_loss(p, q, &d, best);
        for dv in [-0.02, -0.005, 0.005, 0.02] {
            assert!(bayes_loss(p, q, &d, best + dv) > l0);
        }
    }

    #[test]
    fn minimax_rules() {
        let d = uniform();
        assert_eq!(Rule::MinimaxNoOvershoot.estimate(&d).unwrap(), 0.1);
        assert_eq!(Rule::MinimaxNoSliding.estimate(&d).unwrap(), 0.5);
        let (p, q) = (1.0, 3.0);
        let v = Rule::Minimax { p, q }.estimate(&d).unwrap();
        assert!((v - 0.2).abs() < 1e-15);
        // it is the minimiser of the minimax loss [37]
        let l0 = minimax_loss(p, q, 0.1, 0.5, v);
        for dv in [-0.01, 0.01] {
            assert!(minimax_loss(p, q, 0.1, 0.5, v + dv) > l0);
        }
    }

    #[test]
    fn bad_losses_and_fixed_values_are_named() {
        let d = uniform();
        assert_eq!(
            Rule::Bayes { p: 0.0, q: 1.0 }
                .estimate(&d)
                .unwrap_err()
                .name,
            "loss_p"
        );
        let e = Rule::Bayes {
            p: 1.0,
            q: f64::INFINITY,
        }
        .estimate(&d)
        .unwrap_err();
        assert_eq!(e.name, "loss_q");
        assert!(e.allowed.to_string().contains("minimax_no_overshoot"));
        assert_eq!(
            Rule::Minimax { p: 1.0, q: -1.0 }
                .estimate(&d)
                .unwrap_err()
                .name,
            "loss_q"
        );
        assert_eq!(
            Rule::Fixed(1.0).estimate(&d).unwrap_err().name,
            "nu_hat_fixed"
        );
        assert_eq!(Rule::Fixed(0.7).estimate(&d).unwrap(), 0.7);
    }
}
