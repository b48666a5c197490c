"""CSV and JSON files of an :class:`~.path.ArmPath` (``shrm path -o path.csv|path.json``).

CSV: a few ``# key: JSON value`` lines (``format``, ``shrm_version``, ``engine``, ``n``,
``target`` ("position" or "pose"), ``rate_limits_mps``), then one header row and one row per
sample.  Every column name ends in its unit (``_m``, ``_rad``, ``_s``, ``_mps``; none for pure
numbers and flags)::

    sample, t_s, status, position_error_m, orientation_error_rad, iterations, singular_module,
    continuous, rate_ok, target_x_m, target_y_m, target_z_m, [target_qw, target_qx, target_qy,
    target_qz,] x_m, y_m, z_m, qw, qx, qy, qz,
    then for each module i = 1..n: mi_r1_m, mi_r2_m, mi_r3_m, mi_r1_rate_mps, ..., mi_Z_m,
    mi_beta_rad, mi_lambda_rad, mi_branch_ok, mi_r1_at_limit, ...

(the names of the paper's module type: each module's legs and pose coordinates are named by its
type, :attr:`~shrm.modules.base.ModuleType.leg_names`, ``pose_names`` and ``pose_units``, and read
back from the header row; a path without them has legs r1.. and poses q1..).

``status`` is the status name (:data:`shrm.arm.ik.STATUS_NAMES`), ``singular_module`` the
0-based module or -1, flags are 0/1, rotations are unit quaternions (w, x, y, z) of
R(m_10 <- m_n1), the target columns hold the targets (quaternion columns only for pose
targets).  Numbers are written with 17 significant digits: legs, poses, rates and times read
back bit for bit; end poses and targets go through their quaternions (to ~1e-16).

JSON: one object holding the same metadata and the arrays under the names of the ArmPath's
fields with units (``t_s``, ``legs_m``, ``rates_mps``, ``end_pose`` as 4x4 matrices, ...);
NaN is written as null.

An arm mixing dofs (:mod:`shrm.arm.model`'s padded layout (N, n, D)): the CSV has the columns
of every module's own legs and pose coordinates only (a 3-leg module's ``mi_r1_m`` ..
``mi_r3_m`` beside a hexapod's ``mj_u1_m`` .. ``mj_u6_m``), read back into the padded arrays
(NaN, at_limit False beyond a module's dof); the JSON keeps the padded arrays (null there) and
says each module's dof under ``dofs`` (a key only such a path has, in both files' metadata).
"""
import csv
import io
import json
from pathlib import Path

import numpy as np

from ...errors import ShrmError
from .columns import _col, _dofs, _header_names, _stack, columns, module_names  # noqa: F401 (columns, module_names: API)
from .path import ArmPath

FORMAT = "shrm path 1"
#: the columns a path with a scene adds after the path's own (:mod:`.scene_io`)
SCENE_COLUMNS = ("u", "given", "clearance_m", "sample_status", "interval_lower_bound_m", "interval_status",
                 "deviation_m")


def _quat(R):
    """Unit quaternions (..., 4) (w, x, y, z) of rotations R (..., 3, 3)."""
    from scipy.spatial.transform import Rotation

    q = Rotation.from_matrix(R.reshape(-1, 3, 3)).as_quat()  # (x, y, z, w)
    return q[:, [3, 0, 1, 2]].reshape(R.shape[:-2] + (4,))


def _rot(q):
    from scipy.spatial.transform import Rotation

    return Rotation.from_quat(q.reshape(-1, 4)[:, [1, 2, 3, 0]]).as_matrix().reshape(q.shape[:-1] + (3, 3))


def _pose(p, q):
    T = np.zeros(p.shape[:-1] + (4, 4))
    T[..., :3, :3] = _rot(q)
    T[..., :3, 3] = p
    T[..., 3, 3] = 1.0
    return T


def _meta(p):
    from ... import __version__

    meta = {"format": FORMAT, "shrm_version": __version__, "engine": p.engine, "n": int(p.legs.shape[1]),
            "target": "pose" if p.targets.ndim == 3 else "position",
            "rate_limits_mps": None if p.rate_limits is None else _nulls(p.rate_limits)}
    dofs = _dofs(p)
    if dofs is not None:  # (an arm mixing dofs)
        meta["dofs"] = dofs
    return meta


def _num(x):
    return repr(float(x))


