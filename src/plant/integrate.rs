//! The general event-located step (docs/design.md section 1, "Exact integration"):
//! every case but Coulomb friction at a constant level without lag —
//! Stribeck and Coulomb + viscous shapes, the `ou` and `position`
//! processes, the actuator lag.
//!
//! The motion alternates between two modes, and the switches are located,
//! never smoothed:
//! * **at rest** (`x2 = 0.0` exactly, `x1` untouched): the body stays while
//!   `|u(t)| <= hold(V(t))` and breaks away at the first instant it exceeds
//!   it (Filippov/Krasovskii solution of [18]-[19]). That instant is found
//!   on pieces of the step on which the test function is monotone (grid
//!   cells of the `ou` process split at the turning point of `Y`, the lag
//!   split where `F` changes sign), with Brent's method inside the piece.
//!   When both the level and the lag vary, each piece is sampled at 8
//!   points as well.
//! * **sliding** in direction `σ = ±1`: `x1' = x2`,
//!   `x2' = a_max·(u(t) − V·σ·g(σ·x2))` with Dormand–Prince 5(4), stopped
//!   by the event `σ·x2 = 0` (located on the dense output, then landed on
//!   by a step that ends there, [`crate::numerics::ode::integrate`]) and
//!   restarted at
//!   the knee of the Coulomb + viscous shape (an event too) and at the grid
//!   times of the `ou` process, where the right-hand side has kinks. The
//!   friction direction is the mode's `σ`, not `sign(x2)` of a stage, so
//!   an overshooting stage cannot flip it. At the stop `x2` is set to
//!   exactly `0.0`, and the rest mode decides (stick, or slide off along
//!   `u`: a reversal).

use crate::friction::FrictionShape;
use crate::numerics::ode::{Direction, Options, Stop, integrate};
use crate::numerics::root::brent;

use super::StepError;
use super::actuator::ForceProfile;
use super::process::FrictionProcess;

/// Mode switches allowed in one communication step before giving up.
const MAX_SWITCHES: usize = 100_000;
/// Samples per monotone piece when both the level and the lag vary.
const MIXED_SAMPLES: usize = 8;

/// `g(w)` for the speed `w = σ·x2` along the motion, continued smoothly to
/// `w < 0`: the stages of the step in which the body stops overshoot a
/// little past `x2 = 0`, and a continuation with a kink there (clamping `w`
/// at 0) would make that step, hence the located stop, only first-order
/// accurate. Coulomb stays 1, Stribeck is continued evenly (`g(|w|)`,
/// smooth for `δ = 2`), Coulomb + viscous linearly (`c + k·w`).
#[inline]
fn continued_magnitude(shape: &FrictionShape, w: f64) -> f64 {
    match *shape {
        FrictionShape::CoulombViscous {
            coulomb_ratio,
            viscous_k,
        } if w < 0.0 => coulomb_ratio + viscous_k * w,
        _ => shape.magnitude(w.abs()),
    }
}

/// Position, velocity and time of the body during a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Kinematics {
    pub t: f64,
    pub x1: f64,
    pub x2: f64,
    /// Stops (moving to rest) so far.
    pub stops: u64,
}

/// The equations of motion of one step.
pub(crate) struct Motion<'a> {
    pub a_max: f64,
    pub force_max: f64,
    pub shape: FrictionShape,
    /// `max(s, f(0+))`: the holding threshold is `hold_ratio·max(V, 0)`.
    pub hold_ratio: f64,
    /// The least level the process can take (`ν−`).
    pub nu_min: f64,
    pub process: &'a mut FrictionProcess,
    pub force: ForceProfile,
    pub opts: Options<2>,
}

