"""Forward kinematics of one module: every assembly mode, and tracking from a previous pose.

Method (docs/derivation.md, derivation/resultant.py): eliminate lambda and beta from the leg
equations (paper Eqs. 7a-7c, corrected) to a univariate polynomial of degree 24 in Z, even
in Z (degree 12 in w = Z**2).  Its 24 complex roots are found as eigenvalues of the companion
matrix in w; for each (near-)real root, beta follows from Eq. (7b) (a line meeting the unit
circle in (cos beta, sin beta)) and lambda from cos(lambda) = Q(Z) - cos(beta) and Eq. (7a);
every candidate is then polished by Newton's method on the three raw leg equations (Eq. 5),
and reported only when its residual max_j |r_j(pose) - r_j| is at most ``tol`` (m).

Engines (:mod:`shrm._engine`): with numba installed (extra ``fast``) the same steps run in a
compiled kernel (:mod:`shrm._kernels`: Aberth-Ehrlich roots in w instead of companion
eigenvalues, one Newton polish per +/- root pair); ``engine="numpy"`` is this file's code.

Frames and units: :mod:`shrm.conventions`.
"""
from dataclasses import dataclass

import numpy as np

from ._engine import kernels
from ._resultant_coeffs import resultant_coefficients_w
from .errors import NoRealModeError, ShrmError
from .module_ik import legs_squared, legs_squared_jacobian, module_ik

N_ROOTS = 24



def _wrap(a):
    """Wrap angles to (-pi, pi]."""
    return np.pi - np.mod(np.pi - a, 2 * np.pi)


def check_module_input(L, l, legs, where="module"):
    """Validate sizes and leg lengths; return float arrays (L, l, legs) broadcast together."""
    L = np.asarray(L, dtype=float)
    l = np.asarray(l, dtype=float)
    legs = np.asarray(legs, dtype=float)
    if legs.shape[-1:] != (3,):
        raise ShrmError(f"{where}: legs must have shape (..., 3), got {legs.shape}")
    for name, x in (("L", L), ("l", l), ("legs", legs)):
        if not np.all(np.isfinite(x)):
            raise ShrmError(f"{where}: {name} must be finite")
        if np.any(x <= 0):
            raise ShrmError(f"{where}: {name} must be positive")
    shape = np.broadcast_shapes(L.shape, l.shape, legs.shape[:-1])
    return (np.broadcast_to(L, shape), np.broadcast_to(l, shape),
            np.broadcast_to(legs, shape + (3,)))


def polynomial_coefficients(L, l, legs):
    """Ascending coefficients of the FK polynomial in w = (Z/L)**2, shape (..., 13).

    The polynomial in Z (m) is ``sum_k c_k (Z/L)**(2k)``; its leading coefficient is the
    constant 20736 (derivation/resultant.py), so the degree is always 24 in Z.
    """
    L, l, legs = (np.asarray(x, dtype=float) for x in (L, l, legs))
    Rsq = legs**2 / (L[..., None] ** 2)
    lr = l / L
    return resultant_coefficients_w(lr, Rsq[..., 1], Rsq.sum(-1), (Rsq[..., 2] - Rsq[..., 0]) ** 2)


def polynomial_roots(L, l, legs):
    """All 24 complex roots Z (m) of the FK polynomial, shape (..., 24), sorted.

    Sorted by (is non-real, real part, imaginary part) so that real roots come first in
    increasing order; mirror pairs Z, -Z are both present (the polynomial is even in Z).
    """
    L = np.asarray(L, dtype=float)
    c = polynomial_coefficients(L, l, legs)
    w = _companion_roots_w(c)
    z = np.sqrt(w.astype(complex))
    Zs = np.concatenate([z, -z], axis=-1) * L[..., None]
    # canonical sign of pure-imaginary/real zero parts for stable output
    Zs = np.where(np.abs(Zs.real) < 1e-300, 0.0 + 1j * Zs.imag, Zs)
    return _sort_roots(Zs, L)


