"""T*: the time-optimal manoeuvre time of the true friction level.

For Coulomb friction with a constant level nu, rest to rest over a distance
d > 0, the optimal control is one switch of bang-bang (Theorem 8): full
force ahead at a1 = a_max (1 - nu) up to the peak speed w, then full force
back, braking at a2 = a_max (1 + nu) (friction helps), with a_max =
force_max / mass of the plant. The distances add up to
d = w^2/(2 a1) + w^2/(2 a2), so

    w = sqrt(2 d a1 a2 / (a1 + a2)),   T* = w/a1 + w/a2.

Other friction shapes, processes, moving starts or targets have no closed
form; the campaign file is refused for them (config.check_closed_form).
"""

import math


def rest_to_rest(distance, mass, force_max, nu):
    """T* (s) over |distance| from rest to rest, for a level nu with |nu| < 1."""
    d = abs(distance)
    a = force_max / mass
    a1, a2 = a * (1.0 - nu), a * (1.0 + nu)
    w = math.sqrt(2.0 * d * a1 * a2 / (a1 + a2))
    return w / a1 + w / a2
