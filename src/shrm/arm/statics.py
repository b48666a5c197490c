"""Statics and stiffness of the whole arm (paper Sec. 4, Eqs. 31-37, corrected), for arms of any
module types.

Model: each module is rigid but for six springs, the rows of its Jacobian: its type's
:meth:`~shrm.modules.base.ModuleType.spring_stiffness` (the paper's module: Eq. 34).  G_i = J_Ri J_i**-1 maps module i's spring deflections
q_i (its type's ``spring_names`` order) to the end displacement [dp; dtheta] (m_10, at o_n).
The conveniences ``deflection_maps`` and ``arm_statics`` of the paper's module type (sizes
instead of an Arm) live in that type's folder (importable from here for a deprecation period).

- Spring forces (tension positive, see :mod:`shrm.conventions`): F_s,i = G_i^T W.  The paper's
  Eq. (32b) has a minus sign: it writes the forces the legs exert on the platform.
- Compliance: springs in series add compliances, C = sum_i G_i K_p,i**-1 G_i^T; the printed
  Eq. (37) writes K_p,i^T and a leading minus, which gives no stiffness matrix.  K = C**-1.
- Deflections: q_i = K_p,i**-1 F_s,i (Table IV), end deformation C W (Table V).
"""
from dataclasses import dataclass

import numpy as np

from ..argcheck import as_array, batch_shape
from ..engine import resolve
from ..errors import ShrmError
from ..numerics.linalg import _solve
from ..numerics.units import place_text
from ..tolerances import COND_MAX_DEFAULT
from .fk import arm_fk_modules
from .velocity import check_arm_options, check_cond, module_to_end


@dataclass(frozen=True)
class ArmStatics:
    """Statics and stiffness of an arm under an end wrench.

    G : (..., n, 6, 6)            module spring deflections -> end displacement
    spring_stiffness : (..., n, 6) diag K_p,i (N/m)
    forces : (..., n, 6)          spring forces (N), tension positive, in each module type's
                                  spring_names order (the actuated legs first)
    deflections : (..., n, 6)     spring deflections (m) in that order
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


def deflection_maps_modules(arm, poses, *, cond_max=COND_MAX_DEFAULT, engine=None):
    """G_i = J_Ri J_i^-1 of an :class:`~shrm.arm.model.Arm` of modules of any types, from its
    modules' Jacobians.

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
    return maps_of(arm.jacobians(poses, engine=eng), arm_fk_modules(arm, poses, engine=eng), cond_max,
                            eng, arm.sizes)


def maps_of(J, frames, cond_max, eng, size):
    """G_i and cond(J_i) from module Jacobians J (..., n, 6, 6), the arm's frames and the
    modules' sizes (m, :func:`~shrm.arm.velocity.check_cond`)."""
    cond = check_cond(J, cond_max, "arm", eng, arm=True, size=size)
    JR = module_to_end(frames)
    # G = JR J^-1  <=>  G^T = J^-T JR^T
    Gt = _solve(np.swapaxes(J, -1, -2), np.swapaxes(JR, -1, -2), engine=eng)
    return np.swapaxes(Gt, -1, -2), cond


def arm_statics_modules(arm, legs, poses, wrench, *, cond_max=COND_MAX_DEFAULT, engine=None):
    """Spring forces, deflections, compliance and stiffness (Eqs. 31-37, corrected) of an
    :class:`~shrm.arm.model.Arm` of modules of any types: its modules' Jacobians and springs
    (:meth:`~shrm.modules.base.ModuleType.spring_stiffness`) with its materials.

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
    kp = arm.spring_stiffness(legs, poses)
    return statics_of(G, cond, kp, wrench, eng,
                      lambda idx: arm.modules[idx[-1]].spring_problem(kp[idx], np.broadcast_to(poses, kp.shape[:-1] + (
                          poses.shape[-1],))[idx]))


def _check_finite(where, name, x, advice):
    """A ShrmError "where: the <name> is (are) not finite (...); <advice>" unless x is finite
    (``name`` ending in "s": a plural)."""
    if not np.isfinite(x).all():
        verb = "are" if name.endswith("s") else "is"
        raise ShrmError(f"{where}: the {name} {verb} not finite (they overflow); {advice}" if verb == "are" else
                        f"{where}: the {name} is not finite (it overflows); {advice}")


def statics_of(G, cond, kp, W, eng, problem, where="arm"):
    """ArmStatics from G (..., n, 6, 6), cond (..., n), spring stiffnesses kp (..., n, 6) and the
    end wrench W (..., 6); ``problem(idx)`` is the phrase of what is wrong with the springs of
    the module at index idx of kp's batch (..., n) (for messages).  Every spring stiffness must
    be positive and finite, and so must the results (C, K, forces, deflections): else a
    ShrmError naming the module or the quantity."""
    bad = ~(np.isfinite(kp) & (kp > 0)).all(-1)
    if bad.any():
        idx = tuple(int(i) for i in np.argwhere(bad)[0])
        raise ShrmError(f"{where}{place_text(idx, arm=True)}: {problem(idx)}")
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
