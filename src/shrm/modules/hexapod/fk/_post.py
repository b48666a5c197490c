"""Compiled (numba) end-point processing of the 6-UPS forward kinematics (docs/hexapod-fk.md):
normalisation and classification of the 40 end points (:func:`classify`), the merge of the
distinct regular ones over attempts (:func:`merge`), their poses (:func:`poses`) and the real
polish (:func:`real_solutions`, Newton on the six leg equations in the pose chart, as
:mod:`.polish`).  Loaded like :mod:`._kernels` (:func:`.engines.kernels`): compiled, or run as
plain Python on numpy arrays (the numpy engine), the arithmetic written once.

Study parameters x = (e, g) (8,) complex, normalised to e.e = 1 (bilinear) and sign-fixed
(:func:`.study.normalised`); poses q (4,) (w, x, y, z), p (3,) m in m_i0.
"""
import math

import numpy as np

if globals().get("_PURE", False):
    def _jit(f):
        return f
else:
    import numba as nb

    from ...._numba_cache import guard

    guard()
    _jit = nb.njit(cache=True)

from ....tolerances import SCALE_FLOOR
from ..tolerances import (
    HEXAPOD_FK_DISTINCT_TOL,
    HEXAPOD_FK_END_ZONE,
    HEXAPOD_FK_INFINITY_TOL,
    HEXAPOD_FK_LEG_RTOL,
    HEXAPOD_FK_POLISH_ITER,
    HEXAPOD_FK_REAL_TOL,
    HEXAPOD_FK_REAL_TRY_TOL,
    HEXAPOD_FK_SINGULAR_RCOND,
)

#: status codes (as :mod:`.result`)
REGULAR, AT_INFINITY, SINGULAR, FAILED, MISSING = 0, 1, 2, 3, 4


@_jit
def classify(X, tend, rcond, xn, status):
    """xn (n, 8) = X normalised (e.e = 1, or |x| = 1 at infinity) and sign-fixed; status (n,)
    from |e.e| / |x|^2, the Jacobian's rcond and the time reached (:func:`.solve._attempt`)."""
    for i in range(X.shape[0]):
        ee = X[i, 0] * X[i, 0] + X[i, 1] * X[i, 1] + X[i, 2] * X[i, 2] + X[i, 3] * X[i, 3]
        size = 0.0
        for k in range(8):
            size += X[i, k].real ** 2 + X[i, k].imag ** 2
        size = max(size, SCALE_FLOOR)
        ratio = abs(ee) / size
        scale = np.sqrt(ee + 0j) if ratio > 0 else math.sqrt(size) + 0j
        lead = 0.0
        for k in range(4):
            lead = (X[i, k] / scale).real
            if lead != 0.0:
                break
        sign = -1.0 if lead < 0 else 1.0
        for k in range(8):
            xn[i, k] = sign * (X[i, k] / scale)
        st = AT_INFINITY if ratio < HEXAPOD_FK_INFINITY_TOL else (
            SINGULAR if rcond[i] < HEXAPOD_FK_SINGULAR_RCOND else REGULAR)
        if tend[i] < 1.0 - HEXAPOD_FK_END_ZONE:
            st = FAILED
        elif tend[i] < 1.0 and st == REGULAR:
            st = SINGULAR
        status[i] = st


@_jit
def _size(x):
    """max(max_k |x_k|, 1) of Study parameters x (8,): the scale of :func:`close`."""
    s = 1.0
    for k in range(8):
        s = max(s, abs(x[k]))
    return s


@_jit
def _within(x, y, sign, bound):
    """max_k |x_k - sign y_k| < bound, rejecting on the cheap bound max(|Re|, |Im|) first."""
    big = 0.0
    for k in range(8):
        z = x[k] - sign * y[k]
        if max(abs(z.real), abs(z.imag)) >= bound:
            return False
        big = max(big, abs(z))
    return big < bound


@_jit
def close(x, y, sx, sy):
    """The relative distance of normalised Study parameters x, y (8,), up to sign, is below
    HEXAPOD_FK_DISTINCT_TOL: min(max|x - y|, max|x + y|) / max(sx, sy) with sx, sy their
    :func:`_size`."""
    bound = HEXAPOD_FK_DISTINCT_TOL * max(sx, sy)
    return _within(x, y, 1.0, bound) or _within(x, y, -1.0, bound)


