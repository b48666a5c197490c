"""p(w)'s coefficients (:func:`.coefficients.w_coefficients`) of CLANES modules side by side (SIMD).

Every polynomial of :mod:`.coefficients` is here an array of rows of CLANES (its last axis: one
module per lane), and every product of two polynomials loops over the lanes innermost (unsigned
indices: the compiler turns the loop into SIMD code).  Each lane does exactly the operations of
:func:`.coefficients.w_coefficients` on its module, in the same order (the same parities skipped),
so the coefficients are the bits of a module alone (tests/test_rps3_kernels.py).
"""
import numba as nb
import numpy as np

from .coefficients import _RES_TERMS, sides

#: modules side by side (a multiple of the SIMD width; the scratch stays in the first-level cache)
CLANES = 16
_OPTS = dict(cache=True, error_model="numpy")


@nb.njit(**_OPTS)
def _addmul(o, x, y):
    """o += x * y, lane by lane (rows (CLANES,))."""
    for q in range(np.uint64(CLANES)):
        o[q] += x[q] * y[q]


@nb.njit(**_OPTS)
def _mul(a, na, pa, b, nb_, pb, out):
    """:func:`.coefficients._mul` in every lane: out[:na + nb_ - 1] = a[:na] * b[:nb_] (rows of lanes)."""
    out[:na + nb_ - 1] = 0.0
    for i in range(pa, na, 2):
        for j in range(pb, nb_, 2):
            _addmul(out[i + j], a[i], b[j])


@nb.njit(**_OPTS)
def _resultant_t3(G, u, v, x, R):
    """:func:`.coefficients._resultant_t3` in every lane (G (3, 3, 3, CLANES))."""
    for a in range(3):
        for b in range(3):
            for q in range(np.uint64(CLANES)):
                u[a, b, q] = G[1, a, 2, q] * G[2, 0, b, q] - G[1, a, 0, q] * G[2, 2, b, q]
                v[a, b, q] = G[1, a, 2, q] * G[2, 1, b, q] - G[1, a, 1, q] * G[2, 2, b, q]
                x[a, b, q] = G[1, a, 1, q] * G[2, 0, b, q] - G[1, a, 0, q] * G[2, 1, b, q]
    R[:] = 0.0
    for m in range(_RES_TERMS.shape[0]):
        a, b, c, d = _RES_TERMS[m, 0], _RES_TERMS[m, 1], _RES_TERMS[m, 2], _RES_TERMS[m, 3]
        o, ua, uc, va, xc = R[a + c, b + d], u[a, b], u[c, d], v[a, b], x[c, d]
        for q in range(np.uint64(CLANES)):
            o[q] += ua[q] * uc[q] - va[q] * xc[q]


@nb.njit(**_OPTS)
def _powers(G, f, f0, f2, T, h, t):
    """:func:`.coefficients._powers` in every lane."""
    for k in range(3):
        for a in range(3):
            f[k, a, :] = G[0, a, k, :]
    f0[:] = 0.0
    f2[:] = 0.0
    f0[0, 0, :] = 1.0
    f2[0, 0, :] = 1.0
    for i in range(1, 5):
        _mul(f0[i - 1], 2 * i - 1, 0, f[0], 3, 0, f0[i])
        _mul(f2[i - 1], 2 * i - 1, 0, f[2], 3, 0, f2[i])
    T[:] = 0.0
    T[0, 0, :] = 1.0
    for a in range(3):
        for q in range(np.uint64(CLANES)):
            T[1, a, q] = -f[1, a, q]
    _mul(f[1], 3, 1, f[1], 3, 1, T[2])
    _mul(f[0], 3, 0, f[2], 3, 0, h)
    for a in range(5):
        for q in range(np.uint64(CLANES)):
            T[2, a, q] -= 2.0 * h[a, q]
    for k in range(3, 5):
        _mul(T[k - 1], 2 * k - 1, (k - 1) % 2, T[1], 3, 1, T[k])
        _mul(T[k - 2], 2 * k - 3, k % 2, h, 5, 0, t)
        for a in range(k % 2, 2 * k + 1, 2):
            for q in range(np.uint64(CLANES)):
                T[k, a, q] -= t[a, q]


@nb.njit(**_OPTS)
def scratch():
    """G (3, 3, 3) and the arrays of :data:`.coefficients.SCRATCH`, each with a last axis of CLANES lanes."""
    Q = CLANES
    return (np.zeros((3, 3, 3, Q)), np.zeros((3, 3, Q)), np.zeros((3, 3, Q)), np.zeros((3, 3, Q)), np.zeros((5, 5, Q)),
            np.zeros((3, 3, Q)), np.zeros((5, 9, Q)), np.zeros((5, 9, Q)), np.zeros((5, 9, Q)), np.zeros((5, 13, Q)),
            np.zeros((5, 13, Q)), np.zeros((5, 5, 9, Q)), np.zeros((17, Q)))


@nb.njit(**_OPTS)
def _lane_sum(sc):
    """P (17, CLANES) of the lanes' sides G (:func:`.coefficients.w_coefficients`, before scaling)."""
    G, u, v, x, R, f, f0, f2, T, A, B, FT, P = sc
    _resultant_t3(G, u, v, x, R)
    _powers(G, f, f0, f2, T, A[0], A[1])
    for i in range(5):
        for k in range(5 - i):
            _mul(f0[i], 2 * i + 1, 0, T[k], 2 * k + 1, k % 2, FT[i, k])
    P[:] = 0.0
    for j in range(5):
        n = 5 + 2 * j
        A[j, :n] = 0.0
        for i in range(j + 1):
            for a in range(i % 2, 5, 2):
                for b in range((j - i) % 2, 2 * j + 1, 2):
                    _addmul(A[j, a + b], R[i, a], FT[i, j - i, b])
        _mul(f2[4 - j], 9 - 2 * j, 0, R[j], 5, j % 2, B[j])
        for a in range(j % 2, 13 - 2 * j, 2):
            for b in range(j % 2, n, 2):
                _addmul(P[a + b], B[j, a], A[j, b])
    return P


@nb.njit(**_OPTS)
def lane_coefficients(L, l, r, s, C):
    """p(w)'s coefficients C (n, 9) (max |c| = 1) of modules L, l (n,), legs r (n, 3) in units of
    s (n,), CLANES at a time (idle lanes repeat the group's first module)."""
    n = L.shape[0]
    sc = scratch()
    Gs, rr = np.zeros((3, 3, 3)), np.zeros(3)
    for g in range(0, n, CLANES):
        for q in range(CLANES):
            i = g + q if g + q < n else g
            for j in range(3):
                rr[j] = r[i, j] / s[i]
            sides(L[i] / s[i], l[i] / s[i], rr, Gs)
            sc[0][:, :, :, q] = Gs
        P = _lane_sum(sc)
        for q in range(min(CLANES, n - g)):
            c, m = C[g + q], 0.0
            for k in range(9):
                c[k] = P[2 * k, q]
                m = max(m, abs(c[k]))
            for k in range(9):
                c[k] = c[k] / m if m > 0 else c[k]
