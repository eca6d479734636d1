"""The controller alone: its outputs against the laws evaluated independently
in reference.py (docs/design.md sections 2, 4, 5, 7; [21]-[24], [45]-[49], [56]-[60]).

Before the first fmi2DoStep, with sample_period = 0, the controller outputs
the continuous-time law at the inputs just set (direct feedthrough); with
actuator = on_off it outputs the sampled law itself at any time.
"""

import itertools

import numpy as np
import pytest

import reference as ref
from master import start

LO, HI = 0.2, 0.4
NU_HAT = 0.3  # bayes with p = q: the median of the uniform density
P = 0.5  # target position
A = 1.5  # a_max = force_max / mass
TOL = 1e-3
GRID = list(itertools.product(np.linspace(-2.0, 3.0, 23), np.linspace(-1.6, 1.6, 19)))


@pytest.fixture
def make(controller):
    made = []

    def new(**values):
        base = dict(nu_min=LO, nu_max=HI, rule="bayes", mass=2.0, force_max=3.0, target_position=P)
        base.update(values)
        s = start(controller, "law", 5.0, base)
        made.append(s)
        return s

    yield new
    for s in made:
        s.terminate()
        s.freeInstance()


def outputs(controller, s, x1, x2):
    controller.set(s, position=x1, velocity=x2)
    u, force = controller.real(s, "u", "force")
    (region,) = s.getInteger([controller.vr["region"]])
    return u, force, region


def in_box(x1, x2, p=P, w=0.0):
    return abs(x1 - p) <= TOL and abs(x2 - w) <= TOL


def near_curve(x1, x2, levels, p=P, w=0.0, eps=1e-6):
    m = -1.0 if w < 0 else 1.0
    return any(abs(m * (x1 - p) - ref.curve(m * x2, m * w, A, *lv)) < eps for lv in levels)


def test_bang_bang_is_example_11_on_the_coulomb_curves(controller, make):
    """[47]: +1 left of the nu_hat curve (K- for x2 > 0, K+ for x2 < 0), -1
    right of it, 0 at the target; force = u force_max; nu_hat reported."""
    s = make()
    assert controller.real(s, "nu_hat")[0] == pytest.approx(NU_HAT, abs=1e-12)
    checked = 0
    for x1, x2 in GRID + [(P, 0.0), (P - 0.3, 0.0), (P + 0.3, 0.0)]:
        if near_curve(x1, x2, [(NU_HAT,)]):
            continue
        u, force, _ = outputs(controller, s, x1, x2)
        expected = 0.0 if in_box(x1, x2) else ref.bang_bang(x1, x2, A, NU_HAT, P)
        assert u == expected, (x1, x2, u)
        assert force == u * 3.0
        checked += 1
    assert checked > 400


def test_the_region_output_is_theorem_8s_partition(controller, make):
    """[21]-[24]: -2 = R-, -1 = Q-, 0 = target, 1 = Q+, 2 = R+ against the
    closed-form K+ and K- of nu_min and nu_max."""
    s = make()
    seen = set()
    states = GRID + [(P, 0.0), (P + 5e-4, -5e-4)]
    # points inside the band Q, between the curves of nu_min and nu_max
    for x2 in (-1.2, -0.4, 0.4, 1.2):
        a, b = ref.curve(x2, 0.0, A, LO), ref.curve(x2, 0.0, A, HI)
        states += [(P + a + th * (b - a), x2) for th in (0.2, 0.5, 0.8)]
    for x1, x2 in states:
        if near_curve(x1, x2, [(LO,), (HI,)]):
            continue
        _, _, region = outputs(controller, s, x1, x2)
        expected = 0 if in_box(x1, x2) else ref.region(x1, x2, A, LO, HI, P)
        assert region == expected, (x1, x2, region)
        seen.add(region)
    assert seen == {-2, -1, 0, 1, 2}


@pytest.mark.parametrize("structure,layer", [("closed_loop_continuous", False),
                                             ("closed_loop_boundary_layer", True)])
def test_the_banded_laws_are_example_12_and_the_boundary_layer(controller, make, structure, layer):
    """[48]-[49]: inside the band between the nu_hat and nu_tilde curves
    u = sigma (1 - (nu_hat - nu_tilde) rho); the boundary layer goes linearly
    from +1 on the left edge to -1 on the right edge; Example 11 outside."""
    off = 0.1
    s = make(structure=structure, nu_tilde_offset=off)
    states = list(GRID)
    for x2 in (-1.4, -0.7, -0.2, 0.2, 0.7, 1.4):
        inner, outer = ref.curve(x2, 0.0, A, NU_HAT), ref.curve(x2, 0.0, A, NU_HAT - off)
        states += [(P + inner + th * (outer - inner), x2) for th in (0.1, 0.5, 0.9)]
    inside = 0
    for x1, x2 in states:
        if in_box(x1, x2) or near_curve(x1, x2, [(NU_HAT,), (NU_HAT - off,)]):
            continue
        u, _, _ = outputs(controller, s, x1, x2)
        expected = ref.banded(x1, x2, A, NU_HAT, off, layer, P)
        assert u == pytest.approx(expected, abs=1e-9), (x1, x2, u, expected)
        inside += abs(expected) < 1.0
    assert inside >= 18


def test_the_velocity_limit_of_bang_bang(controller, make):
    """[59]: -1 for x2 >= b, +1 for x2 <= -b, Example 11 between."""
    b = 0.5
    s = make(velocity_limit=b)
    for x1, x2 in GRID:
        if in_box(x1, x2) or near_curve(x1, x2, [(NU_HAT,)]):
            continue
        u, _, _ = outputs(controller, s, x1, x2)
        expected = -1.0 if x2 >= b else 1.0 if x2 <= -b else ref.bang_bang(x1, x2, A, NU_HAT, P)
        assert u == expected, (x1, x2)


