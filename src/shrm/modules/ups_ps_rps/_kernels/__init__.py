"""Compiled (numba) kernels of the 2-UPS/PS+RPS module, one file per stage.

Imported only when numba is installed (extra ``fast``); :mod:`shrm.engine` decides.  The
kernels loop over the flattened batch, single-threaded, one module at a time, except where
SIMD pays: the roots in w and the tracking Newton iteration run on lanes of modules, the
polish of a module's roots in loops over its roots; every lane computes what the module
alone would (same operations, same bits).  The stages:

- :mod:`.coeffs` -- coefficients of the degree-12 polynomial in w = (Z/L)**2 (generated,
  :mod:`.._generated.kernel_coeffs`), CHUNK modules at a time;
- :mod:`.roots` -- its 12 roots by the Aberth-Ehrlich iteration on LANES modules side by side;
- :mod:`.pairs` -- conjugate pairing, Z = +/- sqrt(w) L, the sort order of the roots;
- :mod:`.candidates` -- back-substitution (Eqs. 7a-7b) of real roots to candidate poses;
- :mod:`.polish` -- Newton on the raw leg equations (Eq. 5);
- :mod:`.modes` -- everything of one module after its roots (jobs, polish, mirrors, triggers);
- :mod:`.careful` -- the careful path for degenerate data;
- :mod:`.count` -- duplicates dropped, count_certain and near_singular (:mod:`..count`);
- :mod:`.fk_all` -- the batch driver (:func:`fk_all`, :func:`fk_all_from_w`; :func:`poly_roots`, the
  lane roots of given polynomials, for modules with long legs);
- :mod:`.track` -- tracking Newton in lanes (:func:`fk_track`);
- :mod:`.jacobian` -- module Jacobians (Eq. 26 corrected);
- :mod:`.arm_ik` -- the whole-arm IK of arms of these modules (what ``kernels().arm_ik``
  gives the generic :mod:`shrm.arm.ik`);
- :mod:`.point_rows` -- the Jacobian's point rows (what ``kernels().point_rows`` gives
  :mod:`shrm.dynamics.compiled`);
- :mod:`.rates` -- each module's transform's rates per pose coordinate (what
  ``kernels().local_rates`` gives the fast redundancy route);
- :mod:`.singularity` -- leg Jacobians and the sigma_min and det of the scaled ones
  (:func:`leg_jacobians`, :func:`leg_regularity`).

Frames and units: :mod:`shrm.conventions`.
"""
from ...._numba_cache import guard

guard()

from .frames import arm_frames  # noqa: E402
from ....numerics._kernels.linalg import conds, solve_small  # noqa: E402
from .coeffs import coefficients  # noqa: E402
from .count import count_flags  # noqa: E402
from .fk_all import OK, ROOTS_FAILED, fk_all, fk_all_from_w, poly_roots  # noqa: E402
from .jacobian import jacobians  # noqa: E402
from .singularity import leg_jacobians, leg_regularity  # noqa: E402
from .track import fk_track  # noqa: E402
from . import arm_ik  # noqa: E402  (the compiled arm IK: ModuleType.kernels)
from .point_rows import point_rows  # noqa: E402  (the compiled inverse dynamics' point rows)
from .rates import local_rates  # noqa: E402  (the fast redundancy route's module rates)

__all__ = ["OK", "ROOTS_FAILED", "arm_frames", "arm_ik", "coefficients", "conds", "count_flags", "fk_all", "fk_all_from_w", "fk_track",
           "poly_roots",
           "jacobians", "leg_jacobians", "leg_regularity", "local_rates", "point_rows", "solve_small"]
