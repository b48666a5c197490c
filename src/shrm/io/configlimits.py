"""The leg limits of a config: strokes [r_min, r_max] (m) and rate limits (m/s) of a module's
legs, top-level (the default of every module) or per module, and the [sweep] leg limits; each
checked for the legs of the module's type (its ``leg_names``), a one-line
:class:`~shrm.errors.ShrmError` naming the key when bad (:mod:`shrm.io.config`)."""
from ..errors import ShrmError
from .configvalues import _is_list, _length, _lengths, _number, _show, _vector


def _limit(v, key, dofs):
    """A [sweep] leg limit (m): one positive number, a list of n (one per module), or a list of
    n lists, one number per leg of the module (``dofs`` (n,)); a float or (nested) tuples."""
    n = len(dofs)
    if not _is_list(v):
        return _length(v, key)
    if len(v) != n:
        raise ShrmError(f"{key}: expected one number, or a list of {n} (one per module), got {_show(v)}")
    return tuple(_lengths(x, f"{key}[{i}]", dofs[i]) if _is_list(x) else _length(x, f"{key}[{i}]")
                 for i, x in enumerate(v))


def _pair(v, key, leg=""):
    """One stroke [r_min, r_max] (m) as a (float, float) tuple, 0 < r_min < r_max."""
    lo, hi = _lengths(v, key, n=2)
    if not lo < hi:
        raise ShrmError(f"{key}: r_min must be below r_max{leg}, got [{lo}, {hi}] m")
    return lo, hi


def _stroke(v, key, legs):
    """A stroke (m): [r_min, r_max] for all the legs named ``legs``, or one [min, max] per leg;
    returned as a (dof, 2) tuple of tuples of floats."""
    n = len(legs)
    if _is_list(v) and len(v) == 2 and not any(_is_list(x) for x in v):
        return (_pair(v, key),) * n
    if _is_list(v) and len(v) == n and all(_is_list(x) for x in v):
        return tuple(_pair(x, f"{key}[{j}]", f" (leg {legs[j]})") for j, x in enumerate(v))
    per_leg = ", ".join(f"[min{j}, max{j}]" for j in range(1, n + 1))
    raise ShrmError(f"{key}: expected [r_min, r_max] or one per leg, [{per_leg}] (m), got {_show(v)}")


def _rate_max(v, key, legs):
    """A leg rate limit (m/s): one positive number for all the legs named ``legs``, or one per
    leg; a (dof,) tuple of floats."""
    if _is_list(v):
        return _vector(v, key, len(legs), positive=True)
    return (_number(v, key, positive=True),) * len(legs)


def _check_limits(w, cfg, stroke_key, rate_key):
    """ShrmError unless module ``w``'s legs lie in its strokes and its rates within its limits
    (the bounds included); ``stroke_key``, ``rate_key``: where the limits were given."""
    stroke, rate_max, names = cfg.stroke, cfg.rate_max, cfg.module.leg_names
    for j, r in enumerate(cfg.legs if stroke is not None else ()):
        lo, hi = stroke[j]
        if not lo <= r <= hi:
            raise ShrmError(f"{w}.legs: leg {names[j]} = {r} m is outside its stroke [{lo}, {hi}] m ({stroke_key})")
    for j, q in enumerate(cfg.rates if rate_max is not None else ()):
        if not abs(q) <= rate_max[j]:
            raise ShrmError(f"{w}.rates: leg {names[j]} rate {q} m/s exceeds its rate_max {rate_max[j]} m/s "
                            f"(|rate| <= rate_max; {rate_key})")


class TopLimits:
    """The top-level stroke and rate_max (raw), checked for the legs of each type (cached)."""

    def __init__(self, data):
        self.raw = {k: data[k] for k in ("stroke", "rate_max") if k in data}
        self.cache = {}

    def get(self, legs):
        """(stroke, rate_max) of every leg named ``legs``, each None when not given."""
        if legs not in self.cache:
            self.cache[legs] = (_stroke(self.raw["stroke"], "stroke", legs) if "stroke" in self.raw else None,
                                _rate_max(self.raw["rate_max"], "rate_max", legs) if "rate_max" in self.raw else None)
        return self.cache[legs]
