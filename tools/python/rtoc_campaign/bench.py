"""Throughput of a campaign against the same closed loops in a plain fmpy script.

    python -m rtoc_campaign.bench [RUNS [REPEAT]]   (cargo xtask campaign --bench [RUNS [REPEAT]])

RUNS rest-to-rest moves of 1 m (boundary layer, minimax without overshoot,
friction level uniform on [0.2, 0.4], one plant seed per run, 1 ms steps,
ending 0.5 s after settling) three ways:
1. a plain fmpy script, one loop after the other in this process: each FMU
   extracted and loaded once, fresh instances per run (the fair baseline;
   loading the library per run costs more);
2. the campaign's own loop (rtoc_campaign.loop) one after the other in this
   process, no engine;
3. the campaign engine on a LocalCluster of 1 worker, 4. of all cores.
Prints closed loops per second per core for each and the engine's overhead
per run: the extra core-seconds per run of 3 against 2 (the check of the
start values, tasks, pickling, Parquet parts), with the cluster's start-up and
the report timed apart.
The plain script's T must equal the engine's, run for run. Each wall time is
the best of REPEAT (default 3): the machine may be shared.
"""

import math
import os
import sys
import tempfile
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from .config import default_fmu_dir, load_config
from .engine import cluster, fmu_blobs, run_campaign, run_task, spec
from .report import write_report

CONFIG = """
[campaign]
name = "bench"
samples = {runs}
batch = 8
[run]
step = 1e-3
stop_time = 10.0
hold = 0.5
[shared]
nu_min = 0.2
nu_max = 0.4
[controller]
structure = "closed_loop_boundary_layer"
rule = "minimax_no_overshoot"
target_position = 1.0
"""


def plain_fmpy(fmu_dir, seeds, h=1e-3, stop=10.0, hold=0.5):
    """The loops of the campaign, written as a user would in a plain script."""
    slaves = {}
    for name in ("TimeOptimalController", "RandomFrictionPlant"):
        path = os.path.join(fmu_dir, f"{name}.fmu")
        md = read_model_description(path)
        s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                      modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        slaves[name] = (s, {v.name: v.valueReference for v in md.modelVariables}, md)
    c, cv, cmd = slaves["TimeOptimalController"]
    p, pv, _ = slaves["RandomFrictionPlant"]
    structure = next(v for v in cmd.modelVariables if v.name == "structure")
    layer = int(next(i.value for i in structure.declaredType.items if i.name == "closed_loop_boundary_layer"))
    rule = next(v for v in cmd.modelVariables if v.name == "rule")
    minimax = int(next(i.value for i in rule.declaredType.items if i.name == "minimax_no_overshoot"))
    times = []
    for seed in seeds:
        for s in (c, p):
            s.instantiate()
            s.setupExperiment(startTime=0.0, stopTime=stop)
            s.enterInitializationMode()
        c.setInteger([cv["structure"], cv["rule"]], [layer, minimax])
        c.setReal([cv["nu_min"], cv["nu_max"], cv["target_position"]], [0.2, 0.4, 1.0])
        p.setReal([pv["nu_min"], pv["nu_max"]], [0.2, 0.4])
        p.setInteger([pv["seed"]], [seed])
        for s in (c, p):
            s.exitInitializationMode()
        x_vr, c_in, c_out, f_in = [pv["position"], pv["velocity"]], [cv["position"], cv["velocity"]], \
            [cv["force"]], [pv["force"]]
        entered = None
        n = int(math.floor(stop / h + 1e-9))
        for k in range(n + 1):
            t = k * h
            x1, x2 = p.getReal(x_vr)
            c.setReal(c_in, [x1, x2])
            (force,) = c.getReal(c_out)
            if abs(x1 - 1.0) <= 1e-3 and abs(x2) <= 1e-3:
                entered = t if entered is None else entered
                if t - entered >= hold - 1e-12:
                    break
            else:
                entered = None
            p.setReal(f_in, [force])
            c.doStep(t, h)
            p.doStep(t, h)
        times.append(entered)
        for s in (c, p):
            s.terminate()
            s.fmi2FreeInstance(s.component)
    return times


def best(f, repeat):
    """The fastest of `repeat` calls (the machine may be shared): (seconds, result)."""
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        r = f()
        wall = time.perf_counter() - t0
        if out is None or wall < out[0]:
            out = (wall, r)
    return out


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    runs = int(argv[0]) if argv else 64
    repeat = int(argv[1]) if len(argv) > 1 else 3
    cores = os.cpu_count() or 1
    fmu_dir = str(default_fmu_dir())
    campaign = load_config(CONFIG.format(runs=runs), fmu_dir=fmu_dir)
    seeds = campaign.plan["seed"].tolist()
    records, sp, blobs = campaign.plan.to_dict("records"), spec(campaign), fmu_blobs(campaign)

    plain, plain_T = best(lambda: plain_fmpy(fmu_dir, seeds), repeat)
    own, (_, own_rows) = best(lambda: run_task(0, records, sp, blobs), repeat)

    results = {}
    for workers in sorted({1, cores}):
        t0 = time.perf_counter()
        client, lc = cluster(None, workers)
        startup = time.perf_counter() - t0
        try:
            with tempfile.TemporaryDirectory() as out:
                wall, r = best(lambda: run_campaign(campaign, out, client=client, progress=False,
                                                    report=False, fresh=True), repeat)
                results[workers] = (wall, startup, r.rows)
                t0 = time.perf_counter()
                write_report(r.rows, out, campaign.group_keys, campaign.name)
                report = time.perf_counter() - t0
        finally:
            client.close()
            lc.close()

    rows = results[1][2]
    assert rows["T"].tolist() == plain_T, "the plain script and the engine disagree"
    assert [r["T"] for r in own_rows] == plain_T
    print(f"{runs} closed loops of 1 m, 1 ms steps, mean {rows['end_time'].mean():.2f} s simulated "
          f"({rows['end_time'].mean() / 1e-3:.0f} steps) each, {cores} cores, best of {repeat}")
    print("| how | workers | wall (s) | closed loops/s | per core |")
    print("| --- | --: | --: | --: | --: |")
    print(f"| plain fmpy script, one after the other | 1 | {plain:.2f} | {runs / plain:.2f} | {runs / plain:.2f} |")
    print(f"| the campaign's loop, one after the other, no engine | 1 | {own:.2f} | {runs / own:.2f} | "
          f"{runs / own:.2f} |")
    for w, (wall, startup, _) in results.items():
        print(f"| campaign engine, LocalCluster | {w} | {wall:.2f} | {runs / wall:.2f} | {runs / wall / w:.2f} |")
    one = results[1][0]
    print(f"engine overhead per run (1 worker against the same loop without it): "
          f"{1e3 * (one - own) / runs:.2f} ms ({100 * (one - own) / own:.1f} % of a run)")
    for w, (wall, _, rows_w) in results.items():
        inside = rows_w["wall_time"].sum()
        print(f"{w} worker(s): {inside:.2f} core-s inside the runs on the workers "
              f"({1e3 * inside / runs:.1f} ms per run), {1e3 * (wall * w - inside) / runs:.2f} core-ms "
              "per run outside them")
    for w, (_, startup, _) in results.items():
        print(f"LocalCluster start-up with {w} worker(s): {startup:.2f} s (not in the wall times)")
    print(f"the report (Markdown + PNG) of {runs} rows: {report:.2f} s (not in the wall times)")


if __name__ == "__main__":
    main()
