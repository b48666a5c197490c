"""Compiled assembly modes of one module from its 12 roots in w: everything of module_fk_all
after the root finder, stage by stage.

1. :func:`_sort_roots` -- Z = +/- sqrt(w) L, sorted as the numpy engine sorts them;
2. :func:`_root_flags` -- which roots are tried (near-real, loose);
3. :func:`_make_jobs` -- one polish job per tried root, shared by the two roots of a conjugate pair;
4. :func:`_polish_jobs` -- the best closed-form candidate of each job, then Newton;
5. :func:`_place_modes` -- each job's mode and its mirror into their root slots;
6. :func:`_careful_triggers` -- whether the module needs the careful path, and for which roots.

Scratch space: :mod:`.workspace`.  Imported only when numba is installed (extra ``fast``).
Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ....numerics._kernels.angles import _wrap_in_range
from ....numerics._kernels.bind import compiled
from ....tolerances import CLOSE_ROOTS, DUPLICATE_FACTOR, PATIENCE, STEP_TOL
from ..polynomial import root_flags_cs, root_is_nonreal_cs
from .candidates import _candidate_residuals, _job_candidates, _start_z
from .careful import _careful
from .legs import _pose_distance, _residual
from .pairs import _root_after, _z_from_w
from .polish import _newton, _newton_first
from .workspace import (CAND_V, CAND_V_END, CAND_Z, CAND_Z_END, CS, CS_END, CV, DX, DX_END, FX, FX_END, JAC,
                        JAC_END, JOB_CS, JOB_CS_END, JOB_DONE, JOB_DONE_END, JOB_NEAR, JOB_NEAR_END, JOB_OF,
                        JOB_OF_END, JOB_RES, JOB_RES_END, JOB_X, JOB_X_END, JOB_Z, JOB_Z_END, LOOSE, LOOSE_END, NEAR,
                        PARTNER, PARTNER_END,
                        NEAR_END, NONREAL, NONREAL_END, ORDER, ORDER_END, POS, POS_END, SORT_A, SORT_A_END, SORT_B,
                        SORT_B_END, SUSPECT, SUSPECT_END, TRIED, TRIED_END, TRIED_LIST, TRIED_LIST_END, VALID_LIST,
                        VALID_LIST_END, X, X_END, ZI, ZI_END, ZR, ZR_END)

#: the shared root tests (polynomial.py), compiled
_nonreal = compiled(root_is_nonreal_cs, inline="always")
_flags = compiled(root_flags_cs, inline="always")


@njit(cache=True, inline="always")
def _sort_roots(L, wr, wi, roots, order, pos, wk, wki, wkb):
    """Z = +/- sqrt(w) L of the 12 roots w into roots (24,), sorted by (non-real, real part,
    imaginary part) as polynomial._sort_roots; order (order[s]: the unsorted slot of
    sorted root s; unsorted slot u and u + 12 are mirrors) and pos (its inverse)."""
    Zr = wk[ZR:ZR_END]
    Zi = wk[ZI:ZI_END]
    _z_from_w(wr, wi, L, Zr, Zi)
    nonreal = wkb[NONREAL:NONREAL_END]
    for u in range(24):
        nonreal[u] = _nonreal(Zr[u], Zi[u], L)
    # sort the 12 roots +z, their mirrors -z are then sorted in the reverse order (negation
    # reverses the (real, imag) order); merge the two within the (non-real) key
    A = wki[SORT_A:SORT_A_END]
    for u in range(12):
        A[u] = u
    for a in range(1, 12):
        u = A[a]
        b = a - 1
        while b >= 0 and _root_after(A[b], u, nonreal, Zr, Zi):
            A[b + 1] = A[b]
            b -= 1
        A[b + 1] = u
    nrl = 0  # the real-group entries of A come first
    while nrl < 12 and not nonreal[A[nrl]]:
        nrl += 1
    B = wki[SORT_B:SORT_B_END]
    for q in range(nrl):
        B[q] = A[nrl - 1 - q] + 12
    for q in range(nrl, 12):
        B[q] = A[11 - (q - nrl)] + 12
    ia = 0
    ib = 0
    for q in range(24):
        if ib >= 12:
            order[q] = A[ia]
            ia += 1
        elif ia >= 12:
            order[q] = B[ib]
            ib += 1
        elif _root_after(A[ia], B[ib], nonreal, Zr, Zi):
            order[q] = B[ib]
            ib += 1
        else:
            order[q] = A[ia]
            ia += 1
    for s in range(24):
        pos[order[s]] = s
        roots[s] = complex(Zr[order[s]], Zi[order[s]])


@njit(cache=True, inline="always")
def _root_flags(L, roots, imag_tol, loose_imag_tol, near, loose, partner):
    """near[s] and loose[s] of polynomial.root_flags_cs: of a loose conjugate pair the root
    with Im Z >= 0 is tried (loose), the other one (partner) only when the first gave a mode
    (:func:`_partner_jobs`)."""
    for s in range(24):
        zr_, zi_ = roots[s].real, roots[s].imag
        # a cluster of real roots may come out of the root finder as complex pairs with
        # |Im Z| above imag_tol: those are tried too, a failure is no alarm
        near[s], lo = _flags(zr_, zi_, L, imag_tol, loose_imag_tol)
        loose[s] = lo & (zi_ >= 0.0)
        partner[s] = lo & (zi_ < 0.0)


@njit(cache=True, inline="always")
def _make_jobs(roots, pos, near, loose, jZ, jnear, jobof):
    """One polish job per tried root of the 12 in w (jobof[i], -1 if not tried), from Z =
    polynomial.start_z_cs (Re Z for a near-real root; Re Z + Im Z for a loose one, so that a
    loose pair's partner (:func:`_partner_jobs`) starts on the other side of Re Z); roots with
    the same start share a job (bit for bit the same result).  Returns the number of jobs."""
    nj = 0
    for i in range(12):
        jobof[i] = -1
        s = pos[i]
        if not (near[s] or loose[s]):
            continue
        z0 = _start_z(roots[s].real, roots[s].imag, near[s])
        for q in range(nj):
            if jZ[q] == z0 and jnear[q] == near[s]:
                jobof[i] = q
                break
        if jobof[i] < 0:
            jZ[nj] = z0
            jnear[nj] = near[s]
            jobof[i] = nj
            nj += 1
    return nj


@njit(cache=True, inline="always")
def _partner_jobs(roots, pos, loose, partner, valid, jZ, jnear, jobof):
    """Jobs (as :func:`_make_jobs`) for the partner roots of the loose pairs whose first root
    gave a mode: such a pair may be two close real roots pushed off the axis by rounding, whose
    second mode lies on the other side of Re Z (from Re Z + Im Z, Im Z < 0).  A partner given a
    job counts as loose (tried) from then on.  Returns the number of jobs."""
    nj = 0
    for i in range(12):
        jobof[i] = -1
        s = pos[i]
        if not partner[s]:
            continue
        found = False
        for t in range(24):
            if loose[t] and valid[t] and roots[t].real == roots[s].real and roots[t].imag == -roots[s].imag:
                found = True
        if not found:
            continue
        loose[s] = True
        z0 = _start_z(roots[s].real, roots[s].imag, False)
        for q in range(nj):
            if jZ[q] == z0:
                jobof[i] = q
                break
        if jobof[i] < 0:
            jZ[nj] = z0
            jnear[nj] = False
            jobof[i] = nj
            nj += 1
    return nj


@njit(cache=True, inline="always")
def _polish_jobs(L, l, r1, r2, r3, nj, max_iter, jZ, jnear, jx, jr, wk):
    """The jobs stage by stage (short independent iterations, which the processor overlaps):
    the best of each job's six closed-form candidates, its angles, the first Newton step of
    all jobs at once, then _newton for the jobs it did not finish.  Results (Z, beta, lambda)
    in the rows of jx, residuals in jr."""
    jc = wk[JOB_CS:JOB_CS_END]
    jdone = wk[JOB_DONE:JOB_DONE_END]
    cz = wk[CAND_Z:CAND_Z_END]
    cv = wk[CAND_V:CAND_V_END]
    for q in range(nj):
        _job_candidates(L, l, r1, r2, r3, jZ[q], q, cz, cv)
    _candidate_residuals(L, l, r1, r2, r3, cz, cv, 6 * nj)
    for q in range(nj):
        # the candidate with the smallest residual (the first of equals; the first one if
        # every residual is NaN), as module_fk_all
        best = 6 * q
        bres = np.inf
        for k in range(6 * q, 6 * q + 6):
            if cv[4 * CV + k] < bres:
                bres = cv[4 * CV + k]
                best = k
        for i in range(4):
            jc[i * 12 + q] = cv[i * CV + best]
    for q in range(nj):
        jx[12 + q] = math.atan2(jc[12 + q], jc[q])
        jx[24 + q] = math.atan2(jc[36 + q], jc[24 + q])
    for q in range(nj):
        jx[q] = jZ[q]
        jdone[q] = 0.0
    if max_iter >= 1:
        _newton_first(L, l, r1, r2, r3, jx, jc, jr, jdone, nj, STEP_TOL)
    x = wk[X:X_END]
    cs = wk[CS:CS_END]
    J = wk[JAC:JAC_END]
    f = wk[FX:FX_END]
    dx = wk[DX:DX_END]
    for q in range(nj):
        if jdone[q] != 0.0:
            jx[12 + q] = _wrap_in_range(jx[12 + q])
            jx[24 + q] = _wrap_in_range(jx[24 + q])
            continue
        # Always at least one step: a tiny leg residual is no tiny pose error near a
        # singularity (tests/test_module_fk.py, round trip)
        x[0] = jZ[q]
        x[1] = math.atan2(jc[12 + q], jc[q])
        x[2] = math.atan2(jc[36 + q], jc[24 + q])
        for k in range(4):
            cs[k] = jc[k * 12 + q]
        jr[q] = _newton(L, l, r1, r2, r3, x, cs, max_iter, STEP_TOL, J, f, dx, 0 if jnear[q] else PATIENCE)
        jx[q] = x[0]
        jx[12 + q] = x[1]
        jx[24 + q] = x[2]


@njit(cache=True, inline="always")
def _place_modes(L, l, r1, r2, r3, tol, loose_reach, roots, pos, near, jobof, jx, jr, poses, valid, resid):
    """Each tried root's job result into its slot when within tol (a loose root's only when
    within loose_reach |Im Z| of Re Z), and its exact mirror (-Z, -beta, -lambda) into the
    mirror root's slot (the leg equations, the candidates and the Newton steps are odd in
    the pose).  Slots of roots without a job are left as they are.  Returns True when a
    near-real root or a mirror did not give a mode."""
    failed = False
    for i in range(12):
        q = jobof[i]
        if q < 0:
            continue
        s = pos[i]
        sm = pos[i + 12]
        x0, x1, x2, rx = jx[q], jx[12 + q], jx[24 + q], jr[q]
        if rx <= tol and (near[s] or abs(x0 - roots[s].real) <= loose_reach * abs(roots[s].imag)):
            valid[s] = True
            resid[s] = rx
            poses[s, 0] = x0
            poses[s, 1] = x1
            poses[s, 2] = x2
            m1 = _wrap_in_range(-x1)
            m2 = _wrap_in_range(-x2)
            rm = rx
            if m1 != -x1 or m2 != -x2:
                rm = _residual(L, l, r1, r2, r3, -x0, m1, m2)
            if rm <= tol:
                valid[sm] = True
                resid[sm] = rm
                poses[sm, 0] = -x0
                poses[sm, 1] = m1
                poses[sm, 2] = m2
            else:
                failed = True
        elif near[s]:
            failed = True
    return failed


@njit(cache=True, inline="always")
def _careful_triggers(L, dedupe_tol, roots, order, pos, near, loose, poses, valid, suspect, tried, wki):
    """The careful-path triggers of module_fk_all besides a failed root: two slots holding the
    same mode, two tried roots close together unless both are near-real and polished (to
    different modes).  Marks the w-roots involved in ``suspect`` (the careful path polishes
    all six candidates of each of them; near-real roots that did not polish are suspect from
    the start) and ``tried`` (the roots whose candidates are tried).  Returns True if triggered."""
    for i in range(12):
        suspect[i] = near[pos[i]] & (not (valid[pos[i]] & valid[pos[i + 12]]))
    for s in range(24):  # tried: near-real and loose roots, and the mirrors of loose ones
        tried[s] = near[s] | loose[s] | loose[pos[(order[s] + 12) % 24]]
    careful = False
    iv = wki[VALID_LIST:VALID_LIST_END]
    inr = wki[TRIED_LIST:TRIED_LIST_END]
    nv = 0
    nnr = 0
    for s in range(24):  # the lists without branches (an entry past the end is overwritten)
        iv[nv] = s
        nv += 1 if valid[s] else 0
        inr[nnr] = s
        nnr += 1 if tried[s] else 0
    lim2 = (DUPLICATE_FACTOR * dedupe_tol * L) ** 2
    for a in range(nv):
        s = iv[a]
        for b in range(a + 1, nv):
            t = iv[b]
            if (poses[s, 0] - poses[t, 0]) ** 2 < lim2:
                if _pose_distance(poses[s, 0], poses[s, 1], poses[s, 2],
                                  poses[t, 0], poses[t, 1], poses[t, 2], L) < DUPLICATE_FACTOR * dedupe_tol:
                    careful = True
                    # a loose try that met a near-real root's mode: only the loose root is
                    # suspect (the near-real one has polished)
                    if near[s] or not near[t]:
                        suspect[order[t] % 12] = True
                    if near[t] or not near[s]:
                        suspect[order[s] % 12] = True
    cl2 = (CLOSE_ROOTS * L) ** 2
    for a in range(nnr):
        s = inr[a]
        for b in range(a + 1, nnr):
            t = inr[b]
            dr = roots[s].real - roots[t].real
            di = roots[s].imag - roots[t].imag
            # two close near-real roots that both polished, to different modes (no dup above),
            # have given what a double root can give; anything else is suspect
            if dr * dr + di * di < cl2 and not (near[s] and near[t] and valid[s] and valid[t]):
                careful = True
                suspect[order[s] % 12] = True
                suspect[order[t] % 12] = True
    return careful


@njit(cache=True)
def _modes_from_w(L, l, r1, r2, r3, wr, wi, tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter,
                  roots, poses, valid, resid, wk, wki, wkb, cw, ci):
    """Everything of module_fk_all after the roots in w, for one module: roots (24,), poses
    (24, 3), valid (24,), resid (24,) are its outputs; wk, wki, wkb (MODE_FLOATS, MODE_INTS,
    MODE_BOOLS) and cw, ci (CAREFUL_FLOATS, CAREFUL_INTS) its scratch space (:mod:`.workspace`)."""
    order = wki[ORDER:ORDER_END]
    pos = wki[POS:POS_END]
    _sort_roots(L, wr, wi, roots, order, pos, wk, wki, wkb)
    near = wkb[NEAR:NEAR_END]
    loose = wkb[LOOSE:LOOSE_END]
    partner = wkb[PARTNER:PARTNER_END]
    _root_flags(L, roots, imag_tol, loose_imag_tol, near, loose, partner)
    for s in range(24):
        valid[s] = False
        resid[s] = np.nan
        for k in range(3):
            poses[s, k] = np.nan
    jobof = wki[JOB_OF:JOB_OF_END]
    jZ = wk[JOB_Z:JOB_Z_END]
    jnear = wkb[JOB_NEAR:JOB_NEAR_END]
    jx = wk[JOB_X:JOB_X_END]
    jr = wk[JOB_RES:JOB_RES_END]
    nj = _make_jobs(roots, pos, near, loose, jZ, jnear, jobof)
    _polish_jobs(L, l, r1, r2, r3, nj, max_iter, jZ, jnear, jx, jr, wk)
    failed = _place_modes(L, l, r1, r2, r3, tol, loose_reach, roots, pos, near, jobof, jx, jr, poses, valid, resid)
    nj = _partner_jobs(roots, pos, loose, partner, valid, jZ, jnear, jobof)
    if nj > 0:
        _polish_jobs(L, l, r1, r2, r3, nj, max_iter, jZ, jnear, jx, jr, wk)
        _place_modes(L, l, r1, r2, r3, tol, loose_reach, roots, pos, near, jobof, jx, jr, poses, valid, resid)
    suspect = wkb[SUSPECT:SUSPECT_END]
    tried = wkb[TRIED:TRIED_END]
    careful = _careful_triggers(L, dedupe_tol, roots, order, pos, near, loose, poses, valid, suspect, tried, wki)
    if careful or failed:
        _careful(L, l, r1, r2, r3, roots, pos, order, tried, near, suspect, tol, dedupe_tol, max_iter, poses, valid, resid,
                 cw, ci)
