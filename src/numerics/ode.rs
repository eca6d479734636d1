//! Adaptive Dormand–Prince 5(4) integration with dense output and event location.
//!
//! The method is the classic DOPRI5 pair (Dormand & Prince 1980; Hairer,
//! Nørsett & Wanner, *Solving ODEs I*, II.4–II.6): a 7-stage FSAL scheme whose
//! 5th-order solution is propagated (local extrapolation) while the embedded
//! 4th-order one estimates the error. Between the ends of an accepted step the
//! solution is available through Shampine's 4th-order continuous extension
//! ([`DenseStep`]), which is what event location works on: an event is a sign
//! change of a scalar function `g_i(t, y)`, detected on the accepted step (at
//! its ends and at a few interior points of the dense output) and located with
//! Brent's method ([`crate::numerics::root::brent`]) on `g_i(t, y(t))`.
//! The step is then retried so that it ends at the located time, until
//! the crossing is at the end of a step or at the start of one
//! ([`integrate`]): an event usually marks a jump or kink of the
//! right-hand side, across which the dense output of the crossing step is
//! not accurate. The state returned at an event is within the location
//! accuracy of the surface, on either side of it.
//!
//! The state has a fixed small dimension `N` (`[f64; N]`, const generics) so
//! everything stays on the stack; the plant (`N = 2`) and the control oracle
//! use the same code.

use crate::numerics::root::brent;

/// Nodes `c_i` of the Dormand–Prince tableau.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;

const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
/// The 5th-order weights (also the last row of the tableau, FSAL).
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;

/// `b5 − b4`: the error estimate weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Shampine's dense-output coefficients (Hairer's `contd5`).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Step-size controller: safety factor and the bounds of one change.
const SAFETY: f64 = 0.9;
const FAC_MIN: f64 = 0.2;
const FAC_MAX: f64 = 5.0;

/// Tolerances and budgets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options<const N: usize> {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance per component.
    pub atol: [f64; N],
    /// Largest step allowed (`inf` for none).
    pub h_max: f64,
    /// Accepted + rejected steps allowed in one call.
    pub max_steps: usize,
    /// Interior points of each accepted step at which the event functions
    /// are sampled besides the step's ends (catches a pair of sign changes
    /// inside one step, e.g. a velocity that touches zero and comes back).
    pub event_samples: usize,
}

impl<const N: usize> Options<N> {
    /// Relative tolerance `rtol`, absolute tolerances `atol`, no step limit,
    /// 100 000 steps, 2 interior event samples.
    pub fn new(rtol: f64, atol: [f64; N]) -> Self {
        Self {
            rtol,
            atol,
            h_max: f64::INFINITY,
            max_steps: 100_000,
            event_samples: 2,
        }
    }
}

/// Which sign changes of an event function count.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// From `g > 0` to `g <= 0`.
    Falling,
    /// From `g < 0` to `g >= 0`.
    Rising,
    /// Either of the two.
    Either,
}

impl Direction {
    /// `true` when `g` going from `ga` to `gb` is a crossing of this kind.
    /// A start exactly at `0` is never a crossing, so an integration may
    /// begin on the event surface it has just been stopped at.
    #[inline]
    fn crosses(self, ga: f64, gb: f64) -> bool {
        match self {
            Self::Falling => ga > 0.0 && gb <= 0.0,
            Self::Rising => ga < 0.0 && gb >= 0.0,
            Self::Either => (ga > 0.0 && gb <= 0.0) || (ga < 0.0 && gb >= 0.0),
        }
    }
}

/// Why an integration could not be completed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OdeError {
    /// The step size fell below the resolution of `t`.
    StepSizeUnderflow {
        /// Where it happened.
        t: f64,
        /// The step size.
        h: f64,
    },
    /// The step budget [`Options::max_steps`] was spent.
    TooManySteps {
        /// Where it happened.
        t: f64,
    },
    /// The right-hand side or the state became NaN or infinite.
    NotFinite {
        /// Where it happened.
        t: f64,
    },
}

impl std::fmt::Display for OdeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::StepSizeUnderflow { t, h } => {
                write!(f, "step size underflow (h = {h:e}) at t = {t}")
            }
            Self::TooManySteps { t } => write!(f, "step budget exhausted at t = {t}"),
            Self::NotFinite { t } => write!(f, "the solution is not finite at t = {t}"),
        }
    }
}

