"""All forward solutions of a 6-UPS (Gough-Stewart) module: :func:`fk_all` (docs/hexapod-fk.md).

Method: a parameter homotopy in Study parameters from a stored generic start system (the 40
solutions of a random complex platform, derivation/hexapod/make_start_system.py), tracked by
the compiled kernel :mod:`._kernels` with the gamma trick.  By the parameter continuation
theorem (Morgan & Sommese 1989) the 40 paths reach every isolated solution of the target; paths
that end at infinity (e.e -> 0) or on a multiple solution are classified by their end points.
Completeness: 40 distinct regular end points are all (the generic bound is 40); fewer are flagged
unless every path ended regularly, at infinity or on a singular point (then the design has fewer).
"""
import functools

import numpy as np

from ....errors import ShrmError
from ..tolerances import HEXAPOD_FK_RETRIES
from .engines import kernels
from .result import FAILED, MISSING, N_SOLUTIONS, REGULAR, HexapodFkAll

#: the gammas of the successive attempts on one platform (unit complex numbers, fixed so that a
#: result is reproducible); attempt k uses GAMMAS[k]
GAMMAS = tuple(np.exp(1j * a) for a in (0.7137, 2.2291, -1.3183, 2.9015, -2.4427))


@functools.lru_cache(maxsize=1)
def start_system():
    """(P0 (6, 7) complex, c (8,) complex, X0 (40, 8) complex) of the stored start system
    (:mod:`.._data.fk_start`, derivation/hexapod/make_start_system.py), shared: do not modify."""
    from .._data import fk_start as d

    def read(values, shape):
        v = np.array([float.fromhex(h) for h in values])
        return (v[0::2] + 1j * v[1::2]).reshape(shape)
    return read(d.P0, d.SHAPE_P0), read(d.C, d.SHAPE_C), read(d.X0, d.SHAPE_X0)


def _check(base, platform, legs):
    """Broadcast and check the input; returns (base (n, 6, 3), platform (n, 6, 3), legs (n, 6), shape)."""
    try:
        base, platform, legs = (np.asarray(v, dtype=float) for v in (base, platform, legs))
    except (TypeError, ValueError) as exc:
        raise ShrmError(f"hexapod fk_all: base, platform and legs must be real arrays ({exc})") from None
    if base.shape[-2:] != (6, 3) or platform.shape[-2:] != (6, 3) or legs.shape[-1:] != (6,):
        raise ShrmError(f"hexapod fk_all: base and platform must be (..., 6, 3) and legs (..., 6) m, got "
                        f"{base.shape}, {platform.shape}, {legs.shape}")
    try:
        shape = np.broadcast_shapes(base.shape[:-2], platform.shape[:-2], legs.shape[:-1])
    except ValueError:
        raise ShrmError(f"hexapod fk_all: leading axes of {base.shape}, {platform.shape}, {legs.shape} "
                        "do not broadcast") from None
    if not (np.isfinite(base).all() and np.isfinite(platform).all() and np.isfinite(legs).all()):
        raise ShrmError("hexapod fk_all: base, platform and legs must be finite")
    if (legs <= 0).any():
        raise ShrmError("hexapod fk_all: leg lengths must be positive (m)")
    n = int(np.prod(shape))
    b = np.broadcast_to(base, shape + (6, 3)).reshape(n, 6, 3)
    pl = np.broadcast_to(platform, shape + (6, 3)).reshape(n, 6, 3)
    return b, pl, np.broadcast_to(legs, shape + (6,)).reshape(n, 6), shape


def _target(base, platform, legs):
    """Centred and scaled target parameters P1 (6, 7) and the map back: (P1, ca, cb, s)."""
    ca, cb = base.mean(axis=0), platform.mean(axis=0)
    s = max(np.abs(base - ca).max(), np.abs(platform - cb).max(), legs.max())
    P1 = np.zeros((6, 7), np.complex128)
    P1[:, 0:3], P1[:, 3:6], P1[:, 6] = (base - ca) / s, (platform - cb) / s, (legs / s) ** 2
    return P1, ca, cb, s


