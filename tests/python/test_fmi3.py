"""The FMI 3.0 builds (target/fmu/fmi3) against the FMI 2.0 builds and the
FMI 3.0 standard: fmpy validates them; a closed loop driven by fmpy's FMI 3.0
slave (fmpy.fmi3.FMU3Slave) and each FMU simulated alone by fmpy's FMI 3.0
master give the 2.0 builds' trajectories bit for bit; the model descriptions
declare the same variables; the 3.0 particulars (enumerations by Int64, the
independent variable, fmi3DoStep's flags, instantiation) follow the standard.
"""

import math
import zipfile
import xml.etree.ElementTree as ET
from ctypes import c_double, c_float, c_int8, c_size_t, c_uint, c_uint64

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import (FMU3Slave, fmi3ClockUpdateCallback, fmi3IntermediateUpdateCallback,
                       fmi3LockPreemptionCallback, fmi3LogMessageCallback, fmi3UnlockPreemptionCallback)
from fmpy.validation import validate_fmu

from conftest import NAMES, Logged, binaries, expected, fmu_path
from master import closed_loop


@pytest.fixture(params=NAMES)
def pair(request):
    """The 2.0 and 3.0 archives of each FMU."""
    return fmu_path(request.param, "2.0"), fmu_path(request.param, "3.0")


def errors(logged):
    return "\n".join(m for status, _, m in logged.messages if status >= 3)


def test_validate_reports_no_problem(pair):
    assert validate_fmu(pair[1]) == []


def test_archive_layout(pair):
    md = read_model_description(pair[1])
    ident = md.coSimulation.modelIdentifier
    assert set(zipfile.ZipFile(pair[1]).namelist()) == {
        "modelDescription.xml",
        "documentation/index.html",
    } | binaries(ident, "3.0")


def co_simulation(path):
    """The attributes of <CoSimulation> as written in the archive."""
    root = ET.fromstring(zipfile.ZipFile(path).read("modelDescription.xml"))
    (cs,) = root.findall("CoSimulation")
    return root, cs.attrib


def test_capabilities_are_those_of_the_2_0_build_without_events(pair):
    md2, md3 = (read_model_description(p) for p in pair)
    root, cs = co_simulation(pair[1])
    _, cs2 = co_simulation(pair[0])
    assert root.get("fmiVersion") == "3.0"
    assert root.get("instantiationToken") == md2.guid, "the instantiationToken is the 2.0 GUID"
    assert root.findall("ModelExchange") == [] and root.findall("ScheduledExecution") == []
    assert cs["modelIdentifier"] == cs2["modelIdentifier"]
    for flag2, flag3 in [("canHandleVariableCommunicationStepSize",) * 2,
                         ("canGetAndSetFMUstate", "canGetAndSetFMUState"),
                         ("canSerializeFMUstate", "canSerializeFMUState"),
                         ("canBeInstantiatedOnlyOncePerProcess",) * 2,
                         ("needsExecutionTool",) * 2,
                         ("maxOutputDerivativeOrder",) * 2]:
        assert cs[flag3] == cs2[flag2], flag3
    assert cs["providesIntermediateUpdate"] == "false"
    assert cs["hasEventMode"] == "false"
    d2, d3 = md2.defaultExperiment, md3.defaultExperiment
    assert (d3.startTime, d3.stopTime, d3.stepSize) == (d2.startTime, d2.stopTime, d2.stepSize)
    assert {c.name for c in md3.logCategories} == {c.name for c in md2.logCategories}
    assert {u.name for u in md3.unitDefinitions} == {u.name for u in md2.unitDefinitions}


TYPE_3_OF_2 = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "String": "String",
               "Enumeration": "Enumeration"}


def test_the_variables_are_those_of_the_2_0_build(pair):
    md2, md3 = (read_model_description(p) for p in pair)
    (time,) = [v for v in md3.modelVariables if v.causality == "independent"]
    assert (time.name, time.type, time.variability, time.start) == ("time", "Float64", "continuous", None)
    assert time.valueReference == len(md2.modelVariables)
    rest = [v for v in md3.modelVariables if v is not time]
    assert len(rest) == len(md2.modelVariables)
    for v2, v3 in zip(md2.modelVariables, rest):
        assert v3.type == TYPE_3_OF_2[v2.type], v2.name
        for a in ("name", "valueReference", "causality", "variability", "initial",
                  "unit", "min", "max", "start"):
            assert getattr(v3, a) == getattr(v2, a), (v2.name, a)
        # the tables word each description for both standards
        assert v3.description == v2.description, v2.name
        if v2.type == "Enumeration":
            i2 = [(i.name, i.value, i.description) for i in v2.declaredType.items]
            i3 = [(i.name, i.value, i.description) for i in v3.declaredType.items]
            assert i3 == i2, v2.name
    o2 = [(u.variable.name, [d.name for d in u.dependencies or []]) for u in md2.outputs]
    o3 = [(u.variable.name, [d.name for d in u.dependencies or []]) for u in md3.outputs]
    assert o3 == o2
    assert [u.variable.name for u in md3.initialUnknowns] == [u.variable.name for u in md2.initialUnknowns]


