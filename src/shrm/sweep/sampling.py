"""Leg samples of a sweep, chunk by chunk: every chunk is reproducible on its own.

A sweep of N samples is cut into chunks of M samples (the last one shorter); chunk c holds the
samples [c M, min((c + 1) M, N)).  Each method maps a point u of the unit cube [0, 1]^(dof n)
(n modules, dof legs each, in module order then each type's leg order) to leg lengths
``leg_min + u (leg_max - leg_min)`` (m):

- ``uniform``: u from ``numpy.random.default_rng(SeedSequence([seed, c]))``, one stream per
  chunk, so a chunk does not depend on the chunks before it (the samples of a chunk depend on
  M: a sweep with another chunk size draws other samples);
- ``sobol``: u the samples [c M, ...) of one scrambled Sobol' sequence in dof n dimensions
  (:class:`scipy.stats.qmc.Sobol`, scrambled with ``default_rng(seed)``), reached by
  ``fast_forward``: chunk c equals that slice of the one long sequence, whatever M;
- ``grid``: a regular tensor grid over all dof n legs with k points per leg (endpoints included,
  k >= 2), so N must be k^(dof n); sample j is the point whose leg indices are the dof n base-k
  digits of j (the last leg of the last module fastest).  With 4 modules of 3 legs the grids have
  2^12 = 4096, 3^12 = 531441, ... samples; a fine grid is for arms of one or two modules.
"""
import warnings

import numpy as np

from ..errors import ShrmError

#: the sampling methods, the first the default
METHODS = ("uniform", "sobol", "grid")
#: bits of the Sobol' sequence's points (scipy's default): at most 2^30 samples
SOBOL_BITS = 30