impl std::error::Error for OdeError {}

/// Where an integration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// At the requested end time.
    End,
    /// At a located event, with its index.
    Event(usize),
}

/// The result of [`integrate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome<const N: usize> {
    /// The time reached (the end time or the event time).
    pub t: f64,
    /// The state there.
    pub y: [f64; N],
    /// Why the integration stopped.
    pub stop: Stop,
    /// The step size proposed for a continuation (pass it back as `h_start`).
    pub h_next: f64,
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
}

/// The continuous extension of one accepted step on `[t0, t0 + h]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseStep<const N: usize> {
    t0: f64,
    h: f64,
    r: [[f64; N]; 5],
}

impl<const N: usize> DenseStep<N> {
    /// The interpolated state at `t` (in the step; 4th order, exact at the ends).
    #[inline]
    pub fn eval(&self, t: f64) -> [f64; N] {
        let th = (t - self.t0) / self.h;
        let th1 = 1.0 - th;
        std::array::from_fn(|i| {
            let r = &self.r;
            r[0][i] + th * (r[1][i] + th1 * (r[2][i] + th * (r[3][i] + th1 * r[4][i])))
        })
    }

    /// Start of the step.
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// End of the step.
    pub fn t1(&self) -> f64 {
        self.t0 + self.h
    }
}

#[inline]
fn axpy<const N: usize>(y: &[f64; N], h: f64, terms: &[(f64, &[f64; N])]) -> [f64; N] {
    std::array::from_fn(|i| y[i] + h * terms.iter().map(|(c, k)| c * k[i]).sum::<f64>())
}

/// The weighted RMS norm used for error control.
#[inline]
fn scaled_norm<const N: usize>(e: &[f64; N], sc: &[f64; N]) -> f64 {
    let s: f64 = (0..N).map(|i| (e[i] / sc[i]).powi(2)).sum();
    (s / N as f64).sqrt()
}

fn all_finite<const N: usize>(y: &[f64; N]) -> bool {
    y.iter().all(|v| v.is_finite())
}

/// One attempted step: the new state, its derivative (FSAL), the error
/// norm and the dense output.
struct Attempt<const N: usize> {
    y1: [f64; N],
    k7: [f64; N],
    err: f64,
    dense: DenseStep<N>,
}

fn attempt<const N: usize, F>(
    f: &mut F,
    t: f64,
    y: &[f64; N],
    k1: &[f64; N],
    h: f64,
    opts: &Options<N>,
) -> Attempt<N>
where
    F: FnMut(f64, &[f64; N]) -> [f64; N],
{
    let k2 = f(t + C2 * h, &axpy(y, h, &[(A21, k1)]));
    let k3 = f(t + C3 * h, &axpy(y, h, &[(A31, k1), (A32, &k2)]));
    let k4 = f(
        t + C4 * h,
        &axpy(y, h, &[(A41, k1), (A42, &k2), (A43, &k3)]),
    );
    let y5 = axpy(y, h, &[(A51, k1), (A52, &k2), (A53, &k3), (A54, &k4)]);
    let k5 = f(t + C5 * h, &y5);
    let y6 = axpy(
        y,
        h,
        &[(A61, k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)],
    );
    let k6 = f(t + h, &y6);
    let y1 = axpy(
        y,
        h,
        &[(A71, k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)],
    );
    let k7 = f(t + h, &y1);
    let e: [f64; N] = std::array::from_fn(|i| {
        h * (E1 * k1[i] + E3 * k3[i] + E4 * k4[i] + E5 * k5[i] + E6 * k6[i] + E7 * k7[i])
    });
    let sc: [f64; N] =
        std::array::from_fn(|i| opts.atol[i] + opts.rtol * y[i].abs().max(y1[i].abs()));
    let err = scaled_norm(&e, &sc);
    let r: [[f64; N]; 5] = {
        let ydiff: [f64; N] = std::array::from_fn(|i| y1[i] - y[i]);
        let bspl: [f64; N] = std::array::from_fn(|i| h * k1[i] - ydiff[i]);
        [
            *y,
            ydiff,
            bspl,
            std::array::from_fn(|i| ydiff[i] - h * k7[i] - bspl[i]),
            std::array::from_fn(|i| {
                h * (D1 * k1[i] + D3 * k3[i] + D4 * k4[i] + D5 * k5[i] + D6 * k6[i] + D7 * k7[i])
            }),
        ]
    };
    Attempt {
        y1,
        k7,
        err,
        dense: DenseStep { t0: t, h, r },
    }
}

