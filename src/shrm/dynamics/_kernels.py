"""The compiled inverse dynamics (numba): the recursion of :mod:`.inverse` per sample, one
forward pass over the modules (motion, needed wrenches) and one backward pass (suffix sums,
the transposed 6 x 6 solves), O(n), no allocation inside the loops (3-vectors are tuples).

The same equations as the numpy reference (:mod:`.kinematics`, :mod:`.legs`, :mod:`.inverse`;
docs/dynamics.md), arranged for speed: the legs of module i are computed in its base frame
m_i0 about O_i (the base motion and gravity turned into m_i0 once per module, the legs'
summed wrenches turned back to m_10 about the origin once), a body of revolution's
omega x I omega as (Ia - It)(U . omega)(omega x U), the factors of each Jacobian keep their
pivots' reciprocals, and the backward pass solves the three parts together.  The type gives
its Jacobian as point rows (:meth:`shrm.modules.base.ModuleType.point_rows`), from which the
Jacobian and its rate term are formed here (:mod:`shrm.modules.rates`).  Imported only when
numba is installed.  :mod:`._kernel_legs` has the legs, :mod:`._kernel_lu` the 6 x 6 factors.

Layouts (:mod:`.compiled` packs them) for c samples: base and platform frames B2W, P2W
(c, n, 4, 4) (m_i0 -> m_10, m_i1 -> m_10); the point rows (c, n, 6, 3), (c, n, 6, 3),
(c, n, 6); the leg rates and accelerations (c, n, D) (D <= 6 columns, the rest of the six
rows 0); the load (c, 6).  Bodies on platforms, sorted by owner: owner (nb,), mass (nb,),
centre (nb, 3) and inertia (nb, 3, 3) in the owner's m_i1.  Legs (n, Lmax): kind (JOINT_CODES,
-1 none), base point (m_i0), platform point (m_i1), axis (m_i0), and the inertia
(LEG_FIELDS).  Output: parts (3, B, n, 6) in :data:`.inverse.PARTS` order, samples from s0 on.
"""
import numpy as np
from numba import njit

from .._numba_cache import guard

guard()

from ._kernel_legs import JOINT_CODES, LEG_FIELDS, leg  # noqa: E402
from ._kernel_lu import lu, lu_solve, lu_solve_t3  # noqa: E402
from ._kernel_vec import FASTMATH, add, cross, dot, mul, rot, rot_t, sub  # noqa: E402

