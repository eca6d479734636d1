"""The campaign on dask.distributed: tasks of many runs, Parquet parts, resume.

The plan (config.make_plan) fixes every run before anything starts, so a
run's result depends only on its row: the same file gives the same rows on
any cluster, in any order, interrupted or not. The plan is cut into tasks of
`campaign.batch` consecutive runs; each finished task is written at once as
`OUT/parts/task-NNNNN.parquet` (to a temporary name, then renamed, so a part
is either whole or absent). A campaign started again on the same OUT skips
the tasks whose parts exist (`OUT/campaign.json` holds the campaign's
fingerprint: another campaign is refused there). At the end the parts are
joined, sorted by run, into `OUT/runs.parquet` and the report is written.

A task runs its runs through one of two engines, the same rows bit for bit
(wall_time aside): `native` (the default), the loop in Rust
(`cosim::campaign` through the extension module `rtoc_campaign._native`,
one call per task, the FMUs' instances kept across its runs), or `fmpy`, the
reference loop (`loop.closed_loop`, fresh instances per run). The oracle's
columns (T*, T_bound) are computed here for both, by one implementation
(`oracle.of_run`).

The FMUs and the extension module travel to the workers as bytes (scattered
once), so a worker on another machine needs only this package and its
requirements, not the files. The scheduler needs them too: it unpickles the
task graph, which names this package's functions (`environment_missing` says
so before any task is sent).
"""

import hashlib
import json
import logging
import math
import os
import pathlib
import shutil
import tempfile
import time
from dataclasses import dataclass

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from . import native, oracle
from .config import CONTROLLER, ENGINES, PLANT, SCOPES, ConfigError, start_value, targets
from .loop import Models, check_initialises, closed_loop, failed

PREFLIGHT_GROUPS = 500
# the measurement columns of every row, in this order, after the plan's and `task`
COLUMNS = ("nu", "nu_hat", "T", "T_star", "T_ratio", "T_bound", "T_bound_ratio", "overshoot",
           "sign_changes", "settled", "end_time", "error", "wall_time")


class CampaignError(RuntimeError):
    """The campaign cannot start or go on (not a problem of the file itself)."""


@dataclass
class Result:
    out: pathlib.Path
    rows: pd.DataFrame
    resumed_tasks: int  # tasks found done in OUT
    computed_tasks: int  # tasks run this time
    elapsed: float  # s, wall clock of this call
    report: pathlib.Path | None

    @property
    def parquet(self):
        return self.out / "runs.parquet"


def spec(campaign, engine="native"):
    """What a task needs besides its rows (small, sent with every task)."""
    if engine not in ENGINES:
        raise ConfigError(f"engine = {engine!r}: one of {', '.join(ENGINES)}")
    setters = {}
    for key in campaign.keys:
        scope, name = key.split(".", 1)
        setters[key] = (name, targets(scope, name, campaign.vars))
    seed_varied = any(k in ("plant.seed", "shared.seed") for k in campaign.keys)
    starts = {"plant": {k: start_value(campaign, "plant", k) for k in oracle.PLANT_INPUTS},
              "controller": {k: start_value(campaign, "controller", k)
                             for k in oracle.CONTROLLER_INPUTS}}
    return {"fixed": campaign.fixed, "setters": setters, "seed_varied": seed_varied,
            "step": campaign.step, "stop_time": campaign.stop_time, "hold": campaign.hold,
            "oracle": campaign.oracle, "starts": starts, "engine": engine}


def plain(value):
    """A plan's value as a Python bool, int, float or str (not a numpy scalar)."""
    return value.item() if hasattr(value, "item") else value


def params_of(spec_, row):
    out = {s: dict(v) for s, v in spec_["fixed"].items()}
    for key, (name, scopes) in spec_["setters"].items():
        for s in scopes:
            out[s][name] = plain(row[key])
    if not spec_["seed_varied"]:
        out["plant"]["seed"] = int(row["seed"])
    return out


class NativeLoop:
    """The extension module and both FMUs loaded in one worker process, from
    their bytes, cached by content."""

    _cache = {}

    @classmethod
    def get(cls, blobs):
        key = blobs["digest"]
        if key not in cls._cache:
            module = native.module(blobs["native"])
            directory = tempfile.mkdtemp(prefix="rtoc-campaign-")
            try:
                for m in (CONTROLLER, PLANT):
                    (pathlib.Path(directory) / f"{m}.fmu").write_bytes(blobs[m])
                loop = module.Loop(directory)  # unpacks the archives into its own directories
            finally:
                shutil.rmtree(directory, ignore_errors=True)
            cls._cache[key] = (module, loop)
        return cls._cache[key]


def native_rows(records, spec_, blobs):
    """The loop's measurements of `records` in one native batch."""
    _, loop = NativeLoop.get(blobs)
    runs = [(list(p["controller"].items()), list(p["plant"].items()))
            for p in (params_of(spec_, r) for r in records)]
    cols = loop.run_batch(runs, spec_["step"], spec_["stop_time"], spec_["hold"])
    return [dict(zip(cols, values)) for values in zip(*cols.values())]


