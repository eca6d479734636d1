"""Misuse of the FMI API from fmpy (the Rust suite crates/reliability/tests/misuse.rs
covers every function in every state; these are the same kinds of misuse as
an fmpy user can make them): calls out of state order, unknown value
references, null arrays with a count, bad step sizes, a wrong GUID or
fmuType, odd resource locations, fmi2FreeInstance(NULL). Each returns an
error status with a logged message, or is a documented no-op; none crashes.
The generic cases run against the FMI 2.0 and the FMI 3.0 builds and the rotational
twins (`Raw` makes the raw calls of each standard); the FMI 3.0 instantiation cases are
in test_fmi3.py.
"""

import math
from ctypes import byref, c_bool, c_double, c_int, c_uint

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2CoSimulation, fmi2ModelExchange

from conftest import VERSIONS, Logged, expected, fmi_name, state_name

FMUS = ["controller", "plant"]


class Raw:
    """The raw C calls of the standard of `slave` (fmpy's bindings), with
    the arguments the FMI 2.0 suite passes."""

    def __init__(self, slave, version):
        self.s, self.version = slave, version

    def __getattr__(self, fn2):
        """A function by its FMI 2.0 name (`fmi2Reset`)."""
        return getattr(self.s, fmi_name(fn2, self.version))

    def do_step(self, c, t, h):
        if self.version == "2.0":
            return self.s.fmi2DoStep(c, t, h, 1)
        flags = [c_bool() for _ in range(3)]
        last = c_double()
        return self.s.fmi3DoStep(c, t, h, True, *map(byref, flags), byref(last))

    def set_real(self, c, vr, x):
        vrs, xs = (c_uint * 1)(vr), (c_double * 1)(x)
        if self.version == "2.0":
            return self.s.fmi2SetReal(c, vrs, 1, xs)
        return self.s.fmi3SetFloat64(c, vrs, 1, xs, 1)

    def setup_experiment(self, c):
        if self.version == "2.0":
            return self.s.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0)
        return self.enter_initialization_mode(c)

    def enter_initialization_mode(self, c):
        if self.version == "2.0":
            return self.s.fmi2EnterInitializationMode(c)
        return self.s.fmi3EnterInitializationMode(c, False, 0.0, 0.0, False, 0.0)

    def array(self, fn2, c, n):
        """A get or set with null arrays of length `n`."""
        f = getattr(self.s, fmi_name(fn2, self.version))
        return f(c, None, n, None) if self.version == "2.0" else f(c, None, n, None, n)

    def null_array_message(self, n):
        array = "vr" if self.version == "2.0" else "valueReferences"
        return expected("null_array", array=array, n=n)


def status_of(call, *args):
    """The fmi2Status of a call, whether fmpy raises or returns."""
    try:
        res = call(*args)
    except FMICallException as e:
        return e.status
    return res if isinstance(res, int) else 0


def errors(logged):
    return "\n".join(m for status, _, m in logged.messages if status >= 3)


def fresh(slaves, state):
    """An instance in `state`, logging into a new Logged."""
    logged = Logged()
    s = slaves.new("misuse", logging=True, logged=logged)
    if state in ("init", "step", "terminated"):
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
    if state in ("step", "terminated"):
        s.exitInitializationMode()
    if state == "terminated":
        s.terminate()
    logged.messages.clear()
    return s, logged


BUILDS = VERSIONS + ["rotational"]


@pytest.fixture(params=[(f, b) for b in BUILDS for f in FMUS], ids=lambda p: f"{p[0]}-{p[1]}")
def slaves(request, controller, plant, controller3, plant3, controller_rot, plant_rot):
    """Each FMU of each build (FMI 2.0, 3.0, the rotational twins)."""
    fmu, build = request.param
    builds = {"2.0": (controller, plant), "3.0": (controller3, plant3),
              "rotational": (controller_rot, plant_rot)}[build]
    return builds[FMUS.index(fmu)]


@pytest.fixture(params=[(f, a) for a in ("2.0", "rotational") for f in FMUS], ids=lambda p: f"{p[0]}-{p[1]}")
def slaves2(request, controller, plant, controller_rot, plant_rot):
    """Each FMU of the FMI 2.0 builds, translational and rotational (for the
    cases particular to FMI 2.0)."""
    fmu, build = request.param
    builds = (controller, plant) if build == "2.0" else (controller_rot, plant_rot)
    return builds[FMUS.index(fmu)]


def raw(slaves, s):
    return Raw(s, slaves.version)


def first_input(slaves):
    return next(v.valueReference for v in slaves.md.modelVariables if v.causality == "input")


def first_fixed_parameter(slaves):
    return next(v for v in slaves.md.modelVariables
                if v.causality == "parameter" and v.type in ("Real", "Float64") and v.variability == "fixed")


