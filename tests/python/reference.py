"""An independent Python reference for the fmpy suite: Coulomb friction with a
constant level, in closed form (docs/design.md sections 1, 2, 4, 5).

Nothing here calls the library; the formulas are derived from the equations
of motion

    x1' = x2,   x2' = a (u - nu sign(x2))   (sliding),
    at rest: stuck while |u| <= s max(nu, 0), else breaks away,

with `a = a_max = force_max / mass`. Along `u = +1` the acceleration is
`a1 = a (1 - nu)` while moving forward and `a2 = a (1 + nu)` while moving
backwards (friction then helps); `u = -1` is the mirror image.

* `time_optimal`: the Theorem 8 oracle (one switch at most), for rest and
  moving starts and rest and moving targets, the lower bound `T*`;
* `plant_step`: the plant over one communication step with the force held,
  exact (piecewise-constant acceleration, stop and breakaway events);
* the switching curves `K+`, `K-` [45]-[46], the three-part curve through a
  moving target [60], the region of a state for a support [21]-[24], and the
  closed-loop laws [47]-[49] and the boundary layer, in continuous time;
* the expected control and the expected switching/arrival times of
  Examples 9-10 for a uniform level.
"""

import math
from dataclasses import dataclass

import numpy as np

# ---------------------------------------------------------------------------
# The oracle (Theorem 8) for Coulomb friction and a constant level.


@dataclass(frozen=True)
class Optimal:
    """`sigma` on [0, t_s), `-sigma` on [t_s, t_f), then 0."""

    sigma: float
    t_s: float
    t_f: float

    def control(self, t):
        if t < self.t_s:
            return self.sigma
        if t < self.t_f:
            return -self.sigma
        return 0.0


def rest_to_rest_time(d, a, nu):
    """T* = 2 sqrt(d / (a (1 - nu^2))) over a distance d > 0 from rest to rest."""
    return 2.0 * math.sqrt(d / (a * (1.0 - nu * nu)))


def _lagged_arc(x, v, f, u, t, a, nu, lag):
    """(x, v, F) after t of a forward slide under u held, the force through
    the lag T_a F' = u - F (Coulomb friction nu, no stop checked)."""
    if lag == 0.0:
        return x + v * t + 0.5 * a * (u - nu) * t * t, v + a * (u - nu) * t, u
    e = math.exp(-t / lag)
    v1 = v + a * ((u - nu) * t + (f - u) * lag * (1.0 - e))
    x1 = x + v * t + a * (0.5 * (u - nu) * t * t + (f - u) * lag * (t - lag * (1.0 - e)))
    return x1, v1, u + (f - u) * e


def _bisect(g, lo, hi, n=200):
    """A root of g on [lo, hi] with g(lo) > 0 >= g(hi), by bisection."""
    for _ in range(n):
        mid = 0.5 * (lo + hi)
        if g(mid) > 0.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def chain_bound_time(d, a, nu, lag, dead_time=0.0):
    """T_bound: the least time of a rest-to-rest move over |d| behind a dead
    time and a first-order lag, at a level nu known in advance (stiction 1):
    the force rises under +1 until it breaks the body away, the first switch
    to -1 at tau1, the release to +1 at tau2 after it, timed so that the force
    is at -nu when the body stops on the target. Found by bisection on the
    two switch times (the release: the end velocity falls with the braking
    time; the first switch: the distance rises with it) over the arcs in
    closed form, independently of the core's oracle."""
    d = abs(d)
    t_break = lag * math.log(1.0 / (1.0 - nu)) if lag > 0.0 else 0.0

    def stop(x, v, f):
        """(distance at the stop, time to it) of braking then releasing."""
        if lag == 0.0:
            t = v / (a * (1.0 + nu))
            return x + 0.5 * v * t, t
        def release(tau):
            x1, v1, f1 = _lagged_arc(x, v, f, -1.0, tau, a, nu, lag)
            sigma = lag * math.log((1.0 - f1) / (1.0 + nu)) if f1 < -nu else 0.0
            x2, v2, _ = _lagged_arc(x1, v1, f1, 1.0, sigma, a, nu, lag)
            return x2, v2, tau + sigma
        # the shortest braking that brings the force down to -nu
        tau_min = lag * math.log((f + 1.0) / (1.0 - nu)) if f > -nu else 0.0
        hi = tau_min + 1.0
        while release(hi)[1] > 0.0:
            hi *= 2.0
        tau = _bisect(lambda t: release(t)[1], tau_min, hi)
        x2, _, t = release(tau)
        return x2, t

    def reach(tau1):
        x1, v1, f1 = _lagged_arc(0.0, 0.0, nu, 1.0, tau1, a, nu, lag)
        return stop(x1, v1, f1)

    hi = 1e-3
    while reach(hi)[0] < d:
        hi *= 2.0
    tau1 = _bisect(lambda t: d - reach(t)[0], 0.0, hi)
    return dead_time + t_break + tau1 + reach(tau1)[1]


