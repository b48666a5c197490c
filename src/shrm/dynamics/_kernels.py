"""The compiled inverse dynamics (numba): the recursion of :mod:`.inverse` per sample, one
forward pass over the modules (motion, needed wrenches) and one backward pass (suffix sums,
the transposed 6 x 6 solves), O(n), no allocation inside the loops (3-vectors are tuples).

The same equations as the numpy reference, term by term (:mod:`.kinematics`, :mod:`.legs`,
:mod:`.inverse`; docs/dynamics.md); the type gives its Jacobian as point rows
(:meth:`shrm.modules.base.ModuleType.point_rows`), from which the Jacobian and its rate term
are formed here (:mod:`shrm.modules.rates`).  Imported only when numba is installed.

Layouts (:mod:`.compiled` packs them): per sample b and module i, base frames Rb (B, n, 3, 3),
Ob (B, n, 3) and platform frames Rp, op (m_10); the rows (B, n, 6, 3), (B, n, 6, 3), (B, n, 6);
the padded leg rates and accelerations (B, n, 6); the load (B, 6).  Bodies on platforms: owner
(nb,), mass (nb,), centre (nb, 3) and inertia (nb, 3, 3) in the owner's m_i1.  Legs (n, Lmax):
kind (JOINT_CODES, -1 none), base point (m_i0), platform point (m_i1), axis (m_i0), and the
inertia (LEG_FIELDS).  Output: parts (B, 3, n, 6) in :data:`.inverse.PARTS` order.
"""
import math

import numpy as np
from numba import njit

from .._numba_cache import guard

guard()

#: the base joints' codes in the legs' kind array
JOINT_CODES = {"U": 0, "R": 1, "S": 2, "P": 3}
#: a leg's inertia columns
LEG_FIELDS = ("cylinder_mass", "cylinder_center", "cylinder_It", "cylinder_Ia",
              "piston_mass", "piston_center", "piston_It", "piston_Ia")
_U, _R, _S, _P = 0, 1, 2, 3
#: the rows of a module Jacobian (a constant: the 6 x 6 loops unroll)
_SIX = 6
_CM, _CH, _CT, _CA, _PM, _PH, _PT, _PA = range(8)


@njit(cache=True, inline="always", error_model="numpy")
def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@njit(cache=True, inline="always", error_model="numpy")
def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=True, inline="always", error_model="numpy")
def _add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@njit(cache=True, inline="always", error_model="numpy")
def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@njit(cache=True, inline="always", error_model="numpy")
def _mul(s, a):
    return (s * a[0], s * a[1], s * a[2])


@njit(cache=True, inline="always", error_model="numpy")
def _vec(x):
    return (x[0], x[1], x[2])


@njit(cache=True, inline="always", error_model="numpy")
def _rot(R, x):
    """R x for R (3, 3)."""
    return (R[0, 0] * x[0] + R[0, 1] * x[1] + R[0, 2] * x[2], R[1, 0] * x[0] + R[1, 1] * x[1] + R[1, 2] * x[2],
            R[2, 0] * x[0] + R[2, 1] * x[1] + R[2, 2] * x[2])


@njit(cache=True, inline="always", error_model="numpy")
def _rot_t(R, x):
    """R^T x for R (3, 3)."""
    return (R[0, 0] * x[0] + R[1, 0] * x[1] + R[2, 0] * x[2], R[0, 1] * x[0] + R[1, 1] * x[1] + R[2, 1] * x[2],
            R[0, 2] * x[0] + R[1, 2] * x[1] + R[2, 2] * x[2])


@njit(cache=True, error_model="numpy")
def _lu(A, piv):
    """A (6, 6) in place to its LU factors with partial pivoting (piv (6,)); False when a pivot
    is exactly zero (a singular Jacobian)."""
    k = _SIX
    for c in range(k):
        p = c
        for r in range(c + 1, k):
            if abs(A[r, c]) > abs(A[p, c]):
                p = r
        piv[c] = p
        if A[p, c] == 0.0:
            return False
        if p != c:
            for j in range(k):
                A[c, j], A[p, j] = A[p, j], A[c, j]
        for r in range(c + 1, k):
            f = A[r, c] / A[c, c]
            A[r, c] = f
            for j in range(c + 1, k):
                A[r, j] -= f * A[c, j]
    return True


