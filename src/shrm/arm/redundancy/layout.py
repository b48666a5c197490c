"""The arrays of the fast route (:mod:`.fast`): the arm's legs and body, the scene's obstacles
and the pairs to check, packed once per body and scene (kept on the frozen objects).

Obstacle rows follow :mod:`._kernels.shapes` (kind, P, Q, RAD, ROT, BOUND, BC); primitives are
numbered as :mod:`shrm.scene.clearance` does: the legs' segments in the order of
:meth:`~shrm.modules.base.ModuleType.legs_layout`, module by module, then the discs of the
modules whose platform_radius > 0.
"""
import numpy as np

from ...errors import ShrmError

#: obstacle kinds of :mod:`._kernels.shapes`
_KINDS = {"sphere": 0, "capsule": 1, "box": 2, "halfspace": 3}
_ROW, _P, _Q, _RAD, _ROT, _BOUND, _BC = 27, 1, 4, 7, 8, 23, 24


def obstacle_rows(scene):
    """(K, ROW) packed obstacles of a Scene (m, m_10), kept on the scene."""
    kept = scene.__dict__.get("_fast_rows")
    if kept is not None:
        return kept
    rows = np.zeros((len(scene.obstacles), _ROW))
    for k, o in enumerate(scene.obstacles):
        row = rows[k]
        row[0] = _KINDS[o.kind]
        if o.kind == "sphere":
            row[_P:_P + 3], row[_RAD] = o.center, o.radius
        elif o.kind == "capsule":
            row[_P:_P + 3], row[_Q:_Q + 3], row[_RAD] = o.a, o.b, o.radius
        elif o.kind == "box":
            row[_P:_P + 3], row[_Q:_Q + 3], row[_ROT:_ROT + 9] = o.center, 0.5 * np.asarray(o.size), np.ravel(o.rotation)
        else:
            row[_P:_P + 3], row[_Q:_Q + 3] = o.point, o.normal
        sph = o.bounding_sphere()
        if sph is None:
            row[_BOUND] = np.inf
        else:
            row[_BC:_BC + 3], row[_BOUND] = sph
    object.__setattr__(scene, "_fast_rows", rows)
    return rows


def body_layout(body):
    """The arm's legs and body as arrays, kept on the ArmBody: a dict of LA, LB (n, dof, 3)
    (each module's actuated legs in the order of ``leg_names``: base joint centre in m_k0,
    platform joint centre in m_k1), smod (S,), SAl, SBl (S, 3), srad (S,) (every leg), dmod,
    drad (Dn,) (discs), names (S + Dn,) of the primitives, scale (n dof,) of the pose coordinates
    (the module's size for a length, 1 for an angle), and the pairs of :func:`pair_list` kept."""
    kept = body.__dict__.get("_fast_layout")
    if kept is not None:
        return kept
    arm = body.arm
    LA, LB = np.zeros((arm.n, arm.dof, 3)), np.zeros((arm.n, arm.dof, 3))
    names = []
    for k, m in enumerate(arm.modules):
        lay = {leg.name: leg for leg in m.legs_layout()}
        for i, nm in enumerate(m.leg_names):
            if nm not in lay:
                raise ShrmError(f"arm_ik_redundant: module {k + 1}'s legs_layout() has no leg {nm!r}")
            LA[k, i], LB[k, i] = lay[nm].base, lay[nm].platform
        names += [f"module {k + 1} leg {leg.name}" for leg in m.legs_layout()]
    A, B, owner = body._legs
    dmod = np.flatnonzero(body.platform_radius > 0)
    names += [f"module {k + 1} platform" for k in dmod]
    out = dict(LA=LA, LB=LB, smod=np.asarray(owner, np.int64), SAl=np.ascontiguousarray(A, float),
               SBl=np.ascontiguousarray(B, float), srad=np.asarray(body.leg_radius[owner], float),
               dmod=dmod.astype(np.int64), drad=np.asarray(body.platform_radius[dmod], float), names=names,
               scale=np.concatenate([np.where(m.pose_is_length, float(m.size), 1.0) for m in arm.modules]),
               kept_pairs={}, kept_fixed={})
    object.__setattr__(body, "_fast_layout", out)
    return out


def pair_list(lay, K, self_collision):
    """(Np, 3) int64 pairs (primitive i, obstacle k or primitive j, is obstacle): every
    primitive against every obstacle, then (``self_collision``) the primitives of modules at
    least two apart (as :func:`shrm.scene.clearance._self_index`); kept on the layout."""
    kept = lay["kept_pairs"].get((K, bool(self_collision)))
    if kept is not None:
        return kept
    lay["kept_pairs"][(K, bool(self_collision))] = out = _pairs(lay, K, self_collision)
    return out


def _pairs(lay, K, self_collision):
    S, Dn = len(lay["smod"]), len(lay["dmod"])
    P = S + Dn
    obst = np.stack([np.repeat(np.arange(P), K), np.tile(np.arange(K), P), np.ones(P * K, np.int64)], -1)
    if not self_collision:
        return np.ascontiguousarray(obst, np.int64)
    mod = np.concatenate([lay["smod"], lay["dmod"]])
    i, j = np.nonzero(np.abs(mod[:, None] - mod[None, :]) >= 2)
    keep = i < j          # each pair once; a segment (numbered first) before a disc
    own = np.stack([i[keep], j[keep], np.zeros(int(keep.sum()), np.int64)], -1)
    return np.ascontiguousarray(np.concatenate([obst, own]), np.int64)


def pair_label(lay, pairs, p):
    """The label of pair p, as :class:`shrm.scene.Clearance`'s."""
    i, j, is_obst = (int(v) for v in pairs[p])
    names = lay["names"]
    return f"{names[i]} / obstacle {j + 1}" if is_obst else f"{names[i]} / {names[j]}"
