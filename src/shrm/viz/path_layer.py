"""An arm path as the viewer's animation (``shrm view CONFIG --path path.csv``).

The slider and the play button run over the samples of an :class:`~shrm.arm.path.ArmPath`
(written by ``shrm path -o``, read by :func:`shrm.arm.path.io.read_path`) instead of the leg
path from the home lengths; the path's targets are drawn as a fixed curve (o_n in m_10, m).
At most :data:`PATH_FRAMES_MAX` frames are drawn: the samples evenly strided, first and last
included (:func:`shrm.viz.map_layer.subsample`).
"""
import numpy as np

from ..errors import ShrmError
from ..tolerances import PATH_FILE_LEG_TOL
from .map_layer import subsample
from .style import END_COLOR

#: the most frames of a path in the viewer (the frames of ``shrm view --steps``' largest path)
PATH_FRAMES_MAX = 2001
#: the play button's frame duration (ms): the path's mean sample spacing, within these bounds
FRAME_MS_MIN, FRAME_MS_MAX = 20.0, 200.0


def check_path_arm(sol, p, name="the path"):
    """ShrmError unless the path ``p`` belongs to the arm of the solved config ``sol``: one
    module count, and its legs the module IK of its poses (within PATH_FILE_LEG_TOL, m)."""
    if p.legs.ndim != 3 or p.legs.shape[1:] != (sol.arm.n, sol.arm.dof):
        raise ShrmError(f"{name} has legs of shape {p.legs.shape[1:]} per sample, the config's arm "
                        f"({sol.arm.n}, {sol.arm.dof})")
    if not (np.isfinite(p.legs).all() and np.isfinite(p.poses).all()):
        raise ShrmError(f"{name} holds legs or poses that are not finite")
    legs = sol.arm.per_module(lambda m, _, q: m.ik(q), p.poses, tail=(sol.arm.dof,))
    off = float(np.abs(legs - p.legs).max())
    if not off <= PATH_FILE_LEG_TOL:
        raise ShrmError(f"{name} was made for another arm: its poses give legs {off:.3g} m from its legs "
                        "(the module sizes of the config differ)")


def path_frames(p, most=PATH_FRAMES_MAX):
    """The samples (F,) int drawn as frames: all, or ``most`` evenly strided ones."""
    return subsample(p.n_samples, most)


def frame_ms(p, idx):
    """The play button's duration of one frame (ms): the path's time per drawn frame, bounded."""
    if len(idx) < 2:
        return FRAME_MS_MAX
    per = 1000.0 * float(p.times[idx[-1]] - p.times[idx[0]]) / (len(idx) - 1)
    return float(np.clip(per, FRAME_MS_MIN, FRAME_MS_MAX))


def target_trace(p):
    """The plotly scatter3d trace dict of the path's target curve (o_n in m_10, m)."""
    t = p.targets[:, :3, 3] if p.targets.ndim == 3 else p.targets
    t = t[path_frames(p)]
    return dict(type="scatter3d", mode="lines", name=f"target path ({p.n_samples} samples)",
                x=t[:, 0].tolist(), y=t[:, 1].tolist(), z=t[:, 2].tolist(), hoverinfo="skip",
                line=dict(color=END_COLOR, width=3, dash="dot"))
