"""Compiled (numba) kernels of the 3-RPS sweep route (:mod:`shrm.modules.rps3.sweep`), one file
per stage:

- :mod:`.geometry` -- one module's frame, legs, leg Jacobian, 6x6 module Jacobian, Newton on
  the leg equations and sigma_min (the arithmetic of :mod:`..geometry`, :mod:`..jacobian`,
  :mod:`..polish`, one module at a time);
- :mod:`.modes` -- the continuation from home (:meth:`ModuleType.continuation
  <shrm.modules.base.ModuleType.continuation>` with :meth:`~shrm.modules.base.ModuleType.follow`'s
  steps of :func:`..track.fk_track`) and the poses from the tables of working modes;
- :mod:`.arm` -- the frames of the chain, the deflection maps and the end stiffness of each
  sample.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
from ...._numba_cache import guard

guard()
