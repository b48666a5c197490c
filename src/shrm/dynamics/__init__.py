"""Dynamics of arms of parallel modules: the inertia model (:mod:`.inertia`) and the inverse
dynamics (:mod:`.inverse`), O(n) through the module interface.  docs/dynamics.md."""
from .forward import ForwardDynamics, forward_dynamics
from .inertia import GRAVITY_DEFAULT, ArmInertia, Body, Leg, ModuleInertia
from .inverse import PARTS, InverseDynamics, inverse_dynamics

__all__ = ["ArmInertia", "Body", "GRAVITY_DEFAULT", "InverseDynamics", "Leg", "ModuleInertia", "PARTS",
           "inverse_dynamics"]
__all__ += ["ForwardDynamics", "forward_dynamics"]
