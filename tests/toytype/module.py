"""The "3-P" toy module: a platform translated by three prismatic legs, never rotated.

Pose p = (x, y, z) (m), the platform centre o_i in the base frame m_i0, the platform frame
m_i1 parallel to m_i0.  Legs (m)::

    r = c + A p,   A = [[1, 0, 1], [0, 1, 1], [-1, -1, 1]],   c = (L, l, L)

A is invertible (det 3) everywhere, so every leg triple has exactly one pose (one assembly
mode, no singularity): FK is p = A^-1 (r - c).  The module Jacobian (6x6, twist [v; omega] in
m_i0 at o_i) is [[A, 0], [0, I]]: the first three rows give the leg rates, the last three are
the constraint wrenches that forbid rotation.  The size parameters are deliberately called
L and l (m), as the 2-UPS/PS+RPS module's, so a generic route that mistook it for that type
would run without an AttributeError and give wrong legs.
"""
import contextlib
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from shrm.errors import ShrmError
from shrm.modules.base import LegLayout, ModuleType

A = np.array([[1.0, 0.0, 1.0], [0.0, 1.0, 1.0], [-1.0, -1.0, 1.0]])
A_INV = np.linalg.inv(A)
#: the smallest singular value of A (a pure number: legs and pose are both lengths)
SIGMA_A = float(np.linalg.svd(A, compute_uv=False).min())


class _Toy(ModuleType):
    """The toy 3-P kinematics (module docstring) on the sizes of :meth:`_sizes`."""

    type_name = "toy-3P"
    dof = 3
    pose_names = ("x", "y", "z")
    pose_units = ("m", "m", "m")
    leg_names = ("p1", "p2", "p3")
    spring_names = ("p1", "p2", "p3", "rx", "ry", "rz")
    spring_labels = ("leg 1", "leg 2", "leg 3", "tilt x", "tilt y", "twist z")
    material_keys = ("E", "S", "EI")
    material_default = {"E": 2.11e11, "S": 0.0013, "EI": 26502.0}
    max_modes = 1
    config_keys = (("L", "m"), ("l", "m"))

    #: the size fields' names, in the order (L, l) of the formulas
    size_fields = ("L", "l")

    def _sizes(self):
        return tuple(np.asarray(getattr(self, f), float) for f in self.size_fields)

    def __post_init__(self):
        for name in self.size_fields:
            x = np.asarray(getattr(self, name), float)
            if not (np.all(np.isfinite(x)) and np.all(x > 0)):
                raise ShrmError(f"{self.type_name}: {name} must be positive and finite, got {x!r}")
            object.__setattr__(self, name, float(x) if x.ndim == 0 else x)

    def _c(self):
        """c (3,) or (k, 3) (m)."""
        L, l = self._sizes()
        return np.stack([L, l, L], -1)

    @classmethod
    def from_config(cls, module_config):
        return cls(module_config.L, module_config.l)

    def ik(self, poses):
        return self._c() + np.asarray(poses, float) @ A.T

    def fk(self, legs):
        """The one pose (..., 3) (m) of legs (..., 3) (m)."""
        return (np.asarray(legs, float) - self._c()) @ A_INV.T

    def home_pose(self, legs):
        legs = np.asarray(legs, float)
        return self.fk(np.broadcast_to(legs.mean(-1, keepdims=True), legs.shape))

    def fk_all(self, legs, **kw):
        p = self.fk(legs)[..., None, :]
        return SimpleNamespace(poses=p, valid=np.ones(p.shape[:-1], bool), engine="numpy")

    def fk_track(self, legs, start, *, max_step=np.inf, sing_tol=0.0, engine=None, **kw):
        p = self.fk(legs)
        far = self.pose_distance(p, np.asarray(start, float)) > max_step
        return SimpleNamespace(poses=p, converged=~far & (SIGMA_A >= sing_tol),
                               sigma_min=np.full(p.shape[:-1], SIGMA_A), engine="numpy")

    def transform(self, poses):
        poses = np.asarray(poses, float)
        T = np.broadcast_to(np.eye(4), poses.shape[:-1] + (4, 4)).copy()
        T[..., :3, 3] = poses
        return T

    def jacobian(self, poses, *, engine=None):
        J = np.zeros(np.shape(poses)[:-1] + (6, 6))
        J[..., :3, :3] = A
        J[..., 3:, 3:] = np.eye(3)
        return J

    def spring_stiffness(self, legs, poses, material):
        legs = np.asarray(legs, float)
        E, S, EI = (np.asarray(material[k], float) for k in ("E", "S", "EI"))
        axial = (E * S)[..., None] / legs
        tilt = np.broadcast_to((EI / self._sizes()[0] ** 3)[..., None], legs.shape)
        return np.concatenate([axial, tilt], -1)

    @property
    def size(self):
        return getattr(self, self.size_fields[0])

    def pose_distance(self, a, b):
        return np.max(np.abs(np.asarray(a, float) - np.asarray(b, float)), -1) / self._sizes()[0]

    def sigma_min(self, poses):
        return np.full(np.shape(poses)[:-1], SIGMA_A)

    def legs_layout(self):
        L = self._sizes()[0]
        return tuple(LegLayout(n, "P", True, np.stack([L * np.cos(a), L * np.sin(a), 0 * L], -1),
                               np.zeros(np.shape(L) + (3,)))
                     for n, a in zip(self.leg_names, (0.0, 2.0944, 4.1888)))


@dataclass(frozen=True)
class Toy3P(_Toy):
    """The toy 3-P module; L, l (m) positive, numbers or arrays (k,): named as the
    2-UPS/PS+RPS module's sizes on purpose (module docstring)."""

    L: float
    l: float


@dataclass(frozen=True)
class Toy3PNamed(_Toy):
    """The same kinematics with sizes of other names (``base`` for L, ``lift`` for l, m): a
    generic route that reads a module's L fails on it."""

    base: float
    lift: float

    type_name = "toy-3P-named"
    size_fields = ("base", "lift")
    config_keys = (("base", "m"), ("lift", "m"))


@contextlib.contextmanager
def registered(*classes):
    """The toy types (default :class:`Toy3P` and :class:`Toy3PNamed`) in
    :data:`shrm.modules.MODULE_TYPES` for the ``with`` block (removed after, even when the
    block raises; a type registered before under one of their names is restored).  Yields the
    first class."""
    from shrm.modules import MODULE_TYPES

    classes = classes or (Toy3P, Toy3PNamed)
    old = {c.type_name: MODULE_TYPES.get(c.type_name) for c in classes}
    MODULE_TYPES.update({c.type_name: c for c in classes})
    try:
        yield classes[0]
    finally:
        for name, cls in old.items():
            if cls is None:
                MODULE_TYPES.pop(name, None)
            else:
                MODULE_TYPES[name] = cls
