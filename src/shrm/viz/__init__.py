"""Pictures of an arm: static figures (matplotlib) and an offline interactive viewer (plotly).

The geometry (:mod:`.geometry`) and the leg-length path (:mod:`.path`) are plain numpy and
import nothing optional.  The drawing modules import matplotlib or plotly inside their
functions, so ``import shrm`` and ``import shrm.viz`` never load them; a missing package
raises :class:`~shrm.errors.MissingExtraError` naming the ``plot`` extra.

- :func:`.geometry.arm_drawing` -- every leg's joint centres and the module frames in the base
  frame m_10, from the module types' legs (:class:`.geometry.ArmDrawing`)
- :func:`.geometry.module_geometry` -- the same for single modules in their own base frames
- :func:`.path.working_path` -- module poses along a leg-length path from the home pose
- :func:`.ellipsoid.deflection_ellipsoid` -- the translational compliance ellipsoid at o_n
- :func:`.arm_figure.plot_arm`, :func:`.arm_figure.plot_modes` -- 3D pictures (matplotlib)
- :func:`.bars_figure.plot_bars` -- leg and constraint forces and deformations (matplotlib)
- :func:`.viewer.viewer_figure`, :func:`.viewer.write_viewer` -- the HTML viewer (plotly)
- :mod:`.path_layer` -- an arm path (:mod:`shrm.arm.path`) as the viewer's animation
- :mod:`.browser` -- headless Chromium: screenshot and DOM of a viewer file

Frames and units: :mod:`shrm.conventions` (SI; axes are labelled in m).
"""
from .ellipsoid import DeflectionEllipsoid, deflection_ellipsoid
from .geometry import ArmDrawing, arm_drawing, module_geometry
from .path import LegPath, working_path

__all__ = ["ArmDrawing", "DeflectionEllipsoid", "LegPath", "arm_drawing", "deflection_ellipsoid",
           "module_geometry", "working_path"]
