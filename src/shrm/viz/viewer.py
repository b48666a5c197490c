"""The offline interactive viewer: one self-contained HTML file (plotly, all JavaScript inlined).

A rotatable 3D model of the arm in m_10 (m) with hover text on every module's platform centre
o_i (its pose, in its type's coordinates, and leg lengths) and on every leg, and a slider (with play and
pause buttons) over the leg-length path of :func:`shrm.viz.path.working_path`, from the home
lengths (s = 0) to the config's lengths (s = 1) along the working branch.

The page carries two attributes on ``<html>`` for automated checks (tests/test_viz_browser.py):
``data-shrm-errors`` (a JSON list of uncaught errors, rejected promises and console.error
messages, recorded from the first script on) and ``data-shrm-status`` ("drawn" once plotly has
drawn the plot, with the number of WebGL canvases in ``data-shrm-gl-canvases``, the
[name, number of points] of every trace in ``data-shrm-traces``, JSON, and the boxes [left,
top, right, bottom] (CSS px) of the scene, the legend and the controls in ``data-shrm-boxes``).
The URL fragment ``#bare`` hides the legend and the controls (the layout unchanged).

Layout: the legend stands right of the 3D scene and the slider and its buttons below it, in
margins plotly widens to hold them, so at any window size neither covers the arm
(tests/test_viz_layout.py checks it in Chromium).
"""
import html as _html
import json

import numpy as np

from ..errors import ShrmError
from ._checks import GEOMETRY_ADVICE, require_drawable
from ._deps import require
from ._output import output_file
from .geometry import arm_drawing
from .path import working_path
from .style import BASE_COLOR, END_COLOR, GREEK, PLATFORM_COLOR, leg_kinds, leg_style, plate_shape

DIV_ID = "shrm-viewer"

#: first script of the page: record every JavaScript error into <html data-shrm-errors>
ERROR_HOOK = """<script>
(function () {
  var errs = [];
  function rec(msg) {
    errs.push(String(msg));
    document.documentElement.setAttribute("data-shrm-errors", JSON.stringify(errs));
  }
  document.documentElement.setAttribute("data-shrm-errors", "[]");
  window.addEventListener("error", function (e) {
    rec("error: " + e.message + " at " + (e.filename || "?") + ":" + (e.lineno || 0));
  });
  window.addEventListener("unhandledrejection", function (e) {
    rec("unhandled rejection: " + (e.reason && e.reason.stack ? e.reason.stack : e.reason));
  });
  if (/play/.test(window.location.hash)) {
    // "#play" (an automated check): headless Chromium under a virtual time budget runs only 2-4
    // animation-frame callbacks per page, so plotly's frames are driven by timers instead
    window.requestAnimationFrame = function (cb) {
      return setTimeout(function () { cb(performance.now()); }, 16);
    };
    window.cancelAnimationFrame = function (id) { clearTimeout(id); };
  }
  if (/bare/.test(window.location.hash)) {
    // "#bare" (an automated check): the arm alone, legend and controls hidden (not removed:
    // the layout is the same), so that a screenshot shows where the arm is drawn
    var st = document.createElement("style");
    st.textContent = ".legend, .slider-container, .updatemenu-container, .modebar {visibility: hidden !important}";
    document.head.appendChild(st);
  }
  var ce = console.error;
  console.error = function () {
    rec("console.error: " + Array.prototype.join.call(arguments, " "));
    return ce.apply(console, arguments);
  };
})();
</script>"""