def _companion_roots_w(c):
    """Roots in w (..., 12) of polynomials with ascending coefficients c (..., 13):
    eigenvalues of the companion matrix."""
    shape = c.shape[:-1]
    monic = c[..., :12] / c[..., 12:13]
    comp = np.zeros(shape + (12, 12))
    comp[..., 1:, :-1] = np.eye(11)
    comp[..., :, -1] = -monic
    return np.linalg.eigvals(comp)


def _sort_roots(Zs, L, imag_tol=1e-6):
    nonreal = np.abs(Zs.imag) > imag_tol * np.maximum(np.abs(Zs), L[..., None])
    order = np.lexsort((Zs.imag, Zs.real, nonreal), axis=-1)
    return np.take_along_axis(Zs, order, axis=-1)


def _candidates(L, l, legs, Z):
    """Back-substitution candidates for real Z (m), shape (...,) -> poses (..., 6, 3).

    Two beta from Eq. (7b) (the line -2 l c + 2 l Z s = P in the (c, s) unit circle, in
    units of L) and, for each, lambda from cos(lambda) = Q - cos(beta) with sin(lambda) from
    Eq. (7a) and from +/- sqrt(1 - cos(lambda)**2).
    """
    Rsq = legs**2 / (L[..., None] ** 2)
    lr = l / L
    z = Z / L
    P = Rsq[..., 1] - z * z - 1 - lr * lr
    n = np.stack([-2 * lr * np.ones_like(z), 2 * lr * z], -1)  # normal of the line in (c, s)
    nn = (n * n).sum(-1)
    p0 = n * (P / nn)[..., None]
    h = np.sqrt(np.clip(1 - P * P / nn, 0, None))
    u = np.stack([-n[..., 1], n[..., 0]], -1) / np.sqrt(nn)[..., None]
    cs = np.stack([p0 + h[..., None] * u, p0 - h[..., None] * u], -2)  # (..., 2, 2)
    c, s = cs[..., 0], cs[..., 1]
    norm = np.hypot(c, s)
    c, s = c / norm, s / norm
    beta = np.arctan2(s, c)  # (..., 2)
    Q = (3 * (z * z + 1 + lr * lr) - Rsq.sum(-1)) / (3 * lr)
    cl = np.clip(Q[..., None] - c, -1, 1)
    den = np.sqrt(3.0) * lr[..., None] * (2 * z[..., None] * c - s)
    with np.errstate(divide="ignore", invalid="ignore"):
        sl_a = np.clip((Rsq[..., 2] - Rsq[..., 0])[..., None] / den, -1, 1)
    sl_a = np.where(np.isfinite(sl_a), sl_a, 0.0)
    sl_b = np.sqrt(1 - cl * cl)
    lam = np.stack([np.arctan2(sl_a, cl), np.arctan2(sl_b, cl), np.arctan2(-sl_b, cl)], -1)  # (...,2,3)
    beta = np.broadcast_to(beta[..., None], lam.shape)
    Zc = np.broadcast_to(Z[..., None, None], lam.shape)
    poses = np.stack([Zc, beta, lam], -1)
    return poses.reshape(poses.shape[:-3] + (6, 3))


def leg_residual(L, l, legs, poses):
    """max_j |r_j(pose) - r_j| (m), shape (...): the raw leg-equation residual of a pose."""
    return np.abs(module_ik(L, l, poses) - legs).max(-1)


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


