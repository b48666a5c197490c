"""Signed clearances of the arm's body (:mod:`.body`) from a scene's obstacles and between its
non-adjacent modules, with their gradients with respect to the leg lengths.

A pair's clearance is the least signed distance between its two sets (m, negative where they
overlap), less the radii of the body's capsules.  It is found by golden sections
(:mod:`.golden`) over the body primitive; its gradient is n^T (d x / d legs - d y / d legs) at
the witness points x (body) and y (the obstacle or the other body), n the unit normal from y to
x (the envelope theorem: the witness's own motion along its primitive does not count).  Pairs
farther apart than the margin plus SCENE_CULL_DISTANCE by their bounding spheres are given by
that bound, a lower bound, with no gradient (``exact`` False).
"""
from dataclasses import dataclass

import numpy as np

from ..tolerances import SCENE_CULL_DISTANCE
from ..tolerances import SCENE_NORM_FLOOR
from .body import module_twists, point_jacobian
from .golden import disc_min, segment_min
from .shapes import HalfSpace, closest_on_segment, disc_distance


@dataclass(frozen=True)
class Clearance:
    """Clearances of P pairs at one pose of the arm.

    distance : (P,)           m, a lower bound of each pair's signed clearance (within ``slack``)
    gradient : (P, n, dof)    m/m, d distance / d legs (0 where not ``exact``)
    exact : (P,) bool         computed (else the bounding-sphere bound)
    labels : tuple of P str   e.g. "module 2 leg r1 / obstacle 3"
    first : (P,) int          each pair's body primitive: the body's segments
                              (:meth:`~shrm.scene.body.ArmBody.segments` order), then its discs
    second : (P,) int         the obstacle's index in the scene (0-based), or the other primitive
    with_obstacle : (P,) bool the pair is (primitive, obstacle), else (primitive, primitive)
    """

    distance: np.ndarray
    gradient: np.ndarray
    exact: np.ndarray
    labels: tuple
    first: np.ndarray
    second: np.ndarray
    with_obstacle: np.ndarray

    @property
    def minimum(self):
        """The least clearance (m; +inf without pairs)."""
        return float(self.distance.min()) if self.distance.size else np.inf

    def worst(self):
        """The label of the pair with the least clearance ('' without pairs)."""
        return self.labels[int(np.argmin(self.distance))] if self.distance.size else ""


def _prims(body, frames):
    """The body's primitives as arrays: segments (a, b (S, 3), capsule radii (S,), bodies (S, 2),
    module (S,)) and discs (centre, normal, e1, e2 (D, 3), radii (D,), body (D,), module (D,))."""
    a, b, rs, bs = body.segments(frames)
    c, z, e1, e2, R, bd = body.discs(frames)
    return dict(a=a, b=b, r=rs, bodies=bs, module=bs[:, 0]), dict(c=c, z=z, e1=e1, e2=e2, R=R, body=bd,
                                                                   module=bd - 1)


def _labels(body):
    """Names of the segments and discs (the order of :func:`_prims`)."""
    names = [leg.name for m in body.arm.modules for leg in m.legs_layout()]
    segs = [f"module {k + 1} leg {nm}" for k, nm in zip(body.leg_owner, names)]
    discs = [f"module {k + 1} platform" for k in np.flatnonzero(body.platform_radius > 0)]
    return segs, discs


def _seg_jac(S, idx, x, twists, frames):
    """d x / d legs (P, 3, n, dof) of witness points x (P, 3) on segments idx (P,)."""
    a, b = S["a"][idx], S["b"][idx]
    t = closest_on_segment(x, a, b)[:, None, None, None]
    Ja = point_jacobian(a, S["bodies"][idx, 0], twists, frames)
    Jb = point_jacobian(b, S["bodies"][idx, 1], twists, frames)
    return (1 - t) * Ja + t * Jb


def _disc_jac(D, idx, x, twists, frames):
    return point_jacobian(x, D["body"][idx], twists, frames)


def _seg_fn(S, idx):
    """Distance (P,) of points (P, 3) from segments idx (no radius) and the nearest points."""
    a, b = S["a"][idx], S["b"][idx]

    def near(x):
        return a + closest_on_segment(x, a, b)[:, None] * (b - a)
    return (lambda x: np.linalg.norm(x - near(x), axis=-1)), near


