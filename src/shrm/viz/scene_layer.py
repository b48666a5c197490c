"""A scene and the arm's clearance from it in the viewer (``shrm view CONFIG --scene scene.toml``).

Drawn in the arm's base frame m_10 (m):

- every obstacle of the :class:`~shrm.scene.Scene` as one translucent plotly mesh3d trace
  (a sphere, a capsule, a box, a triangle mesh's own triangles; a half-space as a square patch
  of its plane around the arm);
- each frame's legs (the body's capsules, :class:`~shrm.scene.ArmBody`) coloured by their
  clearance to the obstacles: per leg the least clearance of its capsule over the obstacles
  (m, :func:`shrm.scene.clearances` with no self pairs), one colour scale over all frames with
  the scene's margin marked on its colour bar, and the closest (body, obstacle) pair of points
  drawn as a line;
- along a path, the curve of the end point o_n reached, its hover text giving each drawn
  sample's least clearance and the pair that has it.

The distances are the scene module's own (this module only draws them).
"""
from dataclasses import dataclass

import numpy as np

from ..errors import ShrmError

#: the colour scale's top (m): clearances above it are drawn in its colour (far is far)
CLEARANCE_SCALE_TOP = 0.5
#: half the side of a half-space's square patch, as a multiple of the arm's bounding-box diagonal
HALFSPACE_PATCH = 0.4
#: (latitude, longitude) facets of a drawn sphere or capsule end
SPHERE_FACETS = (12, 20)
OBSTACLE_COLOR = "#8c8c8c"
PAIR_COLOR = "#d7191c"


def _uv_rings(lat, lon, z_shift=0.0):
    """Unit-sphere rings (latitudes ``lat`` rad from +z) as (len(lat), lon, 3) points, each ring
    shifted along z by ``z_shift`` (len(lat),) (a capsule's halves)."""
    ph = np.asarray(lat)[:, None]
    th = np.linspace(0.0, 2 * np.pi, lon, endpoint=False)[None, :]
    pts = np.stack([np.sin(ph) * np.cos(th), np.sin(ph) * np.sin(th), np.cos(ph) + 0 * th], -1)
    pts[..., 2] += np.asarray(z_shift, float)[:, None]
    return pts


def _ring_faces(rings, lon):
    """Triangles (i, j, k) joining consecutive rings of ``lon`` points each."""
    tri = []
    for r in range(rings - 1):
        for c in range(lon):
            a, b = r * lon + c, r * lon + (c + 1) % lon
            tri += [(a, b, a + lon), (b, b + lon, a + lon)]
    return np.array(tri)


def _round_mesh(center, radius, half=0.0, axis=(0.0, 0.0, 1.0)):
    """Vertices (V, 3) and faces (T, 3) of a sphere (``half`` 0) or a capsule of half length
    ``half`` along unit ``axis`` about ``center`` (m_10, m)."""
    nl, lon = SPHERE_FACETS
    lat = np.linspace(0.0, np.pi, nl)
    top = lat <= np.pi / 2
    if half > 0:  # the equator twice: the cylinder between the two halves
        lat = np.concatenate([lat[top], [np.pi / 2, np.pi / 2], lat[~top]])
        shift = np.concatenate([np.full(top.sum() + 1, half), np.full((~top).sum() + 1, -half)]) / radius
    else:
        shift = np.zeros(len(lat))
    pts = _uv_rings(lat, lon, shift).reshape(-1, 3) * radius
    z = np.asarray(axis, float)
    x = np.cross(z, [1.0, 0.0, 0.0] if abs(z[0]) < 0.9 else [0.0, 1.0, 0.0])
    x /= np.linalg.norm(x)
    R = np.column_stack([x, np.cross(z, x), z])
    return pts @ R.T + center, _ring_faces(len(lat), lon)


def _box_mesh(box):
    """Vertices (8, 3) and faces (12, 3) of an oriented box."""
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], float)
    v = (0.5 * corners * box.size) @ np.asarray(box.rotation).T + box.center
    faces = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
             (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]
    return v, np.array(faces)


def _patch_mesh(h, around):
    """A half-space's square patch: centred at the foot of the arm's box centre on its plane,
    half side HALFSPACE_PATCH times the box diagonal; ``around`` = (lo, hi) (3,) m."""
    lo, hi = (np.asarray(a, float) for a in around)
    c = 0.5 * (lo + hi)
    c = c - ((c - h.point) @ h.normal) * h.normal
    s = HALFSPACE_PATCH * float(np.linalg.norm(hi - lo))
    e1 = np.cross(h.normal, [1.0, 0.0, 0.0] if abs(h.normal[0]) < 0.9 else [0.0, 1.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(h.normal, e1)
    v = np.array([c + s * (a * e1 + b * e2) for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1))])
    return v, np.array([(0, 1, 2), (0, 2, 3)])


