"""Independent checks of shrm with simulation engines (the ``verify`` extra).

- MuJoCo (:mod:`.mujoco_check`): the arm as a closed-loop multibody model (:mod:`.mjcf`),
  settled to its loop closure from shrm's working pose; platform poses and twists compared.
- OpenSees (:mod:`.opensees_check`): the arm as a linear-elastic frame with joint releases;
  stiffness, deformation and leg forces compared.
- Bertini 2 (:mod:`.bertini_check`): every module's leg polynomials solved by homotopy
  continuation; the real solutions must be shrm's assembly modes, as many and as close.

No engine is imported until a check runs; a missing one raises
:class:`~shrm.errors.MissingExtraError` (``pip install 'shrm[verify]'``).
"""
from .mjcf import ArmMjcf, arm_mjcf, solution_mjcf
from .report import Bounds, VerifyReport
from .run import verify_arm

__all__ = ["ArmMjcf", "Bounds", "VerifyReport", "arm_mjcf", "solution_mjcf", "verify_arm"]
