"""Compiled (numba) kernels of the 6-UPS hexapod, for the numba engine: Newton tracking with
its sigma_min (:mod:`.track`).  Imported only through :meth:`..module.Hexapod.kernels` (numba
installed, extra ``fast``)."""
from ...._numba_cache import guard

guard()
