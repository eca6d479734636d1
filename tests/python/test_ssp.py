"""The closed loop as SSP 1.0 (target/fmu/ClosedLoop.ssp and
ClosedLoopRotational.ssp, written by `cargo xtask build`): the system
structure is what SSP 1.0 requires (fmpy validates it and the parameter set
against the standard's schemas), its connections join existing connectors
of the FMUs inside with matching causality, type and unit, and fmpy's SSP
master simulates the default scenario onto the target."""

import zipfile

import pytest
from fmpy import read_model_description
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd
from lxml import etree

from conftest import FMU_DIR

SSPS = ["ClosedLoop", "ClosedLoopRotational"]
NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
      "oms": "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"}


@pytest.fixture(params=SSPS)
def ssp(request):
    path = FMU_DIR / f"{request.param}.ssp"
    if not path.exists():
        pytest.fail(f"{path} not found: run `cargo xtask build` first (`cargo xtask test` does)")
    return str(path)


def descriptions(ssp, tmp_path):
    """The model description of each component, by component name."""
    ssd = read_ssd(ssp)
    out = {}
    with zipfile.ZipFile(ssp) as z:
        for c in ssd.system.elements:
            path = tmp_path / c.source.replace("/", "_")
            path.write_bytes(z.read(c.source))
            out[c.name] = read_model_description(str(path))
    return ssd, out


def test_the_archive_holds_the_structure_the_parameters_and_both_fmus(ssp):
    names = set(zipfile.ZipFile(ssp).namelist())
    twin = "Rotational" if "Rotational" in ssp else ""
    assert names == {
        "SystemStructure.ssd",
        "resources/ClosedLoop.ssv",
        f"resources/TimeOptimalController{twin}.fmu",
        f"resources/RandomFrictionPlant{twin}.fmu",
    }


def test_the_structure_validates_and_has_the_omsimulator_master(ssp):
    ssd = read_ssd(ssp, validate=True)  # the SSP 1.0 schema (raises otherwise)
    assert ssd.version == "1.0"
    root = etree.fromstring(zipfile.ZipFile(ssp).read("SystemStructure.ssd"))
    master = root.find("ssd:System/ssd:Annotations/ssc:Annotation[@type='org.openmodelica']"
                       "/oms:Annotations/oms:SimulationInformation/oms:FixedStepMaster", NS)
    assert master is not None and float(master.get("stepSize")) > 0
    experiment = root.find("ssd:DefaultExperiment", NS)
    assert float(experiment.get("startTime")) == 0.0 and float(experiment.get("stopTime")) >= 5.0
    # OMSimulator imports no String connectors
    assert not root.findall(".//ssd:Connector/ssc:String", NS)


def test_the_connections_join_existing_connectors_of_matching_causality(ssp, tmp_path):
    ssd, mds = descriptions(ssp, tmp_path)
    units = {u.name for u in ssd.units}
    connectors = {}
    for c in ssd.system.elements:
        variables = {v.name: v for v in mds[c.name].modelVariables}
        for k in c.connectors:
            v = variables[k.name]  # the connector is a variable of the FMU
            assert v.causality == k.kind, (c.name, k.name)
            assert v.type == "Real" and (v.unit is None or v.unit in units), (c.name, k.name)
            connectors[(c.name, k.name)] = v
    pairs = [(c.startElement, c.startConnector, c.endElement, c.endConnector)
             for c in ssd.system.connections]
    assert len(pairs) == 3
    for a, x, b, y in pairs:
        start, end = connectors[(a, x)], connectors[(b, y)]
        assert (start.causality, end.causality) == ("output", "input")
        assert start.unit == end.unit
    targets = [(b, y) for _, _, b, y in pairs]
    assert len(set(targets)) == len(targets), "one source per input"
    assert {a for a, *_ in pairs} == {"controller", "plant"}


def scenario(ssd):
    """The parameter set bound to the system (fmpy's master takes it as an argument)."""
    (binding,) = ssd.system.parameterBindings
    (parameters,) = binding.parameterValues
    return parameters


def test_the_default_scenario_reaches_the_target_within_the_tolerances(ssp, tmp_path):
    ssd, mds = descriptions(ssp, tmp_path)
    parameters = scenario(ssd)
    values = {p.name: p.value for p in parameters.parameters}
    controller = {v.name: v for v in mds["controller"].modelVariables}
    angle = "angle" if "target_angle" in controller else "position"
    velocity = "angular_velocity" if angle == "angle" else "velocity"
    target = float(values[f"controller.target_{angle}"])
    assert target == 1.0
    assert values["plant.nu_min"] == values["plant.nu_max"] == "0.3", "a known constant level"
    tolerance = {n: float(controller[f"{n}_tolerance"].start) for n in (angle, velocity)}
    root = etree.fromstring(zipfile.ZipFile(ssp).read("SystemStructure.ssd"))
    step = float(root.find(".//oms:FixedStepMaster", NS).get("stepSize"))
    stop = float(root.find("ssd:DefaultExperiment", NS).get("stopTime"))
    result = simulate_ssp(ssp, stop_time=stop, step_size=step, parameter_set=parameters)
    x1, x2 = result[f"plant.{angle}"], result[f"plant.{velocity}"]
    assert abs(x1[-1] - target) <= tolerance[angle], x1[-1]
    assert abs(x2[-1]) <= tolerance[velocity], x2[-1]
    assert x1.max() <= target + tolerance[angle], "no overshoot"
