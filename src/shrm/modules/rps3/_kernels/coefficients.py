"""The coefficients of the 3-RPS univariate p(w), compiled, by polynomial arithmetic in t1
(derivation/rps3.md): R(t1, t2) = Res_t3(G_23, G_31) as a 5 x 5 table, then
P(t1) = Res_t2(G_12, R) from the roots alpha, beta of G_12 in t2,

    Res(f, g) = f2^4 g(alpha) g(beta) = sum_{i <= j} g_i g_j f0^i f2^(4-j) T_(j-i),

T_k = f2^k (alpha^k + beta^k) (T_0 = 1 on the diagonal, T_1 = -f1, T_2 = f1^2 - 2 f0 f2, ...),
every term a product of polynomials in t1: no evaluation nodes, each coefficient summed from
terms of its own degree (tests/test_rps3_kernels.py checks them against :mod:`..polynomial`).

Parity: each side has only the terms 1, t_j^2, t_k^2, t_j^2 t_k^2 and t_j t_k, so every
polynomial in t1 here is even or odd (f0, f2 even, f1 odd, T_k and A_j of the parity of k and
j, R[i] of the parity of i): the products skip the coefficients of the other parity, which are
exact zeros, and add the others in the order of the dense sums (the same bits, a quarter of
the work).
"""
import numba as nb
import numpy as np

#: scratch of :func:`w_coefficients`: (name, shape) of float64 arrays
SCRATCH = (("u", (3, 3)), ("v", (3, 3)), ("x", (3, 3)), ("R", (5, 5)), ("f", (3, 3)), ("f0", (5, 9)),
           ("f2", (5, 9)), ("T", (5, 9)), ("A", (5, 13)), ("B", (5, 13)), ("FT", (5, 5, 9)), ("P", (17,)))


@nb.njit(cache=True, error_model="numpy")
def sides(L, l, r, G):
    """G[p] (3, 3): coefficients t_j^a t_k^b of the sides p = (12, 23, 31) (:func:`..polynomial.side_biquadratic`)."""
    one, cos, sin = (1.0, 0.0, 1.0), (1.0, 0.0, -1.0), (0.0, 2.0, 0.0)
    for p in range(3):
        rj, rk = r[p], r[(p + 1) % 3]
        K = 3 * L * L + rj * rj + rk * rk - 3 * l * l
        for a in range(3):
            for b in range(3):
                G[p, a, b] = (K * one[a] * one[b] + 3 * L * rj * cos[a] * one[b] + 3 * L * rk * one[a] * cos[b]
                              + rj * rk * cos[a] * cos[b] - 2 * rj * rk * sin[a] * sin[b])


@nb.njit(cache=True, error_model="numpy")
def scratch():
    """The arrays of :data:`SCRATCH`, in its order."""
    return (np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((5, 5)), np.zeros((3, 3)),
            np.zeros((5, 9)), np.zeros((5, 9)), np.zeros((5, 9)), np.zeros((5, 13)), np.zeros((5, 13)),
            np.zeros((5, 5, 9)), np.zeros(17))


@nb.njit(cache=True, error_model="numpy")
def _mul(a, na, pa, b, nb_, pb, out):
    """out[:na + nb_ - 1] = a[:na] * b[:nb_] (ascending coefficients) of a of parity pa and b of
    parity pb (0 even, 1 odd: the coefficients of the other parity are zeros and skipped)."""
    for k in range(na + nb_ - 1):
        out[k] = 0.0
    for i in range(pa, na, 2):
        for j in range(pb, nb_, 2):
            out[i + j] += a[i] * b[j]


#: the (a, b, c, d) of Res_t3's products u[a, b] u[c, d] - v[a, b] x[c, d] that are not both
#: zero (u is even in t2 and in t1, v and x of odd total degree), in the dense loops' order
_RES_TERMS = np.array([(a, b, c, d) for a in range(3) for b in range(3) for c in range(3) for d in range(3)
                       if (a % 2 == 0 and b % 2 == 0 and c % 2 == 0 and d % 2 == 0)
                       or ((a + b) % 2 == 1 and (c + d) % 2 == 1)], dtype=np.int64)


