"""Compiled assembly modes of one module from its 12 roots in w: everything of module_fk_all
after the root finder, stage by stage.

1. :func:`_sort_roots` -- Z = +/- sqrt(w) L, sorted as the numpy engine sorts them;
2. :func:`_root_flags` -- which roots are tried (near-real, loose);
3. :func:`_make_jobs` -- one polish job per tried root, shared by the two roots of a conjugate pair;
4. :func:`_polish_jobs` -- the best closed-form candidate of each job, then Newton;
5. :func:`_place_modes` -- each job's mode and its mirror into their root slots;
6. :func:`_careful_triggers` -- whether the module needs the careful path, and for which roots.

Scratch space: :mod:`.workspace`.  The stages index its flat arrays at the declared offsets
(``wk[JOB_Z + q]``) instead of slicing them: every view of an array costs an atomic reference
count increment and decrement, which numba cannot prune across these stages' branches (they were
tens per module, a tenth of the stage's time).  Imported only when numba is installed (extra ``fast``).
Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from ....numerics._kernels.angles import _wrap_in_range
from ....numerics._kernels.bind import compiled
from ....tolerances import CLOSE_ROOTS
from ..tolerances import DUPLICATE_FACTOR, PATIENCE, STEP_TOL
from ..polynomial import root_flags_cs, root_is_nonreal_cs
from .candidates import _candidate_residuals, _job_candidates, _start_z
from .careful import _careful
from .legs import _pose_distance, _residual
from .pairs import _root_after, _z_from_w
from .polish import _newton, _newton_first
from .workspace import (CAND_V, CAND_Z, CS, CS_END, CV, DX, DX_END, FX, FX_END, JAC, JAC_END, JOB_CS, JOB_DONE,
                        JOB_NEAR, JOB_OF, JOB_RES, JOB_X, JOB_Z, LOOSE, NEAR, NEAR_END, NONREAL, ORDER, ORDER_END,
                        PARTNER, POS, POS_END, SORT_A, SORT_B, SUSPECT, SUSPECT_END, TRIED, TRIED_END, TRIED_LIST,
                        VALID_LIST, X, X_END, ZI, ZR)

#: the shared root tests (polynomial.py), compiled
_nonreal = compiled(root_is_nonreal_cs, inline="always")
_flags = compiled(root_flags_cs, inline="always")


@njit(cache=True, inline="always")
def _sort_roots(L, wr, wi, roots, wk, wki, wkb):
    """Z = +/- sqrt(w) L of the 12 roots w into roots (24,), sorted by (non-real, real part,
    imaginary part) as polynomial._sort_roots; the slots ORDER (order[s]: the unsorted slot of
    sorted root s; unsorted slot u and u + 12 are mirrors) and POS (its inverse) of wki."""
    _z_from_w(wr, wi, L, wk)
    for u in range(24):
        wkb[NONREAL + u] = _nonreal(wk[ZR + u], wk[ZI + u], L)
    # sort the 12 roots +z (slot SORT_A), their mirrors -z (SORT_B) are then sorted in the
    # reverse order (negation reverses the (real, imag) order); merge the two within the
    # (non-real) key
    for u in range(12):
        wki[SORT_A + u] = u
    for a in range(1, 12):
        u = wki[SORT_A + a]
        nu, zru, ziu = wkb[NONREAL + u], wk[ZR + u], wk[ZI + u]
        b = a - 1
        while b >= 0:
            v = wki[SORT_A + b]
            if not _root_after(wkb[NONREAL + v], wk[ZR + v], wk[ZI + v], nu, zru, ziu):
                break
            wki[SORT_A + b + 1] = v
            b -= 1
        wki[SORT_A + b + 1] = u
    nrl = 0  # the real-group entries of A come first
    while nrl < 12 and not wkb[NONREAL + wki[SORT_A + nrl]]:
        nrl += 1
    for q in range(nrl):
        wki[SORT_B + q] = wki[SORT_A + nrl - 1 - q] + 12
    for q in range(nrl, 12):
        wki[SORT_B + q] = wki[SORT_A + 11 - (q - nrl)] + 12
    ia = 0
    ib = 0
    for q in range(24):
        take_b = ia >= 12
        if ia < 12 and ib < 12:
            v = wki[SORT_A + ia]
            u = wki[SORT_B + ib]
            take_b = _root_after(wkb[NONREAL + v], wk[ZR + v], wk[ZI + v], wkb[NONREAL + u], wk[ZR + u], wk[ZI + u])
        if take_b:
            wki[ORDER + q] = wki[SORT_B + ib]
            ib += 1
        else:
            wki[ORDER + q] = wki[SORT_A + ia]
            ia += 1
    for s in range(24):
        u = wki[ORDER + s]
        wki[POS + u] = s
        roots[s] = complex(wk[ZR + u], wk[ZI + u])


@njit(cache=True, inline="always")
def _root_flags(L, roots, imag_tol, loose_imag_tol, wkb):
    """The slots NEAR and LOOSE of wkb: near[s] and loose[s] of polynomial.root_flags_cs; of a
    loose conjugate pair the root with Im Z >= 0 is tried (loose), the other one (slot PARTNER)
    only when the first gave a mode (:func:`_partner_jobs`)."""
    for s in range(24):
        zr_, zi_ = roots[s].real, roots[s].imag
        # a cluster of real roots may come out of the root finder as complex pairs with
        # |Im Z| above imag_tol: those are tried too, a failure is no alarm
        near, lo = _flags(zr_, zi_, L, imag_tol, loose_imag_tol)
        wkb[NEAR + s] = near
        wkb[LOOSE + s] = lo & (zi_ >= 0.0)
        wkb[PARTNER + s] = lo & (zi_ < 0.0)


@njit(cache=True, inline="always")
def _add_job(wk, wki, wkb, i, nj, z0, near):
    """w-root i into the job of start z0 (and near-real flag) among the nj jobs so far (slots
    JOB_Z, JOB_NEAR), or into a new one: roots with the same start share a job (bit for bit the
    same result).  Sets JOB_OF[i]; returns the number of jobs."""
    for q in range(nj):
        if wk[JOB_Z + q] == z0 and wkb[JOB_NEAR + q] == near:
            wki[JOB_OF + i] = q
            return nj
    wk[JOB_Z + nj] = z0
    wkb[JOB_NEAR + nj] = near
    wki[JOB_OF + i] = nj
    return nj + 1


@njit(cache=True, inline="always")
def _make_jobs(roots, wk, wki, wkb):
    """One polish job per tried root of the 12 in w (JOB_OF[i], -1 if not tried), from Z =
    polynomial.start_z_cs (Re Z for a near-real root; Re Z + Im Z for a loose one, so that a
    loose pair's partner (:func:`_partner_jobs`) starts on the other side of Re Z).  Returns the
    number of jobs."""
    nj = 0
    for i in range(12):
        wki[JOB_OF + i] = -1
        s = wki[POS + i]
        near = wkb[NEAR + s]
        if near or wkb[LOOSE + s]:
            nj = _add_job(wk, wki, wkb, i, nj, _start_z(roots[s].real, roots[s].imag, near), near)
    return nj


@njit(cache=True, inline="always")
def _partner_jobs(roots, valid, wk, wki, wkb):
    """Jobs (as :func:`_make_jobs`) for the partner roots of the loose pairs whose first root
    gave a mode: such a pair may be two close real roots pushed off the axis by rounding, whose
    second mode lies on the other side of Re Z (from Re Z + Im Z, Im Z < 0).  A partner given a
    job counts as loose (tried) from then on.  Returns the number of jobs."""
    nj = 0
    for i in range(12):
        wki[JOB_OF + i] = -1
        s = wki[POS + i]
        if not wkb[PARTNER + s]:
            continue
        found = False
        for t in range(24):
            if wkb[LOOSE + t] and valid[t] and roots[t].real == roots[s].real and roots[t].imag == -roots[s].imag:
                found = True
        if found:
            wkb[LOOSE + s] = True
            nj = _add_job(wk, wki, wkb, i, nj, _start_z(roots[s].real, roots[s].imag, False), False)
    return nj


@njit(cache=True)
def _newton_job(L, l, r1, r2, r3, q, max_iter, wk, wkb):
    """_newton for job q from its best candidate (the jobs the first step did not finish):
    result (Z, beta, lambda) into its JOB_X entries, residual into JOB_RES[q].  Always at least
    one step: a tiny leg residual is no tiny pose error near a singularity
    (tests/test_module_fk.py, round trip)."""
    x = wk[X:X_END]
    cs = wk[CS:CS_END]
    x[0] = wk[JOB_Z + q]
    x[1] = math.atan2(wk[JOB_CS + 12 + q], wk[JOB_CS + q])
    x[2] = math.atan2(wk[JOB_CS + 36 + q], wk[JOB_CS + 24 + q])
    for k in range(4):
        cs[k] = wk[JOB_CS + k * 12 + q]
    wk[JOB_RES + q] = _newton(L, l, r1, r2, r3, x, cs, max_iter, STEP_TOL, wk[JAC:JAC_END], wk[FX:FX_END],
                              wk[DX:DX_END], 0 if wkb[JOB_NEAR + q] else PATIENCE)
    wk[JOB_X + q] = x[0]
    wk[JOB_X + 12 + q] = x[1]
    wk[JOB_X + 24 + q] = x[2]


@njit(cache=True, inline="always")
def _polish_jobs(L, l, r1, r2, r3, nj, max_iter, wk, wkb):
    """The jobs stage by stage (short independent iterations, which the processor overlaps):
    the best of each job's six closed-form candidates, its angles, the first Newton step of
    all jobs at once, then _newton for the jobs it did not finish.  Results (Z, beta, lambda)
    in the rows of JOB_X, residuals in JOB_RES."""
    for q in range(nj):
        _job_candidates(L, l, r1, r2, r3, wk[JOB_Z + q], q, wk, wk, CAND_Z, CAND_V)
    _candidate_residuals(L, l, r1, r2, r3, wk, wk, 6 * nj, CAND_Z, CAND_V)
    for q in range(nj):
        # the candidate with the smallest residual (the first of equals; the first one if
        # every residual is NaN), as module_fk_all
        best = 6 * q
        bres = np.inf
        for k in range(6 * q, 6 * q + 6):
            if wk[CAND_V + 4 * CV + k] < bres:
                bres = wk[CAND_V + 4 * CV + k]
                best = k
        for i in range(4):
            wk[JOB_CS + i * 12 + q] = wk[CAND_V + i * CV + best]
    for q in range(nj):
        wk[JOB_X + 12 + q] = math.atan2(wk[JOB_CS + 12 + q], wk[JOB_CS + q])
        wk[JOB_X + 24 + q] = math.atan2(wk[JOB_CS + 36 + q], wk[JOB_CS + 24 + q])
    for q in range(nj):
        wk[JOB_X + q] = wk[JOB_Z + q]
        wk[JOB_DONE + q] = 0.0
    if max_iter >= 1:
        _newton_first(L, l, r1, r2, r3, wk, wk, wk, wk, nj, STEP_TOL, JOB_X, JOB_CS, JOB_RES, JOB_DONE)
    for q in range(nj):
        if wk[JOB_DONE + q] != 0.0:
            wk[JOB_X + 12 + q] = _wrap_in_range(wk[JOB_X + 12 + q])
            wk[JOB_X + 24 + q] = _wrap_in_range(wk[JOB_X + 24 + q])
        else:
            _newton_job(L, l, r1, r2, r3, q, max_iter, wk, wkb)


@njit(cache=True, inline="always")
def _place_modes(L, l, r1, r2, r3, tol, loose_reach, roots, wk, wki, wkb, poses, valid, resid):
    """Each tried root's job result into its slot when within tol (a loose root's only when
    within loose_reach |Im Z| of Re Z), and its exact mirror (-Z, -beta, -lambda) into the
    mirror root's slot (the leg equations, the candidates and the Newton steps are odd in
    the pose).  Slots of roots without a job are left as they are.  Returns True when a
    near-real root or a mirror did not give a mode."""
    failed = False
    for i in range(12):
        q = wki[JOB_OF + i]
        if q < 0:
            continue
        s = wki[POS + i]
        sm = wki[POS + i + 12]
        x0, x1, x2, rx = wk[JOB_X + q], wk[JOB_X + 12 + q], wk[JOB_X + 24 + q], wk[JOB_RES + q]
        near = wkb[NEAR + s]
        if rx <= tol and (near or abs(x0 - roots[s].real) <= loose_reach * abs(roots[s].imag)):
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
        elif near:
            failed = True
    return failed


@njit(cache=True, inline="always")
def _careful_triggers(L, dedupe_tol, roots, poses, valid, wki, wkb):
    """The careful-path triggers of module_fk_all besides a failed root: two slots holding the
    same mode, two tried roots close together unless both are near-real and polished (to
    different modes).  Marks the w-roots involved in the slot SUSPECT of wkb (the careful path
    polishes all six candidates of each of them; near-real roots that did not polish are
    suspect from the start) and TRIED (the roots whose candidates are tried).  Returns True if
    triggered."""
    for i in range(12):
        s = wki[POS + i]
        wkb[SUSPECT + i] = wkb[NEAR + s] & (not (valid[s] & valid[wki[POS + i + 12]]))
    for s in range(24):  # tried: near-real and loose roots, and the mirrors of loose ones
        wkb[TRIED + s] = wkb[NEAR + s] | wkb[LOOSE + s] | wkb[LOOSE + wki[POS + (wki[ORDER + s] + 12) % 24]]
    careful = False
    nv = 0
    nnr = 0
    for s in range(24):  # the lists without branches (an entry past the end is overwritten)
        wki[VALID_LIST + nv] = s
        nv += 1 if valid[s] else 0
        wki[TRIED_LIST + nnr] = s
        nnr += 1 if wkb[TRIED + s] else 0
    lim2 = (DUPLICATE_FACTOR * dedupe_tol * L) ** 2
    for a in range(nv):
        s = wki[VALID_LIST + a]
        for b in range(a + 1, nv):
            t = wki[VALID_LIST + b]
            if (poses[s, 0] - poses[t, 0]) ** 2 < lim2:
                if _pose_distance(poses[s, 0], poses[s, 1], poses[s, 2],
                                  poses[t, 0], poses[t, 1], poses[t, 2], L) < DUPLICATE_FACTOR * dedupe_tol:
                    careful = True
                    # a loose try that met a near-real root's mode: only the loose root is
                    # suspect (the near-real one has polished)
                    if wkb[NEAR + s] or not wkb[NEAR + t]:
                        wkb[SUSPECT + wki[ORDER + t] % 12] = True
                    if wkb[NEAR + t] or not wkb[NEAR + s]:
                        wkb[SUSPECT + wki[ORDER + s] % 12] = True
    cl2 = (CLOSE_ROOTS * L) ** 2
    for a in range(nnr):
        s = wki[TRIED_LIST + a]
        for b in range(a + 1, nnr):
            t = wki[TRIED_LIST + b]
            dr = roots[s].real - roots[t].real
            di = roots[s].imag - roots[t].imag
            # two close near-real roots that both polished, to different modes (no dup above),
            # have given what a double root can give; anything else is suspect
            if dr * dr + di * di < cl2 and not (wkb[NEAR + s] and wkb[NEAR + t] and valid[s] and valid[t]):
                careful = True
                wkb[SUSPECT + wki[ORDER + s] % 12] = True
                wkb[SUSPECT + wki[ORDER + t] % 12] = True
    return careful


@njit(cache=True)
def _modes_from_w(L, l, r1, r2, r3, wr, wi, tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter,
                  roots, poses, valid, resid, wk, wki, wkb, cw, ci):
    """Everything of module_fk_all after the roots in w, for one module: roots (24,), poses
    (24, 3), valid (24,), resid (24,) are its outputs; wk, wki, wkb (MODE_FLOATS, MODE_INTS,
    MODE_BOOLS) and cw, ci (CAREFUL_FLOATS, CAREFUL_INTS) its scratch space (:mod:`.workspace`)."""
    _sort_roots(L, wr, wi, roots, wk, wki, wkb)
    _root_flags(L, roots, imag_tol, loose_imag_tol, wkb)
    for s in range(24):
        valid[s] = False
        resid[s] = np.nan
        for k in range(3):
            poses[s, k] = np.nan
    nj = _make_jobs(roots, wk, wki, wkb)
    _polish_jobs(L, l, r1, r2, r3, nj, max_iter, wk, wkb)
    failed = _place_modes(L, l, r1, r2, r3, tol, loose_reach, roots, wk, wki, wkb, poses, valid, resid)
    nj = _partner_jobs(roots, valid, wk, wki, wkb)
    if nj > 0:
        _polish_jobs(L, l, r1, r2, r3, nj, max_iter, wk, wkb)
        _place_modes(L, l, r1, r2, r3, tol, loose_reach, roots, wk, wki, wkb, poses, valid, resid)
    careful = _careful_triggers(L, dedupe_tol, roots, poses, valid, wki, wkb)
    if careful or failed:  # (the rare path: its views of the workspace are made here only)
        _careful(L, l, r1, r2, r3, roots, wki[POS:POS_END], wki[ORDER:ORDER_END], wkb[TRIED:TRIED_END],
                 wkb[NEAR:NEAR_END], wkb[SUSPECT:SUSPECT_END], tol, dedupe_tol, max_iter, poses, valid, resid, cw, ci)