def n_chunks(n_samples, chunk_size):
    """The number of chunks of a sweep.

    Parameters
    ----------
    n_samples : int
        N, the samples of the sweep (> 0).
    chunk_size : int
        M, samples per chunk (> 0).

    Returns
    -------
    int
        ceil(N / M).
    """
    return -(-n_samples // chunk_size)


def chunk_bounds(chunk_index, chunk_size, n_samples):
    """The first sample and the end (exclusive) of chunk ``chunk_index``.

    Parameters
    ----------
    chunk_index : int
        c, 0-based, below ``n_chunks(n_samples, chunk_size)``.
    chunk_size : int
        M, samples per chunk (> 0).
    n_samples : int
        N, the samples of the sweep.

    Returns
    -------
    (int, int)
        c M and min((c + 1) M, N).
    """
    if not 0 <= chunk_index < n_chunks(n_samples, chunk_size):
        raise ShrmError(f"sweep: chunk {chunk_index} outside 0..{n_chunks(n_samples, chunk_size) - 1}")
    start = chunk_index * chunk_size
    return start, min(start + chunk_size, n_samples)


def grid_points_per_leg(n_samples, n_legs):
    """k of a grid sweep: N = k^(n_legs) with k >= 2, or a ShrmError naming the nearest N.

    Parameters
    ----------
    n_samples : int
        N, the samples asked for.
    n_legs : int
        3n, the legs of the arm.

    Returns
    -------
    int
        k, the points per leg.
    """
    k = max(2, round(n_samples ** (1.0 / n_legs)))
    for cand in (k - 1, k, k + 1):
        if cand >= 2 and cand ** n_legs == n_samples:
            return cand
    below = [c ** n_legs for c in range(2, k + 2) if c ** n_legs < n_samples]
    above = next(c ** n_legs for c in range(2, k + 3) if c ** n_legs > n_samples)
    near = (f"{below[-1]} or " if below else "") + f"{above}"
    raise ShrmError(f"sweep: a grid over {n_legs} legs needs N = k^{n_legs} samples (k >= 2 points per leg); "
                    f"got {n_samples}, nearest {near}")


def check_method(method, n_samples, n_legs):
    """ShrmError unless ``method`` can draw ``n_samples`` samples over ``n_legs`` legs (sobol: at
    most 2^SOBOL_BITS; grid: k^(n_legs)); checked before a sweep makes its store."""
    if method == "sobol" and n_samples > 2 ** SOBOL_BITS:
        raise ShrmError(f"sweep: sobol takes at most 2^{SOBOL_BITS} samples, got {n_samples}")
    if method == "grid":
        grid_points_per_leg(n_samples, n_legs)


def _unit_uniform(seed, chunk_index, m, d):
    rng = np.random.default_rng(np.random.SeedSequence([seed, chunk_index]))
    return rng.random((m, d))


def _unit_sobol(seed, start, m, d):
    from scipy.stats import qmc

    gen = np.random.default_rng(seed)
    try:
        sobol = qmc.Sobol(d, scramble=True, bits=SOBOL_BITS, rng=gen)
    except TypeError:  # scipy < 1.15 names the generator ``seed``
        sobol = qmc.Sobol(d, scramble=True, bits=SOBOL_BITS, seed=gen)
    if start:  # scipy's fast_forward(0) overflows
        sobol.fast_forward(start)
    with warnings.catch_warnings():  # the balance warning of a slice that is not 2^k points long
        warnings.simplefilter("ignore", UserWarning)
        return sobol.random(m)


def _unit_grid(start, stop, d, k):
    j = np.arange(start, stop, dtype=np.int64)
    digits = np.empty((stop - start, d), dtype=np.int64)
    for axis in range(d - 1, -1, -1):
        j, digits[:, axis] = np.divmod(j, k)
    return digits / (k - 1)


def sample_chunk(leg_min, leg_max, method, seed, chunk_index, chunk_size, n_samples):
    """The leg lengths of chunk ``chunk_index`` of a sweep (module docstring).

    Parameters
    ----------
    leg_min, leg_max : array-like, shape (n, dof)
        Stroke limits of every leg of the n modules (m), 0 < leg_min < leg_max; NaN beyond a
        module's dof on an arm mixing dofs (no leg: the samples are NaN there, and the unit cube
        has one dimension per real leg).
    method : {"uniform", "sobol", "grid"}
        The sampling method.
    seed : int
        Non-negative seed of ``uniform`` and ``sobol`` (``grid`` ignores it).
    chunk_index : int
        c, 0-based.
    chunk_size : int
        M, samples per chunk (> 0).
    n_samples : int
        N, the samples of the whole sweep (> 0; for ``grid`` k^(dof n)).

    Returns
    -------
    legs : ndarray, shape (m, n, dof)
        Leg lengths (m) of the samples [c M, c M + m), m = min(M, N - c M); within
        [leg_min, leg_max] (``grid`` reaches both ends, the others the lower one at most).
    """
    lo, hi = np.asarray(leg_min, dtype=float), np.asarray(leg_max, dtype=float)
    if lo.ndim != 2 or hi.shape != lo.shape:
        raise ShrmError(f"sweep: leg_min and leg_max must have shape (n, dof), got {lo.shape} and {hi.shape}")
    if method not in METHODS:
        raise ShrmError(f"sweep: unknown method {method!r} (use {', '.join(METHODS)})")
    own = ~np.isnan(lo)  # (an arm mixing dofs: NaN limits beyond a module's dof, no leg there)
    d = int(own.sum())
    check_method(method, n_samples, d)
    start, stop = chunk_bounds(chunk_index, chunk_size, n_samples)
    if method == "uniform":
        u = _unit_uniform(seed, chunk_index, stop - start, d)
    elif method == "sobol":
        u = _unit_sobol(seed, start, stop - start, d)
    else:
        u = _unit_grid(start, stop, d, grid_points_per_leg(n_samples, d))
    if d != lo.size:
        legs = np.full((stop - start,) + lo.shape, np.nan)
        legs[:, own] = np.minimum(lo[own] + u * (hi[own] - lo[own]), hi[own])
        return legs
    u = u.reshape((stop - start,) + lo.shape)
    return np.minimum(lo + u * (hi - lo), hi)
