"""Time- and position-varying friction levels in the plant (docs/design.md section 1,
processes `ou` and `position`) with the closed loop, the controller given the
support [nu_min, nu_max]: arrival in finite time for paths inside the support.

Lower bound for any path of V in the support, rest to rest over d: no
manoeuvre is faster than accelerating at a (1 - nu_min) and braking at
a (1 + nu_max), T_lb = sqrt(2 d (a1 + a2) / (a1 a2)).
"""

import math

import numpy as np
import pytest

H = 1e-3
TOL = 1e-3
LO, HI = 0.1, 0.5
PROCESSES = {"ou": dict(process="ou", tau=0.3), "position": dict(process="position", ell=0.2)}


def lower_bound(d, a=1.0):
    a1, a2 = a * (1 - LO), a * (1 + HI)
    return math.sqrt(2 * abs(d) * (a1 + a2) / (a1 * a2))


@pytest.mark.parametrize("actuator", ["proportional", "on_off"])
@pytest.mark.parametrize("rule", ["bayes", "minimax_no_overshoot", "minimax_no_sliding"])
@pytest.mark.parametrize("process", list(PROCESSES))
def test_a_varying_level_inside_the_support_is_brought_to_the_target(loop, process, rule, actuator):
    for seed, d in ((1, 1.0), (2, -1.0), (3, 1.5)):
        tr = loop(ctrl=dict(nu_min=LO, nu_max=HI, rule=rule, actuator=actuator, target_position=d),
                  plnt=dict(nu_min=LO, nu_max=HI, seed=seed, **PROCESSES[process]),
                  h=H, stop=10.0, after_arrival=0.5)
        assert np.all((tr.nu >= LO) & (tr.nu <= HI))
        assert np.ptp(tr.nu) > 0.05, "the level did not vary"
        t = tr.arrival
        assert t is not None and tr.stays, (seed, d)
        assert abs(tr.x1[-1] - d) <= TOL and tr.x2[-1] == 0.0
        assert t >= lower_bound(d) - 2 * H
        if rule == "minimax_no_overshoot":
            # nu_hat = nu_min <= V(t): the estimate is never too high, so no overshoot
            assert np.max(np.sign(d) * (tr.x1 - d)) <= TOL


@pytest.mark.parametrize("process", list(PROCESSES))
def test_the_boundary_layer_with_a_varying_level(loop, process):
    for seed in (4, 5):
        tr = loop(ctrl=dict(structure="closed_loop_boundary_layer", nu_min=LO, nu_max=HI,
                            rule="minimax_no_overshoot", nu_tilde_offset=0.1, target_position=1.0),
                  plnt=dict(nu_min=LO, nu_max=HI, seed=seed, **PROCESSES[process]),
                  h=H, stop=10.0, after_arrival=0.5)
        assert tr.arrival is not None and tr.stays
        assert np.max(tr.x1 - 1.0) <= TOL
        assert tr.sign_changes() <= 2
