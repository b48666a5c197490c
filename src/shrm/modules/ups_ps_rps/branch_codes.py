"""Whether 2-UPS/PS+RPS modules sit in their working modes (:meth:`UpsPsRps.working_mode_codes`):
the continuation from home (:func:`.working_mode.continuation`), compiled under numba
(:func:`._kernels.continuation.off_working_branch`)."""
import numpy as np

from ...engine import resolve
from ...tolerances import (CONTINUATION_MAX_HALVINGS_DEFAULT, CONTINUATION_SING_TOL_DEFAULT,
                           CONTINUATION_STEPS_DEFAULT, MODE_MATCH_TOL_DEFAULT, RESIDUAL_TOL_DEFAULT)
from ..base import NO_WORKING_MODE, OTHER_BRANCH, ON_BRANCH
from .pose import _pose_distance
from .scale import size_exponents


def working_mode_codes(L, l, legs, poses, engine=None, kept=None):
    """Codes (...) int8 of poses (..., 3) at legs (..., 3) of modules L, l (broadcasting with
    (...), m) against their working modes (:meth:`shrm.modules.base.ModuleType.working_mode_codes`);
    ``kept``: a dict (the frozen module's) where the compiled route keeps its constants per shape."""
    legs, poses = np.asarray(legs, float), np.asarray(poses, float)
    shape = legs.shape[:-1]
    eng = resolve(engine)
    if eng == "numba":
        return _compiled_codes(_constants(L, l, shape, kept), legs.reshape(-1, 3), poses.reshape(-1, 3)).reshape(shape)
    L = np.broadcast_to(np.asarray(L, float), shape).reshape(-1)
    l = np.broadcast_to(np.asarray(l, float), shape).reshape(-1)
    r, x = legs.reshape(-1, 3), poses.reshape(-1, 3)
    from .working_mode import continuation

    p, info = continuation(L, l, r, on_failure="flag", engine=eng)
    d = _pose_distance(p, x, L) if L.size else np.zeros(0)
    codes = np.where(info["failed"], NO_WORKING_MODE, np.where(d <= MODE_MATCH_TOL_DEFAULT, ON_BRANCH, OTHER_BRANCH))
    return codes.astype(np.int8).reshape(shape)


def _constants(L, l, shape, kept):
    """(L, l (m,) scaled, the scales (m,) or None, check (m,) all True, tol (m,)) of
    :func:`_compiled_codes` for modules L, l broadcast to ``shape``, scaled by powers of two into
    [0.25, 2] m (as :func:`.working_mode.continuation`); kept in ``kept["_codes_constants"]``
    (by shape) when given."""
    mine = None if kept is None else kept.setdefault("_codes_constants", {})  # {shape: constants}
    got = None if mine is None else mine.get(shape)
    if got is not None:
        return got
    L = np.broadcast_to(np.asarray(L, float), shape).reshape(-1)
    l = np.broadcast_to(np.asarray(l, float), shape).reshape(-1)
    k = size_exponents(L)
    sc = None
    if k is not None:
        sc = np.ldexp(1.0, -np.asarray(k))
        L, l = L * sc, l * sc
    m = L.shape[0]
    out = (np.ascontiguousarray(L), np.ascontiguousarray(l), sc, np.ones(m, bool), np.full(m, RESIDUAL_TOL_DEFAULT))
    if mine is not None:  # (writeable: the kernel's signature; it only reads them)
        if len(mine) >= 16:  # (a few shapes: an arm's (1, n), a batch's)
            mine.clear()
        mine[shape] = out
    return out


def _compiled_codes(constants, r, x):
    """:func:`~shrm.modules.ups_ps_rps._kernels.continuation.off_working_branch` at legs r, poses
    x (m, 3) on the modules of ``constants`` (:func:`_constants`: scaled, r and x with them)."""
    from ._kernels.continuation import off_working_branch as kernel

    L, l, sc, check, tol = constants
    if sc is not None:
        r, x = r * sc[:, None], x.copy()
        x[:, 0] *= sc
    out = np.empty(L.shape[0], np.int8)
    kernel(L, l, np.ascontiguousarray(r), np.ascontiguousarray(x), check, CONTINUATION_STEPS_DEFAULT, tol,
           CONTINUATION_SING_TOL_DEFAULT, CONTINUATION_MAX_HALVINGS_DEFAULT, MODE_MATCH_TOL_DEFAULT, out)
    return out