def ramp(v, b, bt):
    return 1.0 if v <= bt else -1.0 if v >= b else 1.0 - 2.0 * (v - bt) / (b - bt)


def test_the_soft_velocity_limit_of_the_banded_laws(controller, make):
    """docs/design.md section 5: u = min(law, r(x2)) for x2 >= 0, max(law, -r(-x2)) below."""
    b, bt, off = 0.5, 0.3, 0.1
    s = make(structure="closed_loop_boundary_layer", nu_tilde_offset=off,
             velocity_limit=b, velocity_limit_tilde=bt)
    for x1, x2 in GRID + [(-1.5, v) for v in (0.35, 0.4, 0.45)] + [(2.5, -v) for v in (0.35, 0.45)]:
        if in_box(x1, x2) or near_curve(x1, x2, [(NU_HAT,), (NU_HAT - off,)]):
            continue
        u, _, _ = outputs(controller, s, x1, x2)
        law = ref.banded(x1, x2, A, NU_HAT, off, True, P)
        expected = min(law, ramp(x2, b, bt)) if x2 >= 0 else max(law, -ramp(-x2, b, bt))
        assert u == pytest.approx(expected, abs=1e-9), (x1, x2)


def test_the_soft_velocity_limit_holds_after_the_first_step(controller, make):
    s = make(structure="closed_loop_boundary_layer", nu_min=0.2, nu_max=0.2, nu_tilde_offset=0.1,
             velocity_limit=0.5, velocity_limit_tilde=0.4, target_position=5.0)
    controller.set(s, position=0.0, velocity=0.45)
    assert controller.real(s, "u")[0] == pytest.approx(0.0, abs=1e-12)  # the law: r(0.45) = 0
    s.doStep(0.0, 1e-3)
    controller.set(s, position=0.0, velocity=0.45)
    assert controller.real(s, "u")[0] == pytest.approx(0.0, abs=0.05)


@pytest.mark.parametrize("w", [0.4, -0.4])
def test_the_three_part_curve_of_a_moving_target(controller, make, w):
    """[60]: part 1 (|x2| > |w|) with nu_min, part 2 (between 0 and w) with
    nu_max, part 3 (reverse motion) with the Bayes nu_hat; +1 left of it, -1
    right of it (mirrored for w < 0); the region against the support curves."""
    s = make(target_velocity=w)
    levels = (LO, HI, NU_HAT)
    checked = 0
    for x1, x2 in GRID:
        if in_box(x1, x2, P, w) or near_curve(x1, x2, [levels, (LO,), (HI,)], P, w):
            continue
        u, _, region = outputs(controller, s, x1, x2)
        m = -1.0 if w < 0 else 1.0
        y1, y2 = m * (x1 - P), m * x2
        expected = m * (1.0 if y1 < ref.curve(y2, m * w, A, *levels) else -1.0)
        assert u == expected, (x1, x2)
        assert region == ref.region(x1, x2, A, LO, HI, P, w), (x1, x2)
        checked += 1
    assert checked > 400


def test_on_off_outputs_the_sampled_law_after_steps(controller, make):
    s = make(actuator="on_off")
    for n, (x1, x2) in enumerate(GRID[::7]):
        if in_box(x1, x2) or near_curve(x1, x2, [(NU_HAT,)]):
            continue
        u, _, _ = outputs(controller, s, x1, x2)
        assert u == ref.bang_bang(x1, x2, A, NU_HAT, P)
        s.doStep(n * 1e-3, 1e-3)


@pytest.mark.parametrize("x2", [0.6, -0.9])
def test_the_proportional_duty_cycle_lands_on_the_curve(controller, make, x2):
    """docs/design.md section 7: in a step where the law switches, u is the duty cycle
    that ends the step (model: nu_hat, Coulomb, exact) on the switching curve;
    the test finds that u itself by bisection on the reference plant."""
    h = 1e-3
    s = make(nu_min=NU_HAT, nu_max=NU_HAT, sample_period=h)
    sigma = -1.0 if x2 > 0 else 1.0
    # a state whose +-1 arc reaches the curve after 0.4 h
    y1 = ref.curve(x2, 0.0, A, NU_HAT)
    lo_, hi_ = -2.0, 2.0
    for _ in range(200):  # the start offset that crosses the curve at 0.4 h
        mid = 0.5 * (lo_ + hi_)
        x, v = ref.plant_step(y1 + mid * 1e-3, x2, -sigma, 0.4 * h, A, NU_HAT)
        g = x - ref.curve(v, 0.0, A, NU_HAT)
        (lo_, hi_) = (mid, hi_) if g < 0 else (lo_, mid)
    x1 = P + y1 + 0.5 * (lo_ + hi_) * 1e-3
    u, _, _ = outputs(controller, s, x1, x2)

    def end_offset(u):
        x, v = ref.plant_step(x1 - P, x2, u, h, A, NU_HAT)
        return x - ref.curve(v, 0.0, A, NU_HAT)

    a_, b_ = -1.0, 1.0
    for _ in range(200):
        m = 0.5 * (a_ + b_)
        (a_, b_) = (m, b_) if end_offset(m) < 0 else (a_, m)
    expected = 0.5 * (a_ + b_)
    assert -1.0 < u < 1.0
    assert u == pytest.approx(expected, abs=1e-7)
    assert abs(end_offset(u)) < 1e-12
