"""The banded structures and the velocity limit through the fmpy master
(docs/design.md sections 4-5, paper Figs. 7-9).

* Fig. 7: Example 12 ("continuous", as the paper states it) arrives for
  every level of the support, and - as docs/design.md section 4 predicts - still
  chatters on the outer curve when nu > nu_hat; the boundary layer with
  minimax_no_overshoot neither overshoots nor chatters.
* Figs. 8-9: the velocity limit b holds to within one step's acceleration,
  the time matches the closed-form limited manoeuvre, and the soft limit
  b_tilde < b settles the cruise speed inside (b_tilde, b).
"""

import numpy as np
import pytest

import reference as ref

H = 1e-3
TOL = 1e-3
LO, HI = 0.1, 0.5
LEVELS = [LO, 0.2, 0.3, 0.4, HI]


def level(nu, **extra):
    return dict(nu_min=nu, nu_max=nu, **extra)


def arrived(tr, d):
    assert tr.arrival is not None, "never reached"
    assert tr.stays and abs(tr.x1[-1] - d) <= TOL and tr.x2[-1] == 0.0
    return tr.arrival


# --- Fig. 7 ---------------------------------------------------------------


@pytest.mark.parametrize("structure", ["closed_loop_continuous", "closed_loop_boundary_layer"])
@pytest.mark.parametrize("nu", LEVELS)
def test_fig7_the_banded_structures_arrive_for_every_level(loop, structure, nu):
    tr = loop(ctrl=dict(structure=structure, nu_min=LO, nu_max=HI, rule="bayes",
                        nu_tilde_offset=0.1, target_position=1.0),
              plnt=level(nu), h=H, stop=12.0, after_arrival=0.3)
    t = arrived(tr, 1.0)
    assert t >= ref.rest_to_rest_time(1.0, 1.0, nu) - 2 * H
    assert np.all(np.abs(tr.u) <= 1.0)
    # at least part of the manoeuvre runs inside the band with |u| < 1
    assert np.count_nonzero(np.abs(tr.u[tr.t < t]) < 1.0) > 50


@pytest.mark.parametrize("nu", [0.4, HI])
def test_fig7_the_continuous_structure_still_chatters_above_its_estimate(loop, nu):
    """docs/design.md section 4: for nu > nu_hat the state is pushed onto the outer
    (nu_tilde) curve, where u jumps between -1 and 1 - (nu_hat - nu_tilde)."""
    tr = loop(ctrl=dict(structure="closed_loop_continuous", nu_min=LO, nu_max=HI, rule="bayes",
                        nu_tilde_offset=0.1, target_position=1.0),
              plnt=level(nu), h=H, stop=12.0, after_arrival=0.1)
    t = arrived(tr, 1.0)
    assert tr.sign_changes(until=t) >= 20


@pytest.mark.parametrize("offset", [0.05, 0.1])
@pytest.mark.parametrize("nu", LEVELS)
def test_fig7_the_boundary_layer_with_minimax_neither_overshoots_nor_chatters(loop, nu, offset):
    d = -1.0 if offset == 0.05 else 1.0  # both directions
    tr = loop(ctrl=dict(structure="closed_loop_boundary_layer", nu_min=LO, nu_max=HI,
                        rule="minimax_no_overshoot", nu_tilde_offset=offset, target_position=d),
              plnt=level(nu), h=H, stop=12.0, after_arrival=0.3)
    t = arrived(tr, d)
    assert np.max(np.sign(d) * (tr.x1 - d)) <= TOL, "overshoot"
    assert tr.sign_changes() <= 2
    assert tr.switches[-1] <= 2
    # sliding inside the band costs time, but not much (nu_hat = nu_min)
    t_star = ref.rest_to_rest_time(1.0, 1.0, nu)
    assert t_star - 2 * H <= t <= 1.1 * t_star


# --- Figs. 8-9 ------------------------------------------------------------

B = 0.5


def limited_time(d, a, nu, b):
    """Rest to rest with |x2| <= b: accelerate at a(1 - nu) to b, cruise,
    brake at a(1 + nu); valid when the unlimited peak speed exceeds b."""
    a1, a2 = a * (1 - nu), a * (1 + nu)
    cruise = abs(d) - b * b / (2 * a1) - b * b / (2 * a2)
    assert cruise > 0
    return b / a1 + b / a2 + cruise / b


@pytest.mark.parametrize("structure", ["closed_loop_bang_bang", "closed_loop_boundary_layer"])
@pytest.mark.parametrize("d", [2.0, -2.0])
def test_fig8_the_velocity_limit_gives_the_limited_time_optimal_manoeuvre(loop, structure, d):
    nu = 0.2
    tr = loop(ctrl=level(nu, structure=structure, velocity_limit=B, target_position=d),
              plnt=level(nu), h=H, stop=10.0, after_arrival=0.3)
    assert np.max(np.abs(tr.x2)) <= B + 1.0 * H
    t = arrived(tr, d)
    t_b = limited_time(d, 1.0, nu, B)
    assert abs(t - t_b) <= 0.005 * t_b + 3 * H, (t, t_b)
    cruise = (tr.t > 1.0) & (tr.t < t_b - 0.6)
    # [57]-[58]: at the limit the control compensates the friction, u = nu f(b)
    assert np.allclose(tr.u[cruise], np.sign(d) * nu, atol=1e-6)
    assert np.allclose(np.abs(tr.x2[cruise]), B, atol=1e-6)


def test_fig8_the_on_off_actuator_chatters_at_the_limit(loop):
    nu = 0.2
    tr = loop(ctrl=level(nu, actuator="on_off", velocity_limit=B, target_position=2.0),
              plnt=level(nu), h=H, stop=10.0, after_arrival=0.3)
    assert np.max(np.abs(tr.x2)) <= B + 1.0 * H
    t = arrived(tr, 2.0)
    t_b = limited_time(2.0, 1.0, nu, B)
    assert abs(t - t_b) <= 0.005 * t_b + 3 * H, (t, t_b)
    assert tr.sign_changes(until=t) > 100


@pytest.mark.parametrize("nu", [0.2, 0.4])
def test_fig9_the_soft_limit_settles_the_cruise_inside_the_ramp(loop, nu):
    """u = min(law, r(x2)), r going from 1 at b_tilde to -1 at b: the cruise
    speed is where r(x2) = nu, x2 = b_tilde + (1 - nu)(b - b_tilde)/2, with no
    sign change of u."""
    bt = 0.4
    tr = loop(ctrl=dict(structure="closed_loop_boundary_layer", nu_min=LO, nu_max=HI,
                        rule="minimax_no_overshoot", velocity_limit=B, velocity_limit_tilde=bt,
                        target_position=2.5),
              plnt=level(nu), h=H, stop=12.0, after_arrival=0.3)
    assert np.max(np.abs(tr.x2)) <= B + 1.0 * H
    t = arrived(tr, 2.5)
    cruise = (tr.t > 2.0) & (tr.t < 3.5)
    assert tr.sign_changes(until=3.5) == 0
    assert np.ptp(tr.x2[cruise]) < 1e-3
    speed = float(np.mean(tr.x2[cruise]))
    assert bt < speed < B - 0.1 * (B - bt), speed
    assert speed == pytest.approx(bt + (1 - nu) * (B - bt) / 2, abs=2e-3)
    assert t > 0
