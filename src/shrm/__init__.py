"""shrm: kinematics, velocity, statics and stiffness of n(2-UPS/PS+RPS) hyper-redundant arms.

Core API (numpy and scipy only; numba, the ``fast`` extra, adds compiled kernels; frames and
units in :mod:`shrm.conventions`):

- :func:`module_ik`, :func:`module_fk_all`, :func:`module_fk_track` -- one module
- :func:`arm_fk` -- the whole arm's frames
- :func:`module_jacobian`, :func:`arm_velocity` -- velocities
- :func:`arm_statics` -- forces, deflections, compliance and stiffness
- :func:`load_config`, :func:`solve_arm` -- the config file and the ``shrm solve`` engine
"""
from .arm import ArmFrames, arm_fk
from .config import ArmConfig, ModuleConfig, load_config, parse_config
from .errors import MissingExtraError, NoRealModeError, ShrmError, SingularityError
from .module_fk import ModuleFKResult, ModuleTrackResult, module_fk_all, module_fk_track, polynomial_roots
from .module_ik import leg_jacobian, module_ik
from .solve import ArmSolution, solve_arm
from .stiffness import ArmStatics, arm_statics, deflection_maps, spring_stiffness
from .velocity import arm_velocity, forward_velocity, inverse_velocity, module_jacobian, module_to_end

__version__ = "0.1.0"

__all__ = [
    "ArmConfig", "ArmFrames", "ArmSolution", "ArmStatics", "MissingExtraError", "ModuleConfig",
    "ModuleFKResult", "ModuleTrackResult", "NoRealModeError", "ShrmError", "SingularityError",
    "arm_fk", "arm_statics", "arm_velocity", "deflection_maps", "forward_velocity",
    "inverse_velocity", "leg_jacobian", "load_config", "module_fk_all", "module_fk_track",
    "module_ik", "module_jacobian", "module_to_end", "parse_config", "polynomial_roots",
    "solve_arm", "spring_stiffness",
]
