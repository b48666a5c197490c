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
from ....tolerances import RPS3_NEWTON_STEP_TOL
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
    also T and J.  Returns its legs (r1, r2, r3) (m).  gamma = -2 atan(t), t = tan(beta/2)
    tan(lambda/2), so cos gamma = (1 - t^2) / (1 + t^2), sin gamma = -2 t / (1 + t^2)."""
    cb, sb, cl, sl = math.cos(b), math.sin(b), math.cos(lam), math.sin(lam)
    tb, tl = _half_tan(cb, sb, b), _half_tan(cl, sl, lam)
    t = tb * tl
    den = 1.0 / (1.0 + t * t)
    cg, sg = (1.0 - t * t) * den, -2.0 * t * den
    # R = Rx(beta) Ry(lambda) Rz(gamma); Rx Ry = [[cl, 0, sl], [sb sl, cb, -sb cl], [-cb sl, sb, cb cl]]
    a10, a20 = sb * sl, -cb * sl
    K[k, _R + 0], K[k, _R + 1], K[k, _R + 2] = cl * cg, -cl * sg, sl
    K[k, _R + 3], K[k, _R + 4], K[k, _R + 5] = a10 * cg + cb * sg, -a10 * sg + cb * cg, -sb * cl
    K[k, _R + 6], K[k, _R + 7], K[k, _R + 8] = a20 * cg + sb * sg, -a20 * sg + sb * cg, cb * cl
    x = y = 0.0
    for j in range(3):  # (x, y) = -(2 l / 3) sum_j w_j (w_j . R u_j)
        ux, uy = _UX[j], _UY[j]
        c = (_WX[j] * (K[k, _R + 0] * ux + K[k, _R + 1] * uy) + _WY[j] * (K[k, _R + 3] * ux + K[k, _R + 4] * uy))
        x += c * _WX[j]
        y += c * _WY[j]
    f = -(2.0 / 3.0) * l
    K[k, _O + 0], K[k, _O + 1], K[k, _O + 2] = f * x, f * y, Z
    r0 = _leg(L, l, K, k, 0)
    r1 = _leg(L, l, K, k, 1)
    r2 = _leg(L, l, K, k, 2)
    if jac:
        D = 1.0 + t * t
        gb, gl = -tl * (1.0 + tb * tb) / D, -tb * (1.0 + tl * tl) / D
        _twist_map(l, K, k, gb, gl, cb, sb)
        _leg_jacobian(L, l, K, k, r0, r1, r2)
    return r0, r1, r2


@njit(cache=True, inline="always")
def _half_tan(c, s, a):
    """tan(a / 2) from c = cos a, s = sin a: s / (1 + c) where c > -1/2 (no cancellation), else
    by the tangent itself."""
    return s / (1.0 + c) if c > -0.5 else math.tan(0.5 * a)


@njit(cache=True, inline="always")
def _ru(K, k, j, i):
    """Entry i of R u_j."""
    return K[k, _R + 3 * i] * _UX[j] + K[k, _R + 3 * i + 1] * _UY[j]


@njit(cache=True, inline="always")
def _leg(L, l, K, k, j):
    """|B_j - A_j| (m): B_j = o + l R u_j, A_j = L u_j (m_i0)."""
    d0 = K[k, _O + 0] + l * _ru(K, k, j, 0) - L * _UX[j]
    d1 = K[k, _O + 1] + l * _ru(K, k, j, 1) - L * _UY[j]
    d2 = K[k, _O + 2] + l * _ru(K, k, j, 2)
    return math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)


@njit(cache=True, error_model="numpy")
def _twist_map(l, K, k, gb, gl, cb, sb):
    """T (6 x 3) into K[k] (:func:`..jacobian.twist_map`): omega per unit rate of beta, lambda is
    e_x + g_b ez and Rx(beta) e_y + g_l ez (ez = Rx Ry e_z, g the yaw rates); v = (0, 0, 1) per
    unit rate of Z and, per unit rate of the angles, d(x, y) = -(2 l / 3) sum_j w_j (w_j .
    (omega x R u_j))."""
    e0, e1, e2 = K[k, _R + 2], K[k, _R + 5], K[k, _R + 8]
    K[k, _T + 0], K[k, _T + 3], K[k, _T + 6] = 0.0, 0.0, 1.0
    K[k, _T + 9], K[k, _T + 12], K[k, _T + 15] = 0.0, 0.0, 0.0
    for q in range(1, 3):
        if q == 1:
            w0, w1, w2 = 1.0 + gb * e0, gb * e1, gb * e2
        else:
            w0, w1, w2 = gl * e0, cb + gl * e1, sb + gl * e2
        vx = vy = 0.0
        for j in range(3):
            a0, a1, a2 = _ru(K, k, j, 0), _ru(K, k, j, 1), _ru(K, k, j, 2)
            c = _WX[j] * (w1 * a2 - w2 * a1) + _WY[j] * (w2 * a0 - w0 * a2)
            vx += c * _WX[j]
            vy += c * _WY[j]
        f = -(2.0 / 3.0) * l
        K[k, _T + q], K[k, _T + 3 + q], K[k, _T + 6 + q] = f * vx, f * vy, 0.0
        K[k, _T + 9 + q], K[k, _T + 12 + q], K[k, _T + 15 + q] = w0, w1, w2


@njit(cache=True, error_model="numpy")
def _leg_jacobian(L, l, K, k, r0, r1, r2):
    """J (3 x 3) into K[k]: J[j, q] = e_j . (v_q + omega_q x l R u_j), e_j the unit vector
    A_j -> B_j, (v_q, omega_q) column q of T (:func:`..jacobian.leg_jacobian`)."""
    for j in range(3):
        a0, a1, a2 = l * _ru(K, k, j, 0), l * _ru(K, k, j, 1), l * _ru(K, k, j, 2)
        ir = 1.0 / (r0 if j == 0 else (r1 if j == 1 else r2))
        d0 = (K[k, _O + 0] + a0 - L * _UX[j]) * ir
        d1 = (K[k, _O + 1] + a1 - L * _UY[j]) * ir
        d2 = (K[k, _O + 2] + a2) * ir
        for q in range(3):
            w0, w1, w2 = K[k, _T + 9 + q], K[k, _T + 12 + q], K[k, _T + 15 + q]
            v0 = K[k, _T + q] + (w1 * a2 - w2 * a1)
            v1 = K[k, _T + 3 + q] + (w2 * a0 - w0 * a2)
            v2 = K[k, _T + 6 + q] + (w0 * a1 - w1 * a0)
            K[k, _J + 3 * j + q] = d0 * v0 + d1 * v1 + d2 * v2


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
