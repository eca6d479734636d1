//! The posterior of the level as a distribution: the prior itself, a normal
//! truncated to the support (closed forms), or the prior times the
//! likelihood on a grid of cells.

use crate::density::{
    Density, Support, std_normal_cdf, std_normal_pdf, std_normal_quantile, std_normal_sf,
};

/// Cells of the grid posterior.
const CELLS: usize = 128;

/// The posterior of `ν`.
#[derive(Debug, Clone)]
pub enum Posterior<'a> {
    /// No evidence yet: the prior.
    Prior(&'a Density),
    /// A normal truncated to the support (uniform and normal priors).
    Normal(TruncatedNormal),
    /// The product of the prior and the likelihood on a grid.
    Grid(Box<Grid>),
}

impl Posterior<'_> {
    /// The quantile of order `q`.
    pub fn quantile(&self, q: f64) -> f64 {
        match self {
            Self::Prior(d) => d.quantile(q),
            Self::Normal(n) => n.quantile(q),
            Self::Grid(g) => g.quantile(q),
        }
    }

    /// The mean.
    pub fn mean(&self) -> f64 {
        match self {
            Self::Prior(d) => d.mean(),
            Self::Normal(n) => n.mean(),
            Self::Grid(g) => g.mean,
        }
    }

    /// The standard deviation.
    pub fn std(&self) -> f64 {
        match self {
            Self::Prior(d) => {
                let s = d.support();
                if s.is_point() {
                    return 0.0;
                }
                let m = d.mean();
                crate::numerics::quad::integrate(
                    |v| (v - m).powi(2) * d.pdf(v),
                    s.nu_min,
                    s.nu_max,
                    &[],
                    0.0,
                    1e-12,
                    4000,
                )
                .value
                .sqrt()
            }
            Self::Normal(n) => n.std(),
            Self::Grid(g) => g.std,
        }
    }

    /// The mean and the standard deviation together (a truncated normal's
    /// two end densities once for both).
    pub fn moments(&self) -> (f64, f64) {
        match self {
            Self::Normal(n) => n.moments(),
            _ => (self.mean(), self.std()),
        }
    }

    /// The CDF at `nu`.
    pub fn cdf(&self, nu: f64) -> f64 {
        match self {
            Self::Prior(d) => d.cdf(nu),
            Self::Normal(n) => n.cdf(nu),
            Self::Grid(g) => g.cdf(nu),
        }
    }
}

/// `N(m, s²)` truncated to a support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruncatedNormal {
    lo: f64,
    hi: f64,
    m: f64,
    s: f64,
    form: Form,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Form {
    /// `Φ(β) − Φ(α) = z` (`upper`: `Q(α) − Q(β)`, for `α > 0`); `at_alpha`
    /// is `Φ(α)` (`Q(α)`).
    Central {
        alpha: f64,
        beta: f64,
        z: f64,
        at_alpha: f64,
        upper: bool,
    },
    /// The normal's mass is far outside the support, beyond its end `end`:
    /// the truncated exponential `∝ e^{−k·t}` of the distance
    /// `t = inward·(ν − end)` from that end (`inward` = +1 at `lo`, −1 at
    /// `hi`), `k = |end − m|/s²`. `e = e^{−kw}` and `em1 = e^{−kw} − 1` (`w`
    /// the support's width) enter the CDF, the quantile, the mean and the
    /// standard deviation: evaluated once here, not in each (a summary asks
    /// for two quantiles, the mean and the standard deviation).
    Tail {
        end: f64,
        inward: f64,
        k: f64,
        e: f64,
        em1: f64,
    },
}

/// Beyond this many standard deviations outside the support the tail form.
pub(super) const TAIL: f64 = 8.0;