def newton_polish(L, l, legs, poses, *, max_iter=30, step_tol=1e-15):
    """Newton's method on r_j(pose)**2 = r_j**2 (the raw leg equations, Eq. 5).

    Broadcasts over leading axes; L, l (...,), legs (..., 3), poses (..., 3).  Iterates at
    most ``max_iter`` times, stopping early when every step is below ``step_tol`` (relative).
    Returns (poses, residual (m)).
    """
    x = np.array(poses, dtype=float, copy=True)
    target = legs**2
    scale = np.maximum(L, 1.0)
    active = np.ones(x.shape[:-1], dtype=bool)
    for _ in range(max_iter):
        if not np.any(active):
            break
        xa = x[active]
        La, la, ta = L[active], l[active], target[active]
        f = legs_squared(La, la, xa) - ta
        J = legs_squared_jacobian(La, la, xa)
        dx = _solve3(J, f)
        dx = np.where(np.isfinite(dx), dx, 0.0)
        # limit the step to keep Newton inside the region where the model is quadratic
        lim = np.maximum(np.abs(dx[..., 0]) / (0.5 * La), np.abs(dx[..., 1:]).max(-1) / 0.5)
        dx = dx / np.maximum(lim, 1.0)[..., None]
        xa = xa - dx
        x[active] = xa
        small = (np.abs(dx[..., 0]) <= step_tol * scale[active]) & (np.abs(dx[..., 1:]).max(-1) <= step_tol * 10)
        idx = np.flatnonzero(active.ravel())
        flat = active.ravel()
        flat[idx[small.ravel()]] = False
        active = flat.reshape(active.shape)
    x[..., 1:] = _wrap(x[..., 1:])
    return x, leg_residual(L, l, legs, x)


def _pose_distance(a, b, L):
    """Distance between poses (Z/L and angles wrapped), broadcast."""
    dz = (a[..., 0] - b[..., 0]) / L
    da = np.abs(_wrap(a[..., 1:] - b[..., 1:])).max(-1)
    return np.maximum(np.abs(dz), da)


@dataclass(frozen=True)
class ModuleFKResult:
    """All assembly modes of modules (batched).

    Attributes
    ----------
    roots : ndarray, complex, shape (..., 24)
        Roots Z (m) of the FK polynomial, sorted (real first, increasing).
    poses : ndarray, shape (..., 24, 3)
        poses[..., k, :] is the assembly mode (Z, beta, lambda) belonging to root k, NaN where
        root k gives no real mode.
    valid : ndarray, bool, shape (..., 24)
    residual : ndarray, shape (..., 24)
        max_j |r_j(pose) - r_j| (m) of each mode, NaN where not valid.
    """

    roots: np.ndarray
    poses: np.ndarray
    valid: np.ndarray
    residual: np.ndarray

    def __iter__(self):
        return iter((self.roots, self.poses, self.valid, self.residual))

    def modes(self, index=()):
        """Real modes of one module, sorted by Z: (poses (m, 3), residuals (m,))."""
        p, v, r = self.poses[index], self.valid[index], self.residual[index]
        order = np.argsort(p[v][:, 0], kind="stable")
        return p[v][order], r[v][order]


