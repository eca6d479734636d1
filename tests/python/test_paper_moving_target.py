"""A target with non-zero velocity through the fmpy master (docs/design.md section 5,
[60], paper Figs. 10-11): pass target_position at target_velocity within the
tolerances, report `reached`, then hold the cruise speed."""

import numpy as np
import pytest

import reference as ref

H = 1e-3
TOL = 1e-3
HOLD = 1.0  # s of cruise recorded after the arrival


def passes(tr, p, w):
    """The arrival point is on the target within the tolerances, `reached`
    stays latched, and the cruise afterwards keeps the speed at w and the body
    moving with it. Returns the arrival time."""
    t = tr.arrival
    assert t is not None, "never reached"
    i = int(np.flatnonzero(tr.reached)[0])
    assert abs(tr.x1[i] - p) <= TOL and abs(tr.x2[i] - w) <= TOL, (tr.x1[i] - p, tr.x2[i] - w)
    assert tr.stays, "reached dropped during the cruise"
    after = tr.t > t
    assert after.sum() >= HOLD / H - 1
    assert np.all(np.abs(tr.x2[after] - w) <= TOL)
    travelled = tr.x1[-1] - tr.x1[i]
    assert travelled == pytest.approx(w * (tr.t[-1] - t), rel=0.01)
    return t


KNOWN = [  # (x0, v0, target_position, target_velocity)
    (0.0, 0.0, 1.0, 0.3),
    (0.0, 0.0, -1.0, -0.3),
    (0.0, 0.0, 1.0, 0.8),
    (0.0, 1.2, 1.0, 0.3),   # faster than the target speed: brake onto part 1
    (2.0, 0.0, 1.0, 0.3),   # beyond the target: back up, then parts 3 and 2
    (0.0, -0.5, -1.0, -0.6),
]


@pytest.mark.parametrize("actuator", ["proportional", "on_off"])
@pytest.mark.parametrize("x0,v0,p,w", KNOWN)
def test_fig10_a_known_level_passes_the_moving_target_time_optimally(loop, actuator, x0, v0, p, w):
    nu = 0.2
    tr = loop(ctrl=dict(nu_min=nu, nu_max=nu, actuator=actuator, target_position=p, target_velocity=w),
              plnt=dict(nu_min=nu, nu_max=nu, position_start=x0, velocity_start=v0),
              h=H, stop=8.0, after_arrival=HOLD)
    t = passes(tr, p, w)
    t_star = ref.time_optimal(x0, v0, 1.0, nu, p, w).t_f
    assert abs(t - t_star) <= 0.005 * t_star + 3 * H, (t, t_star)
    if actuator == "proportional":
        # the cruise is the friction compensation nu f(w), u = nu sign(w)
        cruise = tr.t > t + 0.05
        assert np.allclose(tr.u[cruise], np.sign(w) * nu, atol=1e-6)


@pytest.mark.parametrize("nu", [0.1, 0.3, 0.5])
@pytest.mark.parametrize("p,w", [(1.0, 0.3), (-1.5, -0.8)])
def test_fig11_the_three_part_curve_arrives_for_levels_across_the_support(loop, nu, p, w):
    """Support [0.1, 0.5]: part 1 with nu_min [39], part 2 with nu_max [40],
    part 3 by the Bayes rule [44]; no faster than the oracle."""
    tr = loop(ctrl=dict(nu_min=0.1, nu_max=0.5, target_position=p, target_velocity=w),
              plnt=dict(nu_min=nu, nu_max=nu), h=H, stop=8.0, after_arrival=HOLD)
    t = passes(tr, p, w)
    assert t >= ref.time_optimal(0.0, 0.0, 1.0, nu, p, w).t_f - 2 * H
    # part 1 (nu_min) never over-estimates the braking: no pass beyond the target
    # faster than w before the arrival
    before = tr.t < t
    assert np.all(np.sign(w) * (tr.x1[before] - p) <= TOL)


def test_fig11_the_target_moves_and_the_controller_follows(loop):
    """A target that moves at its own speed, x_f(t) = p0 + w t, set at every
    communication point: the controller catches it, reports `reached`, and the
    latch follows the moving target during the cruise."""
    nu, w = 0.2, 0.4
    tr = loop(ctrl=dict(nu_min=nu, nu_max=nu, target_position=1.0, target_velocity=w),
              plnt=dict(nu_min=nu, nu_max=nu), h=H, stop=8.0, after_arrival=HOLD,
              targets=lambda t: (1.0 + w * t, w))
    t = tr.arrival
    assert t is not None and tr.stays
    i = int(np.flatnonzero(tr.reached)[0])
    after = tr.t >= t
    assert np.all(np.abs(tr.x1[after] - tr.target[after, 0]) <= TOL)
    assert np.all(np.abs(tr.x2[after] - w) <= TOL)
    assert abs(tr.x1[i] - tr.target[i, 0]) <= TOL


@pytest.mark.parametrize("nu", [0.1, 0.3])
def test_fig11_the_cruise_does_not_limit_cycle(loop, nu):
    tr = loop(ctrl=dict(nu_min=0.1, nu_max=0.5, target_position=1.0, target_velocity=0.3),
              plnt=dict(nu_min=nu, nu_max=nu), h=H, stop=8.0, after_arrival=HOLD)
    t = passes(tr, 1.0, 0.3)
    cruise = tr.t > t + 0.05
    s = np.sign(tr.u[cruise])
    assert np.count_nonzero(s[1:] != s[:-1]) <= 1
    assert np.ptp(tr.u[cruise]) < 0.05


def test_fig10_a_start_that_must_back_up_before_a_fast_target_arrives(loop):
    nu = 0.2
    tr = loop(ctrl=dict(nu_min=nu, nu_max=nu, target_position=1.0, target_velocity=1.5),
              plnt=dict(nu_min=nu, nu_max=nu), h=H, stop=8.0, after_arrival=HOLD)
    t = passes(tr, 1.0, 1.5)
    t_star = ref.time_optimal(0.0, 0.0, 1.0, nu, 1.0, 1.5).t_f
    assert abs(t - t_star) <= 0.005 * t_star + 3 * H


def test_fig11_a_start_beyond_the_target_arrives_at_the_top_of_the_support(loop):
    tr = loop(ctrl=dict(nu_min=0.1, nu_max=0.5, target_position=1.0, target_velocity=0.3),
              plnt=dict(nu_min=0.5, nu_max=0.5, position_start=2.0), h=H, stop=8.0,
              after_arrival=HOLD)
    passes(tr, 1.0, 0.3)
