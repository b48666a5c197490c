"""Batched evaluation of an arm over many samples of its leg lengths, and sweeps of it at scale
(workspace and stiffness maps, docs/maps.md).  Not part of the top-level API (``shrm``):
import from here.

- :mod:`.evaluator`: :func:`~.evaluator.evaluate`, one arm at N leg samples, no loop over samples.
- :mod:`.sampling`: :func:`~.sampling.sample_chunk`, the leg samples of one chunk of a sweep
  (uniform, sobol, grid), each chunk reproducible on its own.
- :mod:`.settings`: :func:`~.settings.sweep_settings`, stroke limits, method and seed.
- :mod:`.store`: the Zarr v3 store of a sweep; :mod:`.map`: :func:`~.map.open_map` reads it.
- :mod:`.volume`: :func:`~.volume.workspace_volume`, the voxels a point cloud occupies, and
  :func:`~.volume.volume_convergence`, their count as the samples grow (numpy only).
- :mod:`.task`: one chunk, sampled, evaluated and written; :mod:`.run`:
  :func:`~.run.run_sweep`, all chunks on Dask (extra ``sweep``), resumable.
"""
from .evaluator import (NO_HOME, OK, SINGULAR_JACOBIAN, SINGULAR_PATH, STATUS_NAMES, ArmSamples,
                       evaluate)
from .map import SweepMap, open_map
from .run import SweepReport, run_sweep
from .sampling import METHODS, sample_chunk
from .settings import SweepSettings, sweep_settings
from .volume import VolumeConvergence, WorkspaceVolume, volume_convergence, workspace_volume

__all__ = ["ArmSamples", "evaluate", "OK", "SINGULAR_PATH", "NO_HOME", "SINGULAR_JACOBIAN", "STATUS_NAMES",
           "METHODS", "sample_chunk", "SweepSettings", "sweep_settings", "SweepMap", "open_map",
           "SweepReport", "run_sweep", "WorkspaceVolume", "VolumeConvergence", "workspace_volume",
           "volume_convergence"]
