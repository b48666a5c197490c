"""Conventions used everywhere in shrm: frames, units, orderings and signs that hold for every
module type.

This is the one place that states them; every other module refers here.  What a module type
adds (its joints, pose coordinates, springs, material) is stated in its folder
(``modules/<type>/conventions.py``).

Units
    SI throughout: metres, seconds, newtons, pascals, radians.  Degrees appear only in
    human-readable tables (``shrm solve`` without ``--json``) and in the config key
    ``twist_deg``.

Modules
    Module i has a base frame m_i0 (origin O_i, the base centre) and a platform frame m_i1
    (origin o_i, the platform centre).  Its pose has ``dof`` coordinates (its type's
    ``pose_names``, SI units), arrays of poses shape (..., dof); its leg lengths ``legs``
    (its type's ``leg_names``), shape (..., dof), are the lengths of its actuated legs.
    The module transform m_i1 -> m_i0 is its type's ``transform(pose)``.

Arm
    Module 1's base frame m_10 is the arm's base frame.  Module i >= 2 is fixed on module
    i-1's platform with the same origin and rotated about z:  R(m_(i-1)1 <- m_i0) =
    Rz(twist * (-1)**i), twist = 60 deg by default (Eq. 19), or any twist angles
    (:class:`shrm.arm.model.Arm`).  A homogeneous transform
    ``A2B`` (shape (..., 4, 4)) maps coordinates in frame A to frame B.

Twists and wrenches
    Twist  ``[v; omega]`` (6,): linear velocity of a named reference point first, then angular
    velocity.  Module twists are of the platform relative to its base, v at o_i, both
    expressed in m_i0.  End twists are of the terminal platform, v at o_n, in m_10.
    Wrench ``[F; T]`` (6,): force first, then moment about the same reference point.  The
    external load acts on the terminal platform at o_n, in m_10.
    Small displacements (compliance, deformation) use the twist ordering [dp; dtheta].

Leg and constraint forces (statics)
    Active leg forces are tension-positive.  A module's six springs (its type's
    ``spring_names``: the actuated legs first, then the constraints) are the rows of its
    Jacobian; the signs of its constraint forces are its type's.
"""
import numpy as np

#: the default twist between consecutive modules (deg, the config key twist_deg)
TWIST_DEG_DEFAULT = 60.0


def rot_x(a):
    """Rotation about x by a (rad), shape (..., 3, 3)."""
    a = np.asarray(a, dtype=float)
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)], -2)


def rot_y(a):
    """Rotation about y by a (rad), shape (..., 3, 3)."""
    a = np.asarray(a, dtype=float)
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1), np.stack([-s, z, c], -1)], -2)


def rot_z(a):
    """Rotation about z by a (rad), shape (..., 3, 3)."""
    a = np.asarray(a, dtype=float)
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def module_twist_angle(i, twist=np.deg2rad(TWIST_DEG_DEFAULT)):
    """Angle (rad) of R(m_(i-1)1 <- m_i0) = Rz(angle) for module index i >= 2 (1-based, Eq. 19)."""
    return twist * (-1.0) ** i


def skew(v):
    """Skew-symmetric matrix S(v) with S(v) @ c = v x c (paper Eq. 22).  v: (..., 3)."""
    v = np.asarray(v, dtype=float)
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    o = np.zeros_like(x)
    return np.stack([np.stack([o, -z, y], -1), np.stack([z, o, -x], -1), np.stack([-y, x, o], -1)], -2)


#: the steel of Hu et al. 2015 (Sec. 5): Young's modulus E (Pa), leg cross-section S (m^2),
#: bending stiffness EI (N m^2), shear modulus G (Pa) and polar moment J (m^4).  A material, not a
#: module type: a type whose legs are of this steel takes it as its ``material_default``.
PAPER_MATERIAL = {"E": 2.11e11, "S": 0.0013, "EI": 26502.0, "G": 80e9, "J": 2.512e-7}


def triangle_points(R):
    """The vertices of the equilateral triangle of circumradius R (m) centred at the origin in the
    xy plane, vertex 2 on +Y (vertex 1 at -30 deg, vertex 3 at 210 deg): R u_j, the convention of
    the unit vectors u_j of a type whose joints lie on such a triangle.  R: shape (...,).
    Returns shape (..., 3, 3) (j, xyz)."""
    R = np.asarray(R, dtype=float)
    h = np.sqrt(3.0) / 2
    unit = np.array([[h, -0.5, 0.0], [0.0, 1.0, 0.0], [-h, -0.5, 0.0]])
    return R[..., None, None] * unit
