"""The iteration of the compiled 3-RPS arm IK: projected Gauss-Newton steps on one target from
its start (:func:`_solve_one`), and a batch of targets on one arm (:func:`ik_batch`).  The
steps (active set, minimum-norm step, secondary motion, cap, blocking legs) are the type-free
ones of the 2-UPS/PS+RPS kernel (:mod:`shrm.modules.ups_ps_rps._kernels.arm_ik.step`).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np
from numba import njit

from ....arm.ik.result import AT_LIMIT, MAX_ITER, OK, SINGULAR, START_FAILED, UNREACHABLE
from ....tolerances import IK_SECONDARY_ERROR
from ...ups_ps_rps._kernels.arm_ik.step import _blocking, _bounded_step, _limit_avoidance, _step_cap
from ...ups_ps_rps._kernels.arm_ik.task import _error
from .chain import _columns, arm_frames_k
from .kin import NK
from .trial import _line_search, _scaled_sigma, _start


@njit(cache=True, error_model="numpy")
def _scratch(n):
    """The float scratch of :func:`_solve_one` for n modules: records K, nK (n, NK); trial legs,
    poses (n, 3); the step dr (n, 3); C (n, 3, 6); frames B, P, nB, nP (1, n, 4, 4); the normal
    matrix A (6, 6); y, e, ne (6,); D (n, 3, 3); nsig (n,); the secondary motion z (n, 3), its
    y2, u2 (6,); the plain step dr0 (n, 3); Js (9,)."""
    return (np.empty((n, NK)), np.empty((n, NK)), np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3)),
            np.empty((n, 3, 6)), np.empty((1, n, 4, 4)), np.empty((1, n, 4, 4)), np.empty((1, n, 4, 4)),
            np.empty((1, n, 4, 4)), np.empty((6, 6)), np.empty(6), np.empty(6), np.empty(6), np.empty((n, 3, 3)),
            np.empty(n), np.empty((n, 3)), np.empty(6), np.empty(6), np.empty((n, 3)), np.empty(9))


@njit(cache=True, error_model="numpy")
def _solve_one(L, l, ctw, stw, lo, hi, w, rho, target, full, tol_p, tol_o, max_iter, sing_tol, leg_step, ttol,
               legs, poses, end, sig, S, Sb, info):
    """arm_ik of one target, in place on legs, poses (n, 3) (the start on entry); the end pose
    (4, 4) and each module's sigma_min (n,) at the result into end, sig.  S: :func:`_scratch`,
    Sb: bool (n, 3) x 2; info (6,) out: status (START_FAILED: the start poses do not track,
    info[4] the module), iterations, perr, oerr, singular module (-1), its sigma_min."""
    n = L.shape[0]
    K, nK, nlegs, nposes, dr, C, B, P, nB, nP, A, y, e, ne, D, nsig, Z, y2, u2, dr0, Js = S
    size = 0.0
    for k in range(n):
        size += L[k] / n
    free, blk = Sb
    m = 6 if full else 3
    bad = _start(L, l, legs, poses, K, sig, ttol, Js)
    if bad >= 0:
        info[0], info[1], info[4] = START_FAILED, 0, bad
        return
    arm_frames_k(K, ctw, stw, B, P)
    perr, oerr, merit = _error(P, target, full, rho, e)
    status, it, smod, ssig = MAX_ITER, 0, -1, 0.0
    while True:
        if perr <= tol_p and oerr <= tol_o:
            status = OK
            break
        _columns(K, B, P, rho, C, D)
        if it >= max_iter:  # at the cap with legs at limits blocking: AT_LIMIT, not MAX_ITER
            if _blocking(C, e, m, legs, lo, hi, blk):
                status = AT_LIMIT
            break
        if not _bounded_step(C, w, lo, hi, legs, e, m, free, A, y, dr):
            status = AT_LIMIT if _blocking(C, e, m, legs, lo, hi, blk) else UNREACHABLE
            break
        plain = True
        if perr > IK_SECONDARY_ERROR * size or oerr > IK_SECONDARY_ERROR:
            dr0[:] = dr
            plain = not _limit_avoidance(C, w, free, m, A, lo, hi, legs, Z, y2, u2, dr)
        while True:
            cap = _step_cap(L, dr, leg_step)
            accepted, smod, ssig, np_, no_, nm = _line_search(
                L, l, ctw, stw, target, full, rho, legs, poses, D, dr, lo, hi, cap, ttol, sing_tol, merit,
                nlegs, nposes, nK, nsig, nB, nP, ne, Js)
            if accepted or plain:
                break
            dr[:] = dr0  # the step with the secondary motion failed: the plain step
            plain = True
        if not accepted:
            status = SINGULAR if smod >= 0 else (AT_LIMIT if _blocking(C, e, m, legs, lo, hi, blk) else UNREACHABLE)
            break
        # the trial's arrays become the current ones (swapped, not copied)
        legs, nlegs, poses, nposes, K, nK, sig, nsig = nlegs, legs, nposes, poses, nK, K, nsig, sig
        B, nB, P, nP, e, ne = nB, B, nP, P, ne, e
        perr, oerr, merit = np_, no_, nm
        it += 1
        smod = -1
    if it % 2:  # the result is in the scratch: into the caller's arrays
        nlegs[:] = legs
        nposes[:] = poses
        sig = nsig
    end[:] = P[0, n - 1]
    _scaled_sigma(L, K, sig, Js)
    info[0], info[1], info[2], info[3], info[4], info[5] = status, it, perr, oerr, smod, ssig


@njit(cache=True, error_model="numpy")
def ik_batch(L, l, ctw, stw, lo, hi, w, rho, targets, full, tol_p, tol_o, max_iter, sing_tol, leg_step, ttol,
             legs, poses, end, sig, info):
    """arm_ik of T targets (T, 4, 4) (position targets: the last column only, ``full`` False) of
    one arm of n 3-RPS modules (L, l, twist cos/sin ctw, stw, tracking tolerances ttol (n,) m;
    bounds lo, hi (n, 3) m; weights w (n,); rho m/rad), in place on legs, poses (T, n, 3) (the
    starts on entry); out: end poses end (T, 4, 4), sigma_min sig (T, n), info (T, 6): status,
    iterations, position error (m), orientation error (rad), singular module, its sigma_min."""
    n = L.shape[0]
    S = _scratch(n)
    Sb = (np.empty((n, 3), np.bool_), np.empty((n, 3), np.bool_))
    for t in range(targets.shape[0]):
        _solve_one(L, l, ctw, stw, lo, hi, w, rho, targets[t], full, tol_p, tol_o, max_iter, sing_tol, leg_step,
                   ttol, legs[t], poses[t], end[t], sig[t], S, Sb, info[t])