def path_csv(p):
    """The CSV text of an ArmPath (module docstring).

    Parameters
    ----------
    p : ArmPath

    Returns
    -------
    str
    """
    from ..ik import STATUS_NAMES

    N, n, dof = p.legs.shape
    pose_t = p.targets.ndim == 3
    tp = p.targets[:, :3, 3] if pose_t else p.targets
    tq = _quat(p.targets[:, :3, :3]) if pose_t else None
    eq = _quat(p.end_pose[:, :3, :3])
    cont = p.continuous
    buf = io.StringIO()
    for key, value in _meta(p).items():
        buf.write(f"# {key}: {json.dumps(value)}\n")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns(n, dof, pose_t, p.names))
    own = _dofs(p) or [dof] * n
    for k in range(N):
        row = [k, _num(p.times[k]), STATUS_NAMES[int(p.status[k])], _num(p.position_error[k]),
               _num(p.orientation_error[k]), int(p.iterations[k]), int(p.singular_module[k]), int(cont[k]),
               int(p.rate_ok[k])] + [_num(v) for v in tp[k]]
        if pose_t:
            row += [_num(v) for v in tq[k]]
        row += [_num(v) for v in p.end_pose[k, :3, 3]] + [_num(v) for v in eq[k]]
        for i, d in enumerate(own):  # (a module's own legs and pose: no padding)
            row += [_num(v) for v in p.legs[k, i, :d]] + [_num(v) for v in p.rates[k, i, :d]]
            row += [_num(v) for v in p.poses[k, i, :d]] + [int(p.branch_ok[k, i])] + [int(v) for v in p.at_limit[k, i, :d]]
        w.writerow(row)
    return buf.getvalue()


def _nulls(a):
    """An array as nested lists with None for NaN (strict JSON)."""
    a = np.asarray(a)
    if a.dtype.kind == "f":
        obj = a.astype(object)
        obj[~np.isfinite(a)] = None
        return obj.tolist()
    return a.tolist()


def path_json(p):
    """The JSON document (a dict of lists, numbers, text) of an ArmPath (module docstring).

    Parameters
    ----------
    p : ArmPath

    Returns
    -------
    dict
    """
    from ..ik import STATUS_NAMES

    doc = _meta(p)
    doc.update({
        "samples": p.n_samples, "targets": _nulls(p.targets), "t_s": _nulls(p.times),
        "status": [STATUS_NAMES[int(s)] for s in p.status], "position_error_m": _nulls(p.position_error),
        "orientation_error_rad": _nulls(p.orientation_error), "iterations": _nulls(p.iterations),
        "singular_module": _nulls(p.singular_module), "legs_m": _nulls(p.legs), "rates_mps": _nulls(p.rates),
        "poses": _nulls(p.poses), "end_pose": _nulls(p.end_pose), "at_limit": _nulls(p.at_limit),
        "branch_ok": _nulls(p.branch_ok), "rate_ok": _nulls(p.rate_ok), "continuous": _nulls(p.continuous)})
    return doc


def write_path(path, p):
    """Write an ArmPath to ``path`` (.csv or .json, by its suffix), whole or not at all.

    Parameters
    ----------
    path : str or Path
        The file (its directory must exist; a file there must be a path file: :func:`check_output`).
    p : ArmPath

    Returns
    -------
    Path
    """
    from ...io.jsontext import dumps
    from ...viz._output import output_file

    kind = check_output(path)
    text = path_csv(p) if kind == "csv" else dumps(path_json(p)) + "\n"
    with output_file(path) as tmp:
        with open(tmp, "w", encoding="utf-8", newline="") as f:
            f.write(text)
    return Path(path)


#: bytes read of an existing file to tell whether it is a path file of shrm (its format line)
HEAD_BYTES = 512


def check_output(path):
    """The kind ("csv" or "json") of a path file to be written at ``path``; a ShrmError unless
    its suffix is one of them, its directory exists, and a file already there is empty or a
    path file of shrm (its format line), never another file that writing would destroy."""
    kind = check_suffix(path)
    target = Path(path)
    parent = target.resolve().parent
    if not parent.is_dir():
        raise ShrmError(f"{path}: directory {parent} does not exist")
    if target.is_dir():
        raise ShrmError(f"{path}: is a directory, not a file")
    if target.exists():
        try:
            with open(target, "rb") as f:
                head = f.read(HEAD_BYTES).decode("utf-8", "replace")
        except OSError as e:
            raise ShrmError(f"{path}: cannot read the file there: {e.strerror or e}") from None
        mark = f"# format: {json.dumps(FORMAT)}" if kind == "csv" else f'"format": {json.dumps(FORMAT)}'
        if head.strip() and mark not in head:
            raise ShrmError(f"{path}: exists and is not a path file of shrm; not overwritten "
                            "(remove it or choose another name)")
    return kind


