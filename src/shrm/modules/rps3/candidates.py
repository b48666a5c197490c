"""From a real root t1 = tan(theta_1/2) to a starting pose: theta_2, theta_3 from the sides
|B_1 - B_2| and |B_3 - B_1| (each a line meeting the unit circle), the pair that best closes
the third side |B_2 - B_3|, the family (upright or twisted) and the pose (:mod:`.geometry`)."""
import numpy as np

from .geometry import joints_from_angles, pose_from_joints


def _side(L, l, rj, rk, cj, sj):
    """(a, b, d) of side E_jk = a cos theta_k + b sin theta_k + d at theta_j (cj, sj)."""
    return 3 * L * rk + rj * rk * cj, -2 * rj * rk * sj, 3 * L * L + rj * rj + rk * rk - 3 * l * l + 3 * L * rj * cj


def _circle(a, b, d):
    """The two angles theta (..., 2) with a cos theta + b sin theta + d = 0 (clipped: nearest
    points of the circle when the line misses it by rounding)."""
    phi = np.arctan2(b, a)
    with np.errstate(invalid="ignore", divide="ignore"):
        half = np.arccos(np.clip(-d / np.hypot(a, b), -1.0, 1.0))
    return np.stack([phi + half, phi - half], -1)


def side_value(L, l, rj, rk, tj, tk):
    """E_jk (m^2) at leg angles tj, tk (rad)."""
    a, b, d = _side(L, l, rj, rk, np.cos(tj), np.sin(tj))
    return a * np.cos(tk) + b * np.sin(tk) + d


def leg_angles_of_root(L, l, legs, t1, rank=0):
    """Leg angles theta (..., 3) (rad) of real roots t1 (...) of modules L, l (...), legs (..., 3):
    of the four pairs (theta_2, theta_3), the one closing the side E_23 best, or the ``rank``-th
    best (int or (...) array; for the second root of a close pair, whose mode may share theta_1
    with the first's, e.g. when two legs are equal)."""
    r1, r2, r3 = legs[..., 0], legs[..., 1], legs[..., 2]
    th1 = 2.0 * np.arctan(t1)
    c1, s1 = np.cos(th1), np.sin(th1)
    th2 = _circle(*_side(L, l, r1, r2, c1, s1))
    th3 = _circle(*_side(L, l, r1, r3, c1, s1))
    e = np.abs(side_value(L[..., None, None], l[..., None, None], r2[..., None, None], r3[..., None, None],
                          th2[..., :, None], th3[..., None, :])).reshape(th2.shape[:-1] + (4,))
    order = np.argsort(np.where(np.isfinite(e), e, np.inf), -1)
    best = np.take_along_axis(order, np.broadcast_to(np.asarray(rank), e.shape[:-1])[..., None], -1)[..., 0]
    t2 = np.take_along_axis(th2, (best // 2)[..., None], -1)[..., 0]
    t3 = np.take_along_axis(th3, (best % 2)[..., None], -1)[..., 0]
    return np.stack([th1, t2, t3], -1)


def leg_angle_choices(L, l, legs, t1):
    """The four leg-angle triples (4, 3) (rad) of one module's real root t1: theta_1 and each
    pair of the two theta_2 (side E_12) and two theta_3 (side E_31)."""
    th1 = 2.0 * np.arctan(t1)
    c1, s1 = np.cos(th1), np.sin(th1)
    th2 = _circle(*_side(L, l, legs[0], legs[1], c1, s1))
    th3 = _circle(*_side(L, l, legs[0], legs[2], c1, s1))
    return np.array([[th1, a, b] for a in th2 for b in th3])


def is_twisted(L, legs, theta):
    """(...) bool: the mode of leg angles theta (..., 3) is of the twisted family (derivation/rps3.md)."""
    return (3 * L + np.sum(legs * np.cos(theta), -1)) < 0      # sum_j u_j . R u_j l < 0


def starting_poses(L, l, legs, t1, rank=0):
    """For real t1 (...) of modules L, l (...) and legs (..., 3): (pose (..., 3), twisted (...)
    bool), the pose in the chart of l (upright) or of -l (twisted); ``rank``: as
    :func:`leg_angles_of_root`."""
    theta = leg_angles_of_root(L, l, legs, t1, rank)
    P = joints_from_angles(L, legs, theta)
    twisted = is_twisted(L, legs, theta)
    return pose_from_joints(P, np.where(twisted, -l, l)), twisted
