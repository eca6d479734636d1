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
//! **A mass known to a range** (docs/design.md section 12). The same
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

use serde::{Deserialize, Serialize};

use super::decision::Rule;
use super::load::AccelRange;
use super::pair::{Credible, PairBox, Quadratic};
use crate::bound;
use crate::density::{
    Density, Support, std_normal_cdf, std_normal_pdf, std_normal_quantile, std_normal_sf,
};
use crate::error::{Key, ParamError, ParamResult};
use crate::friction::FrictionShape;

/// How the level changes while the body moves: what the evidence forgets.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Memory {
    /// A constant level: nothing is forgotten.
    Constant,
    /// A stationary process in time with correlation time `tau` (s).
    Ou {
        /// `tau` (s), `> 0`.
        tau: f64,
    },
    /// A field along the guideway with correlation length `ell` (m).
    Position {
        /// `ell` (m), `> 0`.
        ell: f64,
    },
}

impl Memory {
    /// `true` for the time-varying levels.
    pub fn varies(self) -> bool {
        !matches!(self, Self::Constant)
    }

    /// The weight that evidence keeps over a step of `dt` seconds in which
    /// the body moved by `dx` metres.
    fn forgetting(self, dt: f64, dx: f64) -> f64 {
        match self {
            Self::Constant => 1.0,
            Self::Ou { tau } => (-dt / tau).exp(),
            Self::Position { ell } => (-dx.abs() / ell).exp(),
        }
    }
}

/// The settings of the adaptive estimate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AdaptationParams {
    /// The prior density of `ν` (the `density` parameters).
    pub prior: Density,
    /// The decision rule applied to the posterior.
    pub rule: Rule,
    /// `credibility` of the credible bounds, `0.5 < c < 1`.
    pub credibility: f64,
    /// The standard deviation `σ` (m/s) of a velocity reading, `> 0`.
    pub noise: f64,
    /// What the evidence forgets.
    pub memory: Memory,
    /// `a_max = force_max / mass` (m/s²) of the told mass.
    pub a_max: f64,
    /// The friction shape the controller assumes.
    pub shape: FrictionShape,
}

/// The running sums of one motion segment (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
struct Segment {
    w: f64,
    sr: f64,
    sb: f64,
    sbb: f64,
    srb: f64,
    /// `A_j`, `B_j` of the last reading.
    a: f64,
    b: f64,
    /// The pair's sums `ΣA`, `ΣA²`, `ΣAB`, `Σ r·A` (a mass known to a
    /// range only; zero otherwise).
    pair: [f64; 4],
}

impl Segment {
    fn add(&mut self, r: f64, b: f64) {
        self.w += 1.0;
        self.sr += r;
        self.sb += b;
        self.sbb += b * b;
        self.srb += r * b;
    }

    /// The pair's sums of the reading just added (`r`, `A`, `B`).
    fn add_pair(&mut self, r: f64, a: f64, b: f64) {
        let s = &mut self.pair;
        s[0] += a;
        s[1] += a * a;
        s[2] += a * b;
        s[3] += r * a;
    }

    /// The pair's centred sums `(S̃_AA, S̃_AB, S̃_rA)`, times `σ²`.
    fn pair_information(&self) -> (f64, f64, f64) {
        if self.w <= 1.0 {
            return (0.0, 0.0, 0.0);
        }
        let [sa, saa, sab, sra] = self.pair;
        (
            saa - sa * sa / self.w,
            sab - sa * self.sb / self.w,
            sra - self.sr * sa / self.w,
        )
    }

    fn scale(&mut self, k: f64) {
        self.w *= k;
        self.sr *= k;
        self.sb *= k;
        self.sbb *= k;
        self.srb *= k;
    }

    /// `(S_BB − S_B²/W, −(S_rB − S_r S_B/W))`: the segment's precision and
    /// precision·mean of `ν`, times `σ²`.
    fn information(&self) -> (f64, f64) {
        if self.w <= 1.0 {
            return (0.0, 0.0);
        }
        let p = self.sbb - self.sb * self.sb / self.w;
        if p <= 0.0 {
            return (0.0, 0.0);
        }
        (p, -(self.srb - self.sr * self.sb / self.w))
    }
}

