//! The level from the position readings (docs/design.md section 10): the
//! set of levels consistent with the readings of one motion.
//!
//! From a body at rest (the *anchor*: a time, its position reading and the
//! force then), the chain's model gives, for every level `ν`, the position
//! `X_k(ν)` at each later reading under the commands issued — with the
//! breakaway when the force exceeds the level, and Coulomb friction while
//! it slides. Along one motion `X_k(ν)` falls with `ν` (more friction:
//! a later breakaway, a smaller acceleration), so a reading `r_k` whose
//! error is within `±e` bounds the level to an interval, the levels with
//! `|X_k(ν) − r_k| <= 2e` (the anchor's own reading errs by `e` too). The
//! intervals of all readings intersect: the set shrinks as the motion
//! shows more of the level, below `1e-3` wide within a few milliseconds of
//! a fast axis' motion.
//!
//! A reading's error is bounded by five standard deviations of the
//! `position_noise` the controller is told (for an encoder of resolution
//! `r`, told `r/√12`, the bound is `1.44·r`, wider than the rounding's
//! `r/2`: the set stays valid, a little wider).
//!
//! The chain's law then runs on the lowest consistent level, and on the
//! model's state at that level: the body is never faster, nor farther on,
//! than the model believes, so the law brakes in time.

use serde::{Deserialize, Serialize};

use super::axis::AxisState;
use crate::numerics::root::brent;

/// How many standard deviations of a position reading bound its error.
pub const READING_BOUND: f64 = 5.0;
/// The law brakes on the lowest consistent level less this.
pub const LEVEL_MARGIN: f64 = 2e-4;

/// An interval of levels.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Interval {
    /// The lowest consistent level.
    pub lo: f64,
    /// The highest consistent level.
    pub hi: f64,
}

/// The body at rest a motion starts from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Anchor {
    /// The instant (s).
    pub time: f64,
    /// Its position reading (m).
    pub position: f64,
    /// The force then (model).
    pub force: f64,
}

/// The model's states at the two ends of the interval at the last
/// readings (from the anchor; carried on step by step, and run again from
/// the anchor only when an end moves).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Ends {
    /// The instant of the states (s).
    pub time: f64,
    /// The state at the lowest level.
    pub lo: AxisState,
    /// The state at the highest level.
    pub hi: AxisState,
}

/// What the readings of the motions so far leave of the level.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Membership {
    /// The consistent levels.
    pub levels: Interval,
    /// The rest the current motion started from, if any.
    pub anchor: Option<Anchor>,
    /// The model's states at the interval's ends, if anchored.
    pub ends: Option<Ends>,
    /// `true` once a reading contradicted every level (a chain or noise
    /// the model does not describe): the filter's estimate is used again.
    pub failed: bool,
}

impl Membership {
    /// Every level of the support `[lo, hi]`, no motion yet.
    pub fn new(lo: f64, hi: f64) -> Self {
        Self {
            levels: Interval { lo, hi },
            anchor: None,
            ends: None,
            failed: false,
        }
    }

    /// The level the law brakes on.
    pub fn braking_level(&self) -> f64 {
        (self.levels.lo - LEVEL_MARGIN).max(0.0)
    }
}

/// `levels` narrowed to those whose model position `x(ν)`, falling in
/// `ν`, is within `window` of the reading `r`; `None` when none is. `ends`:
/// `x` at the interval's ends, already known.
pub fn narrow(
    levels: Interval,
    r: f64,
    window: f64,
    ends: (f64, f64),
    x: impl Fn(f64) -> f64,
) -> Option<Interval> {
    let Interval { mut lo, mut hi } = levels;
    let tol = 1e-9;
    // the lowest level: the model at it must not be past the reading
    let past = |nu: f64| x(nu) - (r + window);
    if ends.0 - (r + window) > 0.0 {
        if ends.1 - (r + window) > 0.0 {
            return None;
        }
        lo = brent(past, lo, hi, tol, 200).ok()?;
        // on the consistent side of the root
        while past(lo) > 0.0 && lo < hi {
            lo = (lo + tol).min(hi);
        }
    }
    // the highest level: the model at it must not be short of the reading
    let short = |nu: f64| (r - window) - x(nu);
    if (r - window) - ends.1 > 0.0 {
        if short(lo) > 0.0 {
            return None;
        }
        hi = brent(short, lo, hi, tol, 200).ok()?;
        while short(hi) > 0.0 && hi > lo {
            hi = (hi - tol).max(lo);
        }
    }
    (lo <= hi).then_some(Interval { lo, hi })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reading_keeps_the_levels_that_explain_it() {
        // x(ν) = 1 − ν: the reading 0.7 ± 0.01 keeps [0.29, 0.31]
        let all = Interval { lo: 0.2, hi: 0.4 };
        let x = |nu: f64| 1.0 - nu;
        let kept = narrow(all, 0.7, 0.01, (x(0.2), x(0.4)), x).unwrap();
        assert!(
            (kept.lo - 0.29).abs() < 1e-8 && (kept.hi - 0.31).abs() < 1e-8,
            "{kept:?}"
        );
        assert!(1.0 - kept.lo <= 0.71 && 1.0 - kept.hi >= 0.69);
        // a reading no level explains
        assert!(narrow(all, 0.1, 0.01, (x(0.2), x(0.4)), x).is_none());
        // a reading every level explains changes nothing
        assert_eq!(narrow(all, 0.7, 0.5, (x(0.2), x(0.4)), x), Some(all));
    }
}