/// Hairer's starting step heuristic (HNW I, II.4): one extra evaluation.
fn initial_step<const N: usize, F>(
    f: &mut F,
    t: f64,
    y: &[f64; N],
    k1: &[f64; N],
    span: f64,
    opts: &Options<N>,
) -> f64
where
    F: FnMut(f64, &[f64; N]) -> [f64; N],
{
    let sc: [f64; N] = std::array::from_fn(|i| opts.atol[i] + opts.rtol * y[i].abs());
    let d0 = scaled_norm(y, &sc);
    let d1 = scaled_norm(k1, &sc);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6 * span
    } else {
        0.01 * d0 / d1
    }
    .min(span);
    let y1 = axpy(y, h0, &[(1.0, k1)]);
    let k2 = f(t + h0, &y1);
    let dk: [f64; N] = std::array::from_fn(|i| k2[i] - k1[i]);
    let d2 = scaled_norm(&dk, &sc) / h0;
    let h1 = if d1.max(d2) <= 1e-15 {
        (1e-6 * span).max(h0 * 1e-3)
    } else {
        (0.01 / d1.max(d2)).powf(0.2)
    };
    (100.0 * h0).min(h1).min(span)
}

/// The first event (by time) that crosses on `[ta, tb]` of the step, if any.
fn locate_first<const N: usize, const M: usize, G>(
    g: &mut G,
    dense: &DenseStep<N>,
    directions: &[Direction; M],
    (ta, ga): (f64, [f64; M]),
    (tb, gb): (f64, [f64; M]),
) -> Option<(usize, f64)>
where
    G: FnMut(f64, &[f64; N]) -> [f64; M],
{
    let mut best: Option<(usize, f64)> = None;
    for i in 0..M {
        if !directions[i].crosses(ga[i], gb[i]) {
            continue;
        }
        let t = locate_one(g, dense, i, directions[i], (ta, ga[i]), (tb, gb[i]));
        if best.is_none_or(|(_, tb_)| t < tb_) {
            best = Some((i, t));
        }
    }
    best
}

