"""Closed-loop bang-bang (Example 11) through the fmpy master: the estimate
nu_hat against the true level nu (docs/design.md section 3, paper Figs. 3-6).

* Fig. 3, nu_hat = nu: time-optimal, |T - T*| <= 0.005 T* + 3h;
* Fig. 4, nu_hat > nu: overshoot (the closed-form first overshoot) and
  oscillation about the target, arrival in finite time;
* Fig. 5, nu_hat < nu: sliding along the nu_hat curve, no overshoot, the
  closed-form sliding time; on_off chatters, proportional gives the
  fractional equivalent control with few sign changes;
* Fig. 6, a random level and the decision rules: arrival for every level of
  the support, and what the decision theory implies about overshoot and time.
"""

import math
from statistics import NormalDist

import numpy as np
import pytest

import reference as ref
from master import closed_loop, start

H = 1e-3
TOL = 1e-3  # the controller's default position_tolerance and velocity_tolerance


def overshoot(tr, d):
    """The largest excursion past the target in the direction of travel (m)."""
    return float(np.max(np.sign(d) * (tr.x1 - d)))


def crossings(tr, d):
    """Passes through the target position, outside the tolerance band."""
    e = tr.x1 - d
    s = np.sign(e[np.abs(e) > TOL])
    return int(np.count_nonzero(s[1:] != s[:-1]))


def arrived(tr, d):
    """Arrival in finite time, held to the end, resting on the target."""
    assert tr.arrival is not None, "never reached"
    assert tr.stays, "left the target after reaching it"
    assert abs(tr.x1[-1] - d) <= TOL and tr.x2[-1] == 0.0
    return tr.arrival


def level(nu, **extra):
    return dict(nu_min=nu, nu_max=nu, **extra)


# --- Fig. 3 ---------------------------------------------------------------

FIG3 = [  # (nu, mass, force_max, target, start velocity)
    (0.2, 1.0, 1.0, 1.0, 0.0),
    (0.2, 1.0, 1.0, -1.0, 0.0),
    (0.2, 1.0, 1.0, 0.2, 0.0),
    (0.2, 1.0, 1.0, 3.0, 0.0),
    (0.5, 2.0, 3.0, 1.0, 0.0),
    (0.5, 2.0, 3.0, -3.0, 0.0),
    (0.0, 1.0, 1.0, 1.0, 0.0),
    (0.2, 1.0, 1.0, 1.0, 0.6),   # moving towards the target
    (0.2, 1.0, 1.0, 1.0, -0.6),  # moving away from it
    (0.5, 2.0, 3.0, -1.0, 0.6),
    (0.2, 1.0, 1.0, 0.1, 1.0),   # too fast to stop in time: overshoot is optimal
    (0.0, 2.0, 3.0, 0.2, -0.5),
]


@pytest.mark.parametrize("nu,mass,force_max,d,v0", FIG3)
def test_fig3_a_known_level_is_time_optimal(loop, nu, mass, force_max, d, v0):
    m = dict(mass=mass, force_max=force_max)
    tr = loop(ctrl=level(nu, target_position=d, **m), plnt=level(nu, velocity_start=v0, **m),
              h=H, stop=8.0, after_arrival=0.5)
    opt = ref.time_optimal(0.0, v0, force_max / mass, nu, d)
    t = arrived(tr, d)
    assert abs(t - opt.t_f) <= 0.005 * opt.t_f + 3 * H, (t, opt.t_f)
    # Theorem 8: one switch at most; the controller's counter agrees with the test's
    assert tr.sign_changes(until=t) == (1 if opt.t_s < opt.t_f else 0)
    assert tr.switches[tr.t <= t][-1] == tr.sign_changes(until=t)


def test_fig3_without_friction_the_target_is_held_without_drift_or_limit_cycle(loop):
    """docs/design.md section 7: nu = 0, nothing but the controller holds the body: it
    must stay inside the tolerances, come to rest, and stop switching."""
    tr = loop(ctrl=level(0.0, target_position=1.0), plnt=level(0.0), h=H, stop=6.0)
    t = arrived(tr, 1.0)
    assert abs(t - ref.rest_to_rest_time(1.0, 1.0, 0.0)) <= 0.005 * t + 3 * H
    late = tr.t > t + 1.0
    assert np.all(np.abs(tr.x1[tr.t >= t] - 1.0) <= TOL)
    assert np.all(tr.x2[late] == 0.0) and np.all(tr.u[late] == 0.0)
    assert np.ptp(tr.switches[late]) == 0


# --- Fig. 4 ---------------------------------------------------------------


