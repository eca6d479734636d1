"""A campaign file (TOML) -> a checked `Campaign` and its fixed list of runs.

Everything is checked here, once, before any run: every name against the
FMUs' model descriptions, every value against the variable's type, declared
range and enumeration items, every way of varying against its own rules, the
stop rule and the oracle's conditions. A `ConfigError` names the key
(`controller.nu_maxx`, `vary."plant.nu_max"`, `run.step`, ...).

The runs are a grid (the cartesian product of the `list` and `range` axes, in
the order written) times `campaign.samples` samples. Sample k of every grid
point uses the same plant seed (`campaign.first_seed + k`, unless
`plant.seed` is varied itself) and the same draws of the `distribution` axes
(a generator seeded with `[campaign.seed, k]`): common random numbers, so the
groups are compared on the same friction realisations.
"""

import difflib
import hashlib
import itertools
import json
import math
import os
import pathlib
import tomllib
import zipfile
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from fmpy import read_model_description

CONTROLLER, PLANT = "TimeOptimalController", "RandomFrictionPlant"
SCOPES = {"controller": CONTROLLER, "plant": PLANT}
# the closed loop's connections: set by the master at every step, never by the user
CONNECTED = {("controller", "position"), ("controller", "velocity"), ("plant", "force")}
SECTIONS = {"campaign", "run", "oracle", "shared", "controller", "plant", "vary"}
CAMPAIGN_KEYS = {"name", "seed", "samples", "first_seed", "batch"}
RUN_KEYS = {"step", "stop_time", "hold", "engine"}
ENGINES = ("native", "fmpy")
ORACLE_KINDS = {"closed_form", "none"}
DISTRIBUTIONS = {
    "uniform": {"low", "high"},
    "loguniform": {"low", "high"},
    "normal": {"mean", "std"},  # optional low/high: truncated by rejection
}


class ConfigError(ValueError):
    """A campaign file that cannot run; the message names the key."""


def default_fmu_dir():
    root = pathlib.Path(__file__).resolve().parents[3]
    return pathlib.Path(os.environ.get("RTOC_FMU_DIR", root / "target" / "fmu"))


@dataclass
class Variable:
    name: str
    type: str
    causality: str
    min: float | None
    max: float | None
    start: object
    items: dict  # enumeration item name -> number

    def describe_range(self):
        lo = "-inf" if self.min is None else f"{self.min:g}"
        hi = "inf" if self.max is None else f"{self.max:g}"
        return f"[{lo}, {hi}]"


def variables(path):
    md = read_model_description(str(path))
    out = {}
    for v in md.modelVariables:
        dt = v.declaredType
        items = {i.name: int(i.value) for i in dt.items} if (dt is not None and v.type == "Enumeration") else {}
        lo = v.min if v.min is not None else (getattr(dt, "min", None) if dt is not None else None)
        hi = v.max if v.max is not None else (getattr(dt, "max", None) if dt is not None else None)
        out[v.name] = Variable(v.name, v.type, v.causality,
                               None if lo is None else float(lo), None if hi is None else float(hi),
                               v.start, items)
    return md, out


@dataclass
class Axis:
    """One varied parameter: `kind` is list, range or distribution."""

    key: str  # "controller.rule", "plant.mass" or "shared.mass"
    kind: str
    values: list = field(default_factory=list)  # list and range
    dist: dict = field(default_factory=dict)  # distribution


