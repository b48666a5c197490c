"""The legs of a 2-UPS/PS+RPS module as the beams of a frame model (paper Eq. 34's springs).

Every leg is an Euler-Bernoulli beam of Young's modulus E and second moment EI / E: the
active legs have the cross-section S (axial springs E S / r_j), the passive PS leg none (its
P joint is free).  The PS leg, clamped at O_i and free to turn at o_i, bends as a cantilever
of length Z (springs 3 EI / Z**3 along X_i and Y_i); the RPS leg, whose R joint turns about
X_i, bends out of its plane along X_i (3 EI / r_2**3).  Frames: :mod:`shrm.conventions`.
"""
import numpy as np

from .conventions import MATERIAL_DEFAULT
from ..base import LegBeam

_X = np.array([1.0, 0.0, 0.0])
_Y = np.array([0.0, 1.0, 0.0])


def leg_beams(material):
    """(LegBeam of r1, r2, r3, ps) for a material {E, S, EI[, G]} (Pa, m^2, N m^2, Pa).

    The RPS leg's section axis z is its R axis X_i; the PS leg's is X_i too (its section and
    releases are the same about both axes, so the choice changes no stiffness)."""
    E, S, EI = (float(material[k]) for k in ("E", "S", "EI"))
    G = float(material.get("G", MATERIAL_DEFAULT["G"]))
    I = EI / E
    return (LegBeam(E, S, I, G),
            LegBeam(E, S, I, G, _X.copy(), ((5, _X.copy()),)),
            LegBeam(E, S, I, G),
            LegBeam(E, 0.0, I, G, _X.copy(), ((3, _X.copy()), (4, _Y.copy()))))
