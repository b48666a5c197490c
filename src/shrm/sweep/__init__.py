"""Batched evaluation of an arm over many samples of its leg lengths (the building block of
workspace and stiffness maps).  Not part of the top-level API (``shrm``): import from here.

- :mod:`.evaluate`: :func:`~.evaluate.evaluate`, one arm at N leg samples, no loop over samples.
"""
from .evaluator import (NO_HOME, OK, SINGULAR_JACOBIAN, SINGULAR_PATH, STATUS_NAMES, ArmSamples,
                       evaluate)

__all__ = ["ArmSamples", "evaluate", "OK", "SINGULAR_PATH", "NO_HOME", "SINGULAR_JACOBIAN", "STATUS_NAMES"]
