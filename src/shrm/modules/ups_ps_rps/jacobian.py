"""The 6x6 module Jacobian with constraint wrenches (paper Eqs. 23-26, corrected)."""
import numpy as np

from ...engine import kernels
from .ik import module_points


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