def same(a, b):
    """Bit for bit, NaN included."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and a.tobytes() == b.tobytes()


@pytest.mark.parametrize("ctrl,plnt", [
    (dict(nu_min=0.2, nu_max=0.4, rule="minimax_no_overshoot"), dict(nu_min=0.3, nu_max=0.3)),
    (dict(structure="closed_loop_boundary_layer", friction_model="stribeck"),
     dict(friction_model="stribeck", process="ou", seed=7)),
    (dict(target_position=-0.5, velocity_limit=0.4), dict(stiction=True, actuator_time_constant=0.01)),
])
def test_a_closed_loop_through_fmpys_fmi3_slave_is_the_2_0_loop_bit_for_bit(
        controller, plant, controller3, plant3, ctrl, plnt):
    two = closed_loop(controller, plant, ctrl=ctrl, plnt=plnt, stop=3.0)
    three = closed_loop(controller3, plant3, ctrl=ctrl, plnt=plnt, stop=3.0)
    for field in ("t", "x1", "x2", "u", "region", "reached", "switches", "nu", "target"):
        assert same(getattr(three, field), getattr(two, field)), field
    assert two.arrival is not None


def test_each_fmu_alone_simulates_as_the_2_0_build_bit_for_bit(pair):
    r2 = simulate_fmu(pair[0], stop_time=2.0, output_interval=1e-3)
    r3 = simulate_fmu(pair[1], stop_time=2.0, output_interval=1e-3)
    assert r3.dtype.names == r2.dtype.names
    for name in r2.dtype.names:
        assert same(r3[name].astype(float), r2[name].astype(float)), name


def test_enumerations_are_int64_and_int32_reaches_integers_only(controller3):
    logged = Logged()
    s = controller3.new("enums", logged=logged)
    s.enterInitializationMode(startTime=0.0)
    rule, switches = controller3.vr["rule"], controller3.vr["switch_count"]
    s.setInt64([rule], [2])
    assert s.getInt64([rule]) == [2]
    with pytest.raises(FMICallException):
        s.setInt64([rule], [2**40])
    assert expected("not_an_item", call="fmi3SetInt64", name="rule", value=1099511627776, type="rule") in errors(logged)
    s.reset()
    s.enterInitializationMode(startTime=0.0)
    logged.messages.clear()
    with pytest.raises(FMICallException):
        s.setInt32([rule], [2])
    assert "variable `rule` (value reference" in errors(logged)
    assert "is Enumeration: fmi3SetInt32 cannot reach it, use fmi3GetInt64/fmi3SetInt64" in errors(logged)
    s.reset()
    s.enterInitializationMode(startTime=0.0)
    s.exitInitializationMode()
    assert s.getInt32([switches]) == [0]
    s.freeInstance()


def test_time_is_the_independent_variable_read_only(plant3):
    logged = Logged()
    s = plant3.new("time", logged=logged)
    s.enterInitializationMode(startTime=0.25)
    s.exitInitializationMode()
    t_vr = plant3.vr["time"]
    x_vr = plant3.vr["position"]
    s.doStep(0.25, 0.5)
    assert s.getFloat64([t_vr, x_vr, t_vr])[0::2] == [0.75, 0.75]
    with pytest.raises(FMICallException):
        s.setFloat64([t_vr], [1.0])
    assert expected("independent_variable", call="fmi3SetFloat64", vr=t_vr) in errors(logged)
    s.freeInstance()


def test_do_step_reports_no_event_no_termination_no_early_return(plant3):
    s = plant3.started("step")
    t = 0.0
    for h in (1e-3, 2.5e-3, 0.1):
        event, terminate, early, last = s.doStep(t, h)
        assert (event, terminate, early) == (False, False, False)
        assert last == t + h
        t += h
    s.freeInstance()


def test_the_experiment_of_enter_initialization_mode_is_checked(plant3):
    logged = Logged()
    s = plant3.new("experiment", logged=logged)
    with pytest.raises(FMICallException):
        s.enterInitializationMode(tolerance=-1.0, startTime=0.0)
    assert expected("tolerance", call="fmi3EnterInitializationMode", tolerance=-1) in errors(logged)
    s.reset()
    s.enterInitializationMode(startTime=0.0, stopTime=0.01)
    s.exitInitializationMode()
    logged.messages.clear()
    with pytest.raises(FMICallException):
        s.doStep(0.0, 0.02)
    assert "fmi3DoStep: a step from 0 by 0.02 goes past stopTime = 0.01" in errors(logged)
    s.freeInstance()


def raw(slaves):
    return FMU3Slave(guid=slaves.md.guid, unzipDirectory=slaves.dir,
                     modelIdentifier=slaves.md.coSimulation.modelIdentifier, instanceName="raw")


def instantiate(s, logged, token, event_mode=False, required=()):
    callback = fmi3LogMessageCallback(logged.log3)
    vrs = (c_uint * len(required))(*required)
    c = s.fmi3InstantiateCoSimulation(b"raw", token, None, False, True, event_mode, False, vrs, len(required),
                                      None, callback, fmi3IntermediateUpdateCallback())
    return c, callback


@pytest.mark.parametrize("token", [b"{00000000-0000-0000-0000-000000000000}", b"", b"nonsense"])
def test_a_wrong_instantiation_token_is_refused_with_a_message(plant3, token):
    s, logged = raw(plant3), Logged()
    c, _ = instantiate(s, logged, token)
    assert not c
    call, given = "fmi3InstantiateCoSimulation", token.decode()
    assert expected("token_mismatch", call=call, token="instantiationToken", given=given) in errors(logged)


def test_event_mode_and_intermediate_variables_are_refused_with_a_message(plant3):
    s, logged = raw(plant3), Logged()
    c, _ = instantiate(s, logged, plant3.md.guid.encode(), event_mode=True)
    assert not c
    assert 'has no event mode (hasEventMode="false")' in errors(logged)
    c, _ = instantiate(s, logged, plant3.md.guid.encode(), required=[0])
    assert not c
    assert 'providesIntermediateUpdate="false"' in errors(logged)


@pytest.mark.parametrize("fn", ["fmi3InstantiateModelExchange", "fmi3InstantiateScheduledExecution"])
def test_other_interface_types_are_refused_with_a_message(plant3, fn):
    s, logged = raw(plant3), Logged()
    callback = fmi3LogMessageCallback(logged.log3)
    extra = ([fmi3ClockUpdateCallback(), fmi3LockPreemptionCallback(), fmi3UnlockPreemptionCallback()]
             if fn.endswith("ScheduledExecution") else [])
    f = getattr(s, fn)
    assert not f(b"raw", plant3.md.guid.encode(), None, False, True, None, callback, *extra)
    assert "is a Co-Simulation FMU only" in errors(logged)


@pytest.mark.parametrize("fn,args", [
    ("fmi3GetFloat32", c_float), ("fmi3SetInt8", c_int8), ("fmi3GetUInt64", c_uint64),
    ("fmi3EnterEventMode", ""), ("fmi3EnterStepMode", ""), ("fmi3EnterConfigurationMode", ""),
    ("fmi3EvaluateDiscreteStates", ""), ("fmi3SetTime", "time"),
])
def test_unsupported_functions_are_errors_with_the_reason(plant3, fn, args):
    logged = Logged()
    s = plant3.new("unsupported", logged=logged)
    s.enterInitializationMode(startTime=0.0)
    s.exitInitializationMode()
    c = s.component
    if args not in ("", "time"):
        ret = getattr(s.dll, fn)(c, (c_uint * 1)(0), c_size_t(1), (args * 1)(), c_size_t(1))
    elif args == "time":
        ret = getattr(s.dll, fn)(c, c_double(0.0))
    else:
        ret = getattr(s.dll, fn)(c)
    assert ret == 3
    assert f"{fn}: " in errors(logged) and "not supported" in errors(logged)
    s.freeInstance()


def test_n_values_must_match_the_references(plant3):
    logged = Logged()
    s = plant3.started("lengths")
    s.freeInstance()
    s = plant3.new("lengths", logged=logged)
    s.enterInitializationMode(startTime=0.0)
    s.exitInitializationMode()
    vrs = (c_uint * 2)(plant3.vr["position"], plant3.vr["velocity"])
    out = (c_double * 3)()
    assert s.dll.fmi3GetFloat64(s.component, vrs, c_size_t(2), out, c_size_t(3)) == 3
    assert "nValues = 3 but nValueReferences = 2: every variable of RandomFrictionPlant is a scalar" in errors(logged)
    s.freeInstance()


def test_serialized_states_are_shared_with_the_2_0_build(plant, plant3):
    """The same state format: a state serialized by one build continues in the other."""
    two, three = plant.started("two"), plant3.started("three")
    for k in range(100):
        for s in (two, three):
            s.setReal([plant.vr["force"]], [math.sin(k / 7.0)])
            s.doStep(k * 1e-3, 1e-3)
    blob = three.serializeFMUstate(three.getFMUstate())
    assert blob == two.serializeFMUstate(two.getFMUstate())
    state = two.deSerializeFMUstate(blob)
    two.setFMUstate(state)
    two.doStep(0.1, 1e-3)
    three.doStep(0.1, 1e-3)
    vrs = [plant.vr["position"], plant.vr["velocity"]]
    assert two.getReal(vrs) == three.getReal(vrs)
    for s in (two, three):
        s.freeInstance()


def test_logging_reaches_the_fmi3_callback_with_its_category(controller3):
    logged = Logged()
    s = controller3.new("log", logging=True, logged=logged)
    s.enterInitializationMode(startTime=0.0)
    s.exitInitializationMode()
    assert any(cat == "logEvents" for _, cat, _ in logged.messages), logged.messages
    s.setDebugLogging(True, ["noSuchCategory"])
    warnings = [m for st, cat, m in logged.messages if st == 1]
    assert any("fmi3SetDebugLogging: unknown log category noSuchCategory" in m for m in warnings), warnings
    s.freeInstance()

