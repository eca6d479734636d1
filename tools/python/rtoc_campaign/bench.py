"""The campaign's speed, side by side in one run (`cargo xtask bench campaign`).

    python -m rtoc_campaign.bench [--quick] [--only loops|engine|big|restore]

Prints Markdown tables (and writes them to target/bench/campaign.md):

1. The loops, one core, no engine, on the example campaign's grid (the first
   8 samples of each of its 9 grid points, 72 runs): the fmpy reference loop
   against the native loop, and the native loop's three ways of keeping
   instances (fresh per run, fmi2Reset, the state saved after the
   initialisation set again); the rows of all of them must be equal.
2. The engine: the example grid with 400 samples (3600 runs, tasks of 200)
   through the native loop without Dask, then through the Dask engine on a
   LocalCluster of 1 and of 2 workers and on a `dask scheduler` with two
   `dask worker` processes on 127.0.0.1 (cluster start-up and the report
   not timed; the four timed in turn, 3 rounds); the rows of all four must
   be equal.
3. A 10^5-run campaign (the example grid, 11112 samples, tasks of 500) run
   by the command line with its progress bar, killed (SIGKILL of its
   process group) once a third of its parts are written, and started again:
   it must end with every run exactly once and the rows of an uninterrupted
   run of the same tasks.
4. The restore cost through fmpy: fmi2DeSerializeFMUstate of an instance's
   own state (and fmi2SetFMUstate of it) for every controller structure
   with Coulomb and Stribeck friction and every plant process, against
   in-memory fmi2GetFMUstate/fmi2SetFMUstate and a state read into an
   instance of other parameters (which rebuilds).

Each wall time is the best of 3 (of 1 for part 3): the machine may be shared.
`--quick` shrinks every part (for a check that it runs, not for numbers).
"""

import math
import os
import pathlib
import signal
import socket
import subprocess
import sys
import tempfile
import time

import pandas as pd

from .config import default_fmu_dir, load_config
from .engine import NativeLoop, cluster, fmu_blobs, params_of, read_rows, run_campaign, run_task, spec

ROOT = pathlib.Path(__file__).resolve().parents[3]
EXAMPLE = ROOT / "tools" / "campaigns" / "example.toml"


def best(f, repeat):
    """The fastest of `repeat` calls: (seconds, result)."""
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = f()
        wall = time.perf_counter() - t0
        if out is None or wall < out[0]:
            out = (wall, r)
    return out


def example(samples, batch):
    """The example campaign with `samples` per grid point, tasks of `batch`."""
    text = EXAMPLE.read_text()
    text = text.replace("samples = 40 ", f"samples = {samples} ", 1)
    text = text.replace("batch = 20 ", f"batch = {batch} ", 1)
    assert f"samples = {samples} " in text and f"batch = {batch} " in text, "the example's keys moved"
    return text


def comparable(rows):
    """Rows without wall_time, for equality."""
    df = pd.DataFrame(rows) if isinstance(rows, list) else rows
    return df.drop(columns=["wall_time"]).reset_index(drop=True)


def equal(a, b):
    return comparable(a).equals(comparable(b))


