"""The six springs of a module (paper Eq. 34): axial leg springs and bending of the constraint legs."""
import numpy as np

from ...argcheck import as_array, batch_shape
from .conventions import MATERIAL_DEFAULT, SPRING_LABELS
from ...errors import ShrmError
from .scale import row_text


def spring_stiffness(legs, poses, E=MATERIAL_DEFAULT["E"], S=MATERIAL_DEFAULT["S"], EI=MATERIAL_DEFAULT["EI"]):
    """Diagonal of K_p,i (Eq. 34): [E S/r1, E S/r2, E S/r3, 3EI/Z^3, 3EI/Z^3, 3EI/r2^3].

    The PS leg's free length is |Z|; Z = 0 has no bending compliance model and is rejected, as
    are stiffnesses that over- or underflow (a ShrmError naming the row).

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
        Spring stiffnesses (N/m), in the order of :data:`.conventions.SPRING_NAMES`.
    """
    where = "spring_stiffness"
    legs = as_array(legs, "legs", where, tail=(3,), positive=True)
    poses = as_array(poses, "poses", where, tail=(3,))
    E, S, EI = (as_array(x, name, where, positive=True) for x, name in ((E, "E"), (S, "S"), (EI, "EI")))
    shape = batch_shape(where, legs=legs.shape[:-1], poses=poses.shape[:-1], E=E.shape, S=S.shape, EI=EI.shape)
    kp = _spring_stiffness(legs, poses, E, S, EI)
    bad = ~(np.isfinite(kp) & (kp > 0)).all(-1)
    if bad.any():
        i = int(np.flatnonzero(np.broadcast_to(bad, shape).ravel())[0])
        flat = np.broadcast_to(kp, shape + (6,)).reshape(-1, 6)
        Z = np.broadcast_to(poses[..., 0], shape).reshape(-1)[i]
        raise ShrmError(f"{where}{row_text(shape, i)}: {spring_problem(flat[i], Z)}")
    return kp


def spring_problem(kp, Z):
    """What is wrong with a module's spring stiffnesses kp (6,) (N/m) at the pose coordinate Z
    (m) and what to do, as one phrase for an error message; None when all six are positive
    and finite."""
    bad = np.flatnonzero(~(np.isfinite(kp) & (kp > 0)))
    if not bad.size:
        return None
    j = int(bad[0])
    if j in (3, 4) and Z == 0:
        return ("Z = 0 (the PS leg has zero free length): no finite bending stiffness; choose another "
                "assembly mode ('mode' or 'pose_hint')")
    return (f"the stiffness of spring {SPRING_LABELS[j]} is {kp[j]:.6g} N/m, not a positive finite number: "
            "the material (E, S, EI) with these lengths leaves the double range; check the material")


def _spring_stiffness(legs, poses, E, S, EI):
    """:func:`spring_stiffness` of checked float arrays, unchecked result: +inf where Z = 0,
    inf or 0 where the product over- or underflows (the callers test it: :func:`spring_problem`)."""
    Z = np.abs(poses[..., 0])
    with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
        ax = (E * S)[..., None] / legs
        u_ps = 3 * EI / Z**3
        u_rps = 3 * EI / legs[..., 1] ** 3
    return np.concatenate([ax, np.stack([u_ps, u_ps, u_rps], -1)], -1)