def check_suffix(path):
    suffix = Path(path).suffix.lower()
    if suffix not in (".csv", ".json"):
        raise ShrmError(f"{path}: a path file is .csv or .json, got {suffix or '(none)'!r}")
    return suffix[1:]


def read_path(path):
    """Read an ArmPath written by :func:`write_path` (.csv or .json).

    Parameters
    ----------
    path : str or Path
        The file.

    Returns
    -------
    ArmPath
        Every field as written (``engine`` the one that made the path).
    """
    kind = check_suffix(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ShrmError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as e:
        raise ShrmError(f"{path}: cannot read: {getattr(e, 'strerror', None) or e}") from None
    p, dofs = _from_csv(text, path) if kind == "csv" else _from_json(text, path)
    return check_values(p, path, dofs)


def check_values(p, path, dofs=None):
    """``p`` read from ``path``, or a ShrmError naming the first sample whose time, target, legs,
    poses or end pose is not finite, or whose time is before the previous sample's; ``dofs``
    (n,): a path of an arm mixing dofs, whose legs and poses are checked on each module's own
    columns (NaN beyond: the padding)."""
    t = np.asarray(p.times, float)
    own = None if dofs is None else np.arange(p.legs.shape[-1])[None, :] < np.asarray(dofs)[:, None]
    for name, a in (("a time t_s", t), ("a target", p.targets), ("a leg length", p.legs), ("a pose", p.poses),
                    ("an end pose", p.end_pose)):
        a = np.asarray(a, float)
        if own is not None and name in ("a leg length", "a pose"):
            a = np.where(own, a, 0.0)
        bad = ~np.isfinite(a.reshape(a.shape[0], -1)).all(-1)
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            raise ShrmError(f"{path}: sample {k} has {name} that is not finite (inf or NaN)")
    back = np.flatnonzero(np.diff(t) < 0)
    if back.size:
        k = int(back[0]) + 1
        raise ShrmError(f"{path}: the times decrease at sample {k} ({t[k]:.6g} s after {t[k - 1]:.6g} s)")
    return p


def _status_codes(names, path):
    from ..ik import STATUS_NAMES

    code = {name: k for k, name in STATUS_NAMES.items()}
    bad = [s for s in names if s not in code]
    if bad:
        raise ShrmError(f"{path}: unknown status {bad[0]!r} (known: {', '.join(code)})")
    return np.array([code[s] for s in names], np.int8)


def _check_meta(meta, path):
    if meta.get("format") != FORMAT:
        raise ShrmError(f"{path}: not a path file of shrm (format {meta.get('format')!r}, expected {FORMAT!r})")
    n = meta.get("n")
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise ShrmError(f"{path}: n must be a positive integer, got {n!r}")
    lim = meta.get("rate_limits_mps")
    dofs = meta.get("dofs")
    if dofs is not None and not (isinstance(dofs, list) and len(dofs) == n
                                 and all(isinstance(d, int) and not isinstance(d, bool) and d >= 1 for d in dofs)):
        raise ShrmError(f"{path}: dofs must list {n} positive integers (each module's dof), got {dofs!r}")
    return n, None if lim is None else np.array(lim, float), dofs  # (null, the padding: NaN)


def _from_csv(text, path):
    lines = text.splitlines()
    meta = {}
    for i, line in enumerate(lines):
        if not line.startswith("#"):
            break
        key, _, value = line[1:].partition(":")
        try:
            meta[key.strip()] = json.loads(value)
        except ValueError:
            raise ShrmError(f"{path}:{i + 1}: the header line is not '# key: JSON value'") from None
    else:
        i = len(lines)
    n, lim, _ = _check_meta(meta, path)
    rows = list(csv.reader(lines[i:]))
    if len(rows) < 2:
        raise ShrmError(f"{path}: no samples (a header row and at least one row expected)")
    head, body = rows[0], rows[1:]
    names = _header_names(head, n)
    dof = len(names[0][0]) if names else 0
    want = columns(n, dof, meta.get("target") == "pose", names)
    if head != want and head != want + list(SCENE_COLUMNS):  # (a path with a scene: its columns after, not read)
        missing = [c for c in want if c not in head]
        raise ShrmError(f"{path}: unexpected columns" + (f" (missing {missing[0]!r})" if missing else
                                                          " (order or extra columns)"))
    return _csv_path(head, body, names, lim, meta, path, i + 2)


def _csv_path(head, body, names, lim, meta, path, first_line):
    idx = {c: k for k, c in enumerate(head)}
    for k, r in enumerate(body):
        if len(r) != len(head):
            raise ShrmError(f"{path}:{first_line + k}: a row of {len(r)} fields ({len(head)} columns expected)")
    status = _status_codes([r[idx["status"]] for r in body], path)
    num_cols = [c for c in head if c != "status" and c not in SCENE_COLUMNS]
    try:
        a = np.array([[float(r[idx[c]]) for c in num_cols] for r in body])
    except ValueError:
        k = next(k for k, r in enumerate(body) if not all(_is_number(r[idx[c]]) for c in num_cols))
        raise ShrmError(f"{path}:{first_line + k}: a field that is not a number") from None
    col = {c: a[:, k] for k, c in enumerate(num_cols)}

    def block(names):
        return np.stack([col[c] for c in names], -1)

    mods = list(enumerate(names, start=1))
    D = max(len(lg) for lg, _ in names)  # (an arm mixing dofs: each module's columns padded to D, NaN)
    legs = _stack([block([f"m{i}_{r}_m" for r in lg]) for i, (lg, _) in mods], D)
    rates = _stack([block([f"m{i}_{r}_rate_mps" for r in lg]) for i, (lg, _) in mods], D)
    poses = _stack([block([_col(i, nm, u) for nm, u in ps]) for i, (_, ps) in mods], D)
    branch = np.stack([col[f"m{i}_branch_ok"] for i, _ in mods], 1) != 0
    at_limit = _stack([block([f"m{i}_{r}_at_limit" for r in lg]) for i, (lg, _) in mods], D, 0.0) != 0
    end = _pose(block(["x_m", "y_m", "z_m"]), block(["qw", "qx", "qy", "qz"]))
    tp = block(["target_x_m", "target_y_m", "target_z_m"])
    targets = _pose(tp, block(["target_qw", "target_qx", "target_qy", "target_qz"])) if meta.get("target") == "pose" \
        else tp
    return ArmPath(targets=targets, legs=legs, poses=poses, end_pose=end, status=status,
                   position_error=col["position_error_m"], orientation_error=col["orientation_error_rad"],
                   iterations=col["iterations"].astype(int), at_limit=at_limit,
                   singular_module=col["singular_module"].astype(int), times=col["t_s"], rates=rates,
                   branch_ok=branch, rate_ok=col["rate_ok"] != 0, rate_limits=lim, engine=str(meta.get("engine")),
                   names=names), (None if len({len(lg) for lg, _ in names}) == 1 else [len(lg) for lg, _ in names])


def _is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True


def _from_json(text, path):
    try:
        doc = json.loads(text)
    except ValueError as e:
        raise ShrmError(f"{path}: not JSON ({e})") from None
    if not isinstance(doc, dict):
        raise ShrmError(f"{path}: not a path file of shrm (a JSON object expected)")
    n, lim, dofs = _check_meta(doc, path)

    def arr(key, dtype=float):
        if key not in doc:
            raise ShrmError(f"{path}: missing key {key!r}")
        try:
            a = np.array(doc[key], dtype=object)
            return np.where(a == None, np.nan, a).astype(dtype)  # noqa: E711 (null -> NaN)
        except (TypeError, ValueError):
            raise ShrmError(f"{path}: {key} must be an array of numbers") from None

    legs = arr("legs_m")
    if legs.ndim != 3 or legs.shape[1] != n:
        raise ShrmError(f"{path}: legs_m must have shape (N, {n}, dof), got {legs.shape}")
    p = ArmPath(targets=arr("targets"), legs=legs, poses=arr("poses"), end_pose=arr("end_pose"),
                status=_status_codes(doc.get("status", []), path), position_error=arr("position_error_m"),
                orientation_error=arr("orientation_error_rad"), iterations=arr("iterations", int),
                at_limit=arr("at_limit", bool), singular_module=arr("singular_module", int), times=arr("t_s"),
                rates=arr("rates_mps"), branch_ok=arr("branch_ok", bool), rate_ok=arr("rate_ok", bool),
                rate_limits=lim, engine=str(doc.get("engine")))
    N = legs.shape[0]
    for name in ("poses", "rates", "at_limit"):
        if getattr(p, name).shape != legs.shape:
            raise ShrmError(f"{path}: {name} must have the shape {legs.shape} of legs_m")
    if p.times.shape != (N,) or p.status.shape != (N,) or p.end_pose.shape != (N, 4, 4):
        raise ShrmError(f"{path}: t_s, status and end_pose must hold one entry per sample ({N})")
    if dofs is not None and max(dofs) != legs.shape[-1]:
        raise ShrmError(f"{path}: dofs {dofs} do not fit legs_m of {legs.shape[-1]} columns")
    return p, dofs
