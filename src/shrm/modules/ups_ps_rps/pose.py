"""Distance between module poses (Z, beta, lambda): max(|dZ|/L, |wrapped angle differences|).

Written once for both engines (:mod:`shrm.numerics.primitives`): ``pose_distance_cs`` is run
by numpy on arrays (:func:`pose_distance`) and compiled by the kernels.
"""
import numpy as np

from ...numerics.angles import angle_gap
from ...numerics.primitives import fmax


def pose_distance_cs(a0, a1, a2, b0, b1, b2, L):
    """Distance (Z/L and rad, pure number) between poses a = (a0 m, a1 rad, a2 rad) and b, for
    a module of base circumradius L (m): max(|a0 - b0| / L, |wrap(a1 - b1)|, |wrap(a2 - b2)|)."""
    dz = abs((a0 - b0) / L)
    da = fmax(angle_gap(a1 - b1), angle_gap(a2 - b2))
    return fmax(dz, da)


def pose_distance(a, b, L):
    """Distance (Z/L and rad) between poses a, b (..., 3) (m, rad, rad) of modules of base
    circumradius L (...,) m, broadcast: shape (...)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    return pose_distance_cs(a[..., 0], a[..., 1], a[..., 2], b[..., 0], b[..., 1], b[..., 2], L)


#: the name older callers use
_pose_distance = pose_distance