#: run by plotly after the plot is drawn ({plot_id} is the div id, __NAMES__ the frame names,
#: __FRAME_MS__ the play button's frame duration); a URL fragment "#frame=K" first moves the
#: slider to path position K (0 = home lengths, or the path's first sample), "#play" plays every
#: frame once (counted in ``data-shrm-played``, the frame shown in ``data-shrm-frame``,
#: ``data-shrm-play="done"`` at the end)
POST_SCRIPT = """
var gd = document.getElementById("{plot_id}");
var names = __NAMES__;
function shrmDone() {
  var n = 0;
  gd.querySelectorAll("canvas").forEach(function (c) {
    var ok = false;
    try { ok = !!(c.getContext("webgl") || c.getContext("experimental-webgl") || c.getContext("webgl2")); } catch (e) {}
    if (ok) { n += 1; }
  });
  document.documentElement.setAttribute("data-shrm-gl-canvases", String(n));
  document.documentElement.setAttribute("data-shrm-traces", JSON.stringify(gd.data.map(function (t) {
    return [t.name || "", t.x ? t.x.length : 0];
  })));
  document.documentElement.setAttribute("data-shrm-boxes", JSON.stringify(shrmBoxes()));
  document.documentElement.setAttribute("data-shrm-status", "drawn");
}
function shrmBoxes() {
  // [left, top, right, bottom] (CSS px) of the 3D scene, the legend and the controls
  var out = {};
  [["scene", "#scene"], ["legend", ".legend"], ["slider", ".slider-container"], ["buttons", ".updatemenu-container"],
   ["modebar", ".modebar"]].forEach(function (kv) {
    var e = gd.querySelector(kv[1]);
    if (e) { var r = e.getBoundingClientRect(); out[kv[0]] = [r.left, r.top, r.right, r.bottom]; }
  });
  return out;
}
var m = /frame=(\\d+)/.exec(window.location.hash);
if (/play/.test(window.location.hash) && names.length > 1) {
  // what the play button does (its frame duration), every frame counted as plotly shows it
  var played = 0;
  gd.on("plotly_animatingframe", function (e) {
    played += 1;
    document.documentElement.setAttribute("data-shrm-played", String(played));
    document.documentElement.setAttribute("data-shrm-frame", String(names.indexOf(e.name)));
  });
  shrmDone();
  Plotly.animate(gd, null, {mode: "immediate", fromcurrent: false, frame: {duration: __FRAME_MS__, redraw: true},
                            transition: {duration: 0}})
    .then(function () { document.documentElement.setAttribute("data-shrm-play", "done"); });
} else if (m && names.length > 1) {
  var k = Math.min(parseInt(m[1], 10), names.length - 1);
  Plotly.animate(gd, [names[k]], {mode: "immediate", frame: {duration: 0, redraw: true},
                                 transition: {duration: 0}})
    .then(function () { return Plotly.relayout(gd, {"sliders[0].active": k}); })
    .then(function () { document.documentElement.setAttribute("data-shrm-frame", String(k)); shrmDone(); });
} else {
  document.documentElement.setAttribute("data-shrm-frame", String(names.length - 1));
  shrmDone();
}
"""


def _polylines(segments):
    """(k, m, 3) polylines -> x, y, z lists with None between polylines (plotly gaps)."""
    xs, ys, zs = [], [], []
    for seg in segments:
        for p in seg:
            xs.append(float(p[0]))
            ys.append(float(p[1]))
            zs.append(float(p[2]))
        xs.append(None)
        ys.append(None)
        zs.append(None)
    return xs, ys, zs


def _module_text(k, module, pose, legs, o):
    parts = [f"<b>module {k + 1}</b>"]
    for name, unit, v in zip(module.pose_names, module.pose_units, pose):
        sym = GREEK.get(name, name)
        parts.append(f"{sym} = {v:.4f} rad ({np.rad2deg(v):.2f}°)" if unit == "rad" else f"{sym} = {v:.4f} {unit}")
    parts.append(f"legs r = ({', '.join(f'{r:.4f}' for r in legs)}) m")
    parts.append(f"o_{k + 1} = ({o[0]:.4f}, {o[1]:.4f}, {o[2]:.4f}) m")
    return "<br>".join(parts)


def _plate_traces(g):
    """The base and platform plates (closed polygons through the actuated legs' joints)."""
    shapes = {plate_shape(len(g.actuated(k))) for k in range(g.n)}
    shape = shapes.pop() if len(shapes) == 1 else "plate"
    traces = []
    for name, joints, color in (("base", g.base_joints, BASE_COLOR), ("platform", g.platform_joints, PLATFORM_COLOR)):
        polys = [np.concatenate([joints[k][g.actuated(k)], joints[k][g.actuated(k)][:1]]) for k in range(g.n)]
        x, y, z = _polylines(polys)
        traces.append(dict(type="scatter3d", mode="lines", name=f"{name} {shape}s", x=x, y=y, z=z,
                           line=dict(color=color, width=4), hoverinfo="skip"))
    return traces