@dataclass
class Campaign:
    """A checked campaign: fixed parameters per FMU, the axes, the plan of runs."""

    name: str
    path: pathlib.Path | None
    fmu_dir: pathlib.Path
    seed: int
    samples: int
    first_seed: int
    batch: int
    step: float
    stop_time: float
    hold: float
    oracle: str
    fixed: dict  # scope -> {name: value}, shared already applied
    axes: list
    plan: pd.DataFrame  # one row per run: run, group, sample, seed, every axis key
    fingerprint: str = ""
    engine: str = "native"  # the loop: "native" (Rust) or "fmpy" (the reference); the same rows

    @property
    def keys(self):
        return [a.key for a in self.axes]

    @property
    def group_keys(self):
        """The grid's axes (list and range): what the report groups by."""
        return [a.key for a in self.axes if a.kind != "distribution"]

    def params(self, row):
        """The start values of both FMUs for one run (a plan row as a dict)."""
        out = {s: dict(v) for s, v in self.fixed.items()}
        for a in self.axes:
            scope, name = a.key.split(".", 1)
            for s in targets(scope, name, self.vars):
                out[s][name] = row[a.key]
        if not any(a.key == "plant.seed" or a.key == "shared.seed" for a in self.axes):
            out["plant"]["seed"] = int(row["seed"])
        return out

    def tasks(self):
        """The plan cut into tasks of `batch` consecutive runs: (index, records)."""
        records = self.plan.to_dict("records")
        for i in range(0, len(records), self.batch):
            yield i // self.batch, records[i:i + self.batch]

    @property
    def n_tasks(self):
        return math.ceil(len(self.plan) / self.batch)

    vars: dict = field(default_factory=dict, repr=False)  # scope -> {name: Variable}


def targets(scope, name, vars):
    """The FMUs a key sets: one, or for `shared` every FMU that has the name."""
    if scope == "shared":
        return [s for s in SCOPES if name in vars[s]]
    return [scope]


def load_config(path_or_text, fmu_dir=None):
    """Reads and checks a campaign file (a path, or TOML text)."""
    path = None
    if isinstance(path_or_text, (str, os.PathLike)) and "\n" not in str(path_or_text):
        path = pathlib.Path(path_or_text)
        try:
            text = path.read_text()
        except OSError as e:
            raise ConfigError(f"cannot read the campaign file {path}: {e}") from None
    else:
        text = str(path_or_text)
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{path or 'campaign'}: not valid TOML: {e}") from None
    return from_dict(doc, fmu_dir=fmu_dir, path=path)


def from_dict(doc, fmu_dir=None, path=None):
    fmu_dir = pathlib.Path(fmu_dir) if fmu_dir else default_fmu_dir()
    for s in doc:
        if s not in SECTIONS:
            raise ConfigError(f"[{s}]: unknown section (known: {', '.join(sorted(SECTIONS))})")
    vars = {}
    for scope, model in SCOPES.items():
        fmu = fmu_dir / f"{model}.fmu"
        if not fmu.exists():
            raise ConfigError(f"{fmu} not found: run `cargo xtask build` first")
        vars[scope] = variables(fmu)[1]

    camp = table(doc, "campaign")
    unknown(camp, CAMPAIGN_KEYS, "campaign")
    seed = integer(camp.get("seed", 0), "campaign.seed")
    samples = integer(camp.get("samples", 1), "campaign.samples", lo=1)
    first_seed = integer(camp.get("first_seed", 1), "campaign.first_seed")
    batch = integer(camp.get("batch", 25), "campaign.batch", lo=1)
    name = str(camp.get("name", path.stem if path else "campaign"))

    run = table(doc, "run")
    unknown(run, RUN_KEYS, "run")
    step = positive(run.get("step", 1e-3), "run.step")
    stop_time = positive(run.get("stop_time", 10.0), "run.stop_time")
    hold = number(run.get("hold", 0.5), "run.hold")
    if hold < 0.0:
        raise ConfigError(f"run.hold = {hold}: must be >= 0 (s)")
    if step > stop_time:
        raise ConfigError(f"run.step = {step} is longer than run.stop_time = {stop_time}")
    engine = run.get("engine", "native")
    if engine not in ENGINES:
        raise ConfigError(f"run.engine = {engine!r}: must be one of {', '.join(ENGINES)}")

    oracle = table(doc, "oracle")
    unknown(oracle, {"kind"}, "oracle")
    kind = oracle.get("kind", "closed_form")
    if kind not in ORACLE_KINDS:
        raise ConfigError(f"oracle.kind = {kind!r}: must be one of {', '.join(sorted(ORACLE_KINDS))}")

    fixed = {s: {} for s in SCOPES}
    for name_, value in table(doc, "shared").items():
        hit = targets("shared", name_, vars)
        if not hit:
            raise unknown_name("shared", name_, vars)
        for s in hit:
            fixed[s][name_] = check_value(vars[s][name_], value, f"shared.{name_}", s)
    for scope in SCOPES:
        for name_, value in table(doc, scope).items():
            var = lookup(scope, name_, vars)
            fixed[scope][name_] = check_value(var, value, f"{scope}.{name_}", scope)

    axes = [axis(key, spec, vars) for key, spec in flatten(table(doc, "vary"))]
    seen = {}
    for a in axes:
        scope, name_ = a.key.split(".", 1)
        for s in targets(scope, name_, vars):
            if (s, name_) in seen:
                raise ConfigError(f"vary.{a.key!r}: {s}.{name_} is already varied by vary.{seen[(s, name_)]!r}")
            seen[(s, name_)] = a.key

    plan = make_plan(axes, samples, seed, first_seed)
    c = Campaign(name=name, path=path, fmu_dir=fmu_dir, seed=seed, samples=samples,
                 first_seed=first_seed, batch=batch, step=step, stop_time=stop_time, hold=hold,
                 oracle=kind, fixed=fixed, axes=axes, plan=plan, vars=vars, engine=engine)
    if kind == "closed_form":
        check_closed_form(c)
    c.fingerprint = fingerprint(c)
    return c


