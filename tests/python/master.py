"""A Gauss-Seidel co-simulation master over the two FMUs with fmpy's FMU2Slave.

Per communication step `[t, t + h]`: read the plant's outputs, set them as the
controller's inputs, read the controller's force (direct feedthrough: it
already reflects those inputs), set it as the plant's input, step the
controller, step the plant. Every communication point is recorded.
"""

from dataclasses import dataclass, field

import numpy as np


def enumerated(slaves, values):
    """Start values by name, with enumeration items given by name ("on_off")
    turned into their numbers from the model description."""
    out = {}
    for name, value in values.items():
        v = slaves.variable(name)
        if isinstance(value, str) and v.type == "Enumeration":
            items = {i.name: int(i.value) for i in v.declaredType.items}
            value = items[value]
        out[name] = value
    return out


def start(slaves, name, stop, values):
    """An instance with the start values applied in initialisation mode."""
    return slaves.started(name, stop=stop, **enumerated(slaves, values))


@dataclass
class Trajectory:
    """The communication points of a closed-loop run (arrays of equal length)."""

    h: float
    t: np.ndarray
    x1: np.ndarray
    x2: np.ndarray
    u: np.ndarray
    region: np.ndarray
    reached: np.ndarray
    switches: np.ndarray
    nu: np.ndarray
    target: np.ndarray = field(default=None)
    # further controller outputs by name (closed_loop's `record`)
    outputs: dict = field(default_factory=dict)

    @property
    def arrival(self):
        """The first communication point at which the controller reports `reached`
        (None if never)."""
        hits = np.flatnonzero(self.reached)
        return float(self.t[hits[0]]) if hits.size else None

    @property
    def stays(self):
        """`reached` from its first occurrence to the end of the run."""
        hits = np.flatnonzero(self.reached)
        return bool(hits.size) and bool(self.reached[hits[0]:].all())

    def sign_changes(self, until=None):
        """Sign changes of u (zeros skipped), counted in the test."""
        u = self.u if until is None else self.u[self.t <= until]
        s = np.sign(u[u != 0.0])
        return int(np.count_nonzero(s[1:] != s[:-1]))


def closed_loop(controller, plant, *, h=1e-3, stop=5.0, ctrl=None, plnt=None,
                after_arrival=None, targets=None, record=(), name="loop"):
    """Runs the loop; `ctrl`/`plnt` are start values by name. With
    `after_arrival` the run ends that long after `reached` first shows (or at
    `stop`). `targets(t)` may return a new (target_position, target_velocity)
    to set before the controller's inputs at each communication point.
    `record` names further Real outputs of the controller to record at each
    communication point (`Trajectory.outputs`)."""
    c = start(controller, f"{name}-controller", stop, ctrl or {})
    p = start(plant, f"{name}-plant", stop, plnt or {})
    try:
        return run(controller, plant, c, p, h=h, stop=stop, after_arrival=after_arrival,
                   targets=targets, record=record)
    finally:
        for s in (c, p):
            s.terminate()
            s.freeInstance()


def run(controller, plant, c, p, *, h, stop, t0=0.0, after_arrival=None, targets=None, record=()):
    """The loop over given, initialised instances `c` (controller) and `p`
    (plant) from the communication point t0 to stop (both recorded). The
    controller reads the plant's sensors (measured_position,
    measured_velocity: the true state with exact sensors); the trajectory
    records the true state."""
    cv, pv = controller.vr, plant.vr
    x_vr = [pv["position"], pv["velocity"], pv["nu"], pv["measured_position"], pv["measured_velocity"]]
    in_vr = [cv["position"], cv["velocity"]]
    out_vr = [cv["u"], cv["force"]] + [cv[name] for name in record]
    int_vr = [cv["region"], cv["switch_count"]]
    reached_vr = [cv["reached"]]
    tgt_vr = [cv["target_position"], cv["target_velocity"]]
    force_vr = [pv["force"]]
    rows = []
    n_steps = int(np.floor((stop - t0) / h + 1e-9))  # never past the experiment's stopTime
    end = n_steps
    for n in range(n_steps + 1):
        t = t0 + n * h
        x1, x2, nu, y1, y2 = p.getReal(x_vr)
        if targets is not None:
            tgt = targets(t)
            if tgt is not None:
                c.setReal(tgt_vr, list(tgt))
        c.setReal(in_vr, [y1, y2])
        u, force, *extra = c.getReal(out_vr)
        region, switches = c.getInteger(int_vr)
        (reached,) = c.getBoolean(reached_vr)
        tp, tw = c.getReal(tgt_vr)
        rows.append((t, x1, x2, u, region, reached, switches, nu, tp, tw, *extra))
        if after_arrival is not None and reached and end == n_steps:
            end = min(n_steps, n + round(after_arrival / h))
        if n >= end:
            break
        p.setReal(force_vr, [force])
        c.doStep(t, h)
        p.doStep(t, h)
    a = np.array(rows, dtype=float)
    return Trajectory(
        h=h, t=a[:, 0], x1=a[:, 1], x2=a[:, 2], u=a[:, 3],
        region=a[:, 4].astype(int), reached=a[:, 5].astype(bool),
        switches=a[:, 6].astype(int), nu=a[:, 7], target=a[:, 8:10],
        outputs={name: a[:, 10 + i] for i, name in enumerate(record)},
    )