def curve(x2, w, a, nu_above, nu_below=None, nu_reverse=None):
    """The switching curve X(x2) through the target (0, w), w >= 0, target frame.

    Part 1 (x2 > w, or x2 >= 0 for a rest target), reached with u = -1 braking
    at a (1 + nu_above); part 2 (0 <= x2 <= w), reached with u = +1 driving at
    a (1 - nu_below); part 3 (x2 < 0), u = +1 stopping the reverse motion at
    a (1 + nu_reverse), through the crossing c = X_part2(0) [60]. For a rest
    target parts 1 and 3 are K- and K+ [45]-[46]."""
    nu_below = nu_above if nu_below is None else nu_below
    nu_reverse = nu_above if nu_reverse is None else nu_reverse
    if x2 > w or (w == 0.0 and x2 >= 0.0):
        return -(x2 * x2 - w * w) / (2.0 * a * (1.0 + nu_above))
    c = -w * w / (2.0 * a * (1.0 - nu_below))
    if x2 >= 0.0:
        return -(w * w - x2 * x2) / (2.0 * a * (1.0 - nu_below))
    return c + x2 * x2 / (2.0 * a * (1.0 + nu_reverse))


def k_plus(x2, a, nu):
    """K+ [45]: states with x2 < 0 brought to the origin by u = +1."""
    return x2 * x2 / (2.0 * a * (1.0 + nu))


def k_minus(x2, a, nu):
    """K- [46]: states with x2 > 0 brought to the origin by u = -1."""
    return -x2 * x2 / (2.0 * a * (1.0 + nu))


def time_optimal(x1, x2, a, nu, target_position=0.0, target_velocity=0.0):
    """Closed-form time-optimal bang-bang control from (x1, x2) to
    (target_position, target_velocity) for a known constant level nu
    (stiction below 1/nu assumed: |u| = 1 always breaks away).

    Derivation (target frame, mirrored so that w >= 0). Left of the curve:
    +1 (first stopping a reverse motion, at a2, over x2^2/(2 a2)) up to a
    peak speed v, then -1 braking from v to w at a2 onto the target:
        -x1' = (v^2 - v0^2)/(2 a1) + (v^2 - w^2)/(2 a2).
    Right of it: -1 (first stopping a forward motion, at a2) driving
    backwards from speed v0 to v at a1, then +1 stopping at a2 at the
    crossing c = -w^2/(2 a1) and driving up to w at a1:
        x1' - c = (v^2 - v0^2)/(2 a1) + v^2/(2 a2)."""
    m = -1.0 if target_velocity < 0.0 else 1.0
    x1, x2, w = m * (x1 - target_position), m * x2, m * target_velocity
    a1, a2 = a * (1.0 - nu), a * (1.0 + nu)
    inv = 1.0 / (2.0 * a1) + 1.0 / (2.0 * a2)
    if x1 == 0.0 and x2 == w:
        return Optimal(0.0, 0.0, 0.0)
    s = x1 - curve(x2, w, a, nu)
    forward_side = x2 > w or (w == 0.0 and x2 >= 0.0)
    if s < 0.0 or (s == 0.0 and not forward_side):
        if x2 < 0.0:
            t0, x1r, v0 = -x2 / a2, x1 - x2 * x2 / (2.0 * a2), 0.0
        else:
            t0, x1r, v0 = 0.0, x1, x2
        v = math.sqrt(max(0.0, (-x1r + v0 * v0 / (2.0 * a1) + w * w / (2.0 * a2)) / inv))
        v = max(v, v0, w)
        t_s = t0 + (v - v0) / a1
        return Optimal(m * 1.0, t_s, t_s + (v - w) / a2)
    if s == 0.0:  # on the braking part: a single arc of -1
        t = (x2 - w) / a2
        return Optimal(-m, t, t)
    if x2 > 0.0:
        t0, x1r, v0 = x2 / a2, x1 + x2 * x2 / (2.0 * a2), 0.0
    else:
        t0, x1r, v0 = 0.0, x1, -x2
    c = -w * w / (2.0 * a1)
    v = max(v0, math.sqrt(max(0.0, (x1r - c + v0 * v0 / (2.0 * a1)) / inv)))
    t_s = t0 + (v - v0) / a1
    return Optimal(-m, t_s, t_s + v / a2 + w / a1)


# ---------------------------------------------------------------------------
# The plant over one step, exact.


def plant_step(x, v, u, h, a, nu, stiction=1.0):
    """State after h under a held normalised force u (Coulomb friction, level nu)."""
    hold = stiction * max(nu, 0.0)
    left = h
    for _ in range(4):  # at most: stop, break away, no further event
        if left <= 0.0:
            break
        if v == 0.0:
            if abs(u) <= hold:
                return x, 0.0
            direction = math.copysign(1.0, u)
        else:
            direction = math.copysign(1.0, v)
        acc = a * (u - nu * direction)
        if v != 0.0 and acc * v < 0.0:
            t_stop = -v / acc
            if t_stop < left:
                x, v, left = x + v * t_stop + 0.5 * acc * t_stop * t_stop, 0.0, left - t_stop
                continue
        return x + v * left + 0.5 * acc * left * left, v + acc * left
    return x, v