def _leg_trace(g, kind, legs, forces=None, coloring=None):
    """One trace of every leg of joints ``kind`` = (joints, actuated), with hover text; with
    ``forces`` (n, dof) N the actuated legs are coloured by force (``coloring``:
    :func:`.forces_figure.force_coloring`, with the colour bar if it has one)."""
    joints, actuated = kind
    segs, text, vals = [], [], []
    for k in range(g.n):
        act = g.actuated(k)
        for j, leg in enumerate(g.layouts[k]):
            if (leg.joints, leg.actuated) != kind:
                continue
            seg = np.stack([g.base_joints[k][j], g.platform_joints[k][j]])
            segs.append(seg)
            if actuated:
                t = f"module {k + 1}, leg {j + 1} ({joints}): r = {legs[k, act.index(j)]:.4f} m"
                if forces is not None:
                    f = float(forces[k, act.index(j)])
                    t += f", force {f:.6g} N"
                    vals += [f, f, f]
            elif not np.any(leg.base) and not np.any(leg.platform):
                t = f"module {k + 1}, {joints} leg: |O_{k + 1} o_{k + 1}| = {np.linalg.norm(seg[1] - seg[0]):.4f} m"
            else:
                t = f"module {k + 1}, leg {j + 1} ({joints}, passive): length {np.linalg.norm(seg[1] - seg[0]):.4f} m"
            text += [t, t, None]
    x, y, z = _polylines(segs)
    st = leg_style(kind, g.layouts)
    line = dict(color=st["color"], width=7 if actuated else 3, dash=st["dash"])
    if vals:
        line.update(coloring, color=vals, showscale="colorbar" in coloring)
    return dict(type="scatter3d", mode="lines", name=st["label"], x=x, y=y, z=z, text=text,
                hovertemplate="%{text}<extra></extra>", line=line)


def frame_traces(g, arm, legs, poses, forces=None, coloring=None):
    """Plotly Scatter3d trace dicts of one arm state (no batch axes), in a fixed order.

    g : ArmDrawing with n modules; arm : its Arm (the types' pose names); legs (n, dof) m;
    poses (n, dof); forces (n, dof) N or None: the actuated legs coloured by force with
    ``coloring`` (the first actuated trace carries the colour bar).
    """
    n = g.n
    traces = _plate_traces(g)
    kinds = sorted(leg_kinds(g.layouts), key=lambda kd: not kd[1])
    for c, kind in enumerate(kinds):
        col = coloring if c == 0 or coloring is None else {k: v for k, v in coloring.items() if k != "colorbar"}
        traces.append(_leg_trace(g, kind, legs, forces, col))
    o = g.platform_centers
    traces.append(dict(type="scatter3d", mode="markers", name="platform centres o_i (hover: pose, legs)",
                       x=o[:, 0].tolist(), y=o[:, 1].tolist(), z=o[:, 2].tolist(),
                       text=[_module_text(k, arm.modules[k], poses[k], legs[k], o[k]) for k in range(n)],
                       hovertemplate="%{text}<extra></extra>",
                       marker=dict(size=5, color=PLATFORM_COLOR, line=dict(color="black", width=1))))
    e = o[-1]
    traces.append(dict(type="scatter3d", mode="markers", name=f"end point o_{n}", x=[float(e[0])],
                       y=[float(e[1])], z=[float(e[2])],
                       text=[f"o_{n} = ({e[0]:.4f}, {e[1]:.4f}, {e[2]:.4f}) m"],
                       hovertemplate="%{text}<extra></extra>", marker=dict(size=7, color=END_COLOR)))
    return traces