# ---------------------------------------------------------------------------
# Keys and values.


def table(doc, name):
    t = doc.get(name, {})
    if not isinstance(t, dict):
        raise ConfigError(f"{name}: must be a table ([{name}])")
    return t


def unknown(t, known, section):
    for k in t:
        if k not in known:
            close = difflib.get_close_matches(k, known, n=1)
            hint = f" (did you mean {section}.{close[0]}?)" if close else f" (known: {', '.join(sorted(known))})"
            raise ConfigError(f"{section}.{k}: unknown key{hint}")


def unknown_name(scope, name, vars):
    pool = set(vars["controller"]) | set(vars["plant"]) if scope == "shared" else set(vars[scope])
    close = difflib.get_close_matches(name, pool, n=1)
    hint = f"; did you mean {scope}.{close[0]}?" if close else ""
    where = "either FMU" if scope == "shared" else SCOPES[scope]
    return ConfigError(f"{scope}.{name}: no such parameter in {where}'s model description{hint}")


def lookup(scope, name, vars):
    if name not in vars[scope]:
        raise unknown_name(scope, name, vars)
    var = vars[scope][name]
    if (scope, name) in CONNECTED:
        raise ConfigError(f"{scope}.{name}: set by the closed loop at every step (a connected input), not by the campaign")
    if var.causality not in ("parameter", "input"):
        raise ConfigError(f"{scope}.{name}: an {var.causality} of {SCOPES[scope]}, not a parameter")
    return var


def number(value, key):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{key} = {value!r}: must be a number")
    return float(value)


def positive(value, key):
    v = number(value, key)
    if not (v > 0.0 and math.isfinite(v)):
        raise ConfigError(f"{key} = {value!r}: must be a finite number > 0")
    return v


def integer(value, key, lo=None):
    if isinstance(value, bool) or not isinstance(value, int):
        raise ConfigError(f"{key} = {value!r}: must be an integer")
    if lo is not None and value < lo:
        raise ConfigError(f"{key} = {value}: must be >= {lo}")
    return value