def obstacle_mesh(o, around):
    """Vertices (V, 3) and faces (T, 3) (m_10, m) of one obstacle (:mod:`shrm.scene.shapes`)."""
    if o.kind == "sphere":
        return _round_mesh(np.asarray(o.center, float), float(o.radius))
    if o.kind == "capsule":
        a, b = np.asarray(o.a, float), np.asarray(o.b, float)
        L = float(np.linalg.norm(b - a))
        return _round_mesh(0.5 * (a + b), float(o.radius), 0.5 * L, (b - a) / L if L > 0 else (0.0, 0.0, 1.0))
    if o.kind == "box":
        return _box_mesh(o)
    if o.kind == "halfspace":
        return _patch_mesh(o, around)
    if o.kind == "mesh":
        return np.asarray(o.vertices, float), np.asarray(o.faces, int)
    raise ShrmError(f"viewer: cannot draw an obstacle of kind {o.kind!r}")


def obstacle_traces(scene, around):
    """One plotly mesh3d trace dict per obstacle of ``scene`` (in its order); ``around`` = (lo,
    hi) (3,) m, the box of the arm (a half-space's patch is drawn around it)."""
    out = []
    for j, o in enumerate(scene.obstacles, start=1):
        v, f = obstacle_mesh(o, around)
        out.append(dict(type="mesh3d", name=f"obstacle {j} ({o.kind})", showlegend=True,
                        x=v[:, 0].tolist(), y=v[:, 1].tolist(), z=v[:, 2].tolist(),
                        i=f[:, 0].tolist(), j=f[:, 1].tolist(), k=f[:, 2].tolist(),
                        color=OBSTACLE_COLOR, opacity=0.2 if o.kind == "halfspace" else 0.45,
                        flatshading=True, hovertext=f"obstacle {j}: {o.kind}", hoverinfo="text"))
    return out


def leg_names(arm):
    """The clearance labels' names of the body's leg segments, in :meth:`ArmBody.segments` order."""
    return [f"module {k + 1} leg {leg.name}" for k, m in enumerate(arm.modules) for leg in m.legs_layout()]


@dataclass(frozen=True)
class BodyClearance:
    """The body's clearance from a scene's obstacles at one pose.

    legs : (S,)        m, each leg capsule's least clearance over the obstacles (+inf: none)
    exact : (S,) bool  that least value computed (else the scene module's bounding-sphere bound)
    minimum : float    m, the least over the body (legs and platform discs)
    worst : str        the label of the pair that has it ('' without obstacles)
    pair : (2, 3)      m_10, m: its closest points, on the body's surface and on the obstacle's
                       (NaN without obstacles)
    """

    legs: np.ndarray
    exact: np.ndarray
    minimum: float
    worst: str
    pair: np.ndarray


def _one_pose(frames, f):
    return type(frames)(frames.base2world[f], frames.platform2world[f])


def body_clearance(body, scene, poses, frames=None):
    """The :class:`BodyClearance` of ``body`` (an ArmBody) at poses (n, dof) (m, rad) from the
    obstacles of ``scene``: :func:`shrm.scene.clearances` without self pairs, the least per leg."""
    from ..scene import clearances

    c = clearances(body, scene, poses, self_collision=False, frames=frames, gradients=False)
    ns = len(leg_names(body.arm))
    legs, exact = np.full(ns, np.inf), np.ones(ns, bool)
    for d, ex, s in zip(c.distance[c.first < ns], c.exact[c.first < ns], c.first[c.first < ns]):
        if d < legs[s]:
            legs[s], exact[s] = d, ex
    pair = np.full((2, 3), np.nan)
    if c.distance.size:
        if frames is None:
            from ..arm.fk import arm_fk_modules
            frames = _one_pose(arm_fk_modules(body.arm, np.asarray(poses, float)[None]), 0)
        k = int(np.argmin(c.distance))
        pair = _witness(body, scene, frames, int(c.first[k]), int(c.second[k]), ns)
    return BodyClearance(legs, exact, c.minimum, c.worst(), pair)


