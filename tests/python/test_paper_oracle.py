"""The Theorem 8 oracle of reference.py (the lower bound of every scenario),
checked on its own and against the controller FMU's oracle.

* The closed form drives the exact reference plant onto the target.
* Rest to rest it is T* = 2 sqrt(d / (a (1 - nu^2))) (docs/design.md section 2).
* With nu_min == nu_max and one realisation, the open-loop structure of the
  controller logs E[t_s] and E[t_f] of its own oracle: they are t_s, t_f of
  the closed form.
"""

import math
import re

import pytest

import reference as ref
from conftest import Logged
from master import enumerated

# (x0, v0, target_position, target_velocity, nu, a_max): rest and moving
# starts, rest and moving targets, both directions, starts that must overshoot
# or back up first.
CASES = [
    (0.0, 0.0, 1.0, 0.0, 0.2, 1.0),
    (0.0, 0.0, -2.0, 0.0, 0.3, 1.5),
    (0.0, 0.5, 1.0, 0.0, 0.2, 1.0),
    (0.0, -0.5, 1.0, 0.0, 0.2, 1.0),
    (0.0, 2.0, 1.0, 0.0, 0.2, 1.0),
    (3.0, 0.7, 0.0, 0.0, 0.45, 2.0),
    (0.0, 0.0, 1.0, 0.3, 0.2, 1.0),
    (0.0, 0.0, 1.0, 1.5, 0.2, 1.0),
    (2.0, 0.0, 1.0, 0.3, 0.2, 1.0),
    (0.0, 0.0, -1.0, -0.3, 0.25, 1.0),
    (0.0, 1.2, 1.0, 0.3, 0.1, 2.0),
    (0.5, -0.4, 0.0, 0.6, 0.35, 1.0),
]


def drive(opt, x0, v0, a, nu, pieces=7):
    """The reference plant under sigma for t_s, then -sigma until t_f (split into
    several held steps: the plant is exact whatever the slicing)."""
    x, v = x0, v0
    for u, duration in ((opt.sigma, opt.t_s), (-opt.sigma, opt.t_f - opt.t_s)):
        for _ in range(pieces):
            x, v = ref.plant_step(x, v, u, duration / pieces, a, nu)
    return x, v


@pytest.mark.parametrize("x0,v0,p,w,nu,a", CASES)
def test_the_closed_form_reaches_the_target(x0, v0, p, w, nu, a):
    opt = ref.time_optimal(x0, v0, a, nu, p, w)
    assert 0.0 <= opt.t_s <= opt.t_f and opt.sigma in (-1.0, 1.0)
    x, v = drive(opt, x0, v0, a, nu)
    assert abs(x - p) < 1e-9 and abs(v - w) < 1e-9, (x, v, opt)


@pytest.mark.parametrize("d", [0.05, 1.0, 7.0])
@pytest.mark.parametrize("nu", [0.0, 0.3, -0.2, 0.8])
def test_rest_to_rest_is_the_published_formula(d, nu):
    a = 1.7
    opt = ref.time_optimal(0.0, 0.0, a, nu, d)
    assert opt.t_f == pytest.approx(ref.rest_to_rest_time(d, a, nu), rel=1e-12)
    a1, a2 = a * (1 - nu), a * (1 + nu)
    w = math.sqrt(2 * d * a1 * a2 / (a1 + a2))
    assert opt.t_s == pytest.approx(w / a1, rel=1e-12)
    assert ref.time_optimal(0.0, 0.0, a, nu, -d).t_f == pytest.approx(opt.t_f, rel=1e-12)


def test_no_other_one_switch_manoeuvre_is_faster():
    """Rest to rest, a control +1 for t1, then -1 until rest, that covers at
    least the distance d takes t1 + t2 >= T*: brute force over t1 (1 ms grid)."""
    a, nu, d = 1.0, 0.3, 1.0
    t_star = ref.rest_to_rest_time(d, a, nu)
    best = math.inf
    for k in range(1, 4000):
        t1 = k * 1e-3
        x, v = ref.plant_step(0.0, 0.0, 1.0, t1, a, nu)
        t2 = v / (a * (1 + nu))  # brake to rest
        x, v = ref.plant_step(x, v, -1.0, t2, a, nu)
        if x >= d:
            best = min(best, t1 + t2)
    assert t_star <= best <= t_star + 2e-3


def fmu_oracle(controller, x0, v0, p, w, nu, a):
    """t_s, t_f of the controller's own oracle, from its open-loop log."""
    logged = Logged()
    s = controller.new("oracle", logging=True, logged=logged)
    s.setDebugLogging(True, [])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    controller.set(s, **enumerated(controller, dict(
        structure="open_loop_expected_switching", mass=1.0, force_max=a,
        nu_min=nu, nu_max=nu, mc_samples=1, start_position=x0, start_velocity=v0,
        target_position=p, target_velocity=w)))
    s.exitInitializationMode()
    s.terminate()
    s.freeInstance()
    text = next(m for m in logged.texts() if "E[t_s]" in m)
    t_s, t_f = (float(x) for x in re.findall(r"= ([-+0-9.eE]+) s", text))
    return t_s, t_f


@pytest.mark.parametrize("x0,v0,p,w,nu,a", CASES)
def test_the_fmu_oracle_agrees_with_the_closed_form(controller, x0, v0, p, w, nu, a):
    opt = ref.time_optimal(x0, v0, a, nu, p, w)
    t_s, t_f = fmu_oracle(controller, x0, v0, p, w, nu, a)
    assert t_f == pytest.approx(opt.t_f, rel=1e-9, abs=1e-12)
    assert t_s == pytest.approx(opt.t_s, rel=1e-9, abs=1e-12)
