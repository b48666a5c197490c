"""Time scaling of a sampled leg path, and time derivatives of sampled quantities.

The legs move linearly in time between samples.  With rate limits (n, dof) (m/s), segment k
(samples k -> k + 1) lasts the shortest time that keeps every leg within its limit,

    dt_k = max_ij |r_(k+1),ij - r_k,ij| / rate_max_ij,

so that one leg of every moving segment runs exactly at its limit; a ``duration`` scales all
segments by one factor (longer: slower everywhere; shorter: the limits are exceeded, and the
path's rate check says where).  Without rate limits the samples are equally spaced in time
over ``duration`` (default :data:`shrm.tolerances.PATH_DURATION_DEFAULT`, 1 s).

Derivatives at the samples are those of the parabola through each sample and its two
neighbours (second order on an uneven grid; the first and last sample take their segment's
slope): at an inner sample the weighted mean (h_k s_(k-1) + h_(k-1) s_k) / (h_(k-1) + h_k) of
the slopes s of the two segments beside it (h: their durations), so a leg rate at a sample
never exceeds the larger of its two segment rates.  A segment of zero duration (nothing
moves) has slope 0.
"""
import numpy as np

from ...argcheck import as_array, check_option
from ...errors import ShrmError
from ...tolerances import PATH_DURATION_DEFAULT


def time_scaling(legs, rate_limits=None, duration=None):
    """Sample times of a leg path.

    Parameters
    ----------
    legs : array-like, shape (N, n, dof)
        Leg lengths at the N >= 1 samples (m).
    rate_limits : array-like, shape (n, dof), optional
        Largest |dr/dt| of every leg (m/s, > 0; +inf: unlimited).  None: no limits.
    duration : float, optional
        Total time (s, > 0).  With limits: the fastest scaling stretched (or compressed) to it;
        without: equally spaced samples over it (default PATH_DURATION_DEFAULT, 1 s).

    Returns
    -------
    ndarray, shape (N,)
        Times (s) from 0, non-decreasing.
    """
    where = "time_scaling"
    legs = as_array(legs, "legs", where)
    if legs.ndim != 3 or legs.shape[0] < 1:
        raise ShrmError(f"{where}: legs must have shape (N, n, dof), N >= 1, got {legs.shape}")
    if duration is not None:
        duration = check_option(duration, "duration", where, positive=True)
    N = legs.shape[0]
    if N == 1:
        return np.zeros(1)
    if rate_limits is None:
        return np.linspace(0.0, PATH_DURATION_DEFAULT if duration is None else duration, N)
    lim = as_array(rate_limits, "rate_limits", where, tail=legs.shape[1:], finite=False, positive=True)
    with np.errstate(over="ignore"):
        dt = (np.abs(np.diff(legs, axis=0)) / lim).max((-1, -2))
    if not np.isfinite(dt).all():
        raise ShrmError(f"{where}: the segment durations overflow (leg steps near the double range)")
    total = float(dt.sum())
    if duration is not None:
        dt = dt * (duration / total) if total > 0 else np.full(N - 1, duration / (N - 1))
    return np.concatenate([[0.0], np.cumsum(dt)])


def _slopes(times, x):
    """Per-segment slopes (N - 1, ...) of samples x (N, ...) at times (N,); 0 where dt = 0."""
    dt = np.diff(times).reshape((-1,) + (1,) * (x.ndim - 1))
    dx = np.diff(x, axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(dt > 0, dx / np.where(dt > 0, dt, 1.0), 0.0)


def time_derivative(times, x):
    """dx/dt at the samples (module docstring): second order inside, one-sided at the ends.

    Parameters
    ----------
    times : array-like, shape (N,)
        Non-decreasing sample times (s).
    x : array-like, shape (N, ...)
        Samples of any quantity (its unit).

    Returns
    -------
    ndarray, shape (N, ...)
        Its derivative (its unit per s); zeros for N = 1.
    """
    t = as_array(times, "times", "time_derivative")
    x = as_array(x, "x", "time_derivative")
    if t.ndim != 1 or x.ndim < 1 or x.shape[0] != t.shape[0]:
        raise ShrmError(f"time_derivative: times (N,) and x (N, ...) must have one N, got {t.shape} and {x.shape}")
    if np.any(np.diff(t) < 0):
        raise ShrmError("time_derivative: times must be non-decreasing")
    if len(t) == 1:
        return np.zeros_like(x)
    s = _slopes(t, x)
    h = np.diff(t).reshape((-1,) + (1,) * (x.ndim - 1))
    out = np.empty_like(x)
    out[0], out[-1] = s[0], s[-1]
    if len(t) > 2:
        a, b = h[:-1], h[1:]  # durations before and after each inner sample
        w = a + b
        with np.errstate(divide="ignore", invalid="ignore"):
            out[1:-1] = np.where(w > 0, (b * s[:-1] + a * s[1:]) / np.where(w > 0, w, 1.0), 0.0)
    return out


def end_twists(times, end_pose):
    """The end twists [v; omega] (m/s, rad/s) in m_10 of sampled end poses, by
    :func:`time_derivative`: v = dp/dt at o_n, omega = vee(dR/dt R^T) (its antisymmetric part).

    Parameters
    ----------
    times : array-like, shape (N,)
        Sample times (s).
    end_pose : array-like, shape (N, 4, 4)
        m_n1 -> m_10 at the samples (translation in m).

    Returns
    -------
    ndarray, shape (N, 6)
        Twist ordering of :mod:`shrm.conventions`.
    """
    T = as_array(end_pose, "end_pose", "end_twists", tail=(4, 4))
    d = time_derivative(times, T)
    W = d[..., :3, :3] @ np.swapaxes(T[..., :3, :3], -1, -2)
    W = 0.5 * (W - np.swapaxes(W, -1, -2))
    omega = np.stack([W[..., 2, 1], W[..., 0, 2], W[..., 1, 0]], -1)
    return np.concatenate([d[..., :3, 3], omega], -1)