/// A reading and the control applied after it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct Reading {
    time: f64,
    velocity: f64,
    position: f64,
    u: f64,
}

/// The evidence about `ν` so far: the memory of the adaptive estimate
/// (about twenty numbers).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Evidence {
    /// Precision and precision·mean of the closed segments, times `σ²`.
    p: f64,
    l: f64,
    segment: Segment,
    last: Option<Reading>,
    /// The filter of time-varying levels.
    filter: Filter,
    /// The closed segments' pair information `(S̃_AA, S̃_AB, S̃_rA)`, times
    /// `σ²` (a mass known to a range).
    pair: [f64; 3],
    /// The friction shape at the end of the last step that counted,
    /// `(velocity, f(velocity))`: the Simpson mean of the next step starts
    /// at that reading ([`Estimator::step_shape`]). Derived from the
    /// readings and used only for the same bits, so not serialized: a
    /// restored estimate evaluates it again, to the same bits.
    #[serde(skip)]
    shape_at: Option<(f64, f64)>,
}

/// The Kalman filter of `(velocity, level)` for time-varying levels: the
/// level an Ornstein–Uhlenbeck process with the prior's mean and variance
/// (in time for `ou`, along the path for `position`), the velocity the
/// model's, the readings with noise `σ`.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
struct Filter {
    /// The level's estimate has been initialised from the prior.
    started: bool,
    /// A motion segment is running (the velocity estimate is valid).
    moving: bool,
    v: f64,
    nu: f64,
    pvv: f64,
    pvn: f64,
    pnn: f64,
}

/// What the posterior says, for the law and the outputs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The estimate `ν̂` by the rule.
    pub nu_hat: f64,
    /// The posterior mean.
    pub mean: f64,
    /// The posterior standard deviation.
    pub std: f64,
    /// The lower and upper credible bounds (of the predictive distribution
    /// for time-varying levels).
    pub lower: f64,
    /// The upper credible bound.
    pub upper: f64,
}

/// What the posterior says of the mass (docs/design.md section 12), for
/// the law and the outputs: with a known mass, its `a_max` throughout.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LoadSummary {
    /// `a_max` of the estimate (m/s²): the told mass's, or for a mass
    /// known to a range the rule's point of the pair.
    pub a_hat: f64,
    /// `a_max` at the upper credible bound (the pair's highest point).
    pub a_upper: f64,
    /// The posterior mean of `a_max`.
    pub a_mean: f64,
    /// The posterior mean and standard deviation of the mass, relative to
    /// the told mass (`(1, 0)` for a known mass).
    pub mass: (f64, f64),
}

impl LoadSummary {
    /// A known mass of `a_max` `a`, or a mass the estimate does not learn,
    /// at `a` with the relative moments `mass`.
    fn fixed(a: f64, mass: (f64, f64)) -> Self {
        Self {
            a_hat: a,
            a_upper: a,
            a_mean: a,
            mass,
        }
    }
}

/// The model-fitted velocity of the last reading and its standard error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit {
    /// The fitted velocity (m/s).
    pub velocity: f64,
    /// Its standard error (m/s).
    pub se: f64,
}

/// The adaptive estimator: validated settings and the prior's constants.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Estimator {
    params: AdaptationParams,
    prior_mean: f64,
    prior_std: f64,
    /// The summary of the prior alone (constant levels, no evidence yet).
    prior_summary: Summary,
    /// The mass's summary before any evidence (and throughout, where the
    /// estimate does not learn the mass).
    prior_load: LoadSummary,
    /// The prior's Gaussian factor `(mean, precision)` for the uniform
    /// (precision 0) and truncated-normal priors.
    gaussian: Option<(f64, f64)>,
    /// The `a_max` of the level's model: the told one, or for a
    /// time-varying level with a mass known to a range the heaviest mass's.
    a_model: f64,
    /// The range of `a_max` over the mass support
    /// ([`with_mass_range`](Self::with_mass_range); a point: the mass is
    /// known).
    accel: AccelRange,
    /// The support box of the pair, for a constant level with a mass known
    /// to a range (docs/design.md section 12).
    pair: Option<PairBox>,
}

/// Cells of the grid posterior.
const CELLS: usize = 128;

