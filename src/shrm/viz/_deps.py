"""Lazy imports of the optional plotting packages (the ``plot`` extra)."""
import importlib

from ..errors import MissingExtraError

EXTRA = "plot"


def require(module):
    """Import ``module`` (e.g. ``"matplotlib.figure"``) or raise MissingExtraError naming the
    package that is missing and the ``plot`` extra.  Nothing is imported at shrm import time."""
    try:
        return importlib.import_module(module)
    except ModuleNotFoundError as e:
        raise MissingExtraError(e.name or module.split(".")[0], EXTRA) from e


def new_figure(**kwargs):
    """A matplotlib Figure on an Agg canvas, without pyplot (no global figure registry)."""
    figure = require("matplotlib.figure")
    agg = require("matplotlib.backends.backend_agg")
    require("mpl_toolkits.mplot3d")  # registers the "3d" projection
    fig = figure.Figure(**kwargs)
    agg.FigureCanvasAgg(fig)
    return fig
