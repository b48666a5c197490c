"""6-UPS hexapod forward kinematics by Newton from a nearby pose (tracking), numpy or compiled."""
import numpy as np

from ...argcheck import as_array, check_option
from ...engine import resolve
from ...errors import ShrmError
from ...tolerances import TRACK_MAX_ITER_DEFAULT, TRACK_MAX_STEP_DEFAULT, TRACK_SING_TOL_DEFAULT, TRACK_TOL_DEFAULT
from .checks import check_legs
from .geometry import joint_radius
from .jacobian import leg_sigma_min
from .newton import newton
from .pose import pose_distance
from .result import HexapodTrackResult

WHERE = "hexapod fk_track"


def unit_of_length(size):
    """The power of two nearest ``size`` (...) (m): the unit of the tolerances."""
    return 2.0 ** np.round(np.log2(np.asarray(size, float)))


def fk_track(base, platform, legs, start, *, tol=None, max_iter=TRACK_MAX_ITER_DEFAULT,
             max_step=TRACK_MAX_STEP_DEFAULT, sing_tol=TRACK_SING_TOL_DEFAULT, engine=None):
    """The pose (..., 6) nearest ``start`` (..., 6) for legs (..., 6) (m) of hexapods of joints
    base, platform ((6, 3) or (k, 6, 3), m; legs (..., k, 6)), by Newton (:mod:`.newton`).

    ``converged`` is False where the residual exceeds ``tol`` (m; None: TRACK_TOL_DEFAULT times
    the power of two nearest the module's size), sigma_min (:func:`.jacobian.leg_sigma_min`)
    is below ``sing_tol``, or the pose is farther than ``max_step`` (:func:`.pose.pose_distance`)
    from ``start`` (a jump to another branch).  ``sing_tol=0`` skips sigma_min (NaN in the
    result) and the singularity test.  ``engine``: "numpy" runs :func:`.newton.newton` and
    numpy's SVD; "numba" :func:`._kernels.track.track`, the same steps, whose flag
    (sigma_min < sing_tol) is that of the SVD without computing sigma_min except near or below
    sing_tol (:func:`._kernels.sigma._above`: one Cholesky factorisation of the shifted Gram
    matrix, ~0.2 µs of the tracking's ~1.7 µs per module, where sigma_min itself took 0.5 µs,
    2.5 µs on Dietmaier's design: docs/hexapod-fk.md): its result's ``sigma_min`` is computed
    when first read (:func:`._kernels.track.sigma_at`).  Returns
    :class:`~.result.HexapodTrackResult`.
    """
    base, platform = np.asarray(base, float), np.asarray(platform, float)
    legs = check_legs(base, legs, WHERE)
    tol = None if tol is None else check_option(tol, "tol", WHERE, positive=True)
    max_step = check_option(max_step, "max_step", WHERE, positive=True, finite=False)
    sing_tol = check_option(sing_tol, "sing_tol", WHERE, minimum=0.0)
    max_iter = check_option(max_iter, "max_iter", WHERE, integer=True, minimum=0)
    start = as_array(start, "start", WHERE, tail=(6,), finite=False)
    shape, k, size, unit = _batch(base, start, legs)
    args = (base.reshape(k, 6, 3), platform.reshape(k, 6, 3), np.broadcast_to(legs, shape + (6,)).reshape(-1, 6),
            np.broadcast_to(start, shape + (6,)).reshape(-1, 6), unit, size, max_iter, sing_tol)
    poses, res, smin, iters, moved, singular = (_compiled if resolve(engine) == "numba" else _numpy)(*args)
    poses, res, iters, moved, singular = (a.reshape(shape + a.shape[1:]) for a in (poses, res, iters, moved, singular))
    t = TRACK_TOL_DEFAULT * np.broadcast_to(unit if k > 1 else unit[0], shape) if tol is None else tol
    with np.errstate(invalid="ignore"):
        jump = moved > max_step
        conv = (res <= t) & ~singular & ~jump & np.all(np.isfinite(poses), -1)
    sigma = smin.reshape(shape) if isinstance(smin, np.ndarray) else smin.reshaped(shape)
    return HexapodTrackResult(poses=poses, converged=conv, residual=res, sigma_source=sigma, iterations=iters,
                              engine=resolve(engine))


def _batch(base, start, *legs):
    """(batch shape, k, size (k,), unit (k,)) of hexapods of joints ``base`` ((6, 3) or (k, 6, 3),
    m) at ``legs`` (..., 6) from ``start`` (..., 6): their broadcast shape (a ShrmError where
    they do not broadcast), the joints' circumradius and :func:`unit_of_length` of it."""
    try:
        shape = np.broadcast_shapes(*(r.shape[:-1] for r in legs), start.shape[:-1], base.shape[:-2])
    except ValueError:
        raise ShrmError(f"{WHERE}: start of shape {start.shape} does not broadcast to the batch "
                        f"{legs[0].shape[:-1]} of the legs") from None
    k = 1 if base.ndim == 2 else base.shape[0]
    size = np.broadcast_to(joint_radius(base), (k,))
    return shape, k, size, unit_of_length(size)