impl Estimator {
    /// Validates the settings.
    pub fn new(params: AdaptationParams) -> ParamResult<Self> {
        check(params.credibility, params.noise)?;
        match params.rule {
            Rule::Fixed(_) => {
                return Err(ParamError::new(
                    "adaptation",
                    "posterior",
                    bound![
                        "none with ",
                        Key("rule"),
                        " = fixed (a fixed estimate is not learned)"
                    ],
                ));
            }
            Rule::Bayes { p, q } | Rule::Minimax { p, q } => {
                // the losses' own check, with their names
                params.rule.estimate(&params.prior)?;
                debug_assert!(p > 0.0 && q > 0.0);
            }
            Rule::MinimaxNoOvershoot | Rule::MinimaxNoSliding => {}
        }
        let prior = &params.prior;
        let (prior_mean, prior_std) = moments(prior);
        let c = params.credibility;
        let (lower, upper) = (prior.quantile(1.0 - c), prior.quantile(c));
        let a_model = params.a_max;
        let mut est = Self {
            gaussian: prior.gaussian_factor(),
            prior_mean,
            prior_std,
            prior_summary: Summary {
                nu_hat: lower,
                mean: prior_mean,
                std: prior_std,
                lower,
                upper,
            },
            prior_load: LoadSummary::fixed(a_model, (1.0, 0.0)),
            a_model,
            accel: AccelRange::known(a_model),
            pair: None,
            params,
        };
        est.prior_summary.nu_hat = est.rule(|q| est.params.prior.quantile(q), lower, upper);
        Ok(est)
    }

    /// The estimate for a mass known only to the range `range` of `a_max`,
    /// which holds the told one (docs/design.md section 12): with a
    /// constant level it learns the pair `(a_max, ν)`; a time-varying
    /// level's filter runs at the heaviest mass. A range of one `a_max`
    /// changes nothing.
    pub fn with_mass_range(mut self, range: AccelRange) -> ParamResult<Self> {
        let told = self.params.a_max;
        if !(range.lo <= range.hi && range.contains(told)) {
            return Err(ParamError::real(
                "a_max",
                told,
                bound![
                    Key("force_max"),
                    "/",
                    Key("mass_max"),
                    format!(" = {} <= a_max <= ", range.lo),
                    Key("force_max"),
                    "/",
                    Key("mass_min"),
                    format!(" = {}", range.hi)
                ],
            ));
        }
        if range.is_point() {
            return Ok(self);
        }
        self.accel = range;
        if self.params.memory.varies() {
            self.a_model = range.lo;
            self.prior_load = LoadSummary::fixed(range.lo, Self::mass_prior(told, range));
            return Ok(self);
        }
        let s = self.params.prior.support();
        self.pair = Some(PairBox {
            rho: (range.lo / told, range.hi / told),
            nu: (s.nu_min, s.nu_max),
        });
        (self.prior_summary, self.prior_load) = self.pair_summary(&Evidence::default());
        Ok(self)
    }

    /// The mass uniform on its support, relative to the told mass: its mean
    /// and standard deviation.
    fn mass_prior(told: f64, range: AccelRange) -> (f64, f64) {
        if range.is_point() {
            return (1.0, 0.0);
        }
        let (lo, hi) = (told / range.hi, told / range.lo);
        (0.5 * (lo + hi), (hi - lo) / 12f64.sqrt())
    }

    /// The settings.
    pub fn params(&self) -> &AdaptationParams {
        &self.params
    }

    fn support(&self) -> Support {
        self.params.prior.support()
    }

    /// Adds the step that ends with the reading `(y, x)` at `time` to the
    /// evidence (the control applied over it was recorded by
    /// [`applied`](Self::applied)).
    pub fn observe(&self, e: &mut Evidence, time: f64, y: f64, x: f64) {
        self.observe_with(e, time, y, x, |dt, u| self.a_model * dt * u);
    }

    /// As [`observe`](Self::observe), for a body driven through a drive
    /// chain: `impulse` is `∫F dt` over the step, the force `F` (a fraction
    /// of `force_max`) that reached the body after the dead time and the
    /// lag, in place of the control recorded by [`applied`](Self::applied)
    /// times the step.
    pub fn observe_impulse(&self, e: &mut Evidence, time: f64, y: f64, x: f64, impulse: f64) {
        self.observe_with(e, time, y, x, |_, _| self.a_model * impulse);
    }

