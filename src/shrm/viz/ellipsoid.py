"""The translational compliance ellipsoid at o_n (paper Sec. 4, compliance C of Eq. 37 corrected).

A force f at o_n (no moment) moves o_n by dp = C_tt f, with C_tt the 3x3 translational block
of the compliance (:func:`shrm.stiffness.arm_statics`, [dp; dtheta] ordering of
:mod:`shrm.conventions`).  Over all forces of one magnitude |f| = F, dp sweeps the ellipsoid
{C_tt f : |f| = F}: C_tt is symmetric positive semi-definite, so its semi-axes are F times its
eigenvalues, along its eigenvectors.  All in m_10, m.
"""
from dataclasses import dataclass

import numpy as np

from ..errors import ShrmError


@dataclass(frozen=True)
class DeflectionEllipsoid:
    """semi_axes (..., 3) m, ascending; axes (..., 3, 3) unit eigenvectors as columns (m_10);
    force (...,) the force magnitude F (N) the ellipsoid belongs to."""

    semi_axes: np.ndarray
    axes: np.ndarray
    force: np.ndarray

    def surface(self, center, scale=1.0, n_u=24, n_v=12):
        """Surface points center + scale * axes @ diag(semi_axes) @ unit sphere.

        center (3,) m in m_10; returns x, y, z each of shape (n_v, n_u) (for plot_surface).
        """
        u = np.linspace(0.0, 2 * np.pi, n_u)
        v = np.linspace(0.0, np.pi, n_v)
        sphere = np.stack([np.outer(np.sin(v), np.cos(u)), np.outer(np.sin(v), np.sin(u)),
                           np.outer(np.cos(v), np.ones_like(u))], -1)  # (n_v, n_u, 3)
        M = scale * self.axes * self.semi_axes[..., None, :]
        p = np.einsum("ab,vub->vua", M, sphere) + np.asarray(center, float)
        return p[..., 0], p[..., 1], p[..., 2]


def deflection_ellipsoid(compliance, force=1.0):
    """The ellipsoid {C_tt f : |f| = force} of translational deflections at o_n.

    Parameters
    ----------
    compliance : array-like, shape (..., 6, 6)
        C at o_n in m_10, [translation; rotation] (m/N in the 3x3 translational block).
    force : float or array-like, shape (...)
        Force magnitude F (N).

    Returns
    -------
    DeflectionEllipsoid
    """
    C = np.asarray(compliance, float)
    if C.shape[-2:] != (6, 6):
        raise ShrmError(f"compliance must have shape (..., 6, 6), got {C.shape}")
    Ctt = 0.5 * (C[..., :3, :3] + np.swapaxes(C[..., :3, :3], -1, -2))
    w, V = np.linalg.eigh(Ctt)
    F = np.asarray(force, float)
    return DeflectionEllipsoid(semi_axes=F[..., None] * np.clip(w, 0.0, None), axes=V,
                               force=F)


def nice_scale(length, target):
    """A magnification 1, 2 or 5 times a power of ten that brings ``length`` near ``target``
    (1 when there is none: ``length`` is 0, or so small that the magnification overflows)."""
    if not length > 0:
        return 1.0
    raw = target / length
    if not np.isfinite(raw) or not raw > 0:
        return 1.0
    e = np.floor(np.log10(raw))
    m = raw / 10**e
    step = 1.0 if m < 2 else 2.0 if m < 5 else 5.0
    return float(step * 10**e)
