"""The six springs of a 6-UPS hexapod: the legs' axial stiffness E S / r_j.

A 6-UPS leg ends in a U and an S joint, so it carries only its axial force (no bending: the
joints release every moment); leg j is the spring ``r<j>`` of stiffness E S / r_j (N/m), the
deflection the Jacobian's row j measures (r_j' of the twist, :mod:`.jacobian`).  The module's
6x6 stiffness in twist coordinates (m_i0, [v; omega]) is then J^T diag(k) J
(:func:`twist_stiffness`).  E (Pa), S (m^2): the material (shrm.conventions.PAPER_MATERIAL).
"""
import numpy as np

from .jacobian import module_jacobian


def spring_stiffness(legs, E, S):
    """(..., 6) (N/m) of legs (..., 6) m and E, S broadcasting with (...): unchecked, inf or 0
    where the products over- or underflow."""
    legs = np.asarray(legs, float)
    E, S = np.asarray(E, float), np.asarray(S, float)
    with np.errstate(over="ignore", under="ignore", divide="ignore", invalid="ignore"):
        return (E * S)[..., None] / legs


def twist_stiffness(base, platform, poses, legs, E, S):
    """K = J^T diag(E S / r_j) J (..., 6, 6) (N/m, N/rad, N m/rad) of the platform's small
    displacement [dp; dtheta] (m_i0, at o_i) at poses (..., 6) and legs (..., 6) m."""
    J = module_jacobian(base, platform, poses)
    k = spring_stiffness(legs, E, S)
    return np.einsum("...ja,...j,...jb->...ab", J, k, J)