__all__ = ["JOINT_CODES", "LEG_FIELDS", "inverse_dynamics"]


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def _frame(T):
    """(R (9-tuple, row-major), origin (3-tuple)) of a 4 x 4 transform T."""
    return ((T[0, 0], T[0, 1], T[0, 2], T[1, 0], T[1, 1], T[1, 2], T[2, 0], T[2, 1], T[2, 2]),
            (T[0, 3], T[1, 3], T[2, 3]))


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def _jacobian(nrm, arm, J):
    """The module Jacobian J (6, 6) from its point rows [n, d x n] (m_i0)."""
    for k in range(6):
        n, d = (nrm[k, 0], nrm[k, 1], nrm[k, 2]), (arm[k, 0], arm[k, 1], arm[k, 2])
        m = cross(d, n)
        J[k, 0], J[k, 1], J[k, 2], J[k, 3], J[k, 4], J[k, 5] = n[0], n[1], n[2], m[0], m[1], m[2]


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def _rate_term(nrm, arm, inv, tw, out):
    """out (6,) -= (d/dt J) t of the point rows at the twist tw (6,) (:mod:`shrm.modules.rates`)."""
    v, w = (tw[0], tw[1], tw[2]), (tw[3], tw[4], tw[5])
    for k in range(6):
        n, d = (nrm[k, 0], nrm[k, 1], nrm[k, 2]), (arm[k, 0], arm[k, 1], arm[k, 2])
        wd = cross(w, d)
        vP = add(v, wd)
        vn = dot(n, vP)
        out[k] -= (dot(vP, vP) - vn * vn) * inv[k] + dot(n, cross(w, wd))


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def _twists(st, b, i, LU, piv, dinv, tw, ac):
    """Module twist tw and acceleration ac (6,) (m_i0) from its leg rates and accelerations:
    J t = [r'; 0], J t' = [r''; 0] - (dJ/dt) t; J's factors LU, piv, dinv kept for the backward
    pass.  False where J is singular."""
    nrm, arm, inv = st.nrm[b, i], st.arm[b, i], st.inv[b, i]
    _jacobian(nrm, arm, LU)
    if not lu(LU, piv, dinv):
        return False
    D = st.rates.shape[2]
    for k in range(6):
        tw[k] = st.rates[b, i, k] if k < D else 0.0
        ac[k] = st.accels[b, i, k] if k < D else 0.0
    lu_solve(LU, piv, dinv, tw)
    _rate_term(nrm, arm, inv, tw, ac)
    lu_solve(LU, piv, dinv, ac)
    return True


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def _chain(Rb, d, tw, ac, wb, ab, accb):
    """The platform's absolute omega, alpha and acceleration of o_i (m_10) from the base's
    (the previous platform's) and the module's twist and acceleration (m_i0), d = o_i - O_i
    (m_10) (:mod:`.kinematics`; the velocities are not needed)."""
    v, w = rot(Rb, (tw[0], tw[1], tw[2])), rot(Rb, (tw[3], tw[4], tw[5]))
    a, al = rot(Rb, (ac[0], ac[1], ac[2])), rot(Rb, (ac[3], ac[4], ac[5]))
    acc = add(add(add(accb, cross(ab, d)), cross(wb, cross(wb, d))), add(mul(2.0, cross(wb, v)), a))
    return add(wb, w), add(ab, add(al, cross(wb, w))), acc


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def _put(out, q, F, M):
    """out[q] (6,) += [F; M]."""
    out[q, 0] += F[0]
    out[q, 1] += F[1]
    out[q, 2] += F[2]
    out[q, 3] += M[0]
    out[q, 4] += M[1]
    out[q, 5] += M[2]


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def _to_world(Rb, Ob, F, M):
    """A wrench about O_i in m_i0 as (F, M) about the origin of m_10."""
    Fw = rot(Rb, F)
    return Fw, add(rot(Rb, M), cross(Ob, Fw))


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def _body(Rp, op, w, al, acc0, mass, center, inertia, g, tot):
    """The needed wrenches (gravity into tot[1], inertia into tot[2]) about the origin of
    m_10 of a body fixed to a platform (centre, inertia in m_i1) moving with omega w, alpha al
    and o_i's acceleration acc0 (m_10)."""
    x = rot(Rp, (center[0], center[1], center[2]))
    C = add(op, x)
    acc = add(add(acc0, cross(al, x)), cross(w, cross(w, x)))
    I = (inertia[0, 0], inertia[0, 1], inertia[0, 2], inertia[1, 0], inertia[1, 1], inertia[1, 2],
         inertia[2, 0], inertia[2, 1], inertia[2, 2])
    Iw_al = rot(Rp, rot(I, rot_t(Rp, al)))
    Iw_w = rot(Rp, rot(I, rot_t(Rp, w)))
    Fg, Fi = mul(-mass, g), mul(mass, acc)
    _put(tot, 1, Fg, cross(C, Fg))
    _put(tot, 2, Fi, add(add(Iw_al, cross(w, Iw_w)), cross(C, Fi)))


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def _legs(md, i, Rr, orr, tw, ac, base, g0):
    """The summed wrenches of module i's legs about O_i in m_i0: the bodies' needs (gravity
    F, M; inertia F, M) and the platform joints' known wrenches (the same four)."""
    z = (0.0, 0.0, 0.0)
    nFg, nMg, nFi, nMi, pFg, pMg, pFi, pMi = z, z, z, z, z, z, z, z
    for j in range(md.kind.shape[1]):
        kind = md.kind[i, j]
        if kind < 0:
            continue
        A, p, t = md.A[i, j], md.p[i, j], md.axis[i, j]
        Fg, Mg, Fi, Mi, fg, Pfg, fi, Pfi = leg(kind, (A[0], A[1], A[2]), (p[0], p[1], p[2]), (t[0], t[1], t[2]),
                                               md.legs[i, j], Rr, orr, tw, ac, base, g0)
        nFg, nMg, nFi, nMi = add(nFg, Fg), add(nMg, Mg), add(nFi, Fi), add(nMi, Mi)
        pFg, pMg, pFi, pMi = add(pFg, fg), add(pMg, Pfg), add(pFi, fi), add(pMi, Pfi)
    return nFg, nMg, nFi, nMi, pFg, pMg, pFi, pMi


