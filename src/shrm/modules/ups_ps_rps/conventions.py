"""Conventions of the 2-UPS/PS+RPS module type (Hu et al. 2015): its joints, pose, springs
and material.  The conventions of every type (units, frames, arm chaining, twists and
wrenches): :mod:`shrm.conventions`.

Module geometry (Hu et al. 2015, Sec. 2.1-2.2, Eqs. 2a-2b)
    Module i has a base triangle with circumradius ``L`` and a platform triangle with
    circumradius ``l``, vertex 2 on +Y in both::

        A_1 = ( sqrt(3) L/2, -L/2, 0),  A_2 = (0, L, 0),  A_3 = (-sqrt(3) L/2, -L/2, 0)
        B_1 = ( sqrt(3) l/2, -l/2, 0),  B_2 = (0, l, 0),  B_3 = (-sqrt(3) l/2, -l/2, 0)

    A_j in the base frame m_i0 (origin O_i, the base centre), B_j in the platform frame m_i1
    (origin o_i, the platform centre).  Legs 1 and 3 are UPS, leg 2 is RPS with its R axis
    along X_i, the passive PS leg runs along Z_i with its S joint at o_i.

Module pose
    Three coordinates ``pose = (Z, beta, lambda)``: o_i = (0, 0, Z) in m_i0 and the platform
    rotation ``R = Rx(beta) @ Ry(lambda)`` (paper Eq. 4d, alpha = 0).  Arrays of poses have
    shape (..., 3) in that order.  Leg lengths ``legs = (r1, r2, r3)``, shape (..., 3), are the
    distances |B_j - A_j| (Eq. 5).

Constraint forces (statics)
    The three constraint forces of module i act
    along X_i and Y_i through o_i (PS leg) and along X_i through B_i2 (RPS leg); each is
    positive when the load pushes the constrained point toward +X_i, +Y_i, +X_i.  The paper's
    Eq. (32b) uses the opposite sign (reactions on the platform).
"""
import numpy as np

from ...conventions import PAPER_MATERIAL, triangle_points

SQRT3 = np.sqrt(3.0)

#: the paper's material (Sec. 5, :data:`shrm.conventions.PAPER_MATERIAL`): Young's modulus, leg
#: cross-section, bending stiffness, shear modulus and polar moment.  G and J are accepted and
#: passed to the finite-element check, but they change nothing: every leg ends in an S joint, so
#: no leg carries torsion.
MATERIAL_DEFAULT = PAPER_MATERIAL

#: the six per-module spring/force entries in their order (paper Eq. 34): (name, label in the
#: tables).  The three active legs r1..r3, then the constraint springs: the PS leg's bending
#: along X_i and Y_i and the RPS leg's along X_i.
SPRINGS = (("r1", "r1"), ("r2", "r2"), ("r3", "r3"), ("ps_x", "PS-X"), ("ps_y", "PS-Y"), ("rps_x", "RPS-X"))
SPRING_NAMES = tuple(name for name, _ in SPRINGS)
SPRING_LABELS = tuple(label for _, label in SPRINGS)


def base_points(L):
    """Base joint centres A_j in m_i0 (:func:`shrm.conventions.triangle_points`).  L: shape (...,)
    in m.  Returns shape (..., 3, 3) (j, xyz)."""
    return triangle_points(L)


def platform_points(l):
    """Platform joint centres B_j in m_i1.  l: shape (...,) in m.  Returns shape (..., 3, 3)."""
    return base_points(l)


def platform_rotation_cs(cb, sb, cl, sl):
    """The nine entries (row-major) of R(m_i0 <- m_i1) = Rx(beta) Ry(lambda) (paper Eq. 4d) from
    cb, sb = cos, sin beta and cl, sl = cos, sin lambda.  Written once for both engines
    (:mod:`shrm.numerics.primitives`; the kernels compile it)."""
    return cl, 0.0, sl, sb * sl, cb, -sb * cl, -cb * sl, sb, cb * cl


def platform_rotation_rates_cs(cb, sb, cl, sl):
    """The derivatives d R / d beta and d R / d lambda of :func:`platform_rotation_cs` (nine
    entries each, row-major, per rad): eighteen values.  Written once for both engines (the
    fast redundancy route's twists: :mod:`._kernels.rates`)."""
    return (0.0, 0.0, 0.0, cb * sl, -sb, -cb * cl, sb * sl, cb, -sb * cl,
            -sl, 0.0, cl, sb * cl, 0.0, sb * sl, -cb * cl, 0.0, -cb * sl)


def platform_rotation(beta, lam):
    """R(m_i0 <- m_i1) = Rx(beta) Ry(lambda) (paper Eq. 4d), shape (..., 3, 3); beta, lam (...,) rad."""
    beta = np.asarray(beta, dtype=float)
    lam = np.asarray(lam, dtype=float)
    R = np.broadcast_arrays(*platform_rotation_cs(np.cos(beta), np.sin(beta), np.cos(lam), np.sin(lam)))
    return np.stack(R, -1).reshape(R[0].shape + (3, 3))
