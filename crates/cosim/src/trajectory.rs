//! The recorded closed loop and the figures of merit the demo reports.

use std::fmt::Write as _;

use serde::{Deserialize, Serialize};

/// The loop at one communication point `t`: the plant's state, the
/// controller's answer to it (held over `[t, t + h)`), and the level `V(t)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// The plant's `position` x1 (m).
    pub position: f64,
    /// The plant's `velocity` x2 (m/s).
    pub velocity: f64,
    /// The controller's `u`.
    pub u: f64,
    /// The controller's `force` (N).
    pub force: f64,
    /// The controller's `region` (−2 = R−, −1 = Q−, 0 = target, 1 = Q+, 2 = R+).
    pub region: i32,
    /// The controller's `reached`.
    pub reached: bool,
    /// The plant's friction level `nu` = V(t).
    pub nu: f64,
    /// The controller's `switch_count`.
    pub switch_count: i32,
}

/// The column names of [`Trajectory::to_csv`].
pub const CSV_HEADER: &str = "t,position,velocity,u,force,region,reached,nu,switch_count";

/// A recorded run.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Trajectory {
    /// The scenario's name.
    pub scenario: String,
    /// One sample per communication point, from the start time on.
    pub samples: Vec<Sample>,
}

impl Trajectory {
    /// The first time the controller reports `reached`.
    pub fn arrival(&self) -> Option<f64> {
        self.samples.iter().find(|s| s.reached).map(|s| s.t)
    }

    /// The samples up to and including the arrival (all of them without one).
    pub fn before_arrival(&self) -> &[Sample] {
        let end = self
            .samples
            .iter()
            .position(|s| s.reached)
            .map_or(self.samples.len(), |i| i + 1);
        &self.samples[..end]
    }

    /// The largest excursion past `target` (m) before arrival, in the
    /// direction of the move (from the start position towards the target;
    /// with a start at the target, the start velocity's direction); 0 if it
    /// never passes.
    pub fn overshoot(&self, target: f64) -> f64 {
        let Some(first) = self.samples.first() else {
            return 0.0;
        };
        let mut dir = (target - first.position).signum();
        if target == first.position {
            dir = first.velocity.signum();
        }
        self.before_arrival()
            .iter()
            .map(|s| dir * (s.position - target))
            .fold(0.0, f64::max)
    }

    /// The number of sign changes of `u` before arrival, counted from the
    /// recorded `u`, independently of `switch_count`; like the controller,
    /// values within `1e-12` of zero (rounding residue) count as zero, and
    /// zeros are skipped.
    pub fn sign_changes(&self) -> usize {
        let mut last = 0.0;
        let mut changes = 0;
        for s in self.before_arrival() {
            if s.u.abs() > 1e-12 {
                let sign = s.u.signum();
                if last != 0.0 && sign != last {
                    changes += 1;
                }
                last = sign;
            }
        }
        changes
    }

    /// The time from which the state stays within `tolerance` of the rest
    /// target `(position, 0)` to the end of the recording: `None` if it is
    /// outside at the end (a loop that cycles around the target, whatever
    /// `reached` says).
    pub fn settling(&self, position: f64, tolerance: (f64, f64)) -> Option<f64> {
        let inside = |s: &Sample| {
            (s.position - position).abs() <= tolerance.0 && s.velocity.abs() <= tolerance.1
        };
        let outside = self.samples.iter().rposition(|s| !inside(s));
        match outside {
            None => self.samples.first().map(|s| s.t),
            Some(i) => self.samples.get(i + 1).map(|s| s.t),
        }
    }

    /// The samples before arrival with a fractional control `0 < |u| < 1`.
    pub fn fractional_steps(&self) -> usize {
        self.before_arrival()
            .iter()
            .filter(|s| s.u != 0.0 && s.u.abs() < 1.0 - 1e-12)
            .count()
    }

    /// The largest `|velocity|` (m/s).
    pub fn max_speed(&self) -> f64 {
        self.samples
            .iter()
            .map(|s| s.velocity.abs())
            .fold(0.0, f64::max)
    }

    /// CSV with [`CSV_HEADER`]; numbers in Rust's shortest round-trip form,
    /// so the file holds the exact values.
    pub fn to_csv(&self) -> String {
        let mut out = String::with_capacity(64 * (self.samples.len() + 1));
        out.push_str(CSV_HEADER);
        out.push('\n');
        for s in &self.samples {
            let _ = writeln!(
                out,
                "{},{},{},{},{},{},{},{},{}",
                s.t,
                s.position,
                s.velocity,
                s.u,
                s.force,
                s.region,
                u8::from(s.reached),
                s.nu,
                s.switch_count
            );
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(t: f64, position: f64, u: f64, reached: bool) -> Sample {
        Sample {
            t,
            position,
            velocity: 0.0,
            u,
            force: u,
            region: 0,
            reached,
            nu: 0.3,
            switch_count: 0,
        }
    }

    #[test]
    fn figures_of_merit() {
        let tr = Trajectory {
            scenario: "x".into(),
            samples: vec![
                sample(0.0, 0.0, 1.0, false),
                sample(0.1, 0.6, 0.5, false),
                sample(0.2, 1.2, -1.0, false),
                sample(0.3, 1.1, 0.0, false),
                sample(0.4, 0.9, 1.0, false),
                sample(0.5, 1.0, 0.0, true),
                sample(0.6, 1.0, -1.0, true),
            ],
        };
        assert_eq!(tr.arrival(), Some(0.5));
        assert!((tr.overshoot(1.0) - 0.2).abs() < 1e-12);
        assert_eq!(tr.sign_changes(), 2);
        assert_eq!(tr.fractional_steps(), 1);
        assert_eq!(tr.settling(1.0, (0.15, 1.0)), Some(0.3));
        assert_eq!(tr.settling(1.0, (0.05, 1.0)), Some(0.5));
        assert_eq!(tr.settling(1.2, (0.05, 1.0)), None);
        let csv = tr.to_csv();
        assert!(csv.starts_with(CSV_HEADER));
        assert_eq!(csv.lines().nth(2).unwrap(), "0.1,0.6,0,0.5,0.5,0,0,0.3,0");
    }
}
