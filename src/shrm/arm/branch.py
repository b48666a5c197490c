"""Whether an arm's modules sit in their working modes: the poses ``shrm solve`` gives at their legs.

A module's working mode at legs r is defined by the arm's config (:attr:`shrm.Arm.working_modes`,
the meaning ``shrm solve`` gives it, :func:`shrm.solve_arm`):

- no ``mode`` and no ``pose_hint`` (None): the continuation from the module's home pose along
  the straight leg segment to r (:meth:`ModuleType.continuation`; undefined where that path
  meets a singularity or there is no home pose);
- ``mode = k`` (an int): the k-th real assembly mode at r, in the sorted order of
  ``assembly_modes`` (undefined where there are k or fewer);
- ``pose_hint`` (dof numbers): the real mode nearest the hint.

:func:`off_working_branch` compares given poses (e.g. :func:`shrm.arm_ik`'s) with those modes:
a pose within MODE_MATCH_TOL_DEFAULT (of :meth:`ModuleType.pose_distance`) of its module's
working mode is on the working branch; the continued modules' codes are their type's
(:meth:`ModuleType.working_mode_codes`, which a type may compile).
"""
import numpy as np

from ..engine import resolve
from ..modules.base import NO_WORKING_MODE, ON_BRANCH, OTHER_BRANCH
from ..tolerances import MODE_MATCH_TOL_DEFAULT

__all__ = ["NO_WORKING_MODE", "ON_BRANCH", "OTHER_BRANCH", "chosen_poses", "off_working_branch"]


def off_working_branch(arm, legs, poses, check=None, *, engine=None):
    """Codes (T, n) int8 (:data:`ON_BRANCH`, :data:`OTHER_BRANCH`, :data:`NO_WORKING_MODE`) of
    every module's pose (T, n, dof) at legs (T, n, dof) (m) against its working mode (module
    docstring); ``check`` (T,) bool: the rows to check (the others get ON_BRANCH; default all)."""
    legs, poses = np.asarray(legs, float), np.asarray(poses, float)
    T = legs.shape[0]
    spec = arm.working_modes
    usual = len(arm.groups) == 1 and all(s is None for s in spec)  # (the usual arm: one call)
    if check is None and T and usual:
        return np.asarray(arm.groups[0][0].working_mode_codes(legs, poses, engine=resolve(engine)), np.int8)
    check = np.ones(T, bool) if check is None else np.asarray(check, bool)
    out = np.zeros(legs.shape[:2], np.int8)
    if not check.any():
        return out
    eng = resolve(engine)
    if usual and check.all():
        return np.asarray(arm.groups[0][0].working_mode_codes(legs, poses, engine=eng), np.int8)
    rows = np.flatnonzero(check)
    for mod, idx, _ in arm.groups:
        follow = np.array([spec[i] is None for i in idx])
        if follow.any():
            f = idx[follow]
            part = mod if follow.all() else type(mod).stack([arm.modules[i] for i in f])
            d = mod.dof  # (a module's own columns: an arm mixing dofs pads the rest)
            out[np.ix_(rows, f)] = part.working_mode_codes(legs[np.ix_(rows, f)][..., :d],
                                                           poses[np.ix_(rows, f)][..., :d], engine=eng)
        for j in np.flatnonzero(~follow):
            i = idx[j]
            d = arm.modules[i].dof
            out[rows, i] = _chosen(arm.modules[i], spec[i], legs[rows, i, :d], poses[rows, i, :d], eng)
    return out


def chosen_poses(module, how, legs, engine=None):
    """The working modes (R, dof) of one module at legs (R, dof) (m) when its working mode is a
    mode index ``how`` (int) or a pose hint (dof,): the mode of that index in the sorted real
    modes, or the real mode nearest the hint (distance :meth:`~shrm.modules.base.ModuleType.pose_distance`);
    NaN where there is none (too few real modes)."""
    res = module.fk_all(legs, engine=resolve(engine))
    out = np.full(legs.shape, np.nan)
    for t in range(legs.shape[0]):
        modes = _sorted_modes(res, t)
        if isinstance(how, (int, np.integer)):
            if how < len(modes):
                out[t] = modes[how]
        elif len(modes):
            out[t] = modes[int(np.argmin(module.pose_distance(modes, np.asarray(how, float)[None])))]
    return out


def _chosen(module, how, legs, poses, eng):
    """Codes (R,) of one module whose working mode is a mode index (int) or a pose hint (dof,)."""
    best = chosen_poses(module, how, legs, eng)
    d = module.pose_distance(best, poses)
    return np.where(np.isnan(best).any(-1), NO_WORKING_MODE,
                    np.where(d <= MODE_MATCH_TOL_DEFAULT, ON_BRANCH, OTHER_BRANCH)).astype(np.int8)


def _sorted_modes(res, t):
    """The real modes (m, dof) of row t of an fk_all result, in ``assembly_modes``' order."""
    if hasattr(res, "modes"):
        return res.modes(t)[0]
    p = np.asarray(res.poses)[t][np.asarray(res.valid)[t]]
    return p[np.argsort(p[:, 0], kind="stable")]
