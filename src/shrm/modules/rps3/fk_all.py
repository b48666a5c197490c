"""Every assembly mode of 3-RPS modules (the numpy engine).

Method (derivation/rps3.md): the univariate p(w) of degree 8 in w = tan^2(theta_1/2)
(:mod:`.polynomial`), its roots as companion eigenvalues; each (near-)real root w >= 0 gives
t1 = +/- sqrt(w) (the mirrored pair), theta_2, theta_3 and a starting pose (:mod:`.candidates`),
polished by Newton on the leg equations (:mod:`.polish`) and reported when its residual is at
most ``tol`` and at the leg floor.  The compiled engine (:mod:`._kernels`) does the same chain
in one kernel over the batch, its coefficients by polynomial arithmetic and its roots by
Aberth.  Modules are solved in units of the power of two nearest L (exact scaling), so every
size behaves alike.  Frames and units: :mod:`shrm.conventions`.
"""
import numpy as np

from ...argcheck import check_option
from .checks import check_module_input
from ...engine import resolve
from ...errors import ShrmError
from ...tolerances import (
    CLOSE_ROOTS,
    DEDUPE_TOL_DEFAULT,
    POLISH_MAX_ITER_DEFAULT,
    RESIDUAL_TOL_DEFAULT,
)
from .tolerances import (
    RPS3_COUNT_MARGIN,
    RPS3_EXTRA_MODE_SEPARATION,
    RPS3_FAR_ROOT,
    RPS3_IMAG_TOL_DEFAULT,
    RPS3_LEG_FLOOR,
    RPS3_LOOSE_IMAG_TOL_DEFAULT,
    RPS3_TRIPLE_ROOT_SPREAD,
)
from .candidates import starting_poses
from .geometry import joints_from_angles, leg_angles, pose_from_joints
from .polish import newton
from .polynomial import w_coefficients, w_roots
from .pose import canonical, pose_distance
from .result import Rps3FKResult

N_SLOTS = 16
#: the pairs (theta_2, theta_3) of a root t1: two theta_2 (side E_12) times two theta_3 (side
#: E_31); a close root tries them all, in that many groups of N_SLOTS candidate slots (rank 0 the
#: pair that best closes E_23, the first slots; ranks 1.. the extra slots)
N_PAIRS = 4
WHERE = "rps3 fk_all"


def fk_all(L, l, legs, tol=None, *, imag_tol=RPS3_IMAG_TOL_DEFAULT, loose_imag_tol=RPS3_LOOSE_IMAG_TOL_DEFAULT,
           dedupe_tol=DEDUPE_TOL_DEFAULT, max_iter=POLISH_MAX_ITER_DEFAULT, engine=None, out=None, certify=False):
    """Every real assembly mode of 3-RPS modules L, l (...) m with legs (..., 3) m.

    ``tol`` (m): a mode is reported when its leg residual is at most tol (None: RESIDUAL_TOL_DEFAULT
    times the power of two nearest L) and Newton brought it to the leg floor (RPS3_LEG_FLOOR
    times the longest leg): a candidate that stalls between the two (by a fold, the shadow of a
    complex pair) is no mode and makes ``count_certain`` False.  ``imag_tol``, ``loose_imag_tol``: which roots w are tried
    (:mod:`shrm.tolerances`, section 3-RPS).  ``dedupe_tol`` (Z/L and rad): closer modes are one.
    ``engine`` (:mod:`shrm.engine`): the numba engine runs the whole chain in one compiled
    kernel (:mod:`._kernels`), the numpy engine this file's code; the same modes either way.  ``out``
    must be None.
    ``certify=True``: every real mode proven (:mod:`.certify`, needs python-flint).

    Returns :class:`~.result.Rps3FKResult`.
    """
    L, l, legs = check_module_input(L, l, legs, where=WHERE)
    tol = None if tol is None else check_option(tol, "tol", WHERE, positive=True)
    opts = (check_option(imag_tol, "imag_tol", WHERE, minimum=0.0),
            check_option(loose_imag_tol, "loose_imag_tol", WHERE, minimum=0.0),
            check_option(dedupe_tol, "dedupe_tol", WHERE, minimum=0.0),
            check_option(max_iter, "max_iter", WHERE, integer=True, minimum=0))
    if not isinstance(certify, (bool, np.bool_)):
        raise ShrmError(f"{WHERE}: certify must be True or False, got {certify!r}")
    if out is not None:
        raise ShrmError(f"{WHERE}: out is not supported by the 3-RPS type")
    eng = resolve(engine)
    if certify:
        from .certify import certified_fk_all
        return certified_fk_all(L, l, legs)
    shape = L.shape
    L, l, legs = L.reshape(-1), l.reshape(-1), legs.reshape(-1, 3)
    s = 2.0 ** np.round(np.log2(L))                                   # exact unit change
    t = np.broadcast_to(RESIDUAL_TOL_DEFAULT if tol is None else tol / s, s.shape)
    res = _solve(L, l, legs, s, t, opts, eng)
    drop = ~np.isfinite(res.roots).any(-1)                            # the univariate lost its degree
    if drop.any():
        res = _degree_drops(res, drop, L, l, legs, s, t, opts, eng)
    rs = (lambda a: a.reshape(shape + a.shape[1:]))
    return Rps3FKResult(roots=rs(res.roots), poses=rs(res.poses), valid=rs(res.valid), residual=rs(res.residual),
                        engine=eng, count_certain=rs(res.count_certain), near_singular=rs(res.near_singular),
                        twisted=rs(res.twisted), twisted_poses=rs(res.twisted_poses))


