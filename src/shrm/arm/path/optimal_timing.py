"""The fastest timing of a sampled arm path under leg rate and leg force limits (docs/dynamics.md,
"Timing under force limits").

The path q(s), s in [0, 1], is the cubic spline (not-a-knot) through the N samples of the legs
at s_k = k / (N - 1), with its own derivatives q' and q''.  Along it the leg rates are q' s_dot
and the leg accelerations q' s_ddot + q'' s_dot^2; the inverse dynamics is affine in the
accelerations and its velocity terms are quadratic in the rates, so the leg forces are exactly

    F(s) = a(s) s_ddot + b(s) s_dot^2 + c(s),
    c = ID(q, 0, 0),  a = ID(q, 0, q') - c,  b = ID(q, q', q'') - c

(:func:`force_coefficients`: one batched :func:`shrm.dynamics.inverse_dynamics` call at the
samples, with the path's module poses; c holds gravity and the end load).  The time-optimal
parameterisation under |F_ij| <= force_max_ij and |q'_ij s_dot| <= rate_max_ij is solved by
TOPP-RA (the ``toppra`` package, extra ``dynamics``; imported lazily) on the samples as its grid,
its "interpolation" discretisation: s_ddot is constant on each segment and the force limits
hold at both ends of every segment.  The path starts and ends at rest (s_dot = 0).

The result is checked independently (:func:`timing_check`): the rates and accelerations at the
returned samples from the chain rule, the forces by a new inverse_dynamics call (not through a,
b, c), each sample on both sides (the acceleration of the segment before and after it).
"""
from dataclasses import dataclass

import numpy as np

from ...argcheck import as_array
from ...errors import ShrmError

#: the toppra the timing was written against (docs/dynamics.md)
TOPPRA_REQUIREMENT = "toppra>=0.6.10"


@dataclass(frozen=True)
class OptimalTiming:
    """The fastest timing of a path of N samples of an arm of n modules (module docstring).

    times : (N,) s                  sample times from 0
    s, s_dot, s_ddot : (N,)         path parameter (1), its rate (1/s) and acceleration (1/s^2);
                                    s_ddot[k] is segment k's (k -> k + 1; the last sample: the
                                    last segment's)
    legs, rates, accels : (N, n, dof)  leg lengths (m), rates (m/s), accelerations (m/s^2) at
                                    the samples (accelerations with s_ddot[k])
    forces : (N, n, dof) N          leg forces at the samples (tension positive), with s_ddot[k]
    force_limits, rate_limits : (n, dof)  N and m/s (+inf: unlimited)
    force_ratio : (2, N)            largest |F| / force_max at every sample with the acceleration of
                                    the segment after it (row 0) and before it (row 1), measured
                                    by :func:`timing_check`
    rate_ratio : (N,)               largest |rate| / rate_max at every sample
    s_dot_max : (N,) 1/s            the top of toppra's controllable set at every sample: the
                                    largest s_dot from which the rest of the path can still be
                                    timed within the limits (time-optimal: every segment has a
                                    limit active at its start or end, or s_dot at its end is this)
    """

    times: np.ndarray
    s: np.ndarray
    s_dot: np.ndarray
    s_ddot: np.ndarray
    legs: np.ndarray
    rates: np.ndarray
    accels: np.ndarray
    forces: np.ndarray
    force_limits: np.ndarray
    rate_limits: np.ndarray
    force_ratio: np.ndarray
    rate_ratio: np.ndarray
    s_dot_max: np.ndarray

    @property
    def duration(self):
        """The total time (s)."""
        return float(self.times[-1])

    @property
    def ok(self):
        """True when every force and rate is within its limit (TIMING_LIMIT_TOL)."""
        from ...tolerances import TIMING_LIMIT_TOL
        return bool((self.force_ratio <= 1 + TIMING_LIMIT_TOL).all() and (self.rate_ratio <= 1 + TIMING_LIMIT_TOL).all())


def _toppra():
    try:
        import toppra
    except ImportError:
        from ...errors import MissingExtraError
        raise MissingExtraError(TOPPRA_REQUIREMENT, "dynamics") from None
    return toppra


