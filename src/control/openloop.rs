//! The open-loop structures (docs/design.md section 4, paper Examples 9 and 10).
//!
//! For the start state `x0` and the target, `mc_samples` realisations of
//! the friction level are drawn with the plant's process models, each one's
//! time-optimal control is solved with the Theorem 8 oracle, and
//!
//! * Example 9 ([`OpenLoopKind::ExpectedControl`]) outputs the expected
//!   control `ū(t) = E[U_o(·, t)]` (each realisation's control is `0` after
//!   its arrival), a deterministic profile with values in `[−1, 1]`;
//! * Example 10 ([`OpenLoopKind::ExpectedSwitching`]) outputs the bang-bang
//!   control `σ` until `E[t_s]`, then `−σ` until `E[t_f]`, then `0`. From a
//!   start inside the switching region `Q` it is the single arc `σ` until
//!   `E[t_f]` [27]-[28].
//!
//! Realisation `i` uses the seed `seed_i = splitmix64(seed ⊕ i·φ)` and the
//! means are summed in the order of `i`, so the profile is the same whatever
//! the number of threads that compute it. Those threads are scoped to the
//! call: an FMU runs inside someone else's process, which may unload the
//! library once the instance is freed, so no thread may outlive the FMI call
//! that started it (no global pool). Both profiles are piecewise constant; [`OpenLoop::average`] gives the
//! exact mean over a communication step, so a held sampled output carries
//! the same impulse as the continuous-time profile.

use std::num::NonZeroUsize;
use std::ops::Range;

use super::oracle::{Mechanics, Optimal, OracleError, ShootingOptions, coulomb_constant, shoot};
use super::region::Region;
use crate::bound;
use crate::error::{Key, ParamError, ParamResult};
use crate::plant::process::{FrictionProcess, ProcessKind};

/// Which open-loop structure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum OpenLoopKind {
    /// Example 9: the expected time-optimal control.
    ExpectedControl,
    /// Example 10: bang-bang with the expected switching and arrival times.
    ExpectedSwitching,
}

/// The settings of an open-loop profile.
#[derive(Debug, Clone)]
pub struct OpenLoopParams<'a> {
    /// Which structure.
    pub kind: OpenLoopKind,
    /// `a_max`, shape and stiction of the realisations.
    pub mechanics: Mechanics,
    /// The friction-level process (kind, density, tables); reseeded per realisation.
    pub process: &'a FrictionProcess,
    /// `(start_position, start_velocity)`.
    pub start: (f64, f64),
    /// `(target_position, target_velocity)`.
    pub target: (f64, f64),
    /// `mc_samples >= 1`.
    pub samples: usize,
    /// `seed`.
    pub seed: u64,
    /// Region of the start for the support (decides the single arc of Example 10).
    pub start_region: Region,
}

/// A computed open-loop profile (times from the start of the manoeuvre).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OpenLoop {
    kind: OpenLoopKind,
    /// Breakpoints `t_j` (sorted, from 0) and the value on `[t_j, t_{j+1})`.
    times: Vec<f64>,
    values: Vec<f64>,
    /// `∫_0^{t_j} ū` at each breakpoint.
    integral: Vec<f64>,
    /// `E[t_s]`, `E[t_f]` over the realisations.
    mean_switch: f64,
    mean_arrival: f64,
    /// The first control of Example 10.
    sigma: f64,
}

