//! The contenders: every structure and decision rule of the controller, and
//! the peers.

use rtoc::control::chain::{Chain, ChainParams};
use rtoc::control::controller::{Actuator, ClosedLoop, ControllerParams, Inputs};
use rtoc::control::decision::Rule;
use rtoc::control::law::{LawParams, Structure};
use rtoc::control::openloop::{OpenLoop, OpenLoopKind, OpenLoopParams};
use rtoc::control::oracle::Mechanics;
use rtoc::control::posterior::{AdaptationParams, Estimator, Memory};
use rtoc::density::{Density, DensityKind, Support};
use rtoc::plant::process::{FrictionProcess, ProcessKind};
use serde::Serialize;

use crate::peers::{Pid, Ptos};
pub use crate::scenario::TOLERANCE;
use crate::scenario::{LevelSpec, SUPPORT, Scenario};

/// The reading noise the adaptive contenders assume (m/s): the plant's
/// readings are exact, this is the controller's `adaptation_noise`.
pub const ADAPTATION_NOISE: f64 = 1e-4;
/// Realisations the open-loop structures plan over.
pub const MC_SAMPLES: usize = 1000;

/// What a contender is.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Kind {
    /// A closed-loop structure of the controller.
    Closed {
        /// Example 11, 12 or the boundary layer.
        structure: Structure,
        /// The actuator.
        actuator: Actuator,
        /// The decision rule for `ν̂`.
        rule: Rule,
        /// `ν̂ − ν̃`.
        offset: f64,
    },
    /// A closed-loop structure with the adaptive estimate (proportional
    /// actuator, `credibility` 0.999, `adaptation_noise` [`ADAPTATION_NOISE`]).
    Adaptive {
        /// Example 11 or the boundary layer.
        structure: Structure,
        /// The decision rule, applied to the posterior.
        rule: Rule,
        /// `ν̂ − ν̃`.
        offset: f64,
    },
    /// An open-loop structure of the controller.
    Open(OpenLoopKind),
    /// Peer: Workman's PTOS.
    Ptos(Ptos),
    /// Peer: a saturated PID.
    Pid(Pid),
}

/// A named contender.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Contender {
    /// Its name in the tables.
    pub name: String,
    /// What it is.
    pub kind: Kind,
    /// `true` for the peers (implemented in the benchmark only).
    pub peer: bool,
    /// `true`: told the scenario's drive chain (compensated; a peer gets
    /// the state estimator where the readings are noisy); `false`: acts on
    /// the readings as if the chain were ideal.
    pub told: bool,
}

/// A contender instantiated for one manoeuvre.
pub enum Policy {
    /// The controller's closed loop.
    Closed(Box<ClosedLoop>),
    /// The controller's open-loop profile.
    Open(Box<OpenLoop>),
    /// PTOS.
    Ptos(Ptos),
    /// PID.
    Pid(Pid),
    /// The controller's closed loop through the drive chain's compensation.
    Chained(Box<ClosedLoop>, Box<Chain>),
    /// A peer's law on the state estimate of the chain's filter, whose
    /// model is the given closed loop's.
    Filtered(Box<Policy>, Box<ClosedLoop>, Box<Chain>),
}

fn density() -> Density {
    Density::new(
        Support::new(SUPPORT.0, SUPPORT.1).expect("valid"),
        DensityKind::Uniform,
    )
    .expect("valid")
}

impl Contender {
    /// A closed-loop structure.
    pub fn closed(
        name: &str,
        structure: Structure,
        actuator: Actuator,
        rule: Rule,
        offset: f64,
    ) -> Self {
        Self {
            name: name.into(),
            kind: Kind::Closed {
                structure,
                actuator,
                rule,
                offset,
            },
            peer: false,
            told: true,
        }
    }

    /// A closed-loop structure with the adaptive estimate.
    pub fn adaptive(name: &str, structure: Structure, rule: Rule, offset: f64) -> Self {
        Self {
            name: name.into(),
            kind: Kind::Adaptive {
                structure,
                rule,
                offset,
            },
            peer: false,
            told: true,
        }
    }