def fmpy_rows(records, spec_, blobs):
    """The loop's measurements of `records`, one fmpy loop after the other."""
    models = Models.get(blobs)
    out = []
    for r in records:
        wall = time.perf_counter()
        try:
            m = closed_loop(models, params_of(spec_, r), step=spec_["step"],
                            stop_time=spec_["stop_time"], hold=spec_["hold"])
        except Exception as e:  # an FMU refusing one run: recorded, the campaign goes on
            m = failed(str(e), wall)
        out.append(m)
    return out


def run_task(task, records, spec_, blobs):
    """On a worker: the rows of one task (the plan's columns + the measurements)."""
    engine = native_rows if spec_["engine"] == "native" else fmpy_rows
    measured = engine(records, spec_, blobs)
    t_bound = NativeLoop.get(blobs)[0].t_bound
    rows = []
    for r, m in zip(records, measured, strict=True):
        t_star, bound = oracle.of_run(spec_["oracle"], spec_["starts"], params_of(spec_, r),
                                      m["nu"], t_bound)
        m |= {"T_star": t_star, "T_ratio": m["T"] / t_star if t_star else math.nan,
              "T_bound": bound, "T_bound_ratio": m["T"] / bound if bound else math.nan}
        rows.append(dict(r) | {"task": task} | {c: m[c] for c in COLUMNS})
    return task, rows


def task_part(task, records, spec_, blobs):
    """On a worker: one task's rows as the bytes of its Parquet part (the
    client only writes them)."""
    task, rows = run_task(task, records, spec_, blobs)
    sink = pa.BufferOutputStream()
    pq.write_table(pa.Table.from_pylist(rows), sink)
    return task, len(rows), sink.getvalue().to_pybytes()


def preflight(campaign, blobs):
    """Both FMUs initialised with the first run of every grid point (up to
    PREFLIGHT_GROUPS of them), before any run: values that each pass the model
    description but not together (nu_min > nu_max, ...) are refused here."""
    models = Models.get(blobs)
    sp = spec(campaign)
    firsts = campaign.plan.drop_duplicates("group").head(PREFLIGHT_GROUPS)
    for row in firsts.to_dict("records"):
        said = check_initialises(models, params_of(sp, row))
        if said:
            varied = ", ".join(f"{k} = {row[k]!r}" for k in campaign.keys) or "the fixed values"
            raise ConfigError(f"the FMUs refuse the start values of run {row['run']} ({varied}): {said}")
    # A distribution's bounds, with the first run's other values: a bound the
    # model description cannot declare (mass > 0, nu_max < 1) is refused
    # by the FMU's own check here, whatever the draws happen to be.
    first = campaign.plan.iloc[0].to_dict()
    for axis in campaign.axes:
        if axis.kind != "distribution":
            continue
        for bound in ("low", "high"):
            if bound not in axis.dist:
                continue
            row = dict(first, **{axis.key: axis.dist[bound]})
            said = check_initialises(models, params_of(sp, row))
            if said:
                raise ConfigError(f"vary.{axis.key!r}: the FMUs refuse its {bound} = "
                                  f"{axis.dist[bound]!r} (with run 0's other values): {said}")


def fmu_blobs(campaign):
    """The FMUs and the extension module, as the workers get them."""
    blobs = {m: (campaign.fmu_dir / f"{m}.fmu").read_bytes() for m in (CONTROLLER, PLANT)}
    try:
        blobs["native"] = native.blob()
    except native.NativeMissing as e:
        raise CampaignError(str(e)) from None
    # what the workers cache their loaded copies by
    blobs["digest"] = hashlib.sha256(b"".join(blobs[k] for k in (CONTROLLER, PLANT, "native"))).hexdigest()
    return blobs


def part_path(out, task):
    return out / "parts" / f"task-{task:05d}.parquet"


def prepare_out(campaign, out, fresh):
    out = pathlib.Path(out)
    meta_path = out / "campaign.json"
    meta = {"name": campaign.name, "fingerprint": campaign.fingerprint, "runs": len(campaign.plan),
            "tasks": campaign.n_tasks, "batch": campaign.batch,
            "config": str(campaign.path) if campaign.path else None}
    if meta_path.exists() and not fresh:
        old = json.loads(meta_path.read_text())
        if old.get("fingerprint") != campaign.fingerprint:
            raise CampaignError(
                f"{out} holds the results of another campaign ({old.get('name')!r}, other values, "
                "settings, FMU binaries or native loop): give another output directory, or --fresh "
                "to discard them")
    if fresh and (out / "parts").exists():
        for p in (out / "parts").glob("*.parquet"):
            p.unlink()
        for name in ("runs.parquet",):
            if (out / name).exists():
                (out / name).unlink()
    (out / "parts").mkdir(parents=True, exist_ok=True)
    meta_path.write_text(json.dumps(meta, indent=2) + "\n")
    return out


