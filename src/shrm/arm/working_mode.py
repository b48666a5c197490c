"""Which assembly mode a module is in: continuation from home, nearest a hint, or by index.

The default follows the arm from its home pose (all legs at their mean length r_bar,
beta = lambda = 0, Z = sqrt(r_bar**2 - (L - l)**2)) along the straight segment in leg space
to the requested lengths, by predictor-corrector Newton, and stops with an error when the
path meets a singularity of the 3x3 leg Jacobian (the branch is then ambiguous).
"""
import numpy as np

from ..errors import ShrmError, SingularityError
from ..modules.ups_ps_rps.ik import leg_jacobian
from ..modules.ups_ps_rps.polish import newton_polish
from ..modules.ups_ps_rps.pose import _pose_distance


def home_pose(L, l, legs):
    """Home pose (Z, 0, 0) for the mean leg length; raises if r_bar <= |L - l|."""
    rbar = float(np.mean(legs))
    if rbar <= abs(L - l):
        raise ShrmError(f"home pose does not exist: mean leg length {rbar} m <= |L - l| = {abs(L - l)} m")
    return np.array([np.sqrt(rbar**2 - (L - l) ** 2), 0.0, 0.0]), np.full(3, rbar)


def _sigma_min(L, l, pose):
    J = leg_jacobian(L, l, pose) * np.array([1.0, 1 / L, 1 / L])
    return np.linalg.svd(J, compute_uv=False)[-1], np.linalg.det(J)


def continuation(L, l, legs, *, n_steps=64, tol=1e-10, sing_tol=1e-6, max_halvings=20, where="module"):
    """Track the home pose to ``legs`` along the straight leg-space segment.

    Parameters
    ----------
    n_steps : int       initial number of equal steps (halved locally when Newton struggles)
    sing_tol : float    smallest singular value (lengths over L) below which the path is
                        declared to meet a singularity; a sign change of det J also counts

    Returns
    -------
    pose : ndarray (3,)
    info : dict with ``sigma_min`` (smallest value met along the path) and ``steps``
    """
    legs = np.asarray(legs, float)
    x, r0 = home_pose(L, l, legs)
    smin0, det0 = _sigma_min(L, l, x)
    s, ds = 0.0, 1.0 / n_steps
    smin_path, steps = smin0, 0
    halvings = 0
    while s < 1.0 - 1e-15:
        ds = min(ds, 1.0 - s)
        r_new = r0 + (s + ds) * (legs - r0)
        # predictor: x + J^-1 dr
        J = leg_jacobian(L, l, x)
        try:
            pred = x + np.linalg.solve(J, r_new - (r0 + s * (legs - r0)))
        except np.linalg.LinAlgError:
            pred = x
        xn, res = newton_polish(np.array(L), np.array(l), r_new, pred, max_iter=12)
        ok = res <= max(tol, 1e-12) and _pose_distance(xn, x, L) < 0.25
        smin, det = _sigma_min(L, l, xn) if ok else (0.0, 0.0)
        if ok and (smin < sing_tol or np.sign(det) != np.sign(det0)):
            ok = False
        if not ok:
            halvings += 1
            if halvings > max_halvings or ds < 1e-9:
                s_here, _ = _sigma_min(L, l, x)
                raise SingularityError(
                    f"{where}: the path from the home pose to legs {legs.tolist()} m meets a singularity "
                    f"at {100 * s:.4g}% of the way (smallest singular value of the leg Jacobian "
                    f"{s_here:.2g}); choose the mode with 'mode' or 'pose_hint'",
                    fraction=s, sigma_min=float(s_here))
            ds *= 0.5
            continue
        x, s = xn, s + ds
        smin_path = min(smin_path, smin)
        steps += 1
        halvings = 0
        ds = min(2 * ds, 1.0 / n_steps)
    return x, {"sigma_min": float(smin_path), "steps": steps}


def choose_mode(modes, L, *, how="continuation", pose=None, index=None, match_tol=1e-6, where="module"):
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
    d = _pose_distance(modes, np.asarray(pose, float)[None, :], L)
    k = int(np.argmin(d))
    if how == "continuation" and d[k] > match_tol:
        raise ShrmError(f"{where}: continued pose {np.asarray(pose).tolist()} matches no assembly mode "
                        f"(nearest at distance {d[k]:.3g})")
    return k, modes[k]
