"""The CSV column names of an :class:`~.path.ArmPath` (:mod:`.io`): every module's legs and pose
coordinates named by its type (:attr:`~shrm.modules.base.ModuleType.leg_names`, ``pose_names``,
``pose_units``), and those names read back from a header row; on an arm mixing dofs the
columns of each module's own legs (:func:`_dofs`, :func:`_stack`)."""
import numpy as np

#: the unit suffixes a pose column name may end in (else the coordinate is a pure number)
_UNITS = ("m", "rad", "s", "mps", "deg")


def module_names(modules):
    """Per module (leg names, ((pose name, unit), ...)) of its type: its actuated
    :attr:`~shrm.modules.base.ModuleType.leg_names` and ``pose_names`` with ``pose_units``."""
    return tuple((tuple(m.leg_names[:m.dof]), tuple(zip(m.pose_names, m.pose_units))) for m in modules)


def _generic_names(n, dof):
    """The names of a path that carries none: legs r1.., poses q1.. (pure numbers)."""
    return ((tuple(f"r{j}" for j in range(1, dof + 1)), tuple((f"q{j}", "1") for j in range(1, dof + 1))),) * n


def _col(i, name, unit):
    return f"m{i}_{name}_{unit}" if unit != "1" else f"m{i}_{name}"


def columns(n, dof, pose_targets, names=None):
    """The CSV column names of a path of ``n`` modules with ``dof`` legs each (module docstring).

    Parameters
    ----------
    n, dof : int
        Modules and legs per module.
    pose_targets : bool
        True: the targets are poses (quaternion columns).
    names : tuple, optional
        Per module (leg names, ((pose name, unit), ...)) (:func:`module_names`); default: legs
        r1.., poses q1...

    Returns
    -------
    list of str
    """
    cols = ["sample", "t_s", "status", "position_error_m", "orientation_error_rad", "iterations", "singular_module",
            "continuous", "rate_ok", "target_x_m", "target_y_m", "target_z_m"]
    if pose_targets:
        cols += ["target_qw", "target_qx", "target_qy", "target_qz"]
    cols += ["x_m", "y_m", "z_m", "qw", "qx", "qy", "qz"]
    names = _generic_names(n, dof) if names is None else names
    for i, (legs, poses) in enumerate(names, start=1):
        cols += [f"m{i}_{r}_m" for r in legs] + [f"m{i}_{r}_rate_mps" for r in legs]
        cols += [_col(i, name, unit) for name, unit in poses] + [f"m{i}_branch_ok"]
        cols += [f"m{i}_{r}_at_limit" for r in legs]
    return cols


def _header_names(head, n):
    """The names (:func:`module_names`) a header row carries: module i's legs from its
    ``mi_<leg>_rate_mps`` columns, its poses from the columns between them and ``mi_branch_ok``."""
    out = []
    for i in range(1, n + 1):
        pre, rate = f"m{i}_", "_rate_mps"
        at = [k for k, c in enumerate(head) if c.startswith(pre) and c.endswith(rate)]
        end = head.index(f"m{i}_branch_ok") if f"m{i}_branch_ok" in head else None
        if not at or end is None or end < at[-1]:
            return None
        legs = tuple(head[k][len(pre):-len(rate)] for k in at)
        poses = tuple((c[len(pre):].rpartition("_")[0], c.rpartition("_")[2]) if c.rpartition("_")[2] in _UNITS
                      and c[len(pre):].count("_") else (c[len(pre):], "1") for c in head[at[-1] + 1:end])
        out.append((legs, poses))
    return tuple(out)


def _dofs(p):
    """Each module's dof (a list) of a path whose modules' dofs differ (by its ``names``), else None."""
    if p.names is None:
        return None
    dofs = [len(legs) for legs, _ in p.names]
    return dofs if len(set(dofs)) > 1 else None


def _stack(blocks, D, pad=np.nan):
    """Per-module blocks (N, d_i) as one array (N, n, D), ``pad`` beyond a module's d_i."""
    if all(b.shape[-1] == D for b in blocks):
        return np.stack(blocks, 1)
    out = np.full((blocks[0].shape[0], len(blocks), D), pad)
    for i, b in enumerate(blocks):
        out[:, i, :b.shape[-1]] = b
    return out
