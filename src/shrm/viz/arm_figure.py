"""3D pictures of an arm (matplotlib): the whole arm, and the assembly modes of one module.

Every point is in the arm's base frame m_10 (m), axes equally scaled.  matplotlib is imported
inside the functions (the ``plot`` extra).  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np

from ..errors import ShrmError
from ..tolerances import PLOT_SPAN_FLOOR
from ._checks import GEOMETRY_ADVICE, STATICS_ADVICE, require_drawable, require_finite
from ._deps import new_figure
from .ellipsoid import deflection_ellipsoid, nice_scale
from .geometry import arm_drawing, module_geometry
from .style import (AXIS_COLORS, BASE_COLOR, ELLIPSOID_COLOR, END_COLOR, LOAD_COLOR, PLATFORM_COLOR,
                    leg_kinds, leg_style, plate_label, pose_text)


def _closed(tri):
    """Polygon vertices (k, 3) -> closed polyline (k + 1, 3)."""
    return np.vstack([tri, tri[:1]])


def _draw_geometry(ax, g, *, frames=False, label_frames=True, lw=1.6):
    """Draw an ArmDrawing with n modules (no batch axes) into a 3D axes: per module its base
    and platform plates (the polygons through its actuated legs' joints), every leg of its
    layout (actuated legs wider than passive ones) and the actuated legs' joints."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    n = g.n
    for k in range(n):
        act = g.actuated(k)
        A, B = g.base_joints[k][act], g.platform_joints[k][act]
        for tri, color in ((A, BASE_COLOR), (B, PLATFORM_COLOR)):
            c = _closed(tri)
            ax.plot(c[:, 0], c[:, 1], c[:, 2], color=color, lw=lw)
            ax.add_collection3d(Poly3DCollection([tri], facecolor=color, alpha=0.18, edgecolor="none"))
        for j, leg in enumerate(g.layouts[k]):
            st = leg_style(leg.joints)
            seg = np.stack([g.base_joints[k][j], g.platform_joints[k][j]])
            ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], color=st["color"], ls=st["ls"],
                    lw=lw + 0.6 if leg.actuated else lw - 0.4)
        ax.scatter(*np.vstack([A, B]).T, s=6, color="#333333", depthshade=False)
    if frames:
        size = 0.3 * float(np.linalg.norm(g.base_joints[0][0] - g.base_centers[0]))
        Ts = list(g.base2world) + [g.platform2world[-1]]
        names = [f"$m_{{{k + 1}0}}$" for k in range(n)] + [f"$m_{{{n}1}}$"]
        for idx, (T, name) in enumerate(zip(Ts, names)):
            o = T[:3, 3]
            for a in range(3):
                e = o + size * T[:3, a]
                ax.plot([o[0], e[0]], [o[1], e[1]], [o[2], e[2]], color=AXIS_COLORS[a], lw=1.2)
            if label_frames and (n <= 12 or idx in (0, len(Ts) - 1)):
                ax.text(*(o + 0.25 * size * (T[:3, 0] + T[:3, 1])), name, fontsize=7)


