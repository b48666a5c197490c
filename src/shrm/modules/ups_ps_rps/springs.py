"""The six springs of a module (paper Eq. 34): axial leg springs and bending of the constraint legs."""
import numpy as np

from ...argcheck import as_array, batch_shape
from ...conventions import MATERIAL_DEFAULT
from ...errors import ShrmError


def spring_stiffness(legs, poses, E=MATERIAL_DEFAULT["E"], S=MATERIAL_DEFAULT["S"], EI=MATERIAL_DEFAULT["EI"]):
    """Diagonal of K_p,i (Eq. 34): [E S/r1, E S/r2, E S/r3, 3EI/Z^3, 3EI/Z^3, 3EI/r2^3].

    The PS leg's free length is |Z|; Z = 0 has no bending compliance model and is rejected.

    Parameters
    ----------
    legs : array-like, shape (..., 3)
        Leg lengths (m), positive.
    poses : array-like, shape (..., 3)
        Module poses (Z [m], beta [rad], lambda [rad]), finite.
    E, S, EI : array-like, shape (...)
        Young's modulus (Pa), leg cross-section (m^2), bending stiffness of the constraint
        legs (N m^2), positive.

    Returns
    -------
    ndarray, shape (..., 6)
        Spring stiffnesses (N/m), in the order of :data:`shrm.conventions.SPRING_NAMES`.
    """
    where = "spring_stiffness"
    legs = as_array(legs, "legs", where, tail=(3,), positive=True)
    poses = as_array(poses, "poses", where, tail=(3,))
    E, S, EI = (as_array(x, name, where, positive=True) for x, name in ((E, "E"), (S, "S"), (EI, "EI")))
    batch_shape(where, legs=legs.shape[:-1], poses=poses.shape[:-1], E=E.shape, S=S.shape, EI=EI.shape)
    return _spring_stiffness(legs, poses, E, S, EI)


def _spring_stiffness(legs, poses, E, S, EI):
    """:func:`spring_stiffness` of checked float arrays (the arm functions check once)."""
    Z = np.abs(poses[..., 0])
    if np.any(Z <= 0):
        raise ShrmError("stiffness: Z = 0 (PS leg of zero free length) has no finite bending stiffness")
    ax = (E * S)[..., None] / legs
    u_ps = 3 * EI / Z**3
    u_rps = 3 * EI / legs[..., 1] ** 3
    return np.concatenate([ax, np.stack([u_ps, u_ps, u_rps], -1)], -1)
