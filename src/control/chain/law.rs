//! The drive chain's own time-optimal law (docs/design.md section 10):
//! for a lagged drive with Coulomb friction and a rest target, the command
//! that steers the body's *stop point*.
//!
//! The stop point of a state `(x, v, F)` is where the body comes to rest
//! under the fastest stop that leaves it held ([`Lagged::held_stop`]):
//! full braking, then a release timed so that the force reaches the
//! holding level `H` exactly when the body stops. It rises with each of
//! `x`, `v` and `F`, so the stop point `S(u)` after one step of the command
//! `u` rises with `u`, and each step's command is the root in `[−1, 1]` of
//! `S(u) = target`:
//!
//! * `+1` while even a full `+1` step leaves the stop short of the target,
//!   `−1` while even a full `−1` step leaves it past, and a fractional
//!   command on the one step in between. That one rule makes both
//!   switches of the time-optimal arcs `+1, −1, +1` — the start of the
//!   braking and the release — and no timer decides the release.
//! * **The arrival step.** On the step in which the body comes to rest,
//!   the root would leave the force wherever the last arc had taken it by
//!   the end of the step; instead the command is the one of a grid over
//!   `[−1, 1]` that leaves the body at rest with the force inside the
//!   holding band by a margin, nearest the target.
//! * **The hold.** Inside the tolerances (the speed within twice its own once held), `u = 0`
//!   with the force inside the band: it decays there and stays; a force a
//!   little beyond it is brought inside.
//! * **The phases** ([`Phase`]). Noisy estimates make the root flip sign
//!   near a switch. Once braking has begun, the command does not push
//!   again until the stop is within two steps of braking (the release);
//!   once released, it does not brake again before the body has stopped
//!   (but for the arrival step, or past the target by more than the
//!   tolerance). With exact readings the root never flips, and the phases
//!   change nothing.
//! * **A velocity limit** `b`: the command is capped so that the speed
//!   would not pass `b` if the drive were then set to hold the speed
//!   (`u = ν`): after the step, `|v| + a·T_a·(|F| − ν) <= b`.
//!
//! The state is the one predicted at the instant the command takes effect
//! (the dead time behind it), and the level `ν` is the one the controller
//! believes (its rule's estimate, the adaptive estimate's, raised by what
//! a body seen at rest proves: [`super::Chain`]).

use super::super::controller::Mode;
use super::axis::{Axis, AxisState};
use crate::control::lagged::Lagged;
use crate::numerics::root::brent_with;

/// The margin (in level) by which the force at the stop stays inside the
/// holding band the law believes: the stop policy's `H = ν − STOP_MARGIN`.
pub const STOP_MARGIN: f64 = 0.01;
/// The margin by which the arrival step leaves the force inside the band.
pub const ARRIVAL_MARGIN: f64 = 0.005;
/// The arrival step's grid: `−1, −1 + 2/N, …, 1`, then `2·ARRIVAL_REFINE`
/// points a quarter of its spacing apart around the best.
const ARRIVAL_GRID: usize = 20;
const ARRIVAL_REFINE: i32 = 3;
/// The release may begin once the fastest held stop brakes for at most
/// this many steps.
const RELEASE_WINDOW: f64 = 2.0;

/// Where a move is, along its direction of motion (for the latch against
/// noisy sign flips).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Phase {
    /// Accelerating, at rest, or anything else: the root as it is.
    #[default]
    Free,
    /// Braking: no push before the release.
    Braking,
    /// Released: no braking before the stop.
    Released,
}

/// One step's law.
#[derive(Debug, Clone)]
pub struct StopLaw {
    /// The model at the believed level.
    pub axis: Axis,
    /// The rest target (m).
    pub target: f64,
    /// `position_tolerance` (m).
    pub tolerance: f64,
    /// `velocity_tolerance` (m/s).
    pub velocity_tolerance: f64,
    /// `true` when the last step held the reached target: the hold lasts
    /// within twice the velocity tolerance (a noisy speed estimate leaves
    /// no chatter at the box's edge), within the position tolerance.
    pub held: bool,
    /// The step (s).
    pub h: f64,
    /// The last command issued.
    pub last: f64,
    /// The phase of the move in the direction `phase_dir` (±1).
    pub phase: (Phase, f64),
    /// The velocity limit `b` (m/s), if any.
    pub speed_limit: Option<f64>,
    /// The braking time of the last stop point evaluated (a start for the
    /// next one's Newton iterations within this step).
    pub guess: std::cell::Cell<Option<f64>>,
}