def _disc_fn(D, idx):
    c, z, R = D["c"][idx], D["z"][idx], D["R"][idx]
    return (lambda x: disc_distance(x, c, z, R)[0]), (lambda x: disc_distance(x, c, z, R)[1])


def _min_segs(S, idx, fn):
    return segment_min(fn, S["a"][idx], S["b"][idx])


def _min_discs(D, idx, fn):
    return disc_min(fn, D["c"][idx], D["e1"][idx], D["e2"][idx], D["R"][idx])


def _spheres(S, D):
    """Bounding spheres (centres (S + D, 3), radii) of the segments, then the discs."""
    c = np.concatenate([0.5 * (S["a"] + S["b"]), D["c"]])
    r = np.concatenate([0.5 * np.linalg.norm(S["b"] - S["a"], axis=-1) + S["r"], D["R"]])
    return c, r


def clearances(body, scene, poses, *, self_collision=True, frames=None, gradients=True):
    """The :class:`Clearance` of every (body primitive, obstacle) pair and (if
    ``self_collision``) every pair of primitives of modules i, j with |i - j| >= 2, at the arm's
    poses (n, dof) (m, rad).  Distances are lower bounds (the golden sections' slack taken
    off); ``gradients`` False skips the gradients (zeros)."""
    from ..arm.fk import arm_fk_modules

    arm = body.arm
    poses = np.asarray(poses, float)
    if frames is None:
        f = arm_fk_modules(arm, poses[None])
        frames = type(f)(f.base2world[0], f.platform2world[0])
    twists = module_twists(arm, poses, frames) if gradients else None
    S, D = _prims(body, frames)
    ns = len(S["r"])
    centres, radii = _spheres(S, D)
    cull = scene.margin + SCENE_CULL_DISTANCE
    kinds = {}
    for j, o in enumerate(scene.obstacles):
        kinds.setdefault(o.kind, []).append(j)
    parts = [(_mesh_pairs if kind == "mesh" else _obstacle_pairs)(
        S, D, [scene.obstacles[j] for j in js], js, centres, radii, cull, twists, frames) for kind, js in kinds.items()]
    if self_collision:
        parts.append(_self_pairs(S, D, centres, radii, cull, twists, frames))
    n, dof = arm.n, arm.dof
    dist = np.concatenate([p[0] for p in parts]) if parts else np.zeros(0)
    grad = np.concatenate([p[1] for p in parts]) if parts and gradients else np.zeros((dist.size, n, dof))
    exact = np.concatenate([p[2] for p in parts]) if parts else np.zeros(0, bool)
    pairs = [(i, j, k < len(kinds)) for k, p in enumerate(parts) for i, j in zip(*p[3])]
    first, second, obst = (np.array([p[k] for p in pairs], t).reshape(-1) for k, t in enumerate((int, int, bool)))
    return Clearance(dist, grad, exact, _Labels(body, pairs), first, second, obst)


class _Labels(tuple):
    """The pairs' labels (a tuple of str), from (primitive, obstacle or primitive, is-obstacle) triples."""

    def __new__(cls, body, pairs):
        segs, discs = _labels(body)
        names = segs + discs
        out = [f"{names[i]} / obstacle {j + 1}" if obst else f"{names[i]} / {names[j]}" for i, j, obst in pairs]
        return super().__new__(cls, out)


def _exact(dist, grad, exact, idx, res, jac, n_of, r, twists):
    """Store the exact values res = (x, f, slack) of pairs idx."""
    x, f, slack = res
    dist[idx] = f - slack - r
    exact[idx] = True
    if twists is not None and len(idx):
        grad[idx] = np.einsum("pi,pind->pnd", n_of(x), jac(x))


