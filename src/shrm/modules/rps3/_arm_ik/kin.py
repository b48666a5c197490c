"""One 3-RPS module, compiled: the pose's frame (with the parasitic x, y, yaw), its legs (the
closed-form IK), the twist map and the 3x3 leg Jacobian, sigma_min, and Newton to given legs.

The formulas of :mod:`..geometry` (frame, ik) and :mod:`..jacobian` (twist_map, leg_jacobian,
leg_sigma_min) for scalars; they agree with those to rounding (tests/test_rps3_arm_ik.py).
Each module's values live in one row of a record K (n, NK) whose fields :data:`RECORD`
declares.  Frames and units: :mod:`shrm.conventions` (R = R(m_i0 <- m_i1), o the platform
centre o_i in m_i0 (m); the twist [v at o_i; omega] in m_i0).

Imported only when numba is installed (extra ``fast``).
"""
import math

from numba import njit

from ....numerics._kernels.linalg import _sigma_min3
from ..tolerances import RPS3_NEWTON_STEP_TOL
from ..geometry import U, W

#: the fields of a module's row of the record K: the rotation R (row-major), the centre o (m),
#: the twist map T (6 x 3 row-major: [v; omega] per unit rate of Z, beta, lambda) and the leg
#: Jacobian J = d r / d(Z, beta, lambda) (3 x 3 row-major, rows: legs)
RECORD = (("R", 9), ("o", 3), ("T", 18), ("J", 9))


def _offsets(fields):
    out, at = [], 0
    for _, size in fields:
        out.append(at)
        at += size
    return tuple(out) + (at,)


_R, _O, _T, _J, NK = _offsets(RECORD)

#: u_j and w_j = z x u_j (:mod:`..geometry`), x and y entries (their z entries are 0)
_UX, _UY = (float(U[0, 0]), float(U[1, 0]), float(U[2, 0])), (float(U[0, 1]), float(U[1, 1]), float(U[2, 1]))
_WX, _WY = (float(W[0, 0]), float(W[1, 0]), float(W[2, 0])), (float(W[0, 1]), float(W[1, 1]), float(W[2, 1]))


@njit(cache=True, error_model="numpy")
def _module(L, l, Z, b, lam, K, k, jac):
    """Module k (sizes L, l, m) at pose (Z m, beta, lambda rad): R and o into K[k]; with ``jac``
    also T and J.  Returns its legs (r1, r2, r3) (m) (:func:`_module_cs`)."""
    return _module_cs(L, l, Z, b, lam, math.cos(b), math.sin(b), math.cos(lam), math.sin(lam), K, k, jac)


