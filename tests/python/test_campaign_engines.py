"""The campaign's two engines: the native loop (Rust, the default) and the
reference loop through fmpy give the same rows bit for bit, wall times
aside, on a campaign with a drive chain and noisy sensors, through the same
Dask engine; refused runs are rows that name the FMU and what it said,
beside the other runs of their task; T_bound against the closed forms it
reduces to."""

import math
import pathlib
import sys

import numpy as np
import pytest

from reference import rest_to_rest_time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "tools" / "python"))

from rtoc_campaign import load_config, run_campaign  # noqa: E402
from rtoc_campaign.engine import COLUMNS, fmu_blobs, run_task, spec  # noqa: E402

CHAIN = """
[campaign]
name = "engines"
seed = 3
samples = 3
first_seed = 5
batch = 4

[run]
step = 2e-3
stop_time = 5.0
hold = 0.2

[shared]
nu_min = 0.2
nu_max = 0.4
dead_time = 0.01
actuator_time_constant = 0.02

[controller]
structure = "closed_loop_boundary_layer"
sample_period = 2e-3

[plant]
position_noise = 1e-5
velocity_noise = 1e-4

[vary]
"controller.rule" = ["minimax_no_overshoot", "bayes"]
"controller.target_position" = [0.5, 1.0]
"shared.mass" = { distribution = "uniform", low = 0.9, high = 1.1 }
"""


def same(a, b):
    """Bit for bit: NaN where NaN, every other value equal."""
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    return a == b and type(a) is type(b)


def assert_same_rows(x, y):
    assert list(x.columns) == list(y.columns)
    for c in x.columns:
        if c == "wall_time":
            continue
        for i, (a, b) in enumerate(zip(x[c].tolist(), y[c].tolist(), strict=True)):
            assert same(a, b), f"row {i}, {c}: {a!r} against {b!r}"


@pytest.fixture(scope="module")
def client():
    from rtoc_campaign.engine import cluster

    c, lc = cluster(None, 2)
    yield c
    c.close()
    lc.close()


def test_both_engines_give_the_same_rows_through_dask(client, tmp_path):
    campaign = load_config(CHAIN)
    native = run_campaign(campaign, tmp_path / "native", client=client, progress=False,
                          report=False, engine="native").rows
    fmpy = run_campaign(campaign, tmp_path / "fmpy", client=client, progress=False,
                        report=False, engine="fmpy").rows
    assert len(native) == 12 and (native["error"] == "").all() and native["settled"].all()
    assert_same_rows(native, fmpy)
    # noisy readings: the controller saw them (the runs differ from exact ones)
    exact = load_config(CHAIN.replace("position_noise = 1e-5\nvelocity_noise = 1e-4\n", ""))
    quiet = run_campaign(exact, tmp_path / "exact", client=client, progress=False,
                         report=False).rows
    assert (quiet["T"] != native["T"]).any()


def test_t_bound_is_the_dead_time_plus_t_star_without_a_lag_and_above_it_with_one(client, tmp_path):
    no_lag = CHAIN.replace("actuator_time_constant = 0.02\n", "")
    rows = run_campaign(load_config(no_lag), tmp_path / "dead", client=client, progress=False,
                        report=False).rows
    for _, r in rows.iterrows():
        t_star = rest_to_rest_time(r["controller.target_position"], 1.0 / r["shared.mass"], r["nu"])
        assert r["T_star"] == pytest.approx(t_star, rel=1e-12)
        # a dead time only delays the optimal move
        assert r["T_bound"] == pytest.approx(0.01 + t_star, rel=1e-9)
        assert r["T_bound_ratio"] == r["T"] / r["T_bound"]
    lagged = run_campaign(load_config(CHAIN), tmp_path / "lag", client=client, progress=False,
                          report=False).rows
    assert (lagged["T_bound"] > lagged["T_star"] + 0.01).all()
    # no controller beats the bound (up to the sampling)
    assert (lagged["T"] >= lagged["T_bound"] - 2e-3).all()


def test_refused_runs_are_rows_naming_the_fmu_beside_the_other_runs_of_their_task():
    """A task whose runs an FMU refuses (at its initialisation, or in the
    loop) gives a row for each, naming the FMU and its message, the same
    from both engines; its other runs are as in a task without them."""
    text = CHAIN.replace("step = 2e-3", "step = 2e-4").replace("stop_time = 5.0", "stop_time = 2.5")
    text = text.replace("sample_period = 2e-3", "sample_period = 2e-4")
    campaign = load_config(text)
    records = campaign.plan.to_dict("records")[:4]
    good = [records[0], records[2]]
    refused_init = dict(records[1], **{"shared.mass": -1.0})
    # told of a 0.5 s dead time and sampling at 2 ms, the controller refuses
    # its first step of 0.2 ms: it remembers the commands of at most 1000 steps
    runs = [good[0], refused_init, good[1]]
    blobs = fmu_blobs(campaign)
    out = {}
    for engine in ("native", "fmpy"):
        sp = spec(campaign, engine)
        _, rows = run_task(0, runs, sp, blobs)
        sp_step = dict(sp, fixed={"controller": dict(sp["fixed"]["controller"], dead_time=0.5,
                                                        sample_period=2e-3),
                                  "plant": sp["fixed"]["plant"]})
        _, step_rows = run_task(1, good[:1], sp_step, blobs)
        _, alone = run_task(0, good, sp, blobs)
        out[engine] = rows + step_rows
        assert list(rows[0]) == list(records[0]) + ["task", *COLUMNS]
        refused = rows[1]
        assert refused["error"].startswith("TimeOptimalController: invalid value -1.0 for `mass`") \
            or refused["error"].startswith("TimeOptimalController: invalid value -1 for `mass`"), \
            refused["error"]
        stepped = step_rows[0]
        assert stepped["error"].startswith(
            "TimeOptimalController at t = 0.000000 s: invalid value 0.5 for `dead_time`"), \
            stepped["error"]
        for r in (refused, stepped):
            assert all(math.isnan(r[c]) for c in ("nu", "T", "T_star", "T_bound", "overshoot",
                                                  "end_time"))
            assert r["sign_changes"] == -1 and r["settled"] is False
        for kept, ref in zip([rows[0], rows[2]], alone, strict=True):
            assert kept["error"] == "" and kept["settled"]
            assert all(same(kept[c], ref[c]) for c in COLUMNS if c != "wall_time")
    for a, b in zip(out["native"], out["fmpy"], strict=True):
        assert all(same(a[c], b[c]) for c in a if c != "wall_time"), (a, b)


def test_an_unknown_engine_is_refused_naming_the_key():
    from rtoc_campaign import ConfigError

    with pytest.raises(ConfigError, match="run.engine = 'rust'"):
        load_config(CHAIN.replace("[run]\n", '[run]\nengine = "rust"\n'))
    assert load_config(CHAIN.replace("[run]\n", '[run]\nengine = "fmpy"\n')).engine == "fmpy"
    assert np.isfinite(rest_to_rest_time(1.0, 1.0, 0.3))