def _states(sol, steps, progress, path):
    """What the slider runs over: (frame names, slider labels, legs (F, n, dof), poses (F, n, dof),
    the slider's current-value prefix and suffix, the play button's frame duration (ms))."""
    if path is not None:
        from .path_layer import check_path_arm, frame_ms, path_frames
        check_path_arm(sol, path)
        idx = path_frames(path)
        t = path.times[idx]
        return ([f"k={k}" for k in idx], [f"{v:.2f}" for v in t], path.legs[idx], path.poses[idx], "path t = ",
                f" s  (of {path.duration:.4g} s, {path.n_samples} samples)", frame_ms(path, idx))
    if isinstance(steps, bool) or int(steps) != steps or steps < 0:
        raise ShrmError(f"--steps must be a non-negative integer, got {steps!r}")
    if steps:
        backward = np.array([m.how != "continuation" for m in sol.modules])
        lp = working_path(sol.arm, sol.legs, sol.poses, backward, steps=int(steps), progress=progress)
        s, legs, poses = lp.s, lp.legs, lp.poses
    else:
        s, legs, poses = np.ones(1), sol.legs[None], sol.poses[None]
    return ([f"s={v:.3f}" for v in s], [f"{v:.2f}" for v in s], legs, poses, "leg path s = ",
            "  (0: home lengths, 1: config legs)", 80.0)


def _animation(names, labels, prefix, suffix, ms):
    """The layout's slider and play/pause buttons over the frames ``names``."""
    anim = dict(mode="immediate", frame=dict(duration=0, redraw=True), transition=dict(duration=0))
    sliders = [dict(
        active=len(names) - 1, x=0.12, len=0.87, y=0.0, yanchor="top", pad=dict(t=10, b=10),
        currentvalue=dict(prefix=prefix, suffix=suffix),
        steps=[dict(method="animate", label=lb, args=[[nm], anim]) for lb, nm in zip(labels, names)])]
    menus = [dict(
        type="buttons", direction="left", x=0.01, y=0.0, xanchor="left", yanchor="top",
        pad=dict(t=30, b=10),
        buttons=[dict(label="▶", method="animate",
                      args=[None, dict(mode="immediate", fromcurrent=False, frame=dict(duration=ms, redraw=True),
                                       transition=dict(duration=0))]),
                 dict(label="❚❚", method="animate", args=[[None], anim])])]
    return sliders, menus


