"""One closed loop of the two FMUs through fmpy, and what a campaign measures:
the reference engine (`engine = "fmpy"`), the loop a user would write. The
native engine (`cosim::campaign`, crates/cosim/src/campaign.rs) runs the
same calls in the same order and gives the same rows bit for bit.

The master is Gauss-Seidel, as in the user guide: at each communication
point t_k = k h read the plant's sensor readings (measured_position,
measured_velocity: its state itself with the sensors exact), set them as the
controller's inputs, read its force (direct feedthrough), set it as the
plant's input, step both by h. Every run uses fresh instances; each worker
process loads each FMU's library once (`Models`).

Measured on the plant's true state, with the controller's tolerances, not on
the controller's own `reached`:
* `T`: the settling time, the communication point from which the state stays
  within position_tolerance and velocity_tolerance of the target up to the
  end of the run; a run ends at `stop_time`, or earlier once the state has
  stayed inside for `hold` seconds. Not inside at the end: `settled` false,
  T = NaN.
* `overshoot`: the largest excursion past the target position (in the
  direction of the move) beyond position_tolerance, >= 0.
* `sign_changes`: sign changes of u (zeros skipped) up to the first arrival
  (the whole run if it never arrives).

A run an FMU refuses (its start values, or a call in the loop) is a row with
`error` = "<FMU>: <what it logged>" ("<FMU> at t = <t> s: ..." in the loop)
and NaN measurements (`failed`); the oracle's columns are the engine's
(engine.run_task).
"""

import hashlib
import math
import os
import shutil
import tempfile
import time
import atexit
from ctypes import byref, sizeof

from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2Real, fmi2True,
                        fmi2ValueReference)
from fmpy.logging import addLoggerProxy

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

    messages = []  # (instance name, message)
    callbacks = None
    _kept = []  # every struct handed to an instance stays valid until the process ends

    @classmethod
    def _log(cls, _env, instance, _status, _category, message):
        cls.messages.append((instance.decode(errors="replace"), message.decode(errors="replace")))

    @classmethod
    def said(cls, instance):
        """What `instance` logged since the messages were cleared."""
        return "; ".join(m for i, m in cls.messages if i == instance)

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
            said = self.log.said(self.md.modelName) or str(e)
            raise RunError(f"{self.md.modelName}: {said}") from None
        return s

    def refused(self, t, e):
        """The RunError of a call of the loop at `t` that failed with `e`."""
        said = self.log.said(self.md.modelName) or str(e)
        return RunError(f"{self.md.modelName} at t = {t:.6f} s: {said}")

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
        key = blobs.get("digest") or tuple(hashlib.sha256(blobs[m]).hexdigest()
                                           for m in (CONTROLLER, PLANT))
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


def closed_loop(models, params, *, step, stop_time, hold):
    """One run: the loop's measurements as a dict (see the module doc)."""
    ctrl_p, plant_p = params["controller"], params["plant"]
    cm, pm = models.controller, models.plant
    wall = time.perf_counter()
    c = cm.start(ctrl_p, stop_time)
    try:
        p = pm.start(plant_p, stop_time)
    except RunError:
        cm.free()
        raise
    who, t = cm, 0.0
    try:
        # what the loop measures against, as the FMUs hold it
        target, ptol, vtol, nu_hat = c.getReal(cm.vr("target_position", "position_tolerance",
                                                   "velocity_tolerance", "nu_hat"))
        x0, nu = p.getReal(pm.vr("position_start", "nu"))
        direction = 1.0 if target >= x0 else -1.0
        n_steps = int(math.floor(stop_time / step + 1e-9))
        # fmpy's checked FMI functions on arrays made once: its getReal/setReal
        # build new ctypes arrays at every call, a third of the loop's time
        x_vr, x = vrs(pm.vr("position", "velocity", "measured_position", "measured_velocity")), \
            (fmi2Real * 4)()
        measured = (fmi2Real * 2).from_buffer(x, 2 * sizeof(fmi2Real))  # x[2:], no copy
        c_in = vrs(cm.vr("position", "velocity"))
        c_out, fu = vrs(cm.vr("force", "u")), (fmi2Real * 2)()  # force first: the plant takes fu[:1]
        f_in = vrs(pm.vr("force"))
        pc, cc = p.component, c.component
        p_get, p_set, p_step = p.fmi2GetReal, p.fmi2SetReal, p.fmi2DoStep
        c_get, c_set, c_step = c.fmi2GetReal, c.fmi2SetReal, c.fmi2DoStep
        entered, arrived = None, False
        excursion = -math.inf
        last_sign, changes = 0.0, 0
        for k in range(n_steps + 1):
            t = k * step  # computed, never accumulated
            who = pm
            p_get(pc, x_vr, 4, x)
            who = cm
            c_set(cc, c_in, 2, measured)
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
            who = pm
            p_set(pc, f_in, 1, fu)
            who = cm
            c_step(cc, t, step, fmi2True)
            who = pm
            p_step(pc, t, step, fmi2True)
        settled = entered is not None
        return {
            "nu": nu, "nu_hat": nu_hat, "T": entered if settled else math.nan,
            "overshoot": max(0.0, excursion - ptol), "sign_changes": changes,
            "settled": settled, "end_time": t, "error": "",
            "wall_time": time.perf_counter() - wall,
        }
    except FMICallException as e:
        raise who.refused(t, e) from None
    finally:
        cm.free()
        pm.free()


def failed(message, wall):
    """The row of a refused run: the error named, every measurement NaN."""
    return {"nu": math.nan, "nu_hat": math.nan, "T": math.nan, "overshoot": math.nan,
            "sign_changes": -1, "settled": False, "end_time": math.nan, "error": message,
            "wall_time": time.perf_counter() - wall}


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
