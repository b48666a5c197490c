"""Clearance between two poses of the arm, not only at them (docs/redundancy.md, "Paths with a scene").

The motion between two samples is taken as every module frame (base m_i0 and platform m_i1, in
m_10) moving its origin at a constant velocity and turning at a constant rate about one axis
(the frame's slerp) from the first sample's to the second's.  A point fixed in a frame at
offset p (m, in that frame) then moves, by s in [0, 1], at most s (|d o| + theta |p|) from where
it was at the first sample and (1 - s) (|d o| + theta |p|) from where it will be at the second
(|R(s) - R(0)| p <= s theta |p|, theta the frame's turn, rad).  A leg's capsule (its points are
affine in its two joint centres) and a platform's disc therefore stay within a Hausdorff
distance of s m of their first position, m the primitive's bound (:func:`primitive_motion`).

Every signed clearance is 1-Lipschitz in the Hausdorff distance of each set, so a pair's
clearance at s is at least max(c0 - s M, c1 - (1 - s) M), M the sum of its two moving parts'
bounds (one for an obstacle), and over the whole interval at least

    min(c0, c1, (c0 + c1 - M) / 2)                                   (:func:`interval_bound`)

with c0, c1 the pair's clearances (lower bounds) at the two samples.  A pair's lower bound is
taken pair by pair, so a leg far from every obstacle may move far.
"""
import numpy as np

from ..errors import ShrmError


def frame_motion(T0, T1):
    """Origin move |o1 - o0| (...,) (m) and turn theta (...,) (rad, in [0, pi]) of frames
    T0 -> T1 (..., 4, 4) (any frame -> m_10, translation in m)."""
    T0, T1 = np.asarray(T0, float), np.asarray(T1, float)
    move = np.linalg.norm(T1[..., :3, 3] - T0[..., :3, 3], axis=-1)
    rel = np.swapaxes(T0[..., :3, :3], -1, -2) @ T1[..., :3, :3]
    cos = 0.5 * (np.trace(rel, axis1=-2, axis2=-1) - 1.0)
    return move, np.arccos(np.clip(cos, -1.0, 1.0))


def primitive_motion(body, frames0, frames1):
    """The bound m (P,) (m) of how far each body primitive moves between two poses: the leg
    capsules (:meth:`~shrm.scene.body.ArmBody.segments` order), then the discs of the modules
    whose ``platform_radius`` > 0 (the order of :attr:`shrm.scene.Clearance.first`).

    Parameters
    ----------
    body : ArmBody
    frames0, frames1 : ArmFrames
        The arm's frames at the two poses (one pose each: base2world, platform2world (n, 4, 4)).

    Returns
    -------
    ndarray, shape (P,)
    """
    A, B, k = body._legs
    mb, tb = frame_motion(frames0.base2world, frames1.base2world)          # (n,)
    mp, tp = frame_motion(frames0.platform2world, frames1.platform2world)
    leg = np.maximum(mb[k] + tb[k] * np.linalg.norm(A, axis=-1), mp[k] + tp[k] * np.linalg.norm(B, axis=-1))
    d = np.flatnonzero(body.platform_radius > 0)
    return np.concatenate([leg, mp[d] + tp[d] * body.platform_radius[d]])


def pair_motion(clear, motion):
    """The bound M (P,) (m) of each pair of a :class:`~shrm.scene.Clearance`: its primitive's
    motion, plus the other primitive's for a pair of the body with itself (an obstacle stays)."""
    M = motion[clear.first].copy()
    own = ~clear.with_obstacle
    M[own] += motion[clear.second[own]]
    return M


def interval_bound(clear0, clear1, motion):
    """The certified lower bound (m) of the clearance over the motion between two poses, and
    the label of the pair that sets it (module docstring).

    Parameters
    ----------
    clear0, clear1 : Clearance
        Every pair's clearance at the two poses (:func:`shrm.scene.clearances` of one body and
        scene, so the same pairs in the same order).
    motion : ndarray, shape (P_primitives,)
        :func:`primitive_motion` between the two poses (m).

    Returns
    -------
    (float, str)
        +inf and '' without pairs.
    """
    if clear0.distance.shape != clear1.distance.shape or clear0.labels != clear1.labels:
        raise ShrmError("interval_bound: the two clearances must list the same pairs (one body and scene)")
    if not clear0.distance.size:
        return np.inf, ""
    c0, c1 = clear0.distance, clear1.distance
    lb = np.minimum(np.minimum(c0, c1), 0.5 * (c0 + c1 - pair_motion(clear0, motion)))
    k = int(np.argmin(lb))
    return float(lb[k]), clear0.labels[k]