/// The law's command for one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// `u ∈ [−1, 1]`.
    pub u: f64,
    /// What the step does.
    pub mode: Mode,
    /// `true` when holding the reached target.
    pub reached: bool,
    /// The phase after this step, and its direction.
    pub phase: (Phase, f64),
}

impl StopLaw {
    /// The level that holds the body at rest in the model.
    fn band(&self) -> f64 {
        (self.axis.nu + self.axis.stick).max(0.0)
    }

    /// The closed forms at the model's level.
    fn lagged(&self) -> Lagged {
        Lagged {
            a_max: self.axis.a_max,
            nu: self.axis.nu,
            lag: self.axis.lag,
        }
    }

    /// Where the body comes to rest from `s` under the fastest held stop.
    pub fn stop_point(&self, s: &AxisState) -> f64 {
        let (dir, speed) = if s.v != 0.0 {
            (s.v.signum(), s.v.abs())
        } else if s.force.abs() <= self.band() {
            return s.x;
        } else {
            // about to break away in the direction of the force
            (s.force.signum(), f64::MIN_POSITIVE)
        };
        let hold = (self.band() - STOP_MARGIN).max(0.5 * self.band());
        // Newton from the last braking time of this step's search: the
        // states after the step differ little from one command to the next
        let stop = self
            .lagged()
            .held_stop_from(speed, dir * s.force, hold, self.guess.get());
        self.guess.set(Some(stop.brake));
        s.x + dir * stop.distance
    }

    /// The stop point after one step of `u` from `s`, less the target.
    fn miss(&self, s: &AxisState, u: f64) -> f64 {
        self.stop_point(&self.axis.advance(*s, u, self.h)) - self.target
    }

    /// The command for the predicted state `s`.
    pub fn command(&self, s: &AxisState) -> Command {
        // once held, the speed may leave the box by as much again (a noisy
        // speed estimate leaves no chatter at the box's edge); the position
        // may not: a body at rest outside the box is moved
        let widen = if self.held { 2.0 } else { 1.0 };
        if (s.x - self.target).abs() <= self.tolerance
            && s.v.abs() <= widen * self.velocity_tolerance
        {
            return Command {
                u: self.hold(s),
                mode: Mode::Hold,
                reached: true,
                phase: (Phase::Free, 0.0),
            };
        }
        let (mut u, mut mode, after_full) = self.root(s);
        // the phase lasts while the body moves on the same way; braking
        // begins towards the target, and a released body is braked again
        // only once it is past the target by more than the tolerance
        let dir = s.v.signum();
        let ahead = (self.target - s.x) * dir;
        let mut phase = match self.phase {
            (p, d) if s.v != 0.0 && d == dir => p,
            _ => Phase::Free,
        };
        if s.v != 0.0 {
            let along = u * dir;
            let latched = match phase {
                Phase::Braking if along > 0.0 && !self.may_release(s) => Some(0.0),
                Phase::Released if along < 0.0 && ahead > -self.tolerance => Some(0.0),
                _ => None,
            };
            if let Some(along) = latched {
                u = along * dir;
                mode = Mode::Law;
            }
            phase = match phase {
                Phase::Free if u * dir < 0.0 && ahead > 0.0 => Phase::Braking,
                Phase::Braking if u * dir > 0.0 => Phase::Released,
                p => p,
            };
        }
        if let Some(b) = self.speed_limit {
            u = self.capped(s, u, b);
        }
        let end = match after_full {
            (full, end) if full == u => end,
            _ => self.axis.advance(*s, u, self.h),
        };
        // the body comes to rest inside the step (and may be pushed off
        // again by a force beyond the band)
        let stops = if s.v != 0.0 {
            end.v * s.v <= 0.0
        } else {
            end.v == 0.0 && end.x != s.x
        };
        if stops && let Some(u) = self.arrival(s) {
            return Command {
                u,
                mode: Mode::Arrive,
                reached: false,
                phase: (Phase::Free, 0.0),
            };
        }
        Command {
            u,
            mode,
            reached: false,
            phase: (phase, dir),
        }
    }

