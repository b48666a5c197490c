"""The 3-RPS forward kinematics as one univariate polynomial (derivation/rps3.md, derivation/rps3.py).

The platform triangle's sides |B_j - B_k|^2 = 3 l^2 with B_j = (L + r_j c_j) u_j + r_j s_j z
(c_j, s_j = cos, sin theta_j) read

    E_jk = 3 L^2 + r_j^2 + r_k^2 - 3 l^2 + 3 L r_j c_j + 3 L r_k c_k + r_j r_k c_j c_k - 2 r_j r_k s_j s_k = 0.

With t_j = tan(theta_j / 2) and the factor (1 + t_j^2)(1 + t_k^2) each is a biquadratic
G_jk(t_j, t_k) (:func:`side_biquadratic`).  R(t1, t2) = Res_t3(G_23, G_31) has degree 4 in t1
and t2; P(t1) = Res_t2(G_12, R) has degree 16 and is even (the mirror theta -> -theta), so it
is a polynomial p(w) of degree 8 in w = t1^2.  Its coefficients are computed here numerically,
as P on circles of nodes (6x6 Sylvester determinants) and a DFT per circle (:data:`RADII`);
derivation/rps3.py checks them against the exact resultant.
"""
import numpy as np

from ...tolerances import SCALE_FLOOR

#: coefficient vectors (t^0, t^1, t^2) of (1 + t^2), (1 + t^2) cos theta, (1 + t^2) sin theta
_ONE, _COS, _SIN = np.array([1.0, 0.0, 1.0]), np.array([1.0, 0.0, -1.0]), np.array([0.0, 2.0, 0.0])
#: the univariate's degree in t1 and w = t1^2; P is evaluated at t1 = rho exp(i pi n / 9),
#: n = 0..8 (w on a circle of radius rho^2), on the circles RADII; each coefficient of p(w)
#: is taken from the circle where its rounding error M(rho) / rho^(2k) is least (M the largest
#: |P| there): the coefficients span many decades when roots t1 are large (theta_1 near pi)
DEGREE_T, DEGREE_W = 16, 8
RADII = np.array([0.125, 1.0, 8.0, 64.0])
_N = DEGREE_W + 1
NODES = (RADII[:, None] * np.exp(1j * np.pi * np.arange(_N) / _N)).reshape(-1)
#: the circles of ``wide=True`` (:func:`w_coefficients`): RADII and six more, up to rho = 8^8 (|w|
#: up to 2.8e14), for univariates with roots beyond RADII's (RPS3_FAR_ROOT, :mod:`.fk_all`): there
#: the top coefficients from rho = 64 are off by up to ~20 % (legs [2 + 2^-20, 2, 1] m, L = l =
#: 1 m: c8 22 %, c7 1e-6, against the compiled engine's polynomial arithmetic), from these 6e-15
RADII_WIDE = 8.0 ** np.arange(-1, 9)
NODES_WIDE = (RADII_WIDE[:, None] * np.exp(1j * np.pi * np.arange(_N) / _N)).reshape(-1)


def side_biquadratic(L, l, rj, rk):
    """G[..., a, b] (m^2): the coefficient of t_j^a t_k^b of (1 + t_j^2)(1 + t_k^2) E_jk."""
    L, l, rj, rk = (_array(x)[..., None, None] for x in (L, l, rj, rk))
    K = 3 * L * L + rj * rj + rk * rk - 3 * l * l
    o = np.multiply.outer
    return (K * o(_ONE, _ONE) + 3 * L * rj * o(_COS, _ONE) + 3 * L * rk * o(_ONE, _COS)
            + rj * rk * o(_COS, _COS) - 2 * rj * rk * o(_SIN, _SIN))


def _array(x):
    """x as a float array (an object array, e.g. of sympy symbols, stays one)."""
    a = np.asarray(x)
    return a if a.dtype == object else a.astype(float)


def side_polynomials(L, l, legs):
    """(G_12, G_23, G_31), each (..., 3, 3), of legs (..., 3) (m)."""
    r = [legs[..., j] for j in range(3)]
    return side_biquadratic(L, l, r[0], r[1]), side_biquadratic(L, l, r[1], r[2]), side_biquadratic(L, l, r[2], r[0])


def _conv(a, b):
    """Products of polynomials a (..., m) and b (..., n) (ascending coefficients): (..., m + n - 1)."""
    out = np.zeros(np.broadcast_shapes(a.shape[:-1], b.shape[:-1]) + (a.shape[-1] + b.shape[-1] - 1,), a.dtype)
    for i in range(a.shape[-1]):
        out[..., i:i + b.shape[-1]] += a[..., i:i + 1] * b
    return out


def _res_quadratics(a, b):
    """Res(a, b) of quadratics with coefficients a[k], b[k] (ascending; polynomial arrays)."""
    return (_conv(_conv(a[2], b[0]) - _conv(a[0], b[2]), _conv(a[2], b[0]) - _conv(a[0], b[2]))
            - _conv(_conv(a[2], b[1]) - _conv(a[1], b[2]), _conv(a[1], b[0]) - _conv(a[0], b[1])))