impl TruncatedNormal {
    /// `N(m, s²)` truncated to `support` (`s > 0`). Inlined into the
    /// posterior of every step's summary: out of line (where the tail
    /// form's two exponentials leave it) the call and its returned form
    /// cost about 20 instructions a step.
    #[inline]
    pub fn new(support: Support, m: f64, s: f64) -> Self {
        let (lo, hi) = (support.nu_min, support.nu_max);
        let (alpha, beta) = ((lo - m) / s, (hi - m) / s);
        let tail = |end: f64, inward: f64, k: f64| {
            let kw = k * (hi - lo);
            Form::Tail {
                end,
                inward,
                k,
                e: (-kw).exp(),
                em1: (-kw).exp_m1(),
            }
        };
        let form = if alpha > TAIL {
            tail(lo, 1.0, (lo - m) / (s * s))
        } else if beta < -TAIL {
            tail(hi, -1.0, (m - hi) / (s * s))
        } else if alpha > 0.0 {
            let at_alpha = std_normal_sf(alpha);
            Form::Central {
                alpha,
                beta,
                z: at_alpha - std_normal_sf(beta),
                at_alpha,
                upper: true,
            }
        } else {
            let at_alpha = std_normal_cdf(alpha);
            Form::Central {
                alpha,
                beta,
                z: std_normal_cdf(beta) - at_alpha,
                at_alpha,
                upper: false,
            }
        };
        Self { lo, hi, m, s, form }
    }

    /// The CDF.
    pub fn cdf(&self, nu: f64) -> f64 {
        if nu <= self.lo {
            return 0.0;
        }
        if nu >= self.hi {
            return 1.0;
        }
        match self.form {
            Form::Central {
                z, at_alpha, upper, ..
            } => {
                let x = (nu - self.m) / self.s;
                let c = if upper {
                    (at_alpha - std_normal_sf(x)) / z
                } else {
                    (std_normal_cdf(x) - at_alpha) / z
                };
                c.clamp(0.0, 1.0)
            }
            Form::Tail {
                end,
                inward,
                k,
                em1,
                ..
            } => {
                let f = (-(-k * inward * (nu - end)).exp_m1()) / (-em1);
                if inward > 0.0 { f } else { 1.0 - f }
            }
        }
    }

    /// The quantile of order `q`.
    pub fn quantile(&self, q: f64) -> f64 {
        let q = q.clamp(0.0, 1.0);
        let nu = match self.form {
            Form::Central {
                alpha,
                beta,
                z,
                at_alpha,
                upper,
            } => {
                let x = if upper {
                    -std_normal_quantile(at_alpha - q * z)
                } else {
                    std_normal_quantile(at_alpha + q * z)
                };
                self.m + self.s * x.clamp(alpha, beta)
            }
            Form::Tail {
                end,
                inward,
                k,
                em1,
                ..
            } => {
                let q = if inward > 0.0 { q } else { 1.0 - q };
                // F = (1 − e^{−k t})/(1 − e^{−k w})  ⇒  t = −ln(1 − q(1 − e^{−k w}))/k
                let t = -(q * em1).ln_1p() / k;
                end + inward * t
            }
        };
        nu.clamp(self.lo, self.hi)
    }

    /// The mean.
    pub fn mean(&self) -> f64 {
        match self.form {
            Form::Central { alpha, beta, z, .. } => {
                self.central_mean(std_normal_pdf(alpha), std_normal_pdf(beta), z)
            }
            Form::Tail {
                end,
                inward,
                k,
                e,
                em1,
            } => {
                let w = self.hi - self.lo;
                // E[t] = 1/k − w e^{−kw}/(1 − e^{−kw})
                end + inward * (1.0 / k - w * e / (-em1))
            }
        }
    }

    /// The standard deviation.
    pub fn std(&self) -> f64 {
        match self.form {
            Form::Central { alpha, beta, z, .. } => {
                let (pa, pb) = (std_normal_pdf(alpha), std_normal_pdf(beta));
                self.central_std(alpha, beta, pa, pb, z)
            }
            Form::Tail { k, e, em1, .. } => {
                let w = self.hi - self.lo;
                // Var[t] = 1/k² − w² e^{−kw}/(1 − e^{−kw})²
                let d = -em1;
                (1.0 / (k * k) - w * w * e / (d * d)).max(0.0).sqrt()
            }
        }
    }
}

impl TruncatedNormal {
    /// [`mean`](Self::mean) and [`std`](Self::std) with the end densities
    /// `φ(α)`, `φ(β)` evaluated once.
    pub fn moments(&self) -> (f64, f64) {
        match self.form {
            Form::Central { alpha, beta, z, .. } => {
                let (pa, pb) = (std_normal_pdf(alpha), std_normal_pdf(beta));
                (
                    self.central_mean(pa, pb, z),
                    self.central_std(alpha, beta, pa, pb, z),
                )
            }
            Form::Tail { .. } => (self.mean(), self.std()),
        }
    }

