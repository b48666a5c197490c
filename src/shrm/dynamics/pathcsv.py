"""A timed leg path for the dynamics from a CSV file, and the leg forces along it as CSV or
JSON (``shrm dynamics``, docs/dynamics.md "Command line").

The path CSV: lines starting with ``#`` are skipped, then a header row and one row per sample.
Columns read (others are ignored, so ``shrm path -o path.csv`` output is read as it is):

- ``t_s`` -- the sample's time (s), strictly increasing, at least 2 samples;
- ``m<i>_<leg>_m`` -- module i's leg lengths (m), i = 1..n, <leg> its type's ``leg_names``;
- optional, all or none: ``m<i>_<pose>_<unit>`` (``m<i>_<pose>`` for a pure number) -- module
  i's pose coordinates (its type's ``pose_names`` and ``pose_units``): the working modes along
  the path.  Without them each sample's modules are in the mode the type's continuation
  reaches from its home pose.

Leg rates and accelerations are those of the cubic spline through the samples (scipy's
``CubicSpline``, not-a-knot ends): rates continuous, accelerations piecewise linear.
"""
import csv
import io

import numpy as np

from ..errors import ShrmError

#: the most samples of a path file (each one a row of the recursion)
SAMPLES_MAX = 1_000_000


def _pose_col(i, name, unit):
    return f"m{i}_{name}_{unit}" if unit != "1" else f"m{i}_{name}"


def _rows(text, path):
    lines = [ln for ln in text.splitlines() if not ln.startswith("#")]
    rows = [r for r in csv.reader(lines) if r]
    if len(rows) < 3:
        raise ShrmError(f"{path}: a header row and at least 2 samples expected, got {max(len(rows) - 1, 0)} samples")
    if len(rows) - 1 > SAMPLES_MAX:
        raise ShrmError(f"{path}: at most {SAMPLES_MAX} samples, got {len(rows) - 1}")
    return rows[0], rows[1:]


def _column(head, body, name, path):
    k = head.index(name)
    out = np.empty(len(body))
    for j, row in enumerate(body):
        try:
            out[j] = float(row[k])
        except (IndexError, ValueError):
            got = row[k] if k < len(row) else "nothing"
            raise ShrmError(f"{path}: sample {j + 1}, column {name!r}: expected a number, got {got!r}") from None
    if not np.isfinite(out).all():
        raise ShrmError(f"{path}: column {name!r}: every value must be finite")
    return out


def read_leg_path(path, modules):
    """(times (N,) s, legs (N, n, D) m, poses (N, n, D) or None) of a path CSV file for
    ``modules`` (the arm's module objects; the module docstring's columns); D the largest dof,
    NaN beyond a module's own (an arm mixing dofs)."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except (OSError, UnicodeDecodeError) as e:
        raise ShrmError(f"{path}: cannot read the path file: {getattr(e, 'strerror', None) or e}") from None
    head, body = _rows(text, path)
    need = ["t_s"] + [f"m{i}_{r}_m" for i, m in enumerate(modules, 1) for r in m.leg_names[:m.dof]]
    missing = [c for c in need if c not in head]
    if missing:
        raise ShrmError(f"{path}: no column {missing[0]!r} (needed: t_s and m<i>_<leg>_m of every module)")
    t = _column(head, body, "t_s", path)
    if not np.all(np.diff(t) > 0):
        raise ShrmError(f"{path}: the times t_s must increase strictly")
    legs = _per_leg(np.stack([_column(head, body, c, path) for c in need[1:]], -1), modules)
    if not (legs[:, _mask(modules)] > 0).all():
        raise ShrmError(f"{path}: every leg length must be positive (m)")
    pose = [_pose_col(i, p, u) for i, m in enumerate(modules, 1) for p, u in zip(m.pose_names, m.pose_units)]
    given = [c in head for c in pose]
    if any(given) and not all(given):
        raise ShrmError(f"{path}: pose columns for some modules but not {pose[given.index(False)]!r}: all or none")
    poses = _per_leg(np.stack([_column(head, body, c, path) for c in pose], -1), modules) if all(given) else None
    return t, legs, poses


def _mask(modules):
    """(n, D) bool: True on module k's first dof_k columns (D the largest dof)."""
    return np.arange(max(m.dof for m in modules))[None, :] < np.array([m.dof for m in modules])[:, None]