@njit(cache=True, error_model="numpy")
def _lu_solve(LU, piv, x):
    """x (6,) in place to A^-1 x from :func:`_lu`'s factors."""
    k = _SIX
    for c in range(k):
        p = piv[c]
        if p != c:
            x[c], x[p] = x[p], x[c]
    for r in range(k):
        for j in range(r):
            x[r] -= LU[r, j] * x[j]
    for r in range(k - 1, -1, -1):
        for j in range(r + 1, k):
            x[r] -= LU[r, j] * x[j]
        x[r] /= LU[r, r]


@njit(cache=True, error_model="numpy")
def _lu_solve_t(LU, piv, x):
    """x (6,) in place to A^-T x from :func:`_lu`'s factors (P A = L U: A^T = U^T L^T P)."""
    k = _SIX
    for r in range(k):
        for j in range(r):
            x[r] -= LU[j, r] * x[j]
        x[r] /= LU[r, r]
    for r in range(k - 1, -1, -1):
        for j in range(r + 1, k):
            x[r] -= LU[j, r] * x[j]
    for c in range(k - 1, -1, -1):
        p = piv[c]
        if p != c:
            x[c], x[p] = x[p], x[c]


@njit(cache=True, inline="always", error_model="numpy")
def _jacobian(nrm, arm, J):
    """The module Jacobian J (6, 6) from its point rows [n, d x n] (m_i0)."""
    for k in range(6):
        n, d = _vec(nrm[k]), _vec(arm[k])
        m = _cross(d, n)
        for j in range(3):
            J[k, j], J[k, 3 + j] = n[j], m[j]


@njit(cache=True, inline="always", error_model="numpy")
def _rate_term(nrm, arm, inv, tw, out):
    """out (6,) -= (d/dt J) t of the point rows at the twist tw (6,) (:mod:`shrm.modules.rates`)."""
    v, w = (tw[0], tw[1], tw[2]), (tw[3], tw[4], tw[5])
    for k in range(6):
        n, d = _vec(nrm[k]), _vec(arm[k])
        vP = _add(v, _cross(w, d))
        vn = _dot(n, vP)
        out[k] -= (_dot(vP, vP) - vn * vn) * inv[k] + _dot(n, _cross(w, _cross(w, d)))


@njit(cache=True, error_model="numpy")
def _twists(nrm, arm, inv, rates, accels, LU, piv, tw, ac):
    """Module twist tw and acceleration ac (6,) (m_i0) from its leg rates and accelerations
    (padded to 6): J t = [r'; 0], J t' = [r''; 0] - (dJ/dt) t; J's factors LU, piv kept for
    the backward pass.  False where J is singular."""
    _jacobian(nrm, arm, LU)
    if not _lu(LU, piv):
        return False
    tw[:] = rates
    _lu_solve(LU, piv, tw)
    ac[:] = accels
    _rate_term(nrm, arm, inv, tw, ac)
    _lu_solve(LU, piv, ac)
    return True


@njit(cache=True, inline="always", error_model="numpy")
def _chain(Rb, Ob, op, tw, ac, prev, mo):
    """The absolute motion (m_10) of module i from the previous platform's ``prev`` (4, 3)
    (omega, alpha, velocity and acceleration of its origin = this module's base) into mo (8, 3):
    the base's four (rows 0-3) and the platform's (rows 4-7) (:mod:`.kinematics`)."""
    v, w = _rot(Rb, (tw[0], tw[1], tw[2])), _rot(Rb, (tw[3], tw[4], tw[5]))
    a, al = _rot(Rb, (ac[0], ac[1], ac[2])), _rot(Rb, (ac[3], ac[4], ac[5]))
    wb, ab, vb, accb = _vec(prev[0]), _vec(prev[1]), _vec(prev[2]), _vec(prev[3])
    d = _sub(_vec(op), _vec(Ob))
    acc = _add(_add(_add(accb, _cross(ab, d)), _cross(wb, _cross(wb, d))), _add(_mul(2.0, _cross(wb, v)), a))
    rows = (wb, ab, vb, accb, _add(wb, w), _add(ab, _add(al, _cross(wb, w))), _add(_add(vb, _cross(wb, d)), v), acc)
    for r in range(8):
        for j in range(3):
            mo[r, j] = rows[r][j]


