"""The open-loop structures at FMU level (docs/design.md section 4, Examples 9
and 10): planned at fmi2ExitInitializationMode from start_position,
start_velocity and the target inputs, over mc_samples realisations.

* nu_min == nu_max: both reproduce the oracle - the switch falls in the
  communication step that contains t_s, the control stops in the step after
  t_f - and drive the plant onto the target;
* a uniform level: the expected control agrees with
  1 - 2 P(t_s <= t) + P(t_f <= t) from the closed forms within 3/sqrt(N),
  E[t_s] and E[t_f] with quadrature, Example 10 switches at them;
* the same seed gives the same profile, another seed another;
* invalid settings are refused with a message naming the variable.
"""

import math
import re

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

import reference as ref
from conftest import Logged
from master import enumerated

H = 1e-3
TOL = 1e-3
STRUCTURES = ["open_loop_expected_control", "open_loop_expected_switching"]


def planned(controller, values, logged=None):
    """An initialised open-loop controller (raises on fmi2Error)."""
    s = controller.new("open-loop", logging=logged is not None, logged=logged)
    if logged is not None:
        s.setDebugLogging(True, [])
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    controller.set(s, **enumerated(controller, values))
    s.exitInitializationMode()
    return s


def free(s):
    s.terminate()
    s.freeInstance()


def means_from_log(logged):
    text = next(m for m in logged.texts() if "E[t_s]" in m)
    return tuple(float(x) for x in re.findall(r"= ([-+0-9.eE]+) s", text))


KNOWN = [  # (x0, v0, target_position, target_velocity, nu)
    (0.0, 0.0, 1.0, 0.0, 0.2),
    (0.0, 0.0, -2.0, 0.0, 0.3),
    (0.0, 0.5, 1.0, 0.0, 0.2),
    (0.5, -0.6, 1.5, 0.0, 0.4),
    (0.0, 0.0, 1.0, 0.3, 0.2),
]


@pytest.mark.parametrize("structure", STRUCTURES)
@pytest.mark.parametrize("x0,v0,p,w,nu", KNOWN)
def test_a_known_level_reproduces_the_oracle_and_reaches_the_target(loop, structure, x0, v0, p, w, nu):
    opt = ref.time_optimal(x0, v0, 1.0, nu, p, w)
    tr = loop(ctrl=dict(structure=structure, nu_min=nu, nu_max=nu, mc_samples=1, start_position=x0,
                        start_velocity=v0, target_position=p, target_velocity=w),
              plnt=dict(nu_min=nu, nu_max=nu, position_start=x0, velocity_start=v0),
              h=H, stop=opt.t_f + 1.0)
    sigma = opt.sigma
    assert tr.u[0] == sigma
    # the switch: the step-average is the split of sigma and -sigma at t_s
    k = int(np.flatnonzero(tr.u != sigma)[0])
    assert tr.t[k] <= opt.t_s < tr.t[k] + H + 1e-12
    split = ((opt.t_s - tr.t[k]) * sigma - (tr.t[k] + H - opt.t_s) * sigma) / H
    assert tr.u[k] == pytest.approx(split, abs=1e-9)
    assert np.all(tr.u[k + 1:][tr.t[k + 1:] + H <= opt.t_f] == -sigma)
    # the stop: zero from the step after t_f on
    z = int(np.flatnonzero(tr.u == 0.0)[0])
    assert tr.t[z] - H < opt.t_f <= tr.t[z] + 1e-12
    assert np.all(tr.u[z:] == 0.0)
    # the plant on the target at t_f (and, for a rest target, at rest there)
    assert abs(tr.x1[z] - p) <= TOL and abs(tr.x2[z] - w) <= TOL
    assert tr.reached[z]
    if w == 0.0:
        assert abs(tr.x1[-1] - p) <= TOL and tr.x2[-1] == 0.0 and tr.stays


@pytest.mark.parametrize("x0,v0,p,w,nu", KNOWN[:3])
def test_expected_switching_on_an_on_off_actuator(loop, x0, v0, p, w, nu):
    """Example 10 needs only a +-1 actuator: u in {sigma, -sigma, 0}, switching
    at the communication point nearest t_s and stopping at the one nearest
    t_f, so the plant ends within one step's travel of the target."""
    opt = ref.time_optimal(x0, v0, 1.0, nu, p, w)
    tr = loop(ctrl=dict(structure="open_loop_expected_switching", actuator="on_off", nu_min=nu,
                        nu_max=nu, mc_samples=1, start_position=x0, start_velocity=v0,
                        target_position=p),
              plnt=dict(nu_min=nu, nu_max=nu, position_start=x0, velocity_start=v0),
              h=H, stop=opt.t_f + 1.0)
    assert set(np.unique(tr.u)) == {-1.0, 0.0, 1.0}
    k = int(np.flatnonzero(tr.u != opt.sigma)[0])
    z = int(np.flatnonzero(tr.u == 0.0)[0])
    assert abs(tr.t[k] - opt.t_s) <= H / 2 + 1e-12
    assert abs(tr.t[z] - opt.t_f) <= H / 2 + 1e-12
    v_peak = np.max(np.abs(tr.x2))
    assert abs(tr.x1[-1] - p) <= v_peak * H and tr.x2[-1] == 0.0


LO, HI, D = 0.1, 0.5, 1.0


def step_average(f, t, h, n=41):
    return float(np.mean([f(x) for x in np.linspace(t, t + h, n)]))


