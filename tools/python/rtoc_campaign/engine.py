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

The FMUs travel to the workers as bytes (scattered once), so a worker on
another machine needs only this package and its requirements, not the files.
The scheduler needs them too: it unpickles the task graph, which names this
package's functions (`environment_missing` says so before any task is sent).
"""

import json
import logging
import os
import pathlib
import time
from dataclasses import dataclass

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from .config import CONTROLLER, PLANT, SCOPES, ConfigError, targets
from .loop import Models, check_initialises, closed_loop, failed

PREFLIGHT_GROUPS = 500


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


def spec(campaign):
    """What a task needs besides its rows (small, sent with every task)."""
    setters = {}
    for key in campaign.keys:
        scope, name = key.split(".", 1)
        setters[key] = (name, targets(scope, name, campaign.vars))
    seed_varied = any(k in ("plant.seed", "shared.seed") for k in campaign.keys)
    return {"fixed": campaign.fixed, "setters": setters, "seed_varied": seed_varied,
            "step": campaign.step, "stop_time": campaign.stop_time, "hold": campaign.hold,
            "oracle": campaign.oracle}


def params_of(spec_, row):
    out = {s: dict(v) for s, v in spec_["fixed"].items()}
    for key, (name, scopes) in spec_["setters"].items():
        for s in scopes:
            out[s][name] = row[key]
    if not spec_["seed_varied"]:
        out["plant"]["seed"] = int(row["seed"])
    return out


def run_task(task, records, spec_, blobs):
    """On a worker: the rows of one task (the plan's columns + the measurements)."""
    models = Models.get(blobs)
    rows = []
    for r in records:
        wall = time.perf_counter()
        try:
            m = closed_loop(models, params_of(spec_, r), step=spec_["step"],
                            stop_time=spec_["stop_time"], hold=spec_["hold"],
                            oracle_kind=spec_["oracle"])
        except Exception as e:  # an FMU refusing one run's values: recorded, the campaign goes on
            m = failed(str(e), wall)
        rows.append(dict(r) | {"task": task} | m)
    return task, rows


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
    return {m: (campaign.fmu_dir / f"{m}.fmu").read_bytes() for m in (CONTROLLER, PLANT)}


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
                "settings or FMU binaries): give another output directory, or --fresh to discard them")
    if fresh and (out / "parts").exists():
        for p in (out / "parts").glob("*.parquet"):
            p.unlink()
        for name in ("runs.parquet",):
            if (out / name).exists():
                (out / name).unlink()
    (out / "parts").mkdir(parents=True, exist_ok=True)
    meta_path.write_text(json.dumps(meta, indent=2) + "\n")
    return out


def write_part(out, task, rows):
    path = part_path(out, task)
    tmp = path.with_suffix(".tmp")
    pq.write_table(pa.Table.from_pylist(rows), tmp)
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
                 report=True, client=None):
    """Runs (or finishes) `campaign` into the directory `out`; returns a Result.

    `scheduler`: a dask scheduler address (tcp://host:8786); default a
    LocalCluster of `workers` processes (all cores). `client`: an existing
    dask Client to use instead (left open)."""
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
            sp = spec(campaign)
            [blob_future] = client.scatter([blobs], broadcast=True)
            prefix = f"rtoc-campaign-{campaign.fingerprint[:12]}"
            futures = [client.submit(run_task, t, tasks[t], sp, blob_future, pure=False,
                                     key=f"{prefix}-task-{t:05d}") for t in todo]
            bar = tqdm(total=len(campaign.plan), initial=sum(len(tasks[t]) for t in done),
                       unit="run", desc=campaign.name, disable=not progress, smoothing=0.1)
            with bar:
                for fut in as_completed(futures):
                    try:
                        task, rows = fut.result()
                    except Exception as e:  # a scheduler or worker replaced mid-campaign
                        module = missing_module(e)
                        if module is None:
                            raise
                        raise CampaignError(f"the cluster cannot import {module}: "
                                            f"{ENVIRONMENT_FIX}") from e
                    write_part(out, task, rows)
                    bar.update(len(rows))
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