impl Motion<'_> {
    #[inline]
    fn hold(&self, nu: f64) -> f64 {
        self.hold_ratio * nu.max(0.0)
    }

    /// Advances `k` to `t_end`. `h_hint` carries the integrator's step size
    /// from call to call.
    pub fn advance(
        &mut self,
        k: &mut Kinematics,
        t_end: f64,
        h_hint: &mut f64,
    ) -> Result<(), StepError> {
        for _ in 0..MAX_SWITCHES {
            if k.t >= t_end {
                return Ok(());
            }
            let sigma = if k.x2 != 0.0 {
                k.x2.signum()
            } else {
                match self.breakaway(k.t, k.x1, t_end) {
                    None => {
                        k.t = t_end;
                        return Ok(());
                    }
                    Some(tb) => {
                        k.t = tb;
                        // The dynamics change abruptly: let the integrator
                        // choose its first step afresh.
                        *h_hint = 0.0;
                        self.slide_direction(tb)
                    }
                }
            };
            self.slide(k, sigma, t_end, h_hint)?;
        }
        Err(StepError::TooManySwitches { time: k.t })
    }

    /// The direction of `u` at a breakaway.
    fn slide_direction(&self, t: f64) -> f64 {
        let f = self.force.at(t);
        if f != 0.0 {
            f.signum()
        } else {
            self.force.force_in.signum()
        }
    }

    /// `|u(t)| − hold(V(t))` at rest at `x1`: breakaway when `> 0`.
    fn excess(&mut self, t: f64, x1: f64) -> f64 {
        let nu = self.process.level(t, x1);
        (self.force.at(t) / self.force_max).abs() - self.hold(nu)
    }

    /// The first instant in `[t, t_end]` with `|u| > hold(V)` at rest, if any.
    fn breakaway(&mut self, t: f64, x1: f64, t_end: f64) -> Option<f64> {
        if self.excess(t, x1) > 0.0 {
            return Some(t);
        }
        // The level never goes below ν−: a force within its hold stays held.
        if self.force.max_abs(t_end) / self.force_max <= self.hold(self.nu_min) {
            return None;
        }
        let varies = self.process.varies_in_time();
        if !varies && self.force.is_constant() {
            return None; // the test function is constant over the step
        }
        let samples = if varies && !self.force.is_constant() {
            MIXED_SAMPLES
        } else {
            1
        };
        let mut a = t;
        while a < t_end {
            let b = self.process.next_grid_time(a).min(t_end);
            // At most two interior cuts per cell: the turning point of `Y`
            // and the sign change of the lagged force.
            let mut cuts = [b; 3];
            let mut n = 0;
            let turning = if varies {
                self.process.turning_time(a).filter(|&z| z < b)
            } else {
                None
            };
            let sign_change = self.force.sign_change().filter(|&z| z > a && z < b);
            for c in [turning, sign_change].into_iter().flatten() {
                cuts[n] = c;
                n += 1;
            }
            cuts[..n].sort_by(f64::total_cmp);
            let mut lo = a;
            for &hi in &cuts[..=n] {
                if let Some(tb) = self.first_excess(lo, hi, x1, samples) {
                    return Some(tb);
                }
                lo = hi;
            }
            a = b;
        }
        None
    }

    /// On a monotone piece `[lo, hi]` with `excess(lo) <= 0`: the first
    /// instant where the excess turns positive (sampled `samples` times).
    fn first_excess(&mut self, lo: f64, hi: f64, x1: f64, samples: usize) -> Option<f64> {
        let mut a = lo;
        for j in 1..=samples {
            let b = if j == samples {
                hi
            } else {
                lo + (hi - lo) * (j as f64 / samples as f64)
            };
            if self.excess(b, x1) > 0.0 {
                return Some(self.locate_excess(a, b, x1));
            }
            a = b;
        }
        None
    }

    /// Brent on the excess in `[a, b]` (`<= 0` at `a`, `> 0` at `b`), then
    /// a guarantee that the result has a positive excess, so the slide
    /// that follows starts with an acceleration along `u`.
    fn locate_excess(&mut self, a: f64, b: f64, x1: f64) -> f64 {
        let xtol = f64::EPSILON * (b - a);
        let root = brent(|t| self.excess(t, x1), a, b, xtol, 200).unwrap_or(b);
        if self.excess(root, x1) > 0.0 {
            return root;
        }
        let (mut lo, mut hi) = (root, b);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if self.excess(mid, x1) > 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        hi
    }

    /// Slides in direction `sigma` from `k` until `t_end` or a stop.
    fn slide(
        &mut self,
        k: &mut Kinematics,
        sigma: f64,
        t_end: f64,
        h_hint: &mut f64,
    ) -> Result<(), StepError> {
        // A slide from rest starts on the stop surface `x2 = 0`: arm the
        // stop event there, so a return to rest inside the first step is
        // caught too.
        let start_at_rest = (k.x2 == 0.0).then_some(k.t);
        let kink = self.shape.kinks();
        let (a_max, force_max, shape, force) = (self.a_max, self.force_max, self.shape, self.force);
        let opts = self.opts;
        let mut kink_restart: Option<f64> = None;
        while k.t < t_end {
            let b = self.process.next_grid_time(k.t).min(t_end);
            let process = &mut *self.process;
            let rhs = |t: f64, y: &[f64; 2]| {
                let u = force.at(t) / force_max;
                let nu = process.level(t, y[0]);
                let g = continued_magnitude(&shape, sigma * y[1]);
                [y[1], a_max * (u - nu * sigma * g)]
            };
            let events = |t: f64, y: &[f64; 2]| {
                let stop = if Some(t) == start_at_rest {
                    f64::MIN_POSITIVE
                } else {
                    sigma * y[1]
                };
                let knee = match kink {
                    Some(_) if Some(t) == kink_restart => 0.0,
                    Some(w) => sigma * y[1] - w,
                    None => 1.0,
                };
                [stop, knee]
            };
            let out = integrate(
                rhs,
                events,
                [Direction::Falling, Direction::Either],
                k.t,
                [k.x1, k.x2],
                b,
                *h_hint,
                &opts,
            )
            .map_err(StepError::Integrator)?;
            if out.h_next > 0.0 {
                *h_hint = out.h_next;
            }
            k.t = out.t;
            k.x1 = out.y[0];
            k.x2 = out.y[1];
            if out.stop == Stop::Event(0) || sigma * k.x2 <= 0.0 {
                // The stop: exactly at rest, the rest mode decides.
                k.x2 = 0.0;
                k.stops += 1;
                return Ok(());
            }
            // At the knee the integration restarts with the event disarmed
            // at the restart point (the state there is within the location
            // error of the knee, on either side).
            kink_restart = (out.stop == Stop::Event(1)).then_some(k.t);
        }
        Ok(())
    }
}
