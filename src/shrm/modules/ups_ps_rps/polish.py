"""Newton's method on the raw leg equations (Eq. 5) and the leg residual.

The arithmetic is written once for both engines (:mod:`shrm.numerics.primitives`):
:func:`residual_sq_cs` (the leg residual), :func:`newton_step_cs` (the Newton step with the
regularity test of its 3x3 system) and :func:`step_scale_cs` (the step cap) are run by numpy
here and compiled by the kernels (:mod:`._kernels.polish`).  The iteration around them is the
engine's: :func:`newton_polish` is the numpy engine's (stops after ``max_iter`` steps or a
step below ``step_tol``); the compiled ``_newton`` adds stopping rules that save time
(:mod:`shrm.engine` says how the engines differ).
"""
import numpy as np

from ...numerics.angles import wrap
from ...numerics.linalg import _solve3, solve3_cs
from ...numerics.primitives import fmax, select, sqrt
from ...tolerances import LENGTH_FLOOR, POLISH_MAX_ITER_DEFAULT
from .tolerances import ANGLE_STEP_FACTOR, STEP_CAP_ANGLE, STEP_CAP_Z, STEP_TOL
from .ik import legs_squared, legs_squared_cs, legs_squared_jacobian, legs_squared_jacobian_cs


def residual_sq_cs(q1, q2, q3, r1, r2, r3):
    """max_j |sqrt(q_j) - r_j| (m) from squared leg lengths q_j (m**2) and legs r_j (m); NaN if
    any term is NaN."""
    d1 = abs(sqrt(fmax(q1, 0.0)) - r1)
    d2 = abs(sqrt(fmax(q2, 0.0)) - r2)
    d3 = abs(sqrt(fmax(q3, 0.0)) - r3)
    return select((d1 != d1) | (d2 != d2) | (d3 != d3), np.nan, fmax(d1, fmax(d2, d3)))


def newton_step_cs(L, l, r1, r2, r3, Z, cb, sb, cl, sl):
    """The Newton step on r_j(pose)**2 = r_j**2 at a pose (Z m, cos and sin of beta and lambda):
    the squared legs (q1, q2, q3) there (m**2), whether its 3x3 system is regular
    (:func:`~shrm.numerics.linalg.solve3_cs`), and the step (dZ m, dbeta rad, dlambda rad),
    meaningful where regular."""
    q1, q2, q3 = legs_squared_cs(L, l, Z, cb, sb, cl, sl)
    a00, a01, a02, a10, a11, a12, a20, a21, a22 = legs_squared_jacobian_cs(L, l, Z, cb, sb, cl, sl)
    regular, d0, d1, d2 = solve3_cs(a00, a01, a02, a10, a11, a12, a20, a21, a22,
                                    q1 - r1 * r1, q2 - r2 * r2, q3 - r3 * r3)
    return q1, q2, q3, regular, d0, d1, d2


def step_scale_cs(L, d0, d1, d2):
    """What a Newton step (d0 m, d1, d2 rad) of a module of size L (m) is divided by: 1, or more
    where |d0| > STEP_CAP_Z L or an angle step exceeds STEP_CAP_ANGLE rad (keeps Newton where
    the leg equations are near quadratic)."""
    lim = fmax(abs(d0) / (STEP_CAP_Z * L), fmax(abs(d1), abs(d2)) / STEP_CAP_ANGLE)
    return select(lim > 1.0, lim, 1.0)


def leg_residual(L, l, legs, poses):
    """max_j |r_j(pose) - r_j| (m), shape (...): the raw leg-equation residual of poses (..., 3)
    of modules L, l (...,) m with legs (..., 3) m."""
    poses = np.asarray(poses, dtype=float)
    legs = np.asarray(legs, dtype=float)
    q = legs_squared(L, l, poses)
    return residual_sq_cs(q[..., 0], q[..., 1], q[..., 2], legs[..., 0], legs[..., 1], legs[..., 2])


def newton_polish(L, l, legs, poses, *, max_iter=POLISH_MAX_ITER_DEFAULT, step_tol=STEP_TOL):
    """Newton's method on r_j(pose)**2 = r_j**2 (the raw leg equations, Eq. 5), numpy engine.

    Broadcasts over leading axes; L, l (...,) m, legs (..., 3) m, poses (..., 3) (Z m, beta
    rad, lambda rad), the starts.  Each step is :func:`newton_step_cs` (the pseudo-inverse
    where its system is not regular), capped by :func:`step_scale_cs`.  Iterates at most
    ``max_iter`` times, stopping where a step is below ``step_tol`` (|dZ| relative to
    max(L, LENGTH_FLOOR), angle steps below step_tol * ANGLE_STEP_FACTOR rad).
    Returns (poses (..., 3), angles wrapped to (-pi, pi]; residual (...,) m).
    """
    x = np.array(poses, dtype=float, copy=True)
    legs = np.asarray(legs, dtype=float)
    scale = np.maximum(L, LENGTH_FLOOR)
    active = np.ones(x.shape[:-1], dtype=bool)
    for _ in range(max_iter):
        if not np.any(active):
            break
        xa = x[active]
        La, la, ra = L[active], l[active], legs[active]
        cb, sb, cl, sl = np.cos(xa[..., 1]), np.sin(xa[..., 1]), np.cos(xa[..., 2]), np.sin(xa[..., 2])
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            q1, q2, q3, regular, d0, d1, d2 = newton_step_cs(La, la, ra[..., 0], ra[..., 1], ra[..., 2], xa[..., 0],
                                                             cb, sb, cl, sl)
        dx = np.stack([d0, d1, d2], -1)
        if not np.all(regular):  # the pseudo-inverse (or NaN) where the system is not regular
            f = np.stack([q1, q2, q3], -1) - ra * ra
            dx[~regular] = _solve3(legs_squared_jacobian(La[~regular], la[~regular], xa[~regular]), f[~regular])
        dx = np.where(np.isfinite(dx), dx, 0.0)
        dx = dx / step_scale_cs(La, dx[..., 0], dx[..., 1], dx[..., 2])[..., None]
        xa = xa - dx
        x[active] = xa
        small = (np.abs(dx[..., 0]) <= step_tol * scale[active]) & \
            (np.abs(dx[..., 1:]).max(-1) <= step_tol * ANGLE_STEP_FACTOR)
        idx = np.flatnonzero(active.ravel())
        flat = active.ravel()
        flat[idx[small.ravel()]] = False
        active = flat.reshape(active.shape)
    x[..., 1:] = wrap(x[..., 1:])
    return x, leg_residual(L, l, legs, x)