def loops(quick, out):
    per_group = 2 if quick else 8
    campaign = load_config(example(per_group, 20))
    records = campaign.plan.to_dict("records")
    blobs = fmu_blobs(campaign)
    steps = None
    table = {}
    repeat = 1 if quick else 3
    wall, (_, ref) = best(lambda: run_task(0, records, spec(campaign, "fmpy"), blobs), repeat)
    table["fmpy reference loop (fresh instances per run)"] = wall
    sp = spec(campaign, "native")
    _, loop = NativeLoop.get(blobs)  # loaded once per worker; not timed
    runs = [(list(p["controller"].items()), list(p["plant"].items()))
            for p in (params_of(sp, r) for r in records)]
    for reuse in ("fresh", "reset", "saved_state"):
        wall, cols = best(lambda: loop.run_batch(runs, sp["step"], sp["stop_time"], sp["hold"],
                                                 reuse=reuse), repeat)
        assert all(a == b or (math.isnan(a) and math.isnan(b))
                   for a, b in zip(cols["T"], [r["T"] for r in ref], strict=True)), reuse
        table[f"native loop, instances: {reuse}"] = wall
    wall, (_, rows) = best(lambda: run_task(0, records, sp, blobs), repeat)
    assert equal(rows, ref), "the native and the fmpy loop disagree"
    table["native loop as a task runs it (saved state, with T* and T_bound)"] = wall
    steps = sum(r["end_time"] for r in ref) / campaign.step / len(ref)
    n = len(records)
    fmpy = table["fmpy reference loop (fresh instances per run)"]
    lines = [f"### The loops, one core, no engine ({n} runs of the example grid, mean "
             f"{steps:.0f} steps of 1 ms each)", "",
             "| loop | wall (s) | closed loops/s | ms per run | against fmpy |",
             "| --- | --: | --: | --: | --: |"]
    for how, wall in table.items():
        lines.append(f"| {how} | {wall:.3f} | {n / wall:.1f} | {1e3 * wall / n:.2f} | "
                     f"{fmpy / wall:.1f}x |")
    out.extend(lines + [""])
    return table


def cpu_seconds():
    """CPU seconds (user + system) of this process and every process it
    started (LocalCluster workers, a scheduler and its workers): robust to
    a load of other programs, unlike the wall time."""
    import psutil

    me = psutil.Process()
    total = 0.0
    for p in [me, *me.children(recursive=True)]:
        try:
            t = p.cpu_times()
            total += t.user + t.system
        except psutil.Error:
            pass
    return total


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def env():
    e = dict(os.environ)
    e["PYTHONPATH"] = os.pathsep.join([str(ROOT / "tools" / "python"), e.get("PYTHONPATH", "")])
    return e


class Processes:
    """Processes started here, each in its own session, ended at exit."""

    def __init__(self):
        self.procs = []

    def start(self, args, **kw):
        kw.setdefault("stdout", subprocess.DEVNULL)
        kw.setdefault("stderr", subprocess.DEVNULL)
        p = subprocess.Popen(args, start_new_session=True, env=env(), **kw)
        self.procs.append(p)
        return p

    @staticmethod
    def kill(p):
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        p.wait(timeout=60)

    def close(self):
        for p in reversed(self.procs):
            if p.poll() is None:
                try:
                    os.killpg(p.pid, signal.SIGTERM)
                    p.wait(timeout=10)
                except (ProcessLookupError, subprocess.TimeoutExpired):
                    pass
            self.kill(p)


def scheduler_and_workers(procs, n):
    from dask.distributed import Client

    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    procs.start([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                 "--port", str(port), "--no-dashboard"])
    for _ in range(n):
        procs.start([sys.executable, "-m", "distributed.cli.dask_worker", address, "--host",
                     "127.0.0.1", "--nthreads", "1", "--no-dashboard"])
    deadline = time.monotonic() + 60
    while True:
        try:
            client = Client(address, timeout="5s")
            break
        except OSError:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.2)
    client.wait_for_workers(n, timeout=60)
    return client


