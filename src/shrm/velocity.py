"""Module Jacobians with constraint wrenches (paper Eqs. 23-26) and whole-arm velocity (Eqs. 27-30).

Frames, twist ordering and units: :mod:`shrm.conventions`.  Module twists ``[v; omega]`` are
of the platform relative to its base, v at o_i, in m_i0.  End twists are of the terminal
platform, v at o_n, in m_10.  Everything broadcasts over leading batch axes.
"""
from dataclasses import dataclass

import numpy as np

from ._engine import kernels
from .arm import arm_fk
from .conventions import TWIST_DEG_DEFAULT
from .errors import SingularityError
from .module_ik import module_points

#: default bound on the condition number of J_i beyond which it is called singular
COND_MAX_DEFAULT = 1e10


def module_jacobian(L, l, poses):
    """Module Jacobian J_i (6x6) of Eq. (26), corrected as in docs/paper-comparison.md.

    Rows 0-2: active legs j = 1..3, [delta_j^T, (e_j x delta_j)^T] with delta_j the unit vector
    A_j -> B_j and e_j = B_j - o_i (Eq. 23).  Rows 3-5: constraint wrenches (Eq. 25): the PS leg's
    forces along X_i and Y_i through o_i, [X^T, 0] and [Y^T, 0] (the printed d_i1 = d_i2 = -o_i
    would give them a moment about o_i, which a force through o_i does not have), and the RPS
    leg's force along X_i through B_i2, [X^T, ((B_i2 - o_i) x X)^T].

    J maps the module twist [v_oi; omega_i] (m_i0) to [r1', r2', r3', 0, 0, 0] (m/s).

    Parameters
    ----------
    L, l : array-like, shape (...,)    circumradii (m)
    poses : array-like, shape (..., 3) (Z, beta, lambda)

    Returns
    -------
    J : ndarray, shape (..., 6, 6)
    """
    kern = kernels()
    if kern is not None:  # compiled, same formulas (shrm._kernels._module_jacobian)
        poses = np.asarray(poses, dtype=float)
        L, l = np.asarray(L, dtype=float), np.asarray(l, dtype=float)
        shape = np.broadcast_shapes(L.shape, l.shape, poses.shape[:-1])
        J = np.empty((int(np.prod(shape, dtype=int)), 6, 6))
        kern.jacobians(np.ascontiguousarray(np.broadcast_to(L, shape)).reshape(-1),
                       np.ascontiguousarray(np.broadcast_to(l, shape)).reshape(-1),
                       np.ascontiguousarray(np.broadcast_to(poses, shape + (3,))).reshape(-1, 3), J)
        return J.reshape(shape + (6, 6))
    A, B, o, _ = module_points(L, l, poses)
    d = B - A
    delta = d / np.linalg.norm(d, axis=-1, keepdims=True)
    e = B - o[..., None, :]
    J = np.zeros(delta.shape[:-2] + (6, 6))
    J[..., :3, :3] = delta
    J[..., :3, 3:] = np.cross(e, delta)
    X = np.array([1.0, 0.0, 0.0])
    J[..., 3, 0] = 1.0
    J[..., 4, 1] = 1.0
    J[..., 5, :3] = X
    J[..., 5, 3:] = np.cross(e[..., 1, :], X)
    return J


def _solve(A, B):
    """np.linalg.solve(A, B) for stacks of small systems A (..., k, k), B (..., k, r); compiled
    (shrm._kernels.solve_small, partial pivoting) when numba is there."""
    kern = kernels()
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    if kern is not None and A.size and B.ndim == A.ndim:
        shape = np.broadcast_shapes(A.shape[:-2], B.shape[:-2])
        Af = np.ascontiguousarray(np.broadcast_to(A, shape + A.shape[-2:])).reshape((-1,) + A.shape[-2:])
        Bf = np.ascontiguousarray(np.broadcast_to(B, shape + B.shape[-2:])).reshape((-1,) + B.shape[-2:])
        X = np.empty(Bf.shape)
        if kern.solve_small(Af, Bf, X):
            return X.reshape(shape + B.shape[-2:])
    return np.linalg.solve(A, B)


