"""Newton's method on the raw leg equations (Eq. 5), numpy engine, and the leg residual."""
import numpy as np

from ...numerics.angles import _wrap
from ...numerics.linalg import _solve3
from .ik import legs_squared, legs_squared_jacobian, module_ik


def leg_residual(L, l, legs, poses):
    """max_j |r_j(pose) - r_j| (m), shape (...): the raw leg-equation residual of a pose."""
    return np.abs(module_ik(L, l, poses) - legs).max(-1)


def newton_polish(L, l, legs, poses, *, max_iter=30, step_tol=1e-15):
    """Newton's method on r_j(pose)**2 = r_j**2 (the raw leg equations, Eq. 5).

    Broadcasts over leading axes; L, l (...,), legs (..., 3), poses (..., 3).  Iterates at
    most ``max_iter`` times, stopping early when every step is below ``step_tol`` (relative).
    Returns (poses, residual (m)).
    """
    x = np.array(poses, dtype=float, copy=True)
    target = legs**2
    scale = np.maximum(L, 1.0)
    active = np.ones(x.shape[:-1], dtype=bool)
    for _ in range(max_iter):
        if not np.any(active):
            break
        xa = x[active]
        La, la, ta = L[active], l[active], target[active]
        f = legs_squared(La, la, xa) - ta
        J = legs_squared_jacobian(La, la, xa)
        dx = _solve3(J, f)
        dx = np.where(np.isfinite(dx), dx, 0.0)
        # limit the step to keep Newton inside the region where the model is quadratic
        lim = np.maximum(np.abs(dx[..., 0]) / (0.5 * La), np.abs(dx[..., 1:]).max(-1) / 0.5)
        dx = dx / np.maximum(lim, 1.0)[..., None]
        xa = xa - dx
        x[active] = xa
        small = (np.abs(dx[..., 0]) <= step_tol * scale[active]) & (np.abs(dx[..., 1:]).max(-1) <= step_tol * 10)
        idx = np.flatnonzero(active.ravel())
        flat = active.ravel()
        flat[idx[small.ravel()]] = False
        active = flat.reshape(active.shape)
    x[..., 1:] = _wrap(x[..., 1:])
    return x, leg_residual(L, l, legs, x)
