"""The plant's drive chain from fmpy, for the FMI 2.0 and the FMI 3.0 build
(docs/design.md sections 1 and 6): the dead time shifts the response, the
sensors' readings have the declared statistics and quantisation and are
reproducible, exact sensors read the true state, and bad values are refused
with a message naming the variable."""

import math

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from conftest import Logged

NU = 0.3
COULOMB = dict(nu_min=NU, nu_max=NU)


def drive(plant, forces, h, reads=("position", "velocity", "measured_position", "measured_velocity"),
          **values):
    """Holds forces[n] over [n h, (n + 1) h]; the outputs `reads` at every
    communication point, after the force of the coming step is set."""
    s = plant.started("chain", stop=len(forces) * h, **values)
    rows = []
    try:
        for n, f in enumerate(list(forces) + [forces[-1]]):
            plant.set(s, force=f)
            rows.append(plant.real(s, *reads))
            if n < len(forces):
                s.doStep(n * h, h)
    finally:
        s.terminate()
        s.freeInstance()
    a = np.array(rows)
    return {k: a[:, i] for i, k in enumerate(reads)}


def cell_forces(cells, per_cell):
    """A force constant on cells of `per_cell` steps: pushes both ways, below
    and above the holding threshold of a level of 0.3."""
    return [0.95 * math.sin(0.9 * j) + 0.1 for j in range(cells) for _ in range(per_cell)]


def test_a_force_step_arrives_after_the_dead_time(builds):
    """u = 0.8 from t = 0 through a dead time of 12.3 ms (inside a step of
    1 ms) against Coulomb friction 0.3: at rest until T_d, then
    x = a (u - nu) (t - T_d)^2 / 2 exactly."""
    _, plant = builds
    h, dead = 1e-3, 0.0123
    out = drive(plant, [0.8] * 200, h, reads=("position", "velocity", "acceleration"),
                dead_time=dead, **COULOMB)
    t = np.arange(201) * h
    s = np.clip(t - dead, 0.0, None)
    assert np.allclose(out["position"], 0.5 * (0.8 - NU) * s**2, rtol=0, atol=1e-14)
    assert np.allclose(out["velocity"], (0.8 - NU) * s, rtol=0, atol=1e-13)
    # the force does not feed through before it arrives
    assert np.all(out["acceleration"][t < dead] == 0.0)
    assert np.allclose(out["acceleration"][t > dead], 0.8 - NU, rtol=0, atol=1e-14)


def test_the_dead_time_shifts_the_response(builds):
    """A dead time of 20 steps is the plant without it, 20 steps later (the
    body at rest before), with stops and reversals on the way."""
    _, plant = builds
    h, k = 1e-3, 20
    forces = cell_forces(40, 10)
    plain = drive(plant, forces, h, **COULOMB)
    delayed = drive(plant, forces, h, dead_time=k * h, **COULOMB)
    for name in ("position", "velocity"):
        assert np.all(delayed[name][: k + 1] == 0.0)
        assert np.allclose(delayed[name][k:], plain[name][: len(plain[name]) - k], rtol=0, atol=1e-12)
    assert np.count_nonzero(np.diff(np.sign(plain["velocity"]))) >= 4, "stops and reversals"


def test_the_dead_time_does_not_depend_on_the_step(builds):
    """The same force signal (constant on 50 ms cells) communicated at 1 ms
    and at 10 ms, through a dead time of 7.3 ms and a lag of 20 ms: the
    same state at the cell boundaries, to the integrator's tolerance."""
    _, plant = builds
    values = dict(COULOMB, dead_time=0.0073, actuator_time_constant=0.02, tolerance=1e-10)
    fine = drive(plant, cell_forces(20, 50), 1e-3, **values)
    coarse = drive(plant, cell_forces(20, 5), 1e-2, **values)
    for name in ("position", "velocity"):
        assert np.allclose(fine[name][::10], coarse[name], rtol=0, atol=1e-8)
    assert np.ptp(coarse["position"]) > 0.01, "it moves"


def test_exact_sensors_read_the_true_state(builds):
    """The start values: measured_position and measured_velocity are the
    position and the velocity, bit for bit."""
    _, plant = builds
    out = drive(plant, cell_forces(20, 10), 1e-3, process=2, tau=0.05)
    assert np.array_equal(out["measured_position"], out["position"])
    assert np.array_equal(out["measured_velocity"], out["velocity"])
    assert np.ptp(out["position"]) > 0.0


