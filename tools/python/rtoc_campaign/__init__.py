"""Monte Carlo campaigns of the two FMUs: the time distribution of the closed
loop over the friction uncertainty, on a dask.distributed cluster.

    from rtoc_campaign import load_config, run_campaign
    campaign = load_config("campaign.toml")        # checked against the FMUs
    result = run_campaign(campaign, "target/campaign/axis")
    result.rows                                    # a pandas DataFrame, one row per run

Module map:
* `config`: the TOML file -> a checked `Campaign` (the FMUs' parameters, what
  varies and how) and its fixed list of runs; `ConfigError` names the key.
* `oracle`: T*, the time-optimal manoeuvre time of the true friction level.
* `loop`: one closed loop of the FMUs through fmpy and its measurements.
* `engine`: tasks of many runs on dask.distributed, Parquet parts, resume.
* `report`: the summary (Markdown, PNG) of a results file.
* `bench`: throughput against a plain fmpy loop (`python -m rtoc_campaign.bench`).
"""

from .config import Campaign, ConfigError, load_config
from .engine import Result, run_campaign

__all__ = ["Campaign", "ConfigError", "Result", "load_config", "run_campaign"]
