"""Whether an arm's modules sit in their working modes: the poses ``shrm solve`` gives at their legs.

A module's working mode at legs r is defined by the arm's config (:attr:`shrm.Arm.working_modes`,
the meaning ``shrm solve`` gives it, :func:`shrm.solve_arm`):

- no ``mode`` and no ``pose_hint`` (None): the continuation from the module's home pose along
  the straight leg segment to r (:func:`shrm.arm.working_mode.continuation`; undefined where
  that path meets a singularity or there is no home pose);
- ``mode = k`` (an int): the k-th real assembly mode at r, in the sorted order of
  ``assembly_modes`` (undefined where there are k or fewer);
- ``pose_hint = (Z, beta, lambda)``: the real mode nearest the hint.

:func:`off_working_branch` compares given poses (e.g. :func:`shrm.arm_ik`'s) with those modes:
a pose within MODE_MATCH_TOL_DEFAULT (Z/L and rad) of its module's working mode is on the
working branch.  Module types other than 2-UPS/PS+RPS are followed from their home pose by
equal steps of their own tracking (:func:`shrm.arm.ik.start._working_modes`).
"""
import numpy as np

from ..engine import resolve
from ..errors import ShrmError
from ..modules.ups_ps_rps.module import UpsPsRps
from ..modules.ups_ps_rps.scale import size_exponents
from ..tolerances import (CONTINUATION_MAX_HALVINGS_DEFAULT, CONTINUATION_SING_TOL_DEFAULT,
                          CONTINUATION_STEPS_DEFAULT, MODE_MATCH_TOL_DEFAULT, RESIDUAL_TOL_DEFAULT)

#: codes of :func:`off_working_branch`: the pose is the working mode, another mode, or the
#: working mode is not defined at those legs (no home pose, a singular path, too few modes)
ON_BRANCH, OTHER_BRANCH, NO_WORKING_MODE = 0, 1, 2


def off_working_branch(arm, legs, poses, check=None, *, engine=None):
    """Codes (T, n) int8 (:data:`ON_BRANCH`, :data:`OTHER_BRANCH`, :data:`NO_WORKING_MODE`) of
    every module's pose (T, n, dof) at legs (T, n, dof) (m) against its working mode (module
    docstring); ``check`` (T,) bool: the rows to check (the others get ON_BRANCH; default all)."""
    legs, poses = np.asarray(legs, float), np.asarray(poses, float)
    T = legs.shape[0]
    check = np.ones(T, bool) if check is None else np.asarray(check, bool)
    out = np.zeros(legs.shape[:2], np.int8)
    if not check.any():
        return out
    rows = np.flatnonzero(check)
    eng = resolve(engine)
    spec = arm.working_modes
    for mod, idx, _ in arm.groups:
        follow = np.array([spec[i] is None for i in idx])
        if follow.any():
            f = idx[follow]
            out[np.ix_(rows, f)] = _continued(arm, mod, follow, legs[np.ix_(rows, f)], poses[np.ix_(rows, f)], eng)
        for j in np.flatnonzero(~follow):
            i = idx[j]
            out[rows, i] = _chosen(arm.modules[i], spec[i], legs[rows, i], poses[rows, i], eng)
    return out


def _continued(arm, mod, follow, legs, poses, eng):
    """Codes (R, k) of modules of one type followed from their home pose."""
    if not isinstance(mod, UpsPsRps):
        return _stepped_codes(mod, follow, legs, poses)
    R, k = legs.shape[:2]
    L = np.broadcast_to(np.asarray(mod.L, float)[follow] if np.ndim(mod.L) else mod.L, (R, k)).reshape(-1)
    l = np.broadcast_to(np.asarray(mod.l, float)[follow] if np.ndim(mod.l) else mod.l, (R, k)).reshape(-1)
    r, x = legs.reshape(-1, 3), poses.reshape(-1, 3)
    if eng == "numba":
        return _compiled_codes(L, l, r, x).reshape(R, k)
    from .working_mode import continuation

    p, info = continuation(L, l, r, on_failure="flag", engine=eng)
    d = UpsPsRps(L=L, l=l).pose_distance(p, x) if L.size else np.zeros(0)
    codes = np.where(info["failed"], NO_WORKING_MODE, np.where(d <= MODE_MATCH_TOL_DEFAULT, ON_BRANCH, OTHER_BRANCH))
    return codes.astype(np.int8).reshape(R, k)


def _compiled_codes(L, l, r, x):
    """:func:`~shrm.modules.ups_ps_rps._kernels.continuation.off_working_branch` on modules
    scaled by powers of two into [0.25, 2] m (as :func:`~shrm.arm.working_mode.continuation`)."""
    from ..modules.ups_ps_rps._kernels.continuation import off_working_branch as kernel

    k = size_exponents(L)
    if k is not None:
        sc = np.ldexp(1.0, -np.asarray(k))
        L, l, r, x = L * sc, l * sc, r * sc[:, None], x.copy()
        x[:, 0] *= sc
    m = L.shape[0]
    out = np.empty(m, np.int8)
    kernel(np.ascontiguousarray(L), np.ascontiguousarray(l), np.ascontiguousarray(r), np.ascontiguousarray(x),
           np.ones(m, bool), CONTINUATION_STEPS_DEFAULT, np.full(m, RESIDUAL_TOL_DEFAULT), CONTINUATION_SING_TOL_DEFAULT,
           CONTINUATION_MAX_HALVINGS_DEFAULT, MODE_MATCH_TOL_DEFAULT, out)
    return out


def _stepped_codes(mod, follow, legs, poses):
    """Codes (R, k) of modules of a type without a continuation of its own (equal tracking steps)."""
    from .ik.start import _one

    out = np.empty(legs.shape[:2], np.int8)
    single = np.flatnonzero(follow)
    for t in range(legs.shape[0]):
        for j, k in enumerate(single):
            try:
                p = _one(mod, k, legs[t, j], "module")
            except ShrmError:
                out[t, j] = NO_WORKING_MODE
                continue
            one = type(mod)(**{f: np.ravel(getattr(mod, f))[k] for f in mod.__dataclass_fields__})
            out[t, j] = ON_BRANCH if one.pose_distance(p, poses[t, j]) <= MODE_MATCH_TOL_DEFAULT else OTHER_BRANCH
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
