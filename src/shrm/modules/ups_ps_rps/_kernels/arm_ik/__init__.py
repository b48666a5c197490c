"""Compiled whole-arm inverse kinematics of arms of 2-UPS/PS+RPS modules (:func:`ik_batch`).

Reached only through the type: ``UpsPsRps.kernels().arm_ik`` (:meth:`shrm.modules.base.ModuleType.kernels`).
The algorithm is the one of :mod:`shrm.arm.ik.reference` (docs/ik.md), one target at a time:
projected Gauss-Newton steps of minimum weighted leg change on the 6 x 3n leg-to-end
Jacobian (built in O(n) from each module's 3x3 leg Jacobian), legs held at their stroke limits
by an active set, a line search on the squared task error.  A trial moves each module to the
first-order prediction of its pose and takes that pose's own legs (exact IK: the loop closures
hold by construction) where they lie within the strokes and no leg is held at a limit; any
other module is tracked by Newton to the clipped legs.  Either way a trial is refused where a
module's sigma_min falls below sing_tol or its correction is large beside its predicted move
(so each stays on its branch).

The stages, one file each:

- :mod:`.track` -- the modules one at a time: the tracking scratch, Newton to a module's legs,
  its leg Jacobian and sigma_min, the check of the start poses;
- :mod:`.task` -- the leg-to-end Jacobian and the task error;
- :mod:`.normal` -- the damped normal equations and the minimum-norm step;
- :mod:`.step` -- the active set, the secondary motion, the step cap, the blocking legs;
- :mod:`.trial` -- the trial step (pose step or Newton) and the line search;
- :mod:`.iterate` -- the iteration on one target and the batch (:func:`ik_batch`);
- :mod:`.checked` -- the one-call entry (:func:`ik_checked`) and the target check;
- :mod:`.entry` -- what the generic arm IK calls (:func:`constants`, :func:`solve`, :func:`fast`).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
from ....._numba_cache import guard

guard()

from ..frames import arm_frames, arm_frames_cs  # noqa: E402
from .checked import first_bad_target, ik_checked  # noqa: E402
from .entry import constants, fast, solve  # noqa: E402
from .iterate import _solve_one, ik_batch  # noqa: E402
from .normal import _factor, _gram, _min_norm_step  # noqa: E402
from .step import _blocking, _bounded_step, _limit_avoidance, _step_cap  # noqa: E402
from .task import _columns, _error, _rt  # noqa: E402
from .track import _CS, _DX, _F, _J, _JR, _JS, _X, _keep, _leg_jacobian, _scaled_sigma, _scratch, _start, _track  # noqa: E402
from .trial import _line_search, _pose_step, _trial  # noqa: E402

__all__ = ["arm_frames", "arm_frames_cs", "constants", "fast", "first_bad_target", "ik_batch", "ik_checked", "solve"]
