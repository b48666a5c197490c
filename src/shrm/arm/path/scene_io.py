"""Files of a :class:`~.clear_path.ScenePath` (``shrm path --scene ... -o path.csv|path.json``).

CSV: the path's file (:mod:`.io`) with the columns :data:`.io.SCENE_COLUMNS` after its own:
``u`` (the curve parameter), ``given`` (1: a requested sample, 0: added by a bisection),
``clearance_m`` (the least clearance at the sample, a lower bound), ``sample_status``,
``interval_lower_bound_m`` and ``interval_status`` of the interval from this sample to the next
(empty on the last row), ``deviation_m`` (follow-the-leader: the largest centre distance from
the curve; else empty); the metadata adds ``method`` and ``margin_m``.  :func:`.io.read_path`
reads such a file back as its ArmPath.

JSON: the path's document (:func:`.io.path_json`) plus ``method``, ``margin_m``, ``ok``, ``u``,
``given``, ``clearance_m``, ``worst_pair``, ``sample_status``, ``intervals`` (per interval
``from``, ``to``, ``lower_bound_m``, ``pair``, ``status``), ``frames`` (per sample, per module
``base_frame`` m_i0 -> m_10 and ``platform_frame`` m_i1 -> m_10, 4 x 4, m, as ``shrm solve
--json``) and, after follow-the-leader, ``follow`` (status, message, per sample ``deviation_m``
and ``tip_error_m``, ``tol_position_m``).
"""
from pathlib import Path

import numpy as np

from .io import _nulls, _num, check_output, path_csv, path_json


def _finite(x):
    return float(x) if np.isfinite(x) else None


def scene_json(sp, arm):
    """The JSON document (a dict) of a ScenePath of ``arm`` (module docstring)."""
    from ..fk import arm_fk_modules

    doc = path_json(sp.path)
    f = arm_fk_modules(arm, sp.path.poses)
    frames = [[{"base_frame": f.base2world[k, i].tolist(), "platform_frame": f.platform2world[k, i].tolist()}
               for i in range(arm.n)] for k in range(sp.path.n_samples)]
    doc.update(method=sp.method, margin_m=sp.margin, ok=sp.ok, u=_nulls(sp.u), given=_nulls(sp.given),
               clearance_m=[_finite(c) for c in sp.clearance], worst_pair=list(sp.worst_pair),
               sample_status=list(sp.sample_status),
               intervals=[{"from": k, "to": k + 1, "lower_bound_m": _finite(b), "pair": p, "status": s}
                          for k, (b, p, s) in enumerate(zip(sp.interval_bound, sp.interval_pair, sp.interval_status))],
               frames=frames)
    if sp.follow is not None:
        r = sp.follow
        doc["follow"] = {"status": r.status, "message": r.message, "deviation_m": _nulls(sp.deviation),
                         "tip_error_m": _nulls(r.tip_error), "tol_position_m": r.tol_position,
                         "max_deviation_m": r.max_deviation}
    return doc


def scene_csv(sp):
    """The CSV text of a ScenePath (module docstring)."""
    from .io import SCENE_COLUMNS

    lines = path_csv(sp.path).splitlines()
    head = next(k for k, line in enumerate(lines) if not line.startswith("#"))
    meta = [f'# method: "{sp.method}"', f"# margin_m: {_num(sp.margin)}"]
    out = lines[:head] + meta + [lines[head] + "," + ",".join(SCENE_COLUMNS)]
    N = sp.path.n_samples
    for k in range(N):
        last = k == N - 1
        extra = [_num(sp.u[k]), str(int(sp.given[k])), _num(sp.clearance[k]), sp.sample_status[k],
                 "" if last else _num(sp.interval_bound[k]), "" if last else sp.interval_status[k],
                 "" if sp.deviation is None else _num(sp.deviation[k])]
        out.append(lines[head + 1 + k] + "," + ",".join(extra))
    return "\n".join(out) + "\n"


def write_scene_path(path, sp, arm):
    """Write a ScenePath of ``arm`` to ``path`` (.csv or .json by its suffix), whole or not at all."""
    from ...io.jsontext import dumps
    from ...viz._output import output_file

    kind = check_output(path)
    text = scene_csv(sp) if kind == "csv" else dumps(scene_json(sp, arm)) + "\n"
    with output_file(path) as tmp:
        with open(tmp, "w", encoding="utf-8", newline="") as f:
            f.write(text)
    return Path(path)
