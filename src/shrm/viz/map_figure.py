"""Pictures of a sweep's map (matplotlib): ``shrm plot-map``.

:func:`plot_map` -- one figure: (a) the OK end positions o_n in the base frame m_10 (m), in 3D,
coloured by a field (:mod:`shrm.sweep.fields`); (b) three slabs through the cloud's median
point, normal to z, x and y, each PLOT_SLAB_FRACTION of the cloud's extent along its normal
thick, the points in it projected onto the slab's plane and coloured by the field; (c)
histograms of the field and of the status codes of every sample.  The title states the
workspace volume at the voxel edge (:func:`shrm.sweep.volume.workspace_volume`).

:func:`plot_volume_convergence` -- the workspace volume of the first N samples of the map
against N, at voxel edges v, 2 v and 4 v.
"""
import numpy as np

from ..sweep.evaluator import STATUS_NAMES
from ..sweep.volume import doubling_sizes, volume_convergence, workspace_volume
from ..tolerances import PLOT_FIELD_SPAN_REL, PLOT_LOG_RATIO, PLOT_RANGE_FLOOR, PLOT_SLAB_FRACTION, PLOT_SPAN_FLOOR
from ._deps import new_figure, require

#: status codes drawn in the status histogram, with -1 (not computed)
STATUS_CODES = (-1,) + tuple(sorted(STATUS_NAMES))
#: slabs of the figure: normal axis, the two axes of its plane (0 x, 1 y, 2 z)
SLABS = ((2, 0, 1), (0, 1, 2), (1, 0, 2))
AXIS = "xyz"
#: the smallest first size of the convergence plot (samples)
CONVERGENCE_FIRST = 1000


def uses_log(values):
    """bool: colour and bin ``values`` on a log scale (all > 0, spanning > PLOT_LOG_RATIO)."""
    lo, hi = float(np.min(values)), float(np.max(values))
    return lo > 0 and hi / lo > PLOT_LOG_RATIO


def slab(positions, normal):
    """The slab of the cloud ``positions`` (k, 3) m normal to axis ``normal`` (0, 1, 2): its
    centre (the median, m), half-thickness (m) and the (k,) bool of the points inside."""
    p = positions[:, normal]
    c = float(np.median(p))
    h = 0.5 * PLOT_SLAB_FRACTION * float(np.ptp(p))
    return c, h, np.abs(p - c) <= h


def _norm(values):
    colors = require("matplotlib.colors")
    lo, hi = field_range(values) if not uses_log(values) else (float(np.min(values)), float(np.max(values)))
    return colors.LogNorm(lo, hi) if uses_log(values) else colors.Normalize(lo, hi)


def _cloud(ax, f, norm):
    p = f.positions
    sc = ax.scatter(p[:, 0], p[:, 1], p[:, 2], c=f.values, norm=norm, cmap="viridis", s=1.0,
                    linewidths=0, depthshade=False, rasterized=True)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    span = np.maximum(np.ptp(p, axis=0), PLOT_SPAN_FLOOR)
    ax.set_box_aspect(tuple(span / span.max()))
    ax.set_title(f"(a) reachable end positions o_n in m_10 ({len(p)} ok samples)", fontsize=9)
    return sc


