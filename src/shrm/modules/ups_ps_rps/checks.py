"""Argument checks of the 2-UPS/PS+RPS functions: sizes L, l and three-coordinate poses and legs
(the shared checks: :mod:`shrm.argcheck`)."""
import numpy as np

from ...argcheck import as_arm_array, as_array, batch_shape


def check_sizes(L, l, where):
    """Base and platform circumradii L, l (m) as positive finite float arrays."""
    return as_array(L, "L", where, positive=True), as_array(l, "l", where, positive=True)


def check_module_poses(L, l, poses, where, *, arm=False):
    """Sizes L, l (positive, finite) and finite poses (..., 3), or (..., n, 3) with ``arm``,
    whose batch shapes broadcast; returns float arrays (L, l, poses), not broadcast."""
    from .scale import check_pose_proportions

    L, l = check_sizes(L, l, where)
    poses = as_arm_array(poses, "poses", where, 3) if arm else as_array(poses, "poses", where, tail=(3,))
    shape = batch_shape(where, L=L.shape, l=l.shape, poses=poses.shape[:-1])
    check_pose_proportions(np.broadcast_to(L, shape), np.broadcast_to(l, shape), np.broadcast_to(poses, shape + (3,)),
                           where, arm=arm)
    return L, l, poses


def check_module_input(L, l, legs, where="module"):
    """Validate sizes and leg lengths; return float arrays (L, l, legs) broadcast together."""
    L, l = check_sizes(L, l, where)
    legs = as_array(legs, "legs", where, tail=(3,), positive=True)
    shape = batch_shape(where, L=L.shape, l=l.shape, legs=legs.shape[:-1])
    return (np.broadcast_to(L, shape), np.broadcast_to(l, shape),
            np.broadcast_to(legs, shape + (3,)))
