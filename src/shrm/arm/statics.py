"""Statics and stiffness of the whole arm (paper Sec. 4, Eqs. 31-37, corrected).

Model: each module is rigid but for six springs (Eq. 34): the three active legs, axial
k = E S / r_j, and the three constraint directions, bending u = 3 EI / len**3 with len = Z_i
(the PS leg's free length) for the PS leg's X_i and Y_i directions and len = r_i2 for the RPS
leg's X_i direction.  G_i = J_Ri J_i**-1 maps module i's spring deflections
q_i = [dr_1, dr_2, dr_3, dd_1, dd_2, dd_3] to the end displacement [dp; dtheta] (m_10, at o_n).

- Spring forces (tension positive, see :mod:`shrm.conventions`): F_s,i = G_i^T W.  The paper's
  Eq. (32b) has a minus sign: it writes the forces the legs exert on the platform.
- Compliance: springs in series add compliances, C = sum_i G_i K_p,i**-1 G_i^T; the printed
  Eq. (37) writes K_p,i^T and a leading minus, which gives no stiffness matrix.  K = C**-1.
- Deflections: q_i = K_p,i**-1 F_s,i (Table IV), end deformation C W (Table V).
"""
from dataclasses import dataclass

import numpy as np

from ..conventions import MATERIAL_DEFAULT, TWIST_DEG_DEFAULT
from ..errors import SingularityError
from ..modules.ups_ps_rps.jacobian import module_jacobian
from ..modules.ups_ps_rps.springs import spring_stiffness
from ..numerics.linalg import _solve, jacobian_condition
from .fk import arm_fk
from .velocity import COND_MAX_DEFAULT, module_to_end


@dataclass(frozen=True)
class ArmStatics:
    """Statics and stiffness of an arm under an end wrench.

    G : (..., n, 6, 6)            module spring deflections -> end displacement
    spring_stiffness : (..., n, 6) diag K_p,i (N/m)
    forces : (..., n, 6)          [F_r1, F_r2, F_r3, F_p1, F_p2, F_p3] (N), tension positive
    deflections : (..., n, 6)     [dr_1..3, dd_1..3] (m)
    compliance : (..., 6, 6)      C (m/N, rad/N, rad/(N m)) at o_n in m_10
    stiffness : (..., 6, 6)       K = C^-1
    deformation : (..., 6)        C W = [dp (m); dtheta (rad)]
    cond : (..., n)               cond(J_i)
    """

    G: np.ndarray
    spring_stiffness: np.ndarray
    forces: np.ndarray
    deflections: np.ndarray
    compliance: np.ndarray
    stiffness: np.ndarray
    deformation: np.ndarray
    cond: np.ndarray


def deflection_maps(L, l, poses, twist=np.deg2rad(TWIST_DEG_DEFAULT), *, cond_max=COND_MAX_DEFAULT):
    """G_i = J_Ri J_i^-1, shape (..., n, 6, 6), and cond(J_i) (..., n)."""
    J = module_jacobian(L, l, poses)
    cond = jacobian_condition(J)
    bad = ~(cond <= cond_max)
    if np.any(bad):
        k = np.argwhere(bad)[0]
        raise SingularityError(f"module {k[-1] + 1}: Jacobian singular (condition number "
                               f"{cond[tuple(k)]:.3g} > cond_max = {cond_max:.3g})")
    JR = module_to_end(arm_fk(poses, twist))
    # G = JR J^-1  <=>  G^T = J^-T JR^T
    Gt = _solve(np.swapaxes(J, -1, -2), np.swapaxes(JR, -1, -2))
    return np.swapaxes(Gt, -1, -2), cond


def arm_statics(L, l, legs, poses, wrench, twist=np.deg2rad(TWIST_DEG_DEFAULT), *, E=MATERIAL_DEFAULT["E"],
                S=MATERIAL_DEFAULT["S"], EI=MATERIAL_DEFAULT["EI"], cond_max=COND_MAX_DEFAULT):
    """Spring forces, deflections, compliance and stiffness of the arm (Eqs. 31-37, corrected).

    Parameters
    ----------
    L, l : array-like, shape (..., n)      circumradii (m)
    legs : array-like, shape (..., n, 3)   leg lengths (m)
    poses : array-like, shape (..., n, 3)  module poses
    wrench : array-like, shape (..., 6)    [F (N); T (N m)] at o_n in m_10
    E, S, EI : array-like, shape (..., n)  per-module material (Pa, m^2, N m^2)
    """
    G, cond = deflection_maps(L, l, poses, twist, cond_max=cond_max)
    kp = spring_stiffness(legs, poses, E, S, EI)
    W = np.asarray(wrench, float)
    forces = np.einsum("...nji,...j->...ni", G, W)
    defl = forces / kp
    # C = sum_i G_i K_p,i^-1 G_i^T as one (6 x 6n) @ (6n x 6) product
    A = np.moveaxis(G * (1.0 / kp)[..., None, :], -3, -2)
    B = np.moveaxis(G, -3, -2)
    A = A.reshape(A.shape[:-2] + (-1,))
    B = B.reshape(B.shape[:-2] + (-1,))
    C = A @ np.swapaxes(B, -1, -2)
    C = 0.5 * (C + np.swapaxes(C, -1, -2))
    K = np.linalg.inv(C)
    K = 0.5 * (K + np.swapaxes(K, -1, -2))
    dev = np.einsum("...ij,...j->...i", C, W)
    return ArmStatics(G=G, spring_stiffness=kp, forces=forces, deflections=defl, compliance=C,
                      stiffness=K, deformation=dev, cond=cond)
