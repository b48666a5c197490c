"""Compiled assembly modes of one module from its 12 roots in w (everything of module_fk_all
after the root finder).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

import numpy as np
from numba import njit

from .candidates import CV, _candidate_residuals, _job_candidates
from .careful import _careful
from .legs import _pose_distance, _residual
from .pairs import _root_after, _z_from_w
from .polish import PATIENCE, _newton, _newton_first
from ....numerics._kernels.angles import _wrap_in_range


#: workspace sizes of _modes_from_w (floats, ints, booleans) and where its candidate rows start
WK_CZ = 280


WK_CV = WK_CZ + 72


WK_FLOATS = WK_CV + 5 * 72


WK_INTS = 132


WK_BOOLS = 132


@njit(cache=True)
def _modes_from_w(L, l, r1, r2, r3, wr, wi, tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter,
                  roots, poses, valid, resid, wk, wki, wkb, cw, ci):
    """Everything of module_fk_all after the roots in w, for one module."""
    # Z = +/- sqrt(w) L, slot u and u + 12 are mirrors
    Zr = wk[64:88]
    Zi = wk[88:112]
    _z_from_w(wr, wi, L, Zr, Zi)
    # sort by (non-real, real, imag) as module_fk._sort_roots
    nonreal = wkb[0:24]
    L2 = L * L
    for u in range(24):
        nonreal[u] = Zi[u] * Zi[u] > 1e-12 * max(Zr[u] * Zr[u] + Zi[u] * Zi[u], L2)
    # sort the 12 roots +z, their mirrors -z are then sorted in the reverse order (negation
    # reverses the (real, imag) order); merge the two within the (non-real) key
    A = wki[48:60]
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
    B = wki[108:120]
    for q in range(nrl):
        B[q] = A[nrl - 1 - q] + 12
    for q in range(nrl, 12):
        B[q] = A[11 - (q - nrl)] + 12
    order = wki[0:24]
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
    pos = wki[24:48]
    for s in range(24):
        pos[order[s]] = s
        roots[s] = complex(Zr[order[s]], Zi[order[s]])
    near = wkb[24:48]
    loose = wkb[60:84]
    it2 = imag_tol * imag_tol
    lt2 = max(it2, loose_imag_tol * loose_imag_tol)
    for s in range(24):
        zr_, zi_ = roots[s].real, roots[s].imag
        a2 = max(zr_ * zr_ + zi_ * zi_, L2)
        near[s] = zi_ * zi_ <= it2 * a2
        # a cluster of real roots may come out of the root finder as complex pairs with
        # |Im Z| above imag_tol: those (one of each pair) are tried too, a failure is no alarm
        loose[s] = (not near[s]) & (zi_ >= 0.0) & (zi_ * zi_ <= lt2 * a2)
    for s in range(24):
        valid[s] = False
        resid[s] = np.nan
        for k in range(3):
            poses[s, k] = np.nan
    x = wk[30:33]
    cs = wk[33:37]
    J = wk[37:46]
    f = wk[46:49]
    dx = wk[49:52]
    failed = False
    # one polish job per tried root; the two roots of a conjugate pair have the same real
    # part, hence the same candidates and the same polish: the second one shares the first
    # one's job (bit for bit the same result)
    jZ = wk[160:172]
    jc = wk[172:220]  # rows of 12: cos beta, sin beta, cos lambda, sin lambda
    jx = wk[220:256]  # rows of 12: Z, beta, lambda
    jr = wk[256:268]
    jnear = wkb[108:120]
    jobof = wki[120:132]
    nj = 0
    for i in range(12):
        jobof[i] = -1
        s = pos[i]
        if not (near[s] or loose[s]):
            continue
        for q in range(nj):
            if jZ[q] == roots[s].real and jnear[q] == near[s]:
                jobof[i] = q
                break
        if jobof[i] < 0:
            jZ[nj] = roots[s].real
            jnear[nj] = near[s]
            jobof[i] = nj
            nj += 1
    # the jobs stage by stage (short independent iterations, which the processor overlaps):
    # the best of the six closed-form candidates, its angles, the first Newton step
    cz = wk[WK_CZ:WK_CZ + CV]
    cv = wk[WK_CV:WK_CV + 5 * CV]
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
    jdone = wk[268:280]
    for q in range(nj):
        jx[q] = jZ[q]
        jdone[q] = 0.0
    if max_iter >= 1:
        _newton_first(L, l, r1, r2, r3, jx, jc, jr, jdone, nj, 1e-15)
    for q in range(nj):
        if jdone[q] != 0.0:
            jx[12 + q] = _wrap_in_range(jx[12 + q])
            jx[24 + q] = _wrap_in_range(jx[24 + q])
            continue
        # the mirror root's polish is exactly the mirror of this one (the leg equations,
        # the candidates and the Newton steps are odd-symmetric in (Z, beta, lambda)).
        # Always at least one step: a tiny leg residual is no tiny pose error near a
        # singularity (tests/test_module_fk.py, round trip)
        x[0] = jZ[q]
        x[1] = math.atan2(jc[12 + q], jc[q])
        x[2] = math.atan2(jc[36 + q], jc[24 + q])
        for k in range(4):
            cs[k] = jc[k * 12 + q]
        jr[q] = _newton(L, l, r1, r2, r3, x, cs, max_iter, 1e-15, J, f, dx, 0 if jnear[q] else PATIENCE)
        jx[q] = x[0]
        jx[12 + q] = x[1]
        jx[24 + q] = x[2]
    for i in range(12):
        q = jobof[i]
        if q < 0:
            continue
        s = pos[i]
        sm = pos[i + 12]
        x0, x1, x2, rx = jx[q], jx[12 + q], jx[24 + q], jr[q]
        # a loose root's mode counts only near the root (module_fk_all, loose_reach)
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
    # careful path triggers (module_fk_all): a near-real root that did not polish, two slots
    # holding the same mode, two tried roots close together unless both are near-real and
    # polished (to different modes).  The w-roots involved are "suspect": the careful path
    # polishes all six candidates of each of them.
    suspect = wkb[48:60]
    for i in range(12):
        suspect[i] = near[pos[i]] & (not (valid[pos[i]] & valid[pos[i + 12]]))
    tried = wkb[84:108]  # the roots whose candidates are tried: near-real and loose (+ mirrors)
    for s in range(24):
        tried[s] = near[s] | loose[s] | loose[pos[(order[s] + 12) % 24]]
    careful = failed
    iv = wki[60:84]
    inr = wki[84:108]
    nv = 0
    nnr = 0
    for s in range(24):  # the lists without branches (an entry past the end is overwritten)
        iv[nv] = s
        nv += 1 if valid[s] else 0
        inr[nnr] = s
        nnr += 1 if tried[s] else 0
    lim2 = (1e3 * dedupe_tol * L) ** 2
    for a in range(nv):
        s = iv[a]
        for b in range(a + 1, nv):
            t = iv[b]
            if (poses[s, 0] - poses[t, 0]) ** 2 < lim2:
                if _pose_distance(poses[s, 0], poses[s, 1], poses[s, 2],
                                  poses[t, 0], poses[t, 1], poses[t, 2], L) < 1e3 * dedupe_tol:
                    careful = True
                    # a loose try that met a near-real root's mode: only the loose root is
                    # suspect (the near-real one has polished)
                    if near[s] or not near[t]:
                        suspect[order[t] % 12] = True
                    if near[t] or not near[s]:
                        suspect[order[s] % 12] = True
    cl2 = (1e-3 * L) ** 2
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
    if careful:
        _careful(L, l, r1, r2, r3, roots, pos, order, tried, suspect, tol, dedupe_tol, max_iter,
                 poses, valid, resid, cw, ci)