    /// The hold of a body inside the tolerances: no command while the force
    /// is inside the holding band (it decays there); else the command that
    /// brings it inside by the margin of the arrival within the step, or as
    /// near as the step allows (a body nearly at rest with the force a
    /// little beyond the band the law believes, which the true level may
    /// well hold: a push of the root either way would only move it).
    fn hold(&self, s: &AxisState) -> f64 {
        let band = self.band();
        if s.force.abs() <= band || self.axis.lag == 0.0 {
            return 0.0;
        }
        let e = (-self.h / self.axis.lag).exp();
        let inside = (band - ARRIVAL_MARGIN).max(0.0).copysign(s.force);
        ((inside - s.force * e) / (1.0 - e)).clamp(-1.0, 1.0)
    }

    /// The root in `[−1, 1]` of "stop point after the step = target", or
    /// the full command whose stop point stays short of it (`+1`) or past
    /// it (`−1`). The search starts at the last command: a full one most
    /// steps keep; from a fractional one (the body sliding on a level
    /// below the true one) the root moves little, and is bracketed by
    /// steps widening from it. Also the full command and the state after a
    /// step of it (the caller's end of the step when it keeps that command).
    fn root(&self, s: &AxisState) -> (f64, Mode, (f64, AxisState)) {
        let mut g = |u: f64| self.miss(s, u);
        // to 1e-10: far below any drive's resolution
        let solve = |g: &mut dyn FnMut(f64) -> f64, a: f64, b: f64, ga: f64, gb: f64| {
            let (lo, hi, glo, ghi) = if a < b {
                (a, b, ga, gb)
            } else {
                (b, a, gb, ga)
            };
            let mut g = g;
            let u = brent_with(&mut g, lo, hi, glo, ghi, 1e-10, 100).unwrap_or(0.5 * (lo + hi));
            (u, Mode::Switch)
        };
        let full = if self.last < 0.0 { -1.0 } else { 1.0 };
        let after_full = self.axis.advance(*s, full, self.h);
        let kept = (full, after_full);
        if self.surely_short(&after_full, full) {
            return (full, Mode::Law, kept);
        }
        let gf = self.stop_point(&after_full) - self.target;
        // Full braking is kept while the stop stays short of the target by
        // less than a quarter of the tolerance, until the release is near:
        // a body that brakes harder than the level the law brakes on (a
        // margin below the one it believes) would otherwise take a
        // fractional command every step; a later step makes up for it.
        let toward_target = (self.target - s.x).signum();
        // (the release is near when the stop after the full step brakes for
        // at most one more step: its braking time is the last evaluated)
        let release_near = self
            .guess
            .get()
            .is_none_or(|brake| brake <= (RELEASE_WINDOW - 1.0) * self.h);
        if full * toward_target < 0.0
            && gf * toward_target >= -0.25 * self.tolerance
            && !release_near
        {
            return (full, Mode::Law, kept);
        }
        let (start, g0) = if self.last.abs() < 1.0 && self.last != 0.0 {
            (self.last, g(self.last))
        } else {
            (full, gf)
        };
        if g0 == 0.0 {
            return (start, Mode::Switch, kept);
        }
        // the root lies where the miss has the other sign: below when past
        let toward = if g0 > 0.0 { -1.0 } else { 1.0 };
        if start.abs() == 1.0 {
            if start * toward > 0.0 {
                // the full command keeps the stop on this side
                return (start, Mode::Law, kept);
            }
            let gb = g(-start);
            if gb * g0 > 0.0 {
                return (-start, Mode::Law, kept);
            }
            let (u, m) = solve(&mut g, start, -start, g0, gb);
            return (u, m, kept);
        }
        // sliding: a secant over a thousandth of the command lands within a
        // thousandth of the tolerance (the stop point is smooth in u)
        let probe = (start + 1e-3 * toward).clamp(-1.0, 1.0);
        let gp = g(probe);
        if gp * g0 <= 0.0 {
            let (u, m) = solve(&mut g, start, probe, g0, gp);
            return (u, m, kept);
        }
        if gp != g0 {
            let secant = (start - g0 * (probe - start) / (gp - g0)).clamp(-1.0, 1.0);
            let gs = g(secant);
            if gs.abs() <= 1e-3 * self.tolerance {
                return (secant, Mode::Switch, kept);
            }
            if gs * gp <= 0.0 {
                let (u, m) = solve(&mut g, probe, secant, gp, gs);
                return (u, m, kept);
            }
        }
        let (mut a, mut ga) = (probe, gp);
        let mut width = 0.02;
        loop {
            let b = (start + toward * width).clamp(-1.0, 1.0);
            if b == a {
                // the full command keeps the stop on this side
                return (b, Mode::Law, kept);
            }
            let gb = g(b);
            if gb * ga <= 0.0 {
                let (u, m) = solve(&mut g, a, b, ga, gb);
                return (u, m, kept);
            }
            (a, ga) = (b, gb);
            width *= 4.0;
        }
    }

