"""The minimum-norm step of the compiled whole-arm IK: the damped normal matrix C W^-1 C^T + mu I
over the free legs, its Cholesky factor and solve, and the step dr = W^-1 C^T y
(:func:`_min_norm_step`).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
import math

from numba import njit

from .....numerics._kernels.linalg import cholesky_solve
from .....tolerances import IK_DAMPING


@njit(cache=True, error_model="numpy")
def _gram(C, w, free, A):
    """The lower triangle of C W^-1 C^T (6 x 6) over the free legs into A, summed in registers (a
    sum into A itself goes through memory: A might alias C).  The first m rows and columns are
    those of the m task rows."""
    g00 = g10 = g11 = g20 = g21 = g22 = g30 = g31 = g32 = g33 = g40 = g41 = g42 = g43 = g44 = 0.0
    g50 = g51 = g52 = g53 = g54 = g55 = 0.0
    for k in range(C.shape[0]):
        iw = 1.0 / w[k]
        for j in range(3):
            if free[k, j]:
                c0, c1, c2, c3, c4, c5 = C[k, j, 0], C[k, j, 1], C[k, j, 2], C[k, j, 3], C[k, j, 4], C[k, j, 5]
                d0, d1, d2, d3, d4, d5 = c0 * iw, c1 * iw, c2 * iw, c3 * iw, c4 * iw, c5 * iw
                g00 += d0 * c0
                g10 += d1 * c0
                g11 += d1 * c1
                g20 += d2 * c0
                g21 += d2 * c1
                g22 += d2 * c2
                g30 += d3 * c0
                g31 += d3 * c1
                g32 += d3 * c2
                g33 += d3 * c3
                g40 += d4 * c0
                g41 += d4 * c1
                g42 += d4 * c2
                g43 += d4 * c3
                g44 += d4 * c4
                g50 += d5 * c0
                g51 += d5 * c1
                g52 += d5 * c2
                g53 += d5 * c3
                g54 += d5 * c4
                g55 += d5 * c5
    A[0, 0] = g00
    A[1, 0], A[1, 1] = g10, g11
    A[2, 0], A[2, 1], A[2, 2] = g20, g21, g22
    A[3, 0], A[3, 1], A[3, 2], A[3, 3] = g30, g31, g32, g33
    A[4, 0], A[4, 1], A[4, 2], A[4, 3], A[4, 4] = g40, g41, g42, g43, g44
    A[5, 0], A[5, 1], A[5, 2], A[5, 3], A[5, 4], A[5, 5] = g50, g51, g52, g53, g54, g55


@njit(cache=True, error_model="numpy")
def _factor(C, w, free, m, A):
    """The Cholesky factor (lower triangle of A (6, 6)) of C W^-1 C^T + mu I over the free legs
    (m rows of C), mu = IK_DAMPING times the mean diagonal.  False when it is not positive
    definite (no step exists)."""
    _gram(C, w, free, A)
    tr = 0.0
    for a in range(m):
        tr += A[a, a]
    mu = IK_DAMPING * tr / m
    for a in range(m):
        for b in range(a + 1):
            s = A[a, b] + (mu if a == b else 0.0)
            for q in range(b):
                s -= A[a, q] * A[b, q]
            if a == b:
                if not s > 0.0:
                    return False
                A[a, a] = math.sqrt(s)
            else:
                A[a, b] = s / A[b, b]
    return True


@njit(cache=True, error_model="numpy")
def _min_norm_step(C, w, free, e, m, A, y, dr):
    """dr (n, 3) minimising sum_k w_k |dr_k|**2 subject to C dr = e (m rows of C used) over the
    free legs (0 elsewhere): dr = W^-1 C^T y with (C W^-1 C^T + mu I) y = e.  Returns False
    when the normal matrix is singular."""
    if not _factor(C, w, free, m, A):
        return False
    cholesky_solve(A, m, e, y)
    y0, y1, y2 = y[0], y[1], y[2]  # (in registers: dr might alias y)
    y3, y4, y5 = (y[3], y[4], y[5]) if m == 6 else (0.0, 0.0, 0.0)
    for k in range(C.shape[0]):
        iw = 1.0 / w[k]
        for j in range(3):
            s = 0.0
            if free[k, j]:
                s = C[k, j, 0] * y0 + C[k, j, 1] * y1 + C[k, j, 2] * y2
                if m == 6:
                    s = s + C[k, j, 3] * y3 + C[k, j, 4] * y4 + C[k, j, 5] * y5
            dr[k, j] = s * iw
    return True
