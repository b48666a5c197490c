"""Lazy imports of the verification engines (MuJoCo, OpenSeesPy, Bertini 2).

The core never imports these; every function in :mod:`shrm.verify` that needs an engine
calls one of these first.  A missing engine raises
:class:`~shrm.errors.MissingExtraError` naming the ``verify`` extra; there is no fallback.
"""
from ..errors import MissingExtraError, ShrmError
from ._quiet import mute_exit_banner


def import_mujoco():
    """Return the ``mujoco`` module or raise MissingExtraError("mujoco", "verify")."""
    try:
        import mujoco
    except ImportError as e:
        raise MissingExtraError("mujoco", "verify") from e
    return mujoco


def import_opensees():
    """Return ``openseespy.opensees`` or raise MissingExtraError("openseespy", "verify").

    OpenSeesPy's Linux wheel links the system BLAS; when the package is installed but that
    library is missing it raises RuntimeError at import, reported here as a ShrmError that
    names the system package.  Importing it registers :func:`~._quiet.mute_exit_banner`
    (OpenSeesPy prints "Process 0 Terminating" on descriptor 2 at interpreter exit).
    """
    try:
        import openseespy.opensees as ops
    except ImportError as e:
        raise MissingExtraError("openseespy", "verify") from e
    except RuntimeError as e:
        raise ShrmError(f"openseespy is installed but cannot load ({e}); it needs the system "
                        "BLAS library (Debian/Ubuntu: apt-get install libblas3)") from None
    mute_exit_banner()
    return ops


def import_bertini():
    """Return the ``bertini`` module (PyPI ``bertini2``) or raise MissingExtraError("bertini2", "verify")."""
    try:
        import bertini
    except ImportError as e:
        raise MissingExtraError("bertini2", "verify") from e
    return bertini
