"""The workspace volume of a point cloud: the voxels it occupies (numpy only).

The voxels are the cubes [i v, (i + 1) v) x [j v, (j + 1) v) x [k v, (k + 1) v) of edge v (m)
of a grid anchored at the origin of the frame the points are given in (for a sweep: the OK end
positions o_n in the arm's base frame m_10, docs/maps.md); a point lies in the voxel
floor(p / v).  The volume is the number of occupied voxels times v^3 (m^3): an estimate from
above of the volume of the cloud's hull at resolution v, from below of the reachable set while
the samples are too few to fill every voxel it touches.  :func:`volume_convergence` shows which
of the two: the volume of the first N_k points as N_k grows.
"""
from dataclasses import dataclass

import numpy as np

from ..argcheck import as_array
from ..errors import ShrmError
from ..tolerances import VOXEL_INDEX_MAX, VOXEL_MAX


@dataclass(frozen=True)
class WorkspaceVolume:
    """Occupied voxels of a point cloud.

    count : int       occupied voxels
    voxel : float     voxel edge (m)
    volume : float    count * voxel^3 (m^3)
    points : int      points counted
    """

    count: int
    voxel: float
    volume: float
    points: int


@dataclass(frozen=True)
class VolumeConvergence:
    """The workspace volume of the first N_k points of a cloud, N_k non-decreasing.

    sizes : (K,) int        N_k, points counted
    counts : (K,) int       occupied voxels of the first N_k points (non-decreasing)
    volumes : (K,) float    counts * voxel^3 (m^3)
    voxel : float           voxel edge (m)
    """

    sizes: np.ndarray
    counts: np.ndarray
    volumes: np.ndarray
    voxel: float


def _voxel(voxel, where):
    v = as_array(voxel, "voxel", where, positive=True)
    if v.ndim != 0:
        raise ShrmError(f"{where}: voxel must be one number (m), got shape {v.shape}")
    if not float(v) <= VOXEL_MAX:
        raise ShrmError(f"{where}: voxel {float(v):g} m is too large (at most {VOXEL_MAX:g} m: its cube must be "
                        "a finite volume)")
    return float(v)


def _first_indices(points, voxel, where):
    """(V,) sorted index of the first point in each occupied voxel, points (k, 3) m."""
    p = as_array(points, "points", where, tail=(3,))
    if p.ndim != 2:
        raise ShrmError(f"{where}: points must have shape (k, 3), got {p.shape}")
    v = _voxel(voxel, where)
    with np.errstate(over="ignore"):
        q = np.floor(p / v)
    if q.size and not np.max(np.abs(q)) < VOXEL_INDEX_MAX:
        raise ShrmError(f"{where}: voxel {v!r} m is too small for points as far as "
                        f"{float(np.max(np.abs(p))):.3g} m from the origin (more than 2^52 voxels)")
    if not len(q):
        return np.zeros(0, np.int64), v
    _, first = np.unique(q.astype(np.int64), axis=0, return_index=True)
    return np.sort(first), v


def workspace_volume(points, voxel):
    """Voxels occupied by ``points`` and their volume.

    Parameters
    ----------
    points : array-like, shape (k, 3)
        Points (m) in one frame (a sweep: the OK end positions o_n in m_10); finite.
    voxel : float
        Voxel edge (m), finite, > 0; the grid is anchored at that frame's origin.

    Returns
    -------
    WorkspaceVolume
        count (occupied voxels), voxel (m), volume = count voxel^3 (m^3), points (k).
    """
    first, v = _first_indices(points, voxel, "workspace_volume")
    n = int(np.shape(points)[0])
    return WorkspaceVolume(count=int(len(first)), voxel=v, volume=len(first) * v**3, points=n)


def volume_convergence(points, voxel, sizes):
    """The workspace volume of the first N_k rows of ``points``, for each N_k of ``sizes``.

    Parameters
    ----------
    points : array-like, shape (k, 3)
        Points (m) in one frame, in sample order; finite.
    voxel : float
        Voxel edge (m), finite, > 0.
    sizes : array-like of int, shape (K,)
        N_k, non-decreasing, each in 0..k.

    Returns
    -------
    VolumeConvergence
        sizes, counts (non-decreasing: a prefix occupies a subset of the voxels), volumes (m^3),
        voxel (m).
    """
    where = "volume_convergence"
    first, v = _first_indices(points, voxel, where)
    k = int(np.shape(points)[0])
    s = np.asarray(sizes)
    if s.ndim != 1 or s.dtype.kind not in "iu":
        raise ShrmError(f"{where}: sizes must be a 1-D array of integers, got {s.dtype} of shape {s.shape}")
    if s.size and (s.min() < 0 or s.max() > k):
        raise ShrmError(f"{where}: sizes must lie in 0..{k} (the points given), got {int(s.min())}..{int(s.max())}")
    if np.any(np.diff(s) < 0):
        raise ShrmError(f"{where}: sizes must be non-decreasing")
    counts = np.searchsorted(first, s, side="left").astype(np.int64)  # voxels first met before N_k
    return VolumeConvergence(sizes=s.astype(np.int64), counts=counts, volumes=counts * v**3, voxel=v)


def doubling_sizes(n, smallest=1000):
    """N_k = n // 2^j for j = J, ..., 1, 0: each twice the one before (to rounding), ending at n,
    the first the smallest one >= ``smallest`` (just n when n < 2 smallest).

    Parameters
    ----------
    n : int
        The largest size (> 0).
    smallest : int
        The least first size (> 0).

    Returns
    -------
    ndarray of int, shape (K,)
        Increasing sizes.
    """
    if n < 1 or smallest < 1:
        raise ShrmError(f"doubling_sizes: n and smallest must be positive, got {n}, {smallest}")
    out = [int(n)]
    while out[-1] // 2 >= smallest:
        out.append(out[-1] // 2)
    return np.array(out[::-1], np.int64)


__all__ = ["WorkspaceVolume", "VolumeConvergence", "workspace_volume", "volume_convergence", "doubling_sizes"]
