"""Which assembly mode each module of an arm is in: its working mode, for any module type.

:attr:`shrm.Arm.working_modes` gives each module's rule (the meaning ``shrm solve`` gives a
config's ``mode`` / ``pose_hint``):

- an int k: the k-th real assembly mode at the legs, in the sorted order of ``assembly_modes``;
- a pose hint (dof numbers): the real mode nearest it (:meth:`ModuleType.pose_distance`);
- None: the continuation from the type's home pose along the straight leg segment to the legs
  (:meth:`ModuleType.continuation`: :meth:`ModuleType.home_pose` and :meth:`ModuleType.follow`
  unless the type has its own), an error where that path meets a singularity (the branch is
  then ambiguous; ``on_failure="flag"`` flags it instead).

:func:`working_modes` gives them for a batch of legs; :mod:`shrm.arm.branch` checks given poses
against them.
"""
import numpy as np

from ..errors import ShrmError


def working_modes(arm, legs, where, *, engine=None):
    """Working modes (U, n, dof) of the arm's modules at legs (U, n, dof) (m), each by its rule
    (module docstring); a ShrmError naming ``where`` and the module where one is not defined."""
    legs = np.asarray(legs, float)
    out = np.full_like(legs, np.nan) if arm.mixed_dof else np.empty_like(legs)  # NaN: the padding
    _chosen_modes(arm, legs, out, where)
    for mod, idx, _ in arm.groups:
        keep = np.array([arm.working_modes[i] is None for i in idx])
        if not keep.all():
            if not keep.any():
                continue
            mod, idx = type(mod).stack([arm.modules[i] for i in idx[keep]]), idx[keep]
        r = legs[:, idx, :mod.dof]
        names = [f"{where}: module {k + 1}" for k in idx] * r.shape[0]
        out[:, idx, :mod.dof] = mod.continuation(r, where=names, engine=engine)[0]
    return out


def _chosen_modes(arm, legs, out, where):
    """The modules with a mode index or a pose hint: their modes at legs (U, n, dof) into out."""
    from .branch import chosen_poses

    for i, how in enumerate(arm.working_modes):
        if how is None:
            continue
        d = arm.modules[i].dof
        p = chosen_poses(arm.modules[i], how, legs[:, i, :d])
        if np.isnan(p).any():
            u = int(np.argwhere(np.isnan(p).any(-1))[0, 0])
            what = f"mode {how}" if isinstance(how, int) else f"a mode near pose_hint {list(how)}"
            raise ShrmError(f"{where}: module {i + 1} has no {what} at legs {legs[u, i, :d].tolist()} m "
                            f"({'too few real modes' if isinstance(how, int) else 'no real mode'})")
        out[:, i, :d] = p