def simulate_plant(forces, h, a, nu, x0=0.0, v0=0.0, stiction=1.0, force_max=1.0):
    """Positions and velocities at the communication points under held forces."""
    xs, vs = [x0], [v0]
    x, v = x0, v0
    for f in forces:
        x, v = plant_step(x, v, f / force_max, h, a, nu, stiction)
        xs.append(x)
        vs.append(v)
    return np.array(xs), np.array(vs)


# ---------------------------------------------------------------------------
# The closed-loop laws in continuous time (no sampling), Coulomb friction.


def region(x1, x2, a, nu_min, nu_max, target_position=0.0, target_velocity=0.0):
    """-2 = R-, -1 = Q-, 1 = Q+, 2 = R+ for a support [nu_min, nu_max] [21]-[24]
    (the target itself, code 0, is decided by the tolerances)."""
    m = -1.0 if target_velocity < 0.0 else 1.0
    y1, y2, w = m * (x1 - target_position), m * x2, m * target_velocity
    ends = [curve(y2, w, a, nu) for nu in (nu_min, nu_max)]
    if y1 < min(ends):
        code = 2
    elif y1 > max(ends):
        code = -2
    else:
        forward = y2 > w or (w == 0.0 and y2 >= 0.0)
        code = -1 if forward else 1
    return int(m * code)


def bang_bang(x1, x2, a, nu_hat, target_position=0.0):
    """Example 11 [47] for a rest target: +1 left of the nu_hat curve, -1 right."""
    y = x1 - target_position
    s = y - curve(x2, 0.0, a, nu_hat)
    if s < 0.0:
        return 1.0
    if s > 0.0:
        return -1.0
    return 0.0 if (y == 0.0 and x2 == 0.0) else (-1.0 if x2 > 0.0 else 1.0)


def banded(x1, x2, a, nu_hat, offset, layer, target_position=0.0):
    """Example 12 [48]-[49] (layer=False) or the boundary layer (layer=True)
    for a rest target: inside the band between the nu_hat (inner) and
    nu_hat - offset (outer) curves; Example 11 outside it."""
    y = x1 - target_position
    inner = curve(x2, 0.0, a, nu_hat)
    outer = curve(x2, 0.0, a, nu_hat - offset)
    lo, hi = min(inner, outer), max(inner, outer)
    if not (lo <= y <= hi) or lo == hi:
        return bang_bang(x1, x2, a, nu_hat, target_position)
    if layer:
        return 1.0 - 2.0 * (y - lo) / (hi - lo)
    sigma = -1.0 if x2 > 0.0 else 1.0
    return sigma * (1.0 - offset * (y - inner) / (outer - inner))


# ---------------------------------------------------------------------------
# Examples 9 and 10 for a uniform level, rest to rest over d > 0 (sigma = +1).


def switch_time(d, a, nu):
    """t_s = w / a1 = sqrt(d (1 + nu) / (a (1 - nu)))."""
    return math.sqrt(d * (1.0 + nu) / (a * (1.0 - nu)))


def uniform_cdf(nu, lo, hi):
    return min(1.0, max(0.0, (nu - lo) / (hi - lo)))


def prob_switched(t, d, a, lo, hi):
    """P(t_s <= t): t_s rises with nu, t_s(nu) = t at nu = (r - 1)/(r + 1), r = a t^2/d."""
    r = a * t * t / d
    return uniform_cdf((r - 1.0) / (r + 1.0), lo, hi)


def prob_arrived(t, d, a, lo, hi):
    """P(t_f <= t) for a support inside [0, 1): t_f = 2 sqrt(d/(a(1 - nu^2)))
    rises with nu >= 0, t_f(nu) = t at nu = sqrt(1 - 4 d/(a t^2))."""
    assert lo >= 0.0
    q = 1.0 - 4.0 * d / (a * t * t) if t > 0.0 else -1.0
    if q < 0.0:
        return 0.0
    return uniform_cdf(math.sqrt(q), lo, hi)


def expected_control(t, d, a, lo, hi):
    """E[U_o(t)] = 1 - 2 P(t_s <= t) + P(t_f <= t) (U_o = +1, -1, then 0)."""
    return 1.0 - 2.0 * prob_switched(t, d, a, lo, hi) + prob_arrived(t, d, a, lo, hi)


def expected_times(d, a, lo, hi, n=20001):
    """E[t_s], E[t_f] for a uniform level by Simpson quadrature of the closed forms."""
    nu = np.linspace(lo, hi, n)
    wts = np.ones(n)
    wts[1:-1:2], wts[2:-1:2] = 4.0, 2.0
    wts /= wts.sum()
    ts = np.sqrt(d * (1.0 + nu) / (a * (1.0 - nu)))
    tf = 2.0 * np.sqrt(d / (a * (1.0 - nu * nu)))
    return float(wts @ ts), float(wts @ tf)
