"""Strict JSON text of shrm's documents, fast.

:func:`dumps` gives exactly ``json.dumps(obj, indent=1, allow_nan=False)`` (the ``shrm solve
--json`` format) in a third of the time on large arms: the standard library encodes indented
output item by item in Python, while here a list of plain numbers is joined in one call.
Strict: a NaN or an infinity anywhere is a :class:`~shrm.errors.ShrmError` naming its key
path, never the bare ``NaN``/``Infinity`` tokens that strict JSON parsers reject.
"""
import json
import math

from ..errors import ShrmError

_encode_str = json.encoder.encode_basestring_ascii
_float_repr = float.__repr__


def _where(path):
    return "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in path).lstrip(".") or "the document"


def _number(x, path):
    if x != x or x in (math.inf, -math.inf):
        raise ShrmError(f"JSON output: {_where(path)} is {x!r}, not a finite number; "
                        "the input gives a result that overflows (check the sizes, material and load)")
    return _float_repr(x)


def _scalar(x, path):
    if x is True:
        return "true"
    if x is False:
        return "false"
    if x is None:
        return "null"
    if isinstance(x, str):
        return _encode_str(x)
    if isinstance(x, int):
        return int.__repr__(x)
    if isinstance(x, float):
        return _number(float(x), path)
    raise TypeError(f"JSON output: {_where(path)} of type {type(x).__name__} is not serializable")


def _encode(x, depth, path, out):
    if isinstance(x, dict):
        if not x:
            out.append("{}")
            return
        inner = "\n" + " " * (depth + 1)
        out.append("{")
        first = True
        for k, v in x.items():
            out.append(inner if first else "," + inner)
            first = False
            if not isinstance(k, str):
                raise TypeError(f"JSON output: key {k!r} of {_where(path)} is not a string")
            out.append(_encode_str(k) + ": ")
            _encode(v, depth + 1, path + (k,), out)
        out.append("\n" + " " * depth + "}")
    elif isinstance(x, (list, tuple)):
        if not x:
            out.append("[]")
            return
        inner = "\n" + " " * (depth + 1)
        if all(type(v) is float for v in x):  # the common leaf: numbers, joined at once
            if not all(map(math.isfinite, x)):
                for i, v in enumerate(x):
                    _number(v, path + (i,))
            out.append("[" + inner + ("," + inner).join(map(_float_repr, x)) + "\n" + " " * depth + "]")
            return
        out.append("[")
        for i, v in enumerate(x):
            out.append(inner if i == 0 else "," + inner)
            _encode(v, depth + 1, path + (i,), out)
        out.append("\n" + " " * depth + "]")
    else:
        out.append(_scalar(x, path))


def dumps(obj):
    """``obj`` (dicts with str keys, lists, tuples, str, int, float, bool, None) as the text of
    ``json.dumps(obj, indent=1, allow_nan=False)``; a ShrmError naming the key path of the
    first non-finite number."""
    out = []
    _encode(obj, 0, (), out)
    return "".join(out)
