"""Inverse kinematics of one 2-UPS/PS+RPS module, and the 3x3 leg Jacobian.

Frames and units: see :mod:`shrm.conventions`.  All functions broadcast over leading axes.
"""
import numpy as np

from ...argcheck import as_array, batch_shape
from .conventions import SQRT3, base_points, platform_points, platform_rotation
from ...errors import ShrmError
from .checks import check_sizes
from .scale import check_proportions, row_text, scale_poses, scaled, size_exponents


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
        L or l not positive and finite, l out of proportion with L
        (``shrm.tolerances.SIZE_RATIO_MAX``), poses not of shape (..., 3), batch shapes that
        do not broadcast, or legs that overflow.  Modules with L outside [0.25, 2] m are
        computed in their own units (:mod:`.scale`), so that squares never overflow.
    """
    L, l = check_sizes(L, l, "module_ik")
    poses = as_array(poses, "poses", "module_ik", tail=(3,), finite=False)
    shape = batch_shape("module_ik", L=L.shape, l=l.shape, poses=poses.shape[:-1])
    L, l = np.broadcast_to(L, shape), np.broadcast_to(l, shape)
    check_proportions(L, l, np.stack([L, L, L], -1), "module_ik")
    k = size_exponents(L)
    with np.errstate(over="ignore", invalid="ignore"):
        if k is None:
            legs = leg_lengths(L, l, poses)
        else:  # in the module's own units (:mod:`.scale`): squares of lengths of 1e200 m overflow
            legs = scaled(leg_lengths(scaled(L, -k), scaled(l, -k),
                                      scale_poses(np.broadcast_to(poses, shape + (3,)), -k)), k)
    bad = ~np.isfinite(legs).all(-1) & np.isfinite(poses).all(-1)
    if bad.any():
        i = int(np.flatnonzero(bad.ravel())[0])
        Z = np.broadcast_to(poses, shape + (3,)).reshape(-1, 3)[i, 0]
        raise ShrmError(f"module_ik{row_text(shape, i)}: the leg lengths overflow: Z = {Z:.6g} m is out of "
                        f"proportion with L = {L.ravel()[i]:.6g} m")
    return legs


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
