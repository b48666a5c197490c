"""Drawing geometry: the arm's (:class:`shrm.arm.geometry.ArmGeometry`) and single modules'.

Frames and units: :mod:`shrm.conventions`.  Legs 1 and 3 (A_1-B_1, A_3-B_3) are UPS, leg 2
(A_2-B_2) is RPS, the passive PS leg runs O_i-o_i.  Everything broadcasts over leading batch
axes (``...``), e.g. the frames of an animation.
"""
import numpy as np

from ..arm.geometry import ArmGeometry
from ..modules.ups_ps_rps.ik import module_points

#: leg index j (0-based) -> joint type; the PS leg is drawn separately (O_i -> o_i)
LEG_TYPES = ("UPS", "RPS", "UPS")


def module_geometry(L, l, poses):
    """Geometry of single modules in their own base frame m_i0 (for the assembly-mode figure).

    Parameters
    ----------
    L, l : array-like, shape (...,)   circumradii (m)
    poses : array-like, shape (..., 3)  (Z [m], beta [rad], lambda [rad])

    Returns
    -------
    ArmGeometry
        With n = 1 (arrays (..., 1, ...)), base frame = identity.
    """
    A, B, o, R = module_points(L, l, poses)
    shape = o.shape[:-1]
    T0 = np.broadcast_to(np.eye(4), shape + (4, 4)).copy()
    T1 = T0.copy()
    T1[..., :3, :3] = R
    T1[..., :3, 3] = o
    return ArmGeometry(base_joints=A[..., None, :, :], platform_joints=B[..., None, :, :],
                       base_centers=np.zeros(shape + (1, 3)), platform_centers=o[..., None, :],
                       base2world=T0[..., None, :, :], platform2world=T1[..., None, :, :])
