"""The 3-RPS type's compiled kernels as generic code finds them (:meth:`.module.Rps3.kernels`):
the all-modes FK stages of :mod:`._kernels` and ``arm_ik``, the compiled arm IK
(:mod:`._arm_ik`), each imported on first use (numba installed, extra ``fast``)."""


def __getattr__(name):
    if name == "arm_ik":
        from . import _arm_ik
        return _arm_ik
    from . import _kernels
    return getattr(_kernels, name)
