"""Compiled (numba) kernels of the 6-UPS hexapod, for the numba engine: Newton tracking with
its sigma_min (:mod:`.track`), and ``arm_ik``, the compiled arm IK (:mod:`.._arm_ik`, imported
on first use).  Imported only through :meth:`..module.Hexapod.kernels` (numba installed, extra
``fast``)."""
from ...._numba_cache import guard

guard()


def __getattr__(name):
    if name == "arm_ik":
        from .. import _arm_ik
        return _arm_ik
    raise AttributeError(name)
