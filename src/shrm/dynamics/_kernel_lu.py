"""6 x 6 LU factors with partial pivoting for the compiled inverse dynamics (:mod:`._kernels`):
a module Jacobian factored once, solved with it (the twists) and with its transpose (the three
parts of the forces together); the pivots' reciprocals kept (multiplications, not divisions)."""
from numba import njit

from ._kernel_vec import FASTMATH

#: the rows of a module Jacobian (a constant: the loops unroll)
_SIX = 6


@njit(cache=True, error_model="numpy", fastmath=FASTMATH)
def lu(A, piv, dinv):
    """A (6, 6) in place to its LU factors (P A = L U, piv (6,)), dinv (6,) the reciprocals of
    U's diagonal; False when a pivot is exactly zero (a singular Jacobian)."""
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
        d = 1.0 / A[c, c]
        dinv[c] = d
        for r in range(c + 1, k):
            f = A[r, c] * d
            A[r, c] = f
            for j in range(c + 1, k):
                A[r, j] -= f * A[c, j]
    return True


@njit(cache=True, error_model="numpy", fastmath=FASTMATH)
def lu_solve(LU, piv, dinv, x):
    """x (6,) in place to A^-1 x from :func:`lu`'s factors."""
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
        x[r] *= dinv[r]


@njit(cache=True, error_model="numpy", fastmath=FASTMATH)
def lu_solve_t3(LU, piv, dinv, X):
    """The rows of X (3, 6) in place to A^-T x from :func:`lu`'s factors (A^T = U^T L^T P)."""
    k = _SIX
    for r in range(k):
        for j in range(r):
            u = LU[j, r]
            for q in range(3):
                X[q, r] -= u * X[q, j]
        for q in range(3):
            X[q, r] *= dinv[r]
    for r in range(k - 1, -1, -1):
        for j in range(r + 1, k):
            u = LU[j, r]
            for q in range(3):
                X[q, r] -= u * X[q, j]
    for c in range(k - 1, -1, -1):
        p = piv[c]
        if p != c:
            for q in range(3):
                X[q, c], X[q, p] = X[q, p], X[q, c]