def module_fk_all(L, l, legs, tol=1e-10, *, imag_tol=1e-4, loose_imag_tol=1e-3, loose_reach=10.0, dedupe_tol=1e-7,
                  max_iter=30, engine="auto", out=None):
    """Every real assembly mode of 2-UPS/PS+RPS modules with given leg lengths.

    Parameters
    ----------
    L, l : array-like, shape (...,)
        Base and platform circumradii (m).
    legs : array-like, shape (..., 3)
        Leg lengths (r1, r2, r3) in m.
    tol : float
        A mode is reported only when its leg residual max_j |r_j(pose) - r_j| <= tol (m).
    imag_tol : float
        Roots with |Im Z| <= imag_tol * max(|Z|, L) are tried as real (near-double roots are
        perturbed off the real axis by rounding); Newton then decides.  One root of each
        conjugate pair up to ``loose_imag_tol`` is tried too (a tight cluster of real
        roots can come out as complex pairs); a failure there is no alarm.
    loose_imag_tol : float
        See ``imag_tol`` (relative, default 1e-3).
    loose_reach : float
        The mode polished from such a root (beyond ``imag_tol``) counts only when its Z is
        within loose_reach * |Im Z| of Re Z (default 10): a cluster's real modes lie that
        close (0.01-0.7 |Im Z| in the cases of tests/test_batch_clusters.py), while from a
        genuinely complex root Newton goes to some other root's mode, 0.1-1 max(|Z|, L) away
        (docs/performance.md).
    dedupe_tol : float
        Candidates closer than this (Z/L and rad) are one mode.
    max_iter : int
        Newton iteration cap.
    engine : {"auto", "numba", "numpy"}
        Compiled kernel or numpy reference (:mod:`shrm._engine`); same modes either way.
    out : ModuleFKResult or tuple of 4 arrays, optional
        Arrays to write the result into, e.g. the result of an earlier call on a batch of the
        same shape (a sweep in chunks, a control loop): ``roots`` complex128 (..., 24),
        ``poses`` float64 (..., 24, 3), ``valid`` bool (..., 24), ``residual`` float64
        (..., 24), C-contiguous and writeable, with the batch shape of the inputs.  Every
        entry is overwritten.  Saves allocating (and first touching) about 1.2 kB of output
        per module.

    Returns
    -------
    ModuleFKResult
        ``roots`` (..., 24) complex, ``poses`` (..., 24, 3), ``valid`` (..., 24),
        ``residual`` (..., 24); unpacks as a tuple in that order.  With ``out``, a result
        holding those arrays.
    """
    L, l, legs = check_module_input(L, l, legs)
    if out is not None:
        out = _check_out(out, L.shape)
    kern = kernels(engine)
    if kern is not None:
        return _module_fk_all_kernel(kern, L, l, legs, tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol,
                                     max_iter, out)
    res = _module_fk_all_numpy(L, l, legs, tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter)
    if out is None:
        return res
    for a, b in zip(out, res):
        a[...] = b
    return out


def _check_out(out, shape):
    """module_fk_all's ``out`` as a ModuleFKResult, or a ShrmError saying what is wrong."""
    try:
        arrays = tuple(out)
    except TypeError:
        arrays = ()
    if len(arrays) != 4 or not all(isinstance(a, np.ndarray) for a in arrays):
        raise ShrmError("out must be a ModuleFKResult or a tuple of 4 arrays (roots, poses, valid, residual)")
    want = (("roots", np.complex128, shape + (N_ROOTS,)), ("poses", np.float64, shape + (N_ROOTS, 3)),
            ("valid", np.bool_, shape + (N_ROOTS,)), ("residual", np.float64, shape + (N_ROOTS,)))
    for a, (name, dtype, shp) in zip(arrays, want):
        if a.dtype != dtype or a.shape != shp:
            raise ShrmError(f"out.{name} must be {np.dtype(dtype).name} of shape {shp}, got {a.dtype.name} {a.shape}")
        if not (a.flags.c_contiguous and a.flags.writeable):
            raise ShrmError(f"out.{name} must be C-contiguous and writeable")
    if len({id(a) for a in arrays}) != 4 or any(
            np.shares_memory(a, b) for i, a in enumerate(arrays) for b in arrays[i + 1:]):
        raise ShrmError("the arrays of out must not overlap")
    return ModuleFKResult(*arrays)