def _legend_handles(layouts, frames=False):
    """Legend entries of the leg kinds of ``layouts`` (first appearance first), the plates and
    the frame axes."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    h = []
    for kind in leg_kinds(layouts):
        st = leg_style(kind, layouts)
        h.append(Line2D([], [], color=st["color"], ls=st["ls"], lw=2.2, label=st["label"]))
    m = sum(g.actuated for g in layouts[0])
    h += [Patch(facecolor=BASE_COLOR, alpha=0.5, edgecolor=BASE_COLOR, label=plate_label("base", "A", m)),
          Patch(facecolor=PLATFORM_COLOR, alpha=0.5, edgecolor=PLATFORM_COLOR, label=plate_label("platform", "B", m))]
    if frames:
        h += [Line2D([], [], color=c, lw=1.2, label=f"frame {a} axis") for c, a in zip(AXIS_COLORS, "xyz")]
    return h


def _equal_axes(ax, points, margin=0.06, labels=True, fontsize=9, nticks=None):
    """Limits around ``points`` (k, 3) with one scale on all three axes, labelled in m."""
    from matplotlib.ticker import MaxNLocator

    lo, hi = points.min(0), points.max(0)
    span = max(float((hi - lo).max()), PLOT_SPAN_FLOOR)
    lo, hi = lo - margin * span, hi + margin * span
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(tuple(hi - lo))
    if labels:
        for setter, name in ((ax.set_xlabel, "x"), (ax.set_ylabel, "y"), (ax.set_zlabel, "z")):
            setter(f"{name} (m)", fontsize=fontsize, labelpad=1)
    ax.tick_params(labelsize=fontsize - 2, pad=0)
    if nticks:
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.set_major_locator(MaxNLocator(nticks))


def plot_arm(sol, *, frames=False, ellipsoid=False, figsize=(7.0, 7.5), elev=18.0, azim=-55.0):
    """The whole arm in its working modes, in m_10 (poses from :func:`shrm.solve_arm`).

    Parameters
    ----------
    sol : ArmSolution
    frames : bool       draw the base frames m_i0 and the terminal frame m_n1
    ellipsoid : bool    add the translational deflection ellipsoid {C_tt f : |f| = |F|} at o_n
                        (:mod:`.ellipsoid`) for the config's load force F (1 N if F = 0), the
                        deformation C W under the load, and the load direction; magnified by a
                        factor stated in the legend
    figsize : (w, h) in inches; elev, azim : view angles (deg)

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.lines import Line2D

    cfg = sol.config
    g = arm_drawing(sol.arm, sol.poses)
    require_drawable("the arm's joint positions", g.points, GEOMETRY_ADVICE, "m")
    if ellipsoid:
        _check_statics(sol)
        fig = new_figure(figsize=(figsize[0] + 4.5, figsize[1]))
        gs = fig.add_gridspec(2, 2, width_ratios=(figsize[0], 4.5), height_ratios=(2.0, 1.0))
        ax = fig.add_subplot(gs[:, 0], projection="3d")
        zoom = fig.add_subplot(gs[0, 1], projection="3d")
    else:
        fig = new_figure(figsize=figsize)
        ax = fig.add_subplot(projection="3d")
    _draw_geometry(ax, g, frames=frames)
    o_n = g.platform_centers[-1]
    ax.scatter(*o_n, s=30, color=END_COLOR, depthshade=False, zorder=5)
    handles = _legend_handles(g.layouts, frames)
    handles.append(Line2D([], [], ls="", marker="o", color=END_COLOR,
                          label=f"o_{g.n} = ({o_n[0]:.3f}, {o_n[1]:.3f}, {o_n[2]:.3f}) m"))
    pts = g.points.reshape(-1, 3)
    if ellipsoid:
        pts, zoom_handles = _draw_ellipsoid(ax, zoom, sol, o_n, pts, elev, azim)
        handles += zoom_handles
    _equal_axes(ax, pts)
    ax.view_init(elev=elev, azim=azim)
    title = cfg.title or f"{g.n}-module arm"
    ax.set_title(f"{title}\nworking modes, base frame m_10", fontsize=10)
    if ellipsoid:
        fig.legend(handles=handles, loc="lower right", bbox_to_anchor=(0.995, 0.02), fontsize=7,
                   framealpha=0.85)
    else:
        ax.legend(handles=handles, loc="upper left", fontsize=7, framealpha=0.85)
    fig.subplots_adjust(left=0.0, right=1.0 if not ellipsoid else 0.97, bottom=0.02, top=0.93, wspace=0.08)
    return fig


def _check_statics(sol):
    """The statics the ellipsoid panel is made of: finite, and the drawn ones drawable."""
    st = sol.statics
    require_finite("the spring stiffness", st.spring_stiffness, STATICS_ADVICE)
    require_finite("the stiffness K", st.stiffness, STATICS_ADVICE)
    require_finite("the compliance C", st.compliance, STATICS_ADVICE)
    require_drawable("the deformation C W", st.deformation, STATICS_ADVICE)


