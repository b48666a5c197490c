"""Lengths far from 1 m and places in a batch, for any module type: the power-of-two exponents
that bring a module's size into the unit band (its arithmetic then runs in its own units,
exactly), and the text of a batch index in a message."""
import numpy as np

from ..tolerances import UNIT_BAND_HIGH, UNIT_BAND_LOW


def size_exponents(size):
    """k (int array, shape of size) with size 2**-k in [0.5, 1) for a size (m) outside the unit
    band [UNIT_BAND_LOW, UNIT_BAND_HIGH], 0 inside; None when every size is inside (nothing to
    scale)."""
    size = np.asarray(size, dtype=float)
    out = (size < UNIT_BAND_LOW) | (size > UNIT_BAND_HIGH)
    if not out.any():
        return None
    return np.where(out, np.frexp(size)[1], 0)


def place_text(idx, *, arm=False):
    """Where an index tuple points in a batch, for a message: " (row i)" ("" for one module);
    with ``arm`` (the last axis is an arm's modules) ", module k" (1-based), after " (arm j)"
    for a batch of arms."""
    idx = tuple(int(i) for i in idx)
    if arm:
        batch = idx[:-1]
        head = "" if not batch else f" (arm {batch[0] if len(batch) == 1 else batch})"
        return f"{head}, module {idx[-1] + 1}"
    if not idx:
        return ""
    return f" (row {idx[0] if len(idx) == 1 else idx})"


def row_text(shape, flat_index):
    """:func:`place_text` of a flat index into a batch of ``shape``."""
    return place_text(np.unravel_index(flat_index, shape)) if shape != () else ""
