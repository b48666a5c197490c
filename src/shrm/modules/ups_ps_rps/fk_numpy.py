"""All assembly modes of modules, numpy engine: the reference oracle (docs/architecture.md).

The same mathematics as the compiled engine, with the same thresholds (the shared functions
of candidates.py, polish.py, polynomial.py, pose.py and shrm.tolerances), and simpler
control flow by design, so that it checks the kernels' shortcuts instead of repeating them:

- roots: companion-matrix eigenvalues (polynomial.py), not the Aberth lanes;
- polish set: every near-real root and, of each loose conjugate pair, the root with
  Re Z Im Z >= 0 and its mirror, each polished on its own from polynomial.start_z_cs; then
  the other root of each such pair whose first root gave a mode (the kernels polish one root
  of each +/- pair and mirror the result, and share the polish of roots with one start);
- Newton (polish.newton_polish): stops at ``max_iter`` or a step below ``step_tol`` only;
- careful path: when a near-real root did not polish, two slots hold the same mode (closer
  than DUPLICATE_FACTOR * dedupe_tol), or any two tried roots lie within CLOSE_ROOTS (the
  kernels exempt two near-real roots that both polished); it then polishes every candidate of
  every tried root (the kernels: of the suspect roots only) and gives each distinct mode the
  free root slot nearest its Z, greedily (as the kernels).
"""
import numpy as np

from ...tolerances import CLOSE_ROOTS
from .tolerances import DUPLICATE_FACTOR
from .candidates import candidate_table
from .polish import newton_polish
from .polynomial import N_ROOTS, polynomial_roots, root_flags_cs, start_z_cs
from .pose import _pose_distance
from .result import ModuleFKResult


def _module_fk_all_numpy(L, l, legs, tol, imag_tol, loose_imag_tol, loose_reach, dedupe_tol, max_iter):
    shape = L.shape
    roots = polynomial_roots(L, l, legs)
    near_real, loose = root_flags_cs(roots.real, roots.imag, L[..., None], imag_tol, loose_imag_tol)
    first = loose & (roots.real * roots.imag >= 0)
    Zr = start_z_cs(roots.real, roots.imag, near_real)
    Lb = np.broadcast_to(L[..., None], Zr.shape)
    lb = np.broadcast_to(l[..., None], Zr.shape)
    legsb = np.broadcast_to(legs[..., None, :], Zr.shape + (3,))
    c, s, ccl, csl, res0 = candidate_table(Lb, lb, legsb, Zr)  # (..., 24, 6)
    cand = np.stack([np.broadcast_to(Zr[..., None], c.shape), np.arctan2(s, c), np.arctan2(csl, ccl)], -1)
    # the candidate with the smallest residual (the first of equals, the first if all are NaN)
    best = np.argmin(np.where(np.isfinite(res0), res0, np.inf), axis=-1)
    prim = np.take_along_axis(cand, best[..., None, None], axis=-2)[..., 0, :]  # (..., 24, 3)
    args = (L, l, legs, roots, near_real, prim, tol, loose_reach, max_iter)
    poses, valid, residual = _polish_roots(near_real | first, None, *args)
    # the partners of the loose pairs whose first root gave a mode
    partner = loose & ~first & _conjugate_valid(roots, valid & first)
    poses, valid, residual = _polish_roots(partner, (poses, valid, residual), *args)
    tried = near_real | first | partner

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
    dup = (np.where(np.isfinite(d[:, iu[0], iu[1]]), d[:, iu[0], iu[1]], np.inf) < DUPLICATE_FACTOR * dedupe_tol).any(-1)
    Rf = roots.reshape(flat_shape)
    rd = np.abs(Rf[:, :, None] - Rf[:, None, :])[:, iu[0], iu[1]] / Lf[:, None]
    close = ((rd < CLOSE_ROOTS) & NR[:, iu[0]] & NR[:, iu[1]]).any(-1)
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


def _polish_roots(sel, prev, L, l, legs, roots, near_real, prim, tol, loose_reach, max_iter):
    """Newton from the primary candidates ``prim`` (..., 24, 3) of the roots ``sel`` (..., 24):
    (poses, valid, residual) with those roots' modes (a loose root's only within loose_reach
    |Im Z| of Re Z) written over ``prev`` (or over empty slots)."""
    shape = roots.shape
    if prev is None:
        prev = (np.full(shape + (3,), np.nan), np.zeros(shape, dtype=bool), np.full(shape, np.nan))
    poses, valid, residual = (a.copy() for a in prev)
    if not np.any(sel):
        return poses, valid, residual
    Lb = np.broadcast_to(L[..., None], shape)
    lb = np.broadcast_to(l[..., None], shape)
    legsb = np.broadcast_to(legs[..., None, :], shape + (3,))
    pp, rr = newton_polish(Lb[sel], lb[sel], legsb[sel], prim[sel], max_iter=max_iter)
    ok = rr <= tol
    lz = ~near_real[sel]
    ok[lz] &= np.abs(pp[lz, 0] - roots.real[sel][lz]) <= loose_reach * np.abs(roots.imag[sel][lz])
    poses[sel] = np.where(ok[:, None], pp, np.nan)
    residual[sel] = np.where(ok, rr, np.nan)
    valid[sel] = ok
    return poses, valid, residual


def _conjugate_valid(roots, valid):
    """(..., 24) bool: the conjugate of root k is a root whose slot is ``valid``."""
    if not valid.any():
        return np.zeros(roots.shape, bool)
    conj = np.conj(roots)[..., :, None] == roots[..., None, :]  # (..., 24, 24)
    return (conj & valid[..., None, :]).any(-1)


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