def first_overshoot(d, a, nu, nu_hat):
    """Bang-bang from rest with u = +1 up to the nu_hat curve K-(nu_hat), then
    braking at the true a (1 + nu): the stop lies past the target by
    v^2 (1/(2a(1+nu)) - 1/(2a(1+nu_hat))), v^2 = |d| / (1/(2a(1-nu)) + 1/(2a(1+nu_hat)))."""
    v2 = abs(d) / (1 / (2 * a * (1 - nu)) + 1 / (2 * a * (1 + nu_hat)))
    return v2 * (1 / (2 * a * (1 + nu)) - 1 / (2 * a * (1 + nu_hat)))


@pytest.mark.parametrize("actuator", ["on_off", "proportional"])
@pytest.mark.parametrize("nu,nu_hat,d", [(0.2, 0.4, 1.0), (0.1, 0.35, -1.5), (0.2, 0.3, 1.0)])
def test_fig4_an_estimate_too_high_overshoots_and_oscillates(loop, actuator, nu, nu_hat, d):
    tr = loop(ctrl=level(nu_hat, target_position=d, actuator=actuator), plnt=level(nu),
              h=H, stop=15.0, after_arrival=0.5)
    expected = first_overshoot(d, 1.0, nu, nu_hat)
    assert overshoot(tr, d) == pytest.approx(expected, rel=0.05, abs=2 * TOL)
    assert crossings(tr, d) >= 2, "no oscillation about the target"
    reversals = np.sign(tr.x2[tr.x2 != 0.0])
    assert np.count_nonzero(reversals[1:] != reversals[:-1]) >= 2
    t = arrived(tr, d)
    assert t > ref.rest_to_rest_time(abs(d), 1.0, nu) * 1.1


# --- Fig. 5 ---------------------------------------------------------------


def sliding(d, a, nu, nu_hat):
    """With nu_hat < nu: +1 at a(1 - nu) up to the nu_hat curve, then sliding
    along it, where the velocity falls at the model's a(1 + nu_hat) under the
    equivalent control u = -(1 + nu_hat - nu). Returns (v_peak, T, u_eq)."""
    v = math.sqrt(abs(d) / (1 / (2 * a * (1 - nu)) + 1 / (2 * a * (1 + nu_hat))))
    return v, v / (a * (1 - nu)) + v / (a * (1 + nu_hat)), -(1 + nu_hat - nu)


@pytest.mark.parametrize("actuator", ["on_off", "proportional"])
@pytest.mark.parametrize("nu,nu_hat,d", [(0.2, 0.0, 1.0), (0.2, 0.1, 1.0), (0.4, 0.2, -2.0)])
def test_fig5_an_estimate_too_low_slides(loop, actuator, nu, nu_hat, d):
    tr = loop(ctrl=level(nu_hat, target_position=d, actuator=actuator), plnt=level(nu),
              h=H, stop=10.0, after_arrival=0.5)
    v, t_slide, u_eq = sliding(d, 1.0, nu, nu_hat)
    assert overshoot(tr, d) <= TOL, "overshoot"
    assert np.all(np.sign(d) * tr.x2 >= -TOL), "reversed"
    t = arrived(tr, d)
    assert abs(t - t_slide) <= 0.005 * t_slide + 3 * H, (t, t_slide)
    assert t > ref.rest_to_rest_time(abs(d), 1.0, nu)
    slide = (tr.t > v / (1 - nu) + 0.02) & (tr.t < t - 0.02)
    changes = tr.sign_changes(until=t)
    if actuator == "on_off":
        assert set(np.unique(tr.u)) <= {-1.0, 0.0, 1.0}
        assert changes >= 20, changes  # chattering along the curve
    else:
        assert changes <= 2, changes
        assert np.all(np.abs(tr.u[slide]) < 1.0)
        assert np.median(tr.u[slide]) == pytest.approx(np.sign(d) * u_eq, abs=0.01)


# --- Fig. 6 ---------------------------------------------------------------

LO, HI = 0.1, 0.5
RULES = ["bayes", "minimax_no_overshoot", "minimax_no_sliding"]


@pytest.fixture(scope="module")
def random_levels(controller, plant):
    """Each rule against the same eight random levels (plant nu_min < nu_max,
    constant process, seeds 1..8): {rule: [(nu, T, overshoot)]}."""
    out = {}
    for rule in RULES:
        rows = []
        for seed in range(1, 9):
            tr = closed_loop(controller, plant, h=H, stop=12.0, after_arrival=0.3,
                             ctrl=dict(nu_min=LO, nu_max=HI, rule=rule, target_position=1.0),
                             plnt=dict(nu_min=LO, nu_max=HI, seed=seed))
            rows.append((float(tr.nu[0]), arrived(tr, 1.0), overshoot(tr, 1.0)))
        out[rule] = rows
    return out


