"""Forward kinematics by Newton from a nearby pose (tracking), both engines."""
import numpy as np

from ...argcheck import as_array, check_option
from .checks import check_module_input
from ...engine import resolve
from ._engine import kernels
from ...errors import ShrmError
from ...tolerances import TRACK_MAX_ITER_DEFAULT, TRACK_MAX_STEP_DEFAULT, TRACK_SING_TOL_DEFAULT, TRACK_TOL_DEFAULT
from .polish import newton_polish
from .pose import _pose_distance
from .result import ModuleTrackResult
from .scale import check_proportions, groups, scale_poses, scaled, size_exponents, unit_tolerance
from .singularity import leg_sigma_min


def module_fk_track(L, l, legs, start, *, tol=None, max_iter=TRACK_MAX_ITER_DEFAULT,
                    max_step=TRACK_MAX_STEP_DEFAULT, sing_tol=TRACK_SING_TOL_DEFAULT, engine=None):
    """Forward kinematics by Newton from a nearby pose (the controller's call).

    Parameters
    ----------
    L, l : array-like, shape (...,)       circumradii (m)
    legs : array-like, shape (..., 3)     leg lengths (m)
    start : array-like, shape (..., 3)    previous pose (Z [m], beta [rad], lambda [rad])
    tol : float or None                   residual bound (m) for ``converged``; None:
                                          TRACK_TOL_DEFAULT (1e-10 m) for L in [0.25, 2] m,
                                          scaled with the module otherwise (as module_fk_all)
    max_iter : int                        Newton iteration cap
    max_step : float                      a converged pose farther than this (Z/L, rad)
                                          from ``start`` is flagged as not converged (it
                                          may have jumped to another branch)
    sing_tol : float                      ``converged`` is False where the smallest singular
                                          value of the leg Jacobian (lengths over L) is below this
    engine : {None, "auto", "numba", "numpy"}
                                          compiled kernel or numpy reference (:mod:`shrm.engine`;
                                          None: the current default, :func:`shrm.use_engine`)

    Returns
    -------
    ModuleTrackResult (unpacks as (poses, converged); ``engine`` says which engine made it).
    A non-finite start gives ``converged`` False.
    """
    L, l, legs = check_module_input(L, l, legs, where="module_fk_track")
    check_proportions(L, l, legs, "module_fk_track")
    w = "module_fk_track"
    tol = None if tol is None else check_option(tol, "tol", w, positive=True)
    max_step = check_option(max_step, "max_step", w, positive=True, finite=False)  # inf: no jump test
    sing_tol = check_option(sing_tol, "sing_tol", w, minimum=0.0)
    max_iter = check_option(max_iter, "max_iter", w, integer=True, minimum=0)
    start = as_array(start, "start", "module_fk_track", tail=(3,), finite=False)
    try:
        start = np.broadcast_to(start, legs.shape)
    except ValueError:
        raise ShrmError(f"module_fk_track: start of shape {start.shape} does not broadcast to the batch "
                        f"{legs.shape[:-1]} of L, l, legs") from None
    eng = resolve(engine)
    k = size_exponents(L)
    if k is None:  # every module in the unit band: solved as given
        return _track_unit(eng, L, l, legs, start, TRACK_TOL_DEFAULT if tol is None else tol, max_iter, max_step,
                           sing_tol)
    # solved in units of 2**k (:mod:`.scale`), one call per distinct tolerance
    shape, n = L.shape, L.size
    k = k.reshape(n)
    Lu, lu = scaled(L.reshape(n), -k), scaled(l.reshape(n), -k)
    legsu, startu = scaled(legs.reshape(n, 3), -k), scale_poses(start.reshape(n, 3), -k)
    poses, conv, res, smin = np.empty((n, 3)), np.empty(n, bool), np.empty(n), np.empty(n)
    for t, rows in groups(unit_tolerance(tol, TRACK_TOL_DEFAULT, k)):
        r = _track_unit(eng, Lu[rows], lu[rows], legsu[rows], startu[rows], t, max_iter, max_step, sing_tol)
        poses[rows], conv[rows] = scale_poses(r.poses, k[rows]), r.converged
        res[rows], smin[rows] = scaled(r.residual, k[rows]), r.sigma_min
    return ModuleTrackResult(poses=poses.reshape(shape + (3,)), converged=conv.reshape(shape),
                             residual=res.reshape(shape), sigma_min=smin.reshape(shape), engine=eng)


def _track_unit(eng, L, l, legs, start, tol, max_iter, max_step, sing_tol):
    """module_fk_track of checked modules (start broadcast to legs), solved as given."""
    kern = kernels(eng)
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
                                 residual=res.reshape(shape), sigma_min=smin.reshape(shape), engine=eng)
    poses, res = newton_polish(L, l, legs, start, max_iter=max_iter)
    smin = leg_sigma_min(L, l, poses)
    jump = _pose_distance(poses, start, L) > max_step
    conv = (res <= tol) & (smin >= sing_tol) & ~jump & np.all(np.isfinite(poses), -1)
    return ModuleTrackResult(poses=poses, converged=conv, residual=res, sigma_min=smin, engine=eng)