def _solve(L, l, legs, s, t, opts, eng, deflate=False):
    """The flat Rps3FKResult (n,) of flat modules by the engine (``deflate``: numpy's roots of the
    univariate of lower degree, :func:`_solve_unit`)."""
    if eng != "numpy" and not deflate:
        return _compiled(L, l, legs, s, t, opts, L.shape, eng)
    u = (L / s, l / s, legs / s[:, None])
    parts = _solve_unit(*u, t, *opts, deflate=deflate)
    if not deflate:
        parts = _far_roots(parts, u, t, opts)
    return _result(parts, s, L.shape, eng)


def _far_roots(parts, u, t, opts):
    """The parts of :func:`_solve_unit` with the modules whose univariate has a root with Re w
    above RPS3_FAR_ROOT (theta_1 near pi) solved again from the coefficients of the wide circles
    (:data:`.polynomial.RADII_WIDE`; those from RADII can be off by tens of per cent there, and
    the real roots of two modes a complex pair): that solve's parts where it has more modes (each
    verified by its leg residual, as every mode), else the module's as they were."""
    with np.errstate(invalid="ignore", over="ignore"):
        w = parts[0][:, ::2] ** 2                                       # the roots w (slots 2i: +sqrt(w_i))
        far = np.flatnonzero((np.isfinite(w) & (w.real > RPS3_FAR_ROOT)).any(-1))
    if not far.size:
        return parts
    sub = _solve_unit(*(a[far] for a in u), t[far], *opts, wide=True)
    more = (sub[2] | sub[4]).sum(-1) > (parts[2][far] | parts[4][far]).sum(-1)
    rows = far[more]
    out = tuple(np.array(p) for p in parts)
    for o, p in zip(out, sub):
        o[rows] = p[more]
    return out


def _degree_drops(res, drop, L, l, legs, s, t, opts, eng):
    """res with the modules ``drop`` (n,) bool solved again: their univariate p(w) in t1 lost its
    degree (its leading coefficient at most SCALE_FLOOR: a mode, real or complex, at theta_1 =
    pi, e.g. two legs equal to L + l, where the legs 1 and 2 lie flat in the base plane; the roots
    came out all inf, no mode).  Each is solved relabelled cyclically, legs (r2, r3, r1) then (r3,
    r1, r2) (the base is symmetric under a third of a turn), so that the univariate is in theta_2
    or theta_3, and its modes are taken back to the module's own labels (:func:`_unrolled`;
    ``roots`` are then those of that leg's half-angle).  A module whose univariate loses its
    degree in every leg (e.g. three legs equal to L + l, whose twisted mode lies flat in the base
    plane, a singular one) gets the modes of the finite roots of its univariate of lower degree
    (the numpy route), its count flagged uncertain."""
    out = {k: np.array(getattr(res, k)) for k in _FIELDS}
    rest = np.flatnonzero(drop)
    for k in (1, 2):
        sub = _solve(L[rest], l[rest], np.roll(legs[rest], -k, -1), s[rest], t[rest], opts, eng)
        got = np.isfinite(sub.roots).any(-1)
        sub = _unrolled(sub, got, k, L[rest], l[rest], legs[rest], s[rest], t[rest], opts[3])
        for f in _FIELDS:
            out[f][rest[got]] = getattr(sub, f)[got]
        rest = rest[~got]
        if not rest.size:
            break
    if rest.size:
        sub = _solve(L[rest], l[rest], legs[rest], s[rest], t[rest], opts, eng, deflate=True)
        for f in _FIELDS:
            out[f][rest] = getattr(sub, f)
        out["count_certain"][rest] = False
    return Rps3FKResult(engine=eng, **out)


