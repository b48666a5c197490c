"""shrm: kinematics, velocity, statics and stiffness of n(2-UPS/PS+RPS) hyper-redundant arms.

Core API (numpy and scipy only; numba, the ``fast`` extra, adds compiled kernels; frames and
units in :mod:`shrm.conventions`):

- :func:`module_ik`, :func:`module_fk_all`, :func:`module_fk_track` -- one module
- :func:`arm_fk` -- the whole arm's frames; :func:`arm_ik` -- leg lengths for an end pose (docs/ik.md)
- :func:`module_jacobian`, :func:`arm_velocity` -- velocities
- :func:`arm_statics` -- forces, deflections, compliance and stiffness
- :class:`Arm` of module objects (:class:`UpsPsRps`, any :class:`ModuleType`) and twist angles:
  :func:`arm_fk_modules`, :func:`arm_velocity_modules`, :func:`arm_statics_modules`,
  :func:`deflection_maps_modules`
- :func:`use_engine` -- the engine of every call without ``engine=`` (:mod:`shrm.engine`)
- :func:`load_config`, :func:`solve_arm` -- the config file and the ``shrm solve`` engine
- :func:`open_map` -- a workspace / stiffness map written by ``shrm sweep`` (extra ``sweep``, docs/maps.md)
"""
from .arm.fk import ArmFrames, arm_fk, arm_fk_modules
from .arm.ik import ArmIK, arm_ik
from .arm.model import Arm
from .arm.solve import ArmSolution, solve_arm
from .arm.statics import ArmStatics, arm_statics, arm_statics_modules, deflection_maps, deflection_maps_modules
from .arm.velocity import (ArmVelocity, arm_velocity, arm_velocity_modules, forward_velocity, inverse_velocity,
                           module_to_end)
from .engine import use_engine
from .errors import MissingExtraError, NoRealModeError, ShrmError, SingularityError
from .io.config import ArmConfig, ModuleConfig, load_config, parse_config
from .modules.base import ModuleType
from .modules.ups_ps_rps.fk_all import module_fk_all
from .modules.ups_ps_rps.ik import leg_jacobian, module_ik
from .modules.ups_ps_rps.jacobian import module_jacobian
from .modules.ups_ps_rps.module import UpsPsRps
from .modules.ups_ps_rps.polynomial import polynomial_roots
from .modules.ups_ps_rps.result import ModuleFKResult, ModuleTrackResult
from .modules.ups_ps_rps.springs import spring_stiffness
from .modules.ups_ps_rps.track import module_fk_track
from .sweep.map import open_map

__version__ = "0.1.0"

__all__ = [
    "Arm", "ArmConfig", "ArmFrames", "ArmIK", "ArmSolution", "ArmStatics", "ArmVelocity", "MissingExtraError", "ModuleConfig",
    "ModuleFKResult", "ModuleTrackResult", "ModuleType", "NoRealModeError", "ShrmError", "SingularityError",
    "UpsPsRps", "arm_fk", "arm_fk_modules", "arm_ik", "arm_statics", "arm_statics_modules", "arm_velocity",
    "arm_velocity_modules", "deflection_maps", "deflection_maps_modules", "forward_velocity", "inverse_velocity",
    "leg_jacobian", "load_config", "module_fk_all", "module_fk_track", "module_ik", "module_jacobian",
    "module_to_end", "open_map", "parse_config", "polynomial_roots", "solve_arm", "spring_stiffness", "use_engine",
]
