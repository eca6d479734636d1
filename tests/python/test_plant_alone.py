"""The plant alone under force steps and ramps against closed forms (docs/design.md
section 1): Coulomb friction with a constant level, stiction, stick-slip
transitions integrated exactly."""

import numpy as np
import pytest
from fmpy import simulate_fmu

import reference as ref
from master import start

MASS, FMAX = 2.0, 3.0
A = FMAX / MASS  # 1.5 m/s2
NU, S = 0.25, 1.2  # level and stiction: the body breaks away once |u| > 0.3
PARAMS = dict(mass=MASS, force_max=FMAX, nu_min=NU, nu_max=NU, stiction=S)


def run(plant, forces, h, **start_values):
    """FMU2Slave: hold forces[n] over [n h, (n + 1) h]; the outputs at every
    communication point (after the input of the coming step is set)."""
    values = dict(PARAMS, **start_values)
    s = start(plant, "alone", len(forces) * h, values)
    names = ["position", "velocity", "acceleration", "friction_force", "nu"]
    rows, stuck = [], []
    try:
        for n, f in enumerate(list(forces) + [forces[-1]]):
            plant.set(s, force=f)
            rows.append(plant.real(s, *names))
            stuck.append(s.getBoolean([plant.vr["stuck"]])[0])
            if n < len(forces):
                s.doStep(n * h, h)
    finally:
        s.terminate()
        s.freeInstance()
    a = np.array(rows)
    return {**{k: a[:, i] for i, k in enumerate(names)}, "stuck": np.array(stuck)}


def test_sliding_from_rest_under_a_force_step(plant):
    """simulate_fmu with an input signal: 0 N, then u = 0.8 from t = 0.5 s:
    x = a (u - nu) (t - 0.5)^2 / 2."""
    u = 0.8
    signal = np.array([(0.0, 0.0), (0.5, 0.0), (0.5, u * FMAX), (2.0, u * FMAX)],
                      dtype=[("time", np.double), ("force", np.double)])
    res = simulate_fmu(plant.path, start_values=dict(PARAMS), input=signal, stop_time=2.0,
                       output_interval=0.01, output=["position", "velocity", "stuck"])
    t = res["time"]
    moving = np.clip(t - 0.5, 0.0, None)
    assert np.allclose(res["position"], 0.5 * A * (u - NU) * moving**2, rtol=1e-9, atol=1e-12)
    assert np.allclose(res["velocity"], A * (u - NU) * moving, rtol=1e-9, atol=1e-12)
    assert np.all(res["stuck"][t < 0.5]) and not np.any(res["stuck"][t > 0.5 + 1e-9])


def test_stuck_below_the_breakaway_force(plant):
    """nu < |u| = 0.28 < s nu = 0.3: held by stiction, position unchanged, the
    friction force is the static reaction; at 0.31 it breaks away and slides
    with the sliding level nu, not s nu."""
    h = 0.01
    forces = [0.28 * FMAX] * 100 + [-0.29 * FMAX] * 50 + [0.31 * FMAX] * 100
    out = run(plant, forces, h, position_start=0.7)
    # outputs at n reflect the force of step n (set before they are read)
    assert np.all(out["position"][:151] == 0.7) and np.all(out["velocity"][:151] == 0.0)
    assert np.all(out["stuck"][:150]) and np.all(out["acceleration"][:150] == 0.0)
    # the static reaction balances the force (friction_force = -force while stuck)
    assert np.allclose(np.abs(out["friction_force"][:150]), np.abs(forces[:150]))
    t = np.arange(101) * h
    slide = A * (0.31 - NU)
    assert np.allclose(out["position"][150:], 0.7 + 0.5 * slide * t**2, rtol=1e-9)
    assert np.allclose(out["acceleration"][151:], slide, rtol=1e-12)
    assert np.allclose(np.abs(out["friction_force"][151:]), NU * FMAX, rtol=1e-12)
    assert not np.any(out["stuck"][151:])


def test_the_friction_force_opposes_the_motion_as_described(plant):
    h = 0.01
    forces = [0.28 * FMAX] * 10 + [0.6 * FMAX] * 10 + [-0.6 * FMAX] * 80
    out = run(plant, forces, h, velocity_start=0.0)
    applied = np.array(forces + forces[-1:])
    # force on the body = applied + friction_force
    assert np.allclose(MASS * out["acceleration"], applied + out["friction_force"], atol=1e-12)
    moving = out["velocity"] != 0.0
    assert np.all(np.sign(out["friction_force"][moving]) == -np.sign(out["velocity"][moving]))