def _obstacle_pairs(S, D, obstacles, idx, centres, radii, cull, twists, frames):
    """(distance, gradient, exact, (primitive index, obstacle index)) of every primitive against
    the obstacles ``obstacles`` (one kind, numbered ``idx`` in the scene), all pairs at once."""
    from .shapes import row_distance, stacked

    ns, P, K = len(S["r"]), len(radii), len(obstacles)
    prim, obst = np.repeat(np.arange(P), K), np.tile(np.arange(K), P)
    if isinstance(obstacles[0], HalfSpace):
        dist = np.full(P * K, -np.inf)  # (a half-space: every pair computed)
    else:
        sph = [o.bounding_sphere() for o in obstacles]
        oc, orad = np.array([c for c, _ in sph]), np.array([r for _, r in sph])
        dist = np.linalg.norm(centres[prim] - oc[obst], axis=-1) - radii[prim] - orad[obst]
    shape = (P * K, twists[0].shape[0], twists[0].shape[2]) if twists is not None else (P * K, 0, 0)
    grad, exact = np.zeros(shape), np.zeros(P * K, bool)
    near = ~(dist > cull)
    seg, disc = np.flatnonzero(near & (prim < ns)), np.flatnonzero(near & (prim >= ns))
    if isinstance(obstacles[0], HalfSpace):
        for k, h in enumerate(obstacles):
            s_k, d_k = seg[obst[seg] == k], disc[obst[disc] == k]
            nrm = lambda x, h=h: np.broadcast_to(h.normal, x.shape)  # noqa: E731
            _exact(dist, grad, exact, s_k, _halfspace_segs(S, prim[s_k], h),
                   lambda x, s_k=s_k: _seg_jac(S, prim[s_k], x, twists, frames), nrm, S["r"][prim[s_k]], twists)
            _exact(dist, grad, exact, d_k, _halfspace_discs(D, prim[d_k] - ns, h),
                   lambda x, d_k=d_k: _disc_jac(D, prim[d_k] - ns, x, twists, frames), nrm, 0.0, twists)
        return dist, grad, exact, (prim, np.asarray(idx)[obst])
    kind, prm = stacked(obstacles)
    for rows, is_seg in ((seg, True), (disc, False)):
        if not len(rows):
            continue
        p, rp = prim[rows] - (0 if is_seg else ns), {k: v[obst[rows]] for k, v in prm.items()}
        fn = lambda x, rp=rp: row_distance(kind, rp, x)  # noqa: E731
        nrm = lambda x, rp=rp: row_distance(kind, rp, x, normal=True)[1]  # noqa: E731
        if is_seg:
            res, jac, r = _min_segs(S, p, fn), (lambda x, p=p: _seg_jac(S, p, x, twists, frames)), S["r"][p]
        else:
            res, jac, r = _disc_vs(kind, rp, D, p, fn), (lambda x, p=p: _disc_jac(D, p, x, twists, frames)), 0.0
        _exact(dist, grad, exact, rows, res, jac, nrm, r, twists)
    return dist, grad, exact, (prim, np.asarray(idx)[obst])


def _mesh_pairs(S, D, meshes, idx, centres, radii, cull, twists, frames):
    """As :func:`_obstacle_pairs` for triangle meshes (:mod:`.mesh`): per mesh, all segments and
    all discs at once (a culled pair gets its lower bound, less the capsule's radius)."""
    from .mesh import discs_vs_mesh, segments_vs_mesh

    ns, P, K = len(S["r"]), len(radii), len(meshes)
    prim, obst = np.repeat(np.arange(P), K), np.tile(np.arange(K), P)
    shape = (P * K, twists[0].shape[0], twists[0].shape[2]) if twists is not None else (P * K, 0, 0)
    dist, grad, exact = np.zeros(P * K), np.zeros(shape), np.zeros(P * K, bool)
    for k, m in enumerate(meshes):
        rows = np.flatnonzero(obst == k)          # rows[p]: primitive p against mesh k
        for at, res, jac, r in (
                (rows[:ns], segments_vs_mesh(m, S["a"], S["b"], cull), _seg_jac, S["r"]),
                (rows[ns:], discs_vs_mesh(m, D["c"], D["z"], D["e1"], D["e2"], D["R"], cull), _disc_jac, 0.0)):
            x, f, slack, n, ex = res
            dist[at], exact[at] = f - slack - r, ex
            if twists is not None and ex.any():
                on = np.flatnonzero(ex)
                grad[at[on]] = np.einsum("pi,pind->pnd", n[on], jac(S if jac is _seg_jac else D, on, x[on],
                                                                     twists, frames))
    return dist, grad, exact, (prim, np.asarray(idx)[obst])


