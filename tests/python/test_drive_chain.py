"""The drive chain closed through fmpy (docs/design.md section 10): the
plant's dead time, lag, sensor noise and encoder between the two FMUs, the
controller reading the plant's measured_position and measured_velocity
(master.py) and told the chain. The true state (the plant's position and
velocity) settles inside 1 mm and 1 mm/s near the time-optimal T* of the
true level (reference.py) and stays there, with few sign changes of u; the
same move with the controller not told the chain misses these bounds; the
controller's estimates track the true state at the instant its output takes
effect; the chain's memory rolls back with the FMU state; and with the
chain parameters at their start values the controller is bit for bit the
controller that was never given them.

The controller is told the support [0.2, 0.4] with minimax_no_overshoot
(nu_hat = 0.2); the plant's level is constant at either end of it. Each
condition runs a half fraction of {boundary layer, bang-bang} x {0.2, 0.4}
x {1 m, 0.2 m} in which every structure meets every level and every
distance, the slowest corner (0.2 m at 0.4) included; a run is a few tenths
of a second. The grid runs on the translational FMI 2.0 build only, to keep
the suite fast: the FMI 3.0 build and the rotational twins (through the
name translation of `Slaves`) are held to it bit for bit on the combined
chain, which is all the grid would check on them.
"""

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import pytest

import reference as ref
from master import closed_loop

H = 1e-3
SUPPORT = dict(nu_min=0.2, nu_max=0.4)
A_MAX = 1.0  # force_max/mass at the start values
BOX = 1e-3  # the box around the target: 1 mm and 1 mm/s
RECORD = ("position_estimate", "velocity_estimate")
ADAPTIVE_RECORD = ("nu_hat", "nu_mean", "nu_std")
STRUCTURES = {
    "boundary_layer": dict(structure="closed_loop_boundary_layer", nu_tilde_offset=0.1),
    "bang_bang": dict(structure="closed_loop_bang_bang"),
}
# (structure, level, distance): every structure meets every level and
# every distance once
RUNS = [
    ("boundary_layer", 0.2, 1.0),
    ("boundary_layer", 0.4, 0.2),
    ("bang_bang", 0.2, 0.2),
    ("bang_bang", 0.4, 1.0),
]

# An encoder of resolution r reads with a uniform error of variance r^2/12.
ENCODER = 1e-5
COMBINED_POSITION_NOISE = math.sqrt(1e-6**2 + 1e-6**2 / 12.0)


@dataclass
class Condition:
    """A chain: what the plant simulates, what the controller is told, and
    the bounds of the loop (settling time / T*, sign changes of u before
    it). `untold_fails`: the loop misses the bounds when the controller is
    not told (an encoder with an exact velocity reading does not need it)."""

    name: str
    plant: dict
    told: dict
    ratio: float
    sign_changes: int = 3
    untold_fails: bool = True

    @property
    def dead_time(self):
        return self.told.get("dead_time", 0.0)


CONDITIONS = [
    Condition("dead_time_10ms", dict(dead_time=0.01), dict(dead_time=0.01), ratio=1.06),
    Condition("lag_50ms", dict(actuator_time_constant=0.05), dict(actuator_time_constant=0.05),
              ratio=1.17),
    Condition("noise", dict(velocity_noise=1e-3, position_noise=1e-6, seed=3),
              dict(velocity_noise=1e-3, position_noise=1e-6), ratio=1.05),
    Condition("encoder_no_velocity", dict(encoder_resolution=ENCODER),
              dict(velocity_input=False, position_noise=ENCODER / math.sqrt(12.0)), ratio=1.05,
              untold_fails=False),
    Condition("combined",
              dict(dead_time=0.01, actuator_time_constant=0.02, velocity_noise=1e-3,
                   position_noise=1e-6, encoder_resolution=1e-6, seed=3),
              dict(dead_time=0.01, actuator_time_constant=0.02, velocity_noise=1e-3,
                   position_noise=COMBINED_POSITION_NOISE), ratio=1.11, sign_changes=5),
]


