"""The summary of a campaign: OUT/report.md and OUT/report.png.

Per group (a point of the grid: the `list` and `range` axes) and over all
runs: the number of runs, the share that settled, mean, 99th percentile and
largest T/T*, the probability of an overshoot, the mean number of sign
changes; the figure is the histogram and the empirical CDF of T/T*, one curve
per group (per value of the first axis with at most 8 values when there are
more than 8 groups).
"""

import math
import pathlib

import numpy as np
import pandas as pd


def summary(rows, group_keys):
    def stats(df):
        r = df["T_ratio"].to_numpy(dtype=float)
        r = r[np.isfinite(r)]
        return {
            "runs": len(df),
            "settled": float(df["settled"].mean()) if len(df) else math.nan,
            "mean T/T*": float(r.mean()) if r.size else math.nan,
            "p99 T/T*": float(np.percentile(r, 99)) if r.size else math.nan,
            "max T/T*": float(r.max()) if r.size else math.nan,
            "P(overshoot)": float((df["overshoot"] > 0.0).mean()) if len(df) else math.nan,
            "mean T (s)": float(df["T"].mean()),
            "sign changes": float(df["sign_changes"].mean()),
            "errors": int((df["error"] != "").sum()),
        }

    table = []
    if group_keys:
        for values, df in rows.groupby(group_keys, sort=False, dropna=False):
            values = values if isinstance(values, tuple) else (values,)
            table.append(dict(zip(group_keys, values)) | stats(df))
    table.append({k: "all" for k in group_keys} | stats(rows))
    return pd.DataFrame(table)


def markdown_table(df):
    def fmt(v):
        if isinstance(v, float):
            return "—" if math.isnan(v) else f"{v:.4g}"
        return str(v)

    head = "| " + " | ".join(df.columns) + " |"
    rule = "| " + " | ".join("---" for _ in df.columns) + " |"
    body = ["| " + " | ".join(fmt(v) for v in rec) + " |" for rec in df.itertuples(index=False)]
    return "\n".join([head, rule, *body])


def figure(rows, group_keys, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_h, ax_c) = plt.subplots(1, 2, figsize=(11, 4.2))
    # one curve per group; with more than 8, per value of the first axis that has at most 8
    keys = list(group_keys)
    if keys and rows.groupby(keys, sort=False).ngroups > 8:
        keys = next(([k] for k in keys if rows[k].nunique() <= 8), [])
    groups = list(rows.groupby(keys, sort=False)) if keys else [("all runs", rows)]
    group_keys = keys
    # T/T*, or T itself where no oracle applies (oracle.kind = "none")
    col, label_x = ("T_ratio", "T / T*") if np.isfinite(rows["T_ratio"]).any() else ("T", "T (s)")
    finite = rows[col][np.isfinite(rows[col])]
    bins = np.linspace(finite.min(), finite.max(), 40) if len(finite) and finite.max() > finite.min() else 20
    for label, df in groups:
        r = np.sort(df[col].to_numpy(dtype=float))
        r = r[np.isfinite(r)]
        if not r.size:
            continue
        name = label if isinstance(label, str) else ", ".join(
            f"{k.split('.', 1)[1]}={v:g}" if isinstance(v, float) else f"{k.split('.', 1)[1]}={v}"
            for k, v in zip(group_keys, label if isinstance(label, tuple) else (label,)))
        ax_h.hist(r, bins=bins, histtype="step", label=name)
        ax_c.step(r, np.arange(1, r.size + 1) / r.size, where="post", label=name)
    for ax in (ax_h, ax_c):
        ax.set_xlabel(label_x)
        ax.grid(alpha=0.3)
    ax_h.set_ylabel("runs")
    ax_h.set_title(f"histogram of {label_x}")
    ax_c.set_ylabel(f"P({label_x.split(' (')[0]} <= x)")
    ax_c.set_title(f"empirical CDF of {label_x}")
    ax_c.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_report(rows, out, group_keys, name="campaign"):
    out = pathlib.Path(out)
    table = summary(rows, group_keys)
    png = out / "report.png"
    figure(rows, group_keys, png)
    settled = rows["settled"].mean()
    text = f"""# Campaign `{name}`

{len(rows)} closed loops; {settled:.1%} settled within the tolerances before the end of the run.
T is the settling time measured on the plant's state, T* the time-optimal
manoeuvre time of the run's true friction level, T/T* >= 1 up to the
sampling (`T/T*` is empty where no oracle applies or the run did not settle).
The rows are in `runs.parquet`.

{markdown_table(table)}

![histogram and CDF of T/T* (of T without an oracle)](report.png)
"""
    path = out / "report.md"
    path.write_text(text)
    return path