def check_value(var, value, key, scope):
    """The value as it goes into the FMU's start values; enumerations stay item names."""
    if (scope, var.name) in CONNECTED or var.causality not in ("parameter", "input"):
        lookup(scope, var.name, {scope: {var.name: var}})
    if var.type == "Real":
        v = number(value, key)
        if not math.isfinite(v):
            raise ConfigError(f"{key} = {value!r}: must be finite")
        in_range(var, v, key)
        return v
    if var.type == "Integer":
        v = integer(value, key)
        in_range(var, v, key)
        return v
    if var.type == "Boolean":
        if not isinstance(value, bool):
            raise ConfigError(f"{key} = {value!r}: must be true or false")
        return value
    if var.type == "Enumeration":
        if value not in var.items:
            raise ConfigError(f"{key} = {value!r}: not an item of {var.name} "
                              f"(one of: {', '.join(var.items)})")
        return value
    if not isinstance(value, str):
        raise ConfigError(f"{key} = {value!r}: must be a string")
    return value


def in_range(var, v, key):
    if (var.min is not None and v < var.min) or (var.max is not None and v > var.max):
        raise ConfigError(f"{key} = {v!r}: outside the range {var.describe_range()} of {var.name}")


# ---------------------------------------------------------------------------
# What varies and how.


def flatten(vary):
    """`[vary]` keys as "scope.name": quoted ("plant.mass" = ...) or dotted
    (plant.mass = ..., a nested table in TOML); a bare name means shared."""
    for key, spec in vary.items():
        if key in SCOPES or key == "shared":
            if not isinstance(spec, dict) or spec.keys() & {"values", "range", "distribution"}:
                raise ConfigError(f"vary.{key}: give a parameter, e.g. vary.\"{key}.mass\"")
            for name, sub in spec.items():
                yield f"{key}.{name}", sub
        elif "." in key:
            yield key, spec
        else:
            yield f"shared.{key}", spec


def axis(key, spec, vars):
    where = f"vary.{key!r}"
    scope, name = key.split(".", 1)
    if scope not in SCOPES and scope != "shared":
        raise ConfigError(f"{where}: {scope!r} is neither controller, plant nor shared")
    hit = targets(scope, name, vars)
    if not hit:
        raise unknown_name(scope, name, vars)
    var_list = [lookup(s, name, vars) for s in hit]
    var = var_list[0]
    if isinstance(spec, list):
        spec = {"values": spec}
    if not isinstance(spec, dict):
        raise ConfigError(f"{where} = {spec!r}: a single value does not vary; set it in [{scope}], "
                          "or give a list, a range or a distribution")
    kinds = spec.keys() & {"values", "range", "distribution"}
    if len(kinds) != 1:
        raise ConfigError(f"{where}: give exactly one of values = [...], range = [start, stop] "
                          "or distribution = \"...\"")
    kind = kinds.pop()
    if kind == "values":
        unknown(spec, {"values"}, where)
        values = spec["values"]
        if not isinstance(values, list) or not values:
            raise ConfigError(f"{where}: values must be a non-empty list")
        checked = [check_all(var_list, hit, v, f"{where}[{i}]") for i, v in enumerate(values)]
        return Axis(key, "list", values=checked)
    if kind == "range":
        unknown(spec, {"range", "num", "step"}, where)
        r = spec["range"]
        if not (isinstance(r, list) and len(r) == 2):
            raise ConfigError(f"{where}: range must be [start, stop]")
        if var.type not in ("Real", "Integer"):
            raise ConfigError(f"{where}: a range needs a Real or Integer parameter; {var.name} is {var.type}")
        start, stop = (number(x, f"{where}.range") for x in r)
        if not start < stop:
            raise ConfigError(f"{where}: invalid range [{r[0]}, {r[1]}]: start must be below stop")
        if ("num" in spec) == ("step" in spec):
            raise ConfigError(f"{where}: give either num (points, ends included) or step")
        if "num" in spec:
            num = integer(spec["num"], f"{where}.num", lo=2)
            values = np.linspace(start, stop, num)
        else:
            st = positive(spec["step"], f"{where}.step")
            values = start + st * np.arange(math.floor((stop - start) / st + 1e-9) + 1)
        if var.type == "Integer":
            if any(v != round(v) for v in values):
                raise ConfigError(f"{where}: {var.name} is an Integer; the range must give whole numbers")
            values = [int(round(v)) for v in values]
        else:
            values = [float(round(v, 12)) for v in values]  # 1.6, not 1.5999999999999999
        for v in values[:1] + values[-1:]:
            for vv, s in zip(var_list, hit):
                if (vv.min is not None and v < vv.min) or (vv.max is not None and v > vv.max):
                    raise ConfigError(f"{where}: invalid range [{r[0]}, {r[1]}]: {v:g} is outside "
                                      f"the range {vv.describe_range()} of {s}.{name}")
        return Axis(key, "range", values=values)
    return distribution_axis(key, spec, var_list, hit, where)


