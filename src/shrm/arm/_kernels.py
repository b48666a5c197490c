"""The former home of the compiled arm frames of 2-UPS/PS+RPS poses, kept for a deprecation
period: they live in that type's kernels (``modules/ups_ps_rps/_kernels/frames.py``), generic
code reaches them through ``ModuleType.kernels()``.  The arm's compiled IK
(``arm/ik/_kernels``) still imports them from here.

Imported only when numba is installed (extra ``fast``).
"""
from .._numba_cache import guard

guard()

from ..modules.ups_ps_rps._kernels.frames import arm_frames, arm_frames_cs  # noqa: E402

__all__ = ["arm_frames", "arm_frames_cs"]