def t_star(level, distance):
    return ref.rest_to_rest_time(distance, A_MAX, level)


def stop_time(level, distance):
    """Past the loosest bound with 0.3 s to show that the state stays."""
    return round(1.3 * t_star(level, distance) + 0.3, 3)


def drive(controller, plant, condition, structure, level, distance, told=True):
    ctrl = dict(rule="minimax_no_overshoot", target_position=distance, **SUPPORT,
                **STRUCTURES[structure], **(condition.told if told else {}))
    plnt = dict(nu_min=level, nu_max=level, **condition.plant)
    return closed_loop(controller, plant, h=H, stop=stop_time(level, distance), ctrl=ctrl,
                       plnt=plnt, record=RECORD)


@pytest.fixture(scope="module")
def runs(controller, plant):
    """The loops of the translational FMI 2.0 build, each run once."""
    cache = {}

    def get(condition, structure, level, distance, told=True):
        key = (condition.name, structure, level, distance, told)
        if key not in cache:
            cache[key] = drive(controller, plant, condition, structure, level, distance, told)
        return cache[key]

    return get


def settling_time(tr, distance):
    """The first communication point from which the true state stays inside
    the box to the end of the run (None if it is outside at the end)."""
    inside = (np.abs(tr.x1 - distance) <= BOX) & (np.abs(tr.x2) <= BOX)
    if not inside[-1]:
        return None
    outside = np.flatnonzero(~inside)
    return float(tr.t[outside[-1] + 1]) if outside.size else float(tr.t[0])


def misses(tr, condition, level, distance):
    """What the run misses of the condition's bounds (empty: none)."""
    settled = settling_time(tr, distance)
    if settled is None:
        return [f"not inside the box at the end: x1 - p_f = {tr.x1[-1] - distance:.3g} m, "
                f"x2 = {tr.x2[-1]:.3g} m/s"]
    out = []
    ratio = settled / t_star(level, distance)
    if ratio > condition.ratio:
        out.append(f"settles at {ratio:.4f} T* > {condition.ratio} T*")
    changes = tr.sign_changes(until=settled)
    if changes > condition.sign_changes:
        out.append(f"{changes} sign changes of u before settling > {condition.sign_changes}")
    return out


CASES = [pytest.param(c, s, nu, d, id=f"{c.name}-{s}-nu{nu}-{d}m")
         for c in CONDITIONS for s, nu, d in RUNS]


@pytest.mark.parametrize("condition,structure,level,distance", CASES)
def test_told_the_chain_the_true_state_settles_near_t_star(runs, condition, structure, level,
                                                          distance):
    """The condition's bounds; and `reached`, latched to the end, is the
    state the law acts on arriving: up to the dead time before the true
    state settles and at most 10 ms after it (a lag's release steps report
    `reached = false`)."""
    tr = runs(condition, structure, level, distance)
    assert misses(tr, condition, level, distance) == []
    settled = settling_time(tr, distance)
    assert tr.stays
    assert settled - condition.dead_time - 2 * H <= tr.arrival <= settled + 10 * H, (tr.arrival, settled)


# Not told the chain: the shorter moves, where the chain costs the most.
UNTOLD = [pytest.param(c, s, nu, d, id=f"{c.name}-{s}-nu{nu}-{d}m")
          for c in CONDITIONS if c.untold_fails for s, nu, d in RUNS if d < 1.0]


@pytest.mark.parametrize("condition,structure,level,distance", UNTOLD)
def test_not_told_the_chain_the_loop_misses_the_bounds(runs, condition, structure, level,
                                                       distance):
    """The same plant, the controller's chain parameters at their start
    values: the bounds above are not met, so they measure the compensation."""
    tr = runs(condition, structure, level, distance, told=False)
    assert misses(tr, condition, level, distance) != []