def path_spline(legs):
    """(s (N,), q, q', q'' (N, n, dof)) of the cubic spline (not-a-knot) through legs (N >= 3, n, dof)
    at s_k = k / (N - 1): m, m and m per unit s."""
    from scipy.interpolate import CubicSpline

    N = legs.shape[0]
    s = np.linspace(0.0, 1.0, N)
    sp = CubicSpline(s, legs.reshape(N, -1), bc_type="not-a-knot")
    d = lambda k: sp(s, k).reshape(legs.shape)
    return s, legs, d(1), d(2)


def force_coefficients(arm, inertia, legs, poses, q1, q2, load=None):
    """(a, b, c), each (N, n, dof) N, of F = a s_ddot + b s_dot^2 + c along a path (module
    docstring): legs, poses (N, n, dof) at the samples, q1 = q', q2 = q'' (m per unit s)."""
    from ...dynamics import inverse_dynamics

    z = np.zeros_like(q1)
    r = inverse_dynamics(arm, np.stack([legs] * 3), np.stack([z, z, q1]), np.stack([z, q1, q2]), inertia,
                         load=load, poses=np.stack([poses] * 3)).leg_forces
    c = r[0]
    return r[1] - c, r[2] - c, c


def _limits(x, name, shape, where):
    if np.ndim(x) == 0:
        x = np.full(shape, x, float) if x is not None else np.full(shape, np.inf)
    lim = as_array(x, name, where, tail=shape, finite=False, positive=True)
    if lim.shape != shape or np.isnan(lim).any():
        raise ShrmError(f"{where}: {name} must be one number or shape {shape}, > 0, got shape {lim.shape}")
    return lim


def _constraints(toppra, a, b, c, q1, F_max, r_max):
    """toppra canonical linear constraints: |a u + b x + c| <= F_max (the interpolation scheme:
    at both ends of every segment) and 0 <= x <= min (r_max / |q'|)^2 (x = s_dot^2, u = s_ddot)."""
    from toppra.constraint import DiscretizationType, LinearConstraint
    from toppra.constraint.linear_constraint import canlinear_colloc_to_interpolate

    N, m = a.shape[0], a[0].size
    with np.errstate(divide="ignore"):
        x_hi = np.min((r_max.ravel() / np.abs(q1.reshape(N, m))) ** 2, -1)
    xbound = np.stack([np.zeros(N), np.minimum(x_hi, toppra.constants.INFTY)], -1)
    F = np.vstack([np.eye(m), -np.eye(m)])
    g = np.concatenate([F_max.ravel()] * 2)
    abc = [x.reshape(N, m) for x in (a, b, c)]

    class _Limits(LinearConstraint):
        def __init__(self, forces):
            super().__init__()
            self.identical, self.forces = True, forces
            if forces:
                self.set_discretization_type(DiscretizationType.Interpolation)

        def get_dof(self):
            return m

        def compute_constraint_params(self, path, gridpoints, *args, **kwargs):
            if not self.forces:  # toppra takes a bound on x only from a constraint without rows
                return None, None, None, None, None, None, xbound
            return canlinear_colloc_to_interpolate(*abc, F, g, None, None, gridpoints, identical=True)

    return [_Limits(True)] + ([_Limits(False)] if np.isfinite(x_hi).any() else [])


def _check_inputs(arm, legs, poses, force_max, rate_max, where):
    legs = arm.check_array(legs, "legs", where, positive=True)
    poses = arm.check_array(poses, "poses", where)
    if legs.ndim != 3 or legs.shape != poses.shape or legs.shape[0] < 3:
        raise ShrmError(f"{where}: legs and poses must have one shape (N, {arm.n}, {arm.dof}), N >= 3 (from rest to rest), "
                        f"got {legs.shape} and {poses.shape}")
    if force_max is None:
        raise ShrmError(f"{where}: force_max (N, > 0) is needed")
    F_max = _limits(force_max, "force_max", legs.shape[1:], where)
    r_max = _limits(arm.rate_limits if rate_max is None else rate_max, "rate_max", legs.shape[1:], where)
    return legs, poses, F_max, r_max


def _static_check(c, F_max, where):
    """A ShrmError when the forces at rest (gravity and load) already exceed a limit."""
    ratio = np.abs(c) / F_max
    if (ratio > 1).any():
        k, i, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
        raise ShrmError(f"{where}: at rest the leg forces exceed force_max at sample {k} (module {i + 1}, "
                        f"r{j + 1}: {float(c[k, i, j]):.6g} N, limit {float(F_max[i, j]):.6g} N): no timing holds them")


