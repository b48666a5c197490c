"""Paths of the end platform and of the whole arm (docs/ik.md, "Paths").

- :mod:`.targets` -- :func:`line_poses`, :func:`circle_poses`: sampled target paths in m_10
- :mod:`.path` -- :func:`arm_path`: every sample solved by :func:`shrm.arm.ik.arm_ik` from the
  one before; :func:`leg_path`: the same result for legs and poses given directly; :class:`ArmPath`
- :mod:`.timing` -- the time scaling under the legs' rate limits, and derivatives at the samples
- :mod:`.continuity` -- no branch change, no leg faster than its limit, per sample
- :mod:`.io` -- CSV and JSON files of an ArmPath
- :mod:`.curves` -- :class:`LineCurve`, :class:`CircleCurve`, :class:`SplineCurve` (through waypoints),
  :class:`PolylineCurve`: the end frame anywhere along a curve
- :mod:`.clear_path` -- :func:`scene_path`: samples by arm_ik_redundant, clear of a scene at and between
  them (:mod:`shrm.scene.motion`); :mod:`.follow_along` -- :func:`follow_path`: by follow-the-leader
"""
from .curves import CircleCurve, LineCurve, PolylineCurve, SplineCurve
from .follow_along import follow_path
from .path import ArmPath, arm_path, leg_path
from .clear_path import ScenePath, scene_path
from .targets import circle_poses, line_poses, pose_matrix, rpy_rotation
from .timing import end_twists, time_derivative, time_scaling

__all__ = ["ArmPath", "CircleCurve", "LineCurve", "PolylineCurve", "ScenePath", "SplineCurve", "arm_path",
           "circle_poses", "follow_path", "scene_path", "end_twists", "leg_path", "line_poses", "pose_matrix",
           "rpy_rotation", "time_derivative", "time_scaling"]
