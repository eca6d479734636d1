"""Campaigns (tools/python/rtoc_campaign) on a real dask.distributed engine.

One small campaign runs three ways, each giving the same rows (every column
but wall_time): on a LocalCluster of 2 workers; on a `dask scheduler` and two
`dask worker` processes started here on 127.0.0.1; killed halfway (SIGKILL of
its process group) and resumed. The rows are checked against the suite's
independent references: T* against reference.rest_to_rest_time, and T,
overshoot and sign changes against the same loop run by master.py.
Files that must be refused are refused before any run, naming the key.
"""

import os
import pathlib
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pytest

from reference import rest_to_rest_time

ROOT = pathlib.Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "tools" / "python"
sys.path.insert(0, str(PACKAGE))

from rtoc_campaign import ConfigError, load_config, run_campaign  # noqa: E402
from rtoc_campaign.engine import read_rows  # noqa: E402

CONFIG = """
[campaign]
name = "small"
seed = 7
samples = 4
first_seed = 11
batch = 1

[run]
step = 2e-3
stop_time = 4.0
hold = 0.2

[shared]
nu_min = 0.2
nu_max = 0.4
force_max = 2.0

[controller]
structure = "closed_loop_boundary_layer"
sample_period = 2e-3

[plant]
process = "constant"

[vary]
"controller.rule" = ["minimax_no_overshoot", "bayes"]
"controller.target_position" = { range = [0.4, 0.8], num = 2 }
"shared.mass" = { distribution = "uniform", low = 1.8, high = 2.2 }
"""
RUNS = 16  # 2 rules x 2 distances x 4 samples