@_jit
def merge(kept, nkept, xn, status):
    """Append to kept (40, 8) (its first ``nkept`` rows used) the regular end points of xn not
    yet in it; returns (new nkept, a path jumped: two regular end points of this attempt at one
    point).  Rows beyond kept's length are dropped (at most 40 distinct solutions)."""
    jumped = False
    n0, n = nkept, xn.shape[0]
    sizes, ksizes = np.empty(n), np.empty(n0)
    for i in range(n):
        sizes[i] = _size(xn[i])
    for k in range(n0):
        ksizes[k] = _size(kept[k])
    for i in range(n):
        if status[i] != REGULAR:
            continue
        new = True
        for k in range(i):
            if status[k] == REGULAR and close(xn[i], xn[k], sizes[i], sizes[k]):
                jumped, new = True, False
        for k in range(n0):
            if new and close(xn[i], kept[k], sizes[i], ksizes[k]):
                new = False
        if new and nkept < kept.shape[0]:
            kept[nkept] = xn[i]
            nkept += 1
    return nkept, jumped


@_jit
def _rotate(q, v, out):
    """out (3,) = R(q) v for a (complex or real) quaternion q (4,) (:func:`.study.rotation`)."""
    w, x, y, z = q[0], q[1], q[2], q[3]
    out[0] = (1 - 2 * (y * y + z * z)) * v[0] + 2 * (x * y - w * z) * v[1] + 2 * (x * z + w * y) * v[2]
    out[1] = 2 * (x * y + w * z) * v[0] + (1 - 2 * (x * x + z * z)) * v[1] + 2 * (y * z - w * x) * v[2]
    out[2] = 2 * (x * z - w * y) * v[0] + 2 * (y * z + w * x) * v[1] + (1 - 2 * (x * x + y * y)) * v[2]


@_jit
def poses(xn, status, s, ca, cb, q, p):
    """q (n, 4) = e and p (n, 3) m = s (-2 g e~)_vec + ca - R(q) cb of the normalised Study
    parameters of the centred platform scaled by s (m) (:func:`.study.pose_from_study`); NaN
    at infinity."""
    Rc = np.zeros(3, np.complex128)
    cbc = np.zeros(3, np.complex128)
    for k in range(3):
        cbc[k] = cb[k]
    for i in range(xn.shape[0]):
        e0, e1, e2, e3 = xn[i, 0], -xn[i, 1], -xn[i, 2], -xn[i, 3]          # e~
        g0, g1, g2, g3 = xn[i, 4], xn[i, 5], xn[i, 6], xn[i, 7]
        pv = (g0 * e1 + g1 * e0 + g2 * e3 - g3 * e2, g0 * e2 - g1 * e3 + g2 * e0 + g3 * e1,
              g0 * e3 + g1 * e2 - g2 * e1 + g3 * e0)
        for k in range(4):
            q[i, k] = np.nan if status[i] == AT_INFINITY else xn[i, k]
        qi = q[i]
        for k in range(4):
            if math.isnan(qi[k].real) or math.isnan(qi[k].imag):
                qi[k] = 0.0
        _rotate(qi, cbc, Rc)
        for k in range(3):
            p[i, k] = s * (-2.0 * pv[k]) + ca[k] - Rc[k]
        for k in range(4):
            q[i, k] = np.nan if status[i] == AT_INFINITY else xn[i, k]


@_jit
def _leg_error(base, platform, legs, q, p, Rb, v, r):
    """max_j |r_j(q, p) - legs_j| / legs_j of a real pose; Rb, v (6, 3) = R b_j, the legs; r (6,)."""
    err = 0.0
    for j in range(6):
        _rotate(q, platform[j], Rb[j])
        s2 = 0.0
        for k in range(3):
            v[j, k] = Rb[j, k] + p[k] - base[j, k]
            s2 += v[j, k] * v[j, k]
        r[j] = math.sqrt(s2)
        err = max(err, abs(r[j] - legs[j]) / legs[j])
    return err


@_jit
def _solve6(J, b):
    """b = J^-1 b (6, 6) real, partial pivoting (J overwritten); False if J is singular."""
    n = 6
    for col in range(n):
        piv = col
        for i in range(col + 1, n):
            if abs(J[i, col]) > abs(J[piv, col]):
                piv = i
        if J[piv, col] == 0.0:
            return False
        for k in range(n):
            J[col, k], J[piv, k] = J[piv, k], J[col, k]
        b[col], b[piv] = b[piv], b[col]
        for i in range(col + 1, n):
            f = J[i, col] / J[col, col]
            for k in range(col, n):
                J[i, k] -= f * J[col, k]
            b[i] -= f * b[col]
    for i in range(n - 1, -1, -1):
        acc = b[i]
        for k in range(i + 1, n):
            acc -= J[i, k] * b[k]
        b[i] = acc / J[i, i]
    return True