def check_all(var_list, hit, value, key):
    out = None
    for var, s in zip(var_list, hit):
        out = check_value(var, value, key, s)
    return out


def distribution_axis(key, spec, var_list, hit, where):
    name = spec["distribution"]
    if name not in DISTRIBUTIONS:
        raise ConfigError(f"{where}: unknown distribution {name!r} (one of: {', '.join(DISTRIBUTIONS)})")
    if any(v.type != "Real" for v in var_list):
        raise ConfigError(f"{where}: a distribution needs a Real parameter; use values = [...] for "
                          f"{var_list[0].name} ({var_list[0].type})")
    need = DISTRIBUTIONS[name]
    allowed = need | ({"low", "high"} if name == "normal" else set())
    unknown(spec, allowed | {"distribution"}, where)
    for k in need:
        if k not in spec:
            raise ConfigError(f"{where}: the {name} distribution needs {k}")
    d = {"distribution": name} | {k: number(spec[k], f"{where}.{k}") for k in allowed if k in spec}
    if name == "normal" and not d["std"] > 0.0:
        raise ConfigError(f"{where}.std = {d['std']}: must be > 0")
    lo, hi = d.get("low", -math.inf), d.get("high", math.inf)
    if not lo < hi:
        raise ConfigError(f"{where}: invalid range: low = {lo} must be below high = {hi}")
    if name == "loguniform" and not lo > 0.0:
        raise ConfigError(f"{where}.low = {lo}: a loguniform distribution needs low > 0")
    for var, s in zip(var_list, hit):
        if (var.min is not None and lo < var.min) or (var.max is not None and hi > var.max):
            what = "unbounded normal draws" if name == "normal" and "low" not in d else f"[{lo:g}, {hi:g}]"
            raise ConfigError(f"{where}: invalid range: {what} leave the range {var.describe_range()} "
                              f"of {s}.{var.name}" + ("; give low and high to truncate" if name == "normal" else ""))
    if name == "normal":
        # rejection must terminate: the window has to hold some mass of the normal
        if (lo - d["mean"]) / d["std"] > 6 or (hi - d["mean"]) / d["std"] < -6:
            raise ConfigError(f"{where}: [low, high] is too far from the mean to draw from")
    return Axis(key, "distribution", dist=d)


def draw(d, rng):
    name = d["distribution"]
    if name == "uniform":
        return float(rng.uniform(d["low"], d["high"]))
    if name == "loguniform":
        return float(math.exp(rng.uniform(math.log(d["low"]), math.log(d["high"]))))
    lo, hi = d.get("low", -math.inf), d.get("high", math.inf)
    while True:
        x = float(rng.normal(d["mean"], d["std"]))
        if lo <= x <= hi:
            return x


def make_plan(axes, samples, seed, first_seed):
    grid = [a for a in axes if a.kind != "distribution"]
    dists = [a for a in axes if a.kind == "distribution"]
    # the draws of sample k, the same at every grid point
    draws = []
    for k in range(samples):
        rng = np.random.default_rng([seed, k])
        draws.append({a.key: draw(a.dist, rng) for a in dists})
    rows = []
    for g, point in enumerate(itertools.product(*[a.values for a in grid])):
        for k in range(samples):
            row = {"run": len(rows), "group": g, "sample": k, "seed": first_seed + k}
            row.update(zip([a.key for a in grid], point))
            row.update(draws[k])
            rows.append(row)
    plan = pd.DataFrame(rows)
    for key in ("plant.seed", "shared.seed"):
        if key in plan:
            plan["seed"] = plan[key].astype(int)
    return plan