def _module_fk_all_kernel(kern, L, l, legs, tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter,
                          out=None):
    shape = L.shape
    Lf = np.ascontiguousarray(L, dtype=float).reshape(-1)
    lf = np.ascontiguousarray(l, dtype=float).reshape(-1)
    legsf = np.ascontiguousarray(legs, dtype=float).reshape(-1, 3)
    n = Lf.shape[0]
    if out is None:
        roots = np.empty((n, N_ROOTS), complex)
        poses = np.empty((n, N_ROOTS, 3))
        valid = np.empty((n, N_ROOTS), bool)
        residual = np.empty((n, N_ROOTS))
    else:  # C-contiguous (_check_out): these are views
        roots = out.roots.reshape(n, N_ROOTS)
        poses = out.poses.reshape(n, N_ROOTS, 3)
        valid = out.valid.reshape(n, N_ROOTS)
        residual = out.residual.reshape(n, N_ROOTS)
    status = np.empty(n, np.int64)
    kern.fk_all(Lf, lf, legsf, float(tol), float(imag_tol), float(loose_imag_tol), float(loose_reach),
                float(dedupe_tol), int(max_iter), roots, poses, valid, residual, status)
    bad = np.flatnonzero(status != kern.OK)
    if bad.size:  # Aberth did not converge: roots in w from the companion eigenvalues
        c = polynomial_coefficients(Lf[bad], lf[bad], legsf[bad])
        W = _companion_roots_w(c)
        sub = (roots[bad], poses[bad], valid[bad], residual[bad])
        kern.fk_all_from_w(Lf[bad], lf[bad], legsf[bad], W, float(tol), float(imag_tol), float(loose_imag_tol),
                           float(loose_reach), float(dedupe_tol), int(max_iter), *sub)
        roots[bad], poses[bad], valid[bad], residual[bad] = sub
    if out is not None:
        return out
    return ModuleFKResult(roots=roots.reshape(shape + (N_ROOTS,)), poses=poses.reshape(shape + (N_ROOTS, 3)),
                          valid=valid.reshape(shape + (N_ROOTS,)), residual=residual.reshape(shape + (N_ROOTS,)))


def _module_fk_all_numpy(L, l, legs, tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter):
    shape = L.shape
    roots = polynomial_roots(L, l, legs)
    scale = np.maximum(np.abs(roots), L[..., None])
    near_real = np.abs(roots.imag) <= imag_tol * scale
    # a cluster of real roots may come out as complex pairs with |Im Z| above imag_tol: one
    # root of each conjugate pair (with its mirror) is tried too, and its failure is no alarm
    loose = ~near_real & (np.abs(roots.imag) <= max(imag_tol, loose_imag_tol) * scale) & \
        (roots.real * roots.imag >= 0)
    tried = near_real | loose
    Zr = roots.real
    Lb = np.broadcast_to(L[..., None], Zr.shape)
    lb = np.broadcast_to(l[..., None], Zr.shape)
    legsb = np.broadcast_to(legs[..., None, :], Zr.shape + (3,))
    cand = _candidates(Lb, lb, legsb, Zr)  # (..., 24, 6, 3)
    Lc = np.broadcast_to(Lb[..., None], cand.shape[:-1])
    lc = np.broadcast_to(lb[..., None], cand.shape[:-1])
    legsc = np.broadcast_to(legsb[..., None, :], cand.shape[:-1] + (3,))
    res0 = leg_residual(Lc, lc, legsc, cand)
    best = np.argmin(np.where(np.isfinite(res0), res0, np.inf), axis=-1)
    prim = np.take_along_axis(cand, best[..., None, None], axis=-2)[..., 0, :]  # (..., 24, 3)

    poses = np.full(shape + (N_ROOTS, 3), np.nan)
    residual = np.full(shape + (N_ROOTS,), np.nan)
    valid = np.zeros(shape + (N_ROOTS,), dtype=bool)

    sel = tried
    if np.any(sel):
        pp, rr = newton_polish(Lb[sel], lb[sel], legsb[sel], prim[sel], max_iter=max_iter)
        ok = rr <= tol
        # a loose root's mode counts only near the root (loose_reach)
        lz = ~near_real[sel]
        ok[lz] &= np.abs(pp[lz, 0] - Zr[sel][lz]) <= loose_reach * np.abs(roots.imag[sel][lz])
        tmp = np.full(sel.shape + (3,), np.nan)
        tmp[sel] = np.where(ok[:, None], pp, np.nan)
        poses = tmp
        rtmp = np.full(sel.shape, np.nan)
        rtmp[sel] = np.where(ok, rr, np.nan)
        residual = rtmp
        valid = np.zeros(sel.shape, dtype=bool)
        valid[sel] = ok

    # modules needing the careful path: a near-real root that did not polish, two slots
    # holding the same mode, or two near-real roots close together (multiple roots)
    flat_shape = (-1, N_ROOTS)
    P = poses.reshape(flat_shape + (3,))
    V = valid.reshape(flat_shape)
    NR = tried.reshape(flat_shape)
    Lf = L.reshape(-1)
    failed = (near_real.reshape(flat_shape) & ~V).any(-1)
    d = _pose_distance(P[:, :, None, :], P[:, None, :, :], Lf[:, None, None])
    iu = np.triu_indices(N_ROOTS, 1)
    dup = (np.where(np.isfinite(d[:, iu[0], iu[1]]), d[:, iu[0], iu[1]], np.inf) < 1e3 * dedupe_tol).any(-1)
    Rf = roots.reshape(flat_shape)
    rd = np.abs(Rf[:, :, None] - Rf[:, None, :])[:, iu[0], iu[1]] / Lf[:, None]
    close = ((rd < 1e-3) & NR[:, iu[0]] & NR[:, iu[1]]).any(-1)
    careful = np.flatnonzero(failed | dup | close)
    if careful.size:
        Rs = residual.reshape(flat_shape)
        legsf = legs.reshape(-1, 3)
        lf = l.reshape(-1)
        candf = cand.reshape((-1, N_ROOTS, 6, 3))
        for m in careful:
            p_m, r_m = _careful_modes(Lf[m], lf[m], legsf[m], candf[m][NR[m]].reshape(-1, 3),
                                      tol, dedupe_tol, max_iter)
            P[m], V[m], Rs[m] = _assign_slots(p_m, r_m, Rf[m], Lf[m])
        poses, valid, residual = P.reshape(poses.shape), V.reshape(valid.shape), Rs.reshape(residual.shape)
    return ModuleFKResult(roots=roots, poses=poses, valid=valid, residual=residual)