    /// The controller's structures and the friction-blind peers (the tuned
    /// peers are added by the caller).
    pub fn standard() -> Vec<Self> {
        let bayes = Rule::Bayes { p: 1.0, q: 1.0 };
        use Actuator::{OnOff, Proportional};
        use Structure::{BangBang, BoundaryLayer, Continuous};
        vec![
            Self::closed("bang-bang, Bayes", BangBang, Proportional, bayes, 0.0),
            Self::closed(
                "bang-bang, Bayes with loss_q = 4 loss_p",
                BangBang,
                Proportional,
                Rule::Bayes { p: 1.0, q: 4.0 },
                0.0,
            ),
            Self::closed(
                "bang-bang, minimax no overshoot",
                BangBang,
                Proportional,
                Rule::MinimaxNoOvershoot,
                0.0,
            ),
            Self::closed(
                "bang-bang, minimax no sliding",
                BangBang,
                Proportional,
                Rule::MinimaxNoSliding,
                0.0,
            ),
            Self::closed(
                "bang-bang on/off actuator, Bayes",
                BangBang,
                OnOff,
                bayes,
                0.0,
            ),
            Self::closed(
                "continuous (Ex. 12), Bayes, offset 0.1",
                Continuous,
                Proportional,
                bayes,
                0.1,
            ),
            Self::closed(
                "boundary layer, minimax no overshoot, offset 0.1",
                BoundaryLayer,
                Proportional,
                Rule::MinimaxNoOvershoot,
                0.1,
            ),
            Self::adaptive(
                "adaptive: bang-bang, minimax no overshoot",
                BangBang,
                Rule::MinimaxNoOvershoot,
                0.0,
            ),
            Self::adaptive("adaptive: bang-bang, Bayes", BangBang, bayes, 0.0),
            Self::adaptive(
                "adaptive: boundary layer, minimax no overshoot, offset 0.1",
                BoundaryLayer,
                Rule::MinimaxNoOvershoot,
                0.1,
            ),
            Self {
                name: "open loop, expected control (Ex. 9)".into(),
                kind: Kind::Open(OpenLoopKind::ExpectedControl),
                peer: false,
                told: true,
            },
            Self {
                name: "open loop, expected switching (Ex. 10)".into(),
                kind: Kind::Open(OpenLoopKind::ExpectedSwitching),
                peer: false,
                told: true,
            },
            Self {
                name: "peer: friction-blind bang-bang (nu_hat = 0)".into(),
                kind: Kind::Closed {
                    structure: BangBang,
                    actuator: Proportional,
                    rule: Rule::Fixed(0.0),
                    offset: 0.0,
                },
                peer: true,
                told: true,
            },
            Self {
                name: "peer: friction-blind bang-bang, on/off (textbook sampling)".into(),
                kind: Kind::Closed {
                    structure: BangBang,
                    actuator: OnOff,
                    rule: Rule::Fixed(0.0),
                    offset: 0.0,
                },
                peer: true,
                told: true,
            },
        ]
    }

    /// `true` when the contender is defined for the scenario: the peers
    /// regulate to rest, the open loops plan for a start at rest or moving
    /// without actuator lag.
    pub fn applies(&self, sc: &Scenario) -> bool {
        match self.kind {
            Kind::Closed { .. } | Kind::Adaptive { .. } => true,
            Kind::Open(_) => sc.target.1 == 0.0 && sc.lag == 0.0,
            Kind::Ptos(_) | Kind::Pid(_) => sc.target.1 == 0.0,
        }
    }

    /// The same contender, not told the drive chain.
    pub fn not_told(mut self) -> Self {
        self.told = false;
        self.name.push_str(", not told the chain");
        self
    }

    /// A fresh policy for the scenario.
    pub fn policy(&self, sc: &Scenario) -> Policy {
        let policy = self.policy_ideal(sc);
        if sc.told.is_ideal() || !self.told {
            return policy;
        }
        if matches!(self.kind, Kind::Adaptive { .. }) && !sc.told.delays_the_force() {
            // the adaptive estimate fits noisy readings alone itself (its
            // likelihood is of the velocity readings), without the chain
            return policy;
        }
        match policy {
            Policy::Closed(mut c) if !self.peer => {
                let chain = Chain::new(sc.told, &mut c).expect("valid chain");
                Policy::Chained(c, Box::new(chain))
            }
            _ if sc.told.needs_filter() => {
                // the peers get the estimator alone, its model the Bayes
                // estimate's
                let Policy::Closed(mut model) = Self::closed(
                    "",
                    Structure::BangBang,
                    Actuator::Proportional,
                    Rule::Bayes { p: 1.0, q: 1.0 },
                    0.0,
                )
                .policy_ideal(sc) else {
                    unreachable!("a closed loop")
                };
                let readings = ChainParams {
                    dead_time: 0.0,
                    actuator_time_constant: 0.0,
                    ..sc.told
                };
                let chain = Chain::new(readings, &mut model).expect("valid chain");
                Policy::Filtered(Box::new(policy), model, Box::new(chain))
            }
            _ => policy,
        }
    }

