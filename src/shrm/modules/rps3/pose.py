"""Distance between 3-RPS poses and the canonical chart of a pose."""
import numpy as np



def pose_distance(a, b, L):
    """max(|dZ| / L, |wrapped d beta|, |wrapped d lambda|) (pure number) of poses a, b (..., 3), L (...) m."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.maximum(np.abs(a[..., 0] - b[..., 0]) / L, np.maximum(_gap(a[..., 1] - b[..., 1]), _gap(a[..., 2] - b[..., 2])))


def _gap(d):
    """|d| wrapped into [0, pi] (rad), as :func:`shrm.numerics.angles.angle_gap` (|d| itself
    where |d| <= pi), cheaper on big arrays."""
    d = np.abs(d)
    g = np.remainder(d, 2 * np.pi)
    return np.where(d <= np.pi, d, np.minimum(g, 2 * np.pi - g))


def canonical(poses):
    """The same configurations (..., 3) with lambda in [-pi/2, pi/2] and beta in (-pi, pi]:
    (beta, lambda) and (beta + pi, pi - lambda) give the same rotation (derivation/rps3.md)."""
    p = np.array(poses, float)
    lam = np.angle(np.exp(1j * p[..., 2]))
    flip = np.abs(lam) > np.pi / 2
    p[..., 2] = np.where(flip, np.sign(lam) * np.pi - lam, lam)
    p[..., 1] = np.angle(np.exp(1j * (p[..., 1] + np.where(flip, np.pi, 0.0))))
    return p