@pytest.mark.parametrize("state", ["instantiated", "init"])
def test_do_step_before_initialisation_is_an_error_naming_the_state(slaves, state):
    s, logged = fresh(slaves, state)
    assert status_of(raw(slaves, s).do_step, s.component, 0.0, 1e-3) == 3
    assert expected("not_allowed", call=fmi_name("fmi2DoStep", slaves.version)) in errors(logged)
    s.freeInstance()


def test_setting_a_fixed_parameter_after_initialisation_is_an_error_naming_it(slaves):
    s, logged = fresh(slaves, "step")
    p = first_fixed_parameter(slaves)
    with pytest.raises(FMICallException):
        s.setReal([p.valueReference], [float(p.start)])
    state = state_name("StepComplete", slaves.version)
    assert expected("cannot_be_set", name=p.name, causality="parameter", variability="fixed", state=state) in errors(
        logged
    )
    s.freeInstance()


@pytest.mark.parametrize("call", ["doStep", "setReal", "enterInitializationMode", "exitInitializationMode",
                                  "setupExperiment", "terminate"])
def test_after_terminate_only_reading_reset_and_free_remain(slaves, call):
    s, logged = fresh(slaves, "terminated")
    vr = first_input(slaves)
    c = s.component
    r = raw(slaves, s)
    call_ = {
        "doStep": lambda: r.do_step(c, 0.0, 1e-3),
        "setReal": lambda: r.set_real(c, vr, 0.5),
        "enterInitializationMode": lambda: r.enter_initialization_mode(c),
        "exitInitializationMode": lambda: r.fmi2ExitInitializationMode(c),
        "setupExperiment": lambda: r.setup_experiment(c),
        "terminate": lambda: r.fmi2Terminate(c),
    }[call]
    assert status_of(call_) == 3
    assert expected("not_allowed", state="Terminated") in errors(logged)
    # Still readable, and fmi2Reset brings it back.
    s.getReal([vr])
    s.reset()
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    s.doStep(0.0, 1e-3)
    s.freeInstance()


@pytest.mark.parametrize("vr", [10_000, 2**32 - 1])
def test_unknown_value_references_are_errors_naming_them(slaves, vr):
    for call in ("getReal", "setReal", "getInteger", "setInteger", "getBoolean", "getString"):
        s, logged = fresh(slaves, "step")
        with pytest.raises(FMICallException):
            if call.startswith("set"):
                getattr(s, call)([vr], [0])
            else:
                getattr(s, call)([vr])
        assert expected("unknown_value_reference", vr=vr) in errors(logged), call
        s.freeInstance()


def test_null_arrays_with_a_count_are_errors_and_empty_calls_no_ops(slaves):
    for fn in ("fmi2GetReal", "fmi2SetReal", "fmi2GetInteger", "fmi2SetInteger",
               "fmi2GetBoolean", "fmi2SetBoolean", "fmi2GetString", "fmi2SetString"):
        s, logged = fresh(slaves, "step")
        r = raw(slaves, s)
        assert status_of(r.array, fn, s.component, 3) == 3, fn
        assert r.null_array_message(3) in errors(logged), fn
        s.freeInstance()
        s, logged = fresh(slaves, "step")
        assert status_of(raw(slaves, s).array, fn, s.component, 0) == 0, fn
        s.freeInstance()


@pytest.mark.parametrize("h", [0.0, -1e-3, math.nan, math.inf])
def test_bad_step_sizes_are_errors_naming_them(slaves, h):
    s, logged = fresh(slaves, "step")
    assert status_of(raw(slaves, s).do_step, s.component, 0.0, h) == 3
    shown = {0.0: "0", -1e-3: "-0.001", math.inf: "inf"}.get(h, "NaN")
    assert expected("step_size", h=shown) in errors(logged)
    s.reset()
    s.freeInstance()


def test_a_nan_communication_point_is_an_error(slaves):
    s, logged = fresh(slaves, "step")
    assert status_of(raw(slaves, s).do_step, s.component, math.nan, 1e-3) == 3
    assert "currentCommunicationPoint = NaN" in errors(logged)
    s.freeInstance()


def raw_instantiate(slaves, guid, fmu_type=fmi2CoSimulation, resources=b"file:///nonexistent", name=b"raw"):
    """fmi2Instantiate through fmpy's binding, returning the pointer (or None)."""
    logged = Logged()
    s = FMU2Slave(guid=slaves.md.guid, unzipDirectory=slaves.dir,
                  modelIdentifier=slaves.md.coSimulation.modelIdentifier, instanceName="raw")
    c = s.fmi2Instantiate(name, fmu_type, guid, resources, byref(logged.callbacks), 0, 1)
    return s, c, logged