@njit(cache=True, inline="always", error_model="numpy")
def _add_wrench(out, F, C, M):
    """out (6,) += [F; M + C x F] (a wrench moved to the origin of m_10)."""
    CF = _cross(C, F)
    for j in range(3):
        out[j] += F[j]
        out[3 + j] += M[j] + CF[j]


@njit(cache=True, inline="always", error_model="numpy")
def _platform_body(Rp, op, mo, mass, center, inertia, g, need):
    """The needed wrenches (gravity into need[1], inertia into need[2]) of a body fixed to a
    platform (centre, inertia in m_i1) moving with mo (:func:`_chain`)."""
    w, al, acc0 = _vec(mo[4]), _vec(mo[5]), _vec(mo[7])
    x = _rot(Rp, _vec(center))
    C = _add(_vec(op), x)
    acc = _add(_add(acc0, _cross(al, x)), _cross(w, _cross(w, x)))
    Iw_al = _rot(Rp, _rot(inertia, _rot_t(Rp, al)))
    Iw_w = _rot(Rp, _rot(inertia, _rot_t(Rp, w)))
    Mi = _add(Iw_al, _cross(w, Iw_w))
    _add_wrench(need[1], _mul(-mass, g), C, (0.0, 0.0, 0.0))
    _add_wrench(need[2], _mul(mass, acc), C, Mi)


@njit(cache=True, inline="always", error_model="numpy")
def _spin(kind, t, u, ud, udd):
    """The leg's spin s and its rate s' about its axis (:func:`.legs._spin`): c g / (1 - c^2)
    for a U base joint (first axis t, m_i0), else 0."""
    if kind != _U:
        return 0.0, 0.0
    c, cd = _dot(t, u), _dot(t, ud)
    g, gd = _dot(t, _cross(u, ud)), _dot(t, _cross(u, udd))
    q = 1.0 - c * c
    return c * g / q, (cd * g + c * gd) / q + 2.0 * c * c * cd * g / (q * q)


@njit(cache=True, inline="always", error_model="numpy")
def _leg_relative(A, p, Rr, orr, tw, ac):
    """The leg's motion relative to m_i0 (:func:`.legs.leg_relative`): P, v_P, a_P, r, u, u', u''
    for the module transform (Rr, orr) (m_i1 -> m_i0), twist tw and acceleration ac (6,)."""
    v, w = (tw[0], tw[1], tw[2]), (tw[3], tw[4], tw[5])
    a, al = (ac[0], ac[1], ac[2]), (ac[3], ac[4], ac[5])
    d = _rot(Rr, p)
    P = _add(orr, d)
    vP = _add(v, _cross(w, d))
    aP = _add(_add(a, _cross(al, d)), _cross(w, _cross(w, d)))
    s = _sub(P, A)
    r = math.sqrt(_dot(s, s))
    u = _mul(1.0 / r, s)
    rd = _dot(u, vP)
    ud = _mul(1.0 / r, _sub(vP, _mul(rd, u)))
    rdd = _dot(u, aP) + r * _dot(ud, ud)
    udd = _mul(1.0 / r, _sub(_sub(aP, _mul(rdd, u)), _mul(2.0 * rd, ud)))
    return P, vP, aP, r, u, ud, udd


@njit(cache=True, inline="always", error_model="numpy")
def _free_force(kind, t, U, M, r):
    """The platform joint's force normal to the leg that the base joint's free axes fix
    (:func:`.legs._free_force`; t the joint's axis in m_10)."""
    if kind == _S:
        return _mul(1.0 / r, _cross(U, M))
    if kind == _P:
        return (0.0, 0.0, 0.0)
    if kind == _R:
        return _mul(-_dot(t, M) / r, _cross(t, U))
    tu = _cross(t, U)
    nn = math.sqrt(_dot(tu, tu))
    b2 = _mul(1.0 / nn, tu)
    return _sub(_mul(-_dot(t, M) / (r * nn), b2), _mul(_dot(b2, M) / r, _cross(b2, U)))