def _witness(body, scene, frames, s, j, ns):
    """The closest points (2, 3) (body surface, obstacle surface) of the pair of body primitive
    ``s`` (a segment below ``ns``, else disc s - ns) and obstacle ``j``, by the scene module's
    golden sections over the primitive."""
    from ..scene.golden import disc_min, segment_min

    o = scene.obstacles[j]
    if o.kind == "mesh":
        return _mesh_witness(body, o, frames, s, ns)

    def fn(x):
        return o.signed_distance(x)[0]
    if s < ns:
        a, b, r, _ = body.segments(frames)
        x, f, _ = segment_min(fn, a[s:s + 1], b[s:s + 1])
        r = float(r[s])
    else:  # a platform's disc
        c, _, e1, e2, R, _ = body.discs(frames)
        d = s - ns
        x, f, _ = disc_min(fn, c[d:d + 1], e1[d:d + 1], e2[d:d + 1], R[d:d + 1])
        r = 0.0
    n = o.signed_distance(x)[1][0]
    return np.stack([x[0] - r * n, x[0] - float(f[0]) * n])


def _mesh_witness(body, mesh, frames, s, ns):
    """As :func:`_witness` for a triangle mesh: the mesh's own closest points (:mod:`shrm.scene.mesh`)."""
    from ..scene.mesh import discs_vs_mesh, segments_vs_mesh

    if s < ns:
        a, b, r, _ = body.segments(frames)
        x, f, _, n, _ = segments_vs_mesh(mesh, a[s:s + 1], b[s:s + 1], np.inf)
        r = float(r[s])
    else:
        c, z, e1, e2, R, _ = body.discs(frames)
        d = slice(s - ns, s - ns + 1)
        x, f, _, n, _ = discs_vs_mesh(mesh, c[d], z[d], e1[d], e2[d], R[d], np.inf)
        r = 0.0
    return np.stack([x[0] - r * n[0], x[0] - float(f[0]) * n[0]])


