"""A type's compiled ``arm_frames`` (and, for the fast redundancy loop, its ``local_rates``)
passed to a kernel as first-class functions, and kernels compiled once for them (the fast
redundancy loop :mod:`shrm.arm.redundancy._kernels.loop`, the follow-the-leader loop
:mod:`shrm.arm.follow._steps`).

A kernel that takes such a function as an argument of a fixed numba function type
(:func:`signature_of`) is compiled once and cached on disk for every type: its machine code calls
the function through an address, whatever type's function it is.  (A closure, or a dispatcher
typed as itself, would put a per-process identity into numba's cache key and compile the
kernel again in every process.)

A function is passed as a :class:`FunctionHandle`, an object of numba's wrapper-address
protocol (numba's documentation, "First-class function types"): numba reads its type from
``_numba_type_`` and its address from ``__wrapper_address__()`` (a few µs per call), where a
dispatcher passed as the argument is converted to the function type at every call (~50-130 µs
measured here, more than the rest of a small kernel's call).

Imported only when numba is installed (extra ``fast``).
"""
import numpy as np
from numba import njit, types, typeof

#: ndim of each argument of arm_frames(poses (A, n, dof), cos, sin of the twist angles (n,),
#: base2world, platform2world (A, n, 4, 4)), all float64, C-contiguous; returns nothing
FRAMES_SIGNATURE = (3, 1, 1, 4, 4)
#: ndim of each argument of local_rates(poses (n, dof), dR (n, dof, 9), dp (n, dof, 3)) (a
#: type's module rates, :meth:`shrm.modules.base.ModuleType.kernels`), float64, C-contiguous
RATES_SIGNATURE = (2, 3, 3)


def signature_of(ndims):
    """The numba signature of a function of C-contiguous float64 arrays of these ndims that
    returns nothing."""
    return types.none(*(types.Array(types.float64, d, "C") for d in ndims))


class FunctionHandle:
    """A compiled dispatcher as a first-class function of the signature ``ndims`` (the
    wrapper-address protocol); it keeps the dispatcher, whose machine code it points to."""

    def __init__(self, dispatcher, ndims=FRAMES_SIGNATURE):
        from numba.experimental.function_type import _get_wrapper_address

        self.dispatcher = dispatcher
        self._sig = signature_of(ndims)
        self._numba_type_ = types.FunctionType(self._sig)
        self._address = _get_wrapper_address(dispatcher, self._sig)

    def __wrapper_address__(self):
        return self._address

    def signature(self):
        return self._sig

    def __call__(self, *args):
        return self.dispatcher(*args)


_handles = {}


def function_handle(dispatcher, ndims=FRAMES_SIGNATURE):
    """The :class:`FunctionHandle` of ``dispatcher`` for signature ``ndims`` (one per
    dispatcher and signature, kept)."""
    key = (id(dispatcher), ndims)
    h = _handles.get(key)
    if h is None or h.dispatcher is not dispatcher:
        h = _handles[key] = FunctionHandle(dispatcher, ndims)
    return h


def type_key(a):
    """A cheap stand-in for ``numba.typeof(a)`` of arrays, scalars and (nested) tuples of them:
    equal keys give equal numba types."""
    if isinstance(a, tuple):
        return tuple(type_key(b) for b in a)
    if isinstance(a, np.ndarray):
        return a.dtype.str, a.ndim, a.flags.c_contiguous, a.flags.f_contiguous, a.flags.writeable
    return type(a)


def compiled_with_functions(py_func, cache, ndims, args):
    """``py_func`` (a kernel whose first len(ndims) arguments are first-class functions of
    those signatures) compiled for the types of ``args`` (its other arguments); kept in
    ``cache`` (a dict) per :func:`type_key` of ``args``, and in numba's disk cache."""
    key = type_key(args)
    kernel = cache.get(key)
    if kernel is None:
        sig = tuple(types.FunctionType(signature_of(d)) for d in ndims) + tuple(typeof(a) for a in args)
        kernel = cache[key] = njit(sig, cache=True)(py_func)
    return kernel


def call_with_functions(py_func, cache, functions, args):
    """``py_func(*handles, *args)`` compiled (:func:`compiled_with_functions`), ``functions`` a
    tuple of (dispatcher, ndims).  The kernel of the last call is tried first, without working
    out the argument types (numba refuses arguments that do not match its one signature before
    it runs anything: then the kernel for these types is looked up or compiled)."""
    handles = tuple(function_handle(d, nd) for d, nd in functions)
    last = cache.get(None)
    if last is not None:
        try:
            return last(*handles, *args)
        except TypeError as exc:
            if "No matching definition" not in str(exc):
                raise
    kernel = cache[None] = compiled_with_functions(py_func, cache, tuple(nd for _, nd in functions), args)
    return kernel(*handles, *args)


def call_with_frames(py_func, cache, dispatcher, args):
    """``py_func(handle of the frames' dispatcher, *args)`` compiled (:func:`call_with_functions`)."""
    return call_with_functions(py_func, cache, ((dispatcher, FRAMES_SIGNATURE),), args)
