//! A closed-loop scenario as plain data: the parameters of each FMU by
//! name, the target, the communication step and when to stop. It reads and
//! writes as JSON, e.g.
//!
//! ```json
//! { "name": "fig3", "step": 0.001, "stop_time": 5.0,
//!   "target_position": 1.0, "target_velocity": 0.0,
//!   "controller": { "rule": "fixed", "nu_hat_fixed": 0.3, "nu_min": 0.3, "nu_max": 0.3 },
//!   "plant": { "nu_min": 0.3, "nu_max": 0.3 } }
//! ```

use std::collections::BTreeMap;

use fmi_schema::Enumeration;
use rtoc::control::controller::Actuator;
use rtoc::control::decision::Rule;
use rtoc::control::law::Structure;
use rtoc::friction::FrictionShape;
use rtoc::plant::process::ProcessKind;
use rtoc_fmus::types;
use serde::{Deserialize, Serialize};

use crate::value::Value;

/// One closed-loop run of controller and plant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// A short name (file names, tables).
    pub name: String,
    /// What it shows.
    #[serde(default)]
    pub description: String,
    /// `TimeOptimalController` parameters by variable name.
    #[serde(default)]
    pub controller: BTreeMap<String, Value>,
    /// `RandomFrictionPlant` parameters by variable name.
    #[serde(default)]
    pub plant: BTreeMap<String, Value>,
    /// The controller's `target_position` input (m).
    #[serde(default = "one")]
    pub target_position: f64,
    /// The controller's `target_velocity` input (m/s).
    #[serde(default)]
    pub target_velocity: f64,
    /// The communication step `h` (s).
    pub step: f64,
    /// The end of the run (s), also the experiment's stop time.
    pub stop_time: f64,
    /// Stop this long (s) after the controller first reports `reached`.
    #[serde(default)]
    pub after_arrival: Option<f64>,
    /// The tolerance passed to `fmi2SetupExperiment`, if any.
    #[serde(default)]
    pub tolerance: Option<f64>,
}

fn one() -> f64 {
    1.0
}

impl Scenario {
    /// A scenario with default parameters: rest to rest from 0 m to 1 m.
    pub fn new(name: &str, step: f64, stop_time: f64) -> Self {
        Self {
            name: name.to_owned(),
            description: String::new(),
            controller: BTreeMap::new(),
            plant: BTreeMap::new(),
            target_position: 1.0,
            target_velocity: 0.0,
            step,
            stop_time,
            after_arrival: None,
            tolerance: None,
        }
    }

    /// Sets the description.
    #[must_use]
    pub fn describe(mut self, text: &str) -> Self {
        text.clone_into(&mut self.description);
        self
    }

    /// Sets a controller parameter.
    #[must_use]
    pub fn controller(mut self, name: &str, value: impl Into<Value>) -> Self {
        self.controller.insert(name.to_owned(), value.into());
        self
    }

    /// Sets a plant parameter.
    #[must_use]
    pub fn plant(mut self, name: &str, value: impl Into<Value>) -> Self {
        self.plant.insert(name.to_owned(), value.into());
        self
    }

    /// Sets a parameter both FMUs have under the same name and meaning
    /// (`mass`, `force_max`, the friction shape, `nu_min`, `nu_max`, ...).
    #[must_use]
    pub fn both(self, name: &str, value: impl Into<Value>) -> Self {
        let value = value.into();
        self.controller(name, value.clone()).plant(name, value)
    }

    /// The controller's closed-loop `structure`.
    #[must_use]
    pub fn structure(self, structure: Structure) -> Self {
        self.controller("structure", types::Structure::from(structure).name())
    }

    /// The controller's `actuator`.
    #[must_use]
    pub fn actuator(self, actuator: Actuator) -> Self {
        self.controller("actuator", types::Actuator::from(actuator).name())
    }

    /// The controller's decision `rule` and its parameters.
    #[must_use]
    pub fn rule(self, rule: Rule) -> Self {
        let s = self.controller("rule", types::Rule::from(&rule).name());
        match rule {
            Rule::Bayes { p, q } | Rule::Minimax { p, q } => {
                s.controller("loss_p", p).controller("loss_q", q)
            }
            Rule::MinimaxNoOvershoot | Rule::MinimaxNoSliding => s,
            Rule::Fixed(nu) => s.controller("nu_hat_fixed", nu),
        }
    }