def clearance_coloring(values, margin):
    """Plotly colour settings (cmin, cmax, colorscale, colorbar) of clearances ``values`` (m): dark
    red below 0, red to orange up to the ``margin`` (marked on the bar), to green at the top
    (the largest finite value, at most CLEARANCE_SCALE_TOP)."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    lo = min(0.0, float(v.min())) if v.size else 0.0
    hi = max(min(float(v.max()) if v.size else CLEARANCE_SCALE_TOP, CLEARANCE_SCALE_TOP), margin)
    hi = hi if hi > lo else lo + CLEARANCE_SCALE_TOP  # (all clearances 0, no margin)
    fm = float(np.clip((margin - lo) / (hi - lo), 0.0, 1.0))
    stops = [(0.0, "#67001f"), (fm, "#f46d43"), (fm + 0.25 * (1.0 - fm), "#fee08b"), (1.0, "#1a9850")]
    scale, last = [], -1.0
    for p, col in stops:
        if p > last:
            scale.append([p, col])
            last = p
    if scale[-1][0] < 1.0:
        scale.append([1.0, stops[-1][1]])
    ticks = [(margin, f"margin {margin:g}"), (hi, f"{hi:.3g}")]
    if fm > 0.12:  # (a tick at the bottom would overwrite the margin's)
        ticks.insert(0, (lo, f"{lo:.3g}"))
    bar = dict(title=dict(text="leg clearance (m)", side="top"), x=0.0, xanchor="left", y=0.12, len=0.22,
               thickness=14, tickvals=[t for t, _ in ticks], ticktext=[t for _, t in ticks])
    return dict(cmin=lo, cmax=hi, colorscale=scale, colorbar=bar)


def _fmt(d, exact=True):
    return "none" if not np.isfinite(d) else (f"{d:.4f} m" if exact else f"> {d:.4f} m (a bound)")


def clearance_traces(body, frames, bc, coloring, label=""):
    """The two scatter3d trace dicts of one frame: the legs coloured by ``bc.legs`` (a
    :class:`BodyClearance`; the first frame's trace with the colour bar) and the closest pair."""
    a, b, _, _ = body.segments(frames)
    names = leg_names(body.arm)
    x, y, z, col, text = [], [], [], [], []
    top = coloring["cmax"]
    for s in range(len(a)):
        d = float(bc.legs[s])
        for p in (a[s], b[s]):
            x.append(float(p[0]))
            y.append(float(p[1]))
            z.append(float(p[2]))
        x.append(None)
        y.append(None)
        z.append(None)
        col += [d if np.isfinite(d) else top] * 3
        t = f"{names[s]}: clearance {_fmt(d, bool(bc.exact[s]))}"
        text += [t, t, None]
    line = dict(coloring, color=col, width=12, showscale=True)
    legs = dict(type="scatter3d", mode="lines", name="leg capsules by clearance", x=x, y=y, z=z, text=text,
                hovertemplate="%{text}<extra></extra>", opacity=0.85, line=line)
    p = bc.pair
    t = f"closest pair {label}: {bc.worst}, clearance {_fmt(bc.minimum)}" if bc.worst else "no obstacles"
    pair = dict(type="scatter3d", mode="lines+markers", name="closest pair (body, obstacle)",
                x=p[:, 0].tolist(), y=p[:, 1].tolist(), z=p[:, 2].tolist(), text=[t, t],
                hovertemplate="%{text}<extra></extra>", line=dict(color=PAIR_COLOR, width=5),
                marker=dict(size=3, color=PAIR_COLOR))
    return [legs, pair]


def tip_trace(ends, clears, labels, coloring):
    """The curve of the end point o_n (F, 3) (m_10, m) over the frames, each point's hover text
    its frame ``labels`` and least clearance (``clears``: F :class:`BodyClearance`)."""
    mins = [c.minimum for c in clears]
    text = [f"{lb}: o_n = ({e[0]:.4f}, {e[1]:.4f}, {e[2]:.4f}) m, least clearance {_fmt(m)} ({c.worst})"
            for lb, e, m, c in zip(labels, ends, mins, clears)]
    col = [m if np.isfinite(m) else coloring["cmax"] for m in mins]
    mk = {k: v for k, v in coloring.items() if k != "colorbar"}
    return dict(type="scatter3d", mode="lines+markers", name=f"curve of o_n followed ({len(ends)} frames)",
                x=ends[:, 0].tolist(), y=ends[:, 1].tolist(), z=ends[:, 2].tolist(), text=text,
                hovertemplate="%{text}<extra></extra>", line=dict(color="#444444", width=3),
                marker=dict(mk, size=3, color=col))


def scene_layer(body, scene):
    """The viewer's ``frame_layer`` of a scene (:func:`shrm.viz.viewer.viewer_figure`): a function
    of the frames' poses (F, n, dof) and names (F,) giving the per-frame traces (F lists: the legs
    by clearance, the closest pair) and the fixed traces (the obstacles, the end-point curve when
    F > 1)."""
    from ..arm.fk import arm_fk_modules

    def layer(poses, names):
        poses = np.asarray(poses, float)
        fr = arm_fk_modules(body.arm, poses)
        one = [_one_pose(fr, f) for f in range(len(poses))]
        clears = [body_clearance(body, scene, poses[f], one[f]) for f in range(len(poses))]
        coloring = clearance_coloring(np.concatenate([c.legs for c in clears]), scene.margin)
        per = [clearance_traces(body, one[f], clears[f], coloring, names[f]) for f in range(len(poses))]
        pts = np.concatenate([np.concatenate(body.segments(o)[:2]) for o in one])
        fixed = obstacle_traces(scene, (pts.min(0), pts.max(0)))
        if len(poses) > 1:
            fixed.append(tip_trace(fr.platform2world[:, -1, :3, 3], clears, names, coloring))
        return per, fixed
    return layer


def draw_scene_mpl(ax, body, scene, poses):
    """Draw ``scene`` on the matplotlib 3D axes ``ax`` of :func:`.arm_figure.plot_arm` (``shrm plot
    --scene``): every obstacle as a translucent wireframe mesh, the closest (body, obstacle)
    pair at poses (n, dof) as a red line, the least clearance written in the corner; the axes
    widened (one scale) to hold the obstacles.  Returns the :class:`BodyClearance`."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    from ..arm.fk import arm_fk_modules
    from .arm_figure import _equal_axes

    frames = _one_pose(arm_fk_modules(body.arm, np.asarray(poses, float)[None]), 0)
    bc = body_clearance(body, scene, poses, frames)
    arm = np.concatenate(body.segments(frames)[:2])
    pts = [arm]
    for o in scene.obstacles:
        v, f = obstacle_mesh(o, (arm.min(0), arm.max(0)))
        ax.add_collection3d(Poly3DCollection(v[f], facecolor=OBSTACLE_COLOR, edgecolor="#555555",
                                             linewidths=0.2, alpha=0.12 if o.kind == "halfspace" else 0.25))
        pts.append(v)
    if np.isfinite(bc.pair).all():
        ax.plot(*bc.pair.T, color=PAIR_COLOR, lw=2.0)
    ax.text2D(0.99, 0.01, f"least clearance {_fmt(bc.minimum)}: {bc.worst} (margin {scene.margin:g} m)",
              transform=ax.transAxes, ha="right", fontsize=7, color=PAIR_COLOR)
    _equal_axes(ax, np.concatenate(pts))
    return bc
