"""Compiled whole-arm inverse kinematics of arms of 6-UPS modules, and the compiled check of the
working modes (:mod:`.branch`).

Reached only through the type: ``Hexapod.kernels().arm_ik`` (:meth:`shrm.modules.base.ModuleType.kernels`).
The algorithm is the one of :mod:`shrm.arm.ik.reference` (docs/ik.md) and of the 3-RPS kernel
(:mod:`shrm.modules.rps3._arm_ik`), with the 2-UPS/PS+RPS kernel's task error and target check;
the module's own kinematics are this folder's, on the compiled tracking of :mod:`.._kernels.track`:

- :mod:`.kin` -- one module: record (frame, legs, twist-form Jacobian), sigma_min, pose rates;
- :mod:`.chain` -- the arm's frames and the leg-to-end Jacobian;
- :mod:`.step` -- the minimum-norm step, the active set and the secondary motion for six legs;
- :mod:`.trial` -- tracking, the start check, the trial step and the line search;
- :mod:`.iterate` -- the iteration on one target and the batch (:func:`ik_batch`);
- :mod:`.checked` -- the one-call entry (:func:`ik_checked`);
- :mod:`.entry` -- what the generic arm IK calls (:func:`constants`, :func:`solve`, :func:`fast`,
  :func:`check_branch`);
- :mod:`.branch` -- the working-mode check (the continuation from home).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
from ...._numba_cache import guard

guard()

from .entry import check_branch, constants, fast, first_bad_target, solve  # noqa: E402
from .iterate import ik_batch  # noqa: E402

__all__ = ["check_branch", "constants", "fast", "first_bad_target", "ik_batch", "solve"]
