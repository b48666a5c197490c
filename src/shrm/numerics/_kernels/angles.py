"""Compiled angle helpers: wrapping to (-pi, pi] and (cos, sin) updates by angle addition.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

from numba import njit

from ...tolerances import SMALL_ANGLE
from ..angles import PI, wrap
from .bind import compiled

#: the shared formula (shrm.numerics.angles), compiled
_wrap = compiled(wrap, inline="always")


@njit(cache=True)
def _angle_gap(d):
    """shrm.numerics.angles.angle_gap with its selection evaluated lazily: the modulo of wrap
    only where |d| > pi.  The shared function's ``select`` evaluates both branches (cheap
    everywhere else, but a modulo per call here, in the pose distance of every tracked module);
    this twin gives the same values, bit for bit (tests/test_kernel_lanes.py checks it)."""
    return abs(d) if abs(d) <= PI else abs(_wrap(d))


@njit(cache=True)
def _wrap_in_range(a):
    """Wrap to (-pi, pi]; angles already there are returned unchanged (bit for bit)."""
    if a > PI or a <= -PI:
        return _wrap(a)
    return a


@njit(cache=True, inline="always")
def _rotate_small(c, s, d):
    """_rotate's branch for |d| < SMALL_ANGLE (1e-2 rad): Taylor terms of cos d, sin d (the first omitted
    terms are below 3e-21 there)."""
    d2 = d * d
    cd = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0 - d2 * (1.0 / 720.0)))
    sd = d * (1.0 - d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0 - d2 * (1.0 / 5040.0))))
    return c * cd + s * sd, s * cd - c * sd


@njit(cache=True)
def _rotate(c, s, d):
    """(cos(a - d), sin(a - d)) from c = cos a, s = sin a: _rotate_small for |d| < SMALL_ANGLE,
    math.cos/sin otherwise."""
    if abs(d) < SMALL_ANGLE:
        return _rotate_small(c, s, d)
    cd = math.cos(d)
    sd = math.sin(d)
    return c * cd + s * sd, s * cd - c * sd
