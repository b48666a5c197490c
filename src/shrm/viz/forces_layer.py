"""Legs coloured by force in the viewer (``shrm view CONFIG --path path.csv --forces forces.csv``).

The forces file (``shrm dynamics CONFIG --path path.csv -o forces.csv``, read by
:func:`.forces_figure.read_forces`) must be of the config's arm (its modules' leg names) and of
the path animated: the same samples, times and leg lengths.  Each frame's actuated legs are then
coloured by their force at that sample on a diverging scale (:func:`.forces_figure.force_coloring`:
blue compression, red tension), with a colour bar.
"""
import numpy as np

from ..errors import ShrmError
from ..tolerances import PATH_FILE_LEG_TOL


def path_forces(sol, path, table, name="the forces file"):
    """The leg forces (N_samples, n, dof) N of ``table`` (a ForcesTable) on the samples of the
    ArmPath ``path`` of the solved config ``sol``; a ShrmError line when it is of another arm or
    another path."""
    arm = sol.arm
    want = [(i, r) for i, m in enumerate(arm.modules, 1) for r in m.leg_names[:m.dof]]
    if list(table.legs) != want:
        got = ", ".join(f"m{i}_{r}" for i, r in table.legs[:6])
        raise ShrmError(f"{name} is of another arm: its legs {got}{', ...' if len(table.legs) > 6 else ''} are not "
                        f"the config's {arm.n} modules' m<i>_<leg> ({len(want)} legs)")
    if len(table.times) != path.n_samples:
        raise ShrmError(f"{name} has {len(table.times)} samples, the path {path.n_samples}: "
                        "make it with shrm dynamics --path of this path")
    lengths = table.lengths.reshape(path.legs.shape)
    off = float(np.abs(lengths - path.legs).max())
    if not off <= PATH_FILE_LEG_TOL:
        raise ShrmError(f"{name} is of another path: its leg lengths are {off:.3g} m from the path's")
    return table.forces.reshape(path.legs.shape)


def colour_bar():
    """The colour bar of the legs' forces: left of the scene (the legend stands right of it)."""
    return dict(title=dict(text="leg force (N)<br>tension +", side="top"), x=0.0, xanchor="left",
                len=0.55, y=0.55, thickness=14)