def optimal_timing(arm, legs, poses, inertia, force_max, *, rate_max=None, load=None):
    """The fastest timing of a leg path under leg force and rate limits (module docstring).

    Parameters
    ----------
    arm : Arm
    legs, poses : array-like, shape (N, n, dof)
        The path's legs (m) and module poses (m, rad) at its N >= 3 samples (an ArmPath's).
    inertia : shrm.dynamics.ArmInertia
        The inertia model (kg, kg m^2, gravity m/s^2).
    force_max : float or array-like (n, dof)
        |leg force| limits (N, > 0; +inf: unlimited).
    rate_max : float or array-like (n, dof), optional
        |leg rate| limits (m/s, > 0); None: the arm's ``rate_limits`` (unlimited without).
    load : array-like (6,), optional
        The end wrench [F (N); T (N m)] at o_n in m_10 (a config's ``[load]``).

    Returns
    -------
    OptimalTiming
    """
    where = "optimal_timing"
    legs, poses, F_max, r_max = _check_inputs(arm, legs, poses, force_max, rate_max, where)
    toppra = _toppra()
    s, q, q1, q2 = path_spline(legs)
    if not np.abs(q1).max() > 0:
        raise ShrmError(f"{where}: the legs do not move along the path: there is nothing to time")
    a, b, c = force_coefficients(arm, inertia, legs, poses, q1, q2, load)
    _static_check(c, F_max, where)
    path = toppra.SplineInterpolator(s, legs.reshape(len(s), -1))
    algo = toppra.algorithm.TOPPRA(_constraints(toppra, a, b, c, q1, F_max, r_max), path, gridpoints=s,
                                   solver_wrapper="seidel")
    sdd, sd, _, K = algo.compute_parameterization(0.0, 0.0, return_data=True)
    if sd is None:
        raise ShrmError(f"{where}: no timing keeps every leg within its limits (toppra: the path is not controllable)")
    sd = np.maximum(np.asarray(sd, float), 0.0)
    with np.errstate(divide="ignore"):
        times = np.concatenate([[0.0], np.cumsum(2 * np.diff(s) / (sd[:-1] + sd[1:]))])
    if not np.isfinite(times).all():
        k = int(np.flatnonzero(~np.isfinite(times))[0])
        raise ShrmError(f"{where}: the fastest timing stops at sample {k - 1} (the limits allow no motion there)")
    u = np.append(np.asarray(sdd, float)[: len(s) - 1], sdd[len(s) - 2])
    rates = q1 * sd[:, None, None]
    accels = q1 * u[:, None, None] + q2 * (sd ** 2)[:, None, None]
    F, f_ratio, r_ratio = timing_check(arm, inertia, poses, s, sd, u, q, q1, q2, F_max, r_max, load)
    return OptimalTiming(times=times, s=s, s_dot=sd, s_ddot=u, legs=legs, rates=rates, accels=accels, forces=F,
                         force_limits=F_max, rate_limits=r_max, force_ratio=f_ratio, rate_ratio=r_ratio,
                         s_dot_max=np.sqrt(np.maximum(K[:, 1], 0.0)))


def timing_check(arm, inertia, poses, s, sd, u, q, q1, q2, F_max, r_max, load=None):
    """(forces (N, n, dof) with u[k], largest |F| / F_max (2, N) with u[k] and u[k - 1],
    |rate| / r_max (N,)): one inverse_dynamics call at the timed states (rates q' s_dot,
    accelerations q' u + q'' s_dot^2 with the segment after (u[k]) and before (u[k - 1]))."""
    from ...dynamics import inverse_dynamics

    x = (sd ** 2)[:, None, None]
    before = np.concatenate([u[:1], u[:-1]])
    rates = q1 * sd[:, None, None]
    acc = np.stack([q1 * u[:, None, None] + q2 * x, q1 * before[:, None, None] + q2 * x])
    F = inverse_dynamics(arm, np.stack([q] * 2), np.stack([rates] * 2), acc, inertia, load=load,
                         poses=np.stack([poses] * 2)).leg_forces
    f_ratio = (np.abs(F) / F_max).max((-1, -2))
    r_ratio = (np.abs(rates) / r_max).max((-1, -2))
    return F[0], f_ratio, r_ratio