    /// The step's evidence; `pushed(dt, u)`: the velocity the force added
    /// over the step of `dt` seconds after the control `u` was applied.
    #[inline(always)]
    fn observe_with(
        &self,
        e: &mut Evidence,
        time: f64,
        y: f64,
        x: f64,
        pushed: impl Fn(f64, f64) -> f64,
    ) {
        let Some(r) = e.last else {
            return;
        };
        let dt = time - r.time;
        if dt.is_nan() || dt <= 0.0 {
            return;
        }
        let keep = self.params.memory.forgetting(dt, x - r.position);
        if self.params.memory.varies() {
            self.filter(e, r, dt, y, keep, pushed(dt, r.u));
            return;
        }
        if keep < 1.0 {
            e.p *= keep;
            e.l *= keep;
            e.segment.scale(keep);
        }
        let floor = 3.0 * self.params.noise;
        let moving = r.velocity * y > 0.0 && r.velocity.abs() > floor && y.abs() > floor;
        if !moving {
            self.close(e);
            return;
        }
        let seg = &mut e.segment;
        if seg.w == 0.0 {
            seg.add(r.velocity, 0.0);
        }
        let mean_f = self.step_shape(&mut e.shape_at, r.velocity, y);
        seg.a += pushed(dt, r.u);
        seg.b += self.a_model * dt * mean_f;
        seg.add(y - seg.a, seg.b);
        if self.pair.is_some() {
            Self::add_pair(seg, y);
        }
    }

    /// The pair's sums of the reading `y` just added to `seg` (a mass known
    /// to a range; out of line, as the loop of a known mass needs none).
    #[inline(never)]
    fn add_pair(seg: &mut Segment, y: f64) {
        seg.add_pair(y - seg.a, seg.a, seg.b);
    }

    /// The filter's step for time-varying levels (`keep`: the level's
    /// autocorrelation over the step; `pushed`: the velocity the force
    /// added over it).
    fn filter(&self, e: &mut Evidence, r: Reading, dt: f64, y: f64, keep: f64, pushed: f64) {
        let (mu, var) = (self.prior_mean, self.prior_std * self.prior_std);
        let k = &mut e.filter;
        if !k.started {
            *k = Filter {
                started: true,
                nu: mu,
                pnn: var,
                ..Filter::default()
            };
        }
        let s2 = self.params.noise * self.params.noise;
        let floor = 3.0 * self.params.noise;
        let moving = r.velocity * y > 0.0 && r.velocity.abs() > floor && y.abs() > floor;
        if moving && !k.moving {
            // a segment starts at the reading r
            k.v = r.velocity;
            k.pvv = s2;
            k.pvn = 0.0;
        }
        let g = if moving {
            self.a_model * dt * self.step_shape(&mut e.shape_at, r.velocity, y)
        } else {
            0.0
        };
        // predict: v += a·dt·u − g·ν, ν ← μ + keep·(ν − μ)
        k.v += pushed - g * k.nu;
        k.nu = mu + keep * (k.nu - mu);
        let pvv = k.pvv - 2.0 * g * k.pvn + g * g * k.pnn;
        let pvn = keep * (k.pvn - g * k.pnn);
        let pnn = keep * keep * k.pnn + var * (1.0 - keep * keep);
        k.moving = moving;
        if !moving {
            k.pvv = 0.0;
            k.pvn = 0.0;
            k.pnn = pnn;
            return;
        }
        // update with the reading y
        let sy = pvv + s2;
        let innovation = y - k.v;
        k.v += pvv / sy * innovation;
        k.nu += pvn / sy * innovation;
        k.pvv = pvv - pvv * pvv / sy;
        k.pvn = pvn - pvv * pvn / sy;
        k.pnn = (pnn - pvn * pvn / sy).max(0.0);
    }