_FIELDS = ("roots", "poses", "valid", "residual", "count_certain", "near_singular", "twisted", "twisted_poses")


def _unrolled(sub, rows, k, L, l, legs, s, t, max_iter):
    """The modes of ``sub`` (modules with legs rolled by -k: leg j of sub is leg j + k) in the rows
    ``rows`` taken to the module's labels: leg angles rolled back, the pose from the joints,
    Newton on the module's own legs (at unit scale); a mode Newton does not bring to the leg
    floor within t is dropped."""
    out = {f: np.array(getattr(sub, f)) for f in _FIELDS}
    for fam, key, sign in (("valid", "poses", 1.0), ("twisted", "twisted_poses", -1.0)):
        i, a = np.nonzero(out[fam] & rows[:, None])
        if not i.size:
            continue
        Lu, lu, ru = L[i] / s[i], sign * l[i] / s[i], legs[i] / s[i, None]
        p = out[key][i, a]                                          # (a copy: advanced indexing)
        p[:, 0] /= s[i]
        theta = np.roll(leg_angles(Lu, lu, p), k, -1)
        x, r = newton(Lu, lu, ru, pose_from_joints(joints_from_angles(Lu, ru, theta), lu), max_iter)
        ok = (r <= t[i]) & (r <= RPS3_LEG_FLOOR * ru.max(-1))
        x = canonical(x)
        x[:, 0] *= s[i]
        out[key][i, a] = np.where(ok[:, None], x, np.nan)
        out["residual"][i, a] = np.where(ok, r * s[i], np.nan)
        out[fam][i, a] = ok
    return Rps3FKResult(engine=sub.engine, **out)


def _compiled(L, l, legs, s, tol, opts, shape, engine):
    """The Rps3FKResult of flat modules by the one compiled kernel (:func:`._kernels.fk.fk_batch`)."""
    from ._kernels import fk_batch
    n = L.shape[0]
    roots = np.empty((n, N_SLOTS), complex)
    out = (np.empty((n, N_SLOTS, 3)), np.empty((n, N_SLOTS, 3)), np.empty((n, N_SLOTS), bool),
           np.empty((n, N_SLOTS), bool), np.empty((n, N_SLOTS)), np.empty(n, bool), np.empty((n, N_SLOTS), bool))
    c = np.ascontiguousarray
    fk_batch(c(L), c(l), c(legs), c(s), c(np.broadcast_to(tol, (n,)), float),
             (float(opts[0]), float(opts[1]), float(opts[2]), int(opts[3])), roots, out)
    up, twp, valid, twisted, resid, certain, near = (a.reshape(shape + a.shape[1:]) for a in out)
    return Rps3FKResult(roots=roots.reshape(shape + (N_SLOTS,)), poses=up, valid=valid, residual=resid, engine=engine,
                        count_certain=certain, near_singular=near, twisted=twisted, twisted_poses=twp)


