"""The bad-input battery from fmpy: the cases of crates/reliability (generated
from the model descriptions plus crates/reliability/bad_input.json), each
answered with fmi2Error (fmi3Error) and a logged message naming the variable,
the value and the allowed range; after fmi2Reset (fmi3Reset) the same
instance runs a good simulation identical to a fresh instance's. The same
cases run against the FMI 2.0 and the FMI 3.0 builds, and against the
rotational twins (FMI 2.0), whose messages name the twins' variables: the
cases of bad_input.json are put in the twin's names by `Slaves.say`.
"""

import json
import math
import sys
from decimal import Decimal

import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException

from conftest import NAMES, ROOT, TWINS, VERSIONS, Logged, fmi_name, fmu_path

CASES_FILE = ROOT / "crates" / "reliability" / "bad_input.json"


def rust(x):
    """A number as the FMUs print it (Rust's `Display` of f64: shortest
    round-trip digits, never an exponent)."""
    if isinstance(x, int):
        return str(x)
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    s = format(Decimal(repr(x)), "f")
    if "." in s:
        s = s.rstrip("0").rstrip(".")
    return "0" if s in ("", "-0") and x == 0 else s


def rust_sci(x):
    """Rust's `{:e}` of f64 (`1e300`, `1.5e-7`), the form messages use for
    very large or small values."""
    if math.isnan(x) or math.isinf(x):
        return rust(x)
    if x == 0:
        return "0e0"
    t = Decimal(repr(abs(x))).normalize().as_tuple()
    digits = "".join(map(str, t.digits))
    exponent = t.exponent + len(digits) - 1
    mantissa = digits[0] + ("." + digits[1:] if len(digits) > 1 else "")
    return f"{'-' if x < 0 else ''}{mantissa}e{exponent}"


def number_forms(text):
    """The ways a value can appear in a message (plain or scientific)."""
    try:
        x = float(text)
    except ValueError:
        return [text]
    return [text, rust(x), rust_sci(x)]


def shown(text):
    """The `shown` of bad_input.json: numbers as Rust prints them."""
    try:
        return rust(float(text))
    except ValueError:
        return text


def settable(v):
    return v.causality in ("parameter", "input")


def kind(v):
    """The FMI 2.0 type of a variable of either build's model description."""
    return {"Float64": "Real", "Int32": "Integer"}.get(v.type, v.type)


def bound(x, none):
    return none if x is None else rust(float(x))


def table_cases(md):
    """What the variable table implies (crates/reliability/src/cases.rs)."""
    out = []
    for v in filter(settable, md.modelVariables):
        rng = f"[{bound(v.min, '-inf')}, {bound(v.max, 'inf')}]"

        def case(value, allowed):
            out.append(dict(variable=v.name, value=value, context={}, stage="set",
                            names=v.name, shown=rust(value), allowed=allowed))

        if kind(v) == "Real":
            declared = v.min is not None or v.max is not None
            finite = f"finite number in the allowed range {rng}" if declared else "finite number"
            for x in (math.nan, math.inf, -math.inf):
                case(x, finite)
            if v.min is not None:
                case(float(v.min) - 1.0, f"allowed range {rng}")
                case(-sys.float_info.max, f"allowed range {rng}")
            if v.max is not None:
                case(float(v.max) + 1.0, f"allowed range {rng}")
                case(sys.float_info.max, f"allowed range {rng}")
        elif kind(v) == "Integer":
            if v.min is not None:
                case(int(float(v.min)) - 1, f"allowed range {rng}")
                case(-2**31, f"allowed range {rng}")
        elif v.type == "Enumeration":
            items = v.declaredType.items
            allowed = ", ".join(f"{i + 1} = {it.name}" for i, it in enumerate(items))
            for x in (0, len(items) + 1, -1, -2**31, 2**31 - 1):
                case(x, f"allowed {allowed}")
    return out


