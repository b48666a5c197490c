"""The ``<inertial>`` elements of the MJCF model (:mod:`.mjcf`) for an inertia model
(:class:`shrm.dynamics.ArmInertia`): the same bodies, masses, centres and inertias as
:mod:`shrm.dynamics` (docs/dynamics.md, MuJoCo).

With an inertia model the compiler takes no mass from the geoms (``inertiafromgeom="false"``):
a body without an element below is massless, and MuJoCo refuses a moving massless body, so the
model to compare needs every moving body massive.
"""
import numpy as np

from ..numerics.quaternion import matrix_quaternion


def _f(x):
    return repr(float(x))


def _v(v):
    return " ".join(_f(x) for x in v)


def _line(mass, pos, *, diag=None, full=None, quat=None):
    """One ``<inertial>`` element: mass (kg), centre pos (3,) m in the body's frame, and a
    diagonal inertia (3,) in the frame turned by quat (w, x, y, z) or a full (3, 3) one."""
    if not mass > 0:
        return None
    extra = f' quat="{_v(quat)}"' if quat is not None else ""
    if full is not None:
        I = np.asarray(full, float)
        inert = f'fullinertia="{_v([I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]])}"'
    else:
        inert = f'diaginertia="{_v(diag)}"'
    return f'<inertial pos="{_v(pos)}" mass="{_f(mass)}" {inert}{extra}/>'


def _leg_diag(I):
    return [I[0], I[0], I[1]]


def cylinder_line(leg, u=None, base=None):
    """The cylinder of :class:`~shrm.dynamics.Leg` ``leg`` on a body whose z is the leg (u
    None), or on the base body at the base joint ``base`` (m_i0) with the leg along u (m_i0)."""
    if u is None:
        return _line(leg.cylinder_mass, [0.0, 0.0, leg.cylinder_center], diag=_leg_diag(leg.cylinder_inertia))
    return _line(leg.cylinder_mass, np.asarray(base, float) + leg.cylinder_center * np.asarray(u, float),
                 diag=_leg_diag(leg.cylinder_inertia), quat=_z_quat(u))


def piston_line(leg, u=None):
    """The piston on a body whose origin is the platform joint: z along the leg (u None), or
    axes of m_i0 with the leg along u."""
    if u is None:
        return _line(leg.piston_mass, [0.0, 0.0, -leg.piston_center], diag=_leg_diag(leg.piston_inertia))
    return _line(leg.piston_mass, -leg.piston_center * np.asarray(u, float), diag=_leg_diag(leg.piston_inertia),
                 quat=_z_quat(u))


def _z_quat(u):
    from .mjcf import _z_to
    return matrix_quaternion(_z_to(np.asarray(u, float)))


def platform_line(inertia, k):
    """Platform k (0-based) in its frame m_k1, with the payload on the last one (one body: the
    masses add, the inertias move to the common centre)."""
    bodies = [inertia.modules[k].platform] + ([inertia.payload] if k == len(inertia.modules) - 1 else [])
    m = sum(b.mass for b in bodies)
    if not m > 0:
        return None
    c = sum(b.mass * b.center for b in bodies) / m
    I = sum(b.inertia + b.mass * ((b.center - c) @ (b.center - c) * np.eye(3) - np.outer(b.center - c, b.center - c))
            for b in bodies)
    return _line(m, c, full=I)
