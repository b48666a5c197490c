"""Module poses along a leg-length path from the home pose to the configured legs.

For the viewer's slider: every module's legs move on the straight segment in leg space
r(s) = r_bar + s (r - r_bar), s in [0, 1], from the home lengths (all three at their mean
r_bar, pose (sqrt(r_bar**2 - (L - l)**2), 0, 0), :func:`shrm.arm.working_mode.home_pose`) to
the config's lengths -- the same segment along which :func:`shrm.arm.working_mode.continuation`
chooses the working mode, followed by the same continuation
(:func:`shrm.arm.working_mode.follow_leg_path`, rules in :mod:`shrm.numerics.continuation`),
which lands every module exactly on each slider position.

A module whose working mode was set by ``mode`` or ``pose_hint`` may sit on another branch
than the one through the home pose; its path is followed backwards, from the working mode at
s = 1 to the home lengths at s = 0, so every path ends exactly in the solver's working mode.
Frames and units: :mod:`shrm.conventions`.
"""
from dataclasses import dataclass

import numpy as np

from ..arm.working_mode import follow_leg_path, home_pose
from ..errors import ShrmError
from ..modules.ups_ps_rps.pose import _pose_distance
from ..modules.ups_ps_rps.scale import scale_poses, scaled, size_exponents, unit_tolerance
from ..tolerances import CONTINUATION_MAX_HALVINGS_DEFAULT, MODE_MATCH_TOL_DEFAULT, RESIDUAL_TOL_DEFAULT

#: what the path's error asks for
NO_PATH_ADVICE = "draw the arm without the leg path (steps=0; shrm view --steps 0)"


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


def _grid_scaled(grid_poses, k):
    """Grid poses (G, m, 3) with Z times 2**k (k (m,): one per module)."""
    out = np.array(grid_poses, dtype=float, copy=True)
    out[..., 0] = np.ldexp(out[..., 0], k)
    return out


def working_path(L, l, legs, working, backward=None, *, steps=40, tol=None,
                 max_halvings=CONTINUATION_MAX_HALVINGS_DEFAULT, progress=None):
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
    tol : float or None                 leg residual bound (m) of every continuation step (None:
                                        RESIDUAL_TOL_DEFAULT in the modules' own units, as
                                        :func:`shrm.module_fk_all`)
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
    L, l = np.asarray(L, float), np.asarray(l, float)
    legs, working = np.asarray(legs, float), np.asarray(working, float)
    n = len(L)
    if isinstance(steps, bool) or int(steps) != steps or steps < 1:
        raise ShrmError(f"path: steps must be a positive integer, got {steps!r}")
    steps = int(steps)
    backward = np.zeros(n, bool) if backward is None else np.asarray(backward, bool)
    s = np.linspace(0.0, 1.0, steps + 1)
    r0 = np.broadcast_to(legs.mean(-1, keepdims=True), legs.shape)
    poses = np.empty((steps + 1, n, 3))
    where = np.array([f"module {k + 1}" for k in range(n)])
    fw = np.flatnonzero(~backward)
    bw = np.flatnonzero(backward)
    opts = dict(max_halvings=max_halvings, advice=NO_PATH_ADVICE)
    # followed in the modules' own units (shrm.modules.ups_ps_rps.scale), poses scaled back
    k = size_exponents(L)
    k = np.zeros(n, int) if k is None else k
    Lu, lu, legsu, r0u = scaled(L, -k), scaled(l, -k), scaled(legs, -k), scaled(r0, -k)
    tol_u = unit_tolerance(tol, RESIDUAL_TOL_DEFAULT, k) if tol is None or k.any() else np.full(n, float(tol))
    if fw.size:
        home, _ = home_pose(Lu[fw], lu[fw], legsu[fw], where=where[fw])
        poses[:, fw] = _grid_scaled(follow_leg_path(Lu[fw], lu[fw], home, r0u[fw], legsu[fw], grid=s, where=where[fw],
                                                   origin="the home pose", tol=tol_u[fw], **opts).grid_poses,
                                   k[fw])
        d = _pose_distance(poses[-1, fw], working[fw], L[fw])
        if np.any(d > MODE_MATCH_TOL_DEFAULT):
            k = int(fw[np.argmax(d)])
            raise ShrmError(f"module {k + 1}: the path from the home pose ends at "
                            f"{poses[-1, k].tolist()}, not at the working mode {working[k].tolist()}")
    if progress is not None:
        progress(1, 2)
    if bw.size:
        # backwards: from the working mode at the config legs (t = 1 - s = 0) to the home lengths
        poses[::-1, bw] = _grid_scaled(
            follow_leg_path(Lu[bw], lu[bw], scale_poses(working[bw], -k[bw]), legsu[bw], r0u[bw], grid=1.0 - s[::-1],
                            where=where[bw], origin="the working mode", tol=tol_u[bw], **opts).grid_poses, k[bw])
    if progress is not None:
        progress(2, 2)
    path_legs = r0[None] + s[:, None, None] * (legs - r0)[None]
    return LegPath(s=s, legs=path_legs, poses=poses, backward=backward)
