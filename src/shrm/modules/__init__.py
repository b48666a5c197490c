"""Parallel module types (one folder each) and their registry, keyed by the config's ``type``."""
from ..errors import ShrmError
from .base import ModuleType
from .ups_ps_rps.module import UpsPsRps
from .rps3.module import Rps3
from .hexapod.module import Hexapod

#: the module types by their config ``type`` string
MODULE_TYPES = {UpsPsRps.type_name: UpsPsRps, Rps3.type_name: Rps3, Hexapod.type_name: Hexapod}

#: the ``type`` of a module when the config gives none
DEFAULT_MODULE_TYPE = UpsPsRps.type_name


def module_type(name, where="type"):
    """The :class:`ModuleType` subclass registered as ``name``.

    Raises
    ------
    ShrmError
        ``name`` is no known type; the message names ``where`` (e.g. the config key) and the
        known types.
    """
    try:
        return MODULE_TYPES[name]
    except (KeyError, TypeError):
        known = ", ".join(repr(k) for k in MODULE_TYPES)
        raise ShrmError(f"{where}: unknown module type {name!r} (known: {known})") from None


__all__ = ["DEFAULT_MODULE_TYPE", "MODULE_TYPES", "ModuleType", "UpsPsRps", "module_type"]
