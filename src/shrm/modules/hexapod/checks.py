"""Argument checks of the 6-UPS hexapod: its joints (a design the type can model) and legs
(the shared checks: :mod:`shrm.argcheck`)."""
import numpy as np

from ...argcheck import as_array, batch_shape
from ...errors import ShrmError
from .tolerances import HEXAPOD_COLLINEAR_REL, HEXAPOD_JOINT_GAP_REL
from .geometry import joint_radius


def check_joints(joints, name, where):
    """``joints`` (6, 3) or (k, 6, 3) (m) as a float array, or a ShrmError naming ``where`` and
    ``name``: finite, no two joints one point (HEXAPOD_JOINT_GAP_REL of their circumradius), not
    all on one line (HEXAPOD_COLLINEAR_REL)."""
    c = as_array(joints, name, where, tail=(6, 3))
    if c.ndim > 3:
        raise ShrmError(f"{where}: {name} must have shape (6, 3), or (k, 6, 3) for k modules, got {c.shape}")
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


def check_legs(base, legs, where):
    """Legs (..., 6) (m), positive and finite, broadcasting with the joints' batch (k,) or ()."""
    legs = as_array(legs, "legs", where, tail=(6,), positive=True)
    batch_shape(where, joints=np.shape(base)[:-2], legs=legs.shape[:-1])
    return legs