    /// The friction shape, for both FMUs.
    #[must_use]
    pub fn friction(self, shape: FrictionShape) -> Self {
        let s = self.both("friction_model", types::FrictionModel::from(&shape).name());
        match shape {
            FrictionShape::Coulomb => s,
            FrictionShape::Stribeck {
                coulomb_ratio,
                stribeck_velocity,
                stribeck_exponent,
            } => s
                .both("coulomb_ratio", coulomb_ratio)
                .both("stribeck_velocity", stribeck_velocity)
                .both("stribeck_exponent", stribeck_exponent),
            FrictionShape::CoulombViscous {
                coulomb_ratio,
                viscous_k,
            } => s
                .both("coulomb_ratio", coulomb_ratio)
                .both("viscous_k", viscous_k),
        }
    }

    /// The plant's friction `process` and its parameter.
    #[must_use]
    pub fn process(self, process: ProcessKind) -> Self {
        let s = self.plant("process", types::Process::from(&process).name());
        match process {
            ProcessKind::Constant => s,
            ProcessKind::Ou { tau } => s.plant("tau", tau),
            ProcessKind::Position { ell } => s.plant("ell", ell),
        }
    }

    /// The start state: the plant's `position_start`/`velocity_start` and
    /// the open-loop structures' `start_position`/`start_velocity`.
    #[must_use]
    pub fn start(self, position: f64, velocity: f64) -> Self {
        self.plant("position_start", position)
            .plant("velocity_start", velocity)
            .controller("start_position", position)
            .controller("start_velocity", velocity)
    }

    /// The target `(p_f, w_f)`.
    #[must_use]
    pub fn target(mut self, position: f64, velocity: f64) -> Self {
        self.target_position = position;
        self.target_velocity = velocity;
        self
    }

    /// Stop `seconds` after arrival.
    #[must_use]
    pub fn stop_after_arrival(mut self, seconds: f64) -> Self {
        self.after_arrival = Some(seconds);
        self
    }

    /// The number of communication steps up to `stop_time`.
    pub fn steps(&self) -> u64 {
        // stop_time is a multiple of step up to rounding
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let n = (self.stop_time / self.step).round() as u64;
        n
    }

    /// The start position given to the plant (0 m by default).
    pub fn start_position(&self) -> f64 {
        number(self.plant.get("position_start"))
    }

    /// The start velocity given to the plant (0 m/s by default).
    pub fn start_velocity(&self) -> f64 {
        number(self.plant.get("velocity_start"))
    }
}

#[allow(clippy::cast_precision_loss)]
fn number(v: Option<&Value>) -> f64 {
    match v {
        Some(Value::Real(x)) => *x,
        Some(Value::Integer(i)) => *i as f64,
        _ => 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_through_json() {
        let s = Scenario::new("a", 1e-3, 2.0)
            .both("nu_min", 0.3)
            .controller("rule", "fixed")
            .controller("mc_samples", 10)
            .plant("seed", 7)
            .target(0.5, 0.2)
            .start(-1.0, 0.0)
            .stop_after_arrival(0.5);
        let text = serde_json::to_string(&s).unwrap();
        let back: Scenario = serde_json::from_str(&text).unwrap();
        assert_eq!(back, s);
        assert_eq!(back.controller["mc_samples"], Value::Integer(10));
        assert_eq!(back.controller["rule"], Value::Text("fixed".into()));
        assert_eq!(back.start_position(), -1.0);
        assert_eq!(back.steps(), 2000);
    }

    #[test]
    fn minimal_json_takes_the_defaults() {
        let s: Scenario =
            serde_json::from_str(r#"{"name": "b", "step": 0.01, "stop_time": 1}"#).unwrap();
        assert_eq!((s.target_position, s.target_velocity), (1.0, 0.0));
        assert!(s.controller.is_empty() && s.after_arrival.is_none());
    }
}