def univariate_at(G12, G23, G31, t1):
    """P(t1) (..., n) = Res_t2(G_12, Res_t3(G_23, G_31)) at points t1 (n,) (complex)."""
    pw = t1[:, None] ** np.arange(3)                                     # (n, 3)
    f = np.einsum("...ab,na->...nb", G12, pw)                            # G_12 in t2: (..., n, 3)
    b = np.einsum("...cb,nb->...nc", G31, pw)                            # G_31 in t3: (..., n, 3) numbers
    a = [np.broadcast_to(G23[..., None, :, c], b.shape[:-1] + (3,)).astype(complex) for c in range(3)]
    R = _res_quadratics(a, [b[..., c:c + 1] for c in range(3)])          # (..., n, 5) in t2
    return np.linalg.det(_sylvester(f, R))


def _sylvester(f, g):
    """Sylvester matrices (..., 6, 6) of f (..., 3) and g (..., 5) (ascending), as sympy builds them."""
    S = np.zeros(f.shape[:-1] + (6, 6), f.dtype)
    for i in range(4):
        S[..., i, i:i + 3] = f[..., ::-1]
    for i in range(2):
        S[..., 4 + i, i:i + 5] = g[..., ::-1]
    return S


def w_coefficients_unscaled(L, l, legs, wide=False):
    """Coefficients (..., 9) (ascending in w) of p(w) = P(t1), w = t1^2, P = Res_t2(G_12,
    Res_t3(G_23, G_31)) (m^24); ``wide``: from the circles RADII_WIDE (a circle whose values
    overflow is never the best)."""
    G = side_polynomials(np.asarray(L, float), np.asarray(l, float), np.asarray(legs, float))
    if not wide:
        return _from_circles(G, RADII, NODES)
    with np.errstate(over="ignore", invalid="ignore"):
        return _from_circles(G, RADII_WIDE, NODES_WIDE, finite=True)


def _from_circles(G, radii, nodes, finite=False):
    """p(w)'s coefficients (..., 9) of the sides G from P on the circles ``radii`` (``nodes``),
    each from the circle where its rounding error is least (``finite``: non-finite errors last)."""
    vals = univariate_at(*G, nodes).reshape(G[0].shape[:-2] + (radii.size, _N))
    c = np.fft.fft(vals, axis=-1) / _N                                 # a_k rho^(2k), (..., circles, k)
    k = np.arange(_N)
    err = np.max(np.abs(vals), -1)[..., None] / radii[:, None] ** (2 * k)  # (..., circles, k)
    if finite:
        err = np.where(np.isfinite(err), err, np.inf)
    best = np.argmin(err, -2)[..., None, :]
    return np.take_along_axis(c.real / radii[:, None] ** (2 * k), best, -2)[..., 0, :]


def univariate_coefficients(L, l, legs):
    """Coefficients (..., 17) (ascending in t1) of P(t1) (m^24): those of p(w), odd ones 0."""
    cw = w_coefficients_unscaled(L, l, legs)
    c = np.zeros(cw.shape[:-1] + (DEGREE_T + 1,))
    c[..., ::2] = cw
    return c


def w_coefficients(L, l, legs, wide=False):
    """Coefficients (..., 9) (ascending) of p(w), scaled to max |coefficient| = 1 (``wide``: as
    :func:`w_coefficients_unscaled`)."""
    c = w_coefficients_unscaled(L, l, legs, wide)
    return c / np.max(np.abs(c), -1, keepdims=True)


def w_roots(c, deflate=False):
    """The 8 complex roots (..., 8) of p(w) (..., 9) as companion eigenvalues (inf where the degree
    drops: the leading coefficient at most SCALE_FLOOR; with ``deflate``, the roots of the
    polynomial without its leading coefficients at most SCALE_FLOOR, inf for the others)."""
    if deflate:
        return np.stack([_deflated_roots(row) for row in c.reshape(-1, 9)]).reshape(c.shape[:-1] + (8,))
    shape = c.shape[:-1]
    lead = c[..., -1]
    ok = np.abs(lead) > SCALE_FLOOR
    M = np.zeros(shape + (8, 8))
    M[..., 1:, :-1] = np.eye(7)
    with np.errstate(divide="ignore", invalid="ignore"):
        M[..., :, -1] = -c[..., :-1] / np.where(ok, lead, 1.0)[..., None]
    roots = np.linalg.eigvals(M)
    return np.where(ok[..., None], roots, np.inf)


def _deflated_roots(c):
    """The roots (8,) of one p(w) (c (9,)) of the degree its coefficients above SCALE_FLOOR give, inf padded."""
    big = np.flatnonzero(np.abs(c) > SCALE_FLOOR)
    d = int(big[-1]) if big.size else 0
    z = np.full(8, np.inf + 0j)
    if d:
        z[:d] = np.roots(c[:d + 1][::-1])
    return z