def engine(quick, out):
    samples, batch = (40, 40) if quick else (400, 200)
    campaign = load_config(example(samples, batch))
    repeat = 1 if quick else 3
    records = campaign.plan.to_dict("records")
    blobs = fmu_blobs(campaign)
    sp = spec(campaign, "native")
    tasks = list(campaign.tasks())
    run_task(0, tasks[0][1][:1], sp, blobs)  # the module and FMUs loaded, as a worker has them

    def without():
        return [row for t, recs in tasks for row in run_task(t, recs, sp, blobs)[1]]

    # every cluster up before any is timed, and the configurations timed in
    # turn, `repeat` rounds: a load that comes and goes on a shared machine
    # then falls on all of them alike
    procs = Processes()
    clients = {}
    try:
        for workers in (1, 2):
            t0 = time.perf_counter()
            client, lc = cluster(None, workers)
            clients[f"Dask engine, LocalCluster, {workers} worker{'s' if workers > 1 else ''}"] = \
                (client, lc, workers, time.perf_counter() - t0)
        t0 = time.perf_counter()
        client = scheduler_and_workers(procs, 2)
        clients["Dask engine, `dask scheduler` + 2 `dask worker` on 127.0.0.1"] = \
            (client, None, 2, time.perf_counter() - t0)
        alone = "native loop, no engine (one process)"
        walls = {alone: math.inf} | {k: math.inf for k in clients}
        cpus = {k: math.inf for k in walls}
        ref = None
        for _ in range(repeat):
            c0 = cpu_seconds()
            wall, rows = best(without, 1)
            cpus[alone] = min(cpus[alone], cpu_seconds() - c0)
            ref = rows if ref is None else ref
            walls[alone] = min(walls[alone], wall)
            for label, (client, _, _, _) in clients.items():
                with tempfile.TemporaryDirectory() as d:
                    c0 = cpu_seconds()
                    wall, r = best(lambda: run_campaign(campaign, d, client=client, progress=False,
                                                        report=False, fresh=True), 1)
                    cpus[label] = min(cpus[label], cpu_seconds() - c0)
                assert equal(r.rows, ref), f"{label}: other rows"
                walls[label] = min(walls[label], wall)
    finally:
        for client, lc, _, _ in clients.values():
            client.close()
            if lc is not None:
                lc.close()
        procs.close()
    results = {alone: (walls[alone], 1, None, cpus[alone])}
    results |= {label: (walls[label], w, startup, cpus[label])
                for label, (_, _, w, startup) in clients.items()}
    wall0, cpu0 = walls[alone], cpus[alone]
    n = len(records)
    one = results["Dask engine, LocalCluster, 1 worker"][0]
    cpu1 = cpus["Dask engine, LocalCluster, 1 worker"]
    lines = [f"### The Dask engine ({n} runs of the example grid, tasks of {batch}, best of {repeat} "
             "rounds, the configurations in turn)", "",
             "| how | workers | wall (s) | closed loops/s | against 1 worker | CPU (s, every process) "
             "| CPU against no engine | cluster start (s, not timed) |",
             "| --- | --: | --: | --: | --: | --: | --: | --: |"]
    for how, (wall, w, startup, cpu) in results.items():
        start = "" if startup is None else f"{startup:.1f}"
        lines.append(f"| {how} | {w} | {wall:.2f} | {n / wall:.0f} | {one / wall:.2f}x | {cpu:.2f} "
                     f"| {cpu / cpu0:.2f}x | {start} |")
    lines += ["", f"Engine overhead, 1 worker against the loop without it: "
              f"{100 * (one - wall0) / wall0:.1f} % of the wall time "
              f"({1e3 * (one - wall0) / len(tasks):.1f} ms per task of {batch} runs), "
              f"{100 * (cpu1 - cpu0) / cpu0:.1f} % of the CPU time (the client's, the scheduler's "
              "and the workers': the check of the start values, tasks, pickling, Parquet parts and "
              "the final runs.parquet included).", ""]
    out.extend(lines)
    return results


