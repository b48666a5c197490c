"""Argument checks of the 6-UPS hexapod: its joints (a design the type can model) and legs
(the shared checks: :mod:`shrm.argcheck`)."""
import numpy as np

from ...argcheck import as_array, batch_shape
from ...errors import ShrmError
from .tolerances import HEXAPOD_ARCHITECTURE_SIGMA_MIN, HEXAPOD_COLLINEAR_REL, HEXAPOD_JOINT_GAP_REL, HEXAPOD_LENGTH_MAX
from .geometry import joint_radius

#: the poses of :func:`check_architecture`, (x, y, z) in units of the module's size and the
#: rotation vector (rad): fixed, away from any symmetry of the common designs
PROBE_POSES = np.array([[0.11, -0.07, 1.3, 0.31, -0.17, 0.23], [-0.23, 0.13, 0.9, -0.12, 0.41, -0.37],
                        [0.05, 0.19, 1.7, 0.53, 0.29, 0.61]])


def check_joints(joints, name, where):
    """``joints`` (6, 3) or (k, 6, 3) (m) as a float array, or a ShrmError naming ``where`` and
    ``name``: finite, no two joints one point (HEXAPOD_JOINT_GAP_REL of their circumradius), not
    all on one line (HEXAPOD_COLLINEAR_REL)."""
    c = as_array(joints, name, where, tail=(6, 3))
    if c.ndim > 3:
        raise ShrmError(f"{where}: {name} must have shape (6, 3), or (k, 6, 3) for k modules, got {c.shape}")
    if c.size and not np.abs(c).max() <= HEXAPOD_LENGTH_MAX:
        raise ShrmError(f"{where}: {name} joint coordinates must be at most {HEXAPOD_LENGTH_MAX:.3g} m in size, "
                        f"got {np.abs(c).max():.6g} m")
    rad = joint_radius(c)
    gap = np.linalg.norm(c[..., :, None, :] - c[..., None, :, :], axis=-1) + np.diag(np.full(6, np.inf))
    if not np.all(rad > 0) or np.any(gap.min((-1, -2)) <= HEXAPOD_JOINT_GAP_REL * rad):
        i, j = np.unravel_index(int(np.argmin(gap.reshape(-1, 36).min(0))), (6, 6)) if np.all(rad > 0) else (0, 1)
        raise ShrmError(f"{where}: {name} joints {i + 1} and {j + 1} coincide (a hexapod needs six distinct "
                        "joints on its base and on its platform)")
    s = np.linalg.svd(c - c.mean(-2, keepdims=True), compute_uv=False)
    if np.any(s[..., 1] <= HEXAPOD_COLLINEAR_REL * rad):
        raise ShrmError(f"{where}: the {name} joints lie on one line (the hexapod would be singular at every pose)")
    return c


def check_architecture(module, where):
    """A ShrmError naming ``where`` when the hexapod ``module`` (one module) is architecturally
    singular: its leg Jacobian's sigma_min (scaled, :meth:`Hexapod.sigma_min`) below
    HEXAPOD_ARCHITECTURE_SIGMA_MIN at every one of the fixed :data:`PROBE_POSES` (the
    platform over the base, lengths times the module's size).  det J is a polynomial in the
    pose, so a design singular at three generic poses is singular at all but a thin set of
    poses; this finds e.g. planar base and platform related by an affine map (equal or scaled
    hexagons joined joint to joint), a platform that is a translate or scaled copy of the
    base.  It costs three 6 x 6 singular values."""
    x = PROBE_POSES * np.r_[np.full(3, float(module.size)), np.ones(3)]
    s = np.asarray(module.sigma_min(x), float)
    if not np.any(s >= HEXAPOD_ARCHITECTURE_SIGMA_MIN):
        raise ShrmError(f"{where}: the hexapod is architecturally singular: its legs' Jacobian is singular at every "
                        f"pose (sigma_min {float(np.nanmax(s)):.3g} at three test poses; e.g. planar base and "
                        "platform related by an affine map); change the joints")


def check_legs(base, legs, where):
    """Legs (..., 6) (m), positive and finite, broadcasting with the joints' batch (k,) or ()."""
    legs = as_array(legs, "legs", where, tail=(6,), positive=True)
    batch_shape(where, joints=np.shape(base)[:-2], legs=legs.shape[:-1])
    return legs