def tracking_errors(tr, dead_time):
    """The estimates at t against the true state at t + dead_time (the
    instant the output takes effect), over the points where both exist."""
    k = round(dead_time / H)
    assert abs(k * H - dead_time) < 1e-12, "the dead time is a whole number of steps here"
    n = len(tr.t) - k
    e1 = tr.outputs["position_estimate"][:n] - tr.x1[k:]
    e2 = tr.outputs["velocity_estimate"][:n] - tr.x2[k:]
    return tr.t[:n], e1, e2


@pytest.mark.parametrize("condition,structure,level,distance", CASES)
def test_the_estimates_track_the_true_state_when_the_output_acts(runs, condition, structure,
                                                                 level, distance):
    """During the move (up to the settling time) within 0.5 mm and 20 mm/s
    in every condition. With exact readings and a dead time d, the
    prediction is open loop over d and errs only by the level it has not
    learnt yet: at most a_max (nu_max - nu_min) d in velocity and half that
    times d in position, over the whole run."""
    tr = runs(condition, structure, level, distance)
    t, e1, e2 = tracking_errors(tr, condition.dead_time)
    move = t <= settling_time(tr, distance)
    assert np.abs(e1[move]).max() <= 5e-4, np.abs(e1[move]).max()
    assert np.abs(e2[move]).max() <= 2e-2, np.abs(e2[move]).max()
    if condition.name == "dead_time_10ms":
        d, dnu = condition.dead_time, SUPPORT["nu_max"] - SUPPORT["nu_min"]
        assert np.abs(e2).max() <= 1.05 * A_MAX * dnu * d, np.abs(e2).max()
        assert np.abs(e1).max() <= 1.05 * A_MAX * dnu * d * d / 2.0, np.abs(e1).max()
        if level == SUPPORT["nu_min"]:  # the estimate is the true level: exact
            assert np.abs(e1).max() <= 1e-12 and np.abs(e2).max() <= 1e-12


def test_without_a_velocity_sensor_the_velocity_input_is_ignored(runs, controller, plant):
    """velocity_input = false: a velocity reading of 1 m/s of noise on the
    controller's velocity input gives the encoder-only loop bit for bit."""
    encoder = next(c for c in CONDITIONS if c.name == "encoder_no_velocity")
    noisy = dataclasses.replace(encoder, plant=dict(encoder.plant, velocity_noise=1.0, seed=5))
    case = ("bang_bang", 0.4, 1.0)
    plain, other = runs(encoder, *case), drive(controller, plant, noisy, *case)
    for name in ("x1", "x2", "u", "switches"):
        assert np.array_equal(getattr(plain, name), getattr(other, name)), name
    for name in RECORD:
        assert np.array_equal(plain.outputs[name], other.outputs[name]), name


IDEAL = dict(dead_time=0.0, actuator_time_constant=0.0, position_noise=0.0, velocity_noise=0.0,
             velocity_input=True)


@pytest.mark.parametrize("structure", list(STRUCTURES))
def test_the_chain_parameters_at_their_start_values_change_nothing(builds, structure):
    """The ideal chain set explicitly and not set at all: the same loop bit
    for bit (FMI 2.0 and 3.0), and the estimates are the readings."""
    controller, plant = builds
    common = dict(rule="minimax_no_overshoot", target_position=1.0, **SUPPORT,
                  **STRUCTURES[structure])
    setup = dict(h=H, stop=2.6, plnt=dict(nu_min=0.3, nu_max=0.3), record=RECORD)
    plain = closed_loop(controller, plant, ctrl=common, **setup)
    ideal = closed_loop(controller, plant, ctrl=dict(common, **IDEAL), **setup)
    for name in ("x1", "x2", "u", "region", "reached", "switches"):
        assert np.array_equal(getattr(plain, name), getattr(ideal, name)), name
    for name in RECORD:
        assert np.array_equal(plain.outputs[name], ideal.outputs[name]), name
    assert np.array_equal(plain.outputs["position_estimate"], plain.x1)
    assert np.array_equal(plain.outputs["velocity_estimate"], plain.x2)
    assert plain.stays and abs(plain.x1[-1] - 1.0) <= BOX


