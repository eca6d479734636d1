//! The adaptive estimate inside the sampled closed loop (docs/design.md
//! section 9): what [`super::controller::ClosedLoop`] does with the
//! posterior of [`super::posterior`].
//!
//! * Each committed step adds its readings to the evidence, and the law's
//!   estimate `ν̂` (its switching curve, from a [`LevelFamily`]: closed
//!   forms or interpolated tables) moves to the rule's value on the
//!   posterior: the curve follows the estimate every step.
//! * The law is fed the model-fitted velocity of the motion segment, not the
//!   raw reading: raw readings near the curve make it chatter and overshoot.
//! * Near the stop (rest targets), the step before the last keeps the
//!   velocity positive for every plausible level (up to the upper credible
//!   bound) and velocity error (3 standard errors of the fit): else the body
//!   stops inside the step with `|u| > ν` and creeps back.
//! * Time-varying levels: once braking has begun in a manoeuvre the control
//!   never pushes again (at most the friction compensation of `ν̂`) until
//!   the body has stopped: a level that fell after the switch is met by
//!   coasting, not by a second acceleration that the next rise of the level
//!   would turn into an overshoot.

use serde::{Deserialize, Serialize};

use super::family::LevelFamily;
use super::inputs::Inputs;
use super::model::Model;
use super::posterior::{Estimator, Evidence, LoadSummary, Summary, time_to_go};

/// The adaptive estimate's settings and memory.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Adaptive {
    estimator: Estimator,
    /// The curves of the levels the estimate can take.
    family: LevelFamily,
    evidence: Evidence,
    summary: Summary,
    /// What the posterior says of the mass (docs/design.md section 11).
    load: LoadSummary,
    /// The direction of motion (±1, target frame) in which braking began,
    /// while the body has not stopped or reversed since; 0 otherwise.
    braking: f64,
    /// A mass known to a range: the pair's information the summary was
    /// made from, so that a step that added none (at rest, holding) does
    /// not make it again. Derived, not part of the memory.
    #[serde(skip)]
    summarised: Option<[f64; 5]>,
}

/// What an [`Adaptive`] learned ([`Adaptive::memory`]): the evidence, its
/// summary and the braking latch; the settings and the curve family are
/// rebuilt from the parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AdaptiveMemory {
    evidence: Evidence,
    summary: Summary,
    load: LoadSummary,
    braking: f64,
}

impl Adaptive {
    /// What this estimate learned so far.
    pub fn memory(&self) -> AdaptiveMemory {
        AdaptiveMemory {
            evidence: self.evidence,
            summary: self.summary,
            load: self.load,
            braking: self.braking,
        }
    }

    /// Puts back a [`memory`](Self::memory) taken from an estimate built
    /// with the same parameters.
    pub fn restore(&mut self, memory: AdaptiveMemory) {
        self.evidence = memory.evidence;
        self.summary = memory.summary;
        self.load = memory.load;
        self.braking = memory.braking;
        self.summarised = None;
    }

    /// The estimate before any reading: the rule on the prior; `family`
    /// covers the support and the band's outer levels.
    pub fn new(estimator: Estimator, family: LevelFamily) -> Self {
        let evidence = Evidence::default();
        let summary = estimator.summary(&evidence, 0.0);
        let load = estimator.prior_load();
        Self {
            estimator,
            family,
            evidence,
            summary,
            load,
            braking: 0.0,
            summarised: None,
        }
    }

    /// Forgets the evidence: the estimate before any reading again (the
    /// evidence was read through a model that turned out wrong).
    pub fn forget(&mut self) {
        self.evidence = Evidence::default();
        self.summary = self.estimator.summary(&self.evidence, 0.0);
        self.load = self.estimator.prior_load();
        self.braking = 0.0;
        self.summarised = None;
    }

    /// The estimate, the posterior moments and the credible bounds.
    pub fn summary(&self) -> &Summary {
        &self.summary
    }

    /// What the posterior says of the mass.
    pub fn load(&self) -> &LoadSummary {
        &self.load
    }

    /// The curves of the levels the estimate can take.
    pub fn family(&self) -> &LevelFamily {
        &self.family
    }

