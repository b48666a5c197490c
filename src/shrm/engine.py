"""Which engine runs the hot paths: the compiled kernels (numba, extra ``fast``) or numpy.

``engine="auto"`` (the default of the functions that take it) uses the kernels when numba is
installed and numpy otherwise; both give the same modes, flags and shapes, and agree to
rounding (tests/test_batch_kernels.py).  ``engine="numba"`` requires the kernels and raises
:class:`~shrm.errors.MissingExtraError` naming the extra when numba is missing;
``engine="numpy"`` is the reference implementation.  Timings: docs/performance.md.
"""
import importlib.util

from .errors import MissingExtraError, ShrmError

ENGINES = ("auto", "numba", "numpy")


def numba_available():
    """True when numba can be imported (the ``fast`` extra is installed and works)."""
    if importlib.util.find_spec("numba") is None:
        return False
    try:
        import numba  # noqa: F401
    except ImportError:  # installed but broken (e.g. built for another numpy)
        return False
    return True


def kernels(engine="auto"):
    """The kernel module :mod:`shrm.modules.ups_ps_rps._kernels` for ``engine``, or None for the numpy path."""
    if engine not in ENGINES:
        raise ShrmError(f"engine must be one of {ENGINES}, got {engine!r}")
    if engine == "numpy":
        return None
    if not numba_available():
        if engine == "numba":
            raise MissingExtraError("numba", "fast")
        return None
    from .modules.ups_ps_rps import _kernels

    return _kernels
