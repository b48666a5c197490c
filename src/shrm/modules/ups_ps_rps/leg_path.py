"""Modules followed along straight leg paths to a grid of points, in their own units.

The continuation of :func:`.working_mode.follow_leg_path` (predictor-corrector with
step halving, rules in :mod:`shrm.numerics.continuation`), which lands every module exactly on
each grid point; modules far from 1 m are followed at the scale 2**-k of
:mod:`shrm.modules.ups_ps_rps.scale` (exact) and their poses scaled back.
"""
import numpy as np

from .working_mode import CHOOSE_MODE_ADVICE, follow_leg_path
from ...tolerances import CONTINUATION_MAX_HALVINGS_DEFAULT, RESIDUAL_TOL_DEFAULT
from .scale import scale_poses, scaled, size_exponents, unit_tolerance


def follow_grid(L, l, r0, r1, start, grid, *, where, origin, tol=None, advice=None,
                max_halvings=CONTINUATION_MAX_HALVINGS_DEFAULT):
    """:meth:`shrm.modules.base.ModuleType.follow_grid` of modules with circumradii L, l (m,)
    (m): poses (G, m, 3) at the grid points of r0 -> r1 (m, 3), from ``start`` (m, 3) at r0."""
    L, l = np.asarray(L, float).reshape(-1), np.asarray(l, float).reshape(-1)
    k = size_exponents(L)
    k = np.zeros(len(L), int) if k is None else k
    tol_u = unit_tolerance(tol, RESIDUAL_TOL_DEFAULT, k) if tol is None or k.any() else np.full(len(L), float(tol))
    res = follow_leg_path(scaled(L, -k), scaled(l, -k), scale_poses(start, -k), scaled(r0, -k), scaled(r1, -k),
                          grid=grid, where=where, origin=origin, tol=tol_u, max_halvings=max_halvings,
                          advice=CHOOSE_MODE_ADVICE if advice is None else advice)
    out = np.array(res.grid_poses, dtype=float, copy=True)
    out[..., 0] = np.ldexp(out[..., 0], k)
    return out