def json_cases(name):
    section = json.loads(CASES_FILE.read_text())[name]
    out = []
    for variable, entry in section.items():
        if isinstance(entry, str):
            continue
        for c in entry:
            value = c["value"]
            out.append(dict(
                variable=variable,
                value=value,
                context=c.get("context", {}),
                stage=c.get("stage", "init"),
                names=c.get("names", variable),
                shown=shown(c["shown"]) if "shown" in c else (value if isinstance(value, str) else rust(value)),
                allowed=c["allowed"],
                translational=True,  # in the translational names: `Slaves.say` them
            ))
    return out


def all_cases():
    """(name, build, case): each case against the FMI 2.0 and 3.0 builds and
    the rotational twin ("rotational", FMI 2.0); a twin's table cases come
    from its own model description."""
    for name in NAMES:
        md = read_model_description(fmu_path(name))
        twin = read_model_description(fmu_path(TWINS[name]))
        runs = [(md, version, version) for version in VERSIONS] + [(twin, "rotational", TWINS[name])]
        for description, build, label in runs:
            for c in table_cases(description) + json_cases(name):
                yield pytest.param(name, build, c,
                                   id=f"{name}-{label}-{c['variable']}={c['value']!r}-{c['stage']}")


def test_every_parameter_and_input_has_an_entry_in_bad_input_json():
    section = json.loads(CASES_FILE.read_text())
    for name in NAMES:
        md = read_model_description(fmu_path(name))
        names = {v.name for v in md.modelVariables if settable(v)}
        assert names == set(section[name]), name


def set_value(slaves, slave, name, value):
    v = slaves.variable(name)
    vr = [v.valueReference]
    if kind(v) == "Real":
        slave.setReal(vr, [float(value)])
    elif v.type == "Enumeration" and isinstance(value, str):
        item = next(i for i, it in enumerate(v.declaredType.items) if it.name == value)
        slave.setInteger(vr, [item + 1])
    elif kind(v) in ("Integer", "Enumeration"):
        slave.setInteger(vr, [int(value)])
    elif v.type == "Boolean":
        slave.setBoolean(vr, [bool(value)])
    else:
        slave.setString(vr, [str(value)])


def good_run(slaves, slave, context):
    """Start values plus `context`, 20 steps of 1 ms with a moving input."""
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    for n, v in context.items():
        set_value(slaves, slave, n, v)
    slave.exitInitializationMode()
    reals = [v.valueReference for v in slaves.md.modelVariables if kind(v) == "Real"]
    out = []
    for k in range(20):
        if slaves.name == "RandomFrictionPlant":
            slave.setReal([slaves.vr["force"]], [0.9 * math.sin(k / 5.0) + 0.5])
        else:
            slave.setReal([slaves.vr["position"]], [0.01 * k])
        slave.doStep(k * 1e-3, 1e-3)
        out.append(tuple(slave.getReal(reals)))
    return out


@pytest.fixture(scope="module")
def references():
    return {}


@pytest.mark.parametrize("name,build,case", list(all_cases()))
def test_bad_input_is_an_error_that_names_it_and_reset_recovers(
        controller, plant, controller3, plant3, controller_rot, plant_rot, references, name, build, case):
    builds = {"2.0": (controller, plant), "3.0": (controller3, plant3),
              "rotational": (controller_rot, plant_rot)}[build]
    slaves = builds[0] if name == "TimeOptimalController" else builds[1]
    version = slaves.version
    logged = Logged()
    s = slaves.new("bad input", logging=True, logged=logged)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    for n, v in case["context"].items():
        set_value(slaves, s, n, v)
    variable = slaves.variable(case["variable"])
    if variable.causality == "input":
        s.exitInitializationMode()
        s.doStep(0.0, 1e-3)
    logged.messages.clear()
    with pytest.raises(FMICallException) as err:
        set_value(slaves, s, case["variable"], case["value"])
        if case["stage"] == "init":
            s.exitInitializationMode()
        elif case["stage"] == "step":
            if variable.causality != "input":
                s.exitInitializationMode()
                s.doStep(0.0, 1e-3)
            else:
                s.doStep(1e-3, 1e-3)
    assert err.value.status == 3, str(err.value)
    expected_call = fmi_name(
        {"set": "fmi2Set", "init": "fmi2ExitInitializationMode", "step": "fmi2DoStep"}[case["stage"]], version)
    assert expected_call in str(err.value), (case, str(err.value))
    errors = "\n".join(m for status, _, m in logged.messages if status >= 3)
    say = slaves.say if case.get("translational") else str
    assert f"`{say(case['names'])}`" in errors, (case, errors)
    assert any(form in errors for form in number_forms(case["shown"])), (case, errors)
    assert say(case["allowed"]) in errors, (case, errors)
    # fmi2Reset, then the same instance runs as a fresh one.
    s.reset()
    key = (name, build, json.dumps(case["context"], sort_keys=True))
    if key not in references:
        fresh = slaves.new("reference")
        references[key] = good_run(slaves, fresh, case["context"])
        fresh.terminate()
        fresh.freeInstance()
    assert good_run(slaves, s, case["context"]) == references[key], case
    s.terminate()
    s.freeInstance()


