"""T*: the time-optimal manoeuvre time of the true friction level.

For a constant level nu the time-optimal control from rest to rest is one
switch of bang-bang (Theorem 8): full force ahead up to a peak speed w, then
full force back until the body stops on the target. Along u = +1 the body
accelerates at a_max (1 - nu f(v)), along u = -1 it brakes at
a_max (1 + nu f(v)) (friction helps), a_max = force_max / mass, so the
distance and the time of each arc are the integrals over the speed

    D(w) = int_0^w v dv / (a_max (1 - nu f(v))) + int_0^w v dv / (a_max (1 + nu f(v)))
    T*   = int_0^w  dv / (a_max (1 - nu f(v))) + int_0^w  dv / (a_max (1 + nu f(v)))

with w the root of D(w) = |distance| (D increases with w). For Coulomb
friction (f = 1 for v > 0) they are closed forms:

    w = sqrt(2 d a1 a2 / (a1 + a2)),   T* = w/a1 + w/a2,   a1 = a_max (1 - nu), a2 = a_max (1 + nu).

For the Stribeck and the Coulomb + viscous shapes the integrals are taken by
composite Gauss-Legendre quadrature (split where f has a kink) and w by
bisection, to about 1e-12 relative. Friction processes that vary in time or
along the guideway, moving starts or targets and actuator lags have no such
formula; the campaign file is refused for them (config.check_oracle).
"""

import math

import numpy as np

SHAPES = ("coulomb", "stribeck", "coulomb_viscous")

# 16-point Gauss-Legendre nodes and weights on [-1, 1]
_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(16)


def shape_f(shape):
    """f(v) for v > 0 of a shape given as a dict (the FMUs' parameter names)."""
    model = shape.get("friction_model", "coulomb")
    if model == "coulomb":
        return lambda v: np.ones_like(v)
    c = float(shape["coulomb_ratio"])
    if model == "stribeck":
        zs, delta = float(shape["stribeck_velocity"]), float(shape["stribeck_exponent"])
        return lambda v: c + (1.0 - c) * np.exp(-((v / zs) ** delta))
    if model == "coulomb_viscous":
        k = float(shape["viscous_k"])
        return lambda v: np.minimum(1.0, c + k * v)
    raise ValueError(f"friction_model = {model!r}: the oracle knows {', '.join(SHAPES)}")


def _breaks(shape, w):
    """Where f is not smooth inside (0, w): the viscous kink (1 - c)/k."""
    if shape.get("friction_model") == "coulomb_viscous":
        k = float(shape["viscous_k"])
        if k > 0.0:
            kink = (1.0 - float(shape["coulomb_ratio"])) / k
            if 0.0 < kink < w:
                return [kink]
    return []


def _integral(g, a, b, panels=64):
    """int_a^b g(v) dv by composite 16-point Gauss-Legendre on equal panels."""
    if b <= a:
        return 0.0
    edges = np.linspace(a, b, panels + 1)
    half = 0.5 * (edges[1:] - edges[:-1])
    mid = 0.5 * (edges[1:] + edges[:-1])
    v = mid[:, None] + half[:, None] * _NODES[None, :]
    return float(np.sum(half[:, None] * _WEIGHTS[None, :] * g(v)))


def _arcs(f, a_max, nu, shape, w, power):
    """int_0^w v^power dv / (a_max (1 -+ nu f(v))), both arcs added."""
    def g(v):
        fv = f(v)
        vp = v**power
        return vp / (a_max * (1.0 - nu * fv)) + vp / (a_max * (1.0 + nu * fv))

    points = [0.0, *_breaks(shape, w), w]
    return sum(_integral(g, lo, hi) for lo, hi in zip(points[:-1], points[1:]))


def peak_speed(distance, a_max, nu, shape, f):
    """w: the root of D(w) = |distance|, by bisection (D increases with w)."""
    d = abs(distance)
    dist = lambda w: _arcs(f, a_max, nu, shape, w, 1)  # noqa: E731
    # frictionless, the peak speed is sqrt(d a_max); friction lowers it on
    # average, so this bracket grows at most a few times
    lo, hi = 0.0, math.sqrt(2.0 * d * a_max)
    while dist(hi) < d:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if dist(mid) < d else (lo, mid)
        if hi - lo <= 1e-15 * hi:
            break
    return 0.5 * (lo + hi)


def rest_to_rest(distance, mass, force_max, nu, shape=None):
    """T* (s) over |distance| from rest to rest, for a constant level nu with
    |nu| < 1 and a friction shape (a dict of the FMUs' parameters:
    friction_model, coulomb_ratio, stribeck_velocity, stribeck_exponent,
    viscous_k; Coulomb when omitted)."""
    d = abs(distance)
    a = force_max / mass
    if not -1.0 < nu < 1.0:
        raise ValueError(f"nu = {nu}: the oracle needs -1 < nu < 1")
    shape = shape or {"friction_model": "coulomb"}
    if shape.get("friction_model", "coulomb") == "coulomb":
        a1, a2 = a * (1.0 - nu), a * (1.0 + nu)
        w = math.sqrt(2.0 * d * a1 * a2 / (a1 + a2))
        return w / a1 + w / a2
    if d == 0.0:
        return 0.0
    f = shape_f(shape)
    return _arcs(f, a, nu, shape, peak_speed(d, a, nu, shape, f), 0)


def switch_time(distance, mass, force_max, nu, shape=None):
    """The switch time of the optimal rest-to-rest control (its accelerating
    arc alone) and the peak speed, for checks against a simulation."""
    a = force_max / mass
    shape = shape or {"friction_model": "coulomb"}
    f = shape_f(shape)
    w = peak_speed(distance, a, nu, shape, f)
    points = [0.0, *_breaks(shape, w), w]
    g = lambda v: 1.0 / (a * (1.0 - nu * f(v)))  # noqa: E731
    return sum(_integral(g, lo, hi) for lo, hi in zip(points[:-1], points[1:])), w


# The parameters the oracles read, with the model descriptions' start values
# where a run does not set them (`engine.spec` sends those along).
PLANT_INPUTS = ("mass", "force_max", "friction_model", "coulomb_ratio", "stribeck_velocity",
                "stribeck_exponent", "viscous_k", "stiction", "actuator_time_constant", "dead_time",
                "position_start")
CONTROLLER_INPUTS = ("target_position",)
SHAPE = ("friction_model", "coulomb_ratio", "stribeck_velocity", "stribeck_exponent", "viscous_k")


def of_run(kind, starts, params, nu, t_bound):
    """`(T*, T_bound)` of one run (NaN where there is none): the oracle's
    T* of its true level `nu` (`rest_to_rest`), and the physical bound of
    the same move behind the plant's dead time and actuator lag
    (`t_bound`: the native module's, `rtoc::control::oracle::chain_bound`;
    T* itself without a lag or dead time). Both engines call this, so
    their columns are one implementation's."""
    if kind != "closed_form" or not math.isfinite(nu):
        return math.nan, math.nan
    plant = {k: params["plant"].get(k, starts["plant"][k]) for k in PLANT_INPUTS}
    target = params["controller"].get("target_position", starts["controller"]["target_position"])
    distance = target - plant["position_start"]
    shape = {k: plant[k] for k in SHAPE}
    t_star = rest_to_rest(distance, plant["mass"], plant["force_max"], nu, shape)
    bound = t_bound(distance, plant["mass"], plant["force_max"], nu,
                    *(plant[k] for k in SHAPE), plant["stiction"],
                    plant["actuator_time_constant"], plant["dead_time"])
    return t_star, bound
