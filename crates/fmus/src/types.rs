//! The FMI Enumeration types of both FMUs, one Rust enum each: the single
//! source of their item names, values and descriptions. The tables'
//! `TypeDefinitions` are generated from them, the glue reads the variables
//! as them, and masters, the benchmark and the tests name items through
//! them. Item values (1, 2, ... in declaration order) and names are part of
//! the public contract: append new items at the end.
//!
//! The core's own kinds ([`FrictionShape`], [`DensityKind`],
//! [`ProcessKind`], [`LawStructure`], [`OpenLoopKind`], [`CoreRule`],
//! [`CoreActuator`]) carry their parameters and know nothing of FMI; the
//! `From` conversions here say which item each one is.

use fmi_schema::enumeration;
use rtoc::control::controller::Actuator as CoreActuator;
use rtoc::control::decision::Rule as CoreRule;
use rtoc::control::law::Structure as LawStructure;
use rtoc::control::openloop::OpenLoopKind;
use rtoc::density::DensityKind;
use rtoc::friction::FrictionShape;
use rtoc::plant::process::ProcessKind;

enumeration! {
    /// `friction_model`: the friction shape f (docs/design.md section 1).
    pub enum FrictionModel = "friction_model", "Friction shape f(velocity), |f| <= 1, scaled by the friction level V" {
        Coulomb = "coulomb", "Coulomb: f = sign(velocity) [4]",
        Stribeck = "stribeck", "Stribeck: f = sign(z)(c + (1 - c) exp(-(|z|/z_s)^delta)), peak 1 at rest, c at high speed",
        CoulombViscous = "coulomb_viscous", "Coulomb + bounded viscous: f = sign(z) min(1, c + k|z|)",
    }
}

enumeration! {
    /// `density`: the density h of the friction level on its support (docs/design.md section 3).
    pub enum Density = "density", "Density h of the friction level on [nu_min, nu_max]" {
        Uniform = "uniform", "Uniform on [nu_min, nu_max]",
        TruncatedNormal = "truncated_normal", "Normal (density_mean, density_std) truncated to [nu_min, nu_max]",
        Beta = "beta", "Beta (beta_a, beta_b) stretched onto [nu_min, nu_max]",
        Triangular = "triangular", "Triangular on [nu_min, nu_max] with mode triangular_mode",
        Empirical = "empirical", "Kernel density estimate from density_samples",
    }
}

enumeration! {
    /// `process`: the friction-level process V (docs/design.md section 1).
    pub enum Process = "process", "Friction-level process V(t), values in [nu_min, nu_max]" {
        Constant = "constant", "V = nu, one draw from the density at initialisation",
        Ou = "ou", "Stationary, continuous, marginal density exactly h: V = H^-1(Phi(Y)), Y Ornstein-Uhlenbeck with correlation time tau",
        Position = "position", "Varies along the guideway: V = H^-1(Phi(G(position))), G Gaussian with correlation length ell",
    }
}

enumeration! {
    /// `structure`: the control structures of the paper's section 4 (controller).
    pub enum Structure = "structure", "Control structure (paper section 4)" {
        OpenLoopExpectedControl = "open_loop_expected_control", "Example 9: open loop, the expected value of the time-optimal controls of mc_samples realisations (needs actuator = proportional)",
        OpenLoopExpectedSwitching = "open_loop_expected_switching", "Example 10: open loop bang-bang, switching at the expected switching time and stopping at the expected arrival time",
        ClosedLoopBangBang = "closed_loop_bang_bang", "Example 11: closed-loop bang-bang on the switching curve of the estimate nu_hat",
        ClosedLoopContinuous = "closed_loop_continuous", "Example 12: closed loop, continuous control in the band between the nu_hat and nu_tilde curves (needs actuator = proportional)",
        ClosedLoopBoundaryLayer = "closed_loop_boundary_layer", "Extension (not in the paper): control going linearly from -1 to +1 across the band, continuous, no overshoot, no chattering (needs actuator = proportional)",
    }
}