@nb.njit(cache=True, error_model="numpy")
def _resultant_t3(G, u, v, x, R):
    """R[i, m] (t2^i t1^m) of Res_t3(G_23, G_31) = (A2 B0 - A0 B2)^2 - (A2 B1 - A1 B2)(A1 B0 - A0 B1),
    A_c(t2) = sum_a G_23[a, c] t2^a, B_c(t1) = sum_b G_31[c, b] t1^b."""
    for a in range(3):
        for b in range(3):
            u[a, b] = G[1, a, 2] * G[2, 0, b] - G[1, a, 0] * G[2, 2, b]
            v[a, b] = G[1, a, 2] * G[2, 1, b] - G[1, a, 1] * G[2, 2, b]
            x[a, b] = G[1, a, 1] * G[2, 0, b] - G[1, a, 0] * G[2, 1, b]
    R[:, :] = 0.0
    for m in range(_RES_TERMS.shape[0]):
        a, b, c, d = _RES_TERMS[m, 0], _RES_TERMS[m, 1], _RES_TERMS[m, 2], _RES_TERMS[m, 3]
        R[a + c, b + d] += u[a, b] * u[c, d] - v[a, b] * x[c, d]


@nb.njit(cache=True, error_model="numpy")
def _powers(G, f, f0, f2, T, h, t):
    """f[k] = G_12's coefficient of t2^k (a polynomial in t1), f0^i, f2^i (i = 0..4) and T_k
    (h, t (9,): scratch)."""
    for k in range(3):
        for a in range(3):
            f[k, a] = G[0, a, k]
    f0[:, :] = 0.0
    f2[:, :] = 0.0
    f0[0, 0] = f2[0, 0] = 1.0
    for i in range(1, 5):
        _mul(f0[i - 1], 2 * i - 1, 0, f[0], 3, 0, f0[i])
        _mul(f2[i - 1], 2 * i - 1, 0, f[2], 3, 0, f2[i])
    T[:, :] = 0.0
    T[0, 0] = 1.0
    for a in range(3):                                  # T_1 = -f1
        T[1, a] = -f[1, a]
    _mul(f[1], 3, 1, f[1], 3, 1, T[2])                  # T_k = -f1 T_(k-1) - f0 f2 T_(k-2)
    _mul(f[0], 3, 0, f[2], 3, 0, h)
    for a in range(5):
        T[2, a] -= 2.0 * h[a]
    for k in range(3, 5):
        _mul(T[k - 1], 2 * k - 1, (k - 1) % 2, T[1], 3, 1, T[k])
        _mul(T[k - 2], 2 * k - 3, k % 2, h, 5, 0, t)      # h = f0 f2
        for a in range(k % 2, 2 * k + 1, 2):
            T[k, a] -= t[a]


@nb.njit(cache=True, error_model="numpy")
def w_coefficients(G, sc, c):
    """p(w)'s coefficients c (9,) (ascending in w = t1^2), scaled to max |c| = 1, of the sides G
    (:func:`sides`); sc: :func:`scratch`.  Summed as sum_j g_j f2^(4-j) A_j with
    A_j = sum_(i <= j) g_i f0^i T_(j-i) (T_0 = 1 here: the diagonal terms count once)."""
    u, v, x, R, f, f0, f2, T, A, B, FT, P = sc
    _resultant_t3(G, u, v, x, R)
    _powers(G, f, f0, f2, T, A[0], A[1])
    for i in range(5):                                  # FT[i, k] = f0^i T_k, degree 2 (i + k)
        for k in range(5 - i):
            _mul(f0[i], 2 * i + 1, 0, T[k], 2 * k + 1, k % 2, FT[i, k])
    P[:] = 0.0
    for j in range(5):
        n = 5 + 2 * j
        A[j, :n] = 0.0
        for i in range(j + 1):                          # R[i] of parity i, FT[i, j - i] of j - i
            for a in range(i % 2, 5, 2):
                for b in range((j - i) % 2, 2 * j + 1, 2):
                    A[j, a + b] += R[i, a] * FT[i, j - i, b]
        _mul(f2[4 - j], 9 - 2 * j, 0, R[j], 5, j % 2, B[j])  # g_j f2^(4-j), degree 12 - 2j
        for a in range(j % 2, 13 - 2 * j, 2):           # the even powers of t1 only: P is even
            for b in range(j % 2, n, 2):
                P[a + b] += B[j, a] * A[j, b]
    m = 0.0
    for k in range(9):
        c[k] = P[2 * k]
        m = max(m, abs(c[k]))
    for k in range(9):
        c[k] = c[k] / m if m > 0 else c[k]
