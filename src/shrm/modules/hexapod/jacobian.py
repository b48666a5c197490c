"""6-UPS hexapod velocities: the 6x6 module Jacobian, the pose-rate -> twist map, sigma_min.

Twist [v; omega] of the platform in m_i0, v the velocity of the origin o_i = p of m_i1
(:mod:`shrm.conventions`).  Leg j's rate is the rate of B_j = R b_j + p along its unit vector
e_j = (B_j - a_j) / r_j:

    r_j' = e_j . (v + omega x R b_j) = [e_j^T, ((R b_j) x e_j)^T] [v; omega]

so the module Jacobian's six rows are the six legs (a 6-UPS module has no constraint wrench).
The pose chart's rates (x', y', z', rho') give the twist v = p', omega = J_l(rho) rho', with
J_l the left Jacobian of SO(3) (dR R^T = [omega]x):

    J_l(rho) = I + (1 - cos t) / t^2 [rho]x + (t - sin t) / t^3 [rho]x^2,   t = |rho|.
"""
import numpy as np

from ...conventions import skew
from .tolerances import HEXAPOD_SERIES_ANGLE
from .geometry import rotation


def module_jacobian(base, platform, poses):
    """The (..., 6, 6) leg Jacobian in twist form (rows the legs, columns [v; omega], m_i0) at
    poses (..., 6) of joints base, platform (..., 6, 3) (m)."""
    poses = np.asarray(poses, float)
    Rb = np.einsum("...ab,...jb->...ja", rotation(poses), platform)
    d = Rb + poses[..., None, :3] - np.asarray(base, float)
    e = d / np.linalg.norm(d, axis=-1, keepdims=True)
    return np.concatenate([e, np.cross(Rb, e)], -1)


def left_jacobian(rho):
    """J_l (..., 3, 3) of rotation vectors rho (..., 3) (rad): omega = J_l rho' (the module doc);
    the series I + [rho]/2 + [rho]^2/6 where t = |rho| is below HEXAPOD_SERIES_ANGLE."""
    rho = np.asarray(rho, float)
    t = np.linalg.norm(rho, axis=-1)[..., None, None]
    K = skew(rho)
    small = t < HEXAPOD_SERIES_ANGLE
    ts = np.where(small, 1.0, t)
    a = np.where(small, 0.5 - t * t / 24.0, (1.0 - np.cos(ts)) / ts**2)
    b = np.where(small, 1.0 / 6.0 - t * t / 120.0, (ts - np.sin(ts)) / ts**3)
    return np.eye(3) + a * K + b * (K @ K)


def twist_map(poses):
    """T (..., 6, 6): the twist [v; omega] (m_i0) per unit rate of each pose coordinate (columns):
    [[I, 0], [0, J_l(rho)]]."""
    poses = np.asarray(poses, float)
    T = np.zeros(poses.shape[:-1] + (6, 6))
    T[..., :3, :3] = np.eye(3)
    T[..., 3:, 3:] = left_jacobian(poses[..., 3:])
    return T


def leg_jacobian(base, platform, poses):
    """d r / d(x, y, z, rx, ry, rz) (..., 6, 6) (m/m, m/rad)."""
    return module_jacobian(base, platform, poses) @ twist_map(poses)


def leg_sigma_min(base, platform, size, poses):
    """(...) smallest singular value of the leg Jacobian in twist form with its angular columns
    scaled by 1/size: d(r/s) / d(p/s, angle), a pure number (s = ``size`` (...) m); NaN where
    it is not finite.  (The twist form, not the chart's rates: the chart's J_l is singular at
    |rho| = 2 pi, which is no singularity of the module.)"""
    s = np.asarray(size, float)
    J = np.array(module_jacobian(base, platform, poses))
    J[..., 3:] /= s[..., None, None]
    fin = np.all(np.isfinite(J), axis=(-1, -2))
    out = np.full(fin.shape, np.nan)
    if np.any(fin):
        out[fin] = np.linalg.svd(J[fin], compute_uv=False)[..., -1]
    return out