    /// The central form's mean from `φ(α)`, `φ(β)` and the mass `z`.
    fn central_mean(&self, pa: f64, pb: f64, z: f64) -> f64 {
        let m = self.m + self.s * (pa - pb) / z;
        m.clamp(self.lo, self.hi)
    }

    /// The central form's standard deviation from `α`, `β`, `φ(α)`, `φ(β)`
    /// and the mass `z`.
    fn central_std(&self, alpha: f64, beta: f64, pa: f64, pb: f64, z: f64) -> f64 {
        let d = (pa - pb) / z;
        // ±∞ bounds have zero pdf and contribute 0·∞: guard them
        let ta = if alpha.is_finite() { alpha * pa } else { 0.0 };
        let tb = if beta.is_finite() { beta * pb } else { 0.0 };
        let v = 1.0 + (ta - tb) / z - d * d;
        self.s * v.max(0.0).sqrt()
    }
}

/// The prior times a Gaussian likelihood, by cells.
#[derive(Debug, Clone)]
pub struct Grid {
    a: f64,
    dx: f64,
    /// The cumulative mass at the cells' right ends, normalised.
    cum: [f64; CELLS],
    mean: f64,
    std: f64,
}

impl Grid {
    pub(super) fn new(prior: &Density, m: f64, s: f64) -> Self {
        let sup = prior.support();
        // The window where the likelihood is within e^{−18} of its largest
        // value on the support (taken at `near`): `|ν − m| <= R`.
        let near = m.clamp(sup.nu_min, sup.nu_max);
        let r = ((near - m).powi(2) + 36.0 * s * s).sqrt();
        let a = (m - r).max(sup.nu_min);
        let b = (m + r).min(sup.nu_max);
        let dx = (b - a) / CELLS as f64;
        // the likelihood relative to its largest value in the window
        let z0 = (near - m) / s;
        let mut cum = [0.0; CELLS];
        let (mut total, mut s1, mut s2) = (0.0, 0.0, 0.0);
        for (i, c) in cum.iter_mut().enumerate() {
            let x = a + (i as f64 + 0.5) * dx;
            let z = (x - m) / s;
            let w = prior.pdf(x) * (-0.5 * (z - z0) * (z + z0)).exp();
            total += w;
            s1 += w * x;
            s2 += w * x * x;
            *c = total;
        }
        if total.is_nan() || total <= 0.0 || !total.is_finite() {
            // the prior vanishes where the likelihood is: the likelihood alone
            let t = TruncatedNormal::new(sup, m, s);
            let (mean, std) = (t.mean(), t.std());
            let mut cum = [0.0; CELLS];
            for (i, c) in cum.iter_mut().enumerate() {
                *c = t.cdf(a + (i as f64 + 1.0) * dx);
            }
            return Self {
                a,
                dx,
                cum,
                mean,
                std,
            };
        }
        for c in cum.iter_mut() {
            *c /= total;
        }
        let mean = s1 / total;
        let var = s2 / total - mean * mean + dx * dx / 12.0;
        Self {
            a,
            dx,
            cum,
            mean,
            std: var.max(0.0).sqrt(),
        }
    }

    pub(super) fn cdf(&self, nu: f64) -> f64 {
        let t = (nu - self.a) / self.dx;
        if t <= 0.0 {
            return 0.0;
        }
        if t >= CELLS as f64 {
            return 1.0;
        }
        let i = t as usize;
        let before = if i == 0 { 0.0 } else { self.cum[i - 1] };
        before + (self.cum[i] - before) * (t - i as f64)
    }

    pub(super) fn quantile(&self, q: f64) -> f64 {
        let i = self.cum.partition_point(|&c| c < q).min(CELLS - 1);
        let before = if i == 0 { 0.0 } else { self.cum[i - 1] };
        let mass = self.cum[i] - before;
        let frac = if mass > 0.0 {
            ((q - before) / mass).clamp(0.0, 1.0)
        } else {
            0.5
        };
        self.a + (i as f64 + frac) * self.dx
    }
}
