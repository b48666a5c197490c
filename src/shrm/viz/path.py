"""Module poses along a leg-length path from the home pose to the configured legs.

For the viewer's slider: every module's legs move on the straight segment in leg space
r(s) = r_bar + s (r - r_bar), s in [0, 1], from the home lengths (all at their mean r_bar, the
type's :meth:`~shrm.modules.base.ModuleType.home_pose`) to the config's lengths -- the segment
along which the working mode is chosen, followed by the type's continuation
(:meth:`~shrm.modules.base.ModuleType.follow_grid`), which lands every module exactly on each
slider position.

A module whose working mode was set by ``mode`` or ``pose_hint`` may sit on another branch
than the one through the home pose; its path is followed backwards, from the working mode at
s = 1 to the home lengths at s = 0, so every path ends exactly in the solver's working mode.
Frames and units: :mod:`shrm.conventions`.
"""
from dataclasses import dataclass

import numpy as np

from ..errors import ShrmError
from ..tolerances import CONTINUATION_MAX_HALVINGS_DEFAULT, MODE_MATCH_TOL_DEFAULT

#: what the path's error asks for
NO_PATH_ADVICE = "draw the arm without the leg path (steps=0; shrm view --steps 0)"


@dataclass(frozen=True)
class LegPath:
    """A leg-length path of the whole arm.

    s : (F,)              path parameter, 0 (home lengths) to 1 (config lengths)
    legs : (F, n, dof)    leg lengths (m)
    poses : (F, n, dof)   module poses (the types' coordinates) on the working branch
    backward : (n,) bool  True where the module was tracked back from its working mode
    """

    s: np.ndarray
    legs: np.ndarray
    poses: np.ndarray
    backward: np.ndarray


def _home(arm, legs, idx):
    """The home poses (n, dof) of the modules ``idx`` for their legs (n, dof) (zero elsewhere);
    a module without one is a ShrmError naming it."""
    out = np.zeros((len(arm.modules), arm.dof))
    for k in idx:
        d = arm.modules[k].dof  # (a module's own columns: the padding of an arm mixing dofs stays 0)
        try:
            out[k, :d] = arm.modules[k].home_pose(legs[k, :d])
        except ShrmError as e:
            raise ShrmError(f"module {k + 1}: {str(e).removeprefix('module: ')}") from None
    return out


def _follow(arm, idx, r0, r1, start, grid, origin, tol, max_halvings):
    """Poses (G, len(idx), dof) of the modules ``idx`` along r0 -> r1 (n, dof), one call per
    module type (its stacked instance), from ``start`` (n, dof)."""
    out = np.full((len(grid), len(idx), arm.dof), np.nan) if arm.mixed_dof else \
        np.empty((len(grid), len(idx), arm.dof))
    types = {}
    for pos, k in enumerate(idx):
        types.setdefault(type(arm.modules[k]), []).append(pos)
    for cls, where_pos in types.items():
        ks = idx[where_pos]
        stacked = cls.stack([arm.modules[k] for k in ks])
        d = cls.dof
        out[:, where_pos, :d] = stacked.follow_grid(
            r0[ks, :d], r1[ks, :d], start[ks, :d], grid, where=np.array([f"module {k + 1}" for k in ks]), origin=origin,
            tol=tol, advice=NO_PATH_ADVICE, max_halvings=max_halvings)
    return out


def working_path(arm, legs, working, backward=None, *, steps=40, tol=None,
                 max_halvings=CONTINUATION_MAX_HALVINGS_DEFAULT, progress=None):
    """Poses of every module along the leg path from the home lengths to ``legs``.

    Parameters
    ----------
    arm : Arm                           its modules (their home_pose, follow_grid, pose_distance)
    legs : array-like, shape (n, dof)   config leg lengths (m), reached at s = 1
    working : array-like, shape (n, dof)  the solver's working poses (checked against, or
                                        started from where ``backward``)
    backward : array-like of bool, shape (n,), optional
        Modules to track from ``working`` back to the home lengths (their working mode was
        chosen by index or pose hint); the others start at the home pose.  Default: none.
    steps : int                         number of equal path intervals (F = steps + 1 frames)
    tol : float or None                 leg residual bound (m) of every continuation step (None:
                                        the types' default)
    max_halvings : int                  step halvings allowed in a row before giving up
    progress : callable(done, total), optional

    Returns
    -------
    LegPath

    Raises
    ------
    ShrmError
        When a path meets a singularity (SingularityError), or a forward path does not end
        in the working mode.
    """
    legs, working = np.asarray(legs, float), np.asarray(working, float)
    n = len(arm.modules)
    if isinstance(steps, bool) or int(steps) != steps or steps < 1:
        raise ShrmError(f"path: steps must be a positive integer, got {steps!r}")
    steps = int(steps)
    backward = np.zeros(n, bool) if backward is None else np.asarray(backward, bool)
    s = np.linspace(0.0, 1.0, steps + 1)
    if arm.mixed_dof:  # each module's mean over its own legs; NaN on the padding
        r0 = np.where(arm.leg_mask, np.nanmean(legs, -1, keepdims=True), np.nan)
    else:
        r0 = np.broadcast_to(legs.mean(-1, keepdims=True), legs.shape)
    poses = np.empty((steps + 1, n, arm.dof))
    fw, bw = np.flatnonzero(~backward), np.flatnonzero(backward)
    if fw.size:
        poses[:, fw] = _follow(arm, fw, r0, legs, _home(arm, legs, fw), s, "the home pose", tol, max_halvings)
        d = np.array([arm.modules[k].pose_distance(poses[-1, k, :arm.dofs[k]], working[k, :arm.dofs[k]])
                      for k in fw])
        if np.any(d > MODE_MATCH_TOL_DEFAULT):
            k = int(fw[np.argmax(d)])
            raise ShrmError(f"module {k + 1}: the path from the home pose ends at "
                            f"{poses[-1, k].tolist()}, not at the working mode {working[k].tolist()}")
    if progress is not None:
        progress(1, 2)
    if bw.size:
        # backwards: from the working mode at the config legs (t = 1 - s = 0) to the home lengths
        poses[::-1, bw] = _follow(arm, bw, legs, r0, working, 1.0 - s[::-1], "the working mode", tol, max_halvings)
    if progress is not None:
        progress(2, 2)
    path_legs = r0[None] + s[:, None, None] * (legs - r0)[None]
    return LegPath(s=s, legs=path_legs, poses=poses, backward=backward)