def _careful_modes(L, l, legs, cand, tol, dedupe_tol, max_iter):
    """Polish every candidate of one module, keep those within tol, remove duplicates."""
    if cand.size == 0:
        return np.zeros((0, 3)), np.zeros(0)
    n = cand.shape[0]
    pp, rr = newton_polish(np.full(n, L), np.full(n, l), np.broadcast_to(legs, (n, 3)), cand,
                           max_iter=max_iter)
    keep = rr <= tol
    pp, rr = pp[keep], rr[keep]
    order = np.argsort(rr)
    out_p, out_r = [], []
    for k in order:
        if all(_pose_distance(pp[k], q, L) > dedupe_tol for q in out_p):
            out_p.append(pp[k])
            out_r.append(rr[k])
    if not out_p:
        return np.zeros((0, 3)), np.zeros(0)
    return np.array(out_p), np.array(out_r)


def _assign_slots(modes, res, roots, L):
    """Give each mode the free root slot nearest its Z (greedy by distance)."""
    P = np.full((N_ROOTS, 3), np.nan)
    V = np.zeros(N_ROOTS, dtype=bool)
    R = np.full(N_ROOTS, np.nan)
    if len(modes) == 0:
        return P, V, R
    dist = np.abs(roots[None, :] - modes[:, 0:1]) / L  # (m, 24)
    pairs = sorted((dist[i, k], i, k) for i in range(len(modes)) for k in range(N_ROOTS))
    used_m, used_k = set(), set()
    for _, i, k in pairs:
        if i in used_m or k in used_k:
            continue
        used_m.add(i)
        used_k.add(k)
        P[k], V[k], R[k] = modes[i], True, res[i]
        if len(used_m) == len(modes):
            break
    return P, V, R


