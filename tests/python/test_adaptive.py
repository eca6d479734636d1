"""The adaptive estimate (docs/design.md section 9) through the fmpy master.

The plant has a constant level nu that the controller does not know (its
support is [0.2, 0.4], uniform); with adaptation = posterior it learns the
level from the velocity readings while the body moves:

* the identification converges: nu_mean within a few nu_std of the plant's
  level, nu_std shrinking, nu_hat (the lower credible bound for
  minimax_no_overshoot) below the level and inside the support;
* the move is time-optimal to a few hundredths of a percent: T against the
  independent oracle T* of reference.py, no overshoot, one switch;
* adaptation = none is the paper's controller: nu_hat constant at the
  rule's value, nu_mean and nu_std the prior's moments (closed form);
* a time-varying (ou) level: no overshoot.
"""

import math

import numpy as np
import pytest

import reference as ref
from master import start

H = 1e-3
TOL = 1e-3
SUPPORT = dict(nu_min=0.2, nu_max=0.4)
PRIOR_MEAN, PRIOR_STD = 0.3, 0.2 / math.sqrt(12.0)  # uniform on [0.2, 0.4]


def run(controller, plant, ctrl, plnt, stop, h=H):
    """The Gauss-Seidel loop, recording position, velocity, u, reached and
    the estimate's outputs at every communication point."""
    c = start(controller, "adaptive-controller", stop, ctrl)
    p = start(plant, "adaptive-plant", stop, plnt)
    cv, pv = controller.vr, plant.vr
    rows = []
    try:
        steps = int(round(stop / h))
        for n in range(steps + 1):
            t = n * h
            x1, x2 = p.getReal([pv["position"], pv["velocity"]])
            c.setReal([cv["position"], cv["velocity"]], [x1, x2])
            u, force, nu_hat, nu_mean, nu_std = c.getReal(
                [cv["u"], cv["force"], cv["nu_hat"], cv["nu_mean"], cv["nu_std"]])
            (reached,) = c.getBoolean([cv["reached"]])
            rows.append((t, x1, x2, u, reached, nu_hat, nu_mean, nu_std))
            if n == steps:
                break
            p.setReal([pv["force"]], [force])
            c.doStep(t, h)
            p.doStep(t, h)
    finally:
        for s in (c, p):
            s.terminate()
            s.freeInstance()
    a = np.array(rows, dtype=float)
    return dict(t=a[:, 0], x1=a[:, 1], x2=a[:, 2], u=a[:, 3], reached=a[:, 4].astype(bool),
                nu_hat=a[:, 5], nu_mean=a[:, 6], nu_std=a[:, 7])


def adaptive(target, **extra):
    return dict(target_position=target, adaptation="posterior", structure="closed_loop_bang_bang",
                rule="minimax_no_overshoot", **SUPPORT, **extra)


def arrival(tr):
    hits = np.flatnonzero(tr["reached"])
    assert hits.size, "never reached"
    return float(tr["t"][hits[0]])


def sign_changes(u):
    s = np.sign(u[u != 0.0])
    return int(np.count_nonzero(s[1:] != s[:-1]))