def big(quick, out):
    samples, batch = (300, 100) if quick else (11112, 500)
    text = example(samples, batch)
    with tempfile.TemporaryDirectory() as d:
        d = pathlib.Path(d)
        config = d / "big.toml"
        config.write_text(text)
        campaign = load_config(config)
        n, n_tasks = len(campaign.plan), campaign.n_tasks
        procs = Processes()
        log = d / "progress.log"
        try:
            t0 = time.perf_counter()
            with open(log, "w") as f:
                p = procs.start([sys.executable, "-m", "rtoc_campaign", str(config), "--out",
                                 str(d / "out"), "--workers", "2"], stderr=f, stdout=f)
                parts = d / "out" / "parts"
                while len(list(parts.glob("task-*.parquet"))) < n_tasks // 3:
                    if p.poll() is not None:
                        raise RuntimeError(f"the campaign ended before it was killed: {log.read_text()}")
                    time.sleep(0.05)
                procs.kill(p)
            killed = time.perf_counter() - t0
            written = len(list(parts.glob("task-*.parquet")))
            bar = [line for line in log.read_text().replace("\r", "\n").splitlines() if "run/s" in line]
            t1 = time.perf_counter()
            r = subprocess.run([sys.executable, "-m", "rtoc_campaign", str(config), "--out",
                                str(d / "out"), "--workers", "2", "--no-progress"],
                               env=env(), capture_output=True, text=True, timeout=1800)
            resumed = time.perf_counter() - t1
            assert r.returncode == 0, r.stderr
        finally:
            procs.close()
        rows = read_rows(d / "out")
        assert rows["run"].tolist() == list(range(n)), "a row lost or repeated"
        # the rows of the killed run's parts are those a fresh run gives
        sp, blobs = spec(campaign, "native"), fmu_blobs(campaign)
        tasks = dict(campaign.tasks())
        for t in (0, n_tasks // 2, n_tasks - 1):
            _, again = run_task(t, tasks[t], sp, blobs)
            assert equal(rows[rows["task"] == t], again), f"task {t} differs from a fresh run of it"
    total = killed + resumed
    out.extend([
        f"### A campaign of {n} runs ({n_tasks} tasks of {batch}, LocalCluster of 2 workers)", "",
        "| phase | wall (s) |", "| --- | --: |",
        f"| started, killed (SIGKILL) with {written} of {n_tasks} parts written | {killed:.1f} |",
        f"| started again: the {n_tasks - written} parts left, runs.parquet, the report | {resumed:.1f} |",
        f"| in all | {total:.1f} ({total / 60:.1f} min) |", "",
        f"Every run exactly once ({n} rows, run = 0 .. {n - 1}); three tasks recomputed from "
        f"scratch give their rows bit for bit. The progress bar's last line before the kill: "
        f"`{bar[-1].strip() if bar else '(none)'}`", ""])
    return total


def restore(quick, out):
    """fmi2DeSerializeFMUstate through fmpy: own state, other parameters, in memory."""
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    fmu_dir = default_fmu_dir()
    slaves = {}

    def slave(model):
        if model not in slaves:
            path = str(fmu_dir / f"{model}.fmu")
            md = read_model_description(path)
            items = {v.name: v for v in md.modelVariables}
            slaves[model] = (md, extract(path), items)
        md, unzipped, items = slaves[model]
        s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=model)
        return s, items

    def started(model, values):
        s, items = slave(model)
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        for name, value in values.items():
            v = items[name]
            if v.type == "Enumeration":
                s.setInteger([v.valueReference],
                             [int(next(i.value for i in v.declaredType.items if i.name == value))])
            elif v.type == "Integer":
                s.setInteger([v.valueReference], [value])
            else:
                s.setReal([v.valueReference], [value])
        s.exitInitializationMode()
        return s, items

    def timed(f, n):
        f()
        t0 = time.perf_counter()
        for _ in range(n):
            f()
        return 1e3 * (time.perf_counter() - t0) / n

    cases = []
    structures = ["open_loop_expected_control", "open_loop_expected_switching", "closed_loop_bang_bang",
                  "closed_loop_continuous", "closed_loop_boundary_layer"]
    for structure in structures:
        for friction in ("coulomb", "stribeck"):
            cases.append(("TimeOptimalController", f"controller, {structure}, {friction}",
                          {"structure": structure, "friction_model": friction, "target_position": 1.0},
                          {"nu_max": 0.45}))
    for process in ("constant", "ou", "position"):
        for friction in ("coulomb", "stribeck"):
            cases.append(("RandomFrictionPlant", f"plant, {process}, {friction}",
                          {"process": process, "friction_model": friction}, {"mass": 1.5}))
    if quick:
        cases = cases[-6:-4] + cases[8:10]
    n = 5 if quick else 50
    lines = ["### Restoring a serialized state (through fmpy, defaults: 1000 open-loop realisations)",
             "", "| case | state (bytes) | own state: deserialize + set (ms) | in memory: get + set (ms) "
             "| into other parameters: deserialize + set, rebuilt (ms) |",
             "| --- | --: | --: | --: | --: |"]
    worst = 0.0
    for model, label, values, other in cases:
        s, items = started(model, values)
        force = "force" if model == "RandomFrictionPlant" else "position"
        for k in range(50):
            s.setReal([items[force].valueReference], [1.0 if model == "RandomFrictionPlant" else 1e-3 * k])
            s.doStep(k * 1e-3, 1e-3)
        state = s.getFMUstate()
        data = s.serializeFMUstate(state)
        s.freeFMUstate(state)

        def own():
            st = s.deSerializeFMUstate(data)
            s.setFMUstate(st)
            s.freeFMUstate(st)

        def memory():
            st = s.getFMUstate()
            s.setFMUstate(st)
            s.freeFMUstate(st)

        t_own, t_mem = timed(own, n), timed(memory, n)
        o, _ = started(model, {**values, **other})

        def foreign():
            o2, _ = started(model, {**values, **other})
            t0 = time.perf_counter()
            st = o2.deSerializeFMUstate(data)
            o2.setFMUstate(st)
            dt = time.perf_counter() - t0
            o2.freeFMUstate(st)
            o2.terminate()
            o2.freeInstance()
            return dt

        t_other = 1e3 * min(foreign() for _ in range(2 if quick else 3))
        for x in (s, o):
            x.terminate()
            x.freeInstance()
        worst = max(worst, t_own)
        lines.append(f"| {label} | {len(data)} | {t_own:.4f} | {t_mem:.4f} | {t_other:.2f} |")
    lines += ["", f"Slowest restore of an instance's own state: {worst:.4f} ms (target <= 1 ms).", ""]
    out.extend(lines)
    return worst


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    quick = "--quick" in argv
    out = [f"## Campaign speed (`cargo xtask bench campaign`{' --quick' if quick else ''}, "
           f"{os.cpu_count()} cores)", ""]
    parts = [loops, engine, big, restore]
    if "--only" in argv:  # one part, its table only (no targets)
        only = argv[argv.index("--only") + 1]
        part = next(p for p in parts if p.__name__ == only)
        part(quick, out)
        print("\n".join(out))
        return
    results = {}
    for part in parts:
        t0 = time.perf_counter()
        results[part.__name__] = part(quick, out)
        print(f"[{part.__name__}: {time.perf_counter() - t0:.0f} s]", file=sys.stderr, flush=True)
    loops_ = results["loops"]
    fmpy = loops_["fmpy reference loop (fresh instances per run)"]
    native_best = loops_["native loop as a task runs it (saved state, with T* and T_bound)"]
    eng = results["engine"]
    one = eng["Dask engine, LocalCluster, 1 worker"][0]
    without = eng["native loop, no engine (one process)"][0]
    two = eng["Dask engine, LocalCluster, 2 workers"][0]
    sched = eng["Dask engine, `dask scheduler` + 2 `dask worker` on 127.0.0.1"][0]
    targets = [
        ("native loop against the fmpy loop, per core", f"{fmpy / native_best:.1f}x", ">= 15x",
         fmpy / native_best >= 15),
        ("Dask engine, 1 worker, against the native loop without it",
         f"+{100 * (one - without) / without:.1f} %", "<= 10 %", one <= 1.1 * without),
        ("2 LocalCluster workers against 1", f"{one / two:.2f}x", ">= 1.8x", one / two >= 1.8),
        ("`dask scheduler` + 2 `dask worker` against 1 worker", f"{one / sched:.2f}x", ">= 1.8x",
         one / sched >= 1.8),
        ("10^5 runs, killed and resumed", f"{results['big'] / 60:.1f} min", "<= 10 min",
         results["big"] <= 600),
        ("restore of an instance's own state", f"{results['restore']:.3f} ms", "<= 1 ms",
         results["restore"] <= 1.0),
    ]
    lines = ["### Targets", "", "| target | measured | wanted | met |", "| --- | --: | --: | --- |"]
    lines += [f"| {a} | {b} | {c} | {'yes' if ok else 'NO'} |" for a, b, c, ok in targets]
    out.extend(lines + [""])
    text = "\n".join(out)
    print(text)
    path = ROOT / "target" / "bench" / "campaign.md"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