def _numpy(base, platform, legs, start, unit, size, max_iter, sing_tol):
    """:func:`.newton.newton`, sigma_min (NaN where ``sing_tol`` is 0), the distance moved from
    the start and the flag sigma_min < sing_tol on N modules (module i: entry i % k of the joints)."""
    m = np.arange(len(legs)) % len(base)
    poses, res, iters = newton(base[m], platform[m], legs, start, unit[m], max_iter)
    smin = leg_sigma_min(base[m], platform[m], size[m], poses) if sing_tol > 0 else np.full(len(legs), np.nan)
    with np.errstate(invalid="ignore"):
        singular = (sing_tol > 0) & ~(smin >= sing_tol)
    return poses, res, smin, iters, pose_distance(poses, start, size[m]), singular


def _compiled(base, platform, legs, start, unit, size, max_iter, sing_tol):
    """:func:`._kernels.track.track` on N modules (the outputs of :func:`_numpy`, but sigma_min
    as a function that computes it, :func:`._kernels.track.sigma_at`, where ``sing_tol`` > 0)."""
    from ._kernels.track import track

    n = len(legs)
    poses, res, smin, iters, moved = np.empty((n, 6)), np.empty(n), np.empty(n), np.empty(n, np.int64), np.empty(n)
    singular = np.empty(n, bool)
    base, platform = np.ascontiguousarray(base), np.ascontiguousarray(platform)
    track(base, platform, np.ascontiguousarray(legs), np.ascontiguousarray(start), np.ascontiguousarray(unit),
          np.ascontiguousarray(size), max_iter, float(sing_tol), poses, res, smin, iters, moved, singular)
    if not sing_tol > 0:
        return poses, res, smin, iters, moved, singular
    return poses, res, SigmaAt(base, platform, np.ascontiguousarray(size), poses, smin), iters, moved, singular


class SigmaAt:
    """sigma_min (N,) at the compiled tracking's poses, computed when called
    (:func:`._kernels.track.sigma_at`; the entries the kernel computed are kept), then reshaped
    to ``shape``; a plain object, so that a result holding it pickles."""

    def __init__(self, base, platform, size, poses, smin, shape=None):
        self.args, self.shape = (base, platform, size, poses, smin), shape

    def reshaped(self, shape):
        return SigmaAt(*self.args, shape=shape)

    def __call__(self):
        from ._kernels.track import sigma_at
        sigma_at(*self.args)
        smin = self.args[-1]
        return smin if self.shape is None else smin.reshape(self.shape)


def follow_compiled(base, platform, r0, r1, start):
    """:meth:`shrm.modules.base.ModuleType.follow` of hexapods of joints base, platform ((6, 3)
    or (k, 6, 3), m) in one call of :func:`._kernels.follow.follow`: CONTINUATION_STEPS_DEFAULT
    steps along r0 -> r1 (..., 6) (m) from ``start`` (..., 6), each :func:`fk_track` with its
    defaults, the same operations (the legs of every step are checked by checking r0 and r1: a
    step's legs lie between them).  Returns poses (..., 6) and (...) bool, every step converged."""
    from ...tolerances import CONTINUATION_STEPS_DEFAULT
    from ._kernels.follow import follow

    base, platform = np.asarray(base, float), np.asarray(platform, float)
    r0, r1 = check_legs(base, r0, WHERE), check_legs(base, r1, WHERE)
    start = as_array(start, "start", WHERE, tail=(6,), finite=False)
    shape, k, size, unit = _batch(base, start, r0, r1)
    flat = [np.ascontiguousarray(np.broadcast_to(a, shape + (6,)).reshape(-1, 6)) for a in (r0, r1, start)]
    n = flat[0].shape[0]
    poses, ok = np.empty((n, 6)), np.empty(n, bool)
    follow(np.ascontiguousarray(base.reshape(k, 6, 3)), np.ascontiguousarray(platform.reshape(k, 6, 3)), *flat,
           np.ascontiguousarray(unit), np.ascontiguousarray(size), np.ascontiguousarray(TRACK_TOL_DEFAULT * unit),
           CONTINUATION_STEPS_DEFAULT, TRACK_MAX_ITER_DEFAULT, float(TRACK_MAX_STEP_DEFAULT),
           float(TRACK_SING_TOL_DEFAULT), poses, ok)
    return poses.reshape(shape + (6,)), ok.reshape(shape)
