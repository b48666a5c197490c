"""Compiled :meth:`shrm.modules.base.ModuleType.follow` of the 6-UPS hexapod: the default
continuation (``n_steps`` equal steps along the straight leg segments, each a call of fk_track
with its defaults from the poses of the step before) with the step loop in one compiled call.

Each step runs :func:`.track.track` on the whole batch, as fk_track does, and its convergence
test is fk_track's (residual <= tol, not singular, a move within max_step, a finite pose): the
poses and flags of :meth:`~shrm.modules.base.ModuleType.follow` bit for bit (tested), without
its ~0.1 ms of Python per step.  Imported only when numba is installed (extra ``fast``).
"""
import math

import numba as nb
import numpy as np

from .track import track


@nb.njit(cache=True, error_model="numpy")
def follow(base, platform, r0, r1, start, unit, size, tol, n_steps, max_iter, max_step, sing_tol, poses, ok):
    """Poses (N, 6) and ok (N,) bool (every step converged) of N modules (module i of joints
    base[i % k], platform[i % k] (k, 6, 3) m, unit, size and tol (the residual bound, m) [i % k]
    (k,)) followed from ``start`` (N, 6), poses at legs r0 (N, 6), along r0 -> r1 (N, 6) (m) in
    ``n_steps`` steps: step j at r0 + (j / n_steps) (r1 - r0), Newton (:func:`.track.track`, at
    most ``max_iter`` iterations, the flag sigma_min < ``sing_tol``) from the poses of step j - 1."""
    N = r0.shape[0]
    k = base.shape[0]
    legs, p = np.empty((N, 6)), start.copy()
    res, smin, moved = np.empty(N), np.empty(N), np.empty(N)
    iters, singular = np.empty(N, np.int64), np.empty(N, np.bool_)
    for i in range(N):
        ok[i] = True
    for j in range(1, n_steps + 1):
        c = j / n_steps
        for i in range(N):
            for a in range(6):
                legs[i, a] = r0[i, a] + c * (r1[i, a] - r0[i, a])
        track(base, platform, legs, p, unit, size, max_iter, sing_tol, poses, res, smin, iters, moved, singular)
        for i in range(N):
            finite = True
            for a in range(6):
                finite = finite and math.isfinite(poses[i, a])
            ok[i] = ok[i] and (res[i] <= tol[i % k]) and not singular[i] and not (moved[i] > max_step) and finite
            for a in range(6):
                p[i, a] = poses[i, a]
