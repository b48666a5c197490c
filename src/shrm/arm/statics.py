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

from ..argcheck import as_arm_array, as_array, batch_shape
from ..modules.ups_ps_rps.checks import check_module_poses
from ..conventions import MATERIAL_DEFAULT, TWIST_DEG_DEFAULT
from ..engine import resolve
from ..modules.ups_ps_rps.jacobian import _module_jacobian
from ..errors import ShrmError
from ..modules.ups_ps_rps.scale import place_text
from ..modules.ups_ps_rps.springs import _spring_stiffness, spring_problem
from ..numerics.linalg import _solve
from ..tolerances import COND_MAX_DEFAULT
from .fk import _arm_fk, arm_fk_modules, twist_angles
from .velocity import check_arm_options, check_cond, module_to_end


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
    engine : str                  the engine that made it, "numba" or "numpy"
    """

    G: np.ndarray
    spring_stiffness: np.ndarray
    forces: np.ndarray
    deflections: np.ndarray
    compliance: np.ndarray
    stiffness: np.ndarray
    deformation: np.ndarray
    cond: np.ndarray
    engine: str = "numpy"


def deflection_maps(L, l, poses, twist_angle=np.deg2rad(TWIST_DEG_DEFAULT), *, cond_max=COND_MAX_DEFAULT,
                    engine=None):
    """G_i = J_Ri J_i^-1 of an arm of 2-UPS/PS+RPS modules (any arm: :func:`deflection_maps_modules`).

    Parameters
    ----------
    L, l : array-like, shape (..., n)        circumradii (m)
    poses : array-like, shape (..., n, 3)    module poses (Z [m], beta [rad], lambda [rad])
    twist_angle : float                      angle (rad) between modules (:func:`shrm.arm_fk`)
    cond_max : float                         bound on cond(J_i) (1)
    engine : {None, "auto", "numba", "numpy"}  :mod:`shrm.engine`

    Returns
    -------
    G : ndarray, shape (..., n, 6, 6)        module spring deflections -> end displacement
    cond : ndarray, shape (..., n)           cond(J_i)
    """
    L, l, poses = check_module_poses(L, l, poses, "deflection_maps", arm=True)
    cond_max, twist_angle = check_arm_options("deflection_maps", cond_max, twist_angle)
    return _maps(L, l, poses, twist_angle, cond_max, resolve(engine))


def _maps(L, l, poses, twist_angle, cond_max, eng):
    """:func:`deflection_maps` of checked arrays and a resolved engine."""
    ang = twist_angles(poses.shape[-2], twist_angle)
    return _deflection_maps(_module_jacobian(L, l, poses, eng), _arm_fk(poses, ang, eng), cond_max, eng, L)


def deflection_maps_modules(arm, poses, *, cond_max=COND_MAX_DEFAULT, engine=None):
    """:func:`deflection_maps` of an :class:`~shrm.arm.model.Arm`, from its modules' Jacobians.

    Parameters
    ----------
    arm : Arm
    poses : array-like, shape (..., n, dof)  module poses (each module type's coordinates, SI: m, rad)
    cond_max : float                         bound on cond(J_i) (1)
    engine : {None, "auto", "numba", "numpy"}  :mod:`shrm.engine`

    Returns
    -------
    G : ndarray, shape (..., n, 6, 6)
    cond : ndarray, shape (..., n)
    """
    poses = arm.check_array(poses, "poses", "deflection_maps_modules")
    cond_max = check_arm_options("deflection_maps_modules", cond_max)
    eng = resolve(engine)
    return _deflection_maps(arm.jacobians(poses, engine=eng), arm_fk_modules(arm, poses, engine=eng), cond_max,
                            eng, arm.sizes)


def _deflection_maps(J, frames, cond_max, eng, size):
    """G_i and cond(J_i) from module Jacobians J (..., n, 6, 6), the arm's frames and the
    modules' sizes (m, :func:`~shrm.arm.velocity.check_cond`)."""
    cond = check_cond(J, cond_max, "arm", eng, arm=True, size=size)
    JR = module_to_end(frames)
    # G = JR J^-1  <=>  G^T = J^-T JR^T
    Gt = _solve(np.swapaxes(J, -1, -2), np.swapaxes(JR, -1, -2), engine=eng)
    return np.swapaxes(Gt, -1, -2), cond


def arm_statics(L, l, legs, poses, wrench, twist_angle=np.deg2rad(TWIST_DEG_DEFAULT), *, E=MATERIAL_DEFAULT["E"],
                S=MATERIAL_DEFAULT["S"], EI=MATERIAL_DEFAULT["EI"], cond_max=COND_MAX_DEFAULT, engine=None):
    """Spring forces, deflections, compliance and stiffness of an arm of 2-UPS/PS+RPS modules
    (Eqs. 31-37, corrected; any arm: :func:`arm_statics_modules`).

    Parameters
    ----------
    L, l : array-like, shape (..., n)      circumradii (m)
    legs : array-like, shape (..., n, 3)   leg lengths (m)
    poses : array-like, shape (..., n, 3)  module poses (Z [m], beta [rad], lambda [rad])
    wrench : array-like, shape (..., 6)    [F (N); T (N m)] at o_n in m_10
    twist_angle : float                    angle (rad) between modules (:func:`shrm.arm_fk`)
    E, S, EI : array-like, shape (..., n)  per-module material (Pa, m^2, N m^2)
    cond_max : float                       bound on cond(J_i) (1)
    engine : {None, "auto", "numba", "numpy"}  :mod:`shrm.engine`

    Returns
    -------
    ArmStatics

    Raises
    ------
    SingularityError
        Some cond(J_i) > cond_max.
    """
    where = "arm_statics"
    cond_max, twist_angle = check_arm_options(where, cond_max, twist_angle)
    L, l, poses = check_module_poses(L, l, poses, where, arm=True)
    legs = as_arm_array(legs, "legs", where, 3, positive=True)
    wrench = as_array(wrench, "wrench", where, tail=(6,))
    E, S, EI = (as_array(x, name, where, positive=True) for x, name in ((E, "E"), (S, "S"), (EI, "EI")))
    arm_shape = batch_shape(where, poses=poses.shape[:-1], legs=legs.shape[:-1], wrench=wrench.shape[:-1] + (1,))
    for name, x in (("E", E), ("S", S), ("EI", EI)):  # one value, one per module, or per arm and module
        if batch_shape(where, **{name: x.shape, "the arm": arm_shape}) != arm_shape:
            raise ShrmError(f"{where}: {name} of shape {x.shape} does not fit the arm's modules {arm_shape}")
    eng = resolve(engine)
    G, cond = _maps(L, l, poses, twist_angle, cond_max, eng)
    return _statics(G, cond, _spring_stiffness(legs, poses, E, S, EI), wrench, eng, poses)


def arm_statics_modules(arm, legs, poses, wrench, *, cond_max=COND_MAX_DEFAULT, engine=None):
    """:func:`arm_statics` of an :class:`~shrm.arm.model.Arm`: its modules' Jacobians and
    springs (:meth:`~shrm.modules.base.ModuleType.spring_stiffness`) with its materials.

    Parameters
    ----------
    arm : Arm
    legs : array-like, shape (..., n, dof)   leg lengths (m)
    poses : array-like, shape (..., n, dof)  module poses (each module type's coordinates, SI: m, rad)
    wrench : array-like, shape (..., 6)      [F (N); T (N m)] at o_n in m_10
    cond_max : float                         bound on cond(J_i) (1)
    engine : {None, "auto", "numba", "numpy"}  :mod:`shrm.engine`

    Returns
    -------
    ArmStatics
    """
    where = "arm_statics_modules"
    cond_max = check_arm_options(where, cond_max)
    legs = arm.check_array(legs, "legs", where, positive=True)
    poses = arm.check_array(poses, "poses", where)
    wrench = as_array(wrench, "wrench", where, tail=(6,))
    batch_shape(where, poses=poses.shape[:-1], legs=legs.shape[:-1], wrench=wrench.shape[:-1] + (1,))
    eng = resolve(engine)
    G, cond = deflection_maps_modules(arm, poses, cond_max=cond_max, engine=eng)
    return _statics(G, cond, arm.spring_stiffness(legs, poses), wrench, eng, poses)


def _check_finite(where, name, x, advice):
    """A ShrmError "where: the <name> is not finite (...); <advice>" unless x is finite."""
    if not np.isfinite(x).all():
        raise ShrmError(f"{where}: the {name} is not finite (it overflows); {advice}")


def _statics(G, cond, kp, W, eng, poses, where="arm"):
    """ArmStatics from G (..., n, 6, 6), cond (..., n), spring stiffnesses kp (..., n, 6), the
    end wrench W (..., 6) and the poses (..., n, dof) (for messages).  Every spring stiffness must be positive and finite, and so must the
    results (C, K, forces, deflections): else a ShrmError naming the module or the quantity."""
    bad = ~(np.isfinite(kp) & (kp > 0)).all(-1)
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        Z = np.broadcast_to(poses[..., 0], bad.shape)[idx]
        raise ShrmError(f"{where}{place_text(idx, arm=True)}: {spring_problem(kp[idx], Z)}")
    with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
        forces = np.einsum("...nji,...j->...ni", G, W)
        defl = forces / kp
        # C = sum_i G_i K_p,i^-1 G_i^T as one (6 x 6n) @ (6n x 6) product
        A = np.moveaxis(G * (1.0 / kp)[..., None, :], -3, -2)
        B = np.moveaxis(G, -3, -2)
        A = A.reshape(A.shape[:-2] + (A.shape[-2] * A.shape[-1],))
        B = B.reshape(B.shape[:-2] + (B.shape[-2] * B.shape[-1],))
        C = A @ np.swapaxes(B, -1, -2)
        C = 0.5 * (C + np.swapaxes(C, -1, -2))
        _check_finite(where, "compliance C", C, "the springs are too soft or too stiff for double precision; "
                      "check the material (E, S, EI) and the lengths")
        try:
            K = np.linalg.inv(C)
        except np.linalg.LinAlgError:
            raise ShrmError(f"{where}: the compliance C is singular: no stiffness matrix; check the material "
                            "(E, S, EI)") from None
        K = 0.5 * (K + np.swapaxes(K, -1, -2))
        dev = np.einsum("...ij,...j->...i", C, W)
    _check_finite(where, "stiffness K", K, "the compliance C is singular to double precision; check the "
                  "material (E, S, EI)")
    if not (np.diagonal(K, axis1=-2, axis2=-1) > 0).all():
        raise ShrmError(f"{where}: the stiffness K has a diagonal entry <= 0 (not positive definite to double "
                        "precision: the springs' stiffnesses span too many orders of magnitude); check the "
                        "material (E, S, EI)")
    for name, x in (("spring forces", forces), ("spring deflections", defl), ("end deformation C W", dev)):
        _check_finite(where, name, x, "the load is too large for double precision; check [load]")
    return ArmStatics(G=G, spring_stiffness=kp, forces=forces, deflections=defl, compliance=C,
                      stiffness=K, deformation=dev, cond=cond, engine=eng)
