"""Fixtures of the fmpy suite: the built FMUs and ready-to-use instances.

The FMUs come from target/fmu (FMI 2.0) and target/fmu/fmi3 (FMI 3.0), or
$RTOC_FMU_DIR; nothing is built here: `cargo xtask test` builds them first,
`cargo xtask build` does it by hand. The FMI 2.0 builds are driven by fmpy's
FMU2Slave, the FMI 3.0 builds by fmpy's FMU3Slave through `Fmu3`, which
gives it the FMI 2.0 names the suite uses (and nothing else), so that a test
written once runs against both builds.

The rotational twins (`TimeOptimalControllerRotational`,
`RandomFrictionPlantRotational`, FMI 2.0) run the same tests through the
same `Slaves`: a twin's `Slaves` takes the translational names the suite
uses (`slaves.vr["position"]`, `slaves.set(s, mass=2.0)`) and reaches the
twin's variable at the same value reference (`angle`, `inertia`); the
mapping is read from the two model descriptions, joined by value
reference, so the suite holds no copy of it. `slaves.say(text)` puts a
text the suite expects (a message fragment) in the twin's names.
"""

import functools
import os
import pathlib
import re
from ctypes import byref

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.fmi3 import FMU3Slave
from fmpy.logging import addLoggerProxy

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_DIR = pathlib.Path(os.environ.get("RTOC_FMU_DIR", ROOT / "target" / "fmu"))
NAMES = ["TimeOptimalController", "RandomFrictionPlant"]
VERSIONS = ["2.0", "3.0"]
# The rotational twin of each FMU (FMI 2.0 only).
TWINS = {name: f"{name}Rotational" for name in NAMES}
AXES = ["translational", "rotational"]


def model_name(name, axis="translational"):
    """The model identifier of FMU `name` (translational) on `axis`."""
    return TWINS[name] if axis == "rotational" else name


def fmu_path(name, version="2.0"):
    path = FMU_DIR / ("fmi3" if version == "3.0" else "") / f"{name}.fmu"
    if not path.exists():
        pytest.fail(f"{path} not found: run `cargo xtask build` first (`cargo xtask test` does)")
    return str(path)


@pytest.fixture(params=NAMES + list(TWINS.values()))
def any_fmu(request):
    """The path of each FMI 2.0 FMU in turn, the rotational twins included."""
    return fmu_path(request.param)


BUILDS = [(n, v) for v in VERSIONS for n in NAMES] + [(n, "2.0") for n in TWINS.values()]

# The folder and extension of each platform's binary in an FMU of each version
# (FMI 2.0 section 2.3, whose 2.0.4 text takes the FMI 3.0 platform tuple for a
# platform other than x86: aarch64-linux; FMI 3.0 section 2.5.1.4.1), with fmpy's
# name of the platform (fmpy 0.3.32 has none for AArch64 Linux). `cargo xtask
# build --host-only` (RTOC_HOST_ONLY=1, which `cargo xtask test --host-only`
# passes on) builds the first alone.
PLATFORMS = {
    "2.0": [("linux64", "so", "linux64"), ("win64", "dll", "win64"), ("aarch64-linux", "so", None)],
    "3.0": [("x86_64-linux", "so", "linux64"), ("x86_64-windows", "dll", "win64"),
            ("aarch64-linux", "so", None)],
}
if os.environ.get("RTOC_HOST_ONLY", "") not in ("", "0"):
    PLATFORMS = {v: p[:1] for v, p in PLATFORMS.items()}


def binaries(ident, version="2.0"):
    """The paths of the binaries an FMU of `version` carries."""
    return {f"binaries/{folder}/{ident}.{ext}" for folder, ext, _ in PLATFORMS[version]}


@pytest.fixture(params=BUILDS, ids=lambda p: f"{p[0]}-{p[1]}")
def any_build(request):
    """The path of each FMU of each build (FMI 2.0 and 3.0, the rotational
    twins) in turn."""
    return fmu_path(*request.param)


@pytest.fixture(params=VERSIONS)
def version(request):
    """Each FMI version the FMUs are built for, in turn."""
    return request.param


MESSAGES = pathlib.Path(__file__).resolve().parents[2] / "crates" / "fmi-runtime" / "messages.json"


@functools.cache
def _messages():
    import json

    return json.loads(MESSAGES.read_text())


