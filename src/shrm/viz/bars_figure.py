"""Bar charts of the statics (matplotlib): the paper's Tables III-IV as a picture.

Per module: the actuated legs' forces F_r and the constraint forces F_p (N, tension positive,
signs as in :mod:`shrm.conventions`), and the spring deformations dr and dd (m), from the arm's
statics under the config's load at o_n; the springs and their names are the module type's
(:attr:`~shrm.modules.base.ModuleType.spring_labels`; an arm of several types is labelled by
its first module's).
"""
import numpy as np

from ._checks import STATICS_ADVICE, require_drawable, require_finite
from ._deps import new_figure
from ..tolerances import PLOT_RANGE_FLOOR

BAR_COLORS = ("#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02")


def panels(module):
    """(title, slice of the six springs, bar labels, y label, source field) of the four panels
    for a module type: its dof actuated legs, then its 6 - dof constraint springs."""
    dof, lab = module.dof, module.spring_labels
    joints = {g.name: g.joints for g in module.legs_layout()}
    legs = tuple(f"F_{nm} ({joints[nm]})" if nm in joints else f"F_{nm}" for nm in module.leg_names)
    cons = tuple(f"F_p{c + 1} ({lab[dof + c]})" for c in range(6 - dof))
    return (("active leg forces (tension +), cf. Table III", slice(0, dof), legs, "force (N)", "forces"),
            ("constraint forces, cf. Table III", slice(dof, 6), cons, "force (N)", "forces"),
            ("axial leg deformations, cf. Table IV", slice(0, dof), tuple(f"dr_{j + 1}" for j in range(dof)),
             "deformation (m)", "deflections"),
            ("constraint-leg bending deflections, cf. Table IV", slice(dof, 6),
             tuple(f"dd_{c + 1} ({lab[dof + c]})" for c in range(6 - dof)), "deflection (m)", "deflections"))


def plot_bars(sol, *, figsize=None):
    """Per-module forces and deformations of an :class:`~shrm.solve.ArmSolution`: four panels,
    2 x 2 (up to 12 modules) or stacked (more modules); figsize (w, h) in inches overrides.

    Returns
    -------
    matplotlib.figure.Figure
    """
    cfg, st = sol.config, sol.statics
    require_finite("the spring stiffness", st.spring_stiffness, STATICS_ADVICE)
    require_drawable("the spring forces", st.forces, STATICS_ADVICE, "N")
    require_drawable("the spring deflections", st.deflections, STATICS_ADVICE, "m")
    n = cfg.n
    wide = n > 12  # one panel per row, so that many modules still fit
    if figsize is None:
        figsize = (min(16.0, max(8.0, 4.0 + 0.25 * n)), 11.0) if wide else (8.0, 7.0)
    fig = new_figure(figsize=figsize)
    axes = fig.subplots(4, 1) if wide else fig.subplots(2, 2)
    x = np.arange(1, n + 1)
    for ax, (title, sl, labels, ylabel, field) in zip(axes.ravel(), panels(sol.arm.modules[0])):
        vals = getattr(st, field)[:, sl]
        m = vals.shape[1]
        w = 0.8 / max(m, 1)
        for j in range(m):
            ax.bar(x + (j - (m - 1) / 2) * w, vals[:, j], width=w, color=BAR_COLORS[j % len(BAR_COLORS)],
                   label=labels[j])
        ax.axhline(0.0, color="black", lw=0.6)
        lo, hi = min(0.0, float(vals.min())), max(0.0, float(vals.max()))
        ax.set_ylim(lo - 0.05 * (hi - lo), hi + 0.3 * (hi - lo) + PLOT_RANGE_FLOOR)  # headroom for the legend
        ax.set_title(title, fontsize=9)
        ax.set_ylabel(ylabel, fontsize=8)
        ax.set_xlabel("module i", fontsize=8)
        step = max(1, n // 20)
        ax.set_xticks(x[::step])
        ax.tick_params(labelsize=7)
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-2, 3), useMathText=True)
        ax.yaxis.get_offset_text().set_fontsize(7)
        ax.legend(fontsize=7, ncol=3, loc="upper center", framealpha=0.8, columnspacing=0.8,
                  handlelength=1.2, handletextpad=0.4)
        ax.grid(axis="y", lw=0.3, alpha=0.6)
    F = ", ".join(f"{v:g}" for v in cfg.force)
    T = ", ".join(f"{v:g}" for v in cfg.torque)
    fig.suptitle(f"{cfg.title or f'{n}-module arm'}\nstatics under F = [{F}] N, T = [{T}] N m at o_{n} "
                 f"(base frame m_10)", fontsize=10)
    if wide:
        fig.subplots_adjust(left=0.07, right=0.98, bottom=0.05, top=0.91, hspace=0.5)
    else:
        fig.subplots_adjust(left=0.08, right=0.98, bottom=0.07, top=0.88, wspace=0.25, hspace=0.4)
    return fig
