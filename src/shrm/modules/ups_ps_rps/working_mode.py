"""The working mode of a 2-UPS/PS+RPS module: continuation from home, nearest a hint, or by index.

The default follows each module from its home pose (all legs at their mean length r_bar,
beta = lambda = 0, Z = sqrt(r_bar**2 - (L - l)**2)) along the straight segment in leg space
to the requested lengths, by the predictor-corrector of :mod:`shrm.numerics.continuation`,
and stops with an error when the path meets a singularity of the 3x3 leg Jacobian (the
branch is then ambiguous).  :func:`follow_leg_path` is that continuation for 2-UPS/PS+RPS
modules on any straight leg path (the viewer's leg path uses it too).
"""
from dataclasses import replace

import numpy as np

from ...engine import resolve
from ...errors import ShrmError
from ...numerics.angles import angle_gap
from ...numerics.continuation import continuation as _continuation
from ...tolerances import (CONTINUATION_CORRECTOR_ITER, CONTINUATION_MAX_HALVINGS_DEFAULT,
                          CONTINUATION_SING_TOL_DEFAULT, CONTINUATION_STEPS_DEFAULT, MODE_MATCH_TOL_DEFAULT,
                          RESIDUAL_TOL_DEFAULT, SIZE_RATIO_MAX)
from ._engine import kernels
from .ik import leg_jacobian
from .polish import newton_polish
from .pose import _pose_distance
from .scale import scale_poses, scaled, size_exponents, unit_tolerance
from .tolerances import RESIDUAL_ROUNDING_ULPS
from .singularity import leg_sigma_min

#: what the continuation's error asks for when the path from the home pose meets a singularity
CHOOSE_MODE_ADVICE = "choose the mode with 'mode' or 'pose_hint'"


def home_pose(L, l, legs, where="module", unit=None):
    """Home pose of each module: all legs at their mean length r_bar.

    Parameters
    ----------
    L, l : array-like, shape (...,)   circumradii (m)
    legs : array-like, shape (..., 3) leg lengths (m); only their mean r_bar enters
    where : str or sequence of str    module names for the error message (one per module)
    unit : array-like, optional       the modules' unit of length (m) when L, l, legs are
                                      given in it (the message then states metres)

    Returns
    -------
    pose : ndarray, shape (..., 3)    (sqrt(r_bar**2 - (L - l)**2) [m], 0, 0)
    legs : ndarray, shape (..., 3)    (r_bar, r_bar, r_bar) (m)

    Raises
    ------
    ShrmError
        Where r_bar <= |L - l| (no home pose).
    """
    legs = np.asarray(legs, dtype=float)
    L, l, rbar = np.broadcast_arrays(np.asarray(L, dtype=float), np.asarray(l, dtype=float), legs.mean(-1))
    gap = np.abs(L - l)
    if np.any(rbar <= gap):
        i = int(np.flatnonzero(rbar <= gap)[0])
        name = where if isinstance(where, str) else list(where)[i]
        u = 1.0 if unit is None else float(np.broadcast_to(unit, rbar.shape).flat[i])
        raise ShrmError(f"{name}: home pose does not exist: mean leg length {rbar.flat[i] * u} m <= "
                        f"|L - l| = {gap.flat[i] * u} m, so the working mode cannot be followed from it; "
                        f"{CHOOSE_MODE_ADVICE}")
    Z = np.sqrt(rbar**2 - (L - l) ** 2)
    pose = np.stack([Z, np.zeros_like(Z), np.zeros_like(Z)], -1)
    return pose, np.broadcast_to(rbar[..., None], pose.shape).copy()


def leg_residual_bound(tol, r0, r1):
    """The continuation's leg residual bound (m,) (m) of modules moving from legs r0 to r1 (m, 3):
    ``tol``, raised to the legs' rounding level RESIDUAL_ROUNDING_ULPS eps r (r the longest leg of
    either end) where that is larger (legs from about 7e3 m on in the module's units: a leg of
    1e6 m rounds at 1.2e-10 m, so no corrector met 1e-10 m and the path "met a singularity").
    Below that level ``tol`` itself, to the bit; the compiled check
    (:func:`._kernels.continuation.home_continuation`) takes the same bound."""
    r = np.maximum(np.asarray(r0, float).max(-1), np.asarray(r1, float).max(-1))
    return np.maximum(np.asarray(tol, float), RESIDUAL_ROUNDING_ULPS * np.finfo(float).eps * r)


