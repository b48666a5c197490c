"""Inverse kinematics of one 2-UPS/PS+RPS module, and the 3x3 leg Jacobian.

Frames and units: see :mod:`shrm.conventions`.  All functions broadcast over leading axes.
"""
import numpy as np

from ...argcheck import as_array, batch_shape, check_sizes
from ...conventions import SQRT3, base_points, platform_points, platform_rotation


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
    return np.stack(legs_squared_cs(L, l, Z, np.cos(b), np.sin(b), np.cos(lam), np.sin(lam)), axis=-1)


def legs_squared_jacobian(L, l, poses):
    """d(r_j**2)/d(Z, beta, lambda), shape (..., 3, 3): row j = leg, column = pose coordinate."""
    L, l = _check_sizes(L, l)
    poses = np.asarray(poses, dtype=float)
    Z, b, lam = poses[..., 0], poses[..., 1], poses[..., 2]
    J = legs_squared_jacobian_cs(L, l, Z, np.cos(b), np.sin(b), np.cos(lam), np.sin(lam))
    J = np.stack(np.broadcast_arrays(*J), axis=-1)
    return J.reshape(J.shape[:-1] + (3, 3))


# The two formulas below are written once, with arithmetic only, so that they serve the numpy
# functions above (arrays, elementwise) and the compiled kernels (numba compiles the same
# functions for scalars: shrm.modules.ups_ps_rps._kernels), operation for operation the same.
def legs_squared_cs(L, l, Z, cb, sb, cl, sl):
    """(r_1**2, r_2**2, r_3**2) (paper Eqs. 6-7, expanded from Eq. 5) from Z and the cosines
    and sines of beta and lambda."""
    Ll = L * l
    base = L * L + l * l + Z * Z
    common = base - 0.5 * Ll * cb - 1.5 * Ll * cl - Z * l * sb
    odd = SQRT3 * (0.5 * Ll * sb * sl - Z * l * sl * cb)
    return common + odd, base - 2.0 * Ll * cb + 2.0 * Z * l * sb, common - odd


def legs_squared_jacobian_cs(L, l, Z, cb, sb, cl, sl):
    """d(r_j**2)/d(Z, beta, lambda), the 9 entries row-major (row j = leg), from Z and the
    cosines and sines of beta and lambda: the common part of legs 1 and 3, and the odd part
    (+ for leg 1, - for leg 3)."""
    Ll = L * l
    dc_dZ = 2 * Z - l * sb
    dc_db = 0.5 * Ll * sb - Z * l * cb
    dc_dl = 1.5 * Ll * sl
    do_dZ = -SQRT3 * l * sl * cb
    do_db = SQRT3 * (0.5 * Ll * cb * sl + Z * l * sl * sb)
    do_dl = SQRT3 * (0.5 * Ll * sb * cl - Z * l * cl * cb)
    return (dc_dZ + do_dZ, dc_db + do_db, dc_dl + do_dl,
            2 * Z + 2 * l * sb, 2 * Ll * sb + 2 * Z * l * cb, 0.0 * l,
            dc_dZ - do_dZ, dc_db - do_db, dc_dl - do_dl)


def leg_lengths(L, l, poses):
    """:func:`module_ik` without the argument checks, for the solvers' inner loops (NaN poses
    give NaN legs)."""
    return np.sqrt(np.maximum(legs_squared(L, l, poses), 0.0))


def module_ik(L, l, poses):
    """Leg lengths of a module at given poses (closed form, paper Eq. 5).

    Parameters
    ----------
    L, l : array-like, shape (...,)
        Base and platform circumradii (m), positive and finite.
    poses : array-like, shape (..., 3)
        (Z [m], beta [rad], lambda [rad]), see :mod:`shrm.conventions`.  A NaN pose (such as
        the slots of :func:`shrm.module_fk_all` without a mode) gives NaN legs.

    Returns
    -------
    legs : ndarray, shape (..., 3)
        (r1, r2, r3) in m.

    Raises
    ------
    ShrmError
        L or l not positive and finite, poses not of shape (..., 3), or batch shapes that do
        not broadcast.
    """
    L, l = check_sizes(L, l, "module_ik")
    poses = as_array(poses, "poses", "module_ik", tail=(3,), finite=False)
    batch_shape("module_ik", L=L.shape, l=l.shape, poses=poses.shape[:-1])
    return leg_lengths(L, l, poses)


def leg_jacobian(L, l, poses):
    """The 3x3 leg Jacobian d(r_j)/d(Z, beta, lambda); singular where FK branches meet.

    Parameters
    ----------
    L, l : array-like, shape (...,)
        Base and platform circumradii (m).
    poses : array-like, shape (..., 3)
        (Z [m], beta [rad], lambda [rad]).

    Returns
    -------
    J : ndarray, shape (..., 3, 3)
        Row j = leg, columns Z, beta, lambda (m/m, m/rad, m/rad).
    """
    r = leg_lengths(L, l, poses)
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
