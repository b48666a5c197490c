"""Module poses along a leg-length path from the home pose to the configured legs.

For the viewer's slider: every module's legs move on the straight segment in leg space
r(s) = r_bar + s (r - r_bar), s in [0, 1], from the home lengths (all three at their mean
r_bar, pose (sqrt(r_bar**2 - (L - l)**2), 0, 0), :func:`shrm.working_mode.home_pose`) to the
config's lengths -- the same segment along which :func:`shrm.working_mode.continuation`
chooses the working mode.  The poses are tracked by Newton's method
(:func:`shrm.module_fk.module_fk_track`), halving the step where it does not converge.

A module whose working mode was set by ``mode`` or ``pose_hint`` may sit on another branch
than the one through the home pose; its path is tracked backwards, from the working mode at
s = 1 to the home lengths at s = 0, so every path ends exactly in the solver's working mode.
Frames and units: :mod:`shrm.conventions`.
"""
from dataclasses import dataclass

import numpy as np

from ..errors import ShrmError
from ..modules.ups_ps_rps.pose import _pose_distance
from ..modules.ups_ps_rps.track import module_fk_track
from ..arm.working_mode import home_pose


@dataclass(frozen=True)
class LegPath:
    """A leg-length path of the whole arm.

    s : (F,)              path parameter, 0 (home lengths) to 1 (config lengths)
    legs : (F, n, 3)      leg lengths (m)
    poses : (F, n, 3)     module poses (Z [m], beta [rad], lambda [rad]) on the working branch
    backward : (n,) bool  True where the module was tracked back from its working mode
    """

    s: np.ndarray
    legs: np.ndarray
    poses: np.ndarray
    backward: np.ndarray


def _track(L, l, r0, r1, start, s_grid, *, tol, max_halvings, where):
    """Track poses from ``start`` (at s_grid[0]) along r0 + s (r1 - r0) through s_grid.

    L, l (m,), r0, r1, start (m, 3).  Returns poses (len(s_grid), m, 3).
    """
    out = [np.array(start, dtype=float)]
    x, s = out[0], s_grid[0]
    for s_next in s_grid[1:]:
        ds = s_next - s
        halvings = 0
        while s != s_next:
            step = min(ds, s_next - s) if ds > 0 else max(ds, s_next - s)
            target = r0 + (s + step) * (r1 - r0)
            res = module_fk_track(L, l, target, x, tol=tol)
            if np.all(res.converged):
                x, s = res.poses, s + step
                if abs(s_next - s) < 1e-14:
                    s = s_next
                continue
            halvings += 1
            if halvings > max_halvings:
                bad = int(np.flatnonzero(~res.converged)[0])
                raise ShrmError(f"{where[bad]}: cannot track the leg path at s = {s:.4g} (home "
                                f"lengths s = 0, config lengths s = 1): the branch meets a "
                                f"singularity or folds back")
            ds = step / 2
        out.append(x)
    return np.array(out)


def working_path(L, l, legs, working, backward=None, *, steps=40, tol=1e-10, max_halvings=16,
                 progress=None):
    """Poses of every module along the leg path from the home lengths to ``legs``.

    Parameters
    ----------
    L, l : array-like, shape (n,)       circumradii (m)
    legs : array-like, shape (n, 3)     config leg lengths (m), reached at s = 1
    working : array-like, shape (n, 3)  the solver's working poses (checked against, or
                                        started from where ``backward``)
    backward : array-like of bool, shape (n,), optional
        Modules to track from ``working`` back to the home lengths (their working mode was
        chosen by index or pose hint); the others start at the home pose.  Default: none.
    steps : int                         number of equal path intervals (F = steps + 1 frames)
    tol : float                         leg residual bound (m) for a converged Newton step
    max_halvings : int                  step halvings allowed before giving up
    progress : callable(done, total), optional

    Returns
    -------
    LegPath

    Raises
    ------
    ShrmError
        When a path meets a singularity, or a forward path does not end in the working mode.
    """
    L, l = np.asarray(L, float), np.asarray(l, float)
    legs, working = np.asarray(legs, float), np.asarray(working, float)
    n = len(L)
    if int(steps) != steps or steps < 1:
        raise ShrmError(f"path: steps must be a positive integer, got {steps!r}")
    steps = int(steps)
    backward = np.zeros(n, bool) if backward is None else np.asarray(backward, bool)
    s = np.linspace(0.0, 1.0, steps + 1)
    rbar = legs.mean(-1, keepdims=True)
    r0 = np.broadcast_to(rbar, legs.shape)
    poses = np.empty((steps + 1, n, 3))
    where = [f"module {k + 1}" for k in range(n)]
    fw = np.flatnonzero(~backward)
    bw = np.flatnonzero(backward)
    if fw.size:
        home = np.array([home_pose(L[k], l[k], legs[k])[0] for k in fw])
        poses[:, fw] = _track(L[fw], l[fw], r0[fw], legs[fw], home, s, tol=tol,
                              max_halvings=max_halvings, where=[where[k] for k in fw])
        d = _pose_distance(poses[-1, fw], working[fw], L[fw])
        if np.any(d > 1e-6):
            k = int(fw[np.argmax(d)])
            raise ShrmError(f"module {k + 1}: the path from the home pose ends at "
                            f"{poses[-1, k].tolist()}, not at the working mode {working[k].tolist()}")
    if progress is not None:
        progress(1, 2)
    if bw.size:
        poses[::-1, bw] = _track(L[bw], l[bw], r0[bw], legs[bw], working[bw], s[::-1], tol=tol,
                                 max_halvings=max_halvings, where=[where[k] for k in bw])
    if progress is not None:
        progress(2, 2)
    path_legs = r0[None] + s[:, None, None] * (legs - r0)[None]
    return LegPath(s=s, legs=path_legs, poses=poses, backward=backward)
