"""Pictures of the leg forces along a path: the file ``shrm dynamics -o forces.csv`` writes
(:func:`shrm.dynamics.pathcsv.forces_csv`; docs/dynamics.md "Pictures").

- :func:`read_forces` reads its columns ``t_s`` (s), ``power_W`` (W), every ``m<i>_<leg>_force_N``
  (N, tension positive) and ``m<i>_<leg>_m`` (m);
- :func:`forces_figure` is the plotly figure of ``shrm plot forces.csv -o forces.html``: one
  trace per leg (force against time) on the upper panel, the power on the lower one;
- :func:`force_coloring` is the diverging colour scale of ``shrm view --forces`` (blue
  compression, red tension, grey 0, symmetric about 0).
"""
import csv
import re
from dataclasses import dataclass

import numpy as np

from ..errors import ShrmError
from ._deps import require

#: a leg force column of the forces CSV: module (1-based), leg name
FORCE_COLUMN = re.compile(r"^m(\d+)_(.+)_force_N$")
#: the forces plot's dash of a module's 1st, 2nd, ... leg (each module one colour)
LEG_DASHES = ("solid", "dash", "dot", "dashdot", "longdash", "longdashdot")
#: the diverging colour scale of the leg forces: dark blue (compression) through grey (0 N: a
#: white centre would vanish on the scene's background) to dark red (tension), darker the larger |F|
FORCE_COLORSCALE = ((0.0, "#053061"), (0.25, "#4393c3"), (0.5, "#a8a8a8"), (0.75, "#d6604d"), (1.0, "#67001f"))


@dataclass(frozen=True)
class ForcesTable:
    """A forces CSV: times (N,) s, power (N,) W, legs [(module 1-based, leg name)] in file order,
    forces (N, L) N (tension positive) and lengths (N, L) m of those legs."""
    times: np.ndarray
    power: np.ndarray
    legs: tuple
    forces: np.ndarray
    lengths: np.ndarray

    def per_module(self):
        """The legs' names of every module, in order: [[leg, ...] of module 1, ...]."""
        out = {}
        for i, r in self.legs:
            out.setdefault(i, []).append(r)
        return [out[i] for i in sorted(out)]


def _numbers(body, k, name, path):
    try:
        out = np.array([float(row[k]) for row in body])
    except (IndexError, ValueError):
        raise ShrmError(f"{path}: column {name!r}: a value that is not a number") from None
    if not np.isfinite(out).all():
        raise ShrmError(f"{path}: column {name!r}: every value must be finite")
    return out


def read_forces(path):
    """The :class:`ForcesTable` of a file written by ``shrm dynamics -o``; a ShrmError line for
    a file that cannot be read or lacks its columns (a path file, say)."""
    try:
        with open(path, encoding="utf-8") as f:
            rows = [r for r in csv.reader(ln for ln in f if not ln.startswith("#")) if r]
    except (OSError, UnicodeDecodeError) as e:
        raise ShrmError(f"{path}: cannot read the forces file: {getattr(e, 'strerror', None) or e}") from None
    if len(rows) < 2:
        raise ShrmError(f"{path}: a header row and at least 1 sample expected (shrm dynamics -o writes it)")
    head, body = rows[0], rows[1:]
    legs = tuple((int(m.group(1)), m.group(2)) for m in map(FORCE_COLUMN.match, head) if m)
    need = ["t_s", "power_W"] + [f"m{i}_{r}_m" for i, r in legs]
    missing = [c for c in need if c not in head]
    if not legs or missing:
        what = repr(missing[0]) if legs else "m<i>_<leg>_force_N"
        raise ShrmError(f"{path}: not a forces file of shrm dynamics -o: no column {what}")
    col = {c: _numbers(body, head.index(c), c, path) for c in need}
    t = col["t_s"]
    if not np.all(np.diff(t) > 0):
        raise ShrmError(f"{path}: the times t_s must increase strictly")
    forces = np.stack([_numbers(body, head.index(f"m{i}_{r}_force_N"), f"m{i}_{r}_force_N", path)
                       for i, r in legs], -1)
    lengths = np.stack([col[f"m{i}_{r}_m"] for i, r in legs], -1)
    return ForcesTable(t, col["power_W"], legs, forces, lengths)


def forces_figure(table, title=None):
    """The plotly Figure of a :class:`ForcesTable`: leg forces (N) against t (s) above, one trace
    per leg named ``m<i> <leg>`` in file order, then the power (W) below, on a shared time axis."""
    require("plotly")
    from plotly.subplots import make_subplots

    go = require("plotly.graph_objects")
    fig = make_subplots(rows=2, cols=1, shared_xaxes=True, row_heights=[0.68, 0.32], vertical_spacing=0.06)
    t = table.times.tolist()
    palette = require("plotly.colors").qualitative.Dark24
    for j, (i, r) in enumerate(table.legs):
        dash = LEG_DASHES[[r2 for i2, r2 in table.legs if i2 == i].index(r) % len(LEG_DASHES)]
        fig.add_trace(go.Scatter(x=t, y=table.forces[:, j].tolist(), mode="lines", name=f"m{i} {r}",
                                 line=dict(color=palette[(i - 1) % len(palette)], dash=dash),
                                 legendgroup=f"m{i}", hovertemplate=f"m{i} {r}: %{{y:.6g}} N at t = %{{x:.4g}} s"
                                                                    "<extra></extra>"), row=1, col=1)
    fig.add_trace(go.Scatter(x=t, y=table.power.tolist(), mode="lines", name="power", line=dict(color="black"),
                             hovertemplate="power %{y:.6g} W at t = %{x:.4g} s<extra></extra>"), row=2, col=1)
    fig.update_yaxes(title_text="leg force (N, tension +)", zeroline=True, row=1, col=1)
    fig.update_yaxes(title_text="power (W)", zeroline=True, row=2, col=1)
    fig.update_xaxes(title_text="t (s)", row=2, col=1)
    n = len(table.per_module())
    fig.update_layout(title=dict(text=title or f"leg forces and power along the path ({n} modules, "
                                               f"{len(t)} samples)", x=0.02),
                      hovermode="x unified", template="plotly_white")
    return fig


def write_forces_html(table, path, title=None):
    """Write :func:`forces_figure` as one self-contained HTML file (plotly.js inlined), whole or
    not at all."""
    from ._output import output_file

    text = forces_figure(table, title).to_html(full_html=True, include_plotlyjs=True,
                                               config={"displaylogo": False})
    with output_file(path) as tmp:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)


def force_coloring(forces):
    """The shared colour settings of legs coloured by ``forces`` (any shape, N): the diverging
    scale symmetric about 0 (cmin = -cmax, cmax the largest |force|, at least 1 N)."""
    top = max(float(np.abs(forces).max()), 1.0)
    return dict(colorscale=[list(c) for c in FORCE_COLORSCALE], cmin=-top, cmax=top, cmid=0.0)