    /// The mean friction shape over the step from the reading `from` to the
    /// reading `to` (Simpson's rule on the readings). Each evaluation of the
    /// shape is an `exp` with Stribeck friction, and each step starts at
    /// the reading the last one ended at: the shape there is taken from
    /// `shape_at` when it is that reading's (the same bits), and
    /// `shape_at` then holds the shape at `to`.
    fn step_shape(&self, shape_at: &mut Option<(f64, f64)>, from: f64, to: f64) -> f64 {
        let f = &self.params.shape;
        let at_from = match *shape_at {
            Some((v, fv)) if v.to_bits() == from.to_bits() => fv,
            _ => f.f(from),
        };
        let at_to = f.f(to);
        *shape_at = Some((to, at_to));
        (at_from + 4.0 * f.f(0.5 * (from + to)) + at_to) / 6.0
    }

    /// Ends the current motion segment.
    fn close(&self, e: &mut Evidence) {
        let (p, l) = e.segment.information();
        e.p += p;
        e.l += l;
        if self.pair.is_some() && p > 0.0 {
            let (aa, ab, ra) = e.segment.pair_information();
            e.pair[0] += aa;
            e.pair[1] += ab;
            e.pair[2] += ra;
        }
        e.segment = Segment::default();
    }

    /// Records the reading at `time` and the control `u` applied after it.
    pub fn applied(&self, e: &mut Evidence, time: f64, y: f64, x: f64, u: f64) {
        e.last = Some(Reading {
            time,
            velocity: y,
            position: x,
            u,
        });
    }

    /// The likelihood's precision and precision·mean of `ν` (in `1/σ²`).
    fn likelihood(&self, e: &Evidence) -> (f64, f64) {
        let (p, l) = e.segment.information();
        let s2 = self.params.noise * self.params.noise;
        ((e.p + p) / s2, (e.l + l) / s2)
    }

