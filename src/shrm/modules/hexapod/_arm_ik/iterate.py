"""The iteration of the compiled hexapod arm IK: projected Gauss-Newton steps on one target from
its start (:func:`_solve_one`), and a batch of targets on one arm (:func:`ik_batch`), as
:mod:`shrm.modules.rps3._arm_ik.iterate` (the rules of :mod:`shrm.arm.ik.reference`).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np
from numba import njit

from ....arm.ik.result import AT_LIMIT, MAX_ITER, OK, SINGULAR, START_FAILED, UNREACHABLE
from ....tolerances import IK_SECONDARY_ERROR
from ...ups_ps_rps._kernels.arm_ik.task import _error
from .chain import _columns, arm_frames_k
from .kin import NK
from .step import _blocking, _bounded_step, _limit_avoidance, _step_cap
from .trial import _line_search, _scaled_sigma, _start, module_scratch

#: the float scratch of :func:`_solve_one` for n modules, (name, shape) in its order
SCRATCH = (("K", ("n", NK)), ("nK", ("n", NK)), ("nlegs", ("n", 6)), ("nposes", ("n", 6)), ("dr", ("n", 6)),
           ("C", ("n", 6, 6)), ("B", (1, "n", 4, 4)), ("P", (1, "n", 4, 4)), ("nB", (1, "n", 4, 4)),
           ("nP", (1, "n", 4, 4)), ("A", (6, 6)), ("y", (6,)), ("e", (6,)), ("ne", (6,)), ("D", ("n", 6, 6)),
           ("Z", ("n", 6)), ("y2", (6,)), ("u2", (6,)), ("dr0", ("n", 6)), ("Ls", ("n", 3, 3)), ("G", (6, 12)))


@njit(cache=True)
def _scratch(n):
    """The arrays of :data:`SCRATCH` for n modules, in its order."""
    return (np.empty((n, NK)), np.empty((n, NK)), np.empty((n, 6)), np.empty((n, 6)), np.empty((n, 6)),
            np.empty((n, 6, 6)), np.empty((1, n, 4, 4)), np.empty((1, n, 4, 4)), np.empty((1, n, 4, 4)),
            np.empty((1, n, 4, 4)), np.empty((6, 6)), np.empty(6), np.empty(6), np.empty(6), np.empty((n, 6, 6)),
            np.empty((n, 6)), np.empty(6), np.empty(6), np.empty((n, 6)), np.empty((n, 3, 3)), np.empty((6, 12)))


@njit(cache=True, error_model="numpy")
def _solve_one(A, Bp, size, unit, ctw, stw, lo, hi, w, rho, target, full, tol_p, tol_o, max_iter, sing_tol, leg_step,
               ttol, legs, poses, end, sig, S, Sb, Wm, info):
    """arm_ik of one target, in place on legs, poses (n, 6) (the start on entry); the end pose
    (4, 4) and each module's sigma_min (n,) at the result into end, sig.  S: :func:`_scratch`,
    Sb: bool (n, 6) x 2, Wm: :func:`.trial.module_scratch`; info (6,) out: status
    (START_FAILED: the start poses do not track, info[4] the module), iterations, perr, oerr,
    singular module (-1), its sigma_min."""
    n = A.shape[0]
    K, nK, nlegs, nposes, dr, C, B, P, nB, nP, Am, y, e, ne, D, Z, y2, u2, dr0, Ls, G = S
    mean = 0.0
    for k in range(n):
        mean += size[k] / n
    free, blk = Sb
    m = 6 if full else 3
    bad = _start(A, Bp, size, unit, ttol, legs, poses, K, Wm)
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
        _columns(K, poses, B, P, rho, C, D, Ls, G)
        if it >= max_iter:  # at the cap with legs at limits blocking: AT_LIMIT, not MAX_ITER
            if _blocking(C, e, m, legs, lo, hi, blk):
                status = AT_LIMIT
            break
        if not _bounded_step(C, w, lo, hi, legs, e, m, free, Am, y, dr):
            status = AT_LIMIT if _blocking(C, e, m, legs, lo, hi, blk) else UNREACHABLE
            break
        plain = True
        if perr > IK_SECONDARY_ERROR * mean or oerr > IK_SECONDARY_ERROR:
            dr0[:] = dr
            plain = not _limit_avoidance(C, w, free, m, Am, lo, hi, legs, Z, y2, u2, dr)
        while True:
            cap = _step_cap(size, dr, leg_step)
            accepted, smod, ssig, np_, no_, nm = _line_search(
                A, Bp, size, unit, ctw, stw, target, full, rho, legs, poses, D, dr, lo, hi, cap, ttol, sing_tol,
                merit, nlegs, nposes, nK, nB, nP, ne, Wm)
            if accepted or plain:
                break
            dr[:] = dr0  # the step with the secondary motion failed: the plain step
            plain = True
        if not accepted:
            status = SINGULAR if smod >= 0 else (AT_LIMIT if _blocking(C, e, m, legs, lo, hi, blk) else UNREACHABLE)
            break
        # the trial's arrays become the current ones (swapped, not copied)
        legs, nlegs, poses, nposes, K, nK = nlegs, legs, nposes, poses, nK, K
        B, nB, P, nP, e, ne = nB, B, nP, P, ne, e
        perr, oerr, merit = np_, no_, nm
        it += 1
        smod = -1
    if it % 2:  # the result is in the scratch: into the caller's arrays
        nlegs[:] = legs
        nposes[:] = poses
    end[:] = P[0, n - 1]
    _scaled_sigma(size, K, sig, Wm)
    info[0], info[1], info[2], info[3], info[4], info[5] = status, it, perr, oerr, smod, ssig


@njit(cache=True, error_model="numpy")
def ik_batch(A, Bp, size, unit, ctw, stw, lo, hi, w, rho, targets, full, tol_p, tol_o, max_iter, sing_tol, leg_step,
             ttol, legs, poses, end, sig, info):
    """arm_ik of T targets (T, 4, 4) (position targets: the last column only, ``full`` False) of
    one arm of n 6-UPS modules (joints A, Bp (n, 6, 3) m, sizes, units of length, tracking
    tolerances ttol (n,) m, twist cos/sin ctw, stw (n,); bounds lo, hi (n, 6) m; weights w (n,);
    rho m/rad), in place on legs, poses (T, n, 6) (the starts on entry); out: end poses end
    (T, 4, 4), sigma_min sig (T, n), info (T, 6): status, iterations, position error (m),
    orientation error (rad), singular module, its sigma_min."""
    n = A.shape[0]
    S = _scratch(n)
    Sb = (np.empty((n, 6), np.bool_), np.empty((n, 6), np.bool_))
    Wm = module_scratch()
    for t in range(targets.shape[0]):
        _solve_one(A, Bp, size, unit, ctw, stw, lo, hi, w, rho, targets[t], full, tol_p, tol_o, max_iter, sing_tol,
                   leg_step, ttol, legs[t], poses[t], end[t], sig[t], S, Sb, Wm, info[t])
