"""Which engine runs the hot paths: the compiled kernels (numba, extra ``fast``) or numpy.

Every batched public function takes ``engine=None``, one of:

- ``None`` -- the current default: ``"auto"``, unless a :func:`use_engine` block set another;
- ``"auto"`` -- the kernels when numba is installed, numpy otherwise;
- ``"numba"`` -- the kernels; raises :class:`~shrm.errors.MissingExtraError` naming the extra
  when numba is missing;
- ``"numpy"`` -- the numpy engine.

What the numpy engine is (decided; docs/architecture.md, "Two engines"): the *reference
oracle*.  It runs the same formulas as the kernels -- the leg equations, candidates, root
tests, Newton step with its regularity test and cap, pose distance, rotation, Jacobian rows
are single functions both engines run (:mod:`shrm.numerics.primitives`,
tests/test_shared_arithmetic.py) -- with the same thresholds (:mod:`shrm.tolerances`), and
with deliberately simpler control flow of its own, documented in each module type's folder
(``modules/<type>/``, e.g. its numpy forward kinematics).  The kernels' shortcuts are what it
checks.  A type's kernels are the type's (:meth:`shrm.modules.base.ModuleType.kernels`); this
module only decides which engine runs.

Both give the same modes, flags and shapes, and agree to rounding
(tests/test_batch_kernels.py, tests/test_batch_clusters.py).  Every result records the engine that made it (its
``engine`` field, ``"numba"`` or ``"numpy"``: :func:`resolve`).  Timings: docs/performance.md.
"""
import contextlib
import contextvars
import importlib.util
import sys

from .errors import MissingExtraError, ShrmError

ENGINES = ("auto", "numba", "numpy")

#: the engine that ``engine=None`` means; set only by :func:`use_engine` (per thread and
#: per asyncio task, as context variables are)
_DEFAULT = contextvars.ContextVar("shrm_engine", default="auto")


def numba_available():
    """True when numba can be imported (the ``fast`` extra is installed and works)."""
    if "numba" in sys.modules:  # imported before (a failed import leaves no entry)
        return True
    if importlib.util.find_spec("numba") is None:
        return False
    try:
        import numba  # noqa: F401
    except ImportError:  # installed but broken (e.g. built for another numpy)
        return False
    return True


def resolve(engine=None):
    """The engine that runs a call: ``"numba"`` or ``"numpy"``.

    Parameters
    ----------
    engine : {None, "auto", "numba", "numpy"}
        None is the current default (``"auto"`` unless inside :func:`use_engine`).

    Returns
    -------
    str
        ``"numba"`` or ``"numpy"``.

    Raises
    ------
    ShrmError
        ``engine`` is not one of :data:`ENGINES` (or None).
    MissingExtraError
        ``engine`` is ``"numba"`` and numba is not installed (extra ``fast``).
    """
    if engine is None:
        engine = _DEFAULT.get()
    if not isinstance(engine, str) or engine not in ENGINES:
        raise ShrmError(f"engine must be one of {ENGINES} or None, got {engine!r}")
    if engine == "numpy":
        return "numpy"
    if numba_available():
        return "numba"
    if engine == "numba":
        raise MissingExtraError("numba", "fast")
    return "numpy"


@contextlib.contextmanager
def use_engine(name):
    """Make ``name`` the engine of every call with ``engine=None`` inside the ``with`` block.

    Blocks nest (the innermost wins) and end by restoring the previous default; an explicit
    ``engine=`` argument still wins.  The default lives in a context variable, so threads and
    asyncio tasks each have their own.

    Parameters
    ----------
    name : {"auto", "numba", "numpy"}
        The default engine inside the block.

    Returns
    -------
    context manager
        Restores the previous default on exit.

    Raises
    ------
    ShrmError, MissingExtraError
        As :func:`resolve` (checked on entering the block).
    """
    if name is None:
        raise ShrmError(f"use_engine: name must be one of {ENGINES}, got None")
    resolve(name)
    token = _DEFAULT.set(name)
    try:
        yield
    finally:
        _DEFAULT.reset(token)