    /// `inputs` with the velocity replaced by the model-fitted velocity,
    /// and the fit's standard error (pure).
    pub fn fitted(&self, time: f64, inputs: &Inputs) -> (Inputs, f64) {
        let fit = self
            .estimator
            .fitted(&self.evidence, time, inputs.velocity, inputs.position);
        let velocity = if fit.velocity.is_finite() {
            fit.velocity
        } else {
            inputs.velocity
        };
        (
            Inputs {
                velocity,
                ..*inputs
            },
            fit.se,
        )
    }

    /// Commits the reading of `inputs` at `time` and the control `u` (world
    /// frame) applied from it: returns the new estimate `(ν̂, a_max)`. `frame`: the
    /// state in the target frame `(x1, x2, w)` for the horizon of the
    /// predicted braking level and the braking latch. `impulse`: behind a
    /// drive chain, `∫F dt` of the force that reached the body over the
    /// step that ends at this reading (`None`: the control applied at the
    /// last reading, over the step).
    pub fn commit(
        &mut self,
        time: f64,
        inputs: &Inputs,
        impulse: Option<f64>,
        u: f64,
        frame: (f64, f64, f64),
        a_max: f64,
    ) -> (f64, f64) {
        let est = &self.estimator;
        let (y, x) = (inputs.velocity, inputs.position);
        match impulse {
            None => est.observe(&mut self.evidence, time, y, x),
            Some(i) => est.observe_impulse(&mut self.evidence, time, y, x, i),
        }
        let (x1, x2, w) = frame;
        let horizon = match est.params().memory {
            super::posterior::Memory::Constant => 0.0,
            super::posterior::Memory::Ou { .. } => {
                time_to_go(-x1, x2, a_max, self.summary.mean.clamp(-0.99, 0.99))
            }
            super::posterior::Memory::Position { .. } => x1.abs(),
        };
        if est.learns_the_mass() {
            let key = est.pair_information(&self.evidence);
            if key != self.summarised {
                (self.summary, self.load) = Self::pair_summary(est, &self.evidence);
                self.summarised = key;
            }
        } else {
            self.summary = est.summary(&self.evidence, horizon);
        }
        est.applied(&mut self.evidence, time, y, x, u);
        // u and x2 in the frame: the sign of the frame is that of w's mirror
        let m = if inputs.target_velocity < 0.0 {
            -1.0
        } else {
            1.0
        };
        let dir = if x2 > 0.0 {
            1.0
        } else if x2 < 0.0 {
            -1.0
        } else {
            0.0
        };
        if w != 0.0 || dir == 0.0 || (self.braking != 0.0 && self.braking != dir) {
            self.braking = 0.0;
        } else if m * u * dir < 0.0 && x1 * dir < 0.0 {
            self.braking = dir;
        }
        (self.summary.nu_hat, self.load.a_hat)
    }

    /// The summaries of the pair (a mass known to a range), made again
    /// only when its information changed (it is all they depend on); out
    /// of line: the loop of a known mass keeps nothing for it.
    #[inline(never)]
    fn pair_summary(est: &Estimator, evidence: &Evidence) -> (Summary, LoadSummary) {
        est.pair_summary(evidence)
    }

    /// The control `u` of the law (target frame state `(x1, x2)`, target
    /// velocity `w`, fit standard error `se`, step `h`) with the guards near
    /// the stop, while the body moves toward a rest target; `model` is the
    /// controller's model with the estimate. Inlined into the closed
    /// loop's step: out of line the adaptive steps cost about 20
    /// instructions more (`cargo xtask bench steps`).
    #[inline]
    pub fn guard(&self, model: &Model, x: (f64, f64), w: f64, se: f64, h: f64, u: f64) -> f64 {
        let (x1, x2) = x;
        // along the motion: speed and control in the direction of x2
        let dir = x2.signum();
        if w != 0.0 || x2 == 0.0 || x1 * dir >= 0.0 {
            return u;
        }
        let mut along = dir * u;
        if self.braking == dir && self.estimator.params().memory.varies() {
            // no push: at most what holds the velocity at the estimate
            along = along.min(dir * model.velocity_control(x2, x2, h));
        }
        if along < 0.0 {
            let v = x2.abs() - 3.0 * se;
            if v > 0.0 {
                // the highest braking the posterior allows (with a mass
                // known to a range, the lightest mass's point; else the
                // model's own a_max)
                let (nu, a) = (self.summary.upper, self.load.a_upper);
                let floor = dir * model.velocity_control_at(nu, a, dir * v, 0.0, h);
                if along < floor {
                    along = floor.min(1.0);
                }
            }
        }
        dir * along
    }
}