def _per_leg(flat, modules):
    """The columns (N, sum dof_k) of the modules in order as a per-leg array (N, n, D), NaN
    beyond each module's dof (the layout of an arm mixing dofs, :mod:`shrm.arm.model`)."""
    mask = _mask(modules)
    out = np.full((len(flat),) + mask.shape, np.nan)
    out[:, mask] = flat
    return out


def leg_motion(times, legs):
    """Leg rates (m/s) and accelerations (m/s^2) (N, n, D) of the cubic spline through the
    samples (the module docstring); NaN where the legs are NaN in every sample (the padding of
    an arm mixing dofs)."""
    from scipy.interpolate import CubicSpline

    legs = np.asarray(legs, float)
    own = np.isfinite(legs).all(0)
    s = CubicSpline(times, legs[:, own], axis=0, bc_type="not-a-knot" if len(times) > 2 else "natural")
    rates, accels = np.full(legs.shape, np.nan), np.full(legs.shape, np.nan)
    rates[:, own], accels[:, own] = s(times, 1), s(times, 2)
    return rates, accels


def force_columns(modules):
    """The forces CSV's column names (:func:`forces_csv`)."""
    cols = ["sample", "t_s", "power_W"]
    for i, m in enumerate(modules, 1):
        for r in m.leg_names[:m.dof]:
            cols += [f"m{i}_{r}_m", f"m{i}_{r}_rate_mps", f"m{i}_{r}_accel_mps2", f"m{i}_{r}_force_N",
                     f"m{i}_{r}_gravity_N", f"m{i}_{r}_inertia_N", f"m{i}_{r}_load_N"]
        cols += [f"m{i}_{c}_constraint" for c in m.spring_names[m.dof:]]
    return cols


def forces_csv(modules, times, legs, rates, accels, res):
    """The CSV text of the forces along a path (:class:`.inverse.InverseDynamics` ``res``):
    per sample its time, power, and per leg its length, rate, acceleration, force and the
    force's gravity, inertia and load parts (N, tension positive); each module's constraint
    forces (its type's ``spring_names[dof:]``, N or N m as in the statics)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(force_columns(modules))
    g, q, ld = res.part("gravity"), res.part("inertia"), res.part("load")
    for k in range(len(times)):
        row = [k, repr(float(times[k])), repr(float(res.power[k]))]
        for i, m in enumerate(modules):
            for j in range(m.dof):
                row += [repr(float(x[k, i, j])) for x in (legs, rates, accels, res.leg_forces, g, q, ld)]
            row += [repr(float(x)) for x in res.constraint_forces[k, i, :6 - m.dof]]
        w.writerow(row)
    return buf.getvalue()


def forces_json(modules, times, legs, rates, accels, res):
    """The forces along a path as plain data (the JSON of ``shrm dynamics --json``): per sample
    and module a list of its own legs' values (dof_k of them: an arm mixing dofs gives lists of
    the modules' own lengths, no padding) and of its constraint forces (6 - dof_k)."""
    per_leg = lambda x: _ragged(x, modules, lambda m: m.dof)
    return {"times_s": times, "leg_names": [list(m.leg_names[:m.dof]) for m in modules],
            "legs_m": per_leg(legs), "leg_rates_mps": per_leg(rates), "leg_accels_mps2": per_leg(accels),
            "leg_forces_N": per_leg(res.leg_forces), "gravity_N": per_leg(res.part("gravity")),
            "inertia_N": per_leg(res.part("inertia")), "load_N": per_leg(res.part("load")),
            "constraint_names": [list(m.spring_names[m.dof:]) for m in modules],
            "constraint_forces": _ragged(res.constraint_forces, modules, lambda m: 6 - m.dof),
            "power_W": res.power, "engine": res.engine, "sign": "tension positive"}


def _ragged(x, modules, width):
    """Nested lists [sample][module][:width(module)] of an array (N, n, D)."""
    ws = [width(m) for m in modules]
    if len(set(ws)) == 1 and np.shape(x)[-1] == ws[0]:
        return np.asarray(x, float).tolist()
    return [[r[:w] for r, w in zip(row, ws)] for row in np.asarray(x, float).tolist()]