def _attempt(P1, gamma, K, Q):
    """Track the 40 start solutions to P1 with ``gamma`` by the kernel modules K, Q
    (:mod:`.engines`): normalised end points (40, 8) and their status (40,) (:func:`._post.classify`),
    and the steps."""
    P0, c, X0 = start_system()
    n = X0.shape[0]
    X, tend, steps, rc = np.zeros_like(X0), np.zeros(n), np.zeros(n, np.int64), np.zeros(n)
    K.track_all(X0, P0, P1, c, gamma, X, tend, steps, rc, K.workspace())
    xn, status = np.empty_like(X), np.empty(n, np.int8)
    Q.classify(X, tend, rc, xn, status)
    return xn, status, int(steps.sum())


def _solve_one(P1, retries, K, Q):
    """Solutions of one scaled platform: (x (40, 8), status (40,), complete, attempts, steps).
    The distinct regular end points of all attempts (:func:`._post.merge`) come first, then the
    other end points of the last attempt."""
    kept, nkept, steps = np.full((N_SOLUTIONS, 8), np.nan + 0j), 0, 0
    for k in range(retries + 1):
        xn, status, n = _attempt(P1, GAMMAS[k % len(GAMMAS)], K, Q)
        steps += n
        nkept, jumped = Q.merge(kept, nkept, xn, status)
        if nkept >= N_SOLUTIONS or not (jumped or (status == FAILED).any()):
            break
    other = status != REGULAR
    m = min(int(other.sum()), N_SOLUTIONS - nkept)
    x, st = kept, np.full(N_SOLUTIONS, MISSING, np.int8)
    st[:nkept] = REGULAR
    x[nkept:nkept + m], st[nkept:nkept + m] = xn[other][:m], status[other][:m]
    complete = nkept >= N_SOLUTIONS or not (jumped or (status == FAILED).any())
    return x, st, complete, k + 1, steps


def fk_all(base, platform, legs, *, retries=HEXAPOD_FK_RETRIES, engine=None):
    """All forward solutions of 6-UPS modules (derivation/hexapod/README.md, Eq. S1-S3).

    Parameters
    ----------
    base : array-like, shape (..., 6, 3)
        Base joints a_j, m, frame m_i0.
    platform : array-like, shape (..., 6, 3)
        Platform joints b_j, m, frame m_i1.
    legs : array-like, shape (..., 6)
        Leg lengths r_j = |R b_j + p - a_j|, m.
    retries : int
        Retracks with another gamma when a path fails or jumps (:data:`GAMMAS`).
    engine : {None, "auto", "numba", "numpy"}
        The compiled kernel (numba) or the same code uncompiled (:mod:`.engines`); None and
        "auto" take numba when it is installed (:func:`shrm.engine.resolve`).

    Returns
    -------
    HexapodFkAll
        The 40 complex solutions (quaternion, position), the polished real ones and their
        flags; see :class:`.result.HexapodFkAll`.  Leading axes are those of the broadcast input.
    """
    if not isinstance(retries, (int, np.integer)) or retries < 0:
        raise ShrmError(f"hexapod fk_all: retries must be a non-negative integer, got {retries!r}")
    (K, name), (Q, _) = kernels(engine), kernels(engine, "_post")
    base, platform, legs, shape = _check(base, platform, legs)
    parts = [_platform(base[i], platform[i], legs[i], int(retries), K, Q) for i in range(len(legs))]
    return HexapodFkAll.stack(parts, shape, engine=name)


def _platform(base, platform, legs, retries, K, Q):
    """The fields of :class:`HexapodFkAll` for one platform (dict)."""
    P1, ca, cb, s = _target(base, platform, legs)
    xn, status, complete, attempts, steps = _solve_one(P1, retries, K, Q)
    q, p = np.empty((N_SOLUTIONS, 4), np.complex128), np.empty((N_SOLUTIONS, 3), np.complex128)
    Q.poses(xn, status, s, ca, cb, q, p)
    is_real, doubt = np.empty(N_SOLUTIONS, np.bool_), np.empty(N_SOLUTIONS, np.bool_)
    qr, pr, err = np.empty((N_SOLUTIONS, 4)), np.empty((N_SOLUTIONS, 3)), np.empty(N_SOLUTIONS)
    Q.real_solutions(np.ascontiguousarray(base), np.ascontiguousarray(platform), np.ascontiguousarray(legs),
                     q, p, xn, status, is_real, qr, pr, err, doubt)
    order = np.argsort(~is_real, kind="stable")
    return dict(quaternion=q[order], position=p[order], study=xn[order], status=status[order],
                is_real=is_real[order], real_quaternion=qr[order], real_position=pr[order],
                leg_error=err[order], uncertain_solution=doubt[order], complete=complete,
                attempts=attempts, steps=steps)