@njit(cache=True, inline="always", error_model="numpy")
def _point_acc(mo, x, w, q):
    """Absolute acceleration (m_10) of a point at x from O_i moving relative to m_i0 with
    velocity w and acceleration q (m_10 components) (:meth:`.kinematics.ArmMotion.point`)."""
    wb, ab, accb = _vec(mo[0]), _vec(mo[1]), _vec(mo[3])
    return _add(_add(_add(accb, _cross(ab, x)), _cross(wb, _cross(wb, x))), _add(_mul(2.0, _cross(wb, w)), q))


@njit(cache=True, inline="always", error_model="numpy")
def _revolution(m, It, Ia, U, omega, alpha, acc, C, g, out):
    """out (2, 6) = the needed wrenches (gravity, inertia) about the origin of a body of
    revolution about U (:func:`.legs._body_wrench`)."""
    Ial = _add(_mul(It, alpha), _mul((Ia - It) * _dot(U, alpha), U))
    Iom = _add(_mul(It, omega), _mul((Ia - It) * _dot(U, omega), U))
    out[:] = 0.0
    _add_wrench(out[0], _mul(-m, g), C, (0.0, 0.0, 0.0))
    _add_wrench(out[1], _mul(m, acc), C, _add(Ial, _cross(omega, Iom)))


@njit(cache=True, inline="always", error_model="numpy")
def _leg(kind, A, p, axis, li, Rb, Ob, Rr, orr, tw, ac, mo, g, w1, w2, need, plat):
    """One leg of a module (:func:`.legs.leg_forces`): its bodies' needed wrenches into need
    (3, 6) and its platform joint's known wrench into plat (3, 6) (parts 1 and 2: gravity,
    inertia), about the origin of m_10."""
    P, vP, aP, r, u, ud, udd = _leg_relative(A, p, Rr, orr, tw, ac)
    s, sd = _spin(kind, axis, u, ud, udd)
    wL = _rot(Rb, _add(_cross(u, ud), _mul(s, u)))
    aL = _rot(Rb, _add(_add(_cross(u, udd), _mul(sd, u)), _mul(s, ud)))
    U, udw, uddw, Aw, Pw = _rot(Rb, u), _rot(Rb, ud), _rot(Rb, udd), _rot(Rb, A), _rot(Rb, P)
    wb, ab = _vec(mo[0]), _vec(mo[1])
    omega, alpha = _add(wb, wL), _add(_add(ab, aL), _cross(wb, wL))
    h1, h2 = li[_CH], li[_PH]
    x1, x2 = _add(Aw, _mul(h1, U)), _sub(Pw, _mul(h2, U))
    a1 = _point_acc(mo, x1, _mul(h1, udw), _mul(h1, uddw))
    a2 = _point_acc(mo, x2, _sub(_rot(Rb, vP), _mul(h2, udw)), _sub(_rot(Rb, aP), _mul(h2, uddw)))
    O = _vec(Ob)
    _revolution(li[_CM], li[_CT], li[_CA], U, omega, alpha, a1, _add(O, x1), g, w1)
    _revolution(li[_PM], li[_PT], li[_PA], U, omega, alpha, a2, _add(O, x2), g, w2)
    Aabs, Pabs = _add(O, Aw), _add(O, Pw)
    t = _rot(Rb, axis)
    for q in range(2):
        F = (w1[q, 0] + w2[q, 0], w1[q, 1] + w2[q, 1], w1[q, 2] + w2[q, 2])
        M = (w1[q, 3] + w2[q, 3], w1[q, 4] + w2[q, 4], w1[q, 5] + w2[q, 5])
        for j in range(6):
            need[q + 1, j] += w1[q, j] + w2[q, j]
        M_A = _sub(M, _cross(Aabs, F))
        f = _sub(_free_force(kind, t, U, M_A, r), _mul(_dot((w2[q, 0], w2[q, 1], w2[q, 2]), U), U))
        _add_wrench(plat[q + 1], f, Pabs, (0.0, 0.0, 0.0))