# ---------------------------------------------------------------------------
# The oracle's conditions, and the campaign's identity for resuming.


def start_value(c, scope, name):
    var = c.vars[scope][name]
    if var.type == "Enumeration":
        number_ = int(var.start)
        return next(k for k, v in var.items.items() if v == number_)
    return float(var.start) if var.type == "Real" else var.start


def check_closed_form(c):
    """The oracle's T* and T_bound hold for a constant level, rest to rest (T*
    in closed form for Coulomb friction, by quadrature for the other shapes,
    without the plant's dead time and lag; T_bound behind them)."""
    conditions = [
        ("plant", "process", lambda v: v == "constant", "constant"),
        ("plant", "velocity_start", lambda v: v == 0.0, "0 (a start at rest)"),
        ("controller", "target_velocity", lambda v: v == 0.0, "0 (a rest target)"),
    ]
    for scope, name, ok, wanted in conditions:
        key = axis_key(c, scope, name)
        values = c.plan[key].unique() if key else [c.fixed[scope].get(name, start_value(c, scope, name))]
        for v in values:
            if not ok(v):
                where = f"vary.{key!r}" if key else f"{scope}.{name}"
                raise ConfigError(
                    f"oracle.kind = \"closed_form\": {where} = {v!r}, but the oracle's T* needs "
                    f"{name} = {wanted}; no other oracle is built in, so set oracle.kind = \"none\" "
                    "(T and the other measurements are still recorded)")
    # breakaway at |u| = 1 needs stiction nu_max < 1, and a move needs a distance
    for _, row in c.plan.iterrows() if len(c.plan) <= 2000 else c.plan.sample(2000, random_state=0).iterrows():
        p = c.params(row)
        pl = p["plant"]
        stiction = pl.get("stiction", start_value(c, "plant", "stiction"))
        nu_max = pl.get("nu_max", start_value(c, "plant", "nu_max"))
        # a level outside (-1, 1) is the FMU's to refuse (naming it), below
        if stiction * max(nu_max, 0.0) >= 1.0 and nu_max < 1.0:
            raise ConfigError(f"oracle.kind = \"closed_form\": plant.stiction * plant.nu_max = "
                              f"{stiction * nu_max:g} >= 1: the body may never break away")
        x0 = pl.get("position_start", start_value(c, "plant", "position_start"))
        target = p["controller"].get("target_position", start_value(c, "controller", "target_position"))
        if target == x0:
            raise ConfigError(f"controller.target_position = {target} equals plant.position_start: "
                              "a run with nothing to do (T* = 0)")


def axis_key(c, scope, name):
    for a in c.axes:
        s, n = a.key.split(".", 1)
        if n == name and (s == scope or s == "shared"):
            return a.key
    return None


def fingerprint(c):
    """What makes two campaigns give the same rows: the runs, the fixed values,
    the loop's settings and the FMUs' binaries."""
    h = hashlib.sha256()
    h.update(json.dumps({"fixed": c.fixed, "step": c.step, "stop_time": c.stop_time,
                         "hold": c.hold, "oracle": c.oracle, "batch": c.batch,
                         "axes": [a.key for a in c.axes]}, sort_keys=True, default=str).encode())
    h.update(c.plan.to_csv(index=False).encode())
    for model in SCOPES.values():
        with zipfile.ZipFile(c.fmu_dir / f"{model}.fmu") as z:
            for n in sorted(z.namelist()):
                if n.startswith("binaries/") or n == "modelDescription.xml":
                    h.update(n.encode())
                    h.update(z.read(n))
    from . import native  # the loop's binary too, where it is built

    try:
        h.update(native.blob())
    except native.NativeMissing:
        pass
    return h.hexdigest()
