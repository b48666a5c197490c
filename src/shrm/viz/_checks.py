"""What a picture draws must be drawable: finite, and not so large that matplotlib overflows.

The derived quantities (poses, statics) are checked where they are made; these checks are a
second line, in front of matplotlib and plotly, so that a config with extreme numbers gives
one ShrmError naming the quantity instead of a traceback from the plotting package or a
picture of overflowed numbers.
"""
import numpy as np

from ..errors import ShrmError
from ..tolerances import PLOT_VALUE_MAX

#: what a quantity of the statics that cannot be drawn asks for
STATICS_ADVICE = "check [material] and [load] of the config"
#: what a geometry that cannot be drawn asks for
GEOMETRY_ADVICE = "check the module sizes and legs of the config's [[modules]]"


def require_finite(name, value, advice):
    """ShrmError unless every entry of ``value`` is finite (quantities that are not drawn
    themselves but from which the picture is made: stiffnesses)."""
    a = np.asarray(value, float)
    bad = ~np.isfinite(a)
    if bad.any():
        raise ShrmError(f"{name}: not finite ({int(bad.sum())} of {a.size} entries inf or nan); {advice}")
    return a


def require_drawable(name, value, advice, unit=""):
    """ShrmError unless every entry of ``value`` is finite and at most PLOT_VALUE_MAX in
    magnitude (what the picture draws: coordinates, lengths, bar heights)."""
    a = require_finite(name, value, advice)
    big = float(np.max(np.abs(a))) if a.size else 0.0
    if big > PLOT_VALUE_MAX:
        raise ShrmError(f"{name}: too large to draw (largest magnitude {big:.3g}{' ' + unit if unit else ''}, "
                        f"more than {PLOT_VALUE_MAX:g}); {advice}")
    return a