def _draw_ellipsoid(ax, zoom, sol, o_n, pts, elev, azim):
    """Magnified ellipsoid, deformation and load direction at o_n on the arm axes ``ax``, and
    the same at true size around o_n on ``zoom``.  Returns (points for limits, legend handles)."""
    from matplotlib.lines import Line2D

    cfg = sol.config
    extent = float((pts.max(0) - pts.min(0)).max())
    F = np.asarray(cfg.force, float)
    Fn = float(np.linalg.norm(F))
    F_used = Fn if Fn > 0 else 1.0
    ell = deflection_ellipsoid(sol.statics.compliance, F_used)
    require_drawable("the compliance ellipsoid (semi-axes |F| eig C_tt)", ell.semi_axes, STATICS_ADVICE, "m")
    a_max = float(ell.semi_axes.max())
    scale = nice_scale(a_max, 0.12 * extent)
    dp = sol.statics.deformation[:3]
    x, y, z = ell.surface(o_n, scale)
    require_drawable(f"the compliance ellipsoid magnified x{scale:g}", np.stack([x, y, z]), STATICS_ADVICE, "m")
    ax.plot_wireframe(x, y, z, color=ELLIPSOID_COLOR, lw=0.5, alpha=0.7)
    e = o_n + scale * dp
    ax.plot([o_n[0], e[0]], [o_n[1], e[1]], [o_n[2], e[2]], color=END_COLOR, lw=2.4)
    axes_mm = ", ".join(f"{1e3 * a:.3g}" for a in ell.semi_axes[::-1])
    handles = [
        Line2D([], [], color=ELLIPSOID_COLOR, lw=1.0,
               label=f"deflection ellipsoid {{C_tt f : |f| = {F_used:.3g} N}}, x{scale:g} here\n"
                     f"  semi-axes {axes_mm} mm (true size at right)"),
        Line2D([], [], color=END_COLOR, lw=2.4,
               label=f"deformation dp = (C W)[0:3], x{scale:g} here, |dp| = {1e3 * np.linalg.norm(dp):.3g} mm")]
    # true size, relative to o_n
    xz, yz, zz = ell.surface(np.zeros(3), 1.0)
    zoom.plot_wireframe(xz, yz, zz, color=ELLIPSOID_COLOR, lw=0.5, alpha=0.8)
    for k in range(3):
        v = ell.semi_axes[k] * ell.axes[:, k]
        zoom.plot(*np.stack([-v, v]).T, color=ELLIPSOID_COLOR, lw=1.0, ls="-.")
    zoom.plot([0, dp[0]], [0, dp[1]], [0, dp[2]], color=END_COLOR, lw=2.4)
    zoom.scatter(0, 0, 0, s=20, color=END_COLOR, depthshade=False)
    if Fn > 0:
        a = o_n + 0.15 * extent * F / Fn
        ax.plot([o_n[0], a[0]], [o_n[1], a[1]], [o_n[2], a[2]], color=LOAD_COLOR, lw=1.4, ls=":")
        ax.scatter(*a, s=14, marker="v", color=LOAD_COLOR, depthshade=False)
        az = a_max * F / Fn
        zoom.plot([0, az[0]], [0, az[1]], [0, az[2]], color=LOAD_COLOR, lw=1.4, ls=":")
        zoom.scatter(*az, s=14, marker="v", color=LOAD_COLOR, depthshade=False)
        handles.append(Line2D([], [], color=LOAD_COLOR, lw=1.4, ls=":",
                              label=f"load direction, F = [{', '.join(f'{f:g}' for f in F)}] N"))
    zp = np.vstack([np.stack([xz.ravel(), yz.ravel(), zz.ravel()], -1), dp[None]])
    r = float(np.abs(zp).max())
    _equal_axes(zoom, np.array([[-r, -r, -r], [r, r, r]]), fontsize=8, labels=False, nticks=4)
    n = len(sol.arm.modules)
    for setter, name in ((zoom.set_xlabel, "x"), (zoom.set_ylabel, "y"), (zoom.set_zlabel, "z")):
        setter(f"{name} - {name}(o_{n}) (m)", fontsize=8, labelpad=6)
    zoom.set_title(f"at o_{n}, true size: ellipsoid (principal axes dash-dot),\n"
                   f"deformation dp (magenta), load direction (dotted)", fontsize=8)
    zoom.view_init(elev=elev, azim=azim)  # the arm panel's view, so directions compare
    pts = np.vstack([pts, np.stack([x.ravel(), y.ravel(), z.ravel()], -1)])
    return pts, handles


def plot_modes(sol, module, *, cols=4, cell=(3.0, 3.4), frames=False, elev=18.0, azim=-55.0):
    """Every real assembly mode of one module, side by side, each in the module's base frame m_i0.

    Parameters
    ----------
    sol : ArmSolution
    module : int        1-based module number
    cols : int          small multiples per row
    cell : (w, h)       inches per small multiple
    frames : bool       draw m_i0 and m_i1

    Returns
    -------
    matplotlib.figure.Figure
    """
    n = len(sol.arm.modules)
    if isinstance(module, bool) or int(module) != module or not 1 <= module <= n:
        raise ShrmError(f"--modes: module {module} out of range (the arm has modules 1..{n})")
    ms = sol.modules[module - 1]
    mt = sol.arm.modules[module - 1]
    modes = ms.modes
    m = len(modes)
    cols = max(1, min(cols, m))
    rows = -(-m // cols)
    g = module_geometry(mt, modes)
    require_drawable(f"the joint positions of module {module}'s modes", g.points, GEOMETRY_ADVICE, "m")
    fig = new_figure(figsize=(cell[0] * cols, cell[1] * rows + 0.9))
    pts = g.points.reshape(-1, 3)
    for k in range(m):
        ax = fig.add_subplot(rows, cols, k + 1, projection="3d")
        _draw_geometry(ax, g[k], frames=frames, lw=1.2)
        _equal_axes(ax, pts, fontsize=7, nticks=4)
        ax.view_init(elev=elev, azim=azim)
        mark = "  (working)" if k == ms.working_index else ""
        ax.set_title(f"#{k}{mark}\n{pose_text(mt, modes[k])}", fontsize=8, color="#b2182b" if mark else "black")
    sizes = ", ".join(f"{key} = {v:g} {unit}" for (key, unit), v in zip(mt.config_keys, mt.to_table().values()))
    fig.suptitle(f"Module {module}: {m} real assembly modes  ({sizes}, "
                 f"legs = {', '.join(f'{r:g}' for r in sol.legs[module - 1])} m), each in the module's base frame "
                 f"m_{module}0", fontsize=10)
    fig.legend(handles=_legend_handles(g.layouts, frames), loc="lower center", ncol=5, fontsize=7, frameon=False)
    fig.subplots_adjust(left=0.0, right=0.98, bottom=0.06, top=0.88, wspace=0.05, hspace=0.25)
    return fig
