"""Tables of working modes: a module's working mode on a regular grid of its legs over the sweep box.

The working mode of a module (:func:`.working_mode.continuation`: the pose reached from
the home pose along the straight leg path) depends on that module's three legs only.  So for
each distinct module (L, l) and its sweep box [leg_min, leg_max] (m, legs r1, r2, r3) a table
holds, at the nodes ``leg_min + j * step`` (j = 0 .. k - 1 per leg, k = SWEEP_TABLE_NODES), the
node's working mode by that continuation -- the definition itself, node by node -- with the
smallest sigma_min met along the node's path, the sign of det J at the node and half the slope
d pose / d legs = J^-1 there (J the 3x3 leg Jacobian, m/m and m/rad).

The evaluator (:mod:`.evaluator`) predicts a sample's pose from the 8 nodes of its cell
(:func:`shrm.modules.ups_ps_rps._kernels.sweep` ``_predict``: the trilinear blend of the corners' poses, each
moved half its slope's way towards the sample, which is exact to third order in the cell size)
and runs Newton from there; the result counts as the working mode only in a *trusted* cell --
the 8 node paths all regular with sigma_min >= SWEEP_TABLE_SIGMA_MIN all the way, the 8 nodes
on one side of the singularity surface (one sign of det J), their angles within pi/2 of each
other -- and only when Newton converges close to the prediction at a pose with sigma_min >=
SWEEP_TABLE_SIGMA_MIN and the cell's sign of det J.  Any other sample is continued from home.

The table depends on (L, l, the box, k) only, not on the samples, so a sample gets the same bits
in any chunk on any worker.  Tables are kept per process (the last TABLES_KEPT), so a worker
builds each once per sweep.  Units: legs m, poses (Z m, beta rad, lambda rad), sigma_min and
det of the leg Jacobian scaled by (1, 1/L, 1/L) (pure numbers, :mod:`..modules.ups_ps_rps.singularity`).
"""
from dataclasses import dataclass

import numpy as np

from .working_mode import continuation
from ...tolerances import SWEEP_TABLE_NODES, SWEEP_TABLE_SIGMA_MIN
from .ik import leg_jacobian
from .singularity import leg_sigma_min

#: the columns of a node's row in ModeTable.data: its pose (3), then half its slope J^-1 / 2
#: (3 x 3, row-major: d pose_a / d r_b at [NODE_SLOPE + 3 a + b]), then sigma_min**2 there
#: (the blend of a cell's corners starts the sample's sigma_min iteration)
NODE_POSE = 0
NODE_SLOPE = 3
NODE_SIGMA2 = 12
NODE_WIDTH = 13
#: the tables a process keeps (one per distinct module and box)
TABLES_KEPT = 64
#: the corners' angles of a trusted cell lie within this of each other (rad; a cell that
#: straddles the wrap at +/- pi is not interpolated)
ANGLE_SPREAD_MAX = 0.5 * np.pi


@dataclass(frozen=True)
class ModeTable:
    """The working modes of one module on a k x k x k grid of its legs.

    L, l : float                 circumradii (m)
    lo, hi : (3,)                the box [leg_min, leg_max] of legs r1, r2, r3 (m)
    step : (3,)                  node spacing (hi - lo) / (k - 1) (m); node j of leg b at lo_b + j step_b
    nodes : int                  k
    data : (k**3, NODE_WIDTH)    per node (C order of the three leg indices): pose, half slope and
                                 sigma_min**2 of the scaled leg Jacobian; NaN where the node's
                                 path fails
    path_sigma : (k**3,)         smallest sigma_min along each node's path (NaN: failed, or no home)
    cell_sign : ((k-1)**3,) int8 per cell (C order of its lower corner): the sign of det J of its
                                 nodes where the cell is trusted, 0 where it is not
    """

    L: float
    l: float
    lo: np.ndarray
    hi: np.ndarray
    step: np.ndarray
    nodes: int
    data: np.ndarray
    path_sigma: np.ndarray
    cell_sign: np.ndarray


