"""The 6x6 module Jacobian with constraint wrenches (paper Eqs. 23-26, corrected)."""
import math

import numpy as np

from ...argcheck import batch_shape, check_module_poses
from ...engine import kernels
from .ik import module_points


def module_jacobian(L, l, poses, *, engine=None):
    """Module Jacobian J_i (6x6) of Eq. (26), corrected as in docs/paper-comparison.md.

    Rows 0-2: active legs j = 1..3, [delta_j^T, (e_j x delta_j)^T] with delta_j the unit vector
    A_j -> B_j and e_j = B_j - o_i (Eq. 23).  Rows 3-5: constraint wrenches (Eq. 25): the PS leg's
    forces along X_i and Y_i through o_i, [X^T, 0] and [Y^T, 0] (the printed d_i1 = d_i2 = -o_i
    would give them a moment about o_i, which a force through o_i does not have), and the RPS
    leg's force along X_i through B_i2, [X^T, ((B_i2 - o_i) x X)^T].

    J maps the module twist [v_oi; omega_i] (m_i0) to [r1', r2', r3', 0, 0, 0] (m/s).

    Parameters
    ----------
    L, l : array-like, shape (...,)    circumradii (m), positive
    poses : array-like, shape (..., 3) (Z [m], beta [rad], lambda [rad]), finite
    engine : {None, "auto", "numba", "numpy"}
        :mod:`shrm.engine` (None: the current default)

    Returns
    -------
    J : ndarray, shape (..., 6, 6)
        Rows [delta_j^T, (e_j x delta_j)^T] (1, m) and the constraint rows, in m_i0.
    """
    L, l, poses = check_module_poses(L, l, poses, "module_jacobian")
    return _module_jacobian(L, l, poses, engine)


def _module_jacobian(L, l, poses, engine):
    """:func:`module_jacobian` of checked float arrays (the arm functions check once)."""
    kern = kernels(engine)
    if kern is not None:  # compiled, same formulas (shrm._kernels._module_jacobian)
        shape = batch_shape("module_jacobian", L=L.shape, l=l.shape, poses=poses.shape[:-1])
        J = np.empty((math.prod(shape), 6, 6))
        kern.jacobians(_flat(L, shape), _flat(l, shape), _flat(poses, shape + (3,)).reshape(-1, 3), J)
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


def _flat(x, shape):
    """x broadcast to ``shape``, C-contiguous, flattened (no copy where it already is)."""
    if x.shape != shape:
        x = np.broadcast_to(x, shape)
    return np.ascontiguousarray(x).reshape(-1)