@_jit
def polish(base, platform, legs, q, p):
    """Newton from the real pose (q (4,), p (3,) m, both in place) on |R b_j + p - a_j| = legs_j
    (:mod:`.polish`: increment (dp, omega), R <- exp([omega]x) R), at most HEXAPOD_FK_POLISH_ITER
    steps, until every leg reproduces to HEXAPOD_FK_LEG_RTOL; q unit and sign-fixed.  Returns
    the relative leg error."""
    Rb, v, J = np.zeros((6, 3)), np.zeros((6, 3)), np.zeros((6, 6))
    r, d, dq = np.zeros(6), np.zeros(6), np.zeros(4)
    nq = math.sqrt(q[0] ** 2 + q[1] ** 2 + q[2] ** 2 + q[3] ** 2)
    for k in range(4):
        q[k] /= nq
    err = _leg_error(base, platform, legs, q, p, Rb, v, r)
    for _ in range(HEXAPOD_FK_POLISH_ITER):
        if not err > HEXAPOD_FK_LEG_RTOL:
            break
        for j in range(6):
            n0, n1, n2 = v[j, 0] / r[j], v[j, 1] / r[j], v[j, 2] / r[j]
            J[j, 0], J[j, 1], J[j, 2] = n0, n1, n2
            J[j, 3] = Rb[j, 1] * n2 - Rb[j, 2] * n1
            J[j, 4] = Rb[j, 2] * n0 - Rb[j, 0] * n2
            J[j, 5] = Rb[j, 0] * n1 - Rb[j, 1] * n0
            d[j] = legs[j] - r[j]
        if not _solve6(J, d):
            break
        for k in range(3):
            p[k] += d[k]
        th = math.sqrt(d[3] ** 2 + d[4] ** 2 + d[5] ** 2)
        sh = math.sin(0.5 * th) / max(th, SCALE_FLOOR) if th > 0 else 0.5
        w0, w1, w2, w3 = math.cos(0.5 * th), sh * d[3], sh * d[4], sh * d[5]
        dq[0] = w0 * q[0] - w1 * q[1] - w2 * q[2] - w3 * q[3]
        dq[1] = w0 * q[1] + w1 * q[0] + w2 * q[3] - w3 * q[2]
        dq[2] = w0 * q[2] - w1 * q[3] + w2 * q[0] + w3 * q[1]
        dq[3] = w0 * q[3] + w1 * q[2] - w2 * q[1] + w3 * q[0]
        nq = math.sqrt(dq[0] ** 2 + dq[1] ** 2 + dq[2] ** 2 + dq[3] ** 2)
        for k in range(4):
            q[k] = dq[k] / nq
        err = _leg_error(base, platform, legs, q, p, Rb, v, r)
    for k in range(4):
        if q[k] != 0.0:
            if q[k] < 0:
                for m in range(4):
                    q[m] = -q[m]
            break
    return err


@_jit
def real_solutions(base, platform, legs, q, p, xn, status, is_real, qr, pr, err, doubt):
    """The polished real poses of one platform (:func:`.solve._real_solutions`): is_real (40,),
    qr (40, 4), pr (40, 3) m, err (40,) (NaN where not tried) and doubt (40,) (in place)."""
    n = xn.shape[0]
    for i in range(n):
        size, im, fin = 1.0, 0.0, False
        for k in range(8):
            a = abs(xn[i, k])
            size = size if a != a or a <= size else a
            im = max(im, abs(xn[i, k].imag)) if xn[i, k].imag == xn[i, k].imag else np.inf
        im /= size
        fin = status[i] == REGULAR or status[i] == SINGULAR
        tried = fin and im <= HEXAPOD_FK_REAL_TRY_TOL
        is_real[i], doubt[i], err[i] = False, (fin and im > HEXAPOD_FK_REAL_TOL and tried) or status[i] == SINGULAR, np.nan
        for k in range(4):
            qr[i, k] = np.nan
        for k in range(3):
            pr[i, k] = np.nan
        if tried:
            for k in range(4):
                qr[i, k] = q[i, k].real
            for k in range(3):
                pr[i, k] = p[i, k].real
            err[i] = polish(base, platform, legs, qr[i], pr[i])
            is_real[i] = err[i] <= HEXAPOD_FK_LEG_RTOL
            doubt[i] = doubt[i] or (not is_real[i] and im <= HEXAPOD_FK_REAL_TOL)
    scale, polished = legs.max(), is_real.copy()
    for i in range(n):                   # two end points polished to one pose: count it once
        for j in range(i):
            if polished[i] and is_real[j]:
                dq = 0.0
                for k in range(4):
                    dq = max(dq, abs(qr[i, k] - qr[j, k]))
                dp = 0.0
                for k in range(3):
                    dp = max(dp, abs(pr[i, k] - pr[j, k]))
                if dq + dp / scale < HEXAPOD_FK_DISTINCT_TOL:
                    is_real[i], doubt[i], doubt[j] = False, True, True
