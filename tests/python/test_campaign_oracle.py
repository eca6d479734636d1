"""The campaigns' oracle T* for every friction shape (constant level, rest to
rest), against the closed form where one exists and against the plant FMU
driven open loop with the optimal control the oracle implies: full force
until the switch, full force back until T*, where the body must stand on
the target."""

import pathlib
import sys

import pytest

from master import start
from reference import rest_to_rest_time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "tools" / "python"))

from rtoc_campaign import oracle  # noqa: E402

STRIBECK = {"friction_model": "stribeck", "coulomb_ratio": 0.5,
            "stribeck_velocity": 0.1, "stribeck_exponent": 2.0}
VISCOUS = {"friction_model": "coulomb_viscous", "coulomb_ratio": 0.4, "viscous_k": 2.0}


@pytest.mark.parametrize("nu", [0.0, 0.2, 0.45])
def test_shapes_that_reduce_to_coulomb_give_the_closed_form(nu):
    coulomb = rest_to_rest_time(1.3, 3.0 / 2.0, nu)
    # Stribeck with c = 1 is Coulomb friction; Coulomb + viscous with k = 0
    # is Coulomb friction of level nu c
    stribeck = dict(STRIBECK, coulomb_ratio=1.0)
    assert oracle.rest_to_rest(1.3, 2.0, 3.0, nu, stribeck) == pytest.approx(coulomb, rel=1e-12)
    viscous = dict(VISCOUS, viscous_k=0.0, coulomb_ratio=0.5)
    assert oracle.rest_to_rest(1.3, 2.0, 3.0, 2 * nu, viscous) == pytest.approx(coulomb, rel=1e-12)
    assert oracle.rest_to_rest(1.3, 2.0, 3.0, nu) == pytest.approx(coulomb, rel=1e-14)


def test_more_friction_at_low_speed_takes_longer_to_speed_up_and_less_to_stop():
    # against Coulomb friction of the high-speed level c nu, the Stribeck
    # peak slows the start and speeds the stop; over a long move the time
    # tends to the high-speed level's
    nu = 0.3
    low = rest_to_rest_time(5.0, 1.0, nu * STRIBECK["coulomb_ratio"])
    high = rest_to_rest_time(5.0, 1.0, nu)
    t = oracle.rest_to_rest(5.0, 1.0, 1.0, nu, STRIBECK)
    assert low < t < high
    assert t == pytest.approx(low, rel=0.01)


@pytest.mark.parametrize("shape", [STRIBECK, VISCOUS], ids=["stribeck", "coulomb_viscous"])
@pytest.mark.parametrize("distance", [0.3, 1.0])
def test_the_plant_driven_by_the_oracles_control_stops_on_the_target_at_t_star(
        plant, shape, distance):
    nu, mass, force_max = 0.3, 2.0, 3.0
    t_star = oracle.rest_to_rest(distance, mass, force_max, nu, shape)
    t_switch, _ = oracle.switch_time(distance, mass, force_max, nu, shape)
    p = start(plant, "open loop", t_star + 1.0, dict(
        shape, mass=mass, force_max=force_max, nu_min=nu, nu_max=nu, tolerance=1e-10))
    t, h = 0.0, 1e-3
    for force, until in ((force_max, t_switch), (-force_max, t_star)):
        plant.set(p, force=force)
        while t < until - 1e-15:
            step = min(h, until - t)
            p.doStep(t, step)
            t += step
    x1, x2 = plant.real(p, "position", "velocity")
    assert x1 == pytest.approx(distance, abs=1e-7)
    assert abs(x2) < 1e-7
