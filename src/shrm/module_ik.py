"""Inverse kinematics of one 2-UPS/PS+RPS module, and the 3x3 leg Jacobian.

Frames and units: see :mod:`shrm.conventions`.  All functions broadcast over leading axes.
"""
import numpy as np

from .conventions import SQRT3, base_points, platform_points, platform_rotation


def _check_sizes(L, l):
    L = np.asarray(L, dtype=float)
    l = np.asarray(l, dtype=float)
    return L, l


def legs_squared(L, l, poses):
    """Squared leg lengths r_j**2 (paper Eqs. 6-7, expanded from Eq. 5).

    Parameters
    ----------
    L, l : array-like, shape (...,)
        Base and platform circumradii (m).
    poses : array-like, shape (..., 3)
        Module poses (Z [m], beta [rad], lambda [rad]).

    Returns
    -------
    r_sq : ndarray, shape (..., 3)   (m**2)
    """
    L, l = _check_sizes(L, l)
    poses = np.asarray(poses, dtype=float)
    Z, b, lam = poses[..., 0], poses[..., 1], poses[..., 2]
    cb, sb, cl, sl = np.cos(b), np.sin(b), np.cos(lam), np.sin(lam)
    Ll = L * l
    base = L * L + l * l + Z * Z
    common = base - 0.5 * Ll * cb - 1.5 * Ll * cl - Z * l * sb
    odd = SQRT3 * (0.5 * Ll * sb * sl - Z * l * sl * cb)
    r1 = common + odd
    r2 = base - 2.0 * Ll * cb + 2.0 * Z * l * sb
    r3 = common - odd
    return np.stack([r1, r2, r3], axis=-1)


def legs_squared_jacobian(L, l, poses):
    """d(r_j**2)/d(Z, beta, lambda), shape (..., 3, 3): row j = leg, column = pose coordinate."""
    L, l = _check_sizes(L, l)
    poses = np.asarray(poses, dtype=float)
    Z, b, lam = poses[..., 0], poses[..., 1], poses[..., 2]
    cb, sb, cl, sl = np.cos(b), np.sin(b), np.cos(lam), np.sin(lam)
    Ll = L * l
    # common part of legs 1 and 3, and the odd part (+ for leg 1, - for leg 3)
    dc_dZ = 2 * Z - l * sb
    dc_db = 0.5 * Ll * sb - Z * l * cb
    dc_dl = 1.5 * Ll * sl
    do_dZ = -SQRT3 * l * sl * cb
    do_db = SQRT3 * (0.5 * Ll * cb * sl + Z * l * sl * sb)
    do_dl = SQRT3 * (0.5 * Ll * sb * cl - Z * l * cl * cb)
    row1 = np.stack([dc_dZ + do_dZ, dc_db + do_db, dc_dl + do_dl], -1)
    row2 = np.stack([2 * Z + 2 * l * sb, 2 * Ll * sb + 2 * Z * l * cb, np.zeros_like(Z * l)], -1)
    row3 = np.stack([dc_dZ - do_dZ, dc_db - do_db, dc_dl - do_dl], -1)
    return np.stack([row1, row2, row3], axis=-2)


def module_ik(L, l, poses):
    """Leg lengths of a module at given poses (closed form, paper Eq. 5).

    Parameters
    ----------
    L, l : array-like, shape (...,)
        Base and platform circumradii (m).
    poses : array-like, shape (..., 3)
        (Z [m], beta [rad], lambda [rad]), see :mod:`shrm.conventions`.

    Returns
    -------
    legs : ndarray, shape (..., 3)
        (r1, r2, r3) in m.
    """
    return np.sqrt(np.maximum(legs_squared(L, l, poses), 0.0))


def leg_jacobian(L, l, poses):
    """d(r_j)/d(Z, beta, lambda), shape (..., 3, 3) (m/m, m/rad).  Singular where FK branches meet."""
    r = module_ik(L, l, poses)
    return legs_squared_jacobian(L, l, poses) / (2.0 * r[..., :, None])


def module_points(L, l, poses):
    """Joint centres of a module in its base frame m_i0.

    Returns
    -------
    A : ndarray, shape (..., 3, 3)   base joints A_j (rows j), m_i0, m
    B : ndarray, shape (..., 3, 3)   platform joints B_j, m_i0, m
    o : ndarray, shape (..., 3)      platform centre o_i, m_i0, m
    R : ndarray, shape (..., 3, 3)   R(m_i0 <- m_i1)
    """
    L, l = _check_sizes(L, l)
    poses = np.asarray(poses, dtype=float)
    R = platform_rotation(poses[..., 1], poses[..., 2])
    o = np.stack([np.zeros_like(poses[..., 0]), np.zeros_like(poses[..., 0]), poses[..., 0]], -1)
    A = base_points(L) + np.zeros(R.shape)
    B = np.einsum("...ab,...jb->...ja", R, platform_points(l) + np.zeros(R.shape)) + o[..., None, :]
    return A, B, o, R
