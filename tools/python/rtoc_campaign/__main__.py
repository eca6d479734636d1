"""`python -m rtoc_campaign CONFIG [options]`: run a campaign file.

Exit status 0 when every run is written, 2 for a refused file (the message
names the key), 130 when interrupted (the same command resumes), 1 for
anything else.
"""

import argparse
import pathlib
import sys

from .config import ConfigError, load_config
from .engine import CampaignError, run_campaign


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m rtoc_campaign",
                                 description="Monte Carlo campaign of the two FMUs on dask.distributed")
    ap.add_argument("config", help="the campaign file (TOML)")
    ap.add_argument("--out", help="output directory (default target/campaign/<name>)")
    ap.add_argument("--scheduler", help="address of a running dask scheduler, e.g. tcp://host:8786 "
                    "(default: a LocalCluster on this machine)")
    ap.add_argument("--workers", type=int, help="LocalCluster worker processes (default: all cores)")
    ap.add_argument("--fmu-dir", help="where the .fmu files are (default $RTOC_FMU_DIR or target/fmu)")
    ap.add_argument("--fresh", action="store_true", help="discard the results in --out and start over")
    ap.add_argument("--check", action="store_true", help="check the file and print the plan; run nothing")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    ap.add_argument("--engine", choices=("native", "fmpy"),
                    help="the loop: native (Rust, the default) or fmpy (the reference); the same rows")
    a = ap.parse_args(argv)
    out = None
    try:
        campaign = load_config(a.config, fmu_dir=a.fmu_dir)
        if a.check:
            print(f"{a.config}: {len(campaign.plan)} runs in {campaign.n_tasks} tasks; "
                  f"varied: {', '.join(campaign.keys) or 'nothing'}")
            return 0
        root = pathlib.Path(__file__).resolve().parents[3]
        out = pathlib.Path(a.out) if a.out else root / "target" / "campaign" / campaign.name
        result = run_campaign(campaign, out, scheduler=a.scheduler, workers=a.workers,
                              progress=not a.no_progress, fresh=a.fresh, engine=a.engine)
    except ConfigError as e:
        print(f"campaign: refused: {e}", file=sys.stderr)
        return 2
    except CampaignError as e:
        print(f"campaign: error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        if out is None:
            return 130
        parts = len(list((out / "parts").glob("task-*.parquet")))
        print(f"campaign: interrupted with {parts} of {campaign.n_tasks} tasks written to {out}; "
              "the same command resumes", file=sys.stderr)
        return 130
    r = result.rows
    head = f"{len(r)} runs ({result.resumed_tasks} tasks found done, {result.computed_tasks} run now, " \
           f"{result.elapsed:.1f} s): "
    if r["T_ratio"].notna().any():
        head += f"mean T/T* {r['T_ratio'].mean():.4f}, p99 {r['T_ratio'].quantile(0.99):.4f}"
    else:
        head += f"mean T {r['T'].mean():.4f} s, p99 {r['T'].quantile(0.99):.4f} s (no oracle)"
    print(f"{head}, P(overshoot) {(r['overshoot'] > 0).mean():.3f}, settled {r['settled'].mean():.1%}")
    print(f"rows: {result.parquet}\nreport: {result.report}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
