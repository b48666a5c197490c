"""python-flint (extra ``certify``), imported on first use only.

Everything of :mod:`.certify` reaches flint through :func:`flint_module`, so that shrm imports
without it and ``certify=True`` without it raises :class:`~shrm.errors.MissingExtraError`
naming the extra (``pip install "shrm[certify]"``).
"""
import importlib

from ....errors import MissingExtraError


def flint_module():
    """The ``flint`` module, or MissingExtraError naming the ``certify`` extra."""
    try:
        return importlib.import_module("flint")
    except ImportError as e:
        raise MissingExtraError("python-flint", "certify") from e
