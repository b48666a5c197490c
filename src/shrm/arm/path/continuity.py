"""Continuity of a sampled arm path: no module changes branch, no leg outruns its rate limit.

Between samples k - 1 and k (k >= 1):

- branch: module i stays on its branch when its pose, tracked by Newton
  (:meth:`~shrm.modules.base.ModuleType.fk_track`, :func:`shrm.module_fk_track` for the
  2-UPS/PS+RPS module) from its pose at sample k - 1 along the straight leg segment to the
  legs of sample k (the motion the time scaling executes: the legs move linearly between
  samples), converges at every step (residual, regularity, no jump beyond
  TRACK_MAX_STEP_DEFAULT) and ends within :data:`shrm.tolerances.PATH_BRANCH_TOL` (Z/L and rad)
  of the path's pose at sample k.  The segment is tracked in one step, and where that fails in
  2, 4, ... up to PATH_BRANCH_SUBSTEPS_MAX equal sub-steps (near a singularity two branches lie
  close, and the IK may have reached the new legs along another route in leg space: the
  module then sits on a branch the executed motion does not reach);
- rate: every leg's step |r_k - r_(k-1)| is at most rate_max (t_k - t_(k-1)) (1 + PATH_RATE_TOL)
  (always true without rate limits).

Sample 0 has no predecessor: both checks are True there.
"""
import numpy as np

from ...tolerances import PATH_BRANCH_SUBSTEPS_MAX, PATH_BRANCH_TOL, PATH_RATE_TOL


def branch_continuity(arm, legs, poses, *, engine=None):
    """Per sample and module, True when the module stays on its branch (module docstring).

    Parameters
    ----------
    arm : Arm
    legs : ndarray, shape (N, n, dof)
        Leg lengths (m).
    poses : ndarray, shape (N, n, dof)
        The path's module poses (each module type's coordinates, m and rad).
    engine : {None, "auto", "numba", "numpy"}
        :mod:`shrm.engine`.

    Returns
    -------
    same : ndarray of bool, shape (N, n)
    distance : ndarray, shape (N, n)
        Distance (Z/L and rad) of the tracked pose from the path's (0 at sample 0; inf where
        the tracking did not converge).
    """
    N = legs.shape[0]
    dist = np.zeros(legs.shape[:2])
    if N > 1:
        def track(mod, _, r0, r1, start, target):
            return _follow(mod, r0, r1, start, target, 1, engine)[..., None]

        dist[1:] = arm.per_module(track, legs[:-1], legs[1:], poses[:-1], poses[1:], tail=(1,))[..., 0]
        steps = 2
        while steps <= PATH_BRANCH_SUBSTEPS_MAX and np.any(dist > PATH_BRANCH_TOL):
            for i in np.unique(np.argwhere(dist > PATH_BRANCH_TOL)[:, 1]):
                k = np.flatnonzero(dist[:, i] > PATH_BRANCH_TOL)
                dist[k, i] = _follow(arm.modules[i], legs[k - 1, i], legs[k, i], poses[k - 1, i], poses[k, i], steps,
                                     engine)
            steps *= 2
    return dist <= PATH_BRANCH_TOL, dist


def _follow(mod, r0, r1, start, target, steps, engine):
    """Distance (...) of the pose tracked from ``start`` along r0 -> r1 (..., dof) in ``steps``
    equal sub-steps from ``target``; inf where a step does not converge."""
    p, conv = start, True
    for j in range(1, steps + 1):
        res = mod.fk_track(r0 + (j / steps) * (r1 - r0), p, engine=engine)
        p, conv = res.poses, conv & res.converged
    d = mod.pose_distance(p, target)
    return np.where(conv & np.isfinite(d), d, np.inf)


def rate_continuity(legs, times, rate_limits):
    """Per sample, True when no leg outran its rate limit since the sample before.

    Parameters
    ----------
    legs : ndarray, shape (N, n, dof)
        Leg lengths (m).
    times : ndarray, shape (N,)
        Sample times (s).
    rate_limits : ndarray, shape (n, dof), or None
        Largest |dr/dt| per leg (m/s); None: no limits (all True).

    Returns
    -------
    ndarray of bool, shape (N,)
    """
    ok = np.ones(legs.shape[0], bool)
    if rate_limits is None or legs.shape[0] < 2:
        return ok
    step = np.abs(np.diff(legs, axis=0))
    allowed = np.asarray(rate_limits, float) * np.diff(times)[:, None, None] * (1.0 + PATH_RATE_TOL)
    ok[1:] = (step <= allowed).all((-1, -2))
    return ok
