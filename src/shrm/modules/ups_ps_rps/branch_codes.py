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


def working_mode_codes(L, l, legs, poses, engine=None):
    """Codes (...) int8 of poses (..., 3) at legs (..., 3) of modules L, l (broadcasting with
    (...), m) against their working modes (:meth:`shrm.modules.base.ModuleType.working_mode_codes`)."""
    legs, poses = np.asarray(legs, float), np.asarray(poses, float)
    shape = legs.shape[:-1]
    L = np.broadcast_to(np.asarray(L, float), shape).reshape(-1)
    l = np.broadcast_to(np.asarray(l, float), shape).reshape(-1)
    r, x = legs.reshape(-1, 3), poses.reshape(-1, 3)
    eng = resolve(engine)
    if eng == "numba":
        return _compiled_codes(L, l, r, x).reshape(shape)
    from .working_mode import continuation

    p, info = continuation(L, l, r, on_failure="flag", engine=eng)
    d = _pose_distance(p, x, L) if L.size else np.zeros(0)
    codes = np.where(info["failed"], NO_WORKING_MODE, np.where(d <= MODE_MATCH_TOL_DEFAULT, ON_BRANCH, OTHER_BRANCH))
    return codes.astype(np.int8).reshape(shape)


def _compiled_codes(L, l, r, x):
    """:func:`~shrm.modules.ups_ps_rps._kernels.continuation.off_working_branch` on modules
    scaled by powers of two into [0.25, 2] m (as :func:`.working_mode.continuation`)."""
    from ._kernels.continuation import off_working_branch as kernel

    k = size_exponents(L)
    if k is not None:
        sc = np.ldexp(1.0, -np.asarray(k))
        L, l, r, x = L * sc, l * sc, r * sc[:, None], x.copy()
        x[:, 0] *= sc
    m = L.shape[0]
    out = np.empty(m, np.int8)
    kernel(np.ascontiguousarray(L), np.ascontiguousarray(l), np.ascontiguousarray(r), np.ascontiguousarray(x),
           np.ones(m, bool), CONTINUATION_STEPS_DEFAULT, np.full(m, RESIDUAL_TOL_DEFAULT), CONTINUATION_SING_TOL_DEFAULT,
           CONTINUATION_MAX_HALVINGS_DEFAULT, MODE_MATCH_TOL_DEFAULT, out)
    return out
