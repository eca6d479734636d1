"""Seeded reproducibility and replay (docs/design.md sections 1 and 6): the same seed
gives bit-identical runs, another seed another run; the friction realisation
does not depend on the communication step; FMU states roll the coupled pair
back and replay it bit-identically (in memory and serialised, into fresh
instances too); fmi2Reset and a rerun repeat the first run; the open-loop
profile does not depend on the number of threads."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from master import closed_loop, enumerated, run, start

H = 1e-3
SUPPORT = dict(nu_min=0.1, nu_max=0.5)
CTRL = dict(SUPPORT, rule="bayes", target_position=1.0)
PROCESSES = {
    "ou": dict(SUPPORT, process="ou", tau=0.3),
    "position": dict(SUPPORT, process="position", ell=0.2),
    "constant": dict(SUPPORT, process="constant"),
}
FIELDS = ["t", "x1", "x2", "u", "region", "reached", "switches", "nu"]


def same(a, b):
    return all(np.array_equal(getattr(a, f), getattr(b, f)) for f in FIELDS)


@pytest.mark.parametrize("process", list(PROCESSES))
def test_the_same_seed_gives_the_same_run_and_another_seed_another(controller, plant, process):
    runs = [closed_loop(controller, plant, h=H, stop=2.0, ctrl=CTRL,
                        plnt=dict(PROCESSES[process], seed=seed))
            for seed in (7, 7, 8)]
    assert same(runs[0], runs[1])
    assert not np.array_equal(runs[0].nu, runs[2].nu)
    assert not np.array_equal(runs[0].x1, runs[2].x1)


@pytest.mark.parametrize("process", ["ou", "position"])
def test_the_realisation_does_not_depend_on_the_communication_step(plant, process):
    """The level at common instants, plant alone under the same force: steps
    of 1 ms, of 5 ms, and of varying size; with the position process the
    level depends on where the body is, so it is held at rest (force 0) at
    three positions in turn by restarting from them."""
    def levels(steps, x0=0.0):
        s = start(plant, "steps", 2.0, dict(PROCESSES[process], seed=3, position_start=x0))
        t, out = 0.0, {}
        for h in steps:
            out[round(t, 9)] = plant.real(s, "nu")[0]
            s.doStep(t, h)
            t += h
        out[round(t, 9)] = plant.real(s, "nu")[0]
        s.terminate()
        s.freeInstance()
        return out

    varying = [0.001, 0.004, 0.0025, 0.0025, 0.01] * 40
    for x0 in (0.0, 0.37, -1.2):
        a, b, c = levels([0.001] * 2000, x0), levels([0.005] * 400, x0), levels(varying, x0)
        common = sorted(set(a) & set(b) & set(c))
        assert len(common) > 100
        for t in common:
            assert a[t] == pytest.approx(b[t], abs=1e-12) and a[t] == pytest.approx(c[t], abs=1e-12)
        if process == "ou":
            assert np.ptp([a[t] for t in common]) > 0.05  # it does vary in time


def pair(controller, plant, ctrl, plnt):
    return (start(controller, "c", 3.0, ctrl), start(plant, "p", 3.0, plnt))


def free(*slaves):
    for s in slaves:
        s.terminate()
        s.freeInstance()


LOOPS = {
    "bang_bang_ou": (CTRL, dict(PROCESSES["ou"], seed=5)),
    "boundary_layer_position": (dict(CTRL, structure="closed_loop_boundary_layer",
                                     rule="minimax_no_overshoot"),
                                dict(PROCESSES["position"], seed=6)),
    "adaptive_constant": (dict(CTRL, adaptation="posterior", rule="minimax_no_overshoot"),
                          dict(SUPPORT, seed=7)),
    "adaptive_ou": (dict(CTRL, adaptation="posterior", process="ou", tau=0.3),
                    dict(PROCESSES["ou"], seed=5)),
    "open_loop_ou": (dict(CTRL, structure="open_loop_expected_control", process="ou", tau=0.3,
                          mc_samples=100, seed=2), dict(PROCESSES["ou"], seed=5)),
}


@pytest.mark.parametrize("case", list(LOOPS))
def test_the_master_rolls_the_pair_back_and_replays_it(controller, plant, case):
    ctrl, plnt = LOOPS[case]
    c, p = pair(controller, plant, ctrl, plnt)
    run(controller, plant, c, p, h=H, stop=0.8)
    saved = (c.getFMUstate(), p.getFMUstate())
    blobs = (c.serializeFMUstate(saved[0]), p.serializeFMUstate(saved[1]))
    first = run(controller, plant, c, p, h=H, t0=0.8, stop=2.0)
    # get state, step, restore, step again
    c.setFMUstate(saved[0])
    p.setFMUstate(saved[1])
    assert same(run(controller, plant, c, p, h=H, t0=0.8, stop=2.0), first)
    # serialised, into fresh instances initialised with other parameters
    c2, p2 = pair(controller, plant, dict(target_position=-3.0), dict(nu_min=0.0, nu_max=0.0))
    states = (c2.deSerializeFMUstate(blobs[0]), p2.deSerializeFMUstate(blobs[1]))
    c2.setFMUstate(states[0])
    p2.setFMUstate(states[1])
    assert same(run(controller, plant, c2, p2, h=H, t0=0.8, stop=2.0), first)
    for s, st in zip((c, p, c2, p2), saved + states):
        s.freeFMUstate(st)
    free(c, p, c2, p2)


@pytest.mark.parametrize("case", list(LOOPS))
def test_reset_and_rerun_repeats_the_first_run(controller, plant, case):
    ctrl, plnt = LOOPS[case]
    c, p = pair(controller, plant, ctrl, plnt)
    first = run(controller, plant, c, p, h=H, stop=2.0)
    for slaves, s, values in ((controller, c, ctrl), (plant, p, plnt)):
        s.reset()
        s.setupExperiment(startTime=0.0, stopTime=3.0)
        s.enterInitializationMode()
        slaves.set(s, **enumerated(slaves, values))
        s.exitInitializationMode()
    assert same(run(controller, plant, c, p, h=H, stop=2.0), first)
    free(c, p)


PROFILE = r"""
import json, sys
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
path, values = sys.argv[1], json.loads(sys.argv[2])
md = read_model_description(path)
vr = {v.name: v for v in md.modelVariables}
s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
              modelIdentifier=md.coSimulation.modelIdentifier, instanceName="threads")
