"""A load known only to a range (docs/design.md section 11) through the fmpy
master.

The controller is told mass = 1 kg and the support mass_min = 0.9,
mass_max = 1.1; the plant's mass is anywhere in it, its level anywhere in
[0.2, 0.4], and the times are judged against the independent oracle of
reference.py at the plant's true mass and level:

* minimax_no_overshoot over both (no adaptation): never past the target,
  within 1.08 of T*; told the mass alone, a heavier load overshoots;
* adaptation = posterior learns the pair: within 1.01 of T*, never past the
  target, mass_mean within a few mass_std of the plant's mass once the
  body has braked, mass_std far below the support's;
* without adaptation mass_mean and mass_std are the support's (uniform);
  collapsed to the mass (0, the default, or mass_min = mass_max = mass)
  the controller is the one of a known mass, bit for bit;
* the rotational twin runs the same with inertia_min and inertia_max.
"""

import math

import numpy as np
import pytest

import reference as ref
from master import start

H = 1e-3
TOL = 1e-3
SUPPORT = dict(nu_min=0.2, nu_max=0.4)
LOAD = dict(mass=1.0, mass_min=0.9, mass_max=1.1)


def run(controller, plant, ctrl, plnt, stop):
    """The Gauss-Seidel loop: position, velocity, u and the mass outputs at
    every communication point."""
    c = start(controller, "load-controller", stop, ctrl)
    p = start(plant, "load-plant", stop, plnt)
    cv, pv = controller.vr, plant.vr
    rows = []
    try:
        steps = int(round(stop / H))
        for n in range(steps + 1):
            t = n * H
            x1, x2 = p.getReal([pv["position"], pv["velocity"]])
            c.setReal([cv["position"], cv["velocity"]], [x1, x2])
            u, force, mean, std = c.getReal([cv["u"], cv["force"], cv["mass_mean"],
                                             cv["mass_std"]])
            rows.append((t, x1, x2, u, mean, std))
            if n == steps:
                break
            p.setReal([pv["force"]], [force])
            c.doStep(t, H)
            p.doStep(t, H)
    finally:
        for s in (c, p):
            s.terminate()
            s.freeInstance()
    a = np.array(rows, dtype=float)
    return dict(t=a[:, 0], x1=a[:, 1], x2=a[:, 2], u=a[:, 3], mass_mean=a[:, 4],
                mass_std=a[:, 5])


def settle(tr, d):
    """The time from which the state stays inside the tolerances."""
    inside = (np.abs(tr["x1"] - d) <= TOL) & (np.abs(tr["x2"]) <= TOL)
    assert inside[-1], "not settled"
    outside = np.flatnonzero(~inside)
    return float(tr["t"][outside[-1] + 1]) if outside.size else 0.0


def overshoot(tr, d):
    return float(np.max(np.sign(d) * (tr["x1"] - d)))


def ctrl(d, **extra):
    return dict(target_position=d, structure="closed_loop_bang_bang",
                rule="minimax_no_overshoot", **SUPPORT, **extra)


CASES = [(1.1, 0.2, 1.0), (0.9, 0.4, -1.0), (1.1, 0.4, 0.2), (1.0, 0.3, 3.0), (0.95, 0.25, -0.2)]


@pytest.mark.parametrize("mass,nu,d", CASES)
def test_minimax_over_both_never_overshoots(controller, plant, mass, nu, d):
    tr = run(controller, plant, ctrl(d, **LOAD), dict(mass=mass, nu_min=nu, nu_max=nu),
             stop=8.0)
    t_star = ref.rest_to_rest_time(abs(d), 1.0 / mass, nu)
    assert overshoot(tr, d) <= TOL
    assert t_star - H <= settle(tr, d) <= 1.08 * t_star
    # without adaptation the outputs are the support's: uniform on [0.9, 1.1]
    assert np.all(tr["mass_mean"] == pytest.approx(1.0, abs=1e-12))
    assert np.all(tr["mass_std"] == pytest.approx(0.2 / math.sqrt(12.0), abs=1e-12))


@pytest.mark.parametrize("adaptation", ["none", "posterior"])
def test_told_the_mass_only_a_heavier_load_overshoots(controller, plant, adaptation):
    tr = run(controller, plant, ctrl(1.0, mass=1.0, adaptation=adaptation),
             dict(mass=1.1, nu_min=0.2, nu_max=0.2), stop=6.0)
    assert overshoot(tr, 1.0) > 10 * TOL
    assert np.all(tr["mass_mean"] == 1.0) and np.all(tr["mass_std"] == 0.0)


@pytest.mark.parametrize("mass,nu,d", CASES)
def test_the_adaptive_estimate_learns_the_pair(controller, plant, mass, nu, d):
    tr = run(controller, plant, ctrl(d, adaptation="posterior", **LOAD),
             dict(mass=mass, nu_min=nu, nu_max=nu), stop=8.0)
    t_star = ref.rest_to_rest_time(abs(d), 1.0 / mass, nu)
    assert overshoot(tr, d) <= TOL
    t = settle(tr, d)
    assert t_star - H <= t <= 1.01 * t_star, (t, t_star)
    # before any motion: the support's moments; once braked: the mass
    assert tr["mass_mean"][0] == pytest.approx(1.0, rel=1e-3)
    k = int(round(0.98 * t / H))
    mean, std = tr["mass_mean"][k], tr["mass_std"][k]
    assert abs(mean - mass) <= 4.0 * std + 1e-6, (mean, std)
    assert std < 0.01 * 0.2 / math.sqrt(12.0)


def test_a_support_of_one_mass_is_a_known_mass(controller, plant):
    plnt = dict(mass=1.0, nu_min=0.3, nu_max=0.3)
    base = run(controller, plant, ctrl(1.0, adaptation="posterior"), plnt, stop=3.0)
    same = run(controller, plant, ctrl(1.0, adaptation="posterior", mass_min=1.0, mass_max=1.0),
               plnt, stop=3.0)
    assert np.array_equal(base["u"], same["u"])
    assert np.all(base["mass_mean"] == 1.0) and np.all(base["mass_std"] == 0.0)


def test_the_rotational_twin_takes_an_inertia_range(controller_rot, plant_rot):
    # the suite's translational names reach inertia_min and inertia_max
    tr = run(controller_rot, plant_rot, ctrl(1.0, adaptation="posterior", **LOAD),
             dict(mass=1.1, nu_min=0.2, nu_max=0.2), stop=6.0)
    assert overshoot(tr, 1.0) <= TOL
    assert settle(tr, 1.0) <= 1.01 * ref.rest_to_rest_time(1.0, 1.0 / 1.1, 0.2)
    names = {v.name for v in controller_rot.md.modelVariables}
    assert {"inertia_min", "inertia_max", "inertia_mean", "inertia_std"} <= names
    assert controller_rot.names["mass_min"] == "inertia_min"
