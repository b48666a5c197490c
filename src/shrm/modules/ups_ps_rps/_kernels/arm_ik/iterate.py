"""The iteration of the compiled whole-arm IK: projected Gauss-Newton steps on one target from
its start (:func:`_solve_one`), and a batch of targets on one arm (:func:`ik_batch`).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np
from numba import njit

from .....tolerances import IK_SECONDARY_ERROR
from ..frames import arm_frames
from .....arm.ik.result import AT_LIMIT, MAX_ITER, OK, SINGULAR, START_FAILED, UNREACHABLE
from .step import _blocking, _bounded_step, _limit_avoidance, _step_cap
from .task import _columns, _error
from .track import _JS, _scaled_sigma, _scratch, _start
from .trial import _line_search


@njit(cache=True, error_model="numpy")
def _solve_one(L, l, ctw, stw, lo, hi, w, rho, target, full, tol_p, tol_o, max_iter, sing_tol, leg_step, track_tol,
               legs, poses, end, sig, S, Sb, info):
    """arm_ik of one target, in place on legs, poses (n, 3) (the start on entry); the end pose
    (4, 4) and each module's sigma_min (n,) at the result into end, sig.  S: float scratch
    arrays, Sb: bool (n, 3) x 2; info (6,) out: status (START_FAILED: the start poses do not
    track, info[4] the module), iterations, perr, oerr, singular module (-1), its sigma_min."""
    n = L.shape[0]
    cs, nlegs, nposes, ncs, dr, C, B, P, nB, nP, A, y, e, ne, W, D, nsig, JR, nJR, Z, y2, u2, dr0 = S
    size = 0.0
    for k in range(n):
        size += L[k] / n
    free, blk = Sb
    m = 6 if full else 3
    bad = _start(L, l, legs, poses, cs, JR, sig, track_tol, W)
    if bad >= 0:
        info[0], info[1], info[4] = START_FAILED, 0, bad
        return
    arm_frames(poses.reshape(1, n, 3), ctw, stw, B, P)
    perr, oerr, merit = _error(P, target, full, rho, e)
    status, it, smod, ssig = MAX_ITER, 0, -1, 0.0
    while True:
        if perr <= tol_p and oerr <= tol_o:
            status = OK
            break
        _columns(JR, legs, cs, B, P, rho, C, D)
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
                L, l, ctw, stw, target, full, rho, legs, poses, D, dr, lo, hi, cap, track_tol, sing_tol, merit,
                nlegs, nposes, ncs, nJR, nsig, nB, nP, ne, W)
            if accepted or plain:
                break
            dr[:] = dr0  # the step with the secondary motion failed: the plain step
            plain = True
        if not accepted:
            status = SINGULAR if smod >= 0 else (AT_LIMIT if _blocking(C, e, m, legs, lo, hi, blk) else UNREACHABLE)
            break
        # the trial's arrays become the current ones (swapped, not copied)
        legs, nlegs, poses, nposes, cs, ncs, sig, nsig = nlegs, legs, nposes, poses, ncs, cs, nsig, sig
        JR, nJR, B, nB, P, nP, e, ne = nJR, JR, nB, B, nP, P, ne, e
        perr, oerr, merit = np_, no_, nm
        it += 1
        smod = -1
    if it % 2:  # the result is in the scratch: into the caller's arrays
        nlegs[:] = legs
        nposes[:] = poses
        sig = nsig
    end[:] = P[0, n - 1]
    _scaled_sigma(L, JR, sig, W[_JS])
    info[0], info[1], info[2], info[3], info[4], info[5] = status, it, perr, oerr, smod, ssig


@njit(cache=True, error_model="numpy")
def ik_batch(L, l, ctw, stw, lo, hi, w, rho, targets, full, tol_p, tol_o, max_iter, sing_tol, leg_step, track_tol,
             legs, poses, end, sig, info):
    """arm_ik of T targets (T, 4, 4) (position targets: the last column only, ``full`` False) of
    one arm of n modules (L, l, twist cos/sin ctw, stw, (n,); bounds lo, hi (n, 3) m; weights w
    (n,); rho m/rad), in place on legs, poses (T, n, 3) (the starts on entry); out: end poses
    end (T, 4, 4), sigma_min sig (T, n), info (T, 6): status, iterations, position error (m),
    orientation error (rad), singular module, its sigma_min (_solve_one)."""
    n = L.shape[0]
    S = (np.empty((n, 4)), np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 4)), np.empty((n, 3)),
         np.empty((n, 3, 6)), np.empty((1, n, 4, 4)), np.empty((1, n, 4, 4)), np.empty((1, n, 4, 4)),
         np.empty((1, n, 4, 4)), np.empty((6, 6)), np.empty(6), np.empty(6), np.empty(6), _scratch(),
         np.empty((n, 3, 3)), np.empty(n), np.empty((n, 9)), np.empty((n, 9)), np.empty((n, 3)), np.empty(6),
         np.empty(6), np.empty((n, 3)))
    Sb = (np.empty((n, 3), np.bool_), np.empty((n, 3), np.bool_))
    for t in range(targets.shape[0]):
        _solve_one(L, l, ctw, stw, lo, hi, w, rho, targets[t], full, tol_p, tol_o, max_iter, sing_tol, leg_step,
                   track_tol, legs[t], poses[t], end[t], sig[t], S, Sb, info[t])