def test_the_sensor_noise_has_the_declared_statistics(builds):
    """A body held at rest at 0.3 m, noise of 0.2 mm and 3 mm/s: the
    readings' errors have mean 0, the declared standard deviations, no
    lag-1 autocorrelation and no correlation with each other (each within
    4.5 standard errors); the true state is untouched."""
    _, plant = builds
    n, sx, sv = 5000, 2e-4, 3e-3
    out = drive(plant, [0.0] * (n - 1), 1e-3, position_start=0.3, position_noise=sx,
                velocity_noise=sv, seed=11)
    assert np.all(out["position"] == 0.3) and np.all(out["velocity"] == 0.0)
    ex = out["measured_position"] - 0.3
    ev = out["measured_velocity"]
    for e, sigma in ((ex, sx), (ev, sv)):
        assert abs(e.mean()) < 4.5 * sigma / math.sqrt(n)
        assert abs(e.std(ddof=1) / sigma - 1.0) < 4.5 / math.sqrt(2 * n)
        assert abs(np.corrcoef(e[:-1], e[1:])[0, 1]) < 4.5 / math.sqrt(n)
    assert abs(np.corrcoef(ex, ev)[0, 1]) < 4.5 / math.sqrt(n)


def test_readings_are_reproducible_and_stay_at_a_point(builds):
    """The same seed reads the same values; reading again at a point, or
    after a rollback to an FMU state, reads the same values; another seed
    reads others. The level process is the same realisation with and
    without noise."""
    _, plant = builds
    values = dict(position_noise=1e-3, velocity_noise=1e-2, encoder_resolution=1e-4,
                  process=2, tau=0.05, seed=4, dead_time=0.005)
    reads = ("position", "velocity", "nu", "measured_position", "measured_velocity")
    forces = cell_forces(10, 10)
    a = drive(plant, forces, 1e-3, reads=reads, **values)
    b = drive(plant, forces, 1e-3, reads=reads, **values)
    assert all(np.array_equal(a[k], b[k]) for k in reads)
    exact = drive(plant, forces, 1e-3, reads=reads,
                  **dict(values, position_noise=0.0, velocity_noise=0.0, encoder_resolution=0.0))
    for k in ("position", "velocity", "nu"):
        assert np.array_equal(a[k], exact[k]), k
    other = drive(plant, forces, 1e-3, reads=reads, **dict(values, seed=5))
    assert not np.array_equal(a["measured_velocity"], other["measured_velocity"])
    # at one point, and after a rollback
    s = plant.started("rollback", **values)
    try:
        for n in range(30):
            plant.set(s, force=forces[n])
            s.doStep(n * 1e-3, 1e-3)
        first = plant.real(s, *reads)
        assert plant.real(s, *reads) == first
        state = s.getFMUstate()
        plant.set(s, force=0.9)
        s.doStep(30e-3, 1e-3)
        after = plant.real(s, *reads)
        s.setFMUstate(state)
        assert plant.real(s, *reads) == first
        plant.set(s, force=0.9)
        s.doStep(30e-3, 1e-3)
        assert plant.real(s, *reads) == after
        s.freeFMUstate(state)
    finally:
        s.terminate()
        s.freeInstance()


def test_the_encoder_rounds_to_the_nearest_multiple(builds):
    """A body coasting about a metre, a 1 mm encoder: every reading is a
    multiple of 1 mm within 0.5 mm of the position."""
    _, plant = builds
    r = 1e-3
    out = drive(plant, [0.0] * 2000, 1e-3, velocity_start=0.77, encoder_resolution=r, **COULOMB)
    steps = out["measured_position"] / r
    assert np.allclose(steps, np.round(steps), rtol=0, atol=1e-9)
    assert np.all(np.abs(out["measured_position"] - out["position"]) <= 0.5 * r * (1 + 1e-9))
    assert np.array_equal(out["measured_velocity"], out["velocity"])
    assert len(np.unique(np.round(steps))) > 900


@pytest.mark.parametrize("name,value", [
    ("dead_time", -1e-3), ("dead_time", 1.5), ("dead_time", math.nan), ("dead_time", math.inf),
    ("encoder_resolution", -1e-6), ("encoder_resolution", math.nan),
    ("position_noise", -1.0), ("position_noise", math.inf),
    ("velocity_noise", -1.0), ("velocity_noise", math.nan),
])
def test_bad_values_are_errors_that_name_the_variable(builds, name, value):
    _, plant = builds
    logged = Logged()
    s = plant.new("bad", logging=True, logged=logged)
    try:
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        with pytest.raises(FMICallException) as err:
            plant.set(s, **{name: value})
        assert err.value.status == 3
        errors = "\n".join(m for status, _, m in logged.messages if status >= 3)
        assert f"`{name}`" in errors, errors
        allowed = "[0, 1]" if name == "dead_time" else "[0, inf]"
        assert allowed in errors, errors
    finally:
        s.freeInstance()
