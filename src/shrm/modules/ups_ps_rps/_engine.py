"""This type's compiled kernels for an engine: :mod:`._kernels` under numba, None under numpy."""
from ...engine import resolve


def kernels(engine):
    """The kernel module :mod:`shrm.modules.ups_ps_rps._kernels` for ``engine`` (as
    :func:`shrm.engine.resolve` takes it), or None for the numpy path."""
    if resolve(engine) == "numpy":
        return None
    from . import _kernels

    return _kernels
