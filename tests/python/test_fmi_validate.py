"""Both FMUs are valid FMI 2.0 Co-Simulation FMUs that fmpy loads, validates and
simulates (validation and simulation with defaults also for the FMI 3.0 builds
and the rotational twins), carrying a binary for each platform."""

import math
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu, supported_platforms
from fmpy.fmi2 import fmi2Error
from fmpy.validation import validate_fmu

from conftest import PLATFORMS, binaries


def test_validate_reports_no_problem(any_build):
    assert validate_fmu(any_build) == []


def test_archive_layout(any_fmu):
    md = read_model_description(any_fmu)
    ident = md.coSimulation.modelIdentifier
    names = set(zipfile.ZipFile(any_fmu).namelist())
    assert names == {"modelDescription.xml", "documentation/index.html"} | binaries(ident)


def test_fmpy_lists_every_platform_it_has_a_name_for(any_build):
    version = read_model_description(any_build).fmiVersion
    expected = [name for _, _, name in PLATFORMS[version] if name]
    assert supported_platforms(any_build) == expected


def test_model_description_capabilities(any_fmu):
    md = read_model_description(any_fmu)
    cs = md.coSimulation
    ident = cs.modelIdentifier
    assert md.fmiVersion == "2.0"
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate
    assert cs.canSerializeFMUstate
    assert not cs.providesDirectionalDerivative
    categories = {c.name for c in md.logCategories}
    assert categories == {"logEvents", "logStatusWarning", "logStatusError", "logStatusFatal", "logAll"}
    d = md.defaultExperiment
    assert (float(d.startTime), float(d.stopTime), float(d.stepSize)) == (0.0, 5.0, 1e-3)
    assert all(v.description for v in md.modelVariables)
    units = {u.name for u in md.unitDefinitions}
    if ident.endswith("Rotational"):
        assert units >= {"rad", "rad/s", "rad/s2", "N.m", "kg.m2", "s"}
        assert not units & {"m", "m/s", "m/s2", "N", "kg"}
    else:
        assert units >= {"m", "m/s", "m/s2", "N", "kg", "s"}


def test_simulates_with_defaults(any_build):
    result = simulate_fmu(any_build)
    assert result["time"][0] == 0.0
    assert math.isclose(result["time"][-1], 5.0)
    for name in result.dtype.names:
        assert np.all(np.isfinite(result[name].astype(float))), name


def test_controller_outputs_follow_inputs_before_the_step(controller):
    s = controller.started()
    controller.set(s, position=0.0, velocity=0.0)
    assert controller.real(s, "u") == [1.0]
    controller.set(s, position=2.0)
    assert controller.real(s, "u", "force") == [-1.0, -1.0], "direct feedthrough: no step of delay"
    s.terminate()
    s.freeInstance()


def test_fmu_state_get_set_and_serialize_replay_bit_identically(plant):
    s = plant.started()
    plant.set(s, force=0.8)
    for n in range(100):
        s.doStep(n * 1e-3, 1e-3)
    state = s.getFMUstate()
    blob = s.serializeFMUstate(state)

    def run(slave, t0):
        out = []
        for n in range(200):
            plant.set(slave, force=0.9 * math.sin(n / 7.0))
            slave.doStep(t0 + n * 1e-3, 1e-3)
            out.append(tuple(plant.real(slave, "position", "velocity", "acceleration")))
        return out

    first = run(s, 0.1)
    s.setFMUstate(state)
    assert run(s, 0.1) == first, "replay after setFMUstate"
    other = plant.started("other")
    restored = other.deSerializeFMUstate(blob)
    other.setFMUstate(restored)
    assert run(other, 0.1) == first, "replay in another instance after deserialization"
    s.freeFMUstate(state)
    other.freeFMUstate(restored)
    for slave in (s, other):
        slave.terminate()
        slave.freeInstance()


def test_wrong_guid_is_refused_with_a_message(plant, logged):
    with pytest.raises(Exception):
        plant.new(guid="{00000000-0000-0000-0000-000000000000}", logging=True, logged=logged)
    assert any("does not match" in m for m in logged.texts()), logged.messages


def test_errors_name_the_variable_and_are_logged_as_data(controller, logged):
    s = controller.new(logging=True, logged=logged)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    with pytest.raises(Exception) as e:
        controller.set(s, mass=float("nan"))
    assert getattr(e.value, "status", fmi2Error) == fmi2Error
    assert any("`mass`" in m and "finite" in m for m in logged.texts()), logged.messages
    s.freeInstance()


def test_invalid_parameters_fail_initialisation_with_the_named_error(plant, logged):
    s = plant.new(logging=True, logged=logged)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    plant.set(s, nu_min=0.5, nu_max=0.3)
    with pytest.raises(Exception):
        s.exitInitializationMode()
    assert any("`nu_min`" in m for m in logged.texts()), logged.messages
    s.freeInstance()


def test_percent_signs_in_messages_are_not_format_directives(controller, logged):
    s = controller.new(logging=True, logged=logged)
    with pytest.raises(Exception):
        s.setString([controller.vr["u"]], ["%s%s%n"])
    assert logged.messages, "an error message was logged"
    s.freeInstance()


def test_enumerations_reject_unknown_items(controller, logged):
    s = controller.new(logging=True, logged=logged)
    with pytest.raises(Exception):
        controller.set(s, structure=42)
    assert any("allowed 1 = open_loop_expected_control" in m for m in logged.texts()), logged.messages
    s.freeInstance()


def test_many_instances_are_independent(plant):
    slaves = [plant.started(f"p{i}", position_start=float(i)) for i in range(5)]
    for n in range(10):
        for i, s in enumerate(slaves):
            plant.set(s, force=0.5 * (i - 2))
            s.doStep(n * 1e-2, 1e-2)
    positions = [plant.real(s, "position")[0] for s in slaves]
    assert positions[2] == 2.0, "no force beyond stiction: stuck"
    assert positions[0] < 0.0 < positions[4] - 4.0
    for s in slaves:
        s.terminate()
        s.freeInstance()