    /// `true` when the stop point of `s`, driven in direction `d` (±1),
    /// is surely short of the target, by a bound that needs no root: the
    /// braking force reaches `−H` within `T_a·(F + H)/(1 − H)` (as
    /// `ln x <= x − 1`), the speed grows at most at `a·(F − ν)` until then,
    /// and falls at least at `a·(ν + H)` after. Far from the switch this
    /// spares the held stop's Newton iterations.
    fn surely_short(&self, s: &AxisState, d: f64) -> bool {
        let (a, nu, lag) = (self.axis.a_max, self.axis.nu, self.axis.lag);
        let hold = (self.band() - STOP_MARGIN).max(0.5 * self.band());
        let (x, v, f) = (d * s.x, d * s.v, d * s.force);
        let reach = if v > 0.0 || f > self.band() {
            let v = v.max(0.0);
            let tau = lag * (f + hold).max(0.0) / (1.0 - hold);
            let push = a * (f - nu).max(0.0);
            let v_max = v + push * tau;
            let decel = a * (nu + hold);
            if decel <= 0.0 {
                return false;
            }
            v * tau + 0.5 * push * tau * tau + v_max * v_max / (2.0 * decel)
        } else {
            0.0
        };
        x + reach < d * self.target
    }

    /// `true` when the fastest held stop from `s` brakes for at most
    /// [`RELEASE_WINDOW`] steps: the release may begin.
    fn may_release(&self, s: &AxisState) -> bool {
        let dir = s.v.signum();
        let hold = (self.band() - STOP_MARGIN).max(0.5 * self.band());
        let stop = self.lagged().held_stop(s.v.abs(), dir * s.force, hold);
        stop.brake <= RELEASE_WINDOW * self.h
    }

    /// `u` capped so that the speed after the step, and the peak it rises
    /// to if the drive is then set to hold the speed, stays within `b`.
    fn capped(&self, s: &AxisState, u: f64, b: f64) -> f64 {
        let dir = if s.v != 0.0 { s.v.signum() } else { u.signum() };
        let peak = |u: f64| {
            let end = self.axis.advance(*s, u, self.h);
            let over = (dir * end.force - self.axis.nu).max(0.0);
            dir * end.v + self.axis.a_max * self.axis.lag * over - b
        };
        if dir == 0.0 || peak(u) <= 0.0 {
            return u;
        }
        let floor = -dir;
        if peak(floor) >= 0.0 {
            return floor;
        }
        let mut g = |along: f64| peak(dir * along);
        let (lo, hi) = (-1.0, dir * u);
        let along = brent_with(&mut g, lo, hi, peak(floor), peak(u), 1e-12, 100).unwrap_or(lo);
        dir * along
    }