def test_the_fmi3_build_and_the_rotational_twins_run_the_chain_bit_for_bit(
        runs, controller3, plant3, controller_rot, plant_rot):
    """The combined chain on the slowest corner: the FMI 3.0 build and the
    rotational twins (reached by the translational names through `Slaves`,
    `angle_noise` for `position_noise`, `angle_estimate` for
    `position_estimate`) give the translational FMI 2.0 loop bit for bit,
    so the tests above, run on that build alone to keep the suite fast,
    hold for them too."""
    combined = next(c for c in CONDITIONS if c.name == "combined")
    case = (combined, "boundary_layer", 0.4, 0.2)
    base = runs(*case)
    for controller, plant in ((controller3, plant3), (controller_rot, plant_rot)):
        other = drive(controller, plant, *case)
        for name in ("t", "x1", "x2", "u", "region", "reached", "switches"):
            assert np.array_equal(getattr(base, name), getattr(other, name)), (controller.path, name)
        for name in RECORD:
            assert np.array_equal(base.outputs[name], other.outputs[name]), (controller.path, name)


@pytest.mark.parametrize("adaptation", ["none", "posterior"])
def test_the_chain_rolls_back_and_replays_bit_for_bit(controller, plant, adaptation):
    """The commands in flight, the filter and the adaptive estimate's
    evidence are part of the controller's FMU state: the combined chain
    saved in the middle of the move (during the dead time of a switch's
    command), rolled back and replayed, in memory and serialised, gives the
    same loop bit for bit."""
    from master import enumerated, run, start

    combined = next(c for c in CONDITIONS if c.name == "combined")
    ctrl = dict(rule="minimax_no_overshoot", target_position=0.2, adaptation=adaptation,
                **SUPPORT, **STRUCTURES["boundary_layer"], **combined.told)
    plnt = dict(nu_min=0.4, nu_max=0.4, **combined.plant)
    stop = stop_time(0.4, 0.2)
    record = RECORD + (ADAPTIVE_RECORD if adaptation == "posterior" else ())
    probe = closed_loop(controller, plant, h=H, stop=stop, ctrl=ctrl, plnt=plnt)
    # saved 5 ms after u changes sign: the switched command is in flight
    save = round(probe.t[np.flatnonzero(probe.u < 0.0)[0]] + 0.005, 3)
    c = start(controller, "c", stop, enumerated(controller, ctrl))
    p = start(plant, "p", stop, plnt)
    try:
        before = run(controller, plant, c, p, h=H, stop=save, record=record)
        switch = before.t[np.flatnonzero(before.u < 0.0)[0]]
        assert save - combined.dead_time < switch < save, "the switched command in flight"
        saved = [s.getFMUstate() for s in (c, p)]
        blobs = [s.serializeFMUstate(state) for s, state in zip((c, p), saved)]
        first = run(controller, plant, c, p, h=H, t0=save, stop=stop, record=record)
        for s, state in zip((c, p), saved):
            s.setFMUstate(state)
        again = run(controller, plant, c, p, h=H, t0=save, stop=stop, record=record)
        for s, blob in zip((c, p), blobs):
            s.setFMUstate(s.deSerializeFMUstate(blob))
        serialised = run(controller, plant, c, p, h=H, t0=save, stop=stop, record=record)
        for other in (again, serialised):
            for name in ("t", "x1", "x2", "u", "region", "reached", "switches"):
                assert np.array_equal(getattr(first, name), getattr(other, name)), name
            for name in record:
                assert np.array_equal(first.outputs[name], other.outputs[name]), name
        assert settling_time(first, 0.2) is not None
    finally:
        for s in (c, p):
            s.terminate()
            s.freeInstance()


# The adaptive estimate takes noisy readings itself: its likelihood is of the
# velocity readings with velocity_noise (instead of adaptation_noise).
NOISE = CONDITIONS[2]