def _node_modes(L, l, legs):
    """Working modes (m, 3), path sigma_min (m,) (NaN where the path fails or there is no home
    pose) and the sign of det J (m,) (0 where failed) of one module at node legs (m, 3) (m)."""
    m = len(legs)
    home = legs.mean(-1) > abs(L - l)
    poses, sigma = np.full((m, 3), np.nan), np.full(m, np.nan)
    if home.any():
        p, info = continuation(np.full(home.sum(), L), np.full(home.sum(), l), legs[home], engine="numba",
                               on_failure="flag")
        poses[home] = p
        sigma[home] = np.where(info["failed"], np.nan, info["sigma_min"])
    _, det = leg_sigma_min(L, l, poses, with_det=True)
    return poses, sigma, np.where(np.isfinite(sigma), np.sign(np.nan_to_num(det)), 0.0)


def _corners(a, k):
    """The 8 corner values (8, (k-1)**3, ...) of every cell of a node array a (k**3, ...)."""
    g = a.reshape((k, k, k) + a.shape[1:])
    return np.stack([g[i:i + k - 1, j:j + k - 1, c:c + k - 1].reshape((-1,) + a.shape[1:])
                     for i in (0, 1) for j in (0, 1) for c in (0, 1)])


def _cell_signs(poses, sigma, sign, k, sigma_min):
    """cell_sign ((k-1)**3,) int8 of ModeTable from the nodes' poses, path sigma_min and signs."""
    ok = _corners(np.where(np.isfinite(sigma) & (np.nan_to_num(sigma) >= sigma_min), sign, 0.0), k)
    spread = np.ptp(_corners(np.nan_to_num(poses[:, 1:]), k), axis=0).max(-1)  # failed nodes: ok is 0
    trusted = (ok != 0).all(0) & (ok == ok[0]).all(0) & (spread < ANGLE_SPREAD_MAX)
    return np.where(trusted, ok[0], 0.0).astype(np.int8)


def mode_table(L, l, lo, hi, *, nodes=SWEEP_TABLE_NODES, sigma_min=SWEEP_TABLE_SIGMA_MIN):
    """The table of working modes of one module over a box of its legs (rules: module docstring).

    Parameters
    ----------
    L, l : float
        Circumradii (m), with L in the unit band (:mod:`shrm.modules.ups_ps_rps.scale`).
    lo, hi : array-like, shape (3,)
        The box of legs r1, r2, r3 (m), lo < hi.
    nodes : int
        k >= 2, nodes per leg.
    sigma_min : float
        Smallest path sigma_min (pure number) of a trusted cell's nodes.

    Returns
    -------
    ModeTable
    """
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    k = int(nodes)
    step = (hi - lo) / (k - 1)
    j = np.stack(np.meshgrid(*(np.arange(k),) * 3, indexing="ij"), -1).reshape(-1, 3)
    legs = lo + j * step
    poses, sigma, sign = _node_modes(float(L), float(l), legs)
    data = np.full((k ** 3, NODE_WIDTH), np.nan)
    data[:, NODE_POSE:NODE_POSE + 3] = poses
    J = leg_jacobian(L, l, poses)
    fin = np.isfinite(sigma) & np.isfinite(J).all((-1, -2))
    data[fin, NODE_SLOPE:NODE_SLOPE + 9] = 0.5 * np.linalg.inv(J[fin]).reshape(-1, 9)
    data[fin, NODE_SIGMA2] = leg_sigma_min(L, l, poses[fin]) ** 2
    return ModeTable(L=float(L), l=float(l), lo=lo, hi=hi, step=step, nodes=k, data=data, path_sigma=sigma,
                     cell_sign=_cell_signs(poses, sigma, sign, k, sigma_min))


#: the tables of this process: {(L, l, lo bytes, hi bytes, nodes, sigma_min): ModeTable}
_TABLES = {}


def arm_tables(arm, leg_min, leg_max, *, nodes=SWEEP_TABLE_NODES, sigma_min=SWEEP_TABLE_SIGMA_MIN):
    """One :class:`ModeTable` per module of an arm of 2-UPS/PS+RPS modules (equal modules with
    equal boxes share one), each built once per process.

    Parameters
    ----------
    arm : Arm
    leg_min, leg_max : array-like, shape (n, 3)
        The sweep box of every leg (m).
    nodes, sigma_min
        As in :func:`mode_table`.

    Returns
    -------
    tuple of n ModeTable
    """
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
