"""Angles (rad): wrapping to (-pi, pi] and the size of an angle difference.

Written once for both engines (:mod:`shrm.numerics.primitives`): numpy runs these on arrays,
the kernels compile them (:mod:`shrm.numerics._kernels.angles`).
"""
import math

from .primitives import select

PI = math.pi
TWO_PI = 2.0 * math.pi


def wrap(a):
    """Angles a (rad, any shape) wrapped to (-pi, pi]: pi - mod(pi - a, 2 pi)."""
    return PI - ((PI - a) % TWO_PI)


def angle_gap(d):
    """|wrap(d)| (rad): the size of the angle difference d; |d| itself where |d| <= pi already
    (no modulo there)."""
    return select(abs(d) <= PI, abs(d), abs(wrap(d)))


#: the name the tests and older callers use
_wrap = wrap