def env():
    e = dict(os.environ)
    e["PYTHONPATH"] = os.pathsep.join([str(PACKAGE), e.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    return e


def same_rows(a, b):
    cols = [c for c in a.columns if c != "wall_time"]
    assert list(a.columns) == list(b.columns)
    assert len(a) == len(b) == RUNS
    a, b = a[cols].reset_index(drop=True), b[cols].reset_index(drop=True)
    for c in cols:
        assert a[c].tolist() == b[c].tolist() or np.array_equal(
            a[c].to_numpy(), b[c].to_numpy(), equal_nan=True), c


@pytest.fixture(scope="module")
def config_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("campaign") / "small.toml"
    path.write_text(CONFIG)
    return path


@pytest.fixture(scope="module")
def local(config_file, tmp_path_factory):
    out = tmp_path_factory.mktemp("local")
    return run_campaign(load_config(config_file), out, workers=2, progress=False)


def test_local_cluster_rows_match_the_references(local, controller, plant):
    from master import closed_loop

    rows = local.rows
    assert len(rows) == RUNS and rows["run"].tolist() == list(range(RUNS))
    assert (local.out / "runs.parquet").exists() and (local.out / "report.md").exists()
    assert (local.out / "report.png").stat().st_size > 1000
    assert (rows["error"] == "").all() and rows["settled"].all()
    # the varied parameters and the seeds
    assert set(rows["controller.rule"]) == {"minimax_no_overshoot", "bayes"}
    assert sorted(set(rows["controller.target_position"])) == [0.4, 0.8]
    assert rows["seed"].tolist() == [11 + k for k in rows["sample"]]
    assert rows["shared.mass"].between(1.8, 2.2).all()
    # common random numbers: sample k draws the same mass and level in every group
    for _, same in rows.groupby("sample"):
        assert same["shared.mass"].nunique() == 1 and same["nu"].nunique() == 1
    # T* from the suite's own closed form, a = force_max / mass
    for _, r in rows.iterrows():
        expected = rest_to_rest_time(r["controller.target_position"], 2.0 / r["shared.mass"], r["nu"])
        assert r["T_star"] == pytest.approx(expected, rel=1e-12)
        assert r["T_ratio"] == pytest.approx(r["T"] / expected, rel=1e-12)
        # sampled at 2 ms the controller cannot beat T* by more than a step
        assert 1.0 - 2e-3 / expected <= r["T_ratio"] < 1.5
        if r["controller.rule"] == "minimax_no_overshoot":  # nu_hat = nu_min: it slides, never overshoots
            assert r["overshoot"] == 0.0 and r["T_ratio"] < 1.06
    # T, overshoot and sign changes again, from the suite's own master, for a few runs
    for _, r in rows.iloc[[0, 5, 10, 15]].iterrows():
        ctrl = {"structure": "closed_loop_boundary_layer", "sample_period": 2e-3,
                "nu_min": 0.2, "nu_max": 0.4, "force_max": 2.0, "mass": r["shared.mass"],
                "rule": r["controller.rule"], "target_position": r["controller.target_position"]}
        plnt = {"nu_min": 0.2, "nu_max": 0.4, "force_max": 2.0, "mass": r["shared.mass"],
                "process": "constant", "seed": int(r["seed"])}
        traj = closed_loop(controller, plant, h=2e-3, stop=4.0, ctrl=ctrl, plnt=plnt)
        assert traj.nu[0] == r["nu"]
        target = r["controller.target_position"]
        inside = (np.abs(traj.x1 - target) <= 1e-3) & (np.abs(traj.x2) <= 1e-3)
        last_out = np.flatnonzero(~inside)[-1]
        assert inside[last_out + 1:].all() and last_out + 1 < len(traj.t)
        assert r["T"] == pytest.approx(traj.t[last_out + 1], abs=1e-12)
        assert r["overshoot"] == pytest.approx(max(0.0, (traj.x1 - target).max() - 1e-3), abs=1e-15)
        first_in = traj.t[np.flatnonzero(inside)[0]]
        assert r["sign_changes"] == traj.sign_changes(until=first_in - 1e-9)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Processes:
    """Processes started by a test, each in its own session; all ended at exit."""

    def __init__(self):
        self.procs = []

    def start(self, args, **kw):
        p = subprocess.Popen(args, start_new_session=True, env=env(), stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, **kw)
        self.procs.append(p)
        return p

    def kill(self, p):
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        p.wait(timeout=30)

    def close(self):
        for p in reversed(self.procs):
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGTERM)
                    p.wait(timeout=10)
                except (ProcessLookupError, subprocess.TimeoutExpired):
                    pass
            self.kill(p)


@pytest.fixture
def processes():
    procs = Processes()
    yield procs
    procs.close()


def test_scheduler_and_two_workers_give_the_same_rows(local, config_file, tmp_path, processes):
    from dask.distributed import Client

    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    processes.start([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                     "--port", str(port), "--no-dashboard"])
    for _ in range(2):
        processes.start([sys.executable, "-m", "distributed.cli.dask_worker", address,
                         "--host", "127.0.0.1", "--nthreads", "1", "--no-dashboard"])
    deadline = time.monotonic() + 60
    client = None
    while client is None:
        try:
            client = Client(address, timeout="5s")
        except OSError:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.2)
    try:
        client.wait_for_workers(2, timeout=60)
        workers = client.scheduler_info()["workers"]
        assert len(workers) == 2 and all(w.startswith("tcp://127.0.0.1:") for w in workers)
    finally:
        client.close()
    r = subprocess.run([sys.executable, "-m", "rtoc_campaign", str(config_file), "--out",
                        str(tmp_path / "out"), "--scheduler", address, "--no-progress"],
                       env=env(), capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert f"0 tasks found done, {RUNS} run now" in r.stdout
    same_rows(pd.read_parquet(tmp_path / "out" / "runs.parquet"), local.rows)


def without_the_package(module):
    """`python -m module` in an environment that cannot import rtoc_campaign
    (as if started from another venv), whatever is installed here."""
    return [sys.executable, "-c", "import runpy, sys; sys.modules['rtoc_campaign'] = None; "
            f"sys.argv[0] = {module!r}; runpy.run_module({module!r}, run_name='__main__')"]


@pytest.mark.parametrize("lacking", ["scheduler", "workers"])
def test_a_cluster_without_the_package_is_refused_naming_the_fix(lacking, config_file, tmp_path,
                                                                 processes):
    """The scheduler unpickles the task graph, so it needs the package as the
    workers do: either one lacking it is named, with how to start it, before
    any run (not dask's bare ModuleNotFoundError, or a worker dying)."""
    from dask.distributed import Client

    def launch(module, *args, bare):
        cmd = without_the_package(module) if bare else [sys.executable, "-m", module]
        return processes.start(cmd + list(args))

    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    launch("distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", str(port),
           "--no-dashboard", bare=lacking == "scheduler")
    for _ in range(2):
        # no nanny: the worker runs in the process the environment was made for
        launch("distributed.cli.dask_worker", address, "--host", "127.0.0.1", "--nthreads", "1",
               "--no-dashboard", "--no-nanny", bare=lacking == "workers")
    deadline = time.monotonic() + 60
    while True:
        try:
            with Client(address, timeout="5s") as client:
                client.wait_for_workers(2, timeout=60)
            break
        except OSError:
            assert time.monotonic() < deadline
            time.sleep(0.2)
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "rtoc_campaign", str(config_file), "--out", str(out),
                        "--scheduler", address, "--no-progress"],
                       env=env(), capture_output=True, text=True, timeout=120)
    assert r.returncode == 1, r.stderr
    said = r.stderr.strip().splitlines()[-1]
    who = f"the scheduler at {address}" if lacking == "scheduler" else "the workers tcp://127.0.0.1:"
    assert said.startswith(f"campaign: error: {who}"), said
    assert "cannot import rtoc_campaign" in said and "Traceback" not in r.stderr, r.stderr
    assert "start `dask scheduler` and every `dask worker` from an environment like the client's" in said
    assert "pip install -r tests/requirements.txt -e tools/python" in said
    assert not list((out / "parts").glob("*.parquet"))