/// Brent on `g_i(t, y(t))`, then a guarantee that the returned time is on
/// the far side of the crossing (so a restart there does not see it again).
fn locate_one<const N: usize, const M: usize, G>(
    g: &mut G,
    dense: &DenseStep<N>,
    i: usize,
    dir: Direction,
    (ta, ga): (f64, f64),
    (tb, gb): (f64, f64),
) -> f64
where
    G: FnMut(f64, &[f64; N]) -> [f64; M],
{
    let mut gi = |t: f64| g(t, &dense.eval(t))[i];
    let xtol = f64::EPSILON * (tb - ta);
    let root = brent(&mut gi, ta, tb, xtol, 200).unwrap_or(tb);
    let after = |v: f64| dir.crosses(ga, v);
    if after(gi(root)) {
        return root;
    }
    // Brent's last iterate can sit a few ulps before the crossing: bisect
    // the small remaining bracket towards its far end.
    let mut lo = root;
    let mut hi = (root + 4.0 * (xtol + 2.0 * f64::EPSILON * root.abs())).min(tb);
    if !after(gi(hi)) {
        hi = tb;
    }
    debug_assert!(after(gb));
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if after(gi(mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// Steps towards one event (retries and approach) before the event is
/// taken where the last step located it.
const MAX_EVENT_STEPS: usize = 16;

/// Integrates `y' = f(t, y)` from `(t0, y0)` to `t1 > t0`, stopping early
/// at the first crossing of an event function `g(t, y)[i]` in its
/// `directions[i]`.
///
/// `h_start <= 0` lets the integrator choose its first step; otherwise it is
/// the first trial step (e.g. [`Outcome::h_next`] of the previous call).
/// The last step is shortened to land on `t1` exactly.
///
/// An event is not taken on the dense output of the step that found it:
/// that step is retried from its start with the length that ends at the
/// located time, until a step ends at the crossing (within `1e-12` of the
/// step, the event is on its far side) or finds it at its very start (the
/// approach from the near side converged; a retry that stops short is
/// followed by steps of doubling length). Events usually mark a jump or
/// a kink of the right-hand side, and the stages of a step across it
/// straddle the jump, so that step's dense output is only first-order
/// accurate near the crossing; each retry straddles less (the located
/// time converges quadratically), and the final step sees only the smooth
/// side, so the state and the time of the event are as accurate as any
/// other step.
#[allow(clippy::too_many_arguments)]
pub fn integrate<const N: usize, const M: usize, F, G>(
    mut f: F,
    mut g: G,
    directions: [Direction; M],
    t0: f64,
    y0: [f64; N],
    t1: f64,
    h_start: f64,
    opts: &Options<N>,
) -> Result<Outcome<N>, OdeError>
where
    F: FnMut(f64, &[f64; N]) -> [f64; N],
    G: FnMut(f64, &[f64; N]) -> [f64; M],
{
    let span = t1 - t0;
    let mut out = Outcome {
        t: t0,
        y: y0,
        stop: Stop::End,
        h_next: h_start,
        accepted: 0,
        rejected: 0,
    };
    if span.is_nan() || span <= 0.0 {
        return Ok(out);
    }
    let mut k1 = f(t0, &y0);
    if !all_finite(&k1) || !all_finite(&y0) {
        return Err(OdeError::NotFinite { t: t0 });
    }
    let mut h = if h_start > 0.0 {
        h_start
    } else {
        initial_step(&mut f, t0, &y0, &k1, span, opts)
    }
    .min(opts.h_max);
    let (mut t, mut y) = (t0, y0);
    let mut g_prev = g(t, &y);
    // A crossing is known to happen before `bracket`; `retry` is the length
    // of the next step (ending at the located crossing); `h` keeps the
    // step size for after the event.
    let mut bracket: Option<f64> = None;
    let mut retry: Option<f64> = None;
    let mut event_steps = 0;
    loop {
        if out.accepted + out.rejected >= opts.max_steps {
            return Err(OdeError::TooManySteps { t });
        }
        if bracket.is_some_and(|b| b <= t) {
            // the crossing was an artefact of a dense output
            bracket = None;
            retry = None;
        }
        let cap = bracket.unwrap_or(t1).min(t1);
        let (h_try, t_new) = match retry {
            Some(len) => (len, t + len),
            None if t + 1.01 * h >= cap => (cap - t, cap),
            None => (h, t + h),
        };
        let last = t_new == t1;
        if h_try <= 4.0 * f64::EPSILON * t.abs() {
            if last {
                // The remaining span is below the resolution of `t`.
                out.t = t1;
                out.y = y;
                out.h_next = h;
                return Ok(out);
            }
            return Err(OdeError::StepSizeUnderflow { t, h: h_try });
        }
        let a = attempt(&mut f, t, &y, &k1, h_try, opts);
        if !a.err.is_finite() || !all_finite(&a.y1) {
            // Treat like a failed step: shrink hard, give up only on underflow.
            out.rejected += 1;
            retry = None;
            h = h_try * FAC_MIN;
            if h <= 4.0 * f64::EPSILON * t.abs().max(f64::MIN_POSITIVE) {
                return Err(OdeError::NotFinite { t });
            }
            continue;
        }
        let fac = if a.err == 0.0 {
            FAC_MAX
        } else {
            (SAFETY * a.err.powf(-0.2)).clamp(FAC_MIN, FAC_MAX)
        };
        if a.err > 1.0 {
            out.rejected += 1;
            retry = None;
            h = h_try * fac.min(1.0);
            continue;
        }
        let h_grow = (h_try * fac).min(opts.h_max);
        if M > 0 {
            let hit = scan_events(
                &mut g,
                &a.dense,
                &directions,
                (t, g_prev),
                t_new,
                &a.y1,
                opts,
            );
            if let Some((i, te)) = hit {
                event_steps += 1;
                let tol = 1e-12 * h_try + 4.0 * f64::EPSILON * t_new.abs();
                let at_end = te >= t_new - tol;
                if at_end || te - t <= tol || event_steps >= MAX_EVENT_STEPS {
                    out.accepted += 1;
                    out.t = if at_end { t_new } else { te };
                    out.y = if at_end { a.y1 } else { a.dense.eval(te) };
                    out.stop = Stop::Event(i);
                    out.h_next = if bracket.is_none() { h_grow } else { h };
                    return Ok(out);
                }
                // Retry from `t`, ending at the located crossing.
                out.rejected += 1;
                if bracket.is_none() {
                    h = h_grow;
                }
                bracket = Some(t_new);
                retry = Some(te - t);
                continue;
            }
            g_prev = g(t_new, &a.y1);
        }
        out.accepted += 1;
        retry = match (bracket, retry) {
            // A retry that stopped short of the crossing: the location was
            // low. Approach with doubling steps (a step that reaches far
            // past the crossing would locate it poorly again).
            (Some(b), Some(_)) => Some((2.0 * h_try).min(b - t_new)),
            (Some(_), None) => None,
            (None, _) => {
                h = h_grow;
                None
            }
        };
        t = t_new;
        y = a.y1;
        k1 = a.k7;
        if last {
            out.t = t1;
            out.y = y;
            out.h_next = h;
            return Ok(out);
        }
    }
}

/// Samples the event functions at the interior points and the end of an
/// accepted step and locates the first crossing.
fn scan_events<const N: usize, const M: usize, G>(
    g: &mut G,
    dense: &DenseStep<N>,
    directions: &[Direction; M],
    start: (f64, [f64; M]),
    t_end: f64,
    y_end: &[f64; N],
    opts: &Options<N>,
) -> Option<(usize, f64)>
where
    G: FnMut(f64, &[f64; N]) -> [f64; M],
{
    let n = opts.event_samples + 1;
    let mut prev = start;
    for j in 1..=n {
        let tj = if j == n {
            t_end
        } else {
            start.0 + (t_end - start.0) * (j as f64 / n as f64)
        };
        let gj = if j == n {
            g(tj, y_end)
        } else {
            g(tj, &dense.eval(tj))
        };
        if let Some(hit) = locate_first(g, dense, directions, prev, (tj, gj)) {
            return Some(hit);
        }
        prev = (tj, gj);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts2(rtol: f64) -> Options<2> {
        Options::new(rtol, [rtol, rtol])
    }

    #[test]
    fn harmonic_oscillator_to_tolerance() {
        // y'' = −y, y(0) = 1, y'(0) = 0: y = cos t.
        let f = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
        for rtol in [1e-6, 1e-9, 1e-12] {
            let o = integrate(f, |_, _| [], [], 0.0, [1.0, 0.0], 10.0, 0.0, &opts2(rtol)).unwrap();
            assert_eq!(o.t, 10.0);
            assert_eq!(o.stop, Stop::End);
            let err = (o.y[0] - 10f64.cos()).abs() + (o.y[1] + 10f64.sin()).abs();
            assert!(err < 100.0 * rtol, "rtol {rtol}: err {err}");
        }
    }

    #[test]
    fn fifth_order_convergence_on_fixed_steps() {
        // Halving the (forced) step divides the global error by about 2^5.
        let f = |t: f64, y: &[f64; 1]| [y[0] * t.cos()];
        let exact = 2f64.sin().exp();
        let err = |n: usize| {
            let o = Options {
                h_max: 2.0 / n as f64,
                ..Options::new(1.0, [1.0])
            };
            let r = integrate(f, |_, _| [], [], 0.0, [1.0], 2.0, 2.0 / n as f64, &o).unwrap();
            (r.y[0] - exact).abs()
        };
        let ratio = err(20) / err(40);
        assert!(ratio > 20.0 && ratio < 50.0, "ratio {ratio}");
    }

    #[test]
    fn dense_output_is_accurate_inside_steps() {
        let f = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
        // one long step, then compare the interpolant
        let opts = opts2(1e-10);
        let mut ff = f;
        let k1 = ff(0.0, &[1.0, 0.0]);
        let a = attempt(&mut ff, 0.0, &[1.0, 0.0], &k1, 0.05, &opts);
        for j in 0..=10 {
            let t = 0.005 * j as f64;
            let y = a.dense.eval(t);
            assert!((y[0] - t.cos()).abs() < 1e-10, "t={t}");
        }
        assert_eq!(a.dense.eval(0.0), [1.0, 0.0]);
    }

    #[test]
    fn locates_a_falling_event() {
        // Free fall from height 1: y0 = 0 at t = sqrt(2/9.81).
        let f = |_t: f64, y: &[f64; 2]| [y[1], -9.81];
        let o = integrate(
            f,
            |_, y: &[f64; 2]| [y[0]],
            [Direction::Falling],
            0.0,
            [1.0, 0.0],
            5.0,
            0.0,
            &opts2(1e-10),
        )
        .unwrap();
        assert_eq!(o.stop, Stop::Event(0));
        let te = (2.0 / 9.81f64).sqrt();
        assert!((o.t - te).abs() < 1e-13, "{} vs {te}", o.t);
        assert!(o.y[0].abs() < 1e-12);
    }

    #[test]
    fn a_start_on_the_surface_is_not_an_event() {
        // Thrown up from the ground: leaves y = 0 at t = 0, lands at t = 2 v/g.
        let f = |_t: f64, y: &[f64; 2]| [y[1], -10.0];
        let o = integrate(
            f,
            |_, y: &[f64; 2]| [y[0]],
            [Direction::Falling],
            0.0,
            [0.0, 3.0],
            5.0,
            0.0,
            &opts2(1e-10),
        )
        .unwrap();
        assert_eq!(o.stop, Stop::Event(0));
        assert!((o.t - 0.6).abs() < 1e-13);
    }

    #[test]
    fn interior_samples_catch_a_double_crossing() {
        // g = (t − 0.5)² − 0.01 is negative only on (0.4, 0.6); a single
        // step over [0, 1] (h_max = 1) sees g > 0 at both ends.
        let o = Options {
            h_max: 1.0,
            event_samples: 4,
            ..Options::new(1.0, [1.0])
        };
        let r = integrate(
            |_, _: &[f64; 1]| [0.0],
            |t, _| [(t - 0.5).powi(2) - 0.01],
            [Direction::Falling],
            0.0,
            [0.0],
            1.0,
            1.0,
            &o,
        )
        .unwrap();
        assert_eq!(r.stop, Stop::Event(0));
        assert!((r.t - 0.4).abs() < 1e-14, "{}", r.t);
    }

    #[test]
    fn earliest_of_several_events_wins_and_directions_filter() {
        let f = |_t: f64, _y: &[f64; 1]| [1.0];
        let o = integrate(
            f,
            |_, y: &[f64; 1]| [y[0] - 0.7, 0.3 - y[0], y[0] - 0.5],
            [Direction::Rising, Direction::Rising, Direction::Falling],
            0.0,
            [0.0],
            1.0,
            0.0,
            &Options::new(1e-10, [1e-10]),
        )
        .unwrap();
        // event 2 falls never (y increases), event 1 rises never; event 0 at 0.7
        assert_eq!(o.stop, Stop::Event(0));
        assert!((o.t - 0.7).abs() < 1e-14);
    }

    #[test]
    fn the_state_at_an_event_ignores_the_jump_behind_it() {
        // y' = 1 below y = 1 and 50 above: the step that crosses y = 1 has
        // stages on both sides; the event is taken at the end of a retried
        // step that ends there, so time and state are exact (y = t here).
        let f = |_t: f64, y: &[f64; 1]| [if y[0] < 1.0 { 1.0 } else { 50.0 }];
        let o = Options {
            h_max: 0.3,
            ..Options::new(1e-8, [1e-8])
        };
        let r = integrate(
            f,
            |_, y: &[f64; 1]| [y[0] - 1.0],
            [Direction::Rising],
            0.0,
            [0.0],
            2.0,
            0.3,
            &o,
        )
        .unwrap();
        assert_eq!(r.stop, Stop::Event(0));
        // (one retry-less location on the straddling step is off by 3e-8)
        assert!((r.t - 1.0).abs() < 1e-14, "{}", r.t);
        assert!((r.y[0] - r.t).abs() < 1e-13, "{} at {}", r.y[0], r.t);
    }

    #[test]
    fn reports_blow_up() {
        // y' = y², y(0) = 1 blows up at t = 1.
        let r = integrate(
            |_, y: &[f64; 1]| [y[0] * y[0]],
            |_, _| [],
            [],
            0.0,
            [1.0],
            2.0,
            0.0,
            &Options::new(1e-8, [1e-8]),
        );
        assert!(r.is_err(), "{r:?}");
    }
}
