"""Small dense linear algebra on stacks of matrices (numpy): 3x3 solves with a regularity
test, and the dispatch of small solves and condition numbers to the compiled kernels."""
import numpy as np

from ..engine import kernels


def _solve3(J, f, rcond=1e-13):
    """Solve J x = f for stacks of 3x3 systems; pseudo-inverse where J is (near) singular."""
    with np.errstate(invalid="ignore"):
        det = np.linalg.det(J)
    scale = np.abs(J).max(axis=(-1, -2)) ** 3
    ok = np.abs(det) > rcond * np.maximum(scale, 1e-300)
    x = np.empty(f.shape)
    if np.all(ok):
        return np.linalg.solve(J, f[..., None])[..., 0]
    if np.any(ok):
        x[ok] = np.linalg.solve(J[ok], f[ok][..., None])[..., 0]
    bad = ~ok & np.all(np.isfinite(J), axis=(-1, -2))
    x[bad] = np.einsum("...ij,...j->...i", np.linalg.pinv(J[bad], rcond=1e-12), f[bad])
    x[~ok & ~bad] = np.nan  # non-finite J (e.g. a NaN start): no step, flagged by the caller
    return x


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