    /// The posterior of `ν` given the evidence.
    pub fn posterior(&self, e: &Evidence) -> Posterior<'_> {
        if self.params.memory.varies() {
            let k = &e.filter;
            if !k.started || self.support().is_point() {
                return Posterior::Prior(&self.params.prior);
            }
            return Posterior::Normal(TruncatedNormal::new(
                self.support(),
                k.nu,
                k.pnn.sqrt().max(1e-300),
            ));
        }
        let (p, l) = self.likelihood(e);
        self.posterior_of(p, l)
    }

    /// The posterior for a Gaussian likelihood of precision `p` and
    /// precision·mean `l` (inlined: out of the summary's line, where its
    /// second caller, the Bayes rule of a mass known to a range, would
    /// leave it, the adaptive steps cost 18 instructions more).
    #[inline(always)]
    fn posterior_of(&self, p: f64, l: f64) -> Posterior<'_> {
        let s = self.support();
        if s.is_point() || p.is_nan() || p <= 0.0 || !p.is_finite() {
            return Posterior::Prior(&self.params.prior);
        }
        // A likelihood wider than the support (the first steps) leaves the
        // truncated normal's closed form to cancellation: the grid then.
        let wide = p * s.width() * s.width() < 1.0;
        match self.gaussian {
            Some((m0, p0)) if !wide || p0 * s.width() * s.width() >= 1.0 => {
                let pt = p + p0;
                Posterior::Normal(TruncatedNormal::new(
                    s,
                    (l + p0 * m0) / pt,
                    pt.sqrt().recip(),
                ))
            }
            _ => Posterior::Grid(Box::new(Grid::new(
                &self.params.prior,
                l / p,
                p.sqrt().recip(),
            ))),
        }
    }

    /// The estimate, the posterior moments and the credible bounds.
    /// `horizon`: for time-varying levels, the time (`ou`, s) or distance
    /// (`position`, m) left to stop, over which the braking level is
    /// predicted.
    ///
    /// With a mass known to a range the summaries are
    /// [`pair_summary`](Self::pair_summary)'s (without evidence both are
    /// the prior's).
    pub fn summary(&self, e: &Evidence, horizon: f64) -> Summary {
        let post = self.posterior(e);
        let (mean, std) = match post {
            Posterior::Prior(_) if !self.params.memory.varies() => return self.prior_summary,
            Posterior::Prior(_) => (self.prior_mean, self.prior_std),
            _ => post.moments(),
        };
        let c = self.params.credibility;
        let (nu_hat, lower, upper) = match self.params.memory {
            Memory::Constant => {
                let (lo, hi) = (post.quantile(1.0 - c), post.quantile(c));
                (self.rule(|q| post.quantile(q), lo, hi), lo, hi)
            }
            Memory::Ou { tau: scale } | Memory::Position { ell: scale } => {
                let pred = self.predictive(mean, std, horizon / scale);
                let (lo, hi) = (pred.quantile(1.0 - c), pred.quantile(c));
                (self.rule(|q| pred.quantile(q), lo, hi), lo, hi)
            }
        };
        Summary {
            nu_hat,
            mean,
            std,
            lower,
            upper,
        }
    }

    /// The mass's summary before any evidence (throughout, where the
    /// estimate does not learn the mass: a known mass, a time-varying level).
    pub fn prior_load(&self) -> LoadSummary {
        self.prior_load
    }

    /// `true` when the estimate learns the pair `(a_max, ν)` (a mass known
    /// to a range, a constant level).
    #[inline]
    pub fn learns_the_mass(&self) -> bool {
        self.pair.is_some()
    }

    /// The pair's information (a mass known to a range): the closed
    /// segments' and the open one's, in `1/σ²`, as `[M_ρρ, M_ρτ, M_ττ,
    /// l_ρ, l_τ]` (`None` for a known mass): all the summary depends on.
    pub fn pair_information(&self, e: &Evidence) -> Option<[f64; 5]> {
        self.pair?;
        let (p, l) = e.segment.information();
        let (aa, ab, ra) = if p > 0.0 {
            e.segment.pair_information()
        } else {
            (0.0, 0.0, 0.0)
        };
        let s2 = self.params.noise * self.params.noise;
        let (p, l) = (e.p + p, e.l + l);
        let (aa, ab, ra) = (e.pair[0] + aa, e.pair[1] + ab, e.pair[2] + ra);
        Some([aa / s2, -ab / s2, p / s2, (ra + aa) / s2, (l - ab) / s2])
    }

    /// The pair's quadratic form (a mass known to a range).
    fn pair_quadratic(&self, e: &Evidence, b: &PairBox) -> Quadratic {
        let [rr, rt, tt, lr, lt] = self.pair_information(e).unwrap_or_default();
        Quadratic::new(rr, rt, tt, (lr, lt), b)
    }

    /// The summaries for a mass known to a range: the rule's point of the
    /// pair (docs/design.md section 12).
    pub fn pair_summary(&self, e: &Evidence) -> (Summary, LoadSummary) {
        let b = self.pair.expect("a pair box");
        let c = self.params.credibility;
        let z = std_normal_quantile(c);
        let set = Credible::new(self.pair_quadratic(e, &b), &b, z);
        let (lo, hi) = set.extremes();
        let moments = set.moments(&self.params.prior);
        let nu = |p: (f64, f64)| (p.1 / p.0).clamp(b.nu.0, b.nu.1);
        let (rho, nu_hat) = match self.params.rule {
            Rule::MinimaxNoSliding => (hi.0, nu(hi)),
            Rule::Minimax { p, q } => {
                // in the mass (1/ρ) as the rule without adaptation combines
                let inv = (p / hi.0 + q / lo.0) / (p + q);
                (1.0 / inv, (p * nu(hi) + q * nu(lo)) / (p + q))
            }
            Rule::Bayes { p, q } => {
                let rho = moments.rho_mean.clamp(b.rho.0, b.rho.1);
                let (pc, lc) = set.conditional(rho);
                (rho, self.posterior_of(pc, lc).quantile(p / (p + q)))
            }
            // MinimaxNoOvershoot, and Fixed (refused by `new`)
            _ => (lo.0, nu(lo)),
        };
        let told = self.params.a_max;
        let a = |rho: f64| (told * rho).clamp(self.accel.lo, self.accel.hi);
        let summary = Summary {
            nu_hat,
            mean: moments.nu_mean,
            std: moments.nu_std,
            lower: nu(lo),
            upper: nu(hi),
        };
        let load = LoadSummary {
            a_hat: a(rho),
            a_upper: a(hi.0),
            a_mean: a(moments.rho_mean),
            mass: (moments.mass_mean, moments.mass_std),
        };
        (summary, load)
    }

    fn rule(&self, quantile: impl Fn(f64) -> f64, lower: f64, upper: f64) -> f64 {
        match self.params.rule {
            Rule::Bayes { p, q } => quantile(p / (p + q)),
            Rule::MinimaxNoOvershoot => lower,
            Rule::MinimaxNoSliding => upper,
            Rule::Minimax { p, q } => (p * upper + q * lower) / (p + q),
            // refused by `new`
            Rule::Fixed(nu) => nu,
        }
    }

    /// The predictive distribution of the mean level over `x` correlation
    /// times (or lengths) from now.
    fn predictive(&self, mean: f64, std: f64, x: f64) -> TruncatedNormal {
        let (g, own) = ou_average(x.max(0.0));
        let mu = self.prior_mean;
        let m = mu + (mean - mu) * g;
        let var = g * g * std * std + self.prior_std * self.prior_std * own;
        TruncatedNormal::new(self.support(), m, var.sqrt().max(1e-300))
    }

    /// The model-fitted velocity at the reading `(y, x)` at `time`, had it
    /// been observed (pure: the evidence is not changed). Outside a motion
    /// segment, or while it has fewer than three readings, the reading
    /// itself, and rest for a reading within `3σ` of rest: the noise of a
    /// body at rest is not a velocity to null.
    pub fn fitted(&self, e: &Evidence, time: f64, y: f64, x: f64) -> Fit {
        let mut e = *e;
        self.observe(&mut e, time, y, x);
        let seg = &e.segment;
        let sigma = self.params.noise;
        let reading = Fit {
            velocity: if y.abs() <= 3.0 * sigma { 0.0 } else { y },
            se: sigma,
        };
        if self.params.memory.varies() {
            let k = &e.filter;
            return if k.moving {
                Fit {
                    velocity: k.v,
                    se: k.pvv.sqrt(),
                }
            } else {
                reading
            };
        }
        if seg.w < 3.0 - 1e-9 || e.last.is_none() {
            return reading;
        }
        if let Some(b) = &self.pair {
            return self.pair_fitted(&e, b);
        }
        let (p, l) = self.likelihood(&e);
        let s = self.support();
        let nu = if p > 0.0 {
            (l / p).clamp(s.nu_min, s.nu_max)
        } else {
            self.prior_mean
        };
        let v0 = (seg.sr + nu * seg.sb) / seg.w;
        let (pc, _) = seg.information();
        let db = seg.b - seg.sb / seg.w;
        let var = 1.0 / seg.w + if pc > 0.0 { db * db / pc } else { 0.0 };
        Fit {
            velocity: v0 + seg.a - nu * seg.b,
            se: sigma * var.sqrt(),
        }
    }
}