@njit(cache=True, inline="always", error_model="numpy", fastmath=FASTMATH)
def _module(st, md, ws, b, i, Rb, Ob, Rp, op, base):
    """Module i's legs into ws.tot[i] (the needs N of module i's bodies, which the platform
    bodies and the load join) and ws.own[i] (its legs' needs and their platform joints' known
    wrenches: the backward pass's right-hand side is own - S), 3 parts x 6, m_10 about the
    origin; base = (omega, alpha, acceleration of O_i) (m_10)."""
    Rr = (Rb[0] * Rp[0] + Rb[3] * Rp[3] + Rb[6] * Rp[6], Rb[0] * Rp[1] + Rb[3] * Rp[4] + Rb[6] * Rp[7],
          Rb[0] * Rp[2] + Rb[3] * Rp[5] + Rb[6] * Rp[8], Rb[1] * Rp[0] + Rb[4] * Rp[3] + Rb[7] * Rp[6],
          Rb[1] * Rp[1] + Rb[4] * Rp[4] + Rb[7] * Rp[7], Rb[1] * Rp[2] + Rb[4] * Rp[5] + Rb[7] * Rp[8],
          Rb[2] * Rp[0] + Rb[5] * Rp[3] + Rb[8] * Rp[6], Rb[2] * Rp[1] + Rb[5] * Rp[4] + Rb[8] * Rp[7],
          Rb[2] * Rp[2] + Rb[5] * Rp[5] + Rb[8] * Rp[8])
    orr = rot_t(Rb, sub(op, Ob))
    g = (md.g[0], md.g[1], md.g[2])
    base0 = (rot_t(Rb, base[0]), rot_t(Rb, base[1]), rot_t(Rb, base[2]))
    nFg, nMg, nFi, nMi, pFg, pMg, pFi, pMi = _legs(md, i, Rr, orr, ws.tw, ws.ac, base0, rot_t(Rb, g))
    tot, own = ws.tot[i], ws.own[i]
    tot[:] = 0.0
    own[:] = 0.0
    F, M = _to_world(Rb, Ob, nFg, nMg)
    _put(tot, 1, F, M)
    _put(own, 1, F, M)
    F, M = _to_world(Rb, Ob, nFi, nMi)
    _put(tot, 2, F, M)
    _put(own, 2, F, M)
    F, M = _to_world(Rb, Ob, pFg, pMg)
    _put(own, 1, F, M)
    F, M = _to_world(Rb, Ob, pFi, pMi)
    _put(own, 2, F, M)


@njit(cache=True, error_model="numpy", fastmath=FASTMATH)
def _forward(b, st, md, ws):
    """Forward pass of sample b: every module's twists and motion, its and its legs' needed
    wrenches (ws.tot, ws.own); False where a Jacobian is singular."""
    n = st.B2W.shape[1]
    z = (0.0, 0.0, 0.0)
    wb, ab, accb = z, z, z
    k, nb = 0, md.owner.shape[0]
    g = (md.g[0], md.g[1], md.g[2])
    for i in range(n):
        if not _twists(st, b, i, ws.LU[i], ws.piv[i], ws.dinv[i], ws.tw, ws.ac):
            return False
        Rb, Ob = _frame(st.B2W[b, i])
        Rp, op = _frame(st.P2W[b, i])
        _module(st, md, ws, b, i, Rb, Ob, Rp, op, (wb, ab, accb))
        wb, ab, accb = _chain(Rb, sub(op, Ob), ws.tw, ws.ac, wb, ab, accb)
        while k < nb and md.owner[k] == i:
            _body(Rp, op, wb, ab, accb, md.mass[k], md.center[k], md.inertia[k], g, ws.tot[i])
            k += 1
    on = (st.P2W[b, n - 1, 0, 3], st.P2W[b, n - 1, 1, 3], st.P2W[b, n - 1, 2, 3])
    F, T = (st.load[b, 0], st.load[b, 1], st.load[b, 2]), (st.load[b, 3], st.load[b, 4], st.load[b, 5])
    _put(ws.tot[n - 1], 0, mul(-1.0, F), sub(mul(-1.0, T), cross(on, F)))
    return True


@njit(cache=True, error_model="numpy", fastmath=FASTMATH)
def _backward(b, st, ws, parts, s):
    """Backward pass of sample b: the suffix sums S_(i+1) and each module's transposed solve
    J_i^T [F_i; lambda_i] = R_i0^T (W_legs,i - N_p,i - S_(i+1)) (about o_i, m_i0) of the
    three parts together into parts[:, s] (3, n, 6)."""
    n = st.B2W.shape[1]
    ws.S[:] = 0.0
    X = ws.x
    for i in range(n - 1, -1, -1):
        Rb, _ = _frame(st.B2W[b, i])
        o = (st.P2W[b, i, 0, 3], st.P2W[b, i, 1, 3], st.P2W[b, i, 2, 3])
        for q in range(3):
            for j in range(6):
                ws.S[q, j] += ws.tot[i, q, j]
            own, S = ws.own[i, q], ws.S[q]
            F = (own[0] - S[0], own[1] - S[1], own[2] - S[2])
            M = sub((own[3] - S[3], own[4] - S[4], own[5] - S[5]), cross(o, F))
            F, M = rot_t(Rb, F), rot_t(Rb, M)
            X[q, 0], X[q, 1], X[q, 2], X[q, 3], X[q, 4], X[q, 5] = F[0], F[1], F[2], M[0], M[1], M[2]
        lu_solve_t3(ws.LU[i], ws.piv[i], ws.dinv[i], X)
        for q in range(3):
            for j in range(6):
                parts[q, s, i, j] = X[q, j]


@njit(cache=True, error_model="numpy", fastmath=FASTMATH)
def inverse_dynamics(st, md, ws, parts, s0):
    """The parts (3, B, n, 6) of the c samples of ``st`` into parts[:, s0:s0 + c] (the module
    docstring's layouts); NaN for a sample with a singular module Jacobian."""
    for b in range(st.B2W.shape[0]):
        if _forward(b, st, md, ws):
            _backward(b, st, ws, parts, s0 + b)
        else:
            parts[:, s0 + b] = np.nan
