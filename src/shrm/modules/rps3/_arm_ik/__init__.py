"""Compiled whole-arm inverse kinematics of arms of 3-RPS modules, and the compiled check of
the working modes (:mod:`.branch`).

Reached only through the type: ``Rps3.kernels().arm_ik`` (:meth:`shrm.modules.base.ModuleType.kernels`,
:mod:`shrm.modules.rps3.compiled`).  The algorithm is the one of :mod:`shrm.arm.ik.reference`
(docs/ik.md) and of the 2-UPS/PS+RPS kernel (:mod:`shrm.modules.ups_ps_rps._kernels.arm_ik`),
whose type-free stages it shares (the minimum-norm step, the active set, the secondary motion,
the task error, the target check); the module's own kinematics are this folder's:

- :mod:`.kin` -- one module: frame (with the parasitic x, y, yaw), legs, twist map, leg
  Jacobian, sigma_min, Newton;
- :mod:`.chain` -- the arm's frames and the leg-to-end Jacobian;
- :mod:`.trial` -- tracking, the start check, the trial step and the line search;
- :mod:`.iterate` -- the iteration on one target and the batch (:func:`ik_batch`);
- :mod:`.checked` -- the one-call entry (:func:`ik_checked`);
- :mod:`.entry` -- what the generic arm IK calls (:func:`constants`, :func:`solve`, :func:`fast`,
  :func:`check_branch`);
- :mod:`.branch` -- the working-mode codes (the continuation from home).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
from ...._numba_cache import guard

guard()

from .entry import check_branch, constants, fast, first_bad_target, solve  # noqa: E402
from .iterate import ik_batch  # noqa: E402

__all__ = ["check_branch", "constants", "fast", "first_bad_target", "ik_batch", "solve"]
