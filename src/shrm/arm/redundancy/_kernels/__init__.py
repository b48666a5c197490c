"""Compiled (numba) kernels of the fast route of :func:`~shrm.arm.redundancy.arm_ik_redundant`
(docs/redundancy.md, "Method: the fast route"), one file per stage:

- :mod:`.shapes` -- signed distances of points, segments and discs from the scene's primitive
  obstacles (sphere, capsule, box, half-space) and from each other, closed forms or golden
  sections (lower bounds);
- :mod:`.pairs` -- every (body primitive, obstacle) and (primitive, primitive) pair of the
  arm's body at one pose: clearance, witness points, normal, and its gradient row;
- :mod:`.kinematics` -- from the frames of the arm at its poses and each module's transform's
  rates (the type's ``local_rates``, or central differences of the frames at poses moved by
  -/+ h, one coordinate of every module at a time): each module's twist per pose rate, the
  task Jacobian and error, the actuated legs and their Jacobians;
- :mod:`.qp` -- the null-space least-distance QP (Hildreth's dual coordinate ascent) and the
  minimum-norm Newton step;
- :mod:`.evaluate` -- all of the above at one pose in one call;
- :mod:`.trial`, :mod:`.loop` -- the whole null-space iteration in one call, the type's frames
  and rates through first-class functions (:mod:`shrm.numerics._kernels.first_class`).

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
from ...._numba_cache import guard

guard()

from .evaluate import LAYOUT, SCRATCH, evaluate, perturbed  # noqa: E402
from .kinematics import no_local_rates  # noqa: E402
from .pairs import WIT  # noqa: E402
from .qp import gauss_newton_metric, min_norm_step, null_space_qp  # noqa: E402
from .shapes import BC, BOUND, BOX, CAPSULE, E1, HALFSPACE, KIND, P, Q, RAD, ROT, ROW, SPHERE  # noqa: E402

__all__ = ["BC", "BOUND", "BOX", "CAPSULE", "E1", "HALFSPACE", "KIND", "LAYOUT", "P", "Q", "RAD", "ROT", "ROW", "SCRATCH",
           "SPHERE", "WIT", "evaluate", "gauss_newton_metric", "min_norm_step", "no_local_rates", "null_space_qp",
           "perturbed"]
