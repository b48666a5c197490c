"""Compile a shared function (:mod:`shrm.numerics.primitives`) for the kernels.

:func:`compiled` makes a copy of the function with the scalar definitions of the primitives
(and compiled versions of the shared functions it calls) in its globals, and compiles that
copy with numba.  The code object is the original's, so numba caches it under the original
source file (:mod:`shrm._numba_cache` keeps that cache consistent).

Imported only when numba is installed (extra ``fast``).
"""
import math
import types

from numba import njit


@njit(cache=True, inline="always")
def _select(c, a, b):
    return a if c else b


@njit(cache=True, inline="always")
def _logical_not(c):
    return not c


#: the scalar definitions of the primitives (the names of shrm.numerics.primitives.PRIMITIVES)
SCALAR = {"select": _select, "fmax": max, "fmin": min, "sqrt": math.sqrt, "atan2": math.atan2,
          "isfinite": math.isfinite, "logical_not": _logical_not}


def compiled(fn, *, inline="never", error_model="python", **callees):
    """numba-compiled ``fn`` for scalars: the primitives bound to their scalar definitions,
    each keyword ``name=compiled_function`` binding a shared function that ``fn`` calls."""
    g = dict(fn.__globals__)
    g.update(SCALAR)
    g.update(callees)
    f = types.FunctionType(fn.__code__, g, fn.__name__, fn.__defaults__, fn.__closure__)
    f.__qualname__ = fn.__qualname__
    f.__module__ = fn.__module__
    f.__doc__ = fn.__doc__
    return njit(cache=True, inline=inline, error_model=error_model)(f)
