"""Compiled 3-RPS forward kinematics (numba): the whole chain of :func:`..fk_all.fk_all`, from
the sides' coefficients to the deduplicated, counted modes, in one kernel over the batch
(:func:`.fk.fk_batch`), and its stages (:func:`w_roots`: the 8 roots w of each module;
:func:`polish`: modes of given roots t1, one at a time).  Stages: :mod:`.coefficients`, :mod:`.roots`,
:mod:`.legs`, :mod:`.polish_lanes` (the batch's polish, many candidates at once), :mod:`.modes`, :mod:`.fk`.
"""
from ...._numba_cache import guard

guard()

from .coefficients import sides as _sides, w_coefficients  # noqa: E402
from .fk import fk_batch, w_roots  # noqa: E402
from .legs import _max_abs, _side_line, ik as _ik, polish, residual as _residual, solve3 as _solve3  # noqa: E402
from .roots import aberth as _aberth  # noqa: E402

#: the names the single-file version of this package had, for code that imports them from here
__all__ = ["fk_batch", "polish", "w_coefficients", "w_roots", "_aberth", "_ik", "_max_abs", "_residual", "_side_line",
           "_sides", "_solve3"]
