"""A hexapod's real assembly modes from the all-solutions solver
:func:`shrm.modules.hexapod.fk.fk_all` (imported when called), as a
:class:`.result.HexapodFKResult`.

The solver's contract: ``fk_all(base, platform, legs, **kw)`` for joints (..., 6, 3) (m; base
in m_i0, platform in m_i1) and legs (..., 6) (m) returns a result (its ``HexapodFkAll``) with
the polished real poses ``real_quaternion`` (..., 40, 4) (w first) and ``real_position``
(..., 40, 3) (m, m_i0), ``is_real`` (..., 40) bool, ``uncertain`` (...) bool (the count or a
solution in doubt) and ``info`` (its ``engine``).  Results that name these ``quaternions`` /
``R`` (..., 40, 3, 3), ``p``, ``valid`` and ``count_certain`` are read too (the test
stand-ins).  Here each real mode becomes a pose (x, y, z, rx, ry, rz) (:mod:`.geometry`)
with its leg residual (m).
"""
import numpy as np

from ...errors import ShrmError

from .geometry import ik, rotation_vector


def _field(sol, *names):
    """The first of ``names`` that ``sol`` (an object or a mapping) has, else None."""
    for n in names:
        v = sol.get(n) if isinstance(sol, dict) else getattr(sol, n, None)
        if v is not None:
            return v
    return None


def matrix_to_quaternion(R):
    """Unit quaternions (..., 4), w >= 0, of rotations R (..., 3, 3) (scipy's as_quat, w first)."""
    from scipy.spatial.transform import Rotation

    R = np.asarray(R, float)
    q = np.full(R.shape[:-2] + (4,), np.nan)
    ok = np.isfinite(R).all((-1, -2))
    if ok.any():
        xyzw = Rotation.from_matrix(R[ok]).as_quat()
        q[ok] = np.concatenate([xyzw[..., 3:], xyzw[..., :3]], -1)
    return q


def _solver():
    """:func:`shrm.modules.hexapod.fk.fk_all`, or a ShrmError saying it is missing."""
    try:
        from .fk import fk_all
    except ImportError as e:
        raise ShrmError(f"6-UPS: the all-solutions solver shrm.modules.hexapod.fk is missing ({e}); "
                        "choose the modules' modes with 'pose_hint' or use fk_track") from None
    return fk_all


def fk_all(module, legs, tol=None, *, engine=None, certify=False, **kw):
    """The real modes (:class:`.result.HexapodFKResult`) of ``module`` (a Hexapod) at legs (..., 6)
    (m): the solver's real poses whose leg residual is at most ``tol`` (m; None:
    RESIDUAL_TOL_DEFAULT times the power of two nearest the module's size).  ``engine`` is
    checked (the solver picks its own); ``certify=True``: the solver's 40 solutions are each
    proven (:func:`.certify.certify_solutions`: a box holding exactly one solution, boxes
    disjoint, real or not proven), the modes are the proven real poses and ``count_certain``
    says whether all 40 were proven (then the count is exact; :class:`.result.HexapodFKResult`,
    ``engine="certified"``); other keywords go to the solver."""
    from ...argcheck import check_option
    from ...engine import resolve
    from ...tolerances import RESIDUAL_TOL_DEFAULT
    from .track import unit_of_length
    from .result import HexapodFKResult
    from .checks import check_legs

    legs = check_legs(module.base, legs, "hexapod fk_all")
    resolve(engine)
    if not isinstance(certify, (bool, np.bool_)):
        raise ShrmError(f"hexapod fk_all: certify must be True or False, got {certify!r}")
    tol = None if tol is None else check_option(tol, "tol", "hexapod fk_all", positive=True)
    sol = _solver()(module.base, module.platform, legs, **kw)
    if certify:
        return _certified(module, legs, sol)
    poses, valid = _real_poses(sol)
    with np.errstate(invalid="ignore"):
        res = np.abs(ik(module.base[..., None, :, :], module.platform[..., None, :, :], poses)
                     - np.asarray(legs, float)[..., None, :]).max(-1)
    doubt = _field(sol, "uncertain")
    t = RESIDUAL_TOL_DEFAULT * unit_of_length(module.size) if tol is None else tol
    valid = valid & (np.asarray(t)[..., None] >= res)
    poses = np.where(valid[..., None], poses, np.nan)
    certain = _field(sol, "count_certain") if doubt is None else ~np.asarray(doubt, bool)
    certain = np.ones(valid.shape[:-1], bool) if certain is None else np.asarray(certain, bool)
    made_by = (_field(sol, "info") or {}).get("engine") or _field(sol, "engine") or "hexapod.fk"
    return HexapodFKResult(poses=poses, valid=valid, residual=res, engine=str(made_by), count_certain=certain,
                           roots=_field(sol, "roots"))


def _real_poses(sol):
    """The solver's real modes as poses (..., 40, 6) (NaN where none) and their flags (..., 40)."""
    q = _field(sol, "real_quaternion", "quaternions")
    q = matrix_to_quaternion(_field(sol, "R")) if q is None else np.asarray(q, float)
    valid = np.asarray(_field(sol, "is_real", "valid"), bool)
    poses = np.concatenate([np.asarray(_field(sol, "real_position", "p"), float), rotation_vector(q)], -1)
    return np.where(valid[..., None], poses, np.nan), valid


def _certified(module, legs, sol):
    """The proven real modes of each module of the batch (a :class:`.result.HexapodFKResult`)."""
    from .certify import certify_solutions
    from .result import CertifiedHexapodFKResult

    base, platform = np.asarray(module.base, float), np.asarray(module.platform, float)
    legs = np.asarray(legs, float)
    shape = np.broadcast_shapes(base.shape[:-2], platform.shape[:-2], legs.shape[:-1])
    base, platform = np.broadcast_to(base, shape + (6, 3)), np.broadcast_to(platform, shape + (6, 3))
    legs = np.broadcast_to(legs, shape + (6,))
    q_all = np.broadcast_to(np.asarray(sol.quaternion), shape + (40, 4))
    p_all = np.broadcast_to(np.asarray(sol.position), shape + (40, 3))
    poses = np.full(shape + (40, 6), np.nan)
    residual, radius = np.full(shape + (40,), np.nan), np.full(shape + (40,), np.nan)
    certain = np.zeros(shape, bool)
    for k in np.ndindex(shape):
        c = certify_solutions(base[k], platform[k], legs[k], (q_all[k], p_all[k]))
        n = int(c.count)
        poses[k + (slice(0, n),)] = np.concatenate([c.translations, rotation_vector(c.quaternions)], -1)
        residual[k + (slice(0, n),)] = c.residual
        radius[k + (slice(0, n),)] = c.radius[:n]  # (the certified boxes, the real ones first)
        certain[k] = bool(c.count_certain)
    valid = np.isfinite(poses[..., 0])
    return CertifiedHexapodFKResult(poses=poses, valid=valid, residual=residual, engine="certified",
                                    count_certain=certain, radius=radius,
                                    precision_bits=np.full(shape, CERTIFY_PRECISION_BITS))


#: the working precision of :func:`.certify.certify_solutions`' default engine (double
#: midpoint-radius arithmetic), bits
CERTIFY_PRECISION_BITS = 53