@njit(cache=True, error_model="numpy")
def _forward(b, st, md, ws):
    """Forward pass of sample b: every module's twists, motion (ws.mo) and needed wrenches
    (ws.need, ws.legneed, ws.plat); False where a Jacobian is singular."""
    n = st.Rb.shape[1]
    ws.prev[:] = 0.0
    ws.need[:] = 0.0
    ws.legneed[:] = 0.0
    ws.plat[:] = 0.0
    for i in range(n):
        if not _twists(st.nrm[b, i], st.arm[b, i], st.inv[b, i], st.rates[b, i], st.accels[b, i], ws.LU[i],
                       ws.piv[i], ws.tw, ws.ac):
            return False
        Rb, Ob, Rp, op = st.Rb[b, i], st.Ob[b, i], st.Rp[b, i], st.op[b, i]
        _chain(Rb, Ob, op, ws.tw, ws.ac, ws.prev, ws.mo[i])
        for r in range(4):
            ws.prev[r] = ws.mo[i, 4 + r]
        for r in range(3):
            for c in range(3):
                ws.Rr[r, c] = Rb[0, r] * Rp[0, c] + Rb[1, r] * Rp[1, c] + Rb[2, r] * Rp[2, c]
        orr = _rot_t(Rb, _sub(_vec(op), _vec(Ob)))
        for j in range(md.kind.shape[1]):
            if md.kind[i, j] >= 0:
                _leg(md.kind[i, j], _vec(md.A[i, j]), _vec(md.p[i, j]), _vec(md.axis[i, j]), md.legs[i, j], Rb, Ob,
                     ws.Rr, orr, ws.tw, ws.ac, ws.mo[i], md.g, ws.w1, ws.w2, ws.legneed[i], ws.plat[i])
    for k in range(md.owner.shape[0]):
        o = md.owner[k]
        _platform_body(st.Rp[b, o], st.op[b, o], ws.mo[o], md.mass[k], md.center[k], md.inertia[k], md.g, ws.need[o])
    F, T, on = (st.load[b, 0], st.load[b, 1], st.load[b, 2]), (st.load[b, 3], st.load[b, 4], st.load[b, 5]), \
        _vec(st.op[b, n - 1])
    _add_wrench(ws.need[n - 1, 0], _mul(-1.0, F), on, _mul(-1.0, T))
    return True


@njit(cache=True, error_model="numpy")
def _backward(b, st, ws, parts):
    """Backward pass of sample b: the suffix sums S_(i+1) and each module's transposed solve
    J_i^T [F_i; lambda_i] = R_i0^T (W_legs,i - N_p,i - S_(i+1)) (about o_i, m_i0) into
    parts[b] (3, n, 6)."""
    n = st.Rb.shape[1]
    ws.S[:] = 0.0
    for i in range(n - 1, -1, -1):
        Rb, o = st.Rb[b, i], _vec(st.op[b, i])
        for q in range(3):
            for j in range(6):
                ws.S[q, j] += ws.need[i, q, j] + ws.legneed[i, q, j]
            F = tuple_3(ws.plat[i, q], ws.legneed[i, q], ws.S[q], 0)
            M = _sub(tuple_3(ws.plat[i, q], ws.legneed[i, q], ws.S[q], 3), _cross(o, F))
            F, M = _rot_t(Rb, F), _rot_t(Rb, M)
            for j in range(3):
                ws.x[j], ws.x[3 + j] = F[j], M[j]
            _lu_solve_t(ws.LU[i], ws.piv[i], ws.x)
            parts[b, q, i] = ws.x


@njit(cache=True, inline="always", error_model="numpy")
def tuple_3(plat, legneed, S, k):
    """(plat + legneed - S)[k:k+3] as a tuple (the right-hand side's force or moment)."""
    return (plat[k] + legneed[k] - S[k], plat[k + 1] + legneed[k + 1] - S[k + 1], plat[k + 2] + legneed[k + 2] - S[k + 2])


@njit(cache=True, error_model="numpy")
def inverse_dynamics(st, md, ws, parts):
    """The parts (B, 3, n, 6) of every sample (the module docstring's layouts); NaN for a
    sample with a singular module Jacobian."""
    for b in range(st.Rb.shape[0]):
        if _forward(b, st, md, ws):
            _backward(b, st, ws, parts)
        else:
            parts[b] = np.nan