# --- A dead time of more than 1000 communication steps ---------------------
#
# Without sample_period the controller learns the communication step at
# fmi2DoStep, so the error shows there (bad_input.json has the case with
# sample_period, answered at fmi2ExitInitializationMode). 0.5 s is 500 steps
# of 1 ms (the good run) and 5000 steps of 0.1 ms.

DEAD_TIME, SHORT_STEP = 0.5, 1e-4
LONG_DEAD_TIME = {"dead_time": DEAD_TIME}


def stepped(slaves):
    """An initialised instance with the long dead time, and its log."""
    logged = Logged()
    s = slaves.new("long dead time", logging=True, logged=logged)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    set_value(slaves, s, "dead_time", DEAD_TIME)
    s.exitInitializationMode()
    return s, logged


def run_steps(slaves, s, steps):
    """`steps` (t, h) with a moving position on the input."""
    for t, h in steps:
        slaves.set(s, position=10.0 * t)
        s.doStep(t, h)


# the simulation in steps of 0.1 ms; 1 ms steps, then steps of 0.1 ms
STEPS = {
    "short_steps": [(k * SHORT_STEP, SHORT_STEP) for k in range(3)],
    "the_step_shrinks": [(0.0, 1e-3), (1e-3, 1e-3)] + [(2e-3 + k * SHORT_STEP, SHORT_STEP) for k in range(3)],
}


@pytest.mark.parametrize("steps", list(STEPS))
@pytest.mark.parametrize("build", ["2.0", "3.0", "rotational"])
def test_a_dead_time_of_more_than_1000_steps_is_an_error_at_the_step(
        controller, controller3, controller_rot, build, steps):
    slaves = {"2.0": controller, "3.0": controller3, "rotational": controller_rot}[build]
    s, logged = stepped(slaves)
    with pytest.raises(FMICallException) as err:
        run_steps(slaves, s, STEPS[steps])
    assert err.value.status == 3, str(err.value)
    assert fmi_name("fmi2DoStep", slaves.version) in str(err.value), str(err.value)
    errors = "\n".join(m for status, _, m in logged.messages if status >= 3)
    assert "`dead_time`" in errors and rust(DEAD_TIME) in errors, errors
    assert f"at most 1000 communication steps of {rust(SHORT_STEP)} s" in errors, errors
    # fmi2Reset, then the same instance runs as a fresh one (1 ms steps).
    s.reset()
    fresh = slaves.new("reference")
    reference = good_run(slaves, fresh, LONG_DEAD_TIME)
    fresh.terminate()
    fresh.freeInstance()
    assert good_run(slaves, s, LONG_DEAD_TIME) == reference
    s.terminate()
    s.freeInstance()


@pytest.mark.parametrize("steps", list(STEPS))
def test_the_dead_time_is_checked_at_the_first_step_of_a_new_size(controller, steps):
    s, _ = stepped(controller)
    ok = 1 if steps == "short_steps" else 3  # the steps before the first of 0.1 ms
    try:
        run_steps(controller, s, STEPS[steps][:ok])
    except FMICallException:
        pass
    else:
        pytest.fail("the first step of 0.1 ms was answered fmi2OK")
    finally:
        s.freeInstance()