/// `splitmix64`: the realisation seeds.
fn split_seed(seed: u64, i: u64) -> u64 {
    let mut z = seed ^ i.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Solves realisation `i`.
fn realisation(p: &OpenLoopParams<'_>, i: usize) -> Result<Optimal, OracleError> {
    let mut proc = p.process.reseeded(split_seed(p.seed, i as u64));
    if matches!(proc.kind(), ProcessKind::Constant) && p.mechanics.shape.is_coulomb() {
        let nu = proc.level(0.0, p.start.0);
        return coulomb_constant(&p.mechanics, nu, p.start, p.target);
    }
    // Switch and arrival times to about 1e-9 s (the arcs to 1e-8 relative
    // move them by less than 1e-9 s): far below any communication step the
    // profile is sampled at.
    let opts = ShootingOptions {
        rtol: 1e-8,
        t_tol: 1e-9,
        ..ShootingOptions::default()
    };
    shoot(&p.mechanics, &mut proc, p.start, p.target, opts)
}

/// Realisations per thread between two progress reports.
const BATCH: usize = 256;

/// Solves the realisations `range`, in order, split into at most `threads`
/// contiguous parts: the first on the calling thread, the others on scoped
/// threads that are joined before this returns. A panic in a worker is
/// resumed on the calling thread.
fn solve(
    p: &OpenLoopParams<'_>,
    range: Range<usize>,
    threads: usize,
) -> Result<Vec<Optimal>, OracleError> {
    let part = |r: Range<usize>| r.map(|i| realisation(p, i)).collect::<Result<Vec<_>, _>>();
    let parts = threads.clamp(1, range.len().max(1));
    if parts == 1 {
        return part(range);
    }
    let per = range.len().div_ceil(parts);
    let bounds = |k: usize| {
        let lo = (range.start + k * per).min(range.end);
        lo..(lo + per).min(range.end)
    };
    std::thread::scope(|s| {
        let workers: Vec<_> = (1..parts)
            .map(|k| {
                let r = bounds(k);
                s.spawn(move || part(r))
            })
            .collect();
        let mut out = part(bounds(0));
        for w in workers {
            let rest = w.join().unwrap_or_else(|e| std::panic::resume_unwind(e));
            out = out.and_then(|mut o| {
                o.extend(rest?);
                Ok(o)
            });
        }
        out
    })
}

impl OpenLoop {
    /// Draws the realisations, solves each one (on as many threads as the
    /// machine has cores, all joined before this returns) and builds the
    /// profile. `progress(done, total)` is called now and then from the
    /// calling thread.
    pub fn new(p: &OpenLoopParams<'_>, progress: &dyn Fn(usize, usize)) -> ParamResult<Self> {
        let threads = std::thread::available_parallelism().map_or(1, NonZeroUsize::get);
        Self::on_threads(p, threads, progress)
    }

    /// As [`OpenLoop::new`], on at most `threads` threads (the calling one
    /// included). The profile does not depend on `threads`.
    pub fn on_threads(
        p: &OpenLoopParams<'_>,
        threads: usize,
        progress: &dyn Fn(usize, usize),
    ) -> ParamResult<Self> {
        if p.samples < 1 {
            return Err(ParamError::new(
                "mc_samples",
                p.samples,
                bound![Key("mc_samples"), " >= 1"],
            ));
        }
        for (name, v) in [
            ("start_position", p.start.0),
            ("start_velocity", p.start.1),
            ("target_position", p.target.0),
            ("target_velocity", p.target.1),
        ] {
            crate::error::finite(name, v)?;
        }
        if p.start == p.target {
            return Err(ParamError::new(
                "start_position",
                format!("({}, {})", p.start.0, p.start.1),
                bound![
                    "a start state (",
                    Key("start_position"),
                    ", ",
                    Key("start_velocity"),
                    ") different from the target (",
                    Key("target_position"),
                    ", ",
                    Key("target_velocity"),
                    ")"
                ],
            ));
        }
        let threads = threads.max(1);
        let mut optimal = Vec::with_capacity(p.samples);
        let mut start = 0;
        while start < p.samples {
            let end = (start + BATCH * threads).min(p.samples);
            optimal.extend(solve(p, start..end, threads).map_err(|e| {
                ParamError::new(
                    "start_position",
                    format!("({}, {})", p.start.0, p.start.1),
                    format!("a start from which every realisation reaches the target ({e})"),
                )
            })?);
            start = end;
            progress(start, p.samples);
        }
        Ok(Self::from_realisations(p.kind, &optimal, p.start_region))
    }

    /// The profile of given solved realisations.
    pub fn from_realisations(
        kind: OpenLoopKind,
        optimal: &[Optimal],
        start_region: Region,
    ) -> Self {
        let n = optimal.len() as f64;
        let mean_switch = optimal.iter().map(|o| o.t_switch).sum::<f64>() / n;
        let mean_arrival = optimal.iter().map(|o| o.t_arrival).sum::<f64>() / n;
        let sigma = match start_region {
            Region::RPlus | Region::QPlus => 1.0,
            Region::RMinus | Region::QMinus => -1.0,
            Region::Target => 0.0,
        };
        let (times, values) = match kind {
            OpenLoopKind::ExpectedControl => expected_control(optimal),
            OpenLoopKind::ExpectedSwitching => {
                let single = matches!(start_region, Region::QPlus | Region::QMinus);
                if single || mean_switch >= mean_arrival {
                    (vec![0.0, mean_arrival], vec![sigma, 0.0])
                } else {
                    (
                        vec![0.0, mean_switch, mean_arrival],
                        vec![sigma, -sigma, 0.0],
                    )
                }
            }
        };
        let mut integral = Vec::with_capacity(times.len());
        let mut acc = 0.0;
        for j in 0..times.len() {
            integral.push(acc);
            if j + 1 < times.len() {
                acc += values[j] * (times[j + 1] - times[j]);
            }
        }
        Self {
            kind,
            times,
            values,
            integral,
            mean_switch,
            mean_arrival,
            sigma,
        }
    }

    /// `E[t_s]` (s).
    pub fn mean_switch(&self) -> f64 {
        self.mean_switch
    }

    /// `E[t_f]` (s).
    pub fn mean_arrival(&self) -> f64 {
        self.mean_arrival
    }

    /// Which structure.
    pub fn kind(&self) -> OpenLoopKind {
        self.kind
    }

    /// The profile's breakpoints and values (for plots and tests).
    pub fn profile(&self) -> (&[f64], &[f64]) {
        (&self.times, &self.values)
    }

    /// The control at time `t` after the start (0 before the start and after the end).
    pub fn control_at(&self, t: f64) -> f64 {
        if t < 0.0 {
            return 0.0;
        }
        let j = self.times.partition_point(|&tj| tj <= t) - 1;
        self.values[j]
    }

    /// `∫_0^t ū`.
    fn cumulative(&self, t: f64) -> f64 {
        if t <= 0.0 {
            return 0.0;
        }
        let j = self.times.partition_point(|&tj| tj <= t) - 1;
        self.integral[j] + self.values[j] * (t - self.times[j])
    }

    /// The mean of the profile over `[t0, t1]` (the held output of a step).
    pub fn average(&self, t0: f64, t1: f64) -> f64 {
        if t1 <= t0 {
            return self.control_at(t0);
        }
        ((self.cumulative(t1) - self.cumulative(t0)) / (t1 - t0)).clamp(-1.0, 1.0)
    }

    /// The first control `σ` of Example 10.
    pub fn sigma(&self) -> f64 {
        self.sigma
    }
}

/// `E[U_o(t)]` as breakpoints and values: each realisation contributes
/// `σ/N` from 0, `−2σ/N` at `t_s` and `+σ/N` at `t_f`.
fn expected_control(optimal: &[Optimal]) -> (Vec<f64>, Vec<f64>) {
    let n = optimal.len() as f64;
    let mut events: Vec<(f64, f64)> = Vec::with_capacity(2 * optimal.len());
    let mut level0 = 0.0;
    for o in optimal {
        level0 += o.first / n;
        events.push((o.t_switch, -2.0 * o.first / n));
        events.push((o.t_arrival, o.first / n));
    }
    events.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut times = vec![0.0];
    let mut values = vec![level0];
    let mut level = level0;
    for (t, d) in events {
        level += d;
        if t <= *times.last().expect("non-empty") {
            *values.last_mut().expect("non-empty") = level;
        } else {
            times.push(t);
            values.push(level);
        }
    }
    // The sum of ±1/N steps returns to 0 only up to rounding: snap the tail.
    *values.last_mut().expect("non-empty") = 0.0;
    for v in &mut values {
        *v = v.clamp(-1.0, 1.0);
    }
    (times, values)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::density::{Density, DensityKind, Support};
    use crate::friction::FrictionShape;

    fn mech() -> Mechanics {
        Mechanics {
            a_max: 1.0,
            shape: FrictionShape::Coulomb,
            stiction: 1.0,
        }
    }

    fn process(lo: f64, hi: f64, kind: ProcessKind) -> FrictionProcess {
        let d = Density::new(Support::new(lo, hi).unwrap(), DensityKind::Uniform).unwrap();
        FrictionProcess::new(kind, &d, 7, 0.0).unwrap()
    }

    fn params(kind: OpenLoopKind, proc: &FrictionProcess, n: usize) -> OpenLoopParams<'_> {
        OpenLoopParams {
            kind,
            mechanics: mech(),
            process: proc,
            start: (0.0, 0.0),
            target: (1.0, 0.0),
            samples: n,
            seed: 11,
            start_region: Region::RPlus,
        }
    }

    #[test]
    fn a_known_level_reproduces_the_oracle() {
        let proc = process(0.3, 0.3, ProcessKind::Constant);
        let o = coulomb_constant(&mech(), 0.3, (0.0, 0.0), (1.0, 0.0)).unwrap();
        for kind in [
            OpenLoopKind::ExpectedControl,
            OpenLoopKind::ExpectedSwitching,
        ] {
            let ol = OpenLoop::new(&params(kind, &proc, 50), &|_, _| {}).unwrap();
            assert!((ol.mean_switch() - o.t_switch).abs() < 1e-12);
            assert!((ol.mean_arrival() - o.t_arrival).abs() < 1e-12);
            for t in [
                0.1,
                o.t_switch - 1e-9,
                o.t_switch + 1e-9,
                o.t_arrival - 1e-9,
                o.t_arrival + 1e-9,
            ] {
                assert!(
                    (ol.control_at(t) - o.control_at(t)).abs() < 1e-12,
                    "{kind:?} t={t}"
                );
            }
        }
    }

    #[test]
    fn expected_control_matches_the_closed_form_probabilities() {
        // E[U(t)] = 1 − 2 P(t_s <= t) + P(t_f <= t) for a start in R+.
        let (lo, hi) = (0.1, 0.5);
        let proc = process(lo, hi, ProcessKind::Constant);
        let n = 4000;
        let ol =
            OpenLoop::new(&params(OpenLoopKind::ExpectedControl, &proc, n), &|_, _| {}).unwrap();
        // Independent: t_s(ν), t_f(ν) of rest-to-rest over d = 1 with a = 1:
        // w = sqrt(2 a1 a2/(a1+a2)), t_s = w/a1, t_f = t_s + w/a2, both increasing
        // in ν, so P(t_s <= t) = (ν_s(t) − lo)/(hi − lo) with ν_s the root.
        let ts = |nu: f64| {
            let (a1, a2) = (1.0 - nu, 1.0 + nu);
            let w = (2.0 * a1 * a2 / (a1 + a2)).sqrt();
            (w / a1, w / a1 + w / a2)
        };
        let prob = |t: f64, which: usize| {
            let g = |nu: f64| if which == 0 { ts(nu).0 } else { ts(nu).1 } - t;
            if g(lo) > 0.0 {
                0.0
            } else if g(hi) <= 0.0 {
                1.0
            } else {
                (crate::numerics::root::brent(g, lo, hi, 1e-14, 200).unwrap() - lo) / (hi - lo)
            }
        };
        let bound = 3.0 / (n as f64).sqrt();
        for i in 0..60 {
            let t = 0.05 * i as f64;
            let expected = 1.0 - 2.0 * prob(t, 0) + prob(t, 1);
            let got = ol.control_at(t);
            assert!(
                (got - expected).abs() <= bound,
                "t={t}: {got} vs {expected}"
            );
        }
        // E[t_s], E[t_f] against quadrature over the uniform density
        let q = |which: usize| {
            crate::numerics::quad::integrate(
                |nu| if which == 0 { ts(nu).0 } else { ts(nu).1 },
                lo,
                hi,
                &[],
                0.0,
                1e-13,
                200,
            )
            .value
                / (hi - lo)
        };
        // the sample mean: within 3 standard errors (bounded by the range)
        let se = |which: usize| {
            (if which == 0 {
                ts(hi).0 - ts(lo).0
            } else {
                ts(hi).1 - ts(lo).1
            })
            .abs()
                / (n as f64).sqrt()
        };
        assert!((ol.mean_switch() - q(0)).abs() <= 3.0 * se(0));
        assert!((ol.mean_arrival() - q(1)).abs() <= 3.0 * se(1));
    }

    #[test]
    fn profiles_do_not_depend_on_the_thread_count() {
        let proc = process(0.1, 0.5, ProcessKind::Ou { tau: 0.5 });
        let p = params(OpenLoopKind::ExpectedControl, &proc, 16);
        let one = OpenLoop::on_threads(&p, 1, &|_, _| {}).unwrap();
        // 16 realisations on 2, 3 and 5 threads: equal and unequal parts
        for threads in [2, 3, 5] {
            assert_eq!(OpenLoop::on_threads(&p, threads, &|_, _| {}).unwrap(), one);
        }
        assert_eq!(OpenLoop::new(&p, &|_, _| {}).unwrap(), one);
    }

    #[test]
    fn batches_report_progress_and_do_not_change_the_profile() {
        // closed-form realisations: cheap enough for several batches
        let proc = process(0.1, 0.5, ProcessKind::Constant);
        let p = params(OpenLoopKind::ExpectedSwitching, &proc, 3 * BATCH + 7);
        let one = OpenLoop::on_threads(&p, 1, &|_, _| {}).unwrap();
        let reports = std::cell::RefCell::new(Vec::new());
        let two = OpenLoop::on_threads(&p, 2, &|done, total| {
            reports.borrow_mut().push((done, total))
        })
        .unwrap();
        assert_eq!(two, one);
        let n = p.samples;
        assert_eq!(reports.into_inner(), [(2 * BATCH, n), (n, n)]);
    }

    #[test]
    fn example_10_single_arc_inside_q_and_average_is_exact() {
        let proc = process(0.1, 0.5, ProcessKind::Constant);
        let mut p = params(OpenLoopKind::ExpectedSwitching, &proc, 100);
        p.start_region = Region::QPlus;
        p.start = (0.3, -0.8);
        p.target = (0.0, 0.0);
        let ol = OpenLoop::new(&p, &|_, _| {}).unwrap();
        let (t, v) = ol.profile();
        assert_eq!(v, &[1.0, 0.0]);
        assert!(t[1] > 0.0);
        // exact average across the end of the arc
        let te = t[1];
        assert!((ol.average(te - 0.25e-3, te + 0.75e-3) - 0.25).abs() < 1e-9);
    }

    #[test]
    fn invalid_settings_are_named() {
        let proc = process(0.1, 0.5, ProcessKind::Constant);
        let mut p = params(OpenLoopKind::ExpectedControl, &proc, 0);
        assert_eq!(
            OpenLoop::new(&p, &|_, _| {}).unwrap_err().name,
            "mc_samples"
        );
        p.samples = 10;
        p.start = (1.0, 0.0);
        assert_eq!(
            OpenLoop::new(&p, &|_, _| {}).unwrap_err().name,
            "start_position"
        );
        p.start = (f64::NAN, 0.0);
        assert_eq!(
            OpenLoop::new(&p, &|_, _| {}).unwrap_err().name,
            "start_position"
        );
    }
}