def _solve_unit(L, l, legs, tol, imag_tol, loose_imag_tol, dedupe_tol, max_iter, deflate=False, wide=False):
    """The modes of flat modules near unit size: (roots, poses, valid, residual, twisted, loose,
    stalled (n,): a candidate stalled above the leg floor, RPS3_LEG_FLOOR, within tol).

    Each tried slot polishes the candidate of the pair (theta_2, theta_3) that best closes the
    third side; a slot whose root w has a close neighbour (CLOSE_ROOTS) also every other pair
    (ranks 1 .. N_PAIRS - 1, 16 extra slots each): modes may share theta_1 (two equal legs: double
    roots w; three: triple roots, each with three modes).  An extra mode that is no duplicate
    takes a free slot of its root's cluster (:func:`_place_extras`).  ``wide``: p(w)'s
    coefficients from the wide circles (:func:`_far_roots`)."""
    w = w_roots(w_coefficients(L, l, legs, wide), deflate=deflate)    # (n, 8)
    sw = np.sqrt(w.astype(complex))
    roots = np.stack([sw, -sw], -1).reshape(-1, N_SLOTS)
    rel = np.abs(w.imag) / np.maximum(np.abs(w), 1.0)
    tryit = np.isfinite(w) & (rel <= loose_imag_tol) & (w.real >= -imag_tol * np.maximum(np.abs(w), 1.0))
    loose = np.repeat(tryit & (rel > imag_tol), 2, -1)
    t1 = np.stack([np.sqrt(np.maximum(w.real, 0.0)), -np.sqrt(np.maximum(w.real, 0.0))], -1).reshape(-1, N_SLOTS)
    close = np.repeat(np.repeat(_close_roots(w), 2, -1), 2, -2)     # (n, 16, 16) slots of close roots
    tryit = np.repeat(tryit, 2, -1)
    extra = tryit & close.any(-1)
    tried = np.concatenate([tryit] + [extra] * (N_PAIRS - 1), -1)
    poses, resid, twisted = _polish(L, l, legs, np.tile(t1, N_PAIRS), tried, N_SLOTS, max_iter)
    floor = RPS3_LEG_FLOOR * legs.max(-1, keepdims=True)
    within = tried & (np.nan_to_num(resid, nan=np.inf) <= np.reshape(tol, (-1, 1)))
    stalled = np.any(within & ~(resid <= floor), -1)
    ok = within & (resid <= floor)
    ok = _dedupe(poses, ok, twisted, resid, L, dedupe_tol, np.tile(loose, N_PAIRS))
    poses, resid, twisted, ok = _place_extras(poses, resid, twisted, ok, close, L)
    resid = np.where(ok, resid, np.nan)
    poses = np.where(ok[..., None], poses, np.nan)
    return roots, poses, ok & ~twisted, resid, ok & twisted, loose, stalled


