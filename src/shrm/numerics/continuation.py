"""One predictor-corrector continuation along straight segments in leg space, batched over modules.

Module k of a batch moves its legs along r_k(s) = r0_k + s (r1_k - r0_k), s from 0 to 1, from
a pose x0_k that solves r_k(0).  Every module has its own path fraction s and its own step ds;
the modules only share the numpy calls, so a module's path does not depend on the others in
its batch (bit for bit).  The module type enters through four functions (:func:`continuation`);
the rules are these, written once (the stages of a step: :mod:`.continuation_steps`):

One step s -> s + ds of a module at its last accepted pose x:

- predictor: x_p = x + J(x)^-1 (r(s + ds) - r(s)), J = d legs / d pose (x_p = x where J is
  exactly singular);
- corrector: Newton on the legs r(s + ds) from x_p (the caller's ``corrector``);
- the step is accepted when the corrector's leg residual is at most
  max(tol, CONTINUATION_RESIDUAL_FLOOR) (m), the pose moved less than CONTINUATION_MAX_JUMP
  (``distance``, a pure number: no branch jump), sigma_min at the new pose is at least
  ``sing_tol`` and det J keeps the sign it has at x0 (no singularity met or crossed);
- accepted: ds = min(2 ds, 1 / n_steps); rejected: ds = ds / 2.  A rejection after
  ``max_halvings`` rejections in a row, or of a step shorter than CONTINUATION_MIN_STEP, means
  the path meets a singularity: :class:`~shrm.errors.SingularityError` naming the module
  (``on_failure="raise"``), or that module flagged ``failed`` with NaN poses
  (``on_failure="flag"``; the other modules' paths are the same bits either way).

A step never passes the next grid point (s = 1 is always one); a step that would end within
CONTINUATION_END of it ends on it exactly, so that every module has a pose at every grid point
(the viewer's frames).  Units: legs in m, path fractions pure numbers, poses as the caller's.
"""
from dataclasses import dataclass

import numpy as np

from ..errors import ShrmError, SingularityError
from ..tolerances import (CONTINUATION_MAX_HALVINGS_DEFAULT, CONTINUATION_RESIDUAL_FLOOR, CONTINUATION_SING_TOL_DEFAULT,
                          CONTINUATION_STEPS_DEFAULT, RESIDUAL_TOL_DEFAULT)
from .continuation_steps import _accept, _predict_correct, _reject, _singularity_bound, _start_paths


@dataclass(frozen=True)
class ContinuationResult:
    """Poses at the end of the paths of a batch of m modules.

    poses : (m, d)             pose at s = 1
    sigma_min : (m,)           smallest sigma_min met along the path (start included)
    steps : (m,) int           accepted steps
    grid_poses : (G, m, d) or None   pose at each of the G grid points (when a grid was given)
    failed : (m,) bool or None       with on_failure="flag": the modules whose path met a
                                     singularity (their poses and grid_poses NaN); else None
    """

    poses: np.ndarray
    sigma_min: np.ndarray
    steps: np.ndarray
    grid_poses: np.ndarray
    failed: np.ndarray = None


def _stops(grid):
    """Grid points after s = 0 and s = 1 (increasing), and for each the index in ``grid`` (-1: 1 added)."""
    if grid is None:
        return np.ones(1), np.array([-1])
    grid = np.asarray(grid, dtype=float)
    if grid.ndim != 1 or not np.all((grid >= 0) & (grid <= 1)) or np.any(np.diff(grid) <= 0):
        raise ShrmError("continuation: grid must be increasing path fractions in [0, 1]")
    idx = np.flatnonzero(grid > 0)
    stops = grid[idx]
    if not stops.size or stops[-1] < 1.0:
        stops, idx = np.append(stops, 1.0), np.append(idx, -1)
    return stops, idx