impl Estimator {
    /// [`fitted`](Self::fitted) for a mass known to a range: the velocity
    /// of the box's best fit of the pair at the last reading of the
    /// segment, and its standard error (the segment's own information).
    fn pair_fitted(&self, e: &Evidence, b: &PairBox) -> Fit {
        let seg = &e.segment;
        let sigma = self.params.noise;
        let set = Credible::new(self.pair_quadratic(e, b), b, 0.0);
        let (rho, tau) = set.fit;
        let [sa, ..] = seg.pair;
        // r = v0 + (ρ − 1)·A − τ·B
        let v0 = (seg.sr - (rho - 1.0) * sa + tau * seg.sb) / seg.w;
        // the fit's variance at the last reading: 1/W + gᵀ M⁻¹ g over the
        // directions the segment itself informs
        let (p, _) = seg.information();
        let (aa, ab, _) = seg.pair_information();
        let g = (seg.a - sa / seg.w, -(seg.b - seg.sb / seg.w));
        let m = [[aa, -ab], [-ab, p]];
        Fit {
            velocity: v0 + rho * seg.a - tau * seg.b,
            se: sigma * (1.0 / seg.w + inverse_form(m, g)).sqrt(),
        }
    }
}

/// `gᵀ M⁺ g` for a 2 × 2 symmetric positive semi-definite `M`, over its
/// directions above rounding.
fn inverse_form(m: [[f64; 2]; 2], g: (f64, f64)) -> f64 {
    let (a, b, c) = (m[0][0], m[0][1], m[1][1]);
    let (mean, half) = (0.5 * (a + c), 0.5 * (a - c));
    let l1 = mean + half.hypot(b);
    if l1.is_nan() || l1 <= 0.0 {
        return 0.0;
    }
    let l2 = ((a * c - b * b) / l1).max(0.0);
    let e1 = if half >= 0.0 {
        (l1 - c, b)
    } else {
        (b, l1 - a)
    };
    let n = e1.0.hypot(e1.1);
    let e1 = if n > 0.0 {
        (e1.0 / n, e1.1 / n)
    } else {
        (1.0, 0.0)
    };
    let (g1, g2) = (g.0 * e1.0 + g.1 * e1.1, -g.0 * e1.1 + g.1 * e1.0);
    let mut s = g1 * g1 / l1;
    if l2 > 1e-12 * l1 {
        s += g2 * g2 / l2;
    }
    s
}