def viewer_figure(sol, *, steps=40, progress=None, layers=(), path=None, forces=None, frame_layer=None):
    """The viewer as a plotly Figure for an :class:`~shrm.solve.ArmSolution`.

    steps : int      leg-path intervals (steps + 1 slider positions); 0 draws the working state
                     only, without a slider
    layers : tuple   extra scatter3d trace dicts in m_10 (m), drawn after the arm's traces and
                     kept through the slider (e.g. a map's cloud, :mod:`.map_layer`); the axes
                     hold their points too
    path : ArmPath   instead of the leg path: the slider and play button run over its samples
                     (at most :data:`.path_layer.PATH_FRAMES_MAX`), its targets drawn as a curve
                     (:mod:`.path_layer`); ``steps`` is then unused
    forces : array   with ``path``: the leg forces (N_samples, n, dof) N at its samples
                     (:func:`.forces_layer.path_forces`): each frame's actuated legs coloured
                     by force, one diverging scale over the whole path, with a colour bar
    frame_layer      a function of the frames' poses (F, n, dof) and names (F,) giving (F lists
                     of trace dicts added to each frame, more fixed layers), e.g. a scene's
                     (:func:`.scene_layer.scene_layer`)
    """
    go = require("plotly.graph_objects")
    cfg = sol.config
    names, labels, legs, poses, prefix, suffix, ms = _states(sol, steps, progress, path)
    if path is not None:
        from .path_layer import target_trace
        layers = (target_trace(path),) + tuple(layers)
    g = arm_drawing(sol.arm, poses)  # batch over path frames
    require_drawable("the arm's joint positions", g.points, GEOMETRY_ADVICE, "m")
    F = len(names)
    fk, coloring = [None] * F, None
    if forces is not None:
        if path is None:
            raise ShrmError("leg colours by force need the path the forces were computed along (--path)")
        if np.shape(forces) != path.legs.shape:
            raise ShrmError(f"leg forces of shape {np.shape(forces)}, the path's legs {path.legs.shape}")
        from .forces_figure import force_coloring
        from .forces_layer import colour_bar
        from .path_layer import path_frames
        fk = np.asarray(forces, float)[path_frames(path)]
        coloring = dict(force_coloring(fk), colorbar=colour_bar())
    frames = [frame_traces(g[f], sol.arm, legs[f], poses[f], fk[f], coloring) for f in range(F)]
    if frame_layer is not None:
        extra, fixed = frame_layer(poses, names)
        frames = [fr + list(ex) for fr, ex in zip(frames, extra)]
        layers = tuple(layers) + tuple(fixed)
    pts = g.points.reshape(-1, 3)
    for t in layers:
        pts = np.concatenate([pts, np.column_stack([t["x"], t["y"], t["z"]]).astype(float)])
    lo, hi = pts.min(0), pts.max(0)
    pad = 0.05 * float((hi - lo).max())
    lo, hi = lo - pad, hi + pad
    span = hi - lo
    ratio = span / span.max()
    zoom = 1.35 if layers and path is None else 1.0  # a cloud around the arm's end needs a camera further away
    scene = dict(
        xaxis=dict(title=dict(text="x (m)"), range=[lo[0], hi[0]], autorange=False),
        yaxis=dict(title=dict(text="y (m)"), range=[lo[1], hi[1]], autorange=False),
        zaxis=dict(title=dict(text="z (m)"), range=[lo[2], hi[2]], autorange=False),
        aspectmode="manual", aspectratio=dict(x=float(ratio[0]), y=float(ratio[1]), z=float(ratio[2])),
        camera=dict(eye=dict(x=1.05 * zoom, y=-1.3 * zoom, z=0.4 * zoom)),
        domain=dict(x=[0.0, 1.0], y=[0.0, 1.0]))
    title = cfg.title or f"{g.n}-module arm"
    layout = dict(title=dict(text=f"{_html.escape(title)}<br><sub>base frame m_10; drag to rotate, "
                                  f"hover for poses and leg lengths</sub>", x=0.02),
                  scene=scene, margin=dict(l=0, r=0, t=70, b=0, autoexpand=True),
                  legend=dict(x=1.0, xanchor="left", y=1.0, yanchor="top"),
                  uirevision="shrm")
    fr = []
    if F > 1:
        layout["sliders"], layout["updatemenus"] = _animation(names, labels, prefix, suffix, ms)
        fr = [go.Frame(name=nm, data=d) for nm, d in zip(names, frames)]
    # a frame updates the arm's traces (the first len(frames[-1])) only: the layers stay
    return go.Figure(data=frames[-1] + list(layers), layout=layout, frames=fr)


def viewer_html(fig):
    """Self-contained HTML text of a viewer figure (plotly.js inlined, no network access)."""
    names = [f.name for f in fig.frames]
    ms = 80.0
    if fig.layout.updatemenus:
        ms = fig.layout.updatemenus[0].buttons[0].args[1]["frame"]["duration"]
    post = POST_SCRIPT.replace("__NAMES__", json.dumps(names)).replace("__FRAME_MS__", json.dumps(float(ms)))
    text = fig.to_html(full_html=True, include_plotlyjs=True, div_id=DIV_ID, post_script=post,
                       auto_play=False, default_height="100vh", default_width="100%",
                       config={"displaylogo": False, "responsive": True})
    if "<head>" not in text:
        raise ShrmError("viewer: unexpected plotly HTML (no <head>); cannot add the error hook")
    title = (fig.layout.title.text or "shrm viewer").split("<br>")[0]
    text = text.replace("<head>", f"<head>\n{ERROR_HOOK}\n<title>{title}</title>", 1)
    text = text.replace("<body>", '<body style="margin:0">', 1)
    return text


def write_viewer(sol, path, *, steps=40, progress=None, layers=(), arm_path=None, forces=None, frame_layer=None):
    """Write the viewer of ``sol`` (with ``layers``, and the animation of ``arm_path``, an
    ArmPath: :func:`viewer_figure`'s ``path``, its legs coloured by ``forces``; ``frame_layer``: its
    per-frame traces) to ``path``
    (HTML), whole or not at all.
    Returns the number of slider positions."""
    fig = viewer_figure(sol, steps=steps, progress=progress, layers=layers, path=arm_path, forces=forces,
                        frame_layer=frame_layer)
    text = viewer_html(fig)
    with output_file(path) as tmp:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
    return max(1, len(fig.frames))
