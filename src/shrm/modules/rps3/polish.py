"""Newton's method on the three leg equations ik(pose) = legs, in the pose chart (Z, beta, lambda)."""
import numpy as np

from .tolerances import RPS3_LEG_FLOOR, RPS3_NEWTON_STEP_TOL
from .geometry import ik
from .jacobian import leg_jacobian


def newton(L, l, legs, start, max_iter):
    """Poses (..., 3) from ``start`` (..., 3) by Newton on ik(L, l, pose) - legs (m), and the
    residuals max_j |r_j(pose) - r_j| (...) (m); l signed (:mod:`.geometry`).  Rows stop once
    their residual is at a quarter of the leg floor (RPS3_LEG_FLOOR times the longest leg: a
    further step only stirs rounding) or their step falls below RPS3_NEWTON_STEP_TOL (Z/L and
    rad); NaN rows stay NaN."""
    L, l, legs, x = np.broadcast_arrays(*(np.asarray(a, float) for a in (L[..., None], l[..., None], legs, start)))
    shape = x.shape
    L, l, legs, x = L.reshape(-1, 3)[:, 0], l.reshape(-1, 3)[:, 0], legs.reshape(-1, 3), x.reshape(-1, 3).copy()
    active = np.all(np.isfinite(x), -1)
    scale = np.array([1.0, 0.0, 0.0])
    with np.errstate(all="ignore"):
        for _ in range(int(max_iter)):
            if not active.any():
                break
            i = np.flatnonzero(active)
            F = ik(L[i], l[i], x[i]) - legs[i]
            at_floor = np.max(np.abs(F), -1) <= 0.25 * RPS3_LEG_FLOOR * np.max(legs[i], -1)
            active[i[at_floor]] = False
            i, F = i[~at_floor], F[~at_floor]
            if not i.size:
                break
            J = leg_jacobian(L[i], l[i], x[i])
            ok = np.all(np.isfinite(J), (-1, -2)) & (np.abs(np.linalg.det(J)) > 0)
            step = np.zeros_like(F)
            if ok.any():
                step[ok] = np.linalg.solve(J[ok], F[ok][..., None])[..., 0]
            x[i] -= step
            size = np.max(np.abs(step) / np.where(scale > 0, L[i, None], 1.0), -1)
            active[i] = ok & (size > RPS3_NEWTON_STEP_TOL) & np.all(np.isfinite(x[i]), -1)
        res = np.max(np.abs(ik(L, l, x) - legs), -1)
    return x.reshape(shape), res.reshape(shape[:-1])