def _disc_vs(kind, rp, D, idx, fn):
    """(witness on the disc, value, slack) of discs idx against obstacle rows rp: a sphere's
    closed form (the disc point nearest its centre), a capsule's search along its axis (the
    distance from a disc is convex in the point), else the nested search over the disc."""
    c, z, R = D["c"][idx], D["z"][idx], D["R"][idx]
    if kind == "sphere":
        d, x = disc_distance(rp["c"], c, z, R)
        return x, d - rp["r"], np.zeros(len(idx))
    if kind == "capsule":
        y, f, slack = segment_min(lambda p: disc_distance(p, c, z, R)[0], rp["a"], rp["b"])
        return disc_distance(y, c, z, R)[1], f - rp["r"], slack
    return _min_discs(D, idx, fn)


def _halfspace_segs(S, idx, h):
    a, b = S["a"][idx], S["b"][idx]
    da, db = (a - h.point) @ h.normal, (b - h.point) @ h.normal
    return np.where((da <= db)[:, None], a, b), np.minimum(da, db), np.zeros(len(idx))


def _halfspace_discs(D, idx, h):
    z = D["z"][idx]
    nz = h.normal - (z @ h.normal)[:, None] * z
    s = np.linalg.norm(nz, axis=-1)
    x = D["c"][idx] - (D["R"][idx] / np.where(s > 0, s, 1.0))[:, None] * np.where(s[:, None] > 0, nz, 0.0)
    return x, (x - h.point) @ h.normal, np.zeros(len(idx))


def _self_index(S, D):
    """Pairs (p, q) of primitives of modules at least two apart: segment-segment, segment-disc
    (p a segment, q a disc) and disc-disc, as index arrays."""
    ms, md = S["module"], D["module"]
    ss = np.argwhere(np.abs(ms[:, None] - ms[None, :]) >= 2)
    ss = ss[ss[:, 0] < ss[:, 1]]
    sd = np.argwhere(np.abs(ms[:, None] - md[None, :]) >= 2)
    dd = np.argwhere(np.abs(md[:, None] - md[None, :]) >= 2)
    return ss, sd, dd[dd[:, 0] < dd[:, 1]]


def _self_pairs(S, D, centres, radii, cull, twists, frames):
    """(distance, gradient, exact, (p, q)) of the body's own pairs (:func:`_self_index`)."""
    ns = len(S["r"])
    ss, sd, dd = _self_index(S, D)
    p = np.concatenate([ss[:, 0], sd[:, 0], ns + dd[:, 0]]).astype(int)
    q = np.concatenate([ss[:, 1], ns + sd[:, 1], ns + dd[:, 1]]).astype(int)
    P = len(p)
    dist = np.linalg.norm(centres[p] - centres[q], axis=-1) - radii[p] - radii[q]
    shape = (P, twists[0].shape[0], twists[0].shape[2]) if twists is not None else (P, 0, 0)
    grad, exact = np.zeros(shape), np.zeros(P, bool)
    near = ~(dist > cull)
    off = 0
    for kind, rows in (("ss", ss), ("sd", sd), ("dd", dd)):
        k = np.flatnonzero(near[off:off + len(rows)])
        if len(k):
            _self_exact(kind, rows[k], off + k, S, D, dist, grad, exact, twists, frames)
        off += len(rows)
    return dist, grad, exact, (p, q)


def _self_exact(kind, rows, at, S, D, dist, grad, exact, twists, frames):
    """The exact clearances of self pairs ``rows`` ((p, q) of ``kind``) stored at ``at``."""
    i, j = rows[:, 0], rows[:, 1]
    if kind == "dd":
        fn, near = _disc_fn(D, j)
        x, f, slack = _min_discs(D, i, fn)
        r = 0.0
    else:
        fn, near = (_seg_fn(S, j) if kind == "ss" else _disc_fn(D, j))
        x, f, slack = _min_segs(S, i, fn)
        r = S["r"][i] + (S["r"][j] if kind == "ss" else 0.0)
    dist[at] = f - slack - r
    exact[at] = True
    if twists is None:
        return
    y = near(x)
    nrm = (x - y) / np.maximum(np.linalg.norm(x - y, axis=-1), SCENE_NORM_FLOOR)[:, None]
    jx = _disc_jac(D, i, x, twists, frames) if kind == "dd" else _seg_jac(S, i, x, twists, frames)
    jy = _seg_jac(S, j, y, twists, frames) if kind == "ss" else _disc_jac(D, j, y, twists, frames)
    grad[at] = np.einsum("pi,pind->pnd", nrm, jx - jy)
