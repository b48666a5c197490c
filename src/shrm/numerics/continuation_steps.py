"""The stages of the continuation of :mod:`shrm.numerics.continuation` (its rules: that module's
docstring): the paths' state at the start, one predictor-corrector step of the active paths,
the singularity bound on the new poses, and the accepted and rejected steps into the state.

Units: legs in m, path fractions pure numbers, poses as the caller's.
"""
from dataclasses import dataclass

import numpy as np

from ..tolerances import CONTINUATION_END, CONTINUATION_MAX_JUMP, CONTINUATION_MIN_STEP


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


@dataclass
class _Paths:
    """The state of the m paths of a batch between steps (changed in place by the steps).

    x : (m, d)                last accepted poses
    s, ds : (m,)              path fractions reached, and the next step of each
    steps, halvings : (m,) int  accepted steps, rejections in a row
    nxt : (m,) int            index of the next grid stop of each (:func:`_stops`)
    active, failed : (m,) bool  paths still followed, paths that met a singularity
    smin_path : (m,)          smallest sigma_min met (start included)
    sign0 : (m,)              sign of det J at the start
    grid_poses : (G, m, d) or None  poses at the grid points
    """

    x: np.ndarray
    s: np.ndarray
    ds: np.ndarray
    steps: np.ndarray
    halvings: np.ndarray
    nxt: np.ndarray
    active: np.ndarray
    failed: np.ndarray
    smin_path: np.ndarray
    sign0: np.ndarray
    grid_poses: np.ndarray


def _start_paths(x, grid, n_steps, regularity):
    """The paths at s = 0 from the start poses x (m, d): sigma_min and the sign of det J there,
    first steps 1 / n_steps, the grid points at s = 0 filled."""
    m = len(x)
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
    return _Paths(x=x, s=s, ds=ds, steps=steps, halvings=halvings, nxt=nxt, active=active, failed=failed,
                  smin_path=smin_path, sign0=sign0, grid_poses=grid_poses)


def _predict_correct(p, k, stops, r0, r1, jacobian, corrector, distance, res_bound):
    """One predictor-corrector step of the active paths k (rules: module docstring), ending on
    the next grid stop where it would end within CONTINUATION_END of it.  Returns the corrected
    poses xn (len(k), d), whether the residual and the jump pass (ok, len(k) bool), whether the
    step ends on its stop (hit), the step dsk and the path fraction s_new it reaches."""
    sk, g = p.s[k], stops[p.nxt[k]]
    hit = p.ds[k] >= g - sk - CONTINUATION_END
    dsk = np.where(hit, g - sk, p.ds[k])
    s_new = np.where(hit, g, sk + dsk)
    dr = r1[k] - r0[k]
    r_new = r0[k] + s_new[:, None] * dr
    xk = p.x[k]
    step, regular = _predictor_steps(jacobian(k, xk), r_new - (r0[k] + sk[:, None] * dr))
    pred = np.where(regular[:, None], xk + step, xk)
    xn, res = corrector(k, r_new, pred)
    ok = (res <= res_bound[k]) & (distance(k, xn, xk) < CONTINUATION_MAX_JUMP)
    return xn, ok, hit, dsk, s_new


def _singularity_bound(k, xn, ok, regularity, sing_tol, sign0):
    """sigma_min (len(k),) at the poses xn of the steps that passed so far (0 elsewhere); ok
    cleared in place where it is below sing_tol or det J changed its sign from the start's."""
    smin = np.zeros(len(k))
    if np.any(ok):
        smin[ok], det = regularity(k[ok], xn[ok])
        ok[ok] = (smin[ok] >= sing_tol) & (np.sign(det) == sign0[k[ok]])
    return smin


def _accept(p, k, ok, xn, smin, hit, dsk, s_new, stops, stop_in_grid, n_steps):
    """The accepted steps (k[ok]) into the paths: pose, fraction, sigma_min met, the next step
    doubled (at most 1 / n_steps), the grid pose of a stop reached, a path ended at s = 1."""
    x, s, steps, halvings, ds, nxt = p.x, p.s, p.steps, p.halvings, p.ds, p.nxt
    a = k[ok]
    x[a], s[a], steps[a], halvings[a] = xn[ok], s_new[ok], steps[a] + 1, 0
    p.smin_path[a] = np.where(smin[ok] < p.smin_path[a], smin[ok], p.smin_path[a])
    ds[a] = np.minimum(2 * dsk[ok], 1.0 / n_steps)
    arrived = a[hit[ok]]
    if p.grid_poses is not None:
        gi = stop_in_grid[nxt[arrived]]
        p.grid_poses[gi[gi >= 0], arrived[gi >= 0]] = x[arrived[gi >= 0]]
    nxt[arrived] += 1
    p.active[arrived[nxt[arrived] == len(stops)]] = False


def _reject(p, k, ok, dsk, max_halvings):
    """The rejected steps (k[~ok]): step halved, or the path failed after more than
    max_halvings rejections in a row or a step below CONTINUATION_MIN_STEP."""
    b, dsb = k[~ok], dsk[~ok]
    p.halvings[b] += 1
    stuck = (p.halvings[b] > max_halvings) | (dsb < CONTINUATION_MIN_STEP)
    p.failed[b[stuck]], p.active[b[stuck]] = True, False
    p.ds[b[~stuck]] = dsb[~stuck] * 0.5
