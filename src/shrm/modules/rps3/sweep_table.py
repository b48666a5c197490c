"""Tables of working modes of 3-RPS modules over the sweep box (the compiled sweep, :mod:`.sweep`).

The tables of :mod:`shrm.modules.ups_ps_rps.sweep_table` (the same layout, :class:`ModeTable`,
and the same rules: a node's working mode is the continuation from home, a cell is trusted
where its 8 node paths keep sigma_min >= SWEEP_TABLE_SIGMA_MIN, one sign of det J and angles
within ANGLE_SPREAD_MAX), for this type: the nodes continued from home by the type's compiled
continuation (:func:`._sweep.modes.node_modes`, the definition of
:meth:`~shrm.modules.base.ModuleType.home_modes` by :meth:`.module.Rps3.follow`), half the
slope J^-1 / 2 of the leg Jacobian (:func:`.jacobian.leg_jacobian`) and sigma_min**2 of its
scaled copy (:func:`.jacobian.leg_sigma_min`).  A table depends on (L, l, box, k) only; tables are kept
per process (the last TABLES_KEPT).  Units: legs m, poses (Z m, beta rad, lambda rad).
"""
import numpy as np

from ...tolerances import SWEEP_TABLE_NODES, SWEEP_TABLE_SIGMA_MIN, TRACK_TOL_DEFAULT
from ..ups_ps_rps.sweep_table import NODE_POSE, NODE_SIGMA2, NODE_SLOPE, NODE_WIDTH, TABLES_KEPT, ModeTable, _cell_signs
from .jacobian import leg_jacobian, leg_sigma_min


def track_tol(L):
    """The residual bound (m) of :func:`.track.fk_track` for modules L (...) (m): TRACK_TOL_DEFAULT
    times the power of two nearest L."""
    return TRACK_TOL_DEFAULT * 2.0 ** np.round(np.log2(np.asarray(L, float)))


def home_modes(L, l, legs):
    """The working modes of M modules L, l (M,) (m) at legs (M, 3) (m) by the type's compiled
    continuation from home (:func:`._sweep.modes.follow_home`): poses (M, 3) (NaN where not OK),
    sigma_min there (M,) and codes (M,) int8 (OK, SINGULAR_PATH, NO_HOME of
    :mod:`shrm.sweep.evaluator`)."""
    from ._sweep.modes import follow_home

    L, l = (np.ascontiguousarray(np.broadcast_to(np.asarray(a, float), legs.shape[:1])) for a in (L, l))
    M = len(legs)
    poses, sigma, code = np.empty((M, 3)), np.empty(M), np.empty(M, np.int8)
    follow_home(L, l, np.ascontiguousarray(legs, dtype=float), poses, sigma, code)
    return poses, sigma, code


def node_modes(L, l, legs):
    """:func:`home_modes` of M nodes of one module L, l (m) at legs (M, 3) (m), and the smallest
    sigma_min along each path (M,) (NaN where not OK) (:func:`._sweep.modes.node_modes`)."""
    from ._sweep.modes import node_modes as kernel

    M = len(legs)
    poses, sigma, low = np.empty((M, 3)), np.empty(M), np.empty(M)
    kernel(float(L), float(l), np.ascontiguousarray(legs, dtype=float), poses, sigma, low)
    return poses, sigma, low


def mode_table(L, l, lo, hi, *, nodes=SWEEP_TABLE_NODES, sigma_min=SWEEP_TABLE_SIGMA_MIN):
    """The table of working modes of one 3-RPS module L, l (m) over the box lo < hi (3,) (m) of its
    legs, k = ``nodes`` per leg (rules: module docstring).  Returns
    :class:`~shrm.modules.ups_ps_rps.sweep_table.ModeTable`."""
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    k = int(nodes)
    step = (hi - lo) / (k - 1)
    j = np.stack(np.meshgrid(*(np.arange(k),) * 3, indexing="ij"), -1).reshape(-1, 3)
    poses, _, path = node_modes(L, l, lo + j * step)
    data = np.full((k ** 3, NODE_WIDTH), np.nan)
    data[:, NODE_POSE:NODE_POSE + 3] = poses
    fin = np.isfinite(path)
    J = leg_jacobian(float(L), float(l), poses[fin])
    data[fin, NODE_SLOPE:NODE_SLOPE + 9] = 0.5 * np.linalg.inv(J).reshape(-1, 9)
    data[fin, NODE_SIGMA2] = leg_sigma_min(float(L), float(l), poses[fin]) ** 2
    sign = np.zeros(k ** 3)
    sign[fin] = np.sign(np.linalg.det(J))
    return ModeTable(L=float(L), l=float(l), lo=lo, hi=hi, step=step, nodes=k, data=data, path_sigma=path,
                     cell_sign=_cell_signs(poses, path, sign, k, sigma_min))


#: the tables of this process: {(L, l, lo bytes, hi bytes, nodes, sigma_min): ModeTable}
_TABLES = {}


def arm_tables(arm, leg_min, leg_max, *, nodes=SWEEP_TABLE_NODES, sigma_min=SWEEP_TABLE_SIGMA_MIN):
    """One :class:`ModeTable` per module of an arm of 3-RPS modules over its box leg_min, leg_max
    (n, 3) (m); equal modules with equal boxes share one, each built once per process."""
    lo, hi = np.asarray(leg_min, dtype=float), np.asarray(leg_max, dtype=float)
    out = []
    for i, m in enumerate(arm.modules):
        key = (float(m.L), float(m.l), lo[i].tobytes(), hi[i].tobytes(), int(nodes), float(sigma_min))
        if key not in _TABLES:
            if len(_TABLES) >= TABLES_KEPT:
                _TABLES.clear()
            _TABLES[key] = mode_table(m.L, m.l, lo[i], hi[i], nodes=nodes, sigma_min=sigma_min)
        out.append(_TABLES[key])
    return tuple(out)