@njit(cache=True, error_model="numpy")
def _module_cs(L, l, Z, b, lam, cb, sb, cl, sl, K, k, jac):
    """:func:`_module` given the cosines and sines cb, sb, cl, sl of beta and lambda.
    gamma = -2 atan(t), t = tan(beta/2) tan(lambda/2), so cos gamma = (1 - t^2) / (1 + t^2),
    sin gamma = -2 t / (1 + t^2).  (Every value in registers, stored into K once: a store into
    K between loads of it would make each load go through memory.)"""
    tb, tl = _half_tan(cb, sb, b), _half_tan(cl, sl, lam)
    t = tb * tl
    den = 1.0 / (1.0 + t * t)
    cg, sg = (1.0 - t * t) * den, -2.0 * t * den
    # R = Rx(beta) Ry(lambda) Rz(gamma); Rx Ry = [[cl, 0, sl], [sb sl, cb, -sb cl], [-cb sl, sb, cb cl]]
    a10, a20 = sb * sl, -cb * sl
    R00, R01, R02 = cl * cg, -cl * sg, sl
    R10, R11, R12 = a10 * cg + cb * sg, -a10 * sg + cb * cg, -sb * cl
    R20, R21, R22 = a20 * cg + sb * sg, -a20 * sg + sb * cg, cb * cl
    u00, u01, u02 = _rotated(R00, R01, R10, R11, R20, R21, 0)  # R u_j
    u10, u11, u12 = _rotated(R00, R01, R10, R11, R20, R21, 1)
    u20, u21, u22 = _rotated(R00, R01, R10, R11, R20, R21, 2)
    f = -(2.0 / 3.0) * l  # (x, y) = -(2 l / 3) sum_j w_j (w_j . R u_j)
    c0, c1, c2 = (_WX[0] * u00 + _WY[0] * u01, _WX[1] * u10 + _WY[1] * u11, _WX[2] * u20 + _WY[2] * u21)
    x = f * (c0 * _WX[0] + c1 * _WX[1] + c2 * _WX[2])
    y = f * (c0 * _WY[0] + c1 * _WY[1] + c2 * _WY[2])
    d00, d01, d02 = x + l * u00 - L * _UX[0], y + l * u01 - L * _UY[0], Z + l * u02  # B_j - A_j
    d10, d11, d12 = x + l * u10 - L * _UX[1], y + l * u11 - L * _UY[1], Z + l * u12
    d20, d21, d22 = x + l * u20 - L * _UX[2], y + l * u21 - L * _UY[2], Z + l * u22
    r0 = math.sqrt(d00 * d00 + d01 * d01 + d02 * d02)
    r1 = math.sqrt(d10 * d10 + d11 * d11 + d12 * d12)
    r2 = math.sqrt(d20 * d20 + d21 * d21 + d22 * d22)
    K[k, _R + 0], K[k, _R + 1], K[k, _R + 2] = R00, R01, R02
    K[k, _R + 3], K[k, _R + 4], K[k, _R + 5] = R10, R11, R12
    K[k, _R + 6], K[k, _R + 7], K[k, _R + 8] = R20, R21, R22
    K[k, _O + 0], K[k, _O + 1], K[k, _O + 2] = x, y, Z
    if not jac:
        return r0, r1, r2
    # the twist map (:func:`..jacobian.twist_map`): omega per unit rate of beta, lambda is
    # e_x + g_b ez and Rx(beta) e_y + g_l ez (ez = R e_z, g the yaw rates); v = (0, 0, 1) per unit
    # rate of Z and, per unit rate of an angle, d(x, y) = -(2 l / 3) sum_j w_j (w_j . (omega x R u_j))
    D = 1.0 + t * t
    gb, gl = -tl * (1.0 + tb * tb) / D, -tb * (1.0 + tl * tl) / D
    wb0, wb1, wb2 = 1.0 + gb * R02, gb * R12, gb * R22
    wl0, wl1, wl2 = gl * R02, cb + gl * R12, sb + gl * R22
    vb0, vb1 = _centre_rate(f, wb0, wb1, wb2, u00, u01, u02, u10, u11, u12, u20, u21, u22)
    vl0, vl1 = _centre_rate(f, wl0, wl1, wl2, u00, u01, u02, u10, u11, u12, u20, u21, u22)
    K[k, _T + 0], K[k, _T + 1], K[k, _T + 2] = 0.0, vb0, vl0
    K[k, _T + 3], K[k, _T + 4], K[k, _T + 5] = 0.0, vb1, vl1
    K[k, _T + 6], K[k, _T + 7], K[k, _T + 8] = 1.0, 0.0, 0.0
    K[k, _T + 9], K[k, _T + 10], K[k, _T + 11] = 0.0, wb0, wl0
    K[k, _T + 12], K[k, _T + 13], K[k, _T + 14] = 0.0, wb1, wl1
    K[k, _T + 15], K[k, _T + 16], K[k, _T + 17] = 0.0, wb2, wl2
    # the leg Jacobian (:func:`..jacobian.leg_jacobian`): J[j, q] = e_j . (v_q + omega_q x l R u_j)
    i0, i1, i2 = 1.0 / r0, 1.0 / r1, 1.0 / r2
    _jacobian_row(K, k, 0, d00 * i0, d01 * i0, d02 * i0, l * u00, l * u01, l * u02, vb0, vb1, wb0, wb1, wb2,
                  vl0, vl1, wl0, wl1, wl2)
    _jacobian_row(K, k, 1, d10 * i1, d11 * i1, d12 * i1, l * u10, l * u11, l * u12, vb0, vb1, wb0, wb1, wb2,
                  vl0, vl1, wl0, wl1, wl2)
    _jacobian_row(K, k, 2, d20 * i2, d21 * i2, d22 * i2, l * u20, l * u21, l * u22, vb0, vb1, wb0, wb1, wb2,
                  vl0, vl1, wl0, wl1, wl2)
    return r0, r1, r2


@njit(cache=True, inline="always")
def _half_tan(c, s, a):
    """tan(a / 2) from c = cos a, s = sin a: s / (1 + c) where c > -1/2 (no cancellation), else
    by the tangent itself."""
    return s / (1.0 + c) if c > -0.5 else math.tan(0.5 * a)


@njit(cache=True, inline="always")
def _rotated(R00, R01, R10, R11, R20, R21, j):
    """R u_j (u_j has no z entry)."""
    return R00 * _UX[j] + R01 * _UY[j], R10 * _UX[j] + R11 * _UY[j], R20 * _UX[j] + R21 * _UY[j]


@njit(cache=True, inline="always")
def _centre_rate(f, w0, w1, w2, u00, u01, u02, u10, u11, u12, u20, u21, u22):
    """d(x, y) = f sum_j w_j (w_j . (omega x R u_j)) of an angular rate omega (f = -2 l / 3)."""
    c0 = _WX[0] * (w1 * u02 - w2 * u01) + _WY[0] * (w2 * u00 - w0 * u02)
    c1 = _WX[1] * (w1 * u12 - w2 * u11) + _WY[1] * (w2 * u10 - w0 * u12)
    c2 = _WX[2] * (w1 * u22 - w2 * u21) + _WY[2] * (w2 * u20 - w0 * u22)
    return f * (c0 * _WX[0] + c1 * _WX[1] + c2 * _WX[2]), f * (c0 * _WY[0] + c1 * _WY[1] + c2 * _WY[2])


