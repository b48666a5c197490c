"""One predictor-corrector continuation along straight segments in leg space, batched over modules.

Module k of a batch moves its legs along r_k(s) = r0_k + s (r1_k - r0_k), s from 0 to 1, from
a pose x0_k that solves r_k(0).  Every module has its own path fraction s and its own step ds;
the modules only share the numpy calls, so a module's path does not depend on the others in
its batch (bit for bit).  The module type enters through four functions (:func:`continuation`);
the rules are these, written once:

One step s -> s + ds of a module at its last accepted pose x:

- predictor: x_p = x + J(x)^-1 (r(s + ds) - r(s)), J = d legs / d pose (x_p = x where J is
  exactly singular);
- corrector: Newton on the legs r(s + ds) from x_p (the caller's ``corrector``);
- the step is accepted when the corrector's leg residual is at most
  max(tol, CONTINUATION_RESIDUAL_FLOOR) (m), the pose moved less than CONTINUATION_MAX_JUMP
  (``distance``, Z/L and rad: no branch jump), sigma_min at the new pose is at least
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
from ..tolerances import (CONTINUATION_END, CONTINUATION_MAX_HALVINGS_DEFAULT, CONTINUATION_MAX_JUMP,
                          CONTINUATION_MIN_STEP, CONTINUATION_RESIDUAL_FLOOR, CONTINUATION_SING_TOL_DEFAULT,
                          CONTINUATION_STEPS_DEFAULT, RESIDUAL_TOL_DEFAULT)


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


def _predictor_steps(J, dr):
    """J^-1 dr for stacks J (m, d, d), dr (m, d), and a mask (m,) of the J that LAPACK could
    factor (exactly singular ones give a zero step)."""
    try:
        return np.linalg.solve(J, dr[..., None])[..., 0], np.ones(len(J), bool)
    except np.linalg.LinAlgError:
        step, regular = np.zeros(dr.shape), np.ones(len(J), bool)
        for i in range(len(J)):
            try:
                step[i] = np.linalg.solve(J[i], dr[i])
            except np.linalg.LinAlgError:
                regular[i] = False
        return step, regular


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
        Pose distance (Z/L and rad) compared with CONTINUATION_MAX_JUMP.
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
    if isinstance(n_steps, bool) or int(n_steps) != n_steps or n_steps < 1:
        raise ShrmError(f"continuation: n_steps must be a positive integer, got {n_steps!r}")
    if on_failure not in ("raise", "flag"):
        raise ShrmError(f"continuation: on_failure must be 'raise' or 'flag', got {on_failure!r}")
    m = len(x)
    where = [f"module {k + 1}" for k in range(m)] if where is None else list(where)
    stops, stop_in_grid = _stops(grid)
    grid_poses = None
    if grid is not None:
        grid = np.asarray(grid, dtype=float)
        grid_poses = np.empty((len(grid), m) + x.shape[1:])
        grid_poses[grid == 0] = x
    smin_path, det0 = regularity(np.arange(m), x)
    smin_path = np.array(smin_path, dtype=float)
    sign0 = np.sign(det0)
    s, ds = np.zeros(m), np.full(m, 1.0 / n_steps)
    steps, halvings, nxt = np.zeros(m, int), np.zeros(m, int), np.zeros(m, int)
    active, failed = np.ones(m, bool), np.zeros(m, bool)
    res_bound = np.broadcast_to(np.maximum(tol, CONTINUATION_RESIDUAL_FLOOR), (m,))
    while np.any(active):
        k = np.flatnonzero(active)
        sk, g = s[k], stops[nxt[k]]
        hit = ds[k] >= g - sk - CONTINUATION_END
        dsk = np.where(hit, g - sk, ds[k])
        s_new = np.where(hit, g, sk + dsk)
        dr = r1[k] - r0[k]
        r_new = r0[k] + s_new[:, None] * dr
        xk = x[k]
        step, regular = _predictor_steps(jacobian(k, xk), r_new - (r0[k] + sk[:, None] * dr))
        pred = np.where(regular[:, None], xk + step, xk)
        xn, res = corrector(k, r_new, pred)
        ok = (res <= res_bound[k]) & (distance(k, xn, xk) < CONTINUATION_MAX_JUMP)
        smin = np.zeros(len(k))
        if np.any(ok):
            smin[ok], det = regularity(k[ok], xn[ok])
            ok[ok] = (smin[ok] >= sing_tol) & (np.sign(det) == sign0[k[ok]])
        a = k[ok]
        x[a], s[a], steps[a], halvings[a] = xn[ok], s_new[ok], steps[a] + 1, 0
        smin_path[a] = np.where(smin[ok] < smin_path[a], smin[ok], smin_path[a])
        ds[a] = np.minimum(2 * dsk[ok], 1.0 / n_steps)
        arrived = a[hit[ok]]
        if grid_poses is not None:
            gi = stop_in_grid[nxt[arrived]]
            grid_poses[gi[gi >= 0], arrived[gi >= 0]] = x[arrived[gi >= 0]]
        nxt[arrived] += 1
        active[arrived[nxt[arrived] == len(stops)]] = False
        b, dsb = k[~ok], dsk[~ok]
        halvings[b] += 1
        stuck = (halvings[b] > max_halvings) | (dsb < CONTINUATION_MIN_STEP)
        failed[b[stuck]], active[b[stuck]] = True, False
        ds[b[~stuck]] = dsb[~stuck] * 0.5
    if on_failure == "flag":
        x[failed] = np.nan
        if grid_poses is not None:
            grid_poses[:, failed] = np.nan
        return ContinuationResult(poses=x, sigma_min=smin_path, steps=steps, grid_poses=grid_poses, failed=failed)
    if np.any(failed):
        _raise_first(failed, regularity, x, s, r1, where, origin, advice)
    return ContinuationResult(poses=x, sigma_min=smin_path, steps=steps, grid_poses=grid_poses)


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