def follow_leg_path(L, l, start, r0, r1, *, grid=None, n_steps=CONTINUATION_STEPS_DEFAULT,
                    tol=RESIDUAL_TOL_DEFAULT, sing_tol=CONTINUATION_SING_TOL_DEFAULT,
                    max_halvings=CONTINUATION_MAX_HALVINGS_DEFAULT, where=None, origin="the home pose",
                    advice=CHOOSE_MODE_ADVICE, engine=None, on_failure="raise"):
    """Poses of m modules along the straight leg paths r0 + s (r1 - r0), s = 0 .. 1.

    :func:`shrm.numerics.continuation.continuation` with this module type's functions: the
    leg Jacobian as predictor, Newton on the leg equations (CONTINUATION_CORRECTOR_ITER
    iterations: the compiled tracking kernel of
    :func:`~shrm.modules.ups_ps_rps.track.module_fk_track` with the compiled engine,
    :func:`~shrm.modules.ups_ps_rps.polish.newton_polish` with numpy) as corrector, sigma_min
    and det of the scaled leg Jacobian
    (:func:`~shrm.modules.ups_ps_rps.singularity.leg_sigma_min`), the pose distance |dZ|/L
    and wrapped angles.  With the compiled engine the leg Jacobian is the compiled
    ``leg_jacobians`` (the same operations) and sigma_min and det come from ``leg_regularity``
    (the tracking kernel's sigma_min: the SVD's to rounding where the two smallest singular
    values are apart, to about 1e-8 relative where they coincide, as at the home pose).

    Parameters
    ----------
    L, l : array-like, shape (m,)       circumradii (m)
    start : array-like, shape (m, 3)    poses (Z [m], beta [rad], lambda [rad]) at the legs r0
    r0, r1 : array-like, shape (m, 3)   leg lengths (m) at s = 0 and s = 1
    grid, n_steps, tol, sing_tol, max_halvings, where, origin, advice, on_failure
        As in :func:`shrm.numerics.continuation.continuation`.
    engine : {None, "auto", "numba", "numpy"}
        The corrector's engine (:mod:`shrm.engine`).

    Returns
    -------
    ContinuationResult
        With ``failed`` (m,) bool when on_failure="flag".
    """
    L, l = np.asarray(L, dtype=float), np.asarray(l, dtype=float)
    tol = leg_residual_bound(tol, r0, r1)
    kern = kernels(resolve(engine))
    if kern is None:
        def corrector(k, legs, x):
            return newton_polish(L[k], l[k], legs, x, max_iter=CONTINUATION_CORRECTOR_ITER)

        def regularity(k, x):
            return leg_sigma_min(L[k], l[k], x, with_det=True)

        def jacobian(k, x):
            return leg_jacobian(L[k], l[k], x)
    else:
        def corrector(k, legs, x):
            n = len(k)
            poses, conv, res, smin = np.empty((n, 3)), np.empty(n, bool), np.empty(n), np.empty(n)
            kern.fk_track(L[k], l[k], np.ascontiguousarray(legs, dtype=float), np.ascontiguousarray(x, dtype=float),
                          np.inf, CONTINUATION_CORRECTOR_ITER, np.inf, 0.0, poses, conv, res, smin)
            return poses, res

        def regularity(k, x):
            sigma, det = np.empty(len(k)), np.empty(len(k))
            kern.leg_regularity(L[k], l[k], np.ascontiguousarray(x, dtype=float), sigma, det, np.empty((len(k), 4)))
            return sigma, det

        def jacobian(k, x):
            J = np.empty((len(k), 3, 3))
            kern.leg_jacobians(L[k], l[k], np.ascontiguousarray(x, dtype=float), J)
            return J
    return _continuation(
        start, r0, r1, grid=grid, n_steps=n_steps, tol=tol, sing_tol=sing_tol, max_halvings=max_halvings,
        where=where, origin=origin, advice=advice, on_failure=on_failure,
        jacobian=jacobian,
        corrector=corrector,
        regularity=regularity,
        distance=lambda k, a, b: _pose_distance(a, b, L[k]))