def expected(key, **fields):
    """The message `key` of crates/fmi-runtime/messages.json (the texts every
    suite asserts), filled with `fields`; it stops before the first
    placeholder left out, so that a test can look for the part it knows
    (without `call`, the message after the function's name)."""
    text = _messages()[key]
    if "call" not in fields:
        text = text.removeprefix("{call}: ")
    out = []
    for literal, name in re.findall(r"([^{]*)(?:\{(\w+)\})?", text):
        out.append(literal)
        if not name:
            continue
        if name not in fields:
            break
        out.append(str(fields[name]))
    return "".join(out)


def fmi_name(name, version):
    """The C name of an FMI 2.0 function in `version` (FMI 3.0's for "3.0")."""
    if version == "2.0":
        return name
    return {
        "fmi2GetReal": "fmi3GetFloat64",
        "fmi2SetReal": "fmi3SetFloat64",
        "fmi2GetInteger": "fmi3GetInt32",
        "fmi2SetInteger": "fmi3SetInt32",
        "fmi2SetupExperiment": "fmi3EnterInitializationMode",
        "fmi2GetFMUstate": "fmi3GetFMUState",
        "fmi2SetFMUstate": "fmi3SetFMUState",
        "fmi2DeSerializeFMUstate": "fmi3DeserializeFMUState",
        "fmi2Set": "fmi3Set",
    }.get(name, name.replace("fmi2", "fmi3"))


def state_name(state, version):
    """A machine state as the FMUs of `version` name it (FMI 3.0 section 3.2)."""
    return {"StepComplete": "StepMode"}.get(state, state) if version == "3.0" else state