@pytest.mark.parametrize("structure,level,distance", RUNS)
def test_the_adaptive_estimate_on_noisy_readings(controller, plant, structure, level, distance):
    """Within 1 % of T* (the ideal loop's adaptive estimate: a few hundredths
    of a percent), no overshoot beyond the tolerance, settled to the end."""
    ctrl = dict(rule="minimax_no_overshoot", target_position=distance, adaptation="posterior",
                **SUPPORT, **STRUCTURES[structure], **NOISE.told)
    plnt = dict(nu_min=level, nu_max=level, **NOISE.plant)
    tr = closed_loop(controller, plant, h=H, stop=stop_time(level, distance), ctrl=ctrl,
                     plnt=plnt, record=RECORD)
    settled = settling_time(tr, distance)
    assert settled is not None and settled / t_star(level, distance) <= 1.01
    assert np.max((tr.x1 - distance) * np.sign(distance)) <= BOX


# Behind a dead time and a lag the adaptive estimate models the force that
# reaches the body (delayed and lagged), and learns from the readings. With
# exact readings the chain's law is within a step or two of the physical
# bound T_bound, with the two sign changes of its arcs (+1, -1, +1).
ADAPTIVE_CHAIN = {"lag_50ms": dict(ratio=1.12, sign_changes=2, bound=1.01),
                  "combined": dict(ratio=1.07, sign_changes=6)}
ADAPTIVE_CASES = [pytest.param(c, s, nu, d, id=f"{c.name}-{s}-nu{nu}-{d}m")
                  for c in CONDITIONS if c.name in ADAPTIVE_CHAIN for s, nu, d in RUNS]


@pytest.mark.parametrize("condition,structure,level,distance", ADAPTIVE_CASES)
def test_the_adaptive_estimate_behind_the_chain(runs, controller, plant, condition, structure,
                                                level, distance):
    """The benchmark's bounds for each run (lag 50 ms: 1.12 of T* and 1.01
    of the physical bound; the combined chain: 1.07, at most 6 sign
    changes), no overshoot beyond the tolerance; the posterior mean ends at
    the true level and nu_hat (the lower credible bound) at or below it; no
    slower than the non-adaptive minimax told the same chain, and under
    noise clearly faster at the upper level (with exact readings a body at
    rest under the rising force proves the level to the non-adaptive law
    too, and both reach the bound)."""
    bounds = ADAPTIVE_CHAIN[condition.name]
    ctrl = dict(rule="minimax_no_overshoot", target_position=distance, adaptation="posterior",
                **SUPPORT, **STRUCTURES[structure], **condition.told)
    plnt = dict(nu_min=level, nu_max=level, **condition.plant)
    tr = closed_loop(controller, plant, h=H, stop=stop_time(level, distance), ctrl=ctrl,
                     plnt=plnt, record=RECORD + ADAPTIVE_RECORD)
    settled = settling_time(tr, distance)
    ratio = settled / t_star(level, distance)
    assert ratio <= bounds["ratio"]
    if "bound" in bounds:
        lag, dead = condition.plant.get("actuator_time_constant", 0.0), condition.dead_time
        t_bound = ref.chain_bound_time(distance, A_MAX, level, lag, dead)
        # The box is entered sooner than the target is reached at rest: at
        # its near edge, still moving at the box's speed. Not sooner than
        # the bound to that edge less the time a braking force sheds that
        # speed in.
        edge = ref.chain_bound_time(abs(distance) - BOX, A_MAX, level, lag, dead)
        earliest = edge - BOX / (A_MAX * (1.0 - level))
        assert earliest - H <= settled <= bounds["bound"] * t_bound + 2 * H, (settled, earliest, t_bound)
    assert tr.sign_changes(until=settled) <= bounds["sign_changes"]
    assert np.max((tr.x1 - distance) * np.sign(distance)) <= BOX
    assert abs(tr.outputs["nu_mean"][-1] - level) <= 0.005
    assert tr.outputs["nu_hat"][-1] <= level + 1e-3
    fixed = runs(condition, structure, level, distance)
    fixed_ratio = settling_time(fixed, distance) / t_star(level, distance)
    assert ratio <= fixed_ratio + 1e-3
    if level == 0.4 and "bound" not in bounds:
        assert ratio <= fixed_ratio - 0.005, (ratio, fixed_ratio)

