"""Continuity of a sampled arm path: no module changes branch, no leg outruns its rate limit.

Between samples k - 1 and k (k >= 1):

- branch: module i stays on its branch when its pose, followed from its pose at sample k - 1
  along the straight leg segment to the legs of sample k (the motion the time scaling
  executes: the legs move linearly between samples) by the module type's continuation
  (:meth:`~shrm.modules.base.ModuleType.follow`: for example a
  predictor-corrector, with step halving, no
  jump beyond CONTINUATION_MAX_JUMP, no singularity met or crossed), ends within
  :data:`shrm.tolerances.PATH_BRANCH_TOL` (Z/L and rad) of the path's pose at sample k.  A
  single Newton solve of the whole segment is not enough: it can land on the old branch
  where the executed motion carries the module to another (or the reverse); where the
  segment meets a singularity the module is not continuous there (two branches meet);
- rate: every leg's step |r_k - r_(k-1)| is at most rate_max (t_k - t_(k-1)) (1 + PATH_RATE_TOL)
  (always true without rate limits).

Sample 0 has no predecessor: both checks are True there.
"""
import numpy as np

from ...tolerances import PATH_BRANCH_TOL, PATH_RATE_TOL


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
        def follow(mod, _, r0, r1, start, target):
            p, ok = mod.follow(r0, r1, start, engine=engine)
            d = mod.pose_distance(p, target)
            return np.where(ok & np.isfinite(d), d, np.inf)[..., None]

        dist[1:] = arm.per_module(follow, legs[:-1], legs[1:], poses[:-1], poses[1:], tail=(1,))[..., 0]
    return dist <= PATH_BRANCH_TOL, dist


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
