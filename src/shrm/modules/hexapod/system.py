"""The 6-UPS forward kinematics as a polynomial system for a homotopy solver (Bertini):
:meth:`shrm.modules.base.ModuleType.polynomial_system` of the hexapod.

Study parameters (e, g) of a pose x_i0 = R x_i1 + p (frames m_i1 -> m_i0): e = (e0, e1, e2, e3)
a quaternion of R (any non-zero multiple of the unit one, scalar first), g = p e / 2 (quaternion
product, p a pure quaternion).  Multiplying R b_j + p - a_j on the right by e gives

    u_j = e b_j + 2 g - a_j e,      |u_j|^2 - r_j^2 |e|^2 = 0        (leg j, j = 1..6)

four linear forms u_j in (e, g) with the coefficients b_j -+ a_j; with Study's quadric
e . g = 0 (p is pure) and the chart c . e = 1 (a generic real c, :data:`CHART`) the system has
8 equations in 8 unknowns, total degree 2^7 = 128, and 40 finite solutions for a general
platform (a real pose has one: the chart fixes e's sign and scale).  Back to the pose:
p = 2 g conj(e) / |e|^2, R the rotation of e / |e| (:func:`pose_of_study`).
"""
from fractions import Fraction

import numpy as np

from .geometry import rotation_vector

#: the variables: e0..e3 (the rotation's quaternion) and g0..g3
VARIABLES = ("e0", "e1", "e2", "e3", "g0", "g1", "g2", "g3")
#: the chart c . e = 1 (exact rationals; generic: a real pose with c . e = 0 would be missed)
CHART = (Fraction(7, 10), Fraction(-3, 10), Fraction(9, 20), Fraction(1, 4))


def _exact(x):
    """The text q(p, r) of the exact rational x (a Fraction)."""
    return f"q({x.numerator}, {x.denominator})"


def _leg_forms(a, b):
    """The four linear forms u = e b + 2 g - a e (texts) of one leg: base joint a, platform
    joint b (3,) (m); each coefficient b_k -+ a_k the exact rational of the doubles' sum."""
    a1, a2, a3 = (Fraction(float(v)) for v in a)
    b1, b2, b3 = (Fraction(float(v)) for v in b)
    c = lambda x: _exact(x)  # noqa: E731
    return (f"-{c(b1 - a1)}*e1 - {c(b2 - a2)}*e2 - {c(b3 - a3)}*e3 + 2*g0",
            f"{c(b1 - a1)}*e0 + {c(b3 + a3)}*e2 - {c(b2 + a2)}*e3 + 2*g1",
            f"{c(b2 - a2)}*e0 - {c(b3 + a3)}*e1 + {c(b1 + a1)}*e3 + 2*g2",
            f"{c(b3 - a3)}*e0 + {c(b2 + a2)}*e1 - {c(b1 + a1)}*e2 + 2*g3")


def equations(base, platform, legs):
    """The eight equations (texts) of joints base, platform (6, 3) (m) and legs (6,) (m)."""
    text = lambda v: repr(float(v))  # noqa: E731 (the double's shortest exact decimal)
    eqs = []
    for j in range(6):
        u = _leg_forms(base[j], platform[j])
        eqs.append(" + ".join(f"({f})^2" for f in u) + f" - {text(legs[j])}^2*(e0^2 + e1^2 + e2^2 + e3^2)")
    eqs.append("e0*g0 + e1*g1 + e2*g2 + e3*g3")
    eqs.append(" + ".join(f"q({c.numerator}, {c.denominator})*e{k}" for k, c in enumerate(CHART)) + " - 1")
    return tuple(eqs)


def pose_of_study(x):
    """The pose (x, y, z, rx, ry, rz) (6,) (m, rad) of the real part of a solution x (8,):
    p = 2 g conj(e) / |e|^2, rho the rotation vector of e / |e|."""
    x = np.asarray(x, complex).real
    e, g = x[:4], x[4:]
    ew, ev = e[0], -e[1:]
    gw, gv = g[0], g[1:]
    p = 2.0 * (gw * ev + ew * gv + np.cross(gv, ev)) / (e @ e)
    q = e / np.linalg.norm(e)
    return np.concatenate([p, rotation_vector(q)])


def polynomial_system(base, platform, legs):
    """(VARIABLES, :func:`equations`, to_pose) of one module: joints base, platform (6, 3) (m),
    legs (6,) (m).  to_pose(solution) gives (:func:`pose_of_study`, True): every real solution
    is a real pose (the chart keeps e from 0)."""
    base, platform = np.asarray(base, float), np.asarray(platform, float)
    eqs = equations(base, platform, np.asarray(legs, float))

    def to_pose(x):
        return pose_of_study(x), True

    return VARIABLES, eqs, to_pose
