//! The dead time of the drive chain (docs/design.md section 1, "Dead
//! time"): the force acting at time `t` (before the actuator lag) is the
//! `force` input that was held at `t − T_d`, `T_d` = `dead_time`.
//!
//! The input is piecewise constant: the value set at a communication point
//! `t_k` is held until the next one. Delayed, it is piecewise constant with
//! its breakpoints at `t_k + T_d`, and a step of the plant is split there
//! into pieces on which the existing exact integration runs, so the result
//! does not depend on how the master slices time. Before
//! `start_time + T_d` the delayed input is `0`: the drive was off before
//! the simulation started.
//!
//! The line keeps `(t_k, force_k)` only where the input changed (equal
//! consecutive inputs are one entry), and only the entries still needed:
//! the one acting now and those that will act within the next `T_d`. Its
//! size is part of the FMU state: one entry (16 bytes) per change of the
//! input during the last `T_d`, at most `T_d/h + 1` at a step `h`.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

/// The largest `dead_time` (s).
pub const DEAD_TIME_MAX: f64 = 1.0;

/// The delayed input: the inputs held since `t − T_d`, oldest first.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct DelayLine {
    /// `(t_k, force_k)`: `force_k` set at `t_k`, acting from `t_k + T_d`
    /// until the next entry's time `+ T_d`. The first entry acts now, or
    /// (before the first input reaches the body) is still to come with `0`
    /// acting before it.
    entries: VecDeque<(f64, f64)>,
}

impl DelayLine {
    /// Records the input `force` set at `t` (after the last entry's time).
    /// Returns `false` when it equals the last input and adds nothing.
    pub fn push(&mut self, t: f64, force: f64) -> bool {
        let last = self.entries.back().map_or(0.0, |e| e.1);
        if force == last {
            return false;
        }
        self.entries.push_back((t, force));
        true
    }

    /// Takes back the entry of a [`push`](Self::push) that returned `true`.
    pub fn undo_push(&mut self) {
        self.entries.pop_back();
    }

    /// The delayed input acting on `[s, next breakpoint)`: the last input
    /// set at or before `s − T_d` (the breakpoints are `t_k + T_d`,
    /// computed so everywhere).
    pub fn at(&self, s: f64, dead_time: f64) -> f64 {
        self.entries
            .iter()
            .rev()
            .find(|e| e.0 + dead_time <= s)
            .map_or(0.0, |e| e.1)
    }

    /// The first breakpoint strictly after `s`, if any.
    pub fn next_breakpoint(&self, s: f64, dead_time: f64) -> Option<f64> {
        self.entries
            .iter()
            .map(|e| e.0 + dead_time)
            .find(|&b| b > s)
    }

    /// Drops the entries that no longer act at or after `t`.
    pub fn forget_before(&mut self, t: f64, dead_time: f64) {
        while self.entries.len() >= 2 && self.entries[1].0 + dead_time <= t {
            self.entries.pop_front();
        }
    }

    /// The number of entries kept.
    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.entries.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delays_merges_and_forgets() {
        // binary-exact times, so the breakpoints are exact too
        let d = 0.25;
        let mut line = DelayLine::default();
        assert!(!line.push(0.0, 0.0), "0 is the input before the start");
        assert!(line.push(0.125, 2.0));
        assert!(!line.push(0.1875, 2.0));
        assert!(line.push(0.25, -1.0));
        assert_eq!(line.at(0.3, d), 0.0);
        assert_eq!(line.at(0.375, d), 2.0);
        assert_eq!(line.at(0.45, d), 2.0);
        assert_eq!(line.at(0.5, d), -1.0);
        assert_eq!(line.next_breakpoint(0.0, d), Some(0.375));
        assert_eq!(line.next_breakpoint(0.375, d), Some(0.5));
        assert_eq!(line.next_breakpoint(0.5, d), None);
        line.forget_before(0.45, d);
        assert_eq!(line.len(), 2, "the acting entry and the coming one");
        line.forget_before(0.5, d);
        assert_eq!(line.len(), 1);
        assert_eq!(line.at(7.0, d), -1.0);
        assert!(line.push(0.5, 0.0), "back to 0 is a change");
        assert_eq!(line.at(0.75, d), 0.0);
        line.undo_push();
        assert_eq!(line.at(0.75, d), -1.0);
    }
}