/// Checks `credibility` (`0.5 < c < 1`) and `adaptation_noise` (`> 0`).
pub fn check(credibility: f64, noise: f64) -> ParamResult<()> {
    if !(credibility > 0.5 && credibility < 1.0) {
        return Err(ParamError::new(
            "credibility",
            credibility,
            bound!["0.5 < ", Key("credibility"), " < 1"],
        ));
    }
    if !(noise.is_finite() && noise > 0.0) {
        return Err(ParamError::new(
            "adaptation_noise",
            noise,
            bound!["0 < ", Key("adaptation_noise"), " < inf"],
        ));
    }
    Ok(())
}

/// The mean and standard deviation of a density.
pub fn moments(d: &Density) -> (f64, f64) {
    let s = d.support();
    let mean = d.mean();
    if s.is_point() {
        return (mean, 0.0);
    }
    let var = crate::numerics::quad::integrate(
        |v| (v - mean).powi(2) * d.pdf(v),
        s.nu_min,
        s.nu_max,
        &[],
        0.0,
        1e-12,
        4000,
    )
    .value;
    (mean, var.max(0.0).sqrt())
}

/// For `x = T/τ`: `g = (1 − e^{−x})/x`, the weight of the current level in
/// the mean level over `T`, and `(2x − 3 + 4e^{−x} − e^{−2x})/x²`, the
/// variance of that mean given the current level, in units of the
/// stationary variance. Series for small `x`, where both cancel.
pub fn ou_average(x: f64) -> (f64, f64) {
    if x < 1e-3 {
        // g = 1 − x/2 + x²/6, own = 2x/3 − x²/2 + …
        return (1.0 - x / 2.0 + x * x / 6.0, 2.0 * x / 3.0 - x * x / 2.0);
    }
    let e = (-x).exp();
    let g = -(-x).exp_m1() / x;
    let own = (2.0 * x - 3.0 + 4.0 * e - e * e) / (x * x);
    (g, own.max(0.0))
}

/// The time-optimal time (s) to bring a body at distance `d` before a rest
/// target (m, `> 0` when the target is ahead) with velocity `v` toward it
/// (m/s) to rest there, for Coulomb friction of level `nu` and `a_max`:
/// the horizon of the predicted braking level.
pub fn time_to_go(d: f64, v: f64, a_max: f64, nu: f64) -> f64 {
    let (a1, a2) = (a_max * (1.0 - nu), a_max * (1.0 + nu));
    if v < 0.0 {
        // stop the reverse motion first, then a move from rest
        let t = -v / a2;
        return t + time_to_go(d + v * v / (2.0 * a2), 0.0, a_max, nu);
    }
    let brake = v * v / (2.0 * a2);
    if d <= brake {
        return v / a2;
    }
    // accelerate to the peak speed, brake from it
    let vp = ((2.0 * d + v * v / a1) / (1.0 / a1 + 1.0 / a2)).sqrt();
    (vp - v) / a1 + vp / a2
}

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
const TAIL: f64 = 8.0;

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
    fn new(prior: &Density, m: f64, s: f64) -> Self {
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

    fn cdf(&self, nu: f64) -> f64 {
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

    fn quantile(&self, q: f64) -> f64 {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::density::DensityKind;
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
            let breaks: Vec<f64> = [near - 3.0 * s, near, near + 3.0 * s, 0.33]
                .into_iter()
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
