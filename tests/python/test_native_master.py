"""The native co-simulation master (crates/cosim, through the `fmi` crate)
against a Gauss-Seidel master written here with fmpy: the same scenario,
run by both, must give the same trajectory to 1e-12 at every communication
point.

The native master is run as its command line, `cosim SCENARIO.json --out
FILE.csv` ($RTOC_COSIM, else target/release/cosim; `cargo xtask test`
builds it).
"""

import csv
import json
import os
import pathlib
import subprocess

import pytest

from conftest import FMU_DIR, ROOT

COSIM = pathlib.Path(os.environ.get("RTOC_COSIM", ROOT / "target" / "release" / "cosim"))
COLUMNS = ["t", "position", "velocity", "u", "force", "region", "reached", "nu", "switch_count"]

SCENARIOS = [
    {
        # Fig. 4: estimate too high on a +-1 actuator: overshoot and oscillation
        "name": "estimate_too_high_on_off",
        "step": 1e-3,
        "stop_time": 8.0,
        "target_position": 1.0,
        "controller": {"rule": "fixed", "nu_hat_fixed": 0.45, "actuator": "on_off",
                       "nu_min": 0.1, "nu_max": 0.5, "position_tolerance": 2e-3,
                       "velocity_tolerance": 2e-3},
        "plant": {"nu_min": 0.15, "nu_max": 0.15},
    },
    {
        # boundary layer with a random level varying in time, Bayes estimate
        "name": "boundary_layer_ou_bayes",
        "step": 2e-3,
        "stop_time": 6.0,
        "target_position": -0.6,
        "tolerance": 1e-10,
        "controller": {"structure": "closed_loop_boundary_layer", "rule": "bayes",
                       "loss_p": 1.0, "loss_q": 4.0, "nu_min": 0.1, "nu_max": 0.5,
                       "nu_tilde_offset": 0.08, "friction_model": "stribeck",
                       "coulomb_ratio": 0.6, "stribeck_velocity": 0.1},
        "plant": {"nu_min": 0.1, "nu_max": 0.5, "process": "ou", "tau": 0.4, "seed": 11,
                  "friction_model": "stribeck", "coulomb_ratio": 0.6,
                  "stribeck_velocity": 0.1, "tolerance": 0, "position_start": 0.4},
    },
    {
        # Figs. 10-11: pass 1 m at 0.3 m/s, with a velocity limit
        "name": "moving_target_velocity_limit",
        "step": 1e-3,
        "stop_time": 5.0,
        "target_position": 1.0,
        "target_velocity": 0.3,
        "controller": {"nu_min": 0.25, "nu_max": 0.35, "velocity_limit": 0.8,
                       "mass": 2.0, "force_max": 3.0},
        "plant": {"nu_min": 0.3, "nu_max": 0.3, "mass": 2.0, "force_max": 3.0},
    },
]


def native(scenario, tmp_path):
    if not COSIM.exists():
        pytest.fail(f"{COSIM} not found: run `cargo build --release -p cosim` "
                    "(`cargo xtask test` does)")
    spec = tmp_path / f"{scenario['name']}.json"
    spec.write_text(json.dumps(scenario))
    out = tmp_path / f"{scenario['name']}.csv"
    subprocess.run([str(COSIM), str(spec), "--fmu-dir", str(FMU_DIR), "--out", str(out)],
                   check=True)
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == COLUMNS
    return [[float(x) for x in row] for row in rows[1:]]


def set_by_name(slaves, slave, name, value):
    """Sets a parameter with the type the model description declares;
    enumeration items by name."""
    v = next(x for x in slaves.md.modelVariables if x.name == name)
    vr = [v.valueReference]
    if v.type == "Enumeration":
        item = next(i for i in v.declaredType.items if i.name == value)
        slave.setInteger(vr, [int(item.value)])
    elif v.type == "Real":
        slave.setReal(vr, [float(value)])
    elif v.type == "Integer":
        slave.setInteger(vr, [int(value)])
    elif v.type == "Boolean":
        slave.setBoolean(vr, [bool(value)])
    else:
        slave.setString(vr, [str(value)])


def fmpy_master(controller, plant, scenario):
    """Gauss-Seidel: plant outputs -> controller inputs -> controller force ->
    plant input -> doStep of both, at t = k h."""
    h, stop = scenario["step"], scenario["stop_time"]
    tol = scenario.get("tolerance")
    c = controller.new("controller")
    p = plant.new("plant")
    for s in (c, p):
        s.setupExperiment(tolerance=tol, startTime=0.0, stopTime=stop)
        s.enterInitializationMode()
    for name, value in scenario["controller"].items():
        set_by_name(controller, c, name, value)
    set_by_name(controller, c, "target_position", scenario.get("target_position", 1.0))
    set_by_name(controller, c, "target_velocity", scenario.get("target_velocity", 0.0))
    for name, value in scenario["plant"].items():
        set_by_name(plant, p, name, value)
    for s in (c, p):
        s.exitInitializationMode()
    cv, pv = controller.vr, plant.vr
    # the controller reads the sensors, the rows record the true state (as
    # the native master does)
    plant_out = [pv["position"], pv["velocity"], pv["nu"], pv["measured_position"], pv["measured_velocity"]]
    ctrl_in = [cv["position"], cv["velocity"]]
    ctrl_real = [cv["u"], cv["force"]]
    ctrl_int = [cv["region"], cv["switch_count"]]
    rows = []
    n = round(stop / h)
    for k in range(n + 1):
        t = k * h
        x1, x2, nu, y1, y2 = p.getReal(plant_out)
        c.setReal(ctrl_in, [y1, y2])
        u, force = c.getReal(ctrl_real)
        region, switches = c.getInteger(ctrl_int)
        (reached,) = c.getBoolean([cv["reached"]])
        rows.append([t, x1, x2, u, force, region, float(reached), nu, switches])
        if k == n:
            break
        p.setReal([pv["force"]], [force])
        c.doStep(t, h)
        p.doStep(t, h)
    for s in (c, p):
        s.terminate()
        s.freeInstance()
    controller.made.clear()
    plant.made.clear()
    return rows


@pytest.mark.parametrize("scenario", SCENARIOS, ids=[s["name"] for s in SCENARIOS])
def test_native_master_agrees_with_fmpy(controller, plant, scenario, tmp_path):
    ours = native(scenario, tmp_path)
    theirs = fmpy_master(controller, plant, scenario)
    assert len(ours) == len(theirs)
    assert any(r[6] for r in theirs), "the scenario never reaches its target"
    for a, b in zip(ours, theirs):
        for name, x, y in zip(COLUMNS, a, b):
            assert abs(x - y) <= 1e-12, f"{scenario['name']}: {name} at t = {b[0]}: {x} vs {y}"
