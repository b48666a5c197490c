"""A small module type for tests of generic code (not a mechanism: its legs are its pose
coordinates plus a constant c): pose (z (m), a, b (rad)), platform origin (0, 0, z) in m_i0,
rotation Rx(a) Ry(b)."""
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from shrm.conventions import rot_x, rot_y
from shrm.errors import ShrmError
from shrm.modules.base import LegLayout, ModuleType


@dataclass(frozen=True)
class Tilter(ModuleType):
    """A module whose legs are its pose coordinates plus ``c`` (m): pose (z (m), a, b (rad)),
    platform origin (0, 0, z) in m_i0, rotation Rx(a) Ry(b); a home pose (0, 0, 0) where the mean
    leg exceeds c."""

    c: float

    type_name = "tilter (test)"
    dof = 3
    pose_names = ("z", "a", "b")
    pose_units = ("m", "rad", "rad")
    leg_names = ("p", "q", "s")
    spring_names = ("p", "q", "s", "vx", "vy", "w")
    spring_labels = spring_names
    material_keys = ("E", "S", "EI")
    material_default = {"E": 2.11e11, "S": 0.0013, "EI": 26502.0}
    max_modes = 1
    config_keys = (("c", "m"),)

    @classmethod
    def from_config(cls, module_config):
        return cls(c=module_config.c)

    def _c(self):
        return np.asarray(self.c, float)[..., None]

    def home_pose(self, legs):
        if not np.mean(legs) > float(self.c):
            raise ShrmError("tilter: no home pose")
        return np.zeros(3)

    def ik(self, poses):
        return np.asarray(poses, float) + self._c()

    def fk_all(self, legs, **kw):
        raise NotImplementedError

    def fk_track(self, legs, start, **kw):
        p = np.asarray(legs, float) - self._c()
        return SimpleNamespace(poses=p, converged=np.ones(p.shape[:-1], bool))

    def transform(self, poses):
        poses = np.asarray(poses, float)
        T = np.broadcast_to(np.eye(4), poses.shape[:-1] + (4, 4)).copy()
        T[..., :3, :3] = rot_x(poses[..., 1]) @ rot_y(poses[..., 2])
        T[..., 2, 3] = poses[..., 0]
        return T

    def jacobian(self, poses, *, engine=None):
        """Rows: z' = v_z, a' = w_x, b' = w_y cos a + w_z sin a; constraints v_x, v_y and
        -w_y sin a + w_z cos a (the twist [v at o_i; w] in m_i0)."""
        a = np.asarray(poses, float)[..., 1]
        J = np.zeros(a.shape + (6, 6))
        J[..., 0, 2] = J[..., 1, 3] = J[..., 3, 0] = J[..., 4, 1] = 1.0
        J[..., 2, 4], J[..., 2, 5], J[..., 5, 4], J[..., 5, 5] = np.cos(a), np.sin(a), -np.sin(a), np.cos(a)
        return J

    def spring_stiffness(self, legs, poses, material):
        legs = np.asarray(legs, float)
        ax = np.asarray(material["E"] * material["S"], float)[..., None] / legs
        rot = np.broadcast_to(np.asarray(material["EI"], float)[..., None], ax.shape)
        return np.concatenate([ax, rot], -1)

    def legs_layout(self):
        """Three legs from (c, 0, 0), (0, c, 0), (-c, 0, 0) in m_i0 to the same points in m_i1
        (drawing only: the legs' lengths are not these distances), a passive leg O_i -> o_i."""
        c, z = float(self.c), np.zeros(3)
        pts = [np.array([c, 0.0, 0.0]), np.array([0.0, c, 0.0]), np.array([-c, 0.0, 0.0])]
        return tuple(LegLayout(n, "UPS", True, p, p.copy()) for n, p in zip(self.leg_names, pts)) + \
            (LegLayout("z", "PS", False, z, z.copy()),)

    def sigma_min(self, poses):
        return np.ones(np.shape(poses)[:-1])

    @property
    def size(self):
        return self.c

    def pose_distance(self, a, b):
        return np.linalg.norm(np.asarray(a, float) - np.asarray(b, float), axis=-1) / self.c
