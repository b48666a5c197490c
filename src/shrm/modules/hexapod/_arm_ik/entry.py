"""The compiled hexapod arm IK as the generic solver (:mod:`shrm.arm.ik.solve`) calls it for an
arm whose every module is a 6-UPS (``Hexapod.kernels().arm_ik``): the arm's constants, the
checking route's solve, the one-call route and the working-branch check (the contract of
:meth:`shrm.modules.base.ModuleType.kernels`).  Lengths in m; the tracking tolerance of module
k is that of :func:`shrm.modules.hexapod.track.fk_track`, TRACK_TOL_DEFAULT times the power of
two nearest its size."""
import numpy as np

from ....arm.ik.result import OK, OTHER_BRANCH, START_FAILED
from ....errors import ShrmError
from ....tolerances import (CONTINUATION_STEPS_DEFAULT, IK_LEG_STEP_MAX, IK_ROTATION_CHECK_TOL, MODE_MATCH_TOL_DEFAULT,
                            TRACK_TOL_DEFAULT)
from ...ups_ps_rps._kernels.arm_ik.checked import first_bad_target
from ..geometry import joint_radius
from ..track import unit_of_length
from .branch import check_kernel
from .checked import ik_checked
from .iterate import ik_batch

__all__ = ["check_branch", "constants", "fast", "first_bad_target", "solve"]


def constants(arm):
    """(joints A, Bp (n, 6, 3) m, sizes (n,) m, units of length (n,) m, cos, sin of the twist
    angles (n,), the tracking tolerances (n,) m, the mean size (m)) of an arm of 6-UPS modules."""
    A = np.ascontiguousarray(np.stack([np.asarray(m.base, float) for m in arm.modules]))
    Bp = np.ascontiguousarray(np.stack([np.asarray(m.platform, float) for m in arm.modules]))
    size = np.ascontiguousarray(joint_radius(A), dtype=float)
    unit = np.ascontiguousarray(unit_of_length(size))
    ang = np.array(arm.twist_angles, float)
    return A, Bp, size, unit, np.cos(ang), np.sin(ang), TRACK_TOL_DEFAULT * unit, float(np.mean(size))


def solve(ca, targets, legs, poses, lo, hi, opts, where):
    """(legs, poses, end poses, sigma_min, info) of targets (T, 4, 4) from start legs and poses
    (T, n, 6) by the compiled solver (``ca``: :func:`constants`)."""
    w, rho, full, tol_p, tol_o, max_iter, sing_tol = opts
    A, Bp, size, unit, ctw, stw, ttol, _ = ca
    legs, poses = np.array(legs, float), np.array(poses, float)
    T, n = targets.shape[0], legs.shape[1]
    end, sig, info = np.empty((T, 4, 4)), np.empty((T, n)), np.empty((T, 6))
    ik_batch(A, Bp, size, unit, ctw, stw, lo, hi, w, rho, np.ascontiguousarray(targets), full, tol_p, tol_o, max_iter,
             sing_tol, IK_LEG_STEP_MAX, ttol, legs, poses, end, sig, info)
    if T and info[:, 0].min() == START_FAILED:  # (the one negative status)
        t = int(np.argmax(info[:, 0] == START_FAILED))
        raise ShrmError(f"{where}: start_poses[{t}] of module {int(info[t, 4]) + 1} is not a pose of its start legs "
                        "(tracking from it does not converge)")
    return legs, poses, end, sig, info


def fast(ca, targets, legs0, poses0, lo, hi, opts):
    """The one-call route (:func:`.checked.ik_checked`): (legs, poses, end, sigma_min, info,
    status, iterations, singular module, refused sigma_min, at_limit), or None where the call
    needs the checking route (an input the kernel's checks refuse, start poses that do not track)."""
    A, Bp, size, unit, ctw, stw, ttol, _ = ca
    w, rho, full, tol_p, tol_o, max_iter, sing_tol = opts
    T, nd = targets.shape[0], legs0.shape[1:]
    out = (np.empty((T,) + nd), np.empty((T,) + nd), np.empty((T, 4, 4)), np.empty((T, nd[0])), np.empty((T, 6)),
           np.empty(T, np.int8), np.empty(T, int), np.empty(T, int), np.empty(T), np.empty((T,) + nd, bool))
    if ik_checked(A, Bp, size, unit, ctw, stw, lo, hi, w, rho, targets, full, tol_p, tol_o, max_iter, sing_tol,
                  IK_LEG_STEP_MAX, ttol, IK_ROTATION_CHECK_TOL, legs0, poses0, *out) or (T and out[5].min() < OK):
        return None
    return out


def check_branch(ca, legs, poses, info):
    """arm_ik's working-branch check (solve.py, _check_branch) of solutions legs, poses (T, n, 6)
    (m, C-contiguous float64) with their info (T, 6) (``ca``: :func:`constants`), in one compiled
    call (:func:`.branch.check_kernel`: the continuation of the type's working_mode_codes).
    Returns the modules (T, n) bool whose code is not ON_BRANCH; the targets with any get status
    OTHER_BRANCH in info, in place."""
    A, Bp, size, unit, _, _, ttol, _ = ca
    other = np.empty(legs.shape[:2], bool)
    check_kernel(A, Bp, size, unit, ttol, legs, poses, info, OK, OTHER_BRANCH, CONTINUATION_STEPS_DEFAULT,
                 MODE_MATCH_TOL_DEFAULT, other)
    return other