def test_coasting_to_rest(plant):
    """u = 0 from v0 = 1.2: decelerates at a nu, stops at v0/(a nu) = 3.2 s
    after v0^2/(2 a nu) = 1.92 m, then stays at rest (no creep, no chatter)."""
    h, v0 = 0.01, 1.2
    out = run(plant, [0.0] * 500, h, velocity_start=v0)
    t = np.arange(501) * h
    tc = np.minimum(t, v0 / (A * NU))
    assert np.allclose(out["position"], v0 * tc - 0.5 * A * NU * tc**2, rtol=1e-9, atol=1e-12)
    assert np.allclose(out["velocity"], v0 - A * NU * tc, rtol=1e-9, atol=1e-12)
    after = t > 3.2 + 1e-9
    assert np.all(out["velocity"][after] == 0.0) and np.all(out["stuck"][after])
    assert np.ptp(out["position"][after]) == 0.0
    assert out["position"][-1] == pytest.approx(v0**2 / (2 * A * NU), rel=1e-12)


def test_braking_through_rest_reverses(plant):
    """u = -0.8 from v0 = 1: brakes at a (0.8 + nu) to rest inside a step, then
    |u| > s nu so it breaks away backwards at a (0.8 - nu); exact to 1e-12 with
    the stop inside a communication step."""
    h = 0.01
    forces = [-0.8 * FMAX] * 150
    out = run(plant, forces, h, velocity_start=1.0)
    xs, vs = ref.simulate_plant(forces, h, A, NU, v0=1.0, stiction=S, force_max=FMAX)
    assert np.allclose(out["position"], xs, rtol=0, atol=1e-12)
    assert np.allclose(out["velocity"], vs, rtol=0, atol=1e-12)
    t_stop = 1.0 / (A * (0.8 + NU))
    t = np.arange(151) * h
    back = t > t_stop
    expected = 1.0 / (2 * A * (0.8 + NU)) - 0.5 * A * (0.8 - NU) * (t[back] - t_stop) ** 2
    assert np.allclose(out["position"][back], expected, rtol=1e-9)


def test_a_force_ramp_against_the_staircase_and_the_continuous_closed_form(plant):
    """simulate_fmu holds the ramp's value at each communication point (a
    staircase): the plant matches the exact staircase solution, and the
    continuous ramp u = k t to O(h): stuck until k t = s nu, then
    x2' = a (k t - nu) (a jump from 0 to a (s - 1) nu at breakaway)."""
    k, h, stop = 0.45, 1e-3, 2.0  # u = 0.45 t: breakaway at 2/3 s, between grid points
    signal = np.array([(0.0, 0.0), (stop, k * stop * FMAX)],
                      dtype=[("time", np.double), ("force", np.double)])
    res = simulate_fmu(plant.path, start_values=dict(PARAMS), input=signal, stop_time=stop,
                       output_interval=h, output=["position", "velocity", "force"])
    t = res["time"]
    forces = res["force"][1:]  # recorded after each step: the force held over it
    assert np.allclose(forces, k * t[:-1] * FMAX, rtol=1e-12, atol=1e-12)
    xs, vs = ref.simulate_plant(forces, h, A, NU, stiction=S, force_max=FMAX)
    assert np.allclose(res["position"], xs, rtol=1e-9, atol=1e-12)
    assert np.allclose(res["velocity"], vs, rtol=1e-9, atol=1e-12)
    tb = S * NU / k
    tt = np.clip(t, tb, None)
    v = A * (0.5 * k * (tt**2 - tb**2) - NU * (tt - tb))
    x = A * (k * ((tt**3 - tb**3) / 6 - tb**2 * (tt - tb) / 2) - NU * (tt - tb) ** 2 / 2)
    assert np.max(np.abs(res["velocity"] - v)) <= 2 * A * k * h
    assert np.max(np.abs(res["position"] - x)) <= 2 * A * k * h * stop
    assert np.all(res["position"][t < tb - h] == 0.0)


def test_the_end_state_does_not_depend_on_the_communication_step(plant):
    """A held force across a stop and a breakaway: 1 step of 0.6 s, 60 of 10 ms
    and 600 of 1 ms end in the same state."""
    ends = []
    for n in (1, 60, 600):
        out = run(plant, [-0.5 * FMAX] * n, 0.6 / n, velocity_start=0.4)
        ends.append((out["position"][-1], out["velocity"][-1]))
    x, v = ref.plant_step(0.0, 0.4, -0.5, 0.6, A, NU, S)
    for e in ends:
        assert e == pytest.approx((x, v), rel=1e-10, abs=1e-13)