    /// The policy for an ideal chain.
    fn policy_ideal(&self, sc: &Scenario) -> Policy {
        match self.kind {
            Kind::Closed {
                structure,
                actuator,
                rule,
                offset,
            } => {
                let d = density();
                let nu_hat = rule.estimate(&d).expect("valid rule");
                let c = ClosedLoop::new(ControllerParams {
                    law: LawParams {
                        structure,
                        shape: sc.shape,
                        a_max: sc.a_max(),
                        support: d.support(),
                        nu_hat,
                        nu_tilde_offset: offset,
                        velocity_limit: None,
                    },
                    actuator,
                    position_tolerance: sc.tolerance.0,
                    velocity_tolerance: sc.tolerance.1,
                })
                .expect("valid controller");
                Policy::Closed(Box::new(c))
            }
            Kind::Adaptive {
                structure,
                rule,
                offset,
            } => {
                let closed = Self::closed("", structure, Actuator::Proportional, rule, offset);
                let Policy::Closed(c) = closed.policy_ideal(sc) else {
                    unreachable!("a closed loop")
                };
                let memory = match sc.level {
                    LevelSpec::Constant(_) => Memory::Constant,
                    LevelSpec::Ou { tau, .. } => Memory::Ou { tau },
                    LevelSpec::Position { ell, .. } => Memory::Position { ell },
                };
                let estimator = Estimator::new(AdaptationParams {
                    prior: density(),
                    rule,
                    credibility: 0.999,
                    // the velocity reading's noise where it has one
                    noise: if sc.told.velocity_noise > 0.0 {
                        sc.told.velocity_noise
                    } else {
                        ADAPTATION_NOISE
                    },
                    memory,
                    a_max: sc.a_max(),
                    shape: sc.shape,
                })
                .expect("valid adaptation");
                Policy::Closed(Box::new(
                    c.with_adaptation(estimator).expect("a closed-form curve"),
                ))
            }
            Kind::Open(kind) => {
                let d = density();
                // the controller knows the process model, not the realisation
                let process_kind = match sc.level {
                    LevelSpec::Constant(_) => ProcessKind::Constant,
                    LevelSpec::Ou { tau, .. } => ProcessKind::Ou { tau },
                    LevelSpec::Position { ell, .. } => ProcessKind::Position { ell },
                };
                let process =
                    FrictionProcess::new(process_kind, &d, 12345, 0.0).expect("valid process");
                let classifier = match self.clone().with_kind_closed().policy(sc) {
                    Policy::Closed(c) => c,
                    _ => unreachable!("a closed loop"),
                };
                let start = Inputs {
                    position: sc.start.0,
                    velocity: sc.start.1,
                    target_position: sc.target.0,
                    target_velocity: sc.target.1,
                };
                let start_region = classifier.observe(0.0, &start, 0.0).expect("finite").region;
                // One thread: the benchmark already runs its jobs in parallel.
                let plan = OpenLoop::on_threads(
                    &OpenLoopParams {
                        kind,
                        mechanics: Mechanics {
                            a_max: sc.a_max(),
                            shape: sc.shape,
                            stiction: 1.0,
                        },
                        process: &process,
                        start: sc.start,
                        target: sc.target,
                        samples: MC_SAMPLES,
                        seed: 777,
                        start_region,
                    },
                    1,
                    &|_, _| {},
                )
                .expect("plannable");
                Policy::Open(Box::new(plan))
            }
            Kind::Ptos(p) => Policy::Ptos(p),
            Kind::Pid(p) => Policy::Pid(Pid { integral: 0.0, ..p }),
        }
    }

    /// The bang-bang/Bayes closed loop with the same settings (classifier).
    fn with_kind_closed(mut self) -> Self {
        self.kind = Kind::Closed {
            structure: Structure::BangBang,
            actuator: Actuator::Proportional,
            rule: Rule::Bayes { p: 1.0, q: 1.0 },
            offset: 0.0,
        };
        self
    }
}

impl Policy {
    fn inputs(x: (f64, f64), target: (f64, f64)) -> Inputs {
        Inputs {
            position: x.0,
            velocity: x.1,
            target_position: target.0,
            target_velocity: target.1,
        }
    }

    /// The control for the step starting at `t` from state `(x1, x2)`.
    pub fn control(&mut self, t: f64, x: (f64, f64), target: (f64, f64), h: f64) -> f64 {
        match self {
            Self::Closed(c) => {
                let inputs = Inputs {
                    position: x.0,
                    velocity: x.1,
                    target_position: target.0,
                    target_velocity: target.1,
                };
                let d = c.evaluate(t, &inputs, Some(h)).expect("finite inputs");
                c.commit(t, &inputs, &d);
                d.u
            }
            Self::Open(p) => p.average(t, t + h),
            Self::Ptos(p) => p.control(target.0 - x.0, x.1),
            Self::Pid(p) => p.control(target.0 - x.0, x.1, h),
            Self::Chained(c, chain) => {
                let step = chain
                    .evaluate(c, t, &Self::inputs(x, target), Some(h))
                    .expect("finite inputs");
                chain.commit(c, t, &step);
                step.decision.u
            }
            Self::Filtered(peer, model, chain) => {
                let mut step = chain
                    .evaluate(model, t, &Self::inputs(x, target), Some(h))
                    .expect("finite inputs");
                let estimate = (step.predicted.x, step.predicted.v);
                let u = peer.control(t, estimate, target, h);
                // the filter predicts with the command the peer issued
                step.decision.u = u;
                chain.commit(model, t, &step);
                u
            }
        }
    }
}