def continuation(L, l, legs, *, n_steps=CONTINUATION_STEPS_DEFAULT, tol=None,
                 sing_tol=CONTINUATION_SING_TOL_DEFAULT, max_halvings=CONTINUATION_MAX_HALVINGS_DEFAULT,
                 where=None, engine=None, on_failure="raise"):
    """Track each module's home pose to ``legs`` along the straight leg-space segment.

    Parameters
    ----------
    L, l : array-like, shape (...,)     circumradii (m)
    legs : array-like, shape (..., 3)   leg lengths (m) to reach
    n_steps : int       initial number of equal steps (halved locally when Newton struggles)
    tol : float or None leg residual bound (m) of every step; None: RESIDUAL_TOL_DEFAULT in
                        the module's own units (as module_fk_all; modules with L outside
                        [0.25, 2] m are followed as their copies scaled by a power of two)
    sing_tol : float    smallest singular value (lengths over L) below which the path is
                        declared to meet a singularity; a sign change of det J also counts
    max_halvings : int  step halvings allowed in a row
    where : str or sequence of str, optional
        Module names for the error messages (one per module, or one for all; default
        "module" for one module, "module 1", ... for a batch).
    engine : {None, "auto", "numba", "numpy"}
        The corrector's engine (:func:`follow_leg_path`).
    on_failure : {"raise", "flag"}
        "raise": a SingularityError for a path that meets a singularity (below); "flag":
        such modules get NaN poses and True in ``info["failed"]``, the others the same bits.
        A module without a home pose raises ShrmError either way.

    Returns
    -------
    pose : ndarray, shape (..., 3)
    info : dict with ``sigma_min`` (smallest value met along the path) and ``steps``;
           a float and an int for one module, arrays of shape (...) for a batch; with
           on_failure="flag" also ``failed`` (a bool, or a bool array of shape (...))

    Raises
    ------
    SingularityError
        With on_failure="raise", when the path meets a singularity (the first such module in
        C order), naming it.
    """
    L, l, legs = np.asarray(L, dtype=float), np.asarray(l, dtype=float), np.asarray(legs, dtype=float)
    shape = np.broadcast_shapes(L.shape, l.shape, legs.shape[:-1])
    m = int(np.prod(shape, dtype=int))
    L, l = np.broadcast_to(L, shape).reshape(m), np.broadcast_to(l, shape).reshape(m)
    legs = np.broadcast_to(legs, shape + (3,)).reshape(m, 3)
    if where is None:
        where = "module" if shape == () else [f"module {k + 1}" for k in range(m)]
    names = [where] * m if isinstance(where, str) else list(where)
    k = size_exponents(L)
    if k is None:
        tol_u = RESIDUAL_TOL_DEFAULT if tol is None else tol
    else:  # in the modules' own units (shrm.modules.ups_ps_rps.scale); the path is the same
        L, l, legs = scaled(L, -k), scaled(l, -k), scaled(legs, -k)
        tol_u = unit_tolerance(tol, RESIDUAL_TOL_DEFAULT, k)
    x0, r0 = home_pose(L, l, legs, where=names, unit=None if k is None else np.ldexp(1.0, k))
    res = follow_leg_path(L, l, x0, r0, legs, n_steps=n_steps, tol=tol_u, sing_tol=sing_tol,
                          max_halvings=max_halvings, where=names, engine=engine, on_failure=on_failure)
    if k is not None:
        res = replace(res, poses=scale_poses(res.poses, k))
    if shape == ():
        info = {"sigma_min": float(res.sigma_min[0]), "steps": int(res.steps[0])}
        if res.failed is not None:
            info["failed"] = bool(res.failed[0])
        return res.poses[0], info
    info = {"sigma_min": res.sigma_min.reshape(shape), "steps": res.steps.reshape(shape)}
    if res.failed is not None:
        info["failed"] = res.failed.reshape(shape)
    return res.poses.reshape(shape + (3,)), info


def choose_mode(modes, L, *, how="continuation", pose=None, index=None, match_tol=MODE_MATCH_TOL_DEFAULT,
                where="module"):
    """Pick the working mode among ``modes`` (m, 3) sorted by Z.

    how = "continuation": ``pose`` is the continued pose, matched to the nearest mode.
    how = "pose_hint": the mode nearest ``pose`` (distance: |dZ|/L and wrapped angles).
    how = "index": ``modes[index]`` (0-based, in the sorted order of ``assembly_modes``).
    Returns (index, mode).
    """
    if how == "index":
        if not 0 <= index < len(modes):
            raise ShrmError(f"{where}: mode index {index} out of range (0..{len(modes) - 1} real modes)")
        return index, modes[index]
    pose = np.asarray(pose, float)
    if how == "pose_hint" and not abs(pose[0]) <= SIZE_RATIO_MAX * L:
        raise ShrmError(f"{where}: pose_hint Z = {pose[0]:.6g} m is out of proportion with L = {L:.6g} m "
                        f"(|Z| must be at most {SIZE_RATIO_MAX:g} L); give a pose near the wanted mode, or "
                        "choose it with 'mode'")
    d = _pose_distance(modes, pose[None, :], L)
    # nearest in the max-distance; ties (equally far in the worst coordinate) go to the nearest
    # in the sum of the three distances, then to the lower index
    dz = np.abs(modes[:, 0] - pose[0]) / L
    total = dz + angle_gap(modes[:, 1] - pose[1]) + angle_gap(modes[:, 2] - pose[2])
    k = int(np.lexsort((total, d))[0])
    if how == "continuation" and d[k] > match_tol:
        raise ShrmError(f"{where}: continued pose {np.asarray(pose).tolist()} matches no assembly mode "
                        f"(nearest at distance {d[k]:.3g})")
    return k, modes[k]
