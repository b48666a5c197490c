"""The 6x6 module Jacobian with constraint wrenches (paper Eqs. 23-26, corrected)."""
import math

import numpy as np

from ...argcheck import batch_shape
from .checks import check_module_poses
from .conventions import SQRT3, platform_rotation_cs
from ._engine import kernels
from ...numerics.primitives import sqrt
from .scale import scale_poses, scaled, size_exponents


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
    """:func:`module_jacobian` of checked float arrays (the arm functions check once).  Modules
    outside the unit band are computed in their own units (:mod:`.scale`: the unit vectors do
    not change, the moment columns scale with the lengths), exactly."""
    k = size_exponents(L)
    if k is None:
        return _module_jacobian_unit(L, l, poses, engine)
    shape = batch_shape("module_jacobian", L=L.shape, l=l.shape, poses=poses.shape[:-1])
    k = np.broadcast_to(k, shape)
    J = _module_jacobian_unit(scaled(np.broadcast_to(L, shape), -k), scaled(np.broadcast_to(l, shape), -k),
                              scale_poses(np.broadcast_to(poses, shape + (3,)), -k), engine)
    J[..., 3:] = np.ldexp(J[..., 3:], k[..., None, None])
    return J


def _module_jacobian_unit(L, l, poses, engine):
    """:func:`_module_jacobian` of modules solved as given."""
    kern = kernels(engine)
    if kern is not None:  # compiled, same formulas (._kernels.jacobian)
        shape = batch_shape("module_jacobian", L=L.shape, l=l.shape, poses=poses.shape[:-1])
        J = np.empty((math.prod(shape), 6, 6))
        kern.jacobians(_flat(L, shape), _flat(l, shape), _flat(poses, shape + (3,)).reshape(-1, 3), J)
        return J.reshape(shape + (6, 6))
    return _module_jacobian_numpy(L, l, poses)


def _module_jacobian_numpy(L, l, poses):
    """module_jacobian by numpy, from the shared formulas (:func:`leg_row_cs`)."""
    poses = np.asarray(poses, dtype=float)
    L, l = np.asarray(L, dtype=float), np.asarray(l, dtype=float)
    Z, b, lam = poses[..., 0], poses[..., 1], poses[..., 2]
    R00, R01, _, R10, R11, _, R20, R21, _ = platform_rotation_cs(np.cos(b), np.sin(b), np.cos(lam), np.sin(lam))
    shape = np.broadcast_shapes(L.shape, l.shape, Z.shape)
    J = np.zeros(shape + (6, 6))
    for j, (ux, uy) in enumerate(LEG_DIRECTIONS):
        row = leg_row_cs(L, l, Z, R00, R01, R10, R11, R20, R21, ux, uy)
        for k in range(6):
            J[..., j, k] = row[k]
        if j == 1:  # RPS constraint force along X through B_2: [X, e_2 x X]
            J[..., 5, 0] = 1.0
            J[..., 5, 4] = row[8]
            J[..., 5, 5] = -row[7]
    J[..., 3, 0] = 1.0
    J[..., 4, 1] = 1.0
    return J


def _flat(x, shape):
    """x broadcast to ``shape``, C-contiguous, flattened (no copy where it already is)."""
    if x.shape != shape:
        x = np.broadcast_to(x, shape)
    return np.ascontiguousarray(x).reshape(-1)


#: (ux, uy) of leg j = 1, 2, 3: A_j = L (ux, uy, 0) in m_i0, B_j = l (ux, uy, 0) in m_i1 (conventions)
LEG_DIRECTIONS = ((0.5 * SQRT3, -0.5), (0.0, 1.0), (-0.5 * SQRT3, -0.5))


def leg_row_cs(L, l, Z, R00, R01, R10, R11, R20, R21, ux, uy):
    """Row of an active leg in J_i (Eq. 23) and its lever: (delta, e x delta, e), nine values,
    for the leg with A = L (ux, uy, 0) (m_i0) and B = o + R l (ux, uy, 0), o = (0, 0, Z) m, R
    the platform rotation (entries R00 .. R21 of its first two columns): delta is the unit
    vector A -> B, e = B - o (m, m_i0).  Written once for both engines
    (:mod:`shrm.numerics.primitives`; the kernels compile it)."""
    px = l * ux
    py = l * uy
    ex = R00 * px + R01 * py
    ey = R10 * px + R11 * py
    ez = R20 * px + R21 * py
    dxv = ex - L * ux
    dyv = ey - L * uy
    dzv = ez + Z
    nr = sqrt(dxv * dxv + dyv * dyv + dzv * dzv)
    dxv = dxv / nr
    dyv = dyv / nr
    dzv = dzv / nr
    return dxv, dyv, dzv, ey * dzv - ez * dyv, ez * dxv - ex * dzv, ex * dyv - ey * dxv, ex, ey, ez


def module_jacobian_rate(L, l, poses, twists):
    """(d/dt J) t (..., 6) of :func:`module_jacobian` at poses (..., 3) moving with module twists
    t (..., 6) (m_i0; :meth:`shrm.modules.base.ModuleType.jacobian_rate`): the leg rows'
    (:func:`shrm.modules.rates.leg_row_rates`), 0 for the PS leg's forces through o_i (fixed X,
    Y, arm 0) and X . (omega x (omega x e_2)) for the RPS leg's force along X through B_2."""
    from ..rates import fixed_row_rates, leg_row_rates
    from .conventions import base_points, platform_points, platform_rotation

    poses = np.asarray(poses, float)
    R = platform_rotation(poses[..., 1], poses[..., 2])
    arms = np.einsum("...ab,...jb->...ja", R, platform_points(np.asarray(l, float)))
    o = np.zeros(arms.shape[:-2] + (1, 3))
    o[..., 0, 2] = poses[..., 0]
    legs = o + arms - base_points(np.asarray(L, float))
    out = np.zeros(np.broadcast_shapes(legs.shape[:-2], np.shape(twists)[:-1]) + (6,))
    out[..., :3] = leg_row_rates(legs, arms, twists)
    out[..., 5] = fixed_row_rates(np.array([[1.0, 0.0, 0.0]]), arms[..., 1:2, :], twists)[..., 0]
    return out


def module_point_rows(L, l, poses):
    """The rows of :func:`module_jacobian` as point rows at poses (..., 3)
    (:meth:`shrm.modules.base.ModuleType.point_rows`): legs 1-3 along delta_j at B_j (1/r_j),
    the PS leg's X and Y through o_i and the RPS leg's X through B_2 (fixed: 0)."""
    from .conventions import base_points, platform_points, platform_rotation

    poses = np.asarray(poses, float)
    R = platform_rotation(poses[..., 1], poses[..., 2])
    arms = np.einsum("...ab,...jb->...ja", R, platform_points(np.asarray(l, float)))
    shape = arms.shape[:-2]
    o = np.zeros(shape + (1, 3))
    o[..., 0, 2] = poses[..., 0]
    legs = o + arms - base_points(np.asarray(L, float))
    r = np.linalg.norm(legs, axis=-1)
    normals, d, inv = np.zeros(shape + (6, 3)), np.zeros(shape + (6, 3)), np.zeros(shape + (6,))
    normals[..., :3, :], d[..., :3, :], inv[..., :3] = legs / r[..., None], arms, 1.0 / r
    normals[..., 3, 0] = normals[..., 4, 1] = normals[..., 5, 0] = 1.0
    d[..., 5, :] = arms[..., 1, :]
    return normals, d, inv