def _polish(L, l, legs, t1, tryit, n_first, max_iter):
    """(poses (n, m, 3), residuals (n, m), twisted (n, m)) of the tried candidates t1 (n, m);
    slot k takes the (k // n_first)-th best pair (theta_2, theta_3)."""
    n, m = t1.shape
    poses, resid, twisted = np.full((n, m, 3), np.nan), np.full((n, m), np.nan), np.zeros((n, m), bool)
    i, k = np.nonzero(tryit)
    if i.size:
        x0, tw = starting_poses(L[i], l[i], legs[i], t1[i, k], k // n_first)
        x, res = newton(L[i], np.where(tw, -l[i], l[i]), legs[i], x0, max_iter)
        poses[i, k], resid[i, k], twisted[i, k] = canonical(x), res, tw
    return poses, resid, twisted


def _close_roots(w):
    """(n, 8, 8) bool: roots w_i, w_j (i != j) within CLOSE_ROOTS max(|w_i|, 1) of each other, or
    within RPS3_TRIPLE_ROOT_SPREAD max(|w_i|, 1) when w_i has two or more roots that near (a
    cluster of three: a triple root's spread is the cube root of rounding)."""
    other = ~np.eye(w.shape[1], dtype=bool)
    with np.errstate(invalid="ignore"):
        d, m = np.abs(w[:, :, None] - w[:, None, :]), np.maximum(np.abs(w), 1.0)[:, :, None]
        close = d <= CLOSE_ROOTS * m
        near = (d <= RPS3_TRIPLE_ROOT_SPREAD * m) & other
    return other & (close | (near & (near.sum(-1, keepdims=True) >= 2)))


def _place_extras(poses, resid, twisted, ok, close, L):
    """The 16 slots, each extra mode (slot e = 16 q + k, rank q >= 1, kept by the dedupe) at
    least RPS3_EXTRA_MODE_SEPARATION from every other mode of rank at most q moved into a free
    slot of a root close to slot k's, else into slot k's mirror slot k ^ 1 (of the same root w;
    dropped when neither is free: such a module's count is flagged); the extras in the order of
    their slots."""
    P, r, t, o = poses[:, :N_SLOTS].copy(), resid[:, :N_SLOTS].copy(), twisted[:, :N_SLOTS].copy(), ok[:, :N_SLOTS].copy()
    group = np.arange(ok.shape[1]) // N_SLOTS
    for i, x in zip(*np.nonzero(ok[:, N_SLOTS:])):
        e, k = N_SLOTS + x, x % N_SLOTS
        others = ok[i] & (twisted[i] == twisted[i, e]) & (group <= group[e])
        others[e] = False
        if np.any(pose_distance(poses[i, others], poses[i, e], L[i]) < RPS3_EXTRA_MODE_SEPARATION):
            continue
        free = np.flatnonzero((close[i, k] | (np.arange(N_SLOTS) == k)) & ~o[i])
        if not free.size and not o[i, k ^ 1]:                  # the mirror slot of the same root w
            free = np.array([k ^ 1])
        if free.size:
            j = free[0]
            P[i, j], r[i, j], t[i, j], o[i, j] = poses[i, e], resid[i, e], twisted[i, e], True
    return P, r, t, o


def _dedupe(poses, ok, twisted, resid, L, dedupe_tol, loose):
    """``ok`` without the slots whose mode is within dedupe_tol of a better slot's mode of the
    same family: a first slot (< 16) before an extra one, an extra one of a lower rank (slot //
    16) before one of a higher, then one of a root tried as real before one of a loose root
    (``loose`` (n, 16 N_PAIRS): that mode is then no sign of a real cluster), then the smaller
    residual, then the earlier slot."""
    same = ok[:, :, None] & ok[:, None, :] & (twisted[:, :, None] == twisted[:, None, :])
    same &= np.triu(np.ones(ok.shape[1:] * 2, bool), 1)[None]     # pairs a < b: the distance is symmetric
    i, a, b = np.nonzero(same)                                     # the distances of these pairs only
    near = pose_distance(poses[i, a], poses[i, b], L[i]) <= dedupe_tol
    i, a, b = np.concatenate([i[near], i[near]]), np.concatenate([a[near], b[near]]), np.concatenate([b[near], a[near]])
    ga, gb = a // N_SLOTS, b // N_SLOTS                             # "b better than a" on these pairs only
    r = np.where(np.isnan(resid), np.inf, resid)
    ra, rb = r[i, a], r[i, b]
    la, lb = loose[i, a], loose[i, b]
    tie = (ga == gb) & (la == lb)
    better = (gb < ga) | ((ga == gb) & ~lb & la) | (tie & (rb < ra)) | (tie & (rb == ra) & (b < a))
    drop = np.zeros_like(ok)
    drop[i[better], a[better]] = True
    return ok & ~drop


def count_flags(roots, valid, loose, margin=RPS3_COUNT_MARGIN):
    """(count_certain (n,), near_singular (n, 16)): roots t1 (n, 16) within ``margin``
    max(|t1|, 1) of the real axis and within twice that of another root, or modes polished from
    a loose root, make the count uncertain."""
    scale = np.maximum(np.abs(roots), 1.0)
    axis = np.abs(roots.imag) <= margin * scale
    close = np.abs(roots[:, :, None] - roots[:, None, :]) <= 2 * margin * scale[:, :, None]
    close &= ~np.eye(N_SLOTS, dtype=bool)
    cluster = (axis & close.any(-1)) | (valid & loose)
    return ~cluster.any(-1), cluster & valid


def _result(parts, s, shape, engine="numpy"):
    """The Rps3FKResult of flat unit-scale parts, lengths times s (n,), in the batch ``shape``."""
    roots, poses, valid, resid, twisted, loose, stalled = parts
    certain, near = count_flags(roots, valid | twisted, loose)
    certain &= ~stalled
    sc = np.array([1.0, 0.0, 0.0])
    up = poses * np.where(sc > 0, s[:, None, None], 1.0)
    rs = (lambda a, tail=(): a.reshape(shape + tail))
    return Rps3FKResult(roots=rs(roots, (N_SLOTS,)), poses=rs(np.where(valid[..., None], up, np.nan), (N_SLOTS, 3)),
                        valid=rs(valid, (N_SLOTS,)), residual=rs(resid * s[:, None], (N_SLOTS,)), engine=engine,
                        count_certain=rs(certain), near_singular=rs(near, (N_SLOTS,)), twisted=rs(twisted, (N_SLOTS,)),
                        twisted_poses=rs(np.where(twisted[..., None], up, np.nan), (N_SLOTS, 3)))