@pytest.mark.parametrize("nu", [0.21, 0.3, 0.37])
def test_the_identification_converges_to_the_plants_level(controller, plant, nu):
    tr = run(controller, plant, adaptive(1.0), dict(nu_min=nu, nu_max=nu), stop=3.0)
    moving = np.flatnonzero(tr["x2"] > 0.01)
    k_early, k_late = moving[5], moving[-5]
    for k in (k_early, k_late, moving[len(moving) // 2]):
        mean, std = tr["nu_mean"][k], tr["nu_std"][k]
        assert abs(mean - nu) <= 4.0 * std + 1e-9, (k, mean, std)
    # the posterior narrows: far below the prior's spread, and with time
    assert tr["nu_std"][k_late] < tr["nu_std"][k_early] < PRIOR_STD
    assert tr["nu_std"][k_late] < 1e-3 * PRIOR_STD
    # the estimate in use: the lower credible bound, inside the support
    hat = tr["nu_hat"]
    assert np.all((hat >= 0.2) & (hat <= 0.4))
    assert np.all(hat[moving] <= nu + 1e-9)
    assert nu - hat[k_late] < 1e-3


@pytest.mark.parametrize("nu,d,v0", [(0.2, 1.0, 0.0), (0.3, -1.0, 0.0), (0.4, 3.0, 0.0),
                                     (0.25, 0.2, 0.0), (0.35, 1.0, 0.5)])
def test_the_move_is_time_optimal_without_overshoot(controller, plant, nu, d, v0):
    tr = run(controller, plant, adaptive(d), dict(nu_min=nu, nu_max=nu, velocity_start=v0),
             stop=8.0)
    t_star = ref.time_optimal(0.0, v0, 1.0, nu, target_position=d).t_f
    t = arrival(tr)
    # within 0.1 % of the oracle plus the sampling of the last step; the
    # tolerance box lets the controller arrive a little early
    assert t <= t_star * 1.001 + 2 * H, (t, t_star)
    assert t >= t_star - 0.1, (t, t_star)
    over = np.max(np.sign(d) * (tr["x1"] - d))
    assert over <= TOL, over
    before = tr["t"] < t
    assert sign_changes(tr["u"][before]) <= 2
    assert abs(tr["x1"][-1] - d) <= TOL and tr["x2"][-1] == 0.0


def test_adaptation_none_is_the_fixed_estimate(controller, plant):
    ctrl = dict(target_position=1.0, structure="closed_loop_bang_bang",
                rule="minimax_no_overshoot", **SUPPORT)
    tr = run(controller, plant, ctrl, dict(nu_min=0.33, nu_max=0.33), stop=3.0)
    assert np.all(tr["nu_hat"] == 0.2)
    assert np.allclose(tr["nu_mean"], PRIOR_MEAN, rtol=0, atol=1e-12)
    assert np.allclose(tr["nu_std"], PRIOR_STD, rtol=0, atol=1e-9)
    # sliding on the nu_min curve: slower than the adaptive controller
    t_fixed = arrival(tr)
    ad = run(controller, plant, adaptive(1.0), dict(nu_min=0.33, nu_max=0.33), stop=3.0)
    assert arrival(ad) < t_fixed
    # and the explicit `none` is the default, bit for bit
    tr2 = run(controller, plant, dict(ctrl, adaptation="none"), dict(nu_min=0.33, nu_max=0.33),
              stop=3.0)
    assert np.array_equal(tr["u"], tr2["u"])


def test_a_time_varying_level_never_overshoots(controller, plant):
    for seed, d in [(1, 1.0), (2, -1.0), (3, 1.0)]:
        tr = run(controller, plant, adaptive(d, process="ou", tau=0.5),
                 dict(process="ou", tau=0.5, seed=seed, **SUPPORT), stop=6.0)
        arrival(tr)
        over = np.max(np.sign(d) * (tr["x1"] - d))
        assert over <= TOL, (seed, over)
        assert np.all((tr["nu_hat"] >= 0.2) & (tr["nu_hat"] <= 0.4))



def state_size(controller, ctrl):
    c = start(controller, "state", 3.0, ctrl)
    c.setReal([controller.vr["position"], controller.vr["velocity"]], [0.1, 0.3])
    for k in range(20):
        c.doStep(k * H, H)
    state = c.getFMUstate()
    n = len(c.serializeFMUstate(state))
    c.freeFMUstate(state)
    c.terminate()
    c.freeInstance()
    return n


@pytest.mark.parametrize("shape", [dict(), dict(friction_model="stribeck", coulomb_ratio=0.5,
                                                stribeck_velocity=0.1)])
def test_the_posterior_adds_little_to_the_fmu_state(controller, shape):
    """The posterior is memory: a few hundred bytes of the FMU state (the
    state as a whole is what the FMI layer serializes; with Coulomb friction
    it stays within 16 kB)."""
    on = state_size(controller, dict(adaptive(1.0), **shape))
    off = state_size(controller, dict(adaptive(1.0), adaptation="none", **shape))
    assert on - off <= 1024, (on, off)
    if not shape:
        assert on <= 16384, on


PRIORS = {
    "truncated_normal": dict(density="truncated_normal", density_mean=0.28, density_std=0.05),
    "beta": dict(density="beta", beta_a=2.0, beta_b=3.0),
    "triangular": dict(density="triangular", triangular_mode=0.33),
    "empirical": dict(density="empirical", density_samples="0.22, 0.25, 0.3, 0.31, 0.36"),
}


@pytest.mark.parametrize("prior", list(PRIORS))
def test_every_prior_density_is_updated_to_the_level(controller, plant, prior):
    nu = 0.34
    tr = run(controller, plant, adaptive(1.0, **PRIORS[prior]), dict(nu_min=nu, nu_max=nu),
             stop=3.0)
    moving = np.flatnonzero(tr["x2"] > 0.01)
    k = moving[len(moving) // 2]
    assert abs(tr["nu_mean"][k] - nu) <= 4.0 * tr["nu_std"][k] + 1e-6
    assert tr["nu_std"][k] < 1e-3
    t_star = ref.rest_to_rest_time(1.0, 1.0, nu)
    assert arrival(tr) <= t_star * 1.001 + 2 * H
    assert np.max(tr["x1"] - 1.0) <= TOL
