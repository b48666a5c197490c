"""The compiled arm IK as the generic solver (:mod:`shrm.arm.ik.solve`) calls it for an arm
whose every module is a 2-UPS/PS+RPS (:meth:`UpsPsRps.kernels` ``.arm_ik``): the arm's
constants, the checking route's solve and the one-call route.

The contract (:meth:`shrm.modules.base.ModuleType.kernels`): :func:`constants` (kept per arm
by the caller), :func:`first_bad_target`, :func:`solve` and :func:`fast`; each of the last two
gives None where it does not serve the call (the caller then takes the numpy reference or the
checking route)."""
import numpy as np

from .....errors import ShrmError
from .....tolerances import IK_LEG_STEP_MAX, IK_ROTATION_CHECK_TOL, TRACK_TOL_DEFAULT
from .....arm.ik.result import OK, START_FAILED
from ...scale import size_exponents
from .checked import first_bad_target, ik_checked
from .iterate import ik_batch

__all__ = ["constants", "fast", "first_bad_target", "solve"]


def constants(arm):
    """(L, l, cos, sin of the twist angles (n,), the common scale exponent k or None, the mean
    size (m)) of an arm of 2-UPS/PS+RPS modules."""
    L = np.array([float(m.L) for m in arm.modules])
    l = np.array([float(m.l) for m in arm.modules])
    k = size_exponents(L)
    k = np.zeros(1, int) if k is None else np.ravel(k)
    ang = np.array(arm.twist_angles)
    return L, l, np.cos(ang), np.sin(ang), int(k[0]) if np.all(k == k[0]) else None, float(np.mean(L))


def solve(ca, targets, legs, poses, lo, hi, opts, where):
    """(legs, poses, end poses, sigma_min, info) of targets (T, 4, 4) from start legs and poses
    (T, n, 3) by the compiled solver, on arms whose modules share one scale 2**k
    (:mod:`shrm.modules.ups_ps_rps.scale`; ``ca``: :func:`constants`); None for other arms."""
    w, rho, full, tol_p, tol_o, max_iter, sing_tol = opts
    L, l, ctw, stw, k, _ = ca
    if k is None:
        return None
    sc = np.ldexp(1.0, -k)  # a power of two: exact
    legs, poses, tg = legs * sc, poses.copy(), targets
    if k != 0:
        poses[..., 0] *= sc
        tg = targets.copy()
        tg[:, :3, 3] *= sc
        L, l, lo, hi, rho, tol_p = L * sc, l * sc, lo * sc, hi * sc, rho * sc, tol_p * sc
    T, n = targets.shape[0], legs.shape[1]
    end, sig, info = np.empty((T, 4, 4)), np.empty((T, n)), np.empty((T, 6))
    ik_batch(L, l, ctw, stw, lo, hi, w, rho, tg, full, tol_p, tol_o, max_iter, sing_tol, IK_LEG_STEP_MAX,
             TRACK_TOL_DEFAULT, legs, poses, end, sig, info)
    if T and info[:, 0].min() == START_FAILED:  # (the one negative status)
        t = int(np.argmax(info[:, 0] == START_FAILED))
        raise ShrmError(f"{where}: start_poses[{t}] of module {int(info[t, 4]) + 1} is not a pose of its start legs "
                        "(tracking from it does not converge)")
    if k != 0:
        legs /= sc
        poses[..., 0] /= sc
        end[:, :3, 3] /= sc
        info[:, 2] /= sc
    return legs, poses, end, sig, info


def fast(ca, targets, legs0, poses0, lo, hi, opts):
    """The one-call route (:func:`.checked.ik_checked`: the input checks, the solve and the
    result's fields) on arms at scale 1: (legs, poses, end, sigma_min, info, status, iterations,
    singular module, refused sigma_min, at_limit), or None where the call needs the checking
    route (another scale, an input the kernel's checks refuse, start poses that do not track)."""
    L, l, ctw, stw, k, _ = ca
    if k != 0:
        return None
    w, rho, full, tol_p, tol_o, max_iter, sing_tol = opts
    T, nd = targets.shape[0], legs0.shape[1:]
    out = (np.empty((T,) + nd), np.empty((T,) + nd), np.empty((T, 4, 4)), np.empty((T, nd[0])), np.empty((T, 6)),
           np.empty(T, np.int8), np.empty(T, int), np.empty(T, int), np.empty(T), np.empty((T,) + nd, bool))
    if ik_checked(L, l, ctw, stw, lo, hi, w, rho, targets, full, tol_p, tol_o, max_iter, sing_tol, IK_LEG_STEP_MAX,
                  TRACK_TOL_DEFAULT, IK_ROTATION_CHECK_TOL, legs0, poses0, *out) or (T and out[5].min() < OK):
        return None
    return out
