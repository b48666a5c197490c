"""3-RPS velocities: the pose-rate -> twist map, the 6x6 module Jacobian, the leg Jacobian, sigma_min.

Twist [v at o_i; omega] in m_i0 (:mod:`shrm.conventions`).  Rows 0..2 of the module Jacobian
are the legs' rates r_j' = e_j . (v + omega x (B_j - o_i)): [e_j^T, ((B_j - o_i) x e_j)^T] with
e_j the unit vector A_j -> B_j.  Rows 3..5 are the R joints' constraint wrenches: a force along
the axis w_j = z x u_j through B_j, [w_j^T, ((B_j - o_i) x w_j)^T]; each is zero on every
admissible twist (B_j stays in its leg plane).  The admissible twists are T(pose) q' with
T (6x3) of :func:`twist_map`, q = (Z, beta, lambda).
"""
import numpy as np

from ...conventions import rot_x, rot_y
from .geometry import U, W, frame


def _yaw_rates(beta, lam):
    """(d gamma / d beta, d gamma / d lambda) of gamma = -2 atan(tan(beta/2) tan(lambda/2))."""
    tb, tl = np.tan(0.5 * beta), np.tan(0.5 * lam)
    D = 1.0 + tb * tb * tl * tl
    return -tl * (1.0 + tb * tb) / D, -tb * (1.0 + tl * tl) / D


def twist_map(l, poses):
    """T (..., 6, 3): the module twist [v_oi; omega] (m_i0) per unit rate of Z, beta, lambda
    (columns), for signed platform radius l (...,) m."""
    poses = np.asarray(poses, float)
    b, lam = poses[..., 1], poses[..., 2]
    p, R = frame(l, poses)
    Rx = rot_x(b)
    ez_b = (Rx @ rot_y(lam))[..., :, 2]
    gb, gl = _yaw_rates(b, lam)
    ex = np.broadcast_to(np.array([1.0, 0.0, 0.0]), ez_b.shape)
    omega = np.stack([np.zeros_like(ez_b), ex + gb[..., None] * ez_b, Rx[..., :, 1] + gl[..., None] * ez_b], -1)
    RU = np.einsum("...ab,jb->...ja", R, U)                                       # (..., j, 3)
    dRU = np.cross(np.moveaxis(omega, -1, -2)[..., :, None, :], RU[..., None, :, :])  # (..., k, j, 3)
    c = np.einsum("ja,...kja->...kj", W, dRU)
    vxy = -(2.0 / 3.0) * np.asarray(l, float)[..., None, None] * np.einsum("...kj,ja->...ak", c, W[:, :2])
    vz = np.broadcast_to(np.array([1.0, 0.0, 0.0]), vxy.shape[:-2] + (3,))[..., None, :]
    return np.concatenate([vxy, vz, omega], -2)


def module_jacobian(L, l, poses):
    """The (..., 6, 6) Jacobian of the module docstring at poses (..., 3), signed l (...,) m."""
    p, R = frame(l, poses)
    B = p[..., None, :] + np.asarray(l, float)[..., None, None] * np.einsum("...ab,jb->...ja", R, U)
    d = B - np.asarray(L, float)[..., None, None] * U
    e = d / np.linalg.norm(d, axis=-1, keepdims=True)
    arm = B - p[..., None, :]
    w = np.broadcast_to(W, e.shape)
    legs = np.concatenate([e, np.cross(arm, e)], -1)
    cons = np.concatenate([w, np.cross(arm, w)], -1)
    return np.concatenate([legs, cons], -2)


def leg_jacobian(L, l, poses):
    """d r / d(Z, beta, lambda) (..., 3, 3) (m/m, m/rad, m/rad)."""
    return module_jacobian(L, l, poses)[..., :3, :] @ twist_map(l, poses)


def leg_sigma_min(L, l, poses):
    """(...) smallest singular value of the leg Jacobian with columns scaled by (1, 1/L, 1/L):
    d(r/L) / d(Z/L, beta, lambda), a pure number; NaN where it is not finite."""
    L = np.asarray(L, float)
    J = leg_jacobian(L, l, poses) * np.stack([np.ones_like(L), 1 / L, 1 / L], -1)[..., None, :]
    fin = np.all(np.isfinite(J), axis=(-1, -2))
    out = np.full(fin.shape, np.nan)
    if np.any(fin):
        out[fin] = np.linalg.svd(J[fin], compute_uv=False)[..., -1]
    return out


def module_jacobian_rate(L, l, poses, twists):
    """(d/dt J) t (..., 6) of :func:`module_jacobian` at poses (..., 3) moving with module twists
    t (..., 6) (m_i0; :meth:`shrm.modules.base.ModuleType.jacobian_rate`): the leg rows' and
    the R joints' forces along the fixed w_j through B_j (:mod:`shrm.modules.rates`)."""
    from ..rates import fixed_row_rates, leg_row_rates

    p, R = frame(l, poses)
    arms = np.asarray(l, float)[..., None, None] * np.einsum("...ab,jb->...ja", R, U)
    legs = p[..., None, :] + arms - np.asarray(L, float)[..., None, None] * U
    return np.concatenate([leg_row_rates(legs, arms, twists), fixed_row_rates(W, arms, twists)], -1)


def module_point_rows(L, l, poses):
    """The rows of :func:`module_jacobian` as point rows at poses (..., 3)
    (:meth:`shrm.modules.base.ModuleType.point_rows`): the legs along e_j at B_j (1/r_j), the
    R joints' forces along the fixed w_j through B_j (0)."""
    p, R = frame(l, poses)
    arms = np.asarray(l, float)[..., None, None] * np.einsum("...ab,jb->...ja", R, U)
    legs = p[..., None, :] + arms - np.asarray(L, float)[..., None, None] * U
    r = np.linalg.norm(legs, axis=-1)
    w = np.broadcast_to(W, legs.shape)
    inv = np.concatenate([1.0 / r, np.zeros_like(r)], -1)
    return np.concatenate([legs / r[..., None], w], -2), np.concatenate([arms, arms], -2), inv