def test_the_expected_control_of_a_uniform_level_matches_the_closed_forms(controller):
    """Example 9, rest to rest over 1 m, nu uniform on [0.1, 0.5]: the output
    over each step is the step-average of E[U_o] = 1 - 2 P(t_s <= t) + P(t_f <= t)."""
    n, h = 10000, 5e-3
    logged = Logged()
    s = planned(controller, dict(structure="open_loop_expected_control", nu_min=LO, nu_max=HI,
                                 mc_samples=n, seed=5, target_position=D, sample_period=h), logged)
    us = []
    for k in range(560):
        us.append(controller.real(s, "u")[0])
        s.doStep(k * h, h)
    free(s)
    us = np.array(us)
    t = np.arange(us.size) * h

    def expected(x):
        return ref.expected_control(x, D, 1.0, LO, HI)

    instants = range(0, us.size, 12)  # 47 instants over [0, 2.8 s]
    errors = [us[k] - step_average(expected, t[k], h) for k in instants]
    assert max(abs(e) for e in errors) <= 3 / math.sqrt(n), max(errors, key=abs)
    # before the earliest switch it is +1, after the latest arrival 0
    ts_min, tf_max = ref.switch_time(D, 1.0, LO), ref.rest_to_rest_time(D, 1.0, HI)
    assert np.allclose(us[t + h <= ts_min], 1.0, rtol=0, atol=1e-12)
    assert np.all(us[t >= tf_max] == 0.0)
    # E[t_s], E[t_f] of the log against quadrature of the closed forms
    e_ts, e_tf = means_from_log(logged)
    q_ts, q_tf = ref.expected_times(D, 1.0, LO, HI)
    nus = np.linspace(LO, HI, 2001)
    sd_ts = np.std(np.sqrt(D * (1 + nus) / (1 - nus)))
    sd_tf = np.std(2 * np.sqrt(D / (1 - nus**2)))
    assert abs(e_ts - q_ts) <= 4 * sd_ts / math.sqrt(n)
    assert abs(e_tf - q_tf) <= 4 * sd_tf / math.sqrt(n)
    # the impulse: sum of u h is E[t_s - (t_f - t_s)] = E[2 t_s - t_f]
    assert np.sum(us) * h == pytest.approx(2 * e_ts - e_tf, abs=1e-9)


def test_expected_switching_switches_at_the_expected_times(controller):
    """Example 10 with a uniform level: +1 until E[t_s], -1 until E[t_f], the
    same E[.] as the log, which agree with the closed forms."""
    n, h = 4000, 1e-3
    logged = Logged()
    s = planned(controller, dict(structure="open_loop_expected_switching", nu_min=LO, nu_max=HI,
                                 mc_samples=n, seed=9, target_position=D, sample_period=h), logged)
    us = []
    for k in range(2600):
        us.append(controller.real(s, "u")[0])
        s.doStep(k * h, h)
    free(s)
    us, t = np.array(us), np.arange(2600) * h
    e_ts, e_tf = means_from_log(logged)
    q_ts, q_tf = ref.expected_times(D, 1.0, LO, HI)
    assert e_ts == pytest.approx(q_ts, abs=0.01) and e_tf == pytest.approx(q_tf, abs=0.01)
    k = int(np.flatnonzero(us != 1.0)[0])
    z = int(np.flatnonzero(us == 0.0)[0])
    assert t[k] <= e_ts < t[k] + h and t[z] - h < e_tf <= t[z]
    assert np.all(us[k + 1:z - 1] == -1.0) and np.all(us[z:] == 0.0)


@pytest.mark.parametrize("structure", STRUCTURES)
def test_the_same_seed_gives_the_same_profile(controller, structure):
    def profile(seed):
        s = planned(controller, dict(structure=structure, nu_min=LO, nu_max=HI, mc_samples=300,
                                     seed=seed, target_position=D, sample_period=0.01))
        out = []
        for k in range(300):
            out.append(controller.real(s, "u")[0])
            s.doStep(k * 0.01, 0.01)
        free(s)
        return out

    a, b, c = profile(21), profile(21), profile(22)
    assert a == b and a != c


INVALID = [
    (dict(mc_samples=0), "mc_samples"),
    (dict(mc_samples=-3), "mc_samples"),
    (dict(start_position=1.0, target_position=1.0), "start_position"),
    (dict(start_position=0.4, start_velocity=0.3, target_position=0.4, target_velocity=0.3),
     "start_position"),
    (dict(actuator="on_off"), "actuator"),
]


@pytest.mark.parametrize("values,name", INVALID)
def test_invalid_settings_are_refused_with_the_variable_named(controller, values, name):
    """fmi2Error and a message naming the variable: at fmi2ExitInitializationMode
    where the plan is made, or already at fmi2SetInteger for an mc_samples
    outside its declared range [1, inf]."""
    settings = dict(structure="open_loop_expected_control", nu_min=LO, nu_max=HI, target_position=D)
    settings.update(values)
    logged = Logged()
    with pytest.raises(FMICallException) as err:
        planned(controller, settings, logged)
    where = str(err.value)
    errors = [m for status, _, m in logged.messages if status >= 3]
    assert any(f"`{name}`" in m for m in errors), logged.messages
    if name != "mc_samples":
        assert "fmi2ExitInitializationMode" in where
    else:
        assert "fmi2SetInteger" in where or "fmi2ExitInitializationMode" in where


def test_on_off_is_accepted_for_expected_switching(controller):
    s = planned(controller, dict(structure="open_loop_expected_switching", actuator="on_off",
                                 nu_min=LO, nu_max=HI, mc_samples=10, target_position=D))
    assert controller.real(s, "u")[0] == 1.0
    free(s)