def test_fig6_the_seeds_draw_different_levels_inside_the_support(random_levels):
    levels = [nu for nu, _, _ in random_levels["bayes"]]
    assert all(LO <= nu <= HI for nu in levels)
    assert len(set(levels)) == len(levels) and max(levels) - min(levels) > 0.15
    for rule in RULES:
        assert [nu for nu, _, _ in random_levels[rule]] == levels  # same seed, same level


def test_fig6_every_rule_arrives_no_faster_than_the_oracle(random_levels):
    for rule in RULES:
        for nu, t, _ in random_levels[rule]:
            assert t >= ref.rest_to_rest_time(1.0, 1.0, nu) - 2 * H, (rule, nu, t)


def test_fig6_overshoot_happens_exactly_when_the_level_is_below_the_estimate(random_levels):
    """Bayes (p = q): nu_hat = the median 0.3; minimax_no_overshoot never
    overshoots, minimax_no_sliding overshoots unless nu = nu_max."""
    for rule, nu_hat in zip(RULES, [0.3, LO, HI]):
        for nu, _, over in random_levels[rule]:
            if nu < nu_hat - 0.02:
                assert over > 5 * TOL, (rule, nu, over)
            elif nu > nu_hat + 0.005:
                assert over <= TOL, (rule, nu, over)


def test_fig6_bayes_is_never_worse_than_both_minimax_rules(random_levels):
    """nu_hat(Bayes) lies between nu_min and nu_max, and the arrival time grows
    with the estimate's error on either side, so at each level the Bayes time
    is at most the worse of the two minimax times; hence so is its mean. (The
    mean T is not what Bayes minimises - its loss is [36] - and here
    minimax_no_overshoot, which only ever slides, is the fastest on average.)"""
    b, lo, hi = (np.array([t for _, t, _ in random_levels[r]]) for r in RULES)
    assert np.all(b <= np.maximum(lo, hi) + 2 * H)
    assert b.mean() < max(lo.mean(), hi.mean())
    assert lo.mean() < hi.mean()


@pytest.mark.parametrize("nu", [LO, 0.2, 0.3, 0.4, HI])
def test_fig6_bayes_arrives_for_every_level_of_the_support(loop, nu):
    tr = loop(ctrl=dict(nu_min=LO, nu_max=HI, rule="bayes", target_position=1.0),
              plnt=level(nu), h=H, stop=12.0, after_arrival=0.3)
    t = arrived(tr, 1.0)
    assert t >= ref.rest_to_rest_time(1.0, 1.0, nu) - 2 * H
    assert tr.nu[0] == nu


def expected_loss(nu_hat, p, q, grid):
    """E l(nu_hat, V) [36] by quadrature over a grid of the density."""
    nus, w = grid
    loss = np.where(nus >= nu_hat, p * (nus - nu_hat), q * (nu_hat - nus))
    return float(np.sum(loss * w))


@pytest.mark.parametrize("density", ["uniform", "truncated_normal"])
@pytest.mark.parametrize("p,q", [(1.0, 1.0), (3.0, 1.0), (1.0, 4.0)])
def test_fig6_the_bayes_estimate_is_the_quantile_and_minimises_the_expected_loss(controller, density, p, q):
    """[44]: nu_hat = H^-1(p/(p+q)); no other estimate, in particular none of
    the minimax ones [37]-[40], has a smaller expected loss."""
    mean, std = 0.27, 0.08
    s = start(controller, "bayes", 1.0, dict(nu_min=LO, nu_max=HI, density=density, density_mean=mean,
                                            density_std=std, rule="bayes", loss_p=p, loss_q=q))
    (nu_hat,) = controller.real(s, "nu_hat")
    s.terminate()
    s.freeInstance()
    alpha = p / (p + q)
    nus = np.linspace(LO, HI, 40001)
    if density == "uniform":
        expected = LO + alpha * (HI - LO)
        w = np.ones_like(nus)
    else:
        n = NormalDist(mean, std)
        a, b = n.cdf(LO), n.cdf(HI)
        expected = n.inv_cdf(a + alpha * (b - a))
        w = np.exp(-0.5 * ((nus - mean) / std) ** 2)
    assert nu_hat == pytest.approx(expected, abs=1e-6)
    grid = (nus, w / w.sum())
    best = expected_loss(nu_hat, p, q, grid)
    others = [LO, HI, (p * HI + q * LO) / (p + q), nu_hat - 0.01, nu_hat + 0.01]
    assert all(best <= expected_loss(o, p, q, grid) + 1e-12 for o in others)
