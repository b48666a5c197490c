"""One chunk of a sweep, the unit of work of :func:`~.run.run_sweep`: sample it, evaluate it,
write it.  Pure: the same job and chunk give the same bits on any machine with the same
versions, so a task run twice (a killed worker, a retry, a resume) writes the same store.
"""
from dataclasses import dataclass

import numpy as np

from ..arm.model import Arm
from .evaluator import STATUS_NAMES, evaluate
from .sampling import chunk_bounds, sample_chunk
from .store import write_chunk


@dataclass(frozen=True)
class SweepJob:
    """Everything a task needs (small, pickled to the workers once per task).

    cfg : ArmConfig             the arm and its load (the wrench of every sample)
    settings : SweepSettings    stroke limits (m), method, seed
    n_samples : int             N
    chunk_size : int            M
    engine : str                the resolved engine ("numba" or "numpy")
    path : str                  the store's directory, absolute (seen by every worker)
    """

    cfg: object
    settings: object
    n_samples: int
    chunk_size: int
    engine: str
    path: str


def compute_chunk(job, chunk_index):
    """The legs and the evaluation of one chunk, without writing anything.

    Parameters
    ----------
    job : SweepJob
        The sweep.
    chunk_index : int
        c, 0-based.

    Returns
    -------
    legs : ndarray, shape (m, n, dof)
        The chunk's leg lengths (m).
    samples : ArmSamples
        :func:`~.evaluator.evaluate` of them under the config's load, with the sweep's box (the
        compiled engine's tables of working modes depend on it, not on the chunk).
    """
    s = job.settings
    legs = sample_chunk(s.leg_min, s.leg_max, s.method, s.seed, chunk_index, job.chunk_size, job.n_samples)
    return legs, evaluate(Arm.from_config(job.cfg), legs, job.cfg.wrench, engine=job.engine,
                          box=(s.leg_min, s.leg_max))


def run_chunk(job, chunk_index):
    """Compute one chunk and write it into the store (its ``done`` flag last).

    Parameters
    ----------
    job : SweepJob
        The sweep.
    chunk_index : int
        c, 0-based.

    Returns
    -------
    ndarray of int64, shape (len(STATUS_NAMES),)
        How many of the chunk's samples have each status code.
    """
    legs, samples = compute_chunk(job, chunk_index)
    start, _ = chunk_bounds(chunk_index, job.chunk_size, job.n_samples)
    write_chunk(job.path, chunk_index, start, legs, samples)
    return np.bincount(samples.status, minlength=len(STATUS_NAMES))