def jacobian_condition(J):
    """2-norm condition number of J, shape (...)."""
    kern = kernels()
    J = np.asarray(J, dtype=float)
    if kern is not None and J.ndim >= 2 and J.shape[-1] == J.shape[-2] and J.size:
        flat = np.ascontiguousarray(J).reshape((-1,) + J.shape[-2:])
        out = np.empty(flat.shape[0])
        kern.conds(flat, out)  # one-sided Jacobi SVD, compiled
        return out.reshape(J.shape[:-2])
    return np.linalg.cond(J)


def _check_cond(J, cond_max, where):
    cond = jacobian_condition(J)
    bad = ~(cond <= cond_max)
    if np.any(bad):
        raise SingularityError(f"{where}: module Jacobian is singular (condition number "
                               f"{np.max(np.where(bad, cond, 0)):.3g} > cond_max = {cond_max:.3g})")
    return cond


def inverse_velocity(L, l, poses, twists):
    """Leg rates (..., 3) m/s from module twists (..., 6) [v_oi; omega_i] in m_i0 (Eq. 23).

    The constraint rows of J_i give the twist's violation of the joint constraints; they are
    returned as the second output (..., 3) and vanish for an admissible twist.
    """
    q = np.einsum("...ij,...j->...i", module_jacobian(L, l, poses), np.asarray(twists, float))
    return q[..., :3], q[..., 3:]


def forward_velocity(L, l, poses, rates, *, cond_max=COND_MAX_DEFAULT, where="module"):
    """Module twists (..., 6) from leg rates (..., 3): J_i [v; omega] = [rates; 0] (Eq. 26).

    Raises :class:`~shrm.errors.SingularityError` when cond(J_i) > cond_max.
    Returns (twists (..., 6), cond (...)).
    """
    J = module_jacobian(L, l, poses)
    cond = _check_cond(J, cond_max, where)
    rhs = np.zeros(J.shape[:-1])
    rhs[..., :3] = rates
    return _solve(J, rhs[..., None])[..., 0], cond


def _suffix_sum(x, axis):
    return np.flip(np.cumsum(np.flip(x, axis), axis), axis)


def lever_arms(frames):
    """p_on - p_oi (m_10, m), shape (..., n, 3): from each module's platform centre to o_n."""
    c = frames.centers
    return c[..., -1:, :] - c


def module_to_end(frames):
    """J_Ri (Eq. 30, generalised): maps module i's twist (m_i0, at o_i) to the end twist.

    J_Ri = [[R_i0, -S(p_on - p_oi) R_i0], [0, R_i0]] with R_i0 = R(m_10 <- m_i0); the lever arm
    is the suffix sum sum_(j>i) R_j0 o_j of Eq. (29).  Shape (..., n, 6, 6).
    """
    R = frames.base2world[..., :3, :3]
    p = lever_arms(frames)
    from .conventions import skew

    JR = np.zeros(R.shape[:-2] + (6, 6))
    JR[..., :3, :3] = R
    JR[..., 3:, 3:] = R
    JR[..., :3, 3:] = -skew(p) @ R
    return JR


@dataclass(frozen=True)
class ArmVelocity:
    """Velocities of an arm.

    module_twists : (..., n, 6)  [v_oi; omega_i] in m_i0 (m/s, rad/s)
    end_twist : (..., 6)         [v_on; omega_n] in m_10 (m/s, rad/s)
    cond : (..., n)              condition numbers of the J_i
    """

    module_twists: np.ndarray
    end_twist: np.ndarray
    cond: np.ndarray


def arm_velocity(L, l, poses, rates, twist=np.deg2rad(TWIST_DEG_DEFAULT), *, cond_max=COND_MAX_DEFAULT):
    """End velocity of o_n and angular velocity of the terminal platform (Eqs. 27-30), O(n).

    Parameters
    ----------
    L, l : array-like, shape (..., n)
    poses : array-like, shape (..., n, 3)
    rates : array-like, shape (..., n, 3)  leg rates (m/s)
    """
    tw, cond = forward_velocity(L, l, poses, rates, cond_max=cond_max, where="arm")
    frames = arm_fk(poses, twist)
    JR = module_to_end(frames)
    end = np.einsum("...nij,...nj->...i", JR, tw)
    return ArmVelocity(module_twists=tw, end_twist=end, cond=cond)
