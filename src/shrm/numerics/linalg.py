"""Small dense linear algebra on stacks of matrices (numpy): 3x3 solves with a regularity
test, and the dispatch of small solves and condition numbers to the compiled kernels."""
import numpy as np

from ..engine import resolve
from ..tolerances import PINV_RCOND, SCALE_FLOOR, SOLVE3_RCOND
from .primitives import fmax, logical_not, select


def solve3_cs(a00, a01, a02, a10, a11, a12, a20, a21, a22, f0, f1, f2):
    """(regular, x0, x1, x2): x solves the 3x3 system A x = f by Gaussian elimination with
    partial pivoting, and ``regular`` says whether A is regular: |det A| > SOLVE3_RCOND
    max|a_ij|**3 (x means nothing otherwise).  Written once for both engines
    (:mod:`shrm.numerics.primitives`): the pivoting is done by selections, so the compiled
    loops that call it vectorise, and numpy runs it on stacks of systems."""
    det = a00 * (a11 * a22 - a12 * a21) - a01 * (a10 * a22 - a12 * a20) + a02 * (a10 * a21 - a11 * a20)
    sc = fmax(fmax(fmax(abs(a00), abs(a01)), fmax(abs(a02), abs(a10))),
              fmax(fmax(abs(a11), abs(a12)), fmax(fmax(abs(a20), abs(a21)), abs(a22))))
    sc = sc * sc * sc
    regular = abs(det) > SOLVE3_RCOND * fmax(sc, SCALE_FLOOR)
    s1 = (abs(a10) > abs(a00)) & (abs(a10) >= abs(a20))  # rows 0 and 1 swap
    s2 = logical_not(s1) & (abs(a20) > abs(a00))  # rows 0 and 2 swap
    p00 = select(s1, a10, select(s2, a20, a00))
    p01 = select(s1, a11, select(s2, a21, a01))
    p02 = select(s1, a12, select(s2, a22, a02))
    g0 = select(s1, f1, select(s2, f2, f0))
    p10 = select(s1, a00, a10)
    p11 = select(s1, a01, a11)
    p12 = select(s1, a02, a12)
    g1 = select(s1, f0, f1)
    p20 = select(s2, a00, a20)
    p21 = select(s2, a01, a21)
    p22 = select(s2, a02, a22)
    g2 = select(s2, f0, f2)
    m1 = p10 / p00
    p11 = p11 - m1 * p01
    p12 = p12 - m1 * p02
    g1 = g1 - m1 * g0
    m2 = p20 / p00
    p21 = p21 - m2 * p01
    p22 = p22 - m2 * p02
    g2 = g2 - m2 * g0
    s3 = abs(p21) > abs(p11)  # rows 1 and 2 swap
    e11 = select(s3, p21, p11)
    e12 = select(s3, p22, p12)
    h1 = select(s3, g2, g1)
    e21 = select(s3, p11, p21)
    e22 = select(s3, p12, p22)
    h2 = select(s3, g1, g2)
    m3 = e21 / e11
    e22 = e22 - m3 * e12
    h2 = h2 - m3 * h1
    x2 = h2 / e22
    x1 = (h1 - e12 * x2) / e11
    return regular, (g0 - p01 * x1 - p02 * x2) / p00, x1, x2


def _solve3(J, f):
    """Solve J x = f for stacks of 3x3 systems J (..., 3, 3), f (..., 3): :func:`solve3_cs` where J
    is regular, the pseudo-inverse (relative cut-off PINV_RCOND) where it is (near) singular,
    NaN where J is not finite."""
    J = np.asarray(J, dtype=float)
    f = np.asarray(f, dtype=float)
    a = [J[..., i, j] for i in range(3) for j in range(3)]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ok, x0, x1, x2 = solve3_cs(*a, f[..., 0], f[..., 1], f[..., 2])
    x = np.stack([x0, x1, x2], -1)
    if np.all(ok):
        return x
    bad = ~ok & np.all(np.isfinite(J), axis=(-1, -2))
    x[bad] = np.einsum("...ij,...j->...i", np.linalg.pinv(J[bad], rcond=PINV_RCOND), f[bad])
    x[~ok & ~bad] = np.nan  # non-finite J (e.g. a NaN start): no step, flagged by the caller
    return x


def kernels(engine):
    """The compiled small solves and condition numbers (:mod:`shrm.numerics._kernels.linalg`)
    under the numba engine, None under numpy (:func:`shrm.engine.resolve`)."""
    if resolve(engine) == "numpy":
        return None
    from ._kernels import linalg

    return linalg


def _solve(A, B, *, engine=None):
    """np.linalg.solve(A, B) for stacks of small systems A (..., k, k), B (..., k, r); compiled
    (shrm._kernels.solve_small, partial pivoting) under the numba engine (:mod:`shrm.engine`)."""
    kern = kernels(engine)
    A = np.asarray(A, dtype=float)
    B = np.asarray(B, dtype=float)
    if kern is not None and A.size and B.ndim == A.ndim:
        shape = np.broadcast_shapes(A.shape[:-2], B.shape[:-2])
        Af = np.ascontiguousarray(np.broadcast_to(A, shape + A.shape[-2:])).reshape((-1,) + A.shape[-2:])
        Bf = np.ascontiguousarray(np.broadcast_to(B, shape + B.shape[-2:])).reshape((-1,) + B.shape[-2:])
        X = np.empty(Bf.shape)
        if kern.solve_small(Af, Bf, X):
            return X.reshape(shape + B.shape[-2:])
    return np.linalg.solve(A, B)


def jacobian_condition(J, *, engine=None):
    """2-norm condition number of J (..., k, k), shape (...); compiled (one-sided Jacobi SVD)
    under the numba engine (:mod:`shrm.engine`)."""
    kern = kernels(engine)
    J = np.asarray(J, dtype=float)
    if kern is not None and J.ndim >= 2 and J.shape[-1] == J.shape[-2] and J.size:
        flat = np.ascontiguousarray(J).reshape((-1,) + J.shape[-2:])
        out = np.empty(flat.shape[0])
        kern.conds(flat, out)  # one-sided Jacobi SVD, compiled
        return out.reshape(J.shape[:-2])
    return np.linalg.cond(J)
