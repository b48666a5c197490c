"""The 3-RPS type's compiled kernels as generic code finds them (:meth:`.module.Rps3.kernels`):
the all-modes FK stages of :mod:`._kernels` and ``arm_ik``, the compiled arm IK
(:mod:`._arm_ik`) and ``point_rows`` (:mod:`._kernels.point_rows`, the compiled inverse
dynamics'), each imported on first use (numba installed, extra ``fast``)."""


def __getattr__(name):
    if name == "arm_ik":
        from . import _arm_ik
        return _arm_ik
    if name == "point_rows":
        from ._kernels.point_rows import point_rows
        return point_rows
    from . import _kernels
    return getattr(_kernels, name)