class Logged:
    """Callbacks that record (status, category, message) through fmpy's variadic proxy."""

    def __init__(self):
        self.messages = []

        def log(_env, _instance, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(log)
        addLoggerProxy(byref(self.callbacks))

    def log3(self, _env, status, category, message):
        """The same record for an FMI 3.0 logMessage callback."""
        self.messages.append((status, category.decode(), message.decode()))

    def texts(self):
        return [m for _, _, m in self.messages]


class Fmu3(FMU3Slave):
    """fmpy's FMI 3.0 slave under the FMI 2.0 names the suite uses: the
    experiment of setupExperiment goes to fmi3EnterInitializationMode, Reals
    are Float64s, Integers Int32s and Enumerations Int64s (by the model
    description), FMU states keep their 2.0 spelling."""

    def __init__(self, md, **kwargs):
        super().__init__(**kwargs)
        self.types = {v.valueReference: v.type for v in md.modelVariables}
        self.experiment = dict(tolerance=None, startTime=0.0, stopTime=None)

    def instantiate(self, loggingOn=False, logged=None, **kwargs):
        super().instantiate(loggingOn=loggingOn, logMessage=logged.log3 if logged else None, **kwargs)

    def setupExperiment(self, tolerance=None, startTime=0.0, stopTime=None):
        self.experiment = dict(tolerance=tolerance, startTime=startTime, stopTime=stopTime)

    def enterInitializationMode(self, **experiment):
        return super().enterInitializationMode(**(experiment or self.experiment))

    def getReal(self, vr):
        return self.getFloat64(vr)

    def setReal(self, vr, values):
        return self.setFloat64(vr, values)

    def _split(self, vr):
        enum = [i for i, r in enumerate(vr) if self.types.get(r) == "Enumeration"]
        ints = [i for i in range(len(vr)) if i not in enum]
        return ints, enum

    def getInteger(self, vr):
        ints, enum = self._split(vr)
        out = [0] * len(vr)
        for idx, get in ((ints, self.getInt32), (enum, self.getInt64)):
            if idx:
                for i, x in zip(idx, get([vr[i] for i in idx])):
                    out[i] = x
        return out

    def setInteger(self, vr, values):
        ints, enum = self._split(vr)
        for idx, set_ in ((ints, self.setInt32), (enum, self.setInt64)):
            if idx:
                set_([vr[i] for i in idx], [values[i] for i in idx])

    def getFMUstate(self):
        return self.getFMUState()

    def setFMUstate(self, state):
        return self.setFMUState(state)

    def freeFMUstate(self, state):
        return self.freeFMUState(state)

    def serializeFMUstate(self, state):
        return self.serializeFMUState(state)

    def deSerializeFMUstate(self, blob, state=None):
        return self.deserializeFMUState(blob, state)


class Slaves:
    """Extracts an FMU once and makes instances of it. `name` is the
    translational FMU; on the rotational `axis`, its twin, reached by the
    translational names (`vr`, `variable`, `set`, `real`)."""

    def __init__(self, name, tmp, version="2.0", axis="translational"):
        self.name, self.version, self.axis = name, version, axis
        ident = model_name(name, axis)
        self.path = fmu_path(ident, version)
        self.md = read_model_description(self.path)
        self.dir = extract(self.path, unzipdir=str(tmp / f"{ident}-{version}"))
        own = {v.valueReference: v for v in self.md.modelVariables}
        base = self.md if axis == "translational" else read_model_description(fmu_path(name, version))
        # translational name -> this build's variable (the same value reference)
        self.variables = {v.name: own[v.valueReference] for v in base.modelVariables}
        self.variables.update({v.name: v for v in self.md.modelVariables})
        self.names = {n: v.name for n, v in self.variables.items()}
        self.vr = {n: v.valueReference for n, v in self.variables.items()}
        self.made = []

    def variable(self, name):
        """The model variable of this build that the translational `name` means."""
        return self.variables[name]

    def say(self, text):
        """`text` with every translational variable name in this build's names."""
        return re.sub(r"[A-Za-z0-9_]+", lambda m: self.names.get(m.group(0), m.group(0)), text)

    def new(self, name="instance", guid=None, logging=False, logged=None):
        common = dict(
            guid=guid or self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        if self.version == "3.0":
            slave = Fmu3(self.md, **common)
            slave.instantiate(loggingOn=logging, logged=logged)
        else:
            slave = FMU2Slave(**common)
            slave.instantiate(loggingOn=logging, callbacks=logged.callbacks if logged else None)
        self.made.append(slave)
        return slave

    def started(self, name="instance", stop=None, **start):
        """Instantiated, start values applied (by variable name), initialised."""
        s = self.new(name)
        s.setupExperiment(startTime=0.0, stopTime=stop)
        s.enterInitializationMode()
        self.set(s, **start)
        s.exitInitializationMode()
        return s

    def set(self, slave, **values):
        for name, value in values.items():
            v = self.variable(name)
            if v.type in ("Real", "Float64"):
                slave.setReal([v.valueReference], [float(value)])
            elif v.type in ("Integer", "Int32", "Enumeration"):
                slave.setInteger([v.valueReference], [int(value)])
            elif v.type == "Boolean":
                slave.setBoolean([v.valueReference], [bool(value)])
            else:
                slave.setString([v.valueReference], [str(value)])

    def real(self, slave, *names):
        return slave.getReal([self.vr[n] for n in names])


@pytest.fixture(scope="session")
def controller(tmp_path_factory):
    return Slaves("TimeOptimalController", tmp_path_factory.mktemp("fmus"))


@pytest.fixture(scope="session")
def plant(tmp_path_factory):
    return Slaves("RandomFrictionPlant", tmp_path_factory.mktemp("fmus"))


@pytest.fixture(scope="session")
def controller3(tmp_path_factory):
    return Slaves("TimeOptimalController", tmp_path_factory.mktemp("fmus3"), "3.0")


@pytest.fixture(scope="session")
def plant3(tmp_path_factory):
    return Slaves("RandomFrictionPlant", tmp_path_factory.mktemp("fmus3"), "3.0")


@pytest.fixture(scope="session")
def controller_rot(tmp_path_factory):
    return Slaves("TimeOptimalController", tmp_path_factory.mktemp("fmus_rot"), axis="rotational")


@pytest.fixture(scope="session")
def plant_rot(tmp_path_factory):
    return Slaves("RandomFrictionPlant", tmp_path_factory.mktemp("fmus_rot"), axis="rotational")


@pytest.fixture(params=AXES)
def axis(request):
    """Each axis the FMUs are built for (translational, rotational), in turn."""
    return request.param


@pytest.fixture
def axes(axis, controller, plant, controller_rot, plant_rot):
    """`(controller, plant)` Slaves of the FMI 2.0 FMUs of `axis`."""
    return (controller, plant) if axis == "translational" else (controller_rot, plant_rot)


@pytest.fixture
def axis_loop(axes):
    """`loop` over the FMUs of `axis`."""
    from master import closed_loop

    return functools.partial(closed_loop, *axes)


@pytest.fixture
def builds(version, controller, plant, controller3, plant3):
    """`(controller, plant)` Slaves of the build of `version`."""
    return (controller, plant) if version == "2.0" else (controller3, plant3)


@pytest.fixture
def logged():
    return Logged()


@pytest.fixture
def loop(controller, plant):
    """`loop(ctrl={...}, plnt={...}, h=..., stop=...)`: the Gauss-Seidel closed
    loop of master.py over fresh instances of both FMUs, returning a Trajectory."""
    from master import closed_loop

    return functools.partial(closed_loop, controller, plant)