def continuation(start, r0, r1, *, jacobian, corrector, regularity, distance, grid=None,
                 n_steps=CONTINUATION_STEPS_DEFAULT, tol=RESIDUAL_TOL_DEFAULT,
                 sing_tol=CONTINUATION_SING_TOL_DEFAULT, max_halvings=CONTINUATION_MAX_HALVINGS_DEFAULT,
                 where=None, origin="the start", advice="choose another start", on_failure="raise"):
    """Follow a batch of m modules along their straight leg-space segments (rules: module docstring).

    Parameters
    ----------
    start : array-like, shape (m, d)
        Poses that solve the legs ``r0``.
    r0, r1 : array-like, shape (m, d)
        Leg lengths (m) at s = 0 and s = 1.
    jacobian : callable (k, poses) -> (len(k), d, d)
        d legs / d pose of the modules ``k`` (integer indices into the batch) at ``poses``.
    corrector : callable (k, legs, poses) -> (poses, residual)
        Newton on ``legs`` (len(k), d) from ``poses``; residual max_j |r_j(pose) - r_j| (m).
    regularity : callable (k, poses) -> (sigma_min, det)
        Smallest singular value (pure number; NaN counts as singular) and determinant of the
        scaled leg Jacobian, shapes (len(k),).
    distance : callable (k, a, b) -> (len(k),)
        Pose distance (a pure number, :meth:`ModuleType.pose_distance`) compared with CONTINUATION_MAX_JUMP.
    grid : array-like, shape (G,), optional
        Increasing path fractions in [0, 1] that every module hits exactly.
    n_steps : int
        Initial number of equal steps (also the longest step, 1 / n_steps).
    tol : float or array-like, shape (m,)
        Leg residual bound (m) of the corrector, floored at CONTINUATION_RESIDUAL_FLOOR.
    sing_tol : float
        sigma_min (pure number) below which a pose counts as singular.
    max_halvings : int
        Rejected steps allowed in a row.
    where : sequence of m str, optional
        Names of the modules for the error message (default "module 1", ...).
    origin, advice : str
        What the start is ("the home pose") and what to do, for the error message.
    on_failure : {"raise", "flag"}
        What a path that meets a singularity gives: "raise" a SingularityError (below), or
        "flag" it in ``failed`` with NaN poses (and NaN grid_poses), the others unchanged.

    Returns
    -------
    ContinuationResult
        ``failed`` is None with on_failure="raise", a (m,) bool array with "flag".

    Raises
    ------
    SingularityError
        With on_failure="raise", for the first module (in batch order) whose path meets a
        singularity, with ``fraction`` (s reached), ``sigma_min`` (at the last accepted pose)
        and ``index`` (its place in the batch).
    """
    x = np.array(start, dtype=float)
    r0, r1 = np.asarray(r0, dtype=float), np.asarray(r1, dtype=float)
    _check_options(n_steps, on_failure)
    m = len(x)
    where = [f"module {k + 1}" for k in range(m)] if where is None else list(where)
    stops, stop_in_grid = _stops(grid)
    p = _start_paths(x, grid, n_steps, regularity)
    res_bound = np.broadcast_to(np.maximum(tol, CONTINUATION_RESIDUAL_FLOOR), (m,))
    while np.any(p.active):
        k = np.flatnonzero(p.active)
        xn, ok, hit, dsk, s_new = _predict_correct(p, k, stops, r0, r1, jacobian, corrector, distance, res_bound)
        smin = _singularity_bound(k, xn, ok, regularity, sing_tol, p.sign0)
        _accept(p, k, ok, xn, smin, hit, dsk, s_new, stops, stop_in_grid, n_steps)
        _reject(p, k, ok, dsk, max_halvings)
    return _finish(p, on_failure, regularity, r1, where, origin, advice)


def _check_options(n_steps, on_failure):
    """ShrmError for an ``n_steps`` that is not a positive integer or an unknown ``on_failure``."""
    if isinstance(n_steps, bool) or int(n_steps) != n_steps or n_steps < 1:
        raise ShrmError(f"continuation: n_steps must be a positive integer, got {n_steps!r}")
    if on_failure not in ("raise", "flag"):
        raise ShrmError(f"continuation: on_failure must be 'raise' or 'flag', got {on_failure!r}")


def _finish(p, on_failure, regularity, r1, where, origin, advice):
    """The ContinuationResult of the paths: failed ones NaN and flagged (on_failure="flag"), or
    the SingularityError of the first failed one (on_failure="raise")."""
    x, grid_poses, failed = p.x, p.grid_poses, p.failed
    if on_failure == "flag":
        x[failed] = np.nan
        if grid_poses is not None:
            grid_poses[:, failed] = np.nan
        return ContinuationResult(poses=x, sigma_min=p.smin_path, steps=p.steps, grid_poses=grid_poses, failed=failed)
    if np.any(failed):
        _raise_first(failed, regularity, x, p.s, r1, where, origin, advice)
    return ContinuationResult(poses=x, sigma_min=p.smin_path, steps=p.steps, grid_poses=grid_poses)


def _raise_first(failed, regularity, x, s, r1, where, origin, advice):
    """Raise the SingularityError of the first failed module (rules: :func:`continuation`).

    Parameters
    ----------
    failed : (m,) bool     modules whose path met a singularity (at least one)
    regularity : callable  as in :func:`continuation`
    x : (m, d)             last accepted poses
    s : (m,)               path fractions reached
    r1 : (m, d)            leg lengths (m) at s = 1
    where : list of m str  module names
    origin, advice : str   as in :func:`continuation`

    Returns
    -------
    None: it always raises SingularityError.
    """
    i = int(np.flatnonzero(failed)[0])
    here = float(regularity(np.array([i]), x[i:i + 1])[0][0])
    raise SingularityError(
        f"{where[i]}: the path from {origin} to legs {r1[i].tolist()} m meets a singularity "
        f"at {100 * s[i]:.4g}% of the way (smallest singular value of the leg Jacobian "
        f"{here:.2g}); {advice}", fraction=float(s[i]), sigma_min=here, index=i)
