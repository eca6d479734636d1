"""One closed loop of the two FMUs through fmpy, and what a campaign measures.

The master is Gauss-Seidel, as in the user guide: at each communication
point t_k = k h read the plant's position and velocity, set them as the
controller's inputs, read its force (direct feedthrough), set it as the
plant's input, step both by h. Every run uses fresh instances; each worker
process loads each FMU's library once (`Models`).

Measured on the plant's state, with the controller's tolerances, not on the
controller's own `reached`:
* `T`: the settling time, the communication point from which the state stays
  within position_tolerance and velocity_tolerance of the target up to the
  end of the run; a run ends at `stop_time`, or earlier once the state has
  stayed inside for `hold` seconds. Not inside at the end: `settled` false,
  T = NaN.
* `overshoot`: the largest excursion past the target position (in the
  direction of the move) beyond position_tolerance, >= 0.
* `sign_changes`: sign changes of u (zeros skipped) up to the first arrival
  (the whole run if it never arrives).
"""

import hashlib
import math
import os
import shutil
import tempfile
import time
import atexit
from ctypes import byref

from fmpy import extract, read_model_description
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2Real, fmi2True,
                        fmi2ValueReference)
from fmpy.logging import addLoggerProxy

from . import oracle
from .config import CONTROLLER, PLANT


class RunError(RuntimeError):
    pass


def vrs(refs):
    return (fmi2ValueReference * len(refs))(*refs)


class Log:
    """The FMUs' log messages. fmpy's logger proxy (it formats the variadic
    arguments) forwards to one Python logger per process, the last one
    registered: both FMUs share this one, and `claim` registers it again
    (on a new callbacks struct) where other code in the process registers
    its own, before the messages that must be read."""

    messages = []
    callbacks = None
    _kept = []  # every struct handed to an instance stays valid until the process ends

    @classmethod
    def _log(cls, _env, _instance, _status, _category, message):
        cls.messages.append(message.decode(errors="replace"))

    @classmethod
    def claim(cls):
        if not cls._kept:
            cls._function = fmi2CallbackLoggerTYPE(cls._log)
        callbacks = fmi2CallbackFunctions()
        callbacks.logger = cls._function
        addLoggerProxy(byref(callbacks))
        cls._kept.append(callbacks)
        cls.callbacks = callbacks
        return cls

    @classmethod
    def get(cls):
        return cls if cls.callbacks is not None else cls.claim()


class Model:
    """One FMU, extracted and its library loaded once; fresh instances per run."""

    def __init__(self, path, directory):
        self.md = read_model_description(path)
        self.var = {v.name: v for v in self.md.modelVariables}
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=extract(path, unzipdir=directory),
                               modelIdentifier=self.md.coSimulation.modelIdentifier,
                               instanceName=self.md.modelName)
        self.log = Log.get()

    def vr(self, *names):
        return [self.var[n].valueReference for n in names]

    def start(self, values, stop, logging=False):
        """A fresh instance, start values set (enumerations by item name), initialised."""
        if logging:
            self.log.claim()
        self.log.messages.clear()
        s = self.slave
        s.instantiate(callbacks=self.log.callbacks, loggingOn=logging)
        try:
            s.setupExperiment(startTime=0.0, stopTime=stop)
            s.enterInitializationMode()
            for name, value in values.items():
                v = self.var[name]
                vr = [v.valueReference]
                if v.type == "Enumeration":
                    item = next(i for i in v.declaredType.items if i.name == value)
                    s.setInteger(vr, [int(item.value)])
                elif v.type == "Real":
                    s.setReal(vr, [float(value)])
                elif v.type == "Integer":
                    s.setInteger(vr, [int(value)])
                elif v.type == "Boolean":
                    s.setBoolean(vr, [bool(value)])
                else:
                    s.setString(vr, [str(value)])
            s.exitInitializationMode()
        except Exception as e:
            self.free()
            said = "; ".join(self.log.messages) or str(e)
            raise RunError(f"{self.md.modelName}: {said}") from None
        return s

    def shape(self, s):
        """The friction shape an initialised instance `s` simulates, as the
        oracle takes it (item name and the shape's parameters)."""
        var = self.var["friction_model"]
        (number,) = s.getInteger([var.valueReference])
        shape = {"friction_model": next(i.name for i in var.declaredType.items
                                        if int(i.value) == number)}
        names = ("coulomb_ratio", "stribeck_velocity", "stribeck_exponent", "viscous_k")
        shape.update(zip(names, s.getReal(self.vr(*names))))
        return shape

    def start_value(self, name, values):
        if name in values:
            return values[name]
        return float(self.var[name].start)

    def free(self):
        if self.slave.component is not None:
            self.slave.fmi2FreeInstance(self.slave.component)
            self.slave.component = None