    /// The arrival step: the command of a grid that leaves the body at
    /// rest with the force inside the band by [`ARRIVAL_MARGIN`], nearest
    /// the target, if any does; of those within a quarter of the position
    /// tolerance of the nearest, one that keeps the sign of the last
    /// command (no sign change for a few µm). The grid: steps of a tenth
    /// over `[−1, 1]`, then of a fortieth around the best.
    fn arrival(&self, s: &AxisState) -> Option<f64> {
        let limit = self.band() - ARRIVAL_MARGIN;
        let miss = |u: f64| {
            let end = self.axis.advance(*s, u, self.h);
            (end.v == 0.0 && end.force.abs() <= limit).then(|| (end.x - self.target).abs())
        };
        let coarse: Vec<(f64, f64)> = (0..=ARRIVAL_GRID)
            .map(|i| -1.0 + 2.0 * i as f64 / ARRIVAL_GRID as f64)
            .filter_map(|u| miss(u).map(|m| (u, m)))
            .collect();
        let nearest = |a: &&(f64, f64), b: &&(f64, f64)| a.1.total_cmp(&b.1);
        let &(centre, _) = coarse.iter().min_by(nearest)?;
        let step = 1.0 / (2.0 * ARRIVAL_GRID as f64);
        let fine: Vec<(f64, f64)> = (-ARRIVAL_REFINE..=ARRIVAL_REFINE)
            .filter(|&k| k != 0)
            .map(|k| (centre + k as f64 * step).clamp(-1.0, 1.0))
            .filter_map(|u| miss(u).map(|m| (u, m)))
            .chain(coarse)
            .collect();
        let &best = fine.iter().min_by(nearest)?;
        let keeps_sign = |u: f64| u * self.last >= 0.0;
        let kept = fine
            .iter()
            .filter(|&&(u, m)| keeps_sign(u) && m <= best.1 + 0.25 * self.tolerance)
            .min_by(nearest);
        Some(kept.copied().unwrap_or(best).0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction::FrictionShape;

    fn law(lag: f64, nu: f64, target: f64) -> StopLaw {
        StopLaw {
            axis: Axis {
                a_max: 1.0,
                shape: FrictionShape::Coulomb,
                nu,
                lag,
                stick: 0.0,
            },
            target,
            tolerance: 1e-3,
            velocity_tolerance: 1e-3,
            held: false,
            h: 1e-3,
            last: 0.0,
            phase: (Phase::Free, 0.0),
            speed_limit: None,
            guess: Default::default(),
        }
    }

    /// The law run on its own model from rest: `(settle time, sign changes,
    /// largest excursion past the target)`.
    fn run(l: &StopLaw) -> (f64, u32, f64) {
        let mut l = l.clone();
        let mut s = AxisState {
            x: 0.0,
            v: 0.0,
            force: 0.0,
        };
        let (mut sign, mut changes, mut past) = (0.0, 0, 0.0f64);
        let mut settled = None;
        for k in 0..20_000 {
            let c = l.command(&s);
            if c.u.abs() > 1e-12 {
                if sign != 0.0 && c.u.signum() != sign {
                    changes += 1;
                }
                sign = c.u.signum();
            }
            let inside = (s.x - l.target).abs() <= 1e-3 && s.v.abs() <= 1e-3;
            match (inside, settled) {
                (true, None) => settled = Some(k as f64 * l.h),
                (false, _) => settled = None,
                _ => {}
            }
            past = past.max((s.x - l.target) * l.target.signum());
            s = l.axis.advance(s, c.u, l.h);
            l.last = c.u;
            l.phase = c.phase;
            l.held = c.reached;
        }
        (settled.expect("settles"), changes, past)
    }

    #[test]
    fn on_its_own_model_the_law_is_within_a_step_of_the_bound() {
        use crate::control::oracle::{Mechanics, chain_bound};
        let mech = Mechanics {
            a_max: 1.0,
            shape: FrictionShape::Coulomb,
            stiction: 1.0,
        };
        for (lag, nu, target) in [(0.02, 0.3, 1.0), (0.05, 0.2, -0.2), (0.05, 0.4, 3.0)] {
            let l = law(lag, nu, target);
            let (t, changes, past) = run(&l);
            let bound = chain_bound(&mech, nu, lag, 0.0, target).unwrap().t_bound;
            // the stop comes with the force a margin inside the band, and
            // the tolerance box is entered before the stop
            assert!(
                t >= bound - 0.005 && t <= bound + 0.002,
                "{lag} {nu}: {t} vs {bound}"
            );
            assert!(changes <= 2, "{changes} sign changes");
            assert!(past <= 1e-3, "{past} past the target");
        }
    }
}
