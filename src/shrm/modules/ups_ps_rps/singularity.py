"""Distance of a module pose from a singularity: sigma_min of the scaled 3x3 leg Jacobian.

The leg Jacobian d r / d(Z, beta, lambda) (:func:`.ik.leg_jacobian`) has columns of mixed units
(m/m, m/rad, m/rad).  Scaled by (1, 1/L, 1/L) it is d(r/L) / d(Z/L, beta, lambda): a pure
number, the same for a module and a copy of it scaled in size.  Its smallest singular value
sigma_min is 0 where two forward-kinematics branches meet (the mode is ambiguous) and of
order 1 far from them.  The tracking call (:func:`.track.module_fk_track`), the working-mode
continuation (:mod:`.working_mode`) and the report (:mod:`shrm.io.report`) use this
one definition; the compiled tracking kernel computes the same quantity
(``shrm.numerics._kernels.linalg._sigma_min3``).
"""
import numpy as np

from .ik import leg_jacobian


def leg_sigma_min(L, l, poses, *, with_det=False):
    """Smallest singular value of the leg Jacobian scaled by (1, 1/L, 1/L).

    Parameters
    ----------
    L, l : array-like, shape (...,)
        Base and platform circumradii (m).
    poses : array-like, shape (..., 3)
        Module poses (Z [m], beta [rad], lambda [rad]).
    with_det : bool
        Also return the determinant of the scaled Jacobian (its sign tells the branch side of
        the singularity surface).

    Returns
    -------
    sigma_min : ndarray, shape (...)
        Pure number (lengths over L); NaN where the Jacobian is not finite (a NaN pose, or a
        leg of length 0).
    det : ndarray, shape (...)
        Only with ``with_det``: det of the scaled Jacobian (pure number); NaN where it is not finite.
    """
    poses = np.asarray(poses, dtype=float)
    L = np.broadcast_to(np.asarray(L, dtype=float), poses.shape[:-1])
    J = leg_jacobian(L, l, poses)
    J = J * np.stack([np.ones_like(L), 1 / L, 1 / L], -1)[..., None, :]
    fin = np.all(np.isfinite(J), axis=(-1, -2))
    smin = np.full(fin.shape, np.nan)
    if np.any(fin):
        smin[fin] = np.linalg.svd(J[fin], compute_uv=False)[..., -1]
    if not with_det:
        return smin
    det = np.full(fin.shape, np.nan)
    if np.any(fin):
        det[fin] = np.linalg.det(J[fin])
    return smin, det