class Models:
    """Both FMUs in one process, from their bytes (a worker may be on another
    machine), cached by content."""

    _cache = {}

    @classmethod
    def get(cls, blobs):
        key = tuple(hashlib.sha256(blobs[m]).hexdigest() for m in (CONTROLLER, PLANT))
        if key not in cls._cache:
            cls._cache[key] = cls(blobs)
        return cls._cache[key]

    def __init__(self, blobs):
        self.dir = tempfile.mkdtemp(prefix="rtoc-campaign-")
        atexit.register(shutil.rmtree, self.dir, True)
        models = {}
        for m in (CONTROLLER, PLANT):
            path = os.path.join(self.dir, f"{m}.fmu")
            with open(path, "wb") as f:
                f.write(blobs[m])
            models[m] = Model(path, os.path.join(self.dir, m))
        self.controller, self.plant = models[CONTROLLER], models[PLANT]


def closed_loop(models, params, *, step, stop_time, hold, oracle_kind):
    """One run: the measurements as a dict (see the module doc)."""
    ctrl_p, plant_p = params["controller"], params["plant"]
    cm, pm = models.controller, models.plant
    wall = time.perf_counter()
    c = cm.start(ctrl_p, stop_time)
    try:
        p = pm.start(plant_p, stop_time)
    except RunError:
        cm.free()
        raise
    try:
        target = cm.start_value("target_position", ctrl_p)
        ptol = cm.start_value("position_tolerance", ctrl_p)
        vtol = cm.start_value("velocity_tolerance", ctrl_p)
        x0 = pm.start_value("position_start", plant_p)
        (nu,) = p.getReal(pm.vr("nu"))
        (nu_hat,) = c.getReal(cm.vr("nu_hat"))
        direction = 1.0 if target >= x0 else -1.0
        n_steps = int(math.floor(stop_time / step + 1e-9))
        # fmpy's checked FMI functions on arrays made once: its getReal/setReal
        # build new ctypes arrays at every call, a third of the loop's time
        x_vr, x = vrs(pm.vr("position", "velocity")), (fmi2Real * 2)()
        c_in = vrs(cm.vr("position", "velocity"))
        c_out, fu = vrs(cm.vr("force", "u")), (fmi2Real * 2)()  # force first: the plant takes fu[:1]
        f_in = vrs(pm.vr("force"))
        pc, cc = p.component, c.component
        p_get, p_set, p_step = p.fmi2GetReal, p.fmi2SetReal, p.fmi2DoStep
        c_get, c_set, c_step = c.fmi2GetReal, c.fmi2SetReal, c.fmi2DoStep
        entered, arrived = None, False
        excursion = -math.inf
        last_sign, changes = 0.0, 0
        t = 0.0
        for k in range(n_steps + 1):
            t = k * step  # computed, never accumulated
            p_get(pc, x_vr, 2, x)
            c_set(cc, c_in, 2, x)
            c_get(cc, c_out, 2, fu)
            e1, x2, u = x[0] - target, x[1], fu[1]
            if direction * e1 > excursion:
                excursion = direction * e1
            if -ptol <= e1 <= ptol and -vtol <= x2 <= vtol:
                arrived = True
                if entered is None:
                    entered = t
                if hold > 0.0 and t - entered >= hold - 1e-12:
                    break
            else:
                entered = None
                if not arrived and u != 0.0:
                    sign = 1.0 if u > 0.0 else -1.0
                    if sign != last_sign:
                        changes += last_sign != 0.0
                        last_sign = sign
            if k == n_steps:
                break
            p_set(pc, f_in, 1, fu)
            c_step(cc, t, step, fmi2True)
            p_step(pc, t, step, fmi2True)
        settled = entered is not None
        T = entered if settled else math.nan
        mass = pm.start_value("mass", plant_p)
        force_max = pm.start_value("force_max", plant_p)
        t_star = (oracle.rest_to_rest(target - x0, mass, force_max, nu, pm.shape(p))
                  if oracle_kind == "closed_form" else math.nan)
        return {
            "nu": nu, "nu_hat": nu_hat, "T": T, "T_star": t_star, "T_ratio": T / t_star,
            "overshoot": max(0.0, excursion - ptol), "sign_changes": changes,
            "settled": settled, "end_time": t, "error": "",
            "wall_time": time.perf_counter() - wall,
        }
    finally:
        cm.free()
        pm.free()


def failed(message, wall):
    return {"nu": math.nan, "nu_hat": math.nan, "T": math.nan, "T_star": math.nan,
            "T_ratio": math.nan, "overshoot": math.nan, "sign_changes": -1, "settled": False,
            "end_time": math.nan, "error": message, "wall_time": time.perf_counter() - wall}


def check_initialises(models, params):
    """None if both FMUs accept the start values, else the FMU's message."""
    try:
        models.controller.start(params["controller"], 1.0, logging=True)
        models.controller.free()
        models.plant.start(params["plant"], 1.0, logging=True)
        models.plant.free()
    except RunError as e:
        return str(e)
    return None
