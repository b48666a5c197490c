"""Forward kinematics by Newton from a nearby pose (tracking), both engines."""
import numpy as np

from ...argcheck import check_module_input
from ...engine import kernels
from .polish import newton_polish
from .pose import _pose_distance
from .result import ModuleTrackResult
from .singularity import leg_sigma_min


def module_fk_track(L, l, legs, start, *, tol=1e-10, max_iter=20, max_step=0.2, sing_tol=1e-8,
                    engine="auto"):
    """Forward kinematics by Newton from a nearby pose (the controller's call).

    Parameters
    ----------
    L, l : array-like, shape (...,)       circumradii (m)
    legs : array-like, shape (..., 3)     leg lengths (m)
    start : array-like, shape (..., 3)    previous pose (Z, beta, lambda)
    tol : float                           residual bound (m) for ``converged``
    max_step : float                      a converged pose farther than this (Z/L, rad)
                                          from ``start`` is flagged as not converged (it
                                          may have jumped to another branch)
    sing_tol : float                      ``converged`` is False where the smallest singular
                                          value of the leg Jacobian (lengths over L) is below this
    engine : {"auto", "numba", "numpy"}   compiled kernel or numpy reference (:mod:`shrm._engine`)

    Returns
    -------
    ModuleTrackResult (unpacks as (poses, converged)).
    """
    L, l, legs = check_module_input(L, l, legs)
    start = np.broadcast_to(np.asarray(start, dtype=float), legs.shape)
    kern = kernels(engine)
    if kern is not None:
        shape = L.shape
        n = int(np.prod(shape, dtype=int))
        poses = np.empty((n, 3))
        conv = np.empty(n, bool)
        res = np.empty(n)
        smin = np.empty(n)
        kern.fk_track(np.ascontiguousarray(L).reshape(-1), np.ascontiguousarray(l).reshape(-1),
                      np.ascontiguousarray(legs).reshape(-1, 3), np.ascontiguousarray(start).reshape(-1, 3),
                      float(tol), int(max_iter), float(max_step), float(sing_tol), poses, conv, res, smin)
        return ModuleTrackResult(poses=poses.reshape(shape + (3,)), converged=conv.reshape(shape),
                                 residual=res.reshape(shape), sigma_min=smin.reshape(shape))
    poses, res = newton_polish(L, l, legs, start, max_iter=max_iter)
    smin = leg_sigma_min(L, l, poses)
    jump = _pose_distance(poses, start, L) > max_step
    conv = (res <= tol) & (smin >= sing_tol) & ~jump & np.all(np.isfinite(poses), -1)
    return ModuleTrackResult(poses=poses, converged=conv, residual=res, sigma_min=smin)
