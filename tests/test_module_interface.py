"""A second module type behind the module interface (shrm.modules.base.ModuleType): an arm of
modules that are not 2-UPS/PS+RPS goes through the arm functions by the interface alone."""
from dataclasses import dataclass

import numpy as np
import pytest

from shrm.arm.fk import arm_fk_modules
from shrm.arm.model import Arm
from shrm.engine import numba_available
from shrm.modules.base import ModuleType


@dataclass(frozen=True)
class TranslationStage(ModuleType):
    """A toy 3-DOF module: three orthogonal prismatic legs; the pose (x, y, z) (m) is the
    platform's offset in the base frame, the legs equal it, no rotation."""

    reach: float = 1.0
    type_name = "translation stage (test)"
    dof = 3

    @classmethod
    def from_config(cls, module_config):
        raise NotImplementedError

    def home_pose(self, legs):
        return np.asarray(legs, float)

    def ik(self, poses):
        return np.asarray(poses, float)

    def fk_all(self, legs, **kw):
        raise NotImplementedError

    def fk_track(self, legs, start, **kw):
        raise NotImplementedError

    def transform(self, poses):
        poses = np.asarray(poses, float)
        T = np.broadcast_to(np.eye(4), poses.shape[:-1] + (4, 4)).copy()
        T[..., :3, 3] = poses
        return T

    def jacobian(self, poses, *, engine=None):
        raise NotImplementedError

    def spring_stiffness(self, legs, poses, material):
        raise NotImplementedError

    @property
    def size(self):
        return self.reach

    def pose_distance(self, a, b):
        return np.max(np.abs(np.asarray(a) - np.asarray(b)), -1) / self.reach


@pytest.mark.parametrize("engine", ["numpy", "numba"])
def test_an_arm_of_another_type_uses_its_own_transforms(engine):
    """The compiled arm frames compute 2-UPS/PS+RPS transforms only: a type that does not say
    ``compiled_transform`` (the interface's default) gets the product of its own transforms
    under either engine."""
    if engine == "numba" and not numba_available():
        pytest.skip("numba not installed (extra fast)")
    assert TranslationStage.compiled_transform is False
    arm = Arm((TranslationStage(), TranslationStage(), TranslationStage()), (0.0, np.pi / 2, 0.0))
    assert not arm.compiled_transform
    poses = np.array([[0.1, 0.2, 0.3], [0.4, 0.0, 0.0], [0.0, 0.0, 0.5]])
    frames = arm_fk_modules(arm, poses, engine=engine)
    # module 2's base is turned by 90 deg about z: its x offset points along the base's y
    np.testing.assert_allclose(frames.end_position, [0.1, 0.6, 0.8], rtol=0, atol=1e-15)
    np.testing.assert_allclose(frames.end_rotation, [[0, -1, 0], [1, 0, 0], [0, 0, 1]], rtol=0, atol=1e-15)
