"""Back-substitution of a real root Z to (beta, lambda) candidates (Eqs. 7a-7b, corrected)."""
import numpy as np


def _candidates(L, l, legs, Z):
    """Back-substitution candidates for real Z (m), shape (...,) -> poses (..., 6, 3).

    Two beta from Eq. (7b) (the line -2 l c + 2 l Z s = P in the (c, s) unit circle, in
    units of L) and, for each, lambda from cos(lambda) = Q - cos(beta) with sin(lambda) from
    Eq. (7a) and from +/- sqrt(1 - cos(lambda)**2).
    """
    Rsq = legs**2 / (L[..., None] ** 2)
    lr = l / L
    z = Z / L
    P = Rsq[..., 1] - z * z - 1 - lr * lr
    n = np.stack([-2 * lr * np.ones_like(z), 2 * lr * z], -1)  # normal of the line in (c, s)
    nn = (n * n).sum(-1)
    p0 = n * (P / nn)[..., None]
    h = np.sqrt(np.clip(1 - P * P / nn, 0, None))
    u = np.stack([-n[..., 1], n[..., 0]], -1) / np.sqrt(nn)[..., None]
    cs = np.stack([p0 + h[..., None] * u, p0 - h[..., None] * u], -2)  # (..., 2, 2)
    c, s = cs[..., 0], cs[..., 1]
    norm = np.hypot(c, s)
    c, s = c / norm, s / norm
    beta = np.arctan2(s, c)  # (..., 2)
    Q = (3 * (z * z + 1 + lr * lr) - Rsq.sum(-1)) / (3 * lr)
    cl = np.clip(Q[..., None] - c, -1, 1)
    den = np.sqrt(3.0) * lr[..., None] * (2 * z[..., None] * c - s)
    with np.errstate(divide="ignore", invalid="ignore"):
        sl_a = np.clip((Rsq[..., 2] - Rsq[..., 0])[..., None] / den, -1, 1)
    sl_a = np.where(np.isfinite(sl_a), sl_a, 0.0)
    sl_b = np.sqrt(1 - cl * cl)
    lam = np.stack([np.arctan2(sl_a, cl), np.arctan2(sl_b, cl), np.arctan2(-sl_b, cl)], -1)  # (...,2,3)
    beta = np.broadcast_to(beta[..., None], lam.shape)
    Zc = np.broadcast_to(Z[..., None, None], lam.shape)
    poses = np.stack([Zc, beta, lam], -1)
    return poses.reshape(poses.shape[:-3] + (6, 3))