@njit(cache=True, inline="always")
def _jacobian_row(K, k, j, e0, e1, e2, a0, a1, a2, vb0, vb1, wb0, wb1, wb2, vl0, vl1, wl0, wl1, wl2):
    """Row j of J into K[k]: e . (0, 0, 1) and e . (v + omega x a) for the two angles (v's z is 0)."""
    K[k, _J + 3 * j] = e2
    K[k, _J + 3 * j + 1] = (e0 * (vb0 + (wb1 * a2 - wb2 * a1)) + e1 * (vb1 + (wb2 * a0 - wb0 * a2))
                            + e2 * (wb0 * a1 - wb1 * a0))
    K[k, _J + 3 * j + 2] = (e0 * (vl0 + (wl1 * a2 - wl2 * a1)) + e1 * (vl1 + (wl2 * a0 - wl0 * a2))
                            + e2 * (wl0 * a1 - wl1 * a0))


@njit(cache=True, error_model="numpy")
def _sigma(L, K, k, Js, sing_tol):
    """sigma_min of module k's J with columns scaled by (1, 1/L, 1/L) (pure number; Js scratch
    (9,)) -- or, where the bound sigma_min >= |det Js| / |Js|_F**2 already shows it >= sing_tol,
    that bound (as the 2-UPS/PS+RPS kernel's leg Jacobian)."""
    iL = 1.0 / L
    for j in range(3):
        Js[3 * j] = K[k, _J + 3 * j]
        Js[3 * j + 1] = K[k, _J + 3 * j + 1] * iL
        Js[3 * j + 2] = K[k, _J + 3 * j + 2] * iL
    a, b, c, d, e, f, g, h, i = Js[0], Js[1], Js[2], Js[3], Js[4], Js[5], Js[6], Js[7], Js[8]
    det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)
    fro = a * a + b * b + c * c + d * d + e * e + f * f + g * g + h * h + i * i
    bound = abs(det) / fro
    return bound if bound >= sing_tol else _sigma_min3(Js)


@njit(cache=True, error_model="numpy")
def _newton(L, l, r0, r1, r2, x, q0, q1, q2, K, k, max_iter, res_stop):
    """Newton on the legs of pose x (3,) (in place) = (r0, r1, r2) (m) (:func:`..polish.newton`),
    from x whose legs are (q0, q1, q2) and whose K[k] (with J) is computed; K[k] at the result.
    Stops after max_iter steps, at a step below RPS3_NEWTON_STEP_TOL (Z/L and rad), at a
    singular J, or once the residual is <= res_stop (m; 0: never).  Returns the residual
    max_j |r_j(x) - r_j| (m) and the legs of x (m)."""
    for _ in range(max_iter):
        f0, f1, f2 = q0 - r0, q1 - r1, q2 - r2
        if max(abs(f0), abs(f1), abs(f2)) <= res_stop:
            break
        ok, s0, s1, s2 = _solve_j(K, k, f0, f1, f2)
        if not ok:
            break
        x[0] -= s0
        x[1] -= s1
        x[2] -= s2
        q0, q1, q2 = _module(L, l, x[0], x[1], x[2], K, k, True)
        if max(abs(s0) / L, abs(s1), abs(s2)) <= RPS3_NEWTON_STEP_TOL:
            break
    return max(abs(q0 - r0), abs(q1 - r1), abs(q2 - r2)), q0, q1, q2


@njit(cache=True, inline="always")
def _solve_j(K, k, f0, f1, f2):
    """(ok, s) with J s = f (J of K[k], by its adjugate); ok False where J is singular or s is
    not finite."""
    a, b, c = K[k, _J + 0], K[k, _J + 1], K[k, _J + 2]
    d, e, f = K[k, _J + 3], K[k, _J + 4], K[k, _J + 5]
    g, h, i = K[k, _J + 6], K[k, _J + 7], K[k, _J + 8]
    A0, A1, A2 = e * i - f * h, f * g - d * i, d * h - e * g
    det = a * A0 + b * A1 + c * A2
    if not (det != 0.0 and math.isfinite(det)):
        return False, 0.0, 0.0, 0.0
    idet = 1.0 / det
    s0 = (A0 * f0 + (c * h - b * i) * f1 + (b * f - c * e) * f2) * idet
    s1 = (A1 * f0 + (a * i - c * g) * f1 + (c * d - a * f) * f2) * idet
    s2 = (A2 * f0 + (b * g - a * h) * f1 + (a * e - b * d) * f2) * idet
    return math.isfinite(s0) and math.isfinite(s1) and math.isfinite(s2), s0, s1, s2
