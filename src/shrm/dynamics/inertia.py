"""The inertia model of an arm: its bodies' masses, centres and inertias, and gravity.

Bodies (docs/dynamics.md, Model):

- each module's platform (frame m_i1): :class:`Body`, centre in m_i1, inertia about the centre
  in m_i1;
- each leg of a module's :meth:`~shrm.modules.base.ModuleType.legs_layout` (actuated and
  passive, in the layout's order) as two bodies of revolution about the leg's axis
  (:class:`Leg`): the cylinder, on the base joint, its centre on the leg at a distance from the
  base joint's centre; the piston, on the platform joint, its centre on the leg at a distance
  from the platform joint's centre; each inertia (transverse, axial) about its centre in the
  leg's frame (z along the leg from the base joint to the platform joint), i.e.
  diag(I_t, I_t, I_a);
- the end payload, fixed to the last platform: :class:`Body` in m_n1;
- gravity, a vector in m_10 (m/s^2), default (0, 0, -9.81).

A mass not given is zero (and so is its inertia): :class:`Body` () and :class:`Leg` () are
massless.  Everything is SI: kg, m, kg m^2, m/s^2.
"""
from dataclasses import dataclass, field

import numpy as np

from ..errors import ShrmError
from ..tolerances import INERTIA_TRIANGLE_TOL

#: the default gravity (m/s^2, in m_10)
GRAVITY_DEFAULT = (0.0, 0.0, -9.81)


def _vector(x, shape, name, where):
    a = np.array(x, dtype=float)
    if a.shape != shape or not np.isfinite(a).all():
        raise ShrmError(f"{where}: {name} must be finite numbers of shape {shape}, got {np.asarray(x).tolist()!r}")
    a.flags.writeable = False
    return a


def _mass(x, name, where):
    m = float(x) if np.ndim(x) == 0 else np.nan
    if not (np.isfinite(m) and m >= 0):
        raise ShrmError(f"{where}: {name} must be a finite mass >= 0 (kg), got {x!r}")
    return m


def _check_tensor(I, name, where):
    """A ShrmError unless I (3, 3) (kg m^2) is symmetric with principal moments >= 0 that obey
    the triangle inequality (those of a real body), within INERTIA_TRIANGLE_TOL of their sum."""
    scale = INERTIA_TRIANGLE_TOL * max(float(np.trace(I)), np.finfo(float).tiny)
    if np.abs(I - I.T).max() > scale:
        raise ShrmError(f"{where}: {name} must be symmetric (kg m^2), got {I.tolist()}")
    ev = np.linalg.eigvalsh(I)
    if ev[0] < -scale or ev[0] + ev[1] < ev[2] - scale:
        raise ShrmError(f"{where}: {name} has principal moments {ev.tolist()} kg m^2: no body has them "
                        "(each must be >= 0 and at most the sum of the other two)")


@dataclass(frozen=True)
class Body:
    """A rigid body fixed to a frame F (a platform m_i1, or m_n1 for the payload).

    mass : float            kg, >= 0
    center : (3,)           the centre of mass in F (m)
    inertia : (3, 3)        about the centre, in F (kg m^2), symmetric, a real body's
    """

    mass: float = 0.0
    center: np.ndarray = (0.0, 0.0, 0.0)
    inertia: np.ndarray = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))

    def __post_init__(self):
        where = "inertia body"
        object.__setattr__(self, "mass", _mass(self.mass, "mass", where))
        object.__setattr__(self, "center", _vector(self.center, (3,), "center", where))
        I = _vector(self.inertia, (3, 3), "inertia", where)
        _check_tensor(I, "inertia", where)
        object.__setattr__(self, "inertia", I)


@dataclass(frozen=True)
class Leg:
    """One leg as two bodies of revolution about its axis (the module docstring).

    cylinder_mass, piston_mass : float     kg, >= 0
    cylinder_center : float   m, from the base joint's centre along the leg (>= 0)
    piston_center : float     m, from the platform joint's centre back along the leg (>= 0)
    cylinder_inertia, piston_inertia : (2,)   (I_t, I_a) about the centre (kg m^2): transverse
                              and axial, I_t >= 0, 0 <= I_a <= 2 I_t
    """

    cylinder_mass: float = 0.0
    cylinder_center: float = 0.0
    cylinder_inertia: np.ndarray = (0.0, 0.0)
    piston_mass: float = 0.0
    piston_center: float = 0.0
    piston_inertia: np.ndarray = (0.0, 0.0)

    def __post_init__(self):
        where = "inertia leg"
        for part in ("cylinder", "piston"):
            object.__setattr__(self, f"{part}_mass", _mass(getattr(self, f"{part}_mass"), f"{part}_mass", where))
            c = getattr(self, f"{part}_center")
            if not (np.ndim(c) == 0 and np.isfinite(c) and c >= 0):
                raise ShrmError(f"{where}: {part}_center must be a finite distance >= 0 (m), got {c!r}")
            object.__setattr__(self, f"{part}_center", float(c))
            I = _vector(getattr(self, f"{part}_inertia"), (2,), f"{part}_inertia", where)
            _check_tensor(np.diag([I[0], I[0], I[1]]), f"{part}_inertia (I_t, I_a)", where)
            object.__setattr__(self, f"{part}_inertia", I)


@dataclass(frozen=True)
class ModuleInertia:
    """One module's bodies: its platform and its legs (one :class:`Leg` per entry of its type's
    ``legs_layout()``, in that order; () for massless legs)."""

    platform: Body = field(default_factory=Body)
    legs: tuple = ()

    def __post_init__(self):
        legs = tuple(self.legs)
        if not all(isinstance(g, Leg) for g in legs):
            raise ShrmError("inertia module: legs must be a sequence of shrm.dynamics.Leg")
        if not isinstance(self.platform, Body):
            raise ShrmError("inertia module: platform must be a shrm.dynamics.Body")
        object.__setattr__(self, "legs", legs)


@dataclass(frozen=True)
class ArmInertia:
    """The inertia model of an arm of n modules.

    modules : tuple of n :class:`ModuleInertia`, bottom to top
    payload : :class:`Body`      fixed to the last platform, in m_n1
    gravity : (3,)               m/s^2, in m_10
    """

    modules: tuple
    payload: Body = field(default_factory=Body)
    gravity: np.ndarray = GRAVITY_DEFAULT

    def __post_init__(self):
        mods = tuple(self.modules)
        if not mods or not all(isinstance(m, ModuleInertia) for m in mods):
            raise ShrmError("ArmInertia: modules must be one or more shrm.dynamics.ModuleInertia")
        if not isinstance(self.payload, Body):
            raise ShrmError("ArmInertia: payload must be a shrm.dynamics.Body")
        object.__setattr__(self, "modules", mods)
        object.__setattr__(self, "gravity", _vector(self.gravity, (3,), "gravity", "ArmInertia"))

    @classmethod
    def massless(cls, n, **kw):
        """n modules of massless bodies (the payload and gravity from ``kw``)."""
        return cls(modules=tuple(ModuleInertia() for _ in range(n)), **kw)

    def legs_of(self, k, count):
        """The ``count`` legs of module k (0-based): its legs, or ``count`` massless legs where it
        gives none; a ShrmError when it gives another number."""
        legs = self.modules[k].legs
        if not legs:
            return (Leg(),) * count
        if len(legs) != count:
            raise ShrmError(f"inertia: module {k + 1} gives {len(legs)} legs, its type's legs_layout has {count}")
        return legs