@pytest.mark.parametrize("guid", [b"{00000000-0000-0000-0000-000000000000}", b"", b"nonsense"])
def test_a_wrong_guid_is_refused_with_a_message(slaves2, guid):
    s, c, logged = raw_instantiate(slaves2, guid)
    assert not c
    assert expected("token_mismatch", call="fmi2Instantiate", token="GUID", given=guid.decode()) in errors(logged)


@pytest.mark.parametrize("fmu_type", [fmi2ModelExchange, 2, -1])
def test_a_wrong_fmu_type_is_refused_with_a_message(slaves2, fmu_type):
    s, c, logged = raw_instantiate(slaves2, slaves2.md.guid.encode(), fmu_type=fmu_type)
    assert not c
    assert f"fmuType = {fmu_type}" in errors(logged)


@pytest.mark.parametrize("resources", [None, b"", b"relative/dir", b"http://example.invalid/x", b"file:///nonexistent"])
def test_any_resource_location_is_accepted_the_models_need_none(slaves2, resources):
    s, c, logged = raw_instantiate(slaves2, slaves2.md.guid.encode(), resources=resources)
    assert c, logged.messages
    assert s.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) == 0
    assert s.fmi2EnterInitializationMode(c) == 0
    assert s.fmi2ExitInitializationMode(c) == 0
    assert s.fmi2DoStep(c, 0.0, 1e-3, 1) == 0
    s.fmi2FreeInstance(c)


def test_free_instance_of_null_is_a_no_op_and_null_instances_are_errors(slaves):
    s, logged = fresh(slaves, "step")
    r = raw(slaves, s)
    r.fmi2FreeInstance(None)
    assert status_of(r.do_step, None, 0.0, 1e-3) == 3
    assert status_of(r.fmi2Reset, None) == 3
    s.doStep(0.0, 1e-3)  # the real instance is untouched
    s.freeInstance()


def test_unsupported_functions_are_errors_with_the_reason(slaves2):
    s, logged = fresh(slaves2, "step")
    vr = (c_uint * 1)(0)
    order = (c_int * 1)(1)
    value = (c_double * 1)(0.0)
    assert status_of(s.fmi2SetRealInputDerivatives, s.component, vr, 1, order, value) == 3
    feature = 'input derivatives (canInterpolateInputs="false") are'
    assert expected("not_supported", call="fmi2SetRealInputDerivatives", feature=feature) in errors(logged)
    s.freeInstance()


@pytest.fixture(params=BUILDS)
def pair(request, controller, plant, controller3, plant3, controller_rot, plant_rot):
    return {"2.0": (controller, plant), "3.0": (controller3, plant3),
            "rotational": (controller_rot, plant_rot)}[request.param]


def test_fmu_states_and_handles_of_the_other_axis_are_refused(controller, controller_rot):
    c, _ = fresh(controller, "step")
    r, logged = fresh(controller_rot, "step")
    blob = c.serializeFMUstate(c.getFMUstate())
    with pytest.raises(FMICallException):
        r.deSerializeFMUstate(blob)
    assert "belongs to GUID" in errors(logged)
    assert status_of(raw(controller_rot, r).do_step, c.component, 0.0, 1e-3) == 3
    c.doStep(0.0, 1e-3)
    c.freeInstance()
    r.freeInstance()


def test_fmu_states_of_the_other_fmu_are_refused(pair):
    controller, plant = pair
    c, _ = fresh(controller, "step")
    p, logged = fresh(plant, "step")
    state = c.getFMUstate()
    assert status_of(raw(plant, p).fmi2SetFMUstate, p.component, state) == 3
    assert "not a state of this FMU" in errors(logged)
    blob = c.serializeFMUstate(state)
    logged.messages.clear()
    with pytest.raises(FMICallException):
        p.deSerializeFMUstate(blob)
    assert "belongs to GUID" in errors(logged)
    c.freeFMUstate(state)
    c.freeInstance()
    p.freeInstance()


def test_a_handle_of_the_other_fmu_is_refused_not_misread(pair):
    controller, plant = pair
    c, _ = fresh(controller, "step")
    p, _ = fresh(plant, "step")
    # The plant's library given the controller's instance: refused, and the
    # controller is untouched (neither read as a plant nor freed).
    assert status_of(raw(plant, p).do_step, c.component, 0.0, 1e-3) == 3
    raw(plant, p).fmi2FreeInstance(c.component)
    c.doStep(0.0, 1e-3)
    p.doStep(0.0, 1e-3)
    c.freeInstance()
    p.freeInstance()


def test_a_truncated_serialized_state_is_refused(slaves):
    s, logged = fresh(slaves, "step")
    state = s.getFMUstate()
    blob = s.serializeFMUstate(state)
    for bad in (blob[:-1], blob[:10], b"\0" * len(blob)):
        logged.messages.clear()
        with pytest.raises(FMICallException):
            s.deSerializeFMUstate(bad)
        assert errors(logged), "a message says why"
        s.reset()
    s.freeFMUstate(state)
    s.freeInstance()


