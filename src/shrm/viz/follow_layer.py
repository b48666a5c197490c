"""A follow-the-leader result in the viewer (``shrm view CONFIG --follow result.json``).

The result is the JSON document of ``shrm follow --json`` / ``-o`` (:func:`shrm.arm.follow.cli.
follow_json`): the leader curve (its vertices, m_10, m, from the base origin), and per followed
step the platform centres o_1 .. o_n (m_10, m).  The viewer draws, as fixed layers over the arm:
the curve, the curve the tip traced (o_n at every step) and the platform centres of the last
step followed, each on the curve within the result's tolerance (docs/redundancy.md,
"Follow-the-leader").
"""
import json

import numpy as np

from ..errors import ShrmError
from .style import END_COLOR, PLATFORM_COLOR


def read_follow(path):
    """(curve (N, 3), centres (K, n, 3), status, max deviation (m), tolerance (m)) of a follow
    result file; a ShrmError of one line for a file that is not one."""
    try:
        with open(path) as f:
            doc = json.load(f)
    except FileNotFoundError:
        raise ShrmError(f"{path}: no such follow result (the JSON of shrm follow -o)") from None
    except (OSError, UnicodeDecodeError, ValueError) as e:
        raise ShrmError(f"{path}: not a follow result: {type(e).__name__}") from None
    try:
        curve = np.array(doc["curve"], float)
        centres = np.array([st["centres"] for st in doc["steps"]], float)
        status, dev, tol = str(doc["status"]), float(doc["max_deviation"]), float(doc["tol_position"])
    except (KeyError, TypeError, ValueError):
        raise ShrmError(f"{path}: not a follow result (expected the JSON of shrm follow -o: curve, steps with "
                        "centres)") from None
    if curve.ndim != 2 or curve.shape[1:] != (3,) or len(curve) < 2 or not np.all(np.isfinite(curve)):
        raise ShrmError(f"{path}: the curve must be finite points (N >= 2, 3) in m, got shape {curve.shape}")
    if len(centres) and (centres.ndim != 3 or centres.shape[2] != 3 or not np.all(np.isfinite(centres))):
        raise ShrmError(f"{path}: every step's centres must be finite points (n, 3) in m")
    return curve, (centres if len(centres) else np.zeros((0, 0, 3))), status, dev, tol


def check_follow_arm(sol, centres, path):
    """ShrmError unless the result's steps have one centre per module of the config's arm."""
    if len(centres) and centres.shape[1] != sol.arm.n:
        raise ShrmError(f"{path}: the follow result has {centres.shape[1]} modules per step, the config's arm "
                        f"{sol.arm.n}")


def _trace(points, name, mode, **style):
    p = np.asarray(points, float).reshape(-1, 3)
    return dict(type="scatter3d", mode=mode, name=name, x=p[:, 0].tolist(), y=p[:, 1].tolist(),
                z=p[:, 2].tolist(), **style)


def follow_traces(curve, centres, status="ok", max_deviation=0.0, tol=0.0):
    """The plotly scatter3d trace dicts (m, m_10) of a follow result: the leader curve (its
    vertices), the tip's trace (o_n at each step) and the last step's platform centres."""
    out = [_trace(curve, f"leader curve ({status}; max centre deviation {max_deviation:.2e} m, tolerance "
                         f"{tol:.2e} m)", "lines", hoverinfo="skip", line=dict(color=END_COLOR, width=4))]
    if len(centres):
        out.append(_trace(centres[:, -1], f"tip o_n traced ({len(centres)} steps)", "lines+markers",
                          line=dict(color=END_COLOR, width=2, dash="dot"), marker=dict(size=2, color=END_COLOR)))
        out.append(_trace(centres[-1], f"followed platform centres o_i (step {len(centres) - 1})", "markers",
                          marker=dict(size=4, color=PLATFORM_COLOR, symbol="diamond")))
    return out


def draw_follow_mpl(ax, curve, centres, status="ok", max_deviation=0.0, tol=0.0):
    """The follow result on a matplotlib 3D axes (``shrm plot --follow``): the same three layers
    as :func:`follow_traces` (m, m_10), labelled for the legend."""
    c = np.asarray(curve, float)
    ax.plot(c[:, 0], c[:, 1], c[:, 2], color=END_COLOR, lw=2.0,
            label=f"leader curve ({status}; max deviation {max_deviation:.1e} m, tolerance {tol:.1e} m)")
    if len(centres):
        t = centres[:, -1]
        ax.plot(t[:, 0], t[:, 1], t[:, 2], color=END_COLOR, lw=1.0, ls=":", marker=".", ms=2,
                label=f"tip o_n traced ({len(centres)} steps)")
        o = centres[-1]
        ax.scatter(o[:, 0], o[:, 1], o[:, 2], color=PLATFORM_COLOR, marker="D", s=12,
                   label=f"followed platform centres o_i (step {len(centres) - 1})")