def module_modes(L, l, legs, tol=1e-10, *, where="module", **kwargs):
    """All real assembly modes of one module, sorted by Z.

    Returns (roots (24,) complex, modes (m, 3), residuals (m,)).  Raises
    :class:`NoRealModeError` naming ``where`` when there is none.
    """
    res = module_fk_all(L, l, legs, tol, **kwargs)
    modes, resid = res.modes()
    if len(modes) == 0:
        raise NoRealModeError(f"{where}: leg lengths {np.asarray(legs).tolist()} m admit no real "
                              f"assembly mode (L = {float(L)} m, l = {float(l)} m)")
    return res.roots, modes, resid


@dataclass(frozen=True)
class ModuleTrackResult:
    """Result of :func:`module_fk_track`: ``poses`` (..., 3), ``converged`` (...,) bool,
    ``residual`` (...,) m, ``sigma_min`` (...,) smallest singular value of the 3x3 leg
    Jacobian d r / d(Z, beta, lambda) at the result (dimensionless, lengths over L)."""

    poses: np.ndarray
    converged: np.ndarray
    residual: np.ndarray
    sigma_min: np.ndarray

    def __iter__(self):
        return iter((self.poses, self.converged))


def module_fk_track(L, l, legs, start, *, tol=1e-10, max_iter=20, max_step=0.2, sing_tol=1e-8,
                    engine="auto"):
    """Forward kinematics by Newton from a nearby pose (the controller's call).

    Parameters
    ----------
    L, l : array-like, shape (...,)       circumradii (m)
    legs : array-like, shape (..., 3)     leg lengths (m)
    start : array-like, shape (..., 3)    previous pose (Z, beta, lambda)
    tol : float                           residual bound (m) for ``converged``
    max_step : float                      a converged pose farther than this (Z/L, rad)
                                          from ``start`` is flagged as not converged (it
                                          may have jumped to another branch)
    sing_tol : float                      ``converged`` is False where the smallest singular
                                          value of the leg Jacobian (lengths over L) is below this
    engine : {"auto", "numba", "numpy"}   compiled kernel or numpy reference (:mod:`shrm._engine`)

    Returns
    -------
    ModuleTrackResult (unpacks as (poses, converged)).
    """
    L, l, legs = check_module_input(L, l, legs)
    start = np.broadcast_to(np.asarray(start, dtype=float), legs.shape)
    kern = kernels(engine)
    if kern is not None:
        shape = L.shape
        n = int(np.prod(shape, dtype=int))
        poses = np.empty((n, 3))
        conv = np.empty(n, bool)
        res = np.empty(n)
        smin = np.empty(n)
        kern.fk_track(np.ascontiguousarray(L).reshape(-1), np.ascontiguousarray(l).reshape(-1),
                      np.ascontiguousarray(legs).reshape(-1, 3), np.ascontiguousarray(start).reshape(-1, 3),
                      float(tol), int(max_iter), float(max_step), float(sing_tol), poses, conv, res, smin)
        return ModuleTrackResult(poses=poses.reshape(shape + (3,)), converged=conv.reshape(shape),
                                 residual=res.reshape(shape), sigma_min=smin.reshape(shape))
    poses, res = newton_polish(L, l, legs, start, max_iter=max_iter)
    from .module_ik import leg_jacobian

    J = leg_jacobian(L, l, poses)
    J = J * np.stack([np.ones_like(L), 1 / L, 1 / L], -1)[..., None, :]
    fin = np.all(np.isfinite(J), axis=(-1, -2))
    smin = np.full(fin.shape, np.nan)
    smin[fin] = np.linalg.svd(J[fin], compute_uv=False)[..., -1]
    jump = _pose_distance(poses, start, L) > max_step
    conv = (res <= tol) & (smin >= sing_tol) & ~jump & np.all(np.isfinite(poses), -1)
    return ModuleTrackResult(poses=poses, converged=conv, residual=res, sigma_min=smin)
