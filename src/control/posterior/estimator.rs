//! The estimator: its settings, how it adds readings to the evidence, the
//! posterior, the summaries the rules take and the fitted velocity.

use serde::{Deserialize, Serialize};

use super::distribution::{Grid, Posterior, TruncatedNormal};
use super::evidence::{Evidence, Reading, Segment};
use super::filter::Filter;
use crate::bound;
use crate::control::decision::Rule;
use crate::control::load::AccelRange;
use crate::control::pair::{Credible, PairBox, Quadratic};
use crate::density::{Density, Support, std_normal_quantile};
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

/// What the posterior says of the mass (docs/design.md section 11), for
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
    pub(super) params: AdaptationParams,
    pub(super) prior_mean: f64,
    pub(super) prior_std: f64,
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
    /// to a range (docs/design.md section 11).
    pair: Option<PairBox>,
}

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
    /// which holds the told one (docs/design.md section 11): with a
    /// constant level it learns the pair `(a_max, ν)`; a time-varying
    /// level's filter runs at the heaviest mass. A range of one `a_max`
    /// changes nothing.
    pub fn with_mass_range(mut self, range: AccelRange) -> ParamResult<Self> {
        let told = self.params.a_max;
        range.check_holds(told)?;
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
    pub(super) fn likelihood(&self, e: &Evidence) -> (f64, f64) {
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
    pub(super) fn posterior_of(&self, p: f64, l: f64) -> Posterior<'_> {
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
    /// pair (docs/design.md section 11).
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
