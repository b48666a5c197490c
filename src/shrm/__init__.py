"""shrm: kinematics, velocity, statics and stiffness of n(2-UPS/PS+RPS) hyper-redundant arms.

Core API (numpy and scipy only; numba, the ``fast`` extra, adds compiled kernels; frames and
units in :mod:`shrm.conventions`):

- :func:`module_ik`, :func:`module_fk_all`, :func:`module_fk_track` -- one module
- :func:`arm_fk` -- the whole arm's frames
- :func:`module_jacobian`, :func:`arm_velocity` -- velocities
- :func:`arm_statics` -- forces, deflections, compliance and stiffness
- :func:`load_config`, :func:`solve_arm` -- the config file and the ``shrm solve`` engine
"""
from .arm.fk import ArmFrames, arm_fk
from .arm.solve import ArmSolution, solve_arm
from .arm.statics import ArmStatics, arm_statics, deflection_maps
from .arm.velocity import arm_velocity, forward_velocity, inverse_velocity, module_to_end
from .errors import MissingExtraError, NoRealModeError, ShrmError, SingularityError
from .io.config import ArmConfig, ModuleConfig, load_config, parse_config
from .modules.ups_ps_rps.fk_all import module_fk_all
from .modules.ups_ps_rps.ik import leg_jacobian, module_ik
from .modules.ups_ps_rps.jacobian import module_jacobian
from .modules.ups_ps_rps.polynomial import polynomial_roots
from .modules.ups_ps_rps.result import ModuleFKResult, ModuleTrackResult
from .modules.ups_ps_rps.springs import spring_stiffness
from .modules.ups_ps_rps.track import module_fk_track

__version__ = "0.1.0"

__all__ = [
    "ArmConfig", "ArmFrames", "ArmSolution", "ArmStatics", "MissingExtraError", "ModuleConfig",
    "ModuleFKResult", "ModuleTrackResult", "NoRealModeError", "ShrmError", "SingularityError",
    "arm_fk", "arm_statics", "arm_velocity", "deflection_maps", "forward_velocity",
    "inverse_velocity", "leg_jacobian", "load_config", "module_fk_all", "module_fk_track",
    "module_ik", "module_jacobian", "module_to_end", "parse_config", "polynomial_roots",
    "solve_arm", "spring_stiffness",
]
