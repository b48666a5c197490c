"""shrm: kinematics, velocity, statics and stiffness of n(2-UPS/PS+RPS) hyper-redundant arms.

Core API (numpy and scipy only; numba, the ``fast`` extra, adds compiled kernels; frames and
units in :mod:`shrm.conventions`):

- :func:`module_ik`, :func:`module_fk_all`, :func:`module_fk_track` -- one module
- :func:`arm_fk` -- the whole arm's frames; :func:`arm_ik` -- leg lengths for an end pose (docs/ik.md);
  :func:`arm_ik_redundant` -- the same, clear of obstacles and best for secondary objectives (docs/redundancy.md)
  and :func:`follow_the_leader` -- an insertion along a curve, the body following the tip
- :func:`module_jacobian`, :func:`arm_velocity` -- velocities
- :func:`arm_statics` -- forces, deflections, compliance and stiffness
- :class:`Arm` of module objects (:class:`UpsPsRps`, any :class:`ModuleType`) and twist angles:
  :func:`arm_fk_modules`, :func:`arm_velocity_modules`, :func:`arm_statics_modules`,
  :func:`deflection_maps_modules`
- :func:`use_engine` -- the engine of every call without ``engine=`` (:mod:`shrm.engine`)
- :func:`load_config`, :func:`solve_arm` -- the config file and the ``shrm solve`` engine
- :func:`open_map` -- a workspace / stiffness map written by ``shrm sweep`` (extra ``sweep``, docs/maps.md)

``import shrm`` imports nothing else: each public name is imported from its module on first use
(PEP 562 ``__getattr__``), so the command line starts at once and ``shrm.<name>`` still works for
every name of ``__all__``.
"""
from importlib import import_module as _import_module

__version__ = "0.1.0"

#: the module of each public name (imported on first use)
_PUBLIC = {
    ".arm.fk": ("ArmFrames", "arm_fk_modules"),
    ".arm.follow": ("follow_the_leader",),
    ".arm.ik": ("ArmIK", "arm_ik"),
    ".arm.model": ("Arm",),
    ".arm.redundancy": ("RedundantIK", "arm_ik_redundant"),
    ".arm.solve": ("ArmSolution", "solve_arm"),
    ".arm.statics": ("ArmStatics", "arm_statics_modules", "deflection_maps_modules"),
    ".arm.velocity": ("ArmVelocity", "arm_velocity_modules", "module_to_end"),
    ".dynamics": ("ArmInertia", "InverseDynamics", "inverse_dynamics"),
    ".dynamics.forward": ("ForwardDynamics", "forward_dynamics"),
    ".engine": ("use_engine",),
    ".errors": ("MissingExtraError", "NoRealModeError", "ShrmError", "SingularityError"),
    ".io.config": ("ArmConfig", "ModuleConfig", "load_config", "parse_config"),
    ".modules.base": ("ModuleType",),
    ".modules.ups_ps_rps.arm": ("arm_fk", "arm_statics", "arm_velocity", "deflection_maps", "forward_velocity",
                                "inverse_velocity"),
    ".modules.ups_ps_rps.fk_all": ("module_fk_all",),
    ".modules.ups_ps_rps.ik": ("leg_jacobian", "module_ik"),
    ".modules.ups_ps_rps.jacobian": ("module_jacobian",),
    ".modules.ups_ps_rps.module": ("UpsPsRps",),
    ".modules.ups_ps_rps.polynomial": ("polynomial_roots",),
    ".modules.ups_ps_rps.result": ("ModuleFKResult", "ModuleTrackResult"),
    ".modules.ups_ps_rps.springs": ("spring_stiffness",),
    ".modules.ups_ps_rps.track": ("module_fk_track",),
    ".sweep.map": ("open_map",),
}
_MODULE_OF = {name: module for module, names in _PUBLIC.items() for name in names}

__all__ = sorted(_MODULE_OF)


def __getattr__(name):
    """A public name, imported from its module on first use (then kept in this module)."""
    module = _MODULE_OF.get(name)
    if module is None:
        raise AttributeError(f"module 'shrm' has no attribute {name!r}")
    value = getattr(_import_module(module, __name__), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))
