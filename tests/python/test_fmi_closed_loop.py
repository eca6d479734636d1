"""The closed loop through a Gauss-Seidel master in fmpy: plant step, read the
plant's outputs, set the controller's inputs, read its force, set the plant's
input, step the controller."""

import math

import pytest


def closed_loop(controller, plant, h=1e-3, stop=5.0, nu=0.2, **controller_start):
    c = controller.started("controller", stop=stop, **controller_start)
    p = plant.started("plant", stop=stop, nu_min=nu, nu_max=nu)
    rows = []
    n_steps = round(stop / h)
    for n in range(n_steps + 1):
        t = n * h
        x1, x2 = plant.real(p, "position", "velocity")
        controller.set(c, position=x1, velocity=x2)
        (force,) = controller.real(c, "force")
        (reached,) = c.getBoolean([controller.vr["reached"]])
        rows.append((t, x1, x2, force, reached))
        if n == n_steps:
            break
        plant.set(p, force=force)
        c.doStep(t, h)
        p.doStep(t, h)
    for s in (c, p):
        s.terminate()
        s.freeInstance()
    return rows


def time_optimal_rest_to_rest(d, a_max, nu):
    """docs/design.md section 2: T* = w/a1 + w/a2, w = sqrt(2 d a1 a2/(a1 + a2))."""
    a1, a2 = a_max * (1 - nu), a_max * (1 + nu)
    w = math.sqrt(2 * d * a1 * a2 / (a1 + a2))
    return w / a1 + w / a2


def test_a_known_friction_level_gives_time_optimal_arrival(controller, plant):
    rows = closed_loop(controller, plant, nu=0.2, nu_min=0.2, nu_max=0.2)
    arrival = next(t for t, *_, reached in rows if reached)
    t_star = time_optimal_rest_to_rest(1.0, 1.0, 0.2)
    # "reached" means inside the tolerances, which can be a hair before T*.
    assert abs(arrival - t_star) <= 0.02 * t_star, (arrival, t_star)
    t, x1, x2, force, reached = rows[-1]
    assert reached and abs(x1 - 1.0) <= 1e-3 and x2 == 0.0


@pytest.mark.parametrize("h", [1e-3, 2e-3])
def test_the_loop_is_reproducible(controller, plant, h):
    assert closed_loop(controller, plant, h=h, stop=1.0) == closed_loop(controller, plant, h=h, stop=1.0)


def test_the_coupled_pair_rolls_back_and_replays_bit_identically(controller, plant):
    c = controller.started("controller")
    p = plant.started("plant")
    h = 1e-3

    def advance(t0, n):
        out = []
        for k in range(n):
            t = t0 + k * h
            x1, x2 = plant.real(p, "position", "velocity")
            controller.set(c, position=x1, velocity=x2)
            (force,) = controller.real(c, "force")
            plant.set(p, force=force)
            c.doStep(t, h)
            p.doStep(t, h)
            out.append((x1, x2, force))
        return out

    advance(0.0, 500)
    saved = (c.getFMUstate(), p.getFMUstate())
    first = advance(0.5, 1500)
    c.setFMUstate(saved[0])
    p.setFMUstate(saved[1])
    assert advance(0.5, 1500) == first
    c.freeFMUstate(saved[0])
    p.freeFMUstate(saved[1])
    for s in (c, p):
        s.terminate()
        s.freeInstance()


# --- Over both axes: the translational FMUs and the rotational twins -----
#
# The same loop through the suite's master, with the translational names
# the suite uses (a twin's Slaves reach `inertia` by `mass`, `angle` by
# `position`); a_max = force_max/mass is torque_max/inertia on the twins.

MASS, FORCE_MAX = 2.0, 3.0
A_MAX = FORCE_MAX / MASS


@pytest.mark.parametrize("structure,support,slower", [
    ("closed_loop_bang_bang", (0.3, 0.3), 0.01),
    ("closed_loop_continuous", (0.2, 0.4), 0.05),
    ("closed_loop_boundary_layer", (0.2, 0.4), 0.03),
])
def test_each_structure_against_the_oracle_on_both_axes(axis_loop, axes, structure, support, slower):
    import reference as ref

    nu, d = 0.3, 1.0
    mechanics = dict(mass=MASS, force_max=FORCE_MAX)
    tr = axis_loop(ctrl=dict(structure=structure, nu_min=support[0], nu_max=support[1],
                             rule="minimax", target_position=d, **mechanics),
                   plnt=dict(nu_min=nu, nu_max=nu, **mechanics), stop=5.0, after_arrival=0.2)
    t_star = ref.rest_to_rest_time(d, A_MAX, nu)
    assert tr.arrival is not None and tr.stays, axes[0].path
    assert t_star - 2e-3 <= tr.arrival <= (1 + slower) * t_star, (tr.arrival, t_star)
    assert abs(tr.x1[-1] - d) <= 1e-3 and abs(tr.x2[-1]) <= 1e-3


def test_the_twins_give_the_translational_trajectory_bit_for_bit(controller, plant, controller_rot, plant_rot):
    from master import closed_loop

    setup = dict(ctrl=dict(structure="closed_loop_boundary_layer", rule="minimax", mass=MASS,
                           force_max=FORCE_MAX),
                 plnt=dict(nu_min=0.3, nu_max=0.3, mass=MASS, force_max=FORCE_MAX), stop=3.0)
    a = closed_loop(controller, plant, **setup)
    b = closed_loop(controller_rot, plant_rot, **setup)
    for field in ("t", "x1", "x2", "u", "region", "reached", "switches", "nu"):
        assert (getattr(a, field) == getattr(b, field)).all(), field