def write_part(out, task, data):
    """A part, whole or absent: its bytes to a temporary name, then renamed."""
    path = part_path(out, task)
    tmp = path.with_suffix(".tmp")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def read_rows(out):
    """All parts of OUT, sorted by run."""
    parts = sorted((pathlib.Path(out) / "parts").glob("task-*.parquet"))
    if not parts:
        return pd.DataFrame()
    df = pd.concat([pq.read_table(p).to_pandas() for p in parts], ignore_index=True)
    return df.sort_values("run", kind="stable").reset_index(drop=True)


def cluster(scheduler, workers):
    """A client of the given scheduler, or of a LocalCluster on loopback (one
    single-threaded worker process per core: fmpy holds the GIL in its calls)."""
    from dask.distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler, timeout="30s"), None
    lc = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                      processes=True, host="127.0.0.1", dashboard_address=None,
                      silence_logs=logging.ERROR)
    return Client(lc), lc


ENVIRONMENT_FIX = (
    "start `dask scheduler` and every `dask worker` from an environment like the client's "
    "(`pip install -r tests/requirements.txt -e tools/python`, or PYTHONPATH=tools/python; "
    "docs/campaigns.md, \"On a cluster\")")


def environment_missing(client):
    """Refuses a cluster whose scheduler or workers cannot import this package.

    Without it the scheduler fails to unpickle the task graph (a bare
    ModuleNotFoundError in its log, a RuntimeError here) and a worker dies on
    its first task (the scattered FMUs lost with it): say instead which of
    them lacks the package and how to start them."""
    from importlib.util import find_spec

    package = __package__
    missing = []
    if client.run_on_scheduler(find_spec, package) is None:
        missing.append(f"the scheduler at {client.scheduler.address}")
    workers = sorted(w for w, spec in client.run(find_spec, package).items() if spec is None)
    if workers:
        missing.append(f"the worker{'s' if len(workers) > 1 else ''} {', '.join(workers)}")
    if missing:
        raise CampaignError(f"{' and '.join(missing)} cannot import {package}: {ENVIRONMENT_FIX}")


def missing_module(error):
    """The module a ModuleNotFoundError in `error`'s chain names, or None."""
    while error is not None:
        if isinstance(error, ModuleNotFoundError):
            return error.name
        error = error.__cause__ or error.__context__
    return None


def run_campaign(campaign, out, *, scheduler=None, workers=None, progress=True, fresh=False,
                 report=True, client=None, engine=None):
    """Runs (or finishes) `campaign` into the directory `out`; returns a Result.

    `scheduler`: a dask scheduler address (tcp://host:8786); default a
    LocalCluster of `workers` processes (all cores). `client`: an existing
    dask Client to use instead (left open). `engine`: "native" or "fmpy"
    (default the file's `run.engine`, else "native"): the same rows."""
    from dask.distributed import as_completed
    from tqdm import tqdm

    started = time.perf_counter()
    blobs = fmu_blobs(campaign)
    preflight(campaign, blobs)
    out = prepare_out(campaign, out, fresh)
    tasks = dict(campaign.tasks())
    done = {t for t in tasks if part_path(out, t).exists()}
    todo = [t for t in sorted(tasks) if t not in done]
    if todo:
        own = client is None
        if own:
            client, lc = cluster(scheduler, workers)
        try:
            environment_missing(client)
            sp = spec(campaign, engine or campaign.engine)
            [blob_future] = client.scatter([blobs], broadcast=True)
            prefix = f"rtoc-campaign-{campaign.fingerprint[:12]}"
            futures = [client.submit(task_part, t, tasks[t], sp, blob_future, pure=False,
                                     key=f"{prefix}-task-{t:05d}") for t in todo]
            bar = tqdm(total=len(campaign.plan), initial=sum(len(tasks[t]) for t in done),
                       unit="run", desc=campaign.name, disable=not progress, smoothing=0.1)
            with bar:
                for fut in as_completed(futures):
                    try:
                        task, n, data = fut.result()
                    except Exception as e:  # a scheduler or worker replaced mid-campaign
                        module = missing_module(e)
                        if module is None:
                            raise
                        raise CampaignError(f"the cluster cannot import {module}: "
                                            f"{ENVIRONMENT_FIX}") from e
                    write_part(out, task, data)
                    bar.update(n)
                    fut.release()
        finally:
            if own:
                client.close()
                if lc is not None:
                    lc.close()
    rows = read_rows(out)
    if len(rows) != len(campaign.plan):
        raise CampaignError(f"{out}: {len(rows)} rows for {len(campaign.plan)} runs")
    tmp = out / "runs.parquet.tmp"
    pq.write_table(pa.Table.from_pandas(rows, preserve_index=False), tmp)
    os.replace(tmp, out / "runs.parquet")
    path = None
    if report:
        from .report import write_report

        path = write_report(rows, out, campaign.group_keys, campaign.name)
    return Result(out=out, rows=rows, resumed_tasks=len(done), computed_tasks=len(todo),
                  elapsed=time.perf_counter() - started, report=path)


__all__ = ["CampaignError", "Result", "run_campaign", "read_rows", "SCOPES"]