s.instantiate()
s.setupExperiment(startTime=0.0)
s.enterInitializationMode()
for name, value in values.items():
    v = vr[name]
    if v.type == "Real":
        s.setReal([v.valueReference], [value])
    else:
        s.setInteger([v.valueReference], [int(value)])
s.exitInitializationMode()
out = []
for n in range(700):
    out.append(s.getReal([vr["u"].valueReference])[0])
    s.doStep(n * 5e-3, 5e-3)
print(json.dumps(out))
"""


def profile_with_threads(controller, values, threads):
    env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
    numbered = {}
    for name, value in values.items():
        v = next(x for x in controller.md.modelVariables if x.name == name)
        if isinstance(value, str):
            value = next(int(i.value) for i in v.declaredType.items if i.name == value)
        numbered[name] = value
    out = subprocess.run([sys.executable, "-c", PROFILE, controller.path, json.dumps(numbered)],
                         env=env, capture_output=True, text=True, timeout=120, check=True)
    return json.loads(out.stdout)


@pytest.mark.parametrize("process,n", [("constant", 5000), ("ou", 300)])
def test_the_open_loop_profile_does_not_depend_on_the_number_of_threads(controller, process, n):
    values = dict(SUPPORT, structure="open_loop_expected_control", process=process, tau=0.3,
                  mc_samples=n, seed=11, target_position=1.0)
    one, three = (profile_with_threads(controller, values, k) for k in (1, 3))
    assert one == three
    assert len(set(one)) > 50  # a genuine profile, not a constant