def test_a_module_missing_on_the_cluster_is_found_in_the_error_chain():
    from rtoc_campaign.engine import missing_module

    try:
        try:
            import rtoc_campaign_not_installed  # noqa: F401
        except ModuleNotFoundError as e:
            raise RuntimeError("Error during deserialization of the task graph") from e
    except RuntimeError as e:
        assert missing_module(e) == "rtoc_campaign_not_installed"
    assert missing_module(RuntimeError("other")) is None


def test_killed_campaign_resumes_with_the_same_rows(local, config_file, tmp_path, processes):
    out = tmp_path / "out"
    p = processes.start([sys.executable, "-m", "rtoc_campaign", str(config_file), "--out", str(out),
                         "--workers", "1", "--no-progress"])
    parts = out / "parts"
    deadline = time.monotonic() + 90
    while len(list(parts.glob("task-*.parquet"))) < 3:
        assert p.poll() is None, "the campaign ended before it could be killed"
        assert time.monotonic() < deadline
        time.sleep(0.02)
    processes.kill(p)  # the command, its LocalCluster and its workers
    written = len(list(parts.glob("task-*.parquet")))
    assert 3 <= written < RUNS, written
    assert not (out / "runs.parquet").exists()
    partial = read_rows(out)
    same_rows_subset = local.rows.set_index("run").loc[partial["run"]].reset_index()
    assert partial["T"].tolist() == same_rows_subset["T"].tolist()
    result = run_campaign(load_config(config_file), out, workers=2, progress=False)
    assert result.resumed_tasks == written and result.computed_tasks == RUNS - written
    same_rows(result.rows, local.rows)


def refused(text, *needles, tmp_path):
    out = tmp_path / "never"
    with pytest.raises(ConfigError) as err:
        run_campaign(load_config(text), out, workers=1, progress=False)
    for n in needles:
        assert n in str(err.value), str(err.value)
    assert not out.exists(), "refused after something was written"
    return str(err.value)


def test_unknown_parameters_are_refused_naming_them(tmp_path):
    refused(CONFIG.replace('[plant]\n', '[plant]\nfriction_modle = "coulomb"\n'),
            "plant.friction_modle", "did you mean plant.friction_model", tmp_path=tmp_path)
    refused(CONFIG + '"controller.nu_hatt" = [0.2, 0.3]\n', "controller.nu_hatt", tmp_path=tmp_path)
    refused(CONFIG + '"plant.nu" = [0.2, 0.3]\n', "plant.nu", "output", tmp_path=tmp_path)
    refused(CONFIG + '"plant.force" = [0.2, 0.3]\n', "plant.force", "connected", tmp_path=tmp_path)
    refused(CONFIG.replace('[run]\n', '[run]\nstepp = 1e-3\n'), "run.stepp", tmp_path=tmp_path)
    refused(CONFIG.replace('process = "constant"', 'process = "constnt"'),
            "plant.process", "constnt", tmp_path=tmp_path)


def test_invalid_ranges_are_refused_naming_them(tmp_path):
    # nu_max < 1 is an exclusive bound, not declared as a max: the plant
    # refuses it at its initialisation, before any run
    refused(CONFIG + '"plant.nu_max" = { range = [0.3, 1.5], num = 3 }\n',
            "plant.nu_max = 1.5", "invalid value 1.5 for `nu_max`", "< 1", tmp_path=tmp_path)
    refused(CONFIG.replace('range = [0.4, 0.8]', 'range = [0.8, 0.4]'),
            "controller.target_position", "invalid range", tmp_path=tmp_path)
    # mass > 0 is an exclusive bound: the FMUs refuse the distribution's low
    refused(CONFIG.replace('low = 1.8, high = 2.2', 'low = -1.0, high = 2.2'),
            "shared.mass", "low = -1.0", "allowed 0 < mass", tmp_path=tmp_path)
    refused(CONFIG.replace('low = 1.8, high = 2.2', 'low = 2.2, high = 1.8'),
            "shared.mass", "invalid range", tmp_path=tmp_path)
    refused(CONFIG.replace('step = 2e-3', 'step = -2e-3'), "run.step", tmp_path=tmp_path)
    # each value allowed alone, not together: the FMU's own message, before any run
    refused(CONFIG.replace("nu_min = 0.2", "nu_min = 0.45"), "nu_min", "nu_max", tmp_path=tmp_path)
    # no closed-form oracle for a friction process
    refused(CONFIG.replace('process = "constant"', 'process = "ou"'),
            "plant.process", "oracle", tmp_path=tmp_path)


def test_the_command_line_refuses_with_the_name_and_status_2(config_file, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(CONFIG.replace("[controller]\n", "[controller]\nnu_maxx = 0.5\n"))
    r = subprocess.run([sys.executable, "-m", "rtoc_campaign", str(bad), "--out", str(tmp_path / "o")],
                       env=env(), capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "controller.nu_maxx" in r.stderr, r.stderr
    assert not (tmp_path / "o").exists()
