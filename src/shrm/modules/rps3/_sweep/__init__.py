"""Compiled (numba) kernels of the 3-RPS sweep route (:mod:`shrm.modules.rps3.sweep`), one file
per stage:

- :mod:`.geometry` -- one module's frame, legs, leg Jacobian, 6x6 module Jacobian and
  sigma_min (the arithmetic of :mod:`..geometry`, :mod:`..jacobian`, one module at a time);
- :mod:`.modes` -- the working modes: the type's compiled continuation from home
  (:mod:`.._arm_ik.branch`, :meth:`Rps3.follow <shrm.modules.rps3.module.Rps3.follow>`) and
  the poses from the tables of working modes (Newton of :func:`.._arm_ik.branch._newton_cs`);
- :mod:`.cond` -- cond of the leg-to-end Jacobian from its 6 x 6 Gram matrix;
- :mod:`.arm` -- the frames of the chain, the deflection maps and the end stiffness of each
  sample.

Imported only when numba is installed (extra ``fast``).  Frames and units: :mod:`shrm.conventions`.
"""
from ...._numba_cache import guard

guard()
