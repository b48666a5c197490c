"""python-flint (extra ``certify``), imported on first use only (``engine="flint"``)."""
import importlib

from ....errors import MissingExtraError


def flint_module():
    """The ``flint`` module, or MissingExtraError naming the ``certify`` extra."""
    try:
        return importlib.import_module("flint")
    except ImportError as e:
        raise MissingExtraError("python-flint", "certify") from e