def _slab_panel(ax, f, norm, normal, u, w):
    c, h, inside = slab(f.positions, normal)
    p = f.positions[inside]
    ax.scatter(p[:, u], p[:, w], c=f.values[inside], norm=norm, cmap="viridis", s=2.0, linewidths=0,
               rasterized=True)
    ax.set_xlabel(f"{AXIS[u]} (m)")
    ax.set_ylabel(f"{AXIS[w]} (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"(b) slab |{AXIS[normal]} - {c:.3f} m| <= {h:.3f} m\n{int(inside.sum())} points", fontsize=8)


def field_range(values):
    """(lo, hi) of a field's histogram: its min and max, or value (1 -/+ PLOT_FIELD_SPAN_REL)
    where they are closer than that (a constant field up to rounding)."""
    lo, hi = float(np.min(values)), float(np.max(values))
    if hi - lo > PLOT_FIELD_SPAN_REL * max(abs(lo), abs(hi)):
        return lo, hi
    c = 0.5 * (lo + hi)
    d = max(PLOT_FIELD_SPAN_REL * abs(c), PLOT_RANGE_FLOOR)
    return c - d, c + d


def _histograms(ax_f, ax_s, f):
    v = f.values
    bins = np.geomspace(v.min(), v.max(), 41) if uses_log(v) else np.linspace(*field_range(v), 41)
    ax_f.hist(v, bins=bins, color="#3b528b")
    if uses_log(v):
        ax_f.set_xscale("log")
    ax_f.set_xlabel(f.text, fontsize=8)
    ax_f.set_ylabel("ok samples (count)")
    ax_f.set_title(f"(c) {f.name} on the ok samples", fontsize=9)
    counts = [int(np.sum(f.status == c)) for c in STATUS_CODES]
    y = np.arange(len(STATUS_CODES))
    ax_s.barh(y, counts, color="#5ec962")
    ax_s.set_yticks(y, [f"{c}: {STATUS_NAMES.get(c, 'not computed')}" for c in STATUS_CODES], fontsize=7)
    ax_s.invert_yaxis()
    ax_s.yaxis.tick_right()
    ax_s.set_xlabel("samples (count)")
    ax_s.set_xscale("symlog", linthresh=1.0)
    ax_s.set_xlim(0, 30 * max(counts))  # room for the numbers
    ax_s.set_title(f"(c) status codes of all {f.status.size} samples", fontsize=9)
    for yi, n in zip(y, counts):
        ax_s.annotate(str(n), (n, yi), xytext=(3, 0), textcoords="offset points", va="center", fontsize=7)


def plot_map(f, *, voxel, title="", figsize=(16.0, 9.0), volume=None):
    """One figure of a map's field (a MapField, :func:`shrm.sweep.fields.map_field`).

    Parameters
    ----------
    f : MapField
        The field on the ok samples.
    voxel : float
        Voxel edge of the workspace volume in the title (m).
    title : str
        First line of the title (the map).
    figsize : tuple of float
        (w, h) in inches.
    volume : WorkspaceVolume, optional
        ``workspace_volume(f.positions, voxel)`` when the caller has it already.

    Returns
    -------
    matplotlib.figure.Figure
        Axes: the 3D cloud, three slabs, the field histogram, the status histogram, the colourbar.
    """
    vol = workspace_volume(f.positions, voxel) if volume is None else volume
    fig = new_figure(figsize=figsize)
    gs = fig.add_gridspec(2, 5, width_ratios=(1.2, 1.2, 1, 1, 1), hspace=0.45, wspace=0.45,
                          left=0.02, right=0.9, top=0.86, bottom=0.09)
    ax3 = fig.add_subplot(gs[:, :2], projection="3d")
    norm = _norm(f.values)
    sc = _cloud(ax3, f, norm)
    cb = fig.colorbar(sc, ax=ax3, shrink=0.6, pad=0.08)
    cb.set_label(f.text)
    for k, (normal, u, w) in enumerate(SLABS):
        _slab_panel(fig.add_subplot(gs[0, 2 + k]), f, norm, normal, u, w)
    _histograms(fig.add_subplot(gs[1, 2:4]), fig.add_subplot(gs[1, 4]), f)
    fig.suptitle(f"{title}\nworkspace volume {vol.volume:.4g} m^3 at voxel {voxel:g} m "
                 f"({vol.count} voxels of the {vol.points} ok end positions); colour: {f.text}",
                 fontsize=11)
    return fig


def convergence_table(f, voxels, n_samples):
    """The workspace volume of the first N samples for N = n_samples / 2^j down to 1000
    (:func:`~shrm.sweep.volume.doubling_sizes`), at each voxel edge: (sizes (K,) int of samples, [VolumeConvergence per voxel])."""
    sizes = doubling_sizes(n_samples, min(CONVERGENCE_FIRST, n_samples))
    ok_before = np.searchsorted(f.index, sizes)  # ok samples among the first N
    return sizes, [volume_convergence(f.positions, v, ok_before) for v in voxels]


def plot_volume_convergence(f, *, voxel, n_samples, title="", figsize=(8.0, 5.5), table=None):
    """The workspace volume of the first N samples against N at voxel edges v, 2 v, 4 v.

    Parameters
    ----------
    f : MapField
        The ok samples of the map (positions, indices).
    voxel : float
        v (m).
    n_samples : int
        The map's samples N (the last size).
    title : str
        First line of the title.
    figsize : tuple of float
        (w, h) in inches.
    table : tuple, optional
        ``convergence_table(f, (v, 2 v, 4 v), n_samples)`` when the caller has it already.

    Returns
    -------
    matplotlib.figure.Figure
    """
    voxels = (voxel, 2 * voxel, 4 * voxel)
    sizes, convs = convergence_table(f, voxels, n_samples) if table is None else table
    fig = new_figure(figsize=figsize)
    ax = fig.add_subplot()
    for v, c in zip(voxels, convs):
        grow = (f", +{100 * (c.volumes[-1] / c.volumes[-2] - 1):.0f} % over the last step"
                if len(c.volumes) > 1 and c.volumes[-2] > 0 else "")
        ax.plot(sizes, c.volumes, "o-", label=f"voxel {v:g} m: {c.volumes[-1]:.4g} m^3{grow}")
    ax.set_xscale("log")
    ax.set_xlabel("first N samples of the map (count)")
    ax.set_ylabel("workspace volume (m^3)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"{title}\nworkspace volume of the first N samples (occupied voxels x voxel^3)", fontsize=10)
    return fig
