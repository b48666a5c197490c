"""Paths of the end platform and of the whole arm (docs/ik.md, "Paths").

- :mod:`.targets` -- :func:`line_poses`, :func:`circle_poses`: sampled target paths in m_10
- :mod:`.path` -- :func:`arm_path`: every sample solved by :func:`shrm.arm.ik.arm_ik` from the
  one before; :func:`leg_path`: the same result for legs and poses given directly; :class:`ArmPath`
- :mod:`.timing` -- the time scaling under the legs' rate limits, and derivatives at the samples
- :mod:`.continuity` -- no branch change, no leg faster than its limit, per sample
- :mod:`.io` -- CSV and JSON files of an ArmPath
"""
from .path import ArmPath, arm_path, leg_path
from .targets import circle_poses, line_poses, pose_matrix, rpy_rotation
from .timing import end_twists, time_derivative, time_scaling

__all__ = ["ArmPath", "arm_path", "circle_poses", "end_twists", "leg_path", "line_poses", "pose_matrix",
           "rpy_rotation", "time_derivative", "time_scaling"]
