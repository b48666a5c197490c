"""A minimal fake module type for the type-generic tests of io/ and arm/solve (not a model of
any mechanism): the platform translates by the pose (x, y, z) (m) without turning; legs
(p1, p2, p3) = (x + a, y + a, |z|) (m), so the forward kinematics has two modes, z = -p3 and
z = +p3.  :func:`registered` puts it in shrm.modules.MODULE_TYPES for a test, and takes it
out after."""
import contextlib
from dataclasses import dataclass

import numpy as np

from shrm.modules import MODULE_TYPES, ModuleType
from shrm.modules.ups_ps_rps.result import ModuleFKResult, ModuleTrackResult

NAME = "fake-translate"


@dataclass(frozen=True)
class FakeTranslate(ModuleType):
    """Pose (x, y, z) m; legs (x + a, y + a, |z|) m; a (m) the offset of legs p1, p2."""

    a: float

    type_name = NAME
    dof = 3
    pose_names = ("x", "y", "z")
    pose_units = ("m", "m", "m")
    leg_names = ("p1", "p2", "p3")
    spring_names = ("p1", "p2", "p3", "rx", "ry", "rz")
    spring_labels = ("P1", "P2", "P3", "RX", "RY", "RZ")
    material_keys = ("k",)
    material_default = {"k": 1.0e6}
    max_modes = 2
    config_keys = (("a", "m"),)

    @classmethod
    def from_config(cls, module_config):
        return cls(**module_config.params)

    def home_pose(self, legs):
        legs = np.asarray(legs, float)
        return np.stack([legs[..., 0] - self.a, legs[..., 1] - self.a, legs[..., 2]], -1)

    def ik(self, poses):
        p = np.asarray(poses, float)
        return np.stack([p[..., 0] + self.a, p[..., 1] + self.a, np.abs(p[..., 2])], -1)

    def fk_all(self, legs, tol=None, engine=None, certify=False):
        legs = np.asarray(legs, float)
        a = np.asarray(self.a, float)
        x, y = legs[..., 0] - a, legs[..., 1] - a
        z = np.stack([-legs[..., 2], legs[..., 2]], -1)
        poses = np.stack([np.stack([x, x], -1), np.stack([y, y], -1), z], -1)
        shape = z.shape
        return ModuleFKResult(roots=poses[..., 0].astype(complex), poses=poses, valid=np.ones(shape, bool),
                              residual=np.zeros(shape), count_certain=np.ones(shape[:-1], bool),
                              near_singular=np.zeros(shape, bool))

    def fk_track(self, legs, start, **kw):
        p = self.home_pose(legs)
        p[..., 2] *= np.where(np.asarray(start, float)[..., 2] < 0, -1.0, 1.0)
        ok = np.ones(p.shape[:-1], bool)
        return ModuleTrackResult(poses=p, converged=ok, residual=np.zeros(p.shape[:-1]), sigma_min=ok * 1.0)

    def transform(self, poses):
        p = np.asarray(poses, float)
        T = np.broadcast_to(np.eye(4), p.shape[:-1] + (4, 4)).copy()
        T[..., :3, 3] = p
        return T

    def jacobian(self, poses, *, engine=None):
        p = np.asarray(poses, float)
        J = np.broadcast_to(np.eye(6), p.shape[:-1] + (6, 6)).copy()
        J[..., 2, 2] = np.where(p[..., 2] < 0, -1.0, 1.0)
        return J

    def spring_stiffness(self, legs, poses, material):
        shape = np.broadcast_shapes(np.shape(legs)[:-1], np.shape(material["k"]))
        return np.broadcast_to(np.asarray(material["k"], float)[..., None], shape + (6,)).copy()

    @property
    def size(self):
        return self.a

    def pose_distance(self, a, b):
        return np.max(np.abs(np.asarray(a, float) - np.asarray(b, float)), -1) / np.asarray(self.a, float)

    def sigma_min(self, poses):
        return np.ones(np.shape(poses)[:-1])


@contextlib.contextmanager
def registered():
    """FakeTranslate in MODULE_TYPES inside the block (removed after, whatever happens)."""
    MODULE_TYPES[NAME] = FakeTranslate
    try:
        yield FakeTranslate
    finally:
        del MODULE_TYPES[NAME]
