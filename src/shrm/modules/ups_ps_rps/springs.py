"""The six springs of a module (paper Eq. 34): axial leg springs and bending of the constraint legs."""
import numpy as np

from ...conventions import MATERIAL_DEFAULT
from ...errors import ShrmError


def spring_stiffness(legs, poses, E=MATERIAL_DEFAULT["E"], S=MATERIAL_DEFAULT["S"], EI=MATERIAL_DEFAULT["EI"]):
    """Diagonal of K_p,i (Eq. 34): [E S/r1, E S/r2, E S/r3, 3EI/Z^3, 3EI/Z^3, 3EI/r2^3].

    Units N/m.  legs (..., 3) m, poses (..., 3); E (Pa), S (m^2), EI (N m^2) broadcast (...).
    The PS leg's free length is |Z|; Z = 0 has no bending compliance model and is rejected.
    """
    legs = np.asarray(legs, float)
    Z = np.abs(np.asarray(poses, float)[..., 0])
    if np.any(Z <= 0):
        raise ShrmError("stiffness: Z = 0 (PS leg of zero free length) has no finite bending stiffness")
    E, S, EI = (np.asarray(x, float) for x in (E, S, EI))
    ax = (E * S)[..., None] / legs
    u_ps = 3 * EI / Z**3
    u_rps = 3 * EI / legs[..., 1] ** 3
    return np.concatenate([ax, np.stack([u_ps, u_ps, u_rps], -1)], -1)