enumeration! {
    /// `rule`: the decision rules for the estimate nu_hat (Example 11; controller).
    pub enum Rule = "rule", "Decision rule for the friction-level estimate nu_hat (paper Example 11)" {
        Bayes = "bayes", "Bayes: the quantile of order loss_p/(loss_p + loss_q) of the density [44]",
        MinimaxNoOvershoot = "minimax_no_overshoot", "Minimax, over-regulation forbidden: nu_hat = nu_min (sliding, never overshoot) [39]",
        MinimaxNoSliding = "minimax_no_sliding", "Minimax, under-estimation forbidden: nu_hat = nu_max (overshoot, never slide) [40]",
        Minimax = "minimax", "Minimax with both losses finite: nu_hat = (loss_p nu_max + loss_q nu_min)/(loss_p + loss_q) [37]",
        Fixed = "fixed", "nu_hat = nu_hat_fixed, given by the user",
    }
}

enumeration! {
    /// `actuator`: what the actuator can apply (docs/design.md section 7; controller).
    pub enum Actuator = "actuator", "Actuator type: what values of u it can apply" {
        Proportional = "proportional", "Any u in [-1, 1]: a switch inside a step is applied as the step-average (duty cycle), so it lands on time",
        OnOff = "on_off", "Only u = -1, 0, +1: the paper's +-1 actuator, with its chattering",
    }
}

enumeration! {
    /// `adaptation`: whether the estimate learns the level during the
    /// manoeuvre (docs/design.md section 9; controller).
    pub enum Adaptation = "adaptation", "Adaptive estimate of the friction level (beyond the paper)" {
        None = "none", "nu_hat from the rule and the prior density, fixed before the manoeuvre (the paper's method)",
        Posterior = "posterior", "nu_hat from the rule applied to the posterior of the level given the velocity readings, updated every step (closed-loop structures, rule other than fixed)",
    }
}

impl From<&FrictionShape> for FrictionModel {
    fn from(shape: &FrictionShape) -> Self {
        match shape {
            FrictionShape::Coulomb => Self::Coulomb,
            FrictionShape::Stribeck { .. } => Self::Stribeck,
            FrictionShape::CoulombViscous { .. } => Self::CoulombViscous,
        }
    }
}

impl From<&DensityKind> for Density {
    fn from(kind: &DensityKind) -> Self {
        match kind {
            DensityKind::Uniform => Self::Uniform,
            DensityKind::TruncatedNormal { .. } => Self::TruncatedNormal,
            DensityKind::Beta { .. } => Self::Beta,
            DensityKind::Triangular { .. } => Self::Triangular,
            DensityKind::Empirical { .. } => Self::Empirical,
        }
    }
}

impl From<&ProcessKind> for Process {
    fn from(kind: &ProcessKind) -> Self {
        match kind {
            ProcessKind::Constant => Self::Constant,
            ProcessKind::Ou { .. } => Self::Ou,
            ProcessKind::Position { .. } => Self::Position,
        }
    }
}

impl From<LawStructure> for Structure {
    fn from(s: LawStructure) -> Self {
        match s {
            LawStructure::BangBang => Self::ClosedLoopBangBang,
            LawStructure::Continuous => Self::ClosedLoopContinuous,
            LawStructure::BoundaryLayer => Self::ClosedLoopBoundaryLayer,
        }
    }
}

impl From<OpenLoopKind> for Structure {
    fn from(k: OpenLoopKind) -> Self {
        match k {
            OpenLoopKind::ExpectedControl => Self::OpenLoopExpectedControl,
            OpenLoopKind::ExpectedSwitching => Self::OpenLoopExpectedSwitching,
        }
    }
}

impl From<&CoreRule> for Rule {
    fn from(rule: &CoreRule) -> Self {
        match rule {
            CoreRule::Bayes { .. } => Self::Bayes,
            CoreRule::MinimaxNoOvershoot => Self::MinimaxNoOvershoot,
            CoreRule::MinimaxNoSliding => Self::MinimaxNoSliding,
            CoreRule::Minimax { .. } => Self::Minimax,
            CoreRule::Fixed(_) => Self::Fixed,
        }
    }
}

impl From<CoreActuator> for Actuator {
    fn from(a: CoreActuator) -> Self {
        match a {
            CoreActuator::Proportional => Self::Proportional,
            CoreActuator::OnOff => Self::OnOff,
        }
    }
}

impl From<Actuator> for CoreActuator {
    fn from(a: Actuator) -> Self {
        match a {
            Actuator::Proportional => Self::Proportional,
            Actuator::OnOff => Self::OnOff,
        }
    }
}
