"""``shrm plot forces.csv -o forces.html`` and ``shrm view --forces`` (:mod:`.cli`'s helpers for
the files ``shrm dynamics -o`` writes; :mod:`.forces_figure`, :mod:`.forces_layer`)."""
from pathlib import Path

from ..errors import ShrmError


def plot_forces(args):
    """Write the leg forces and power of the forces file ``args.config`` to ``args.output``
    (HTML, plotly); the arm picture's options are refused."""
    if Path(args.output).suffix.lower() not in (".html", ".htm"):
        raise ShrmError(f"-o {args.output}: the plot of a forces file is an HTML file (.html)")
    if args.kind != "arm" or args.modes is not None or args.ellipsoid or args.frames:
        raise ShrmError("a forces file takes none of --kind, --modes, --ellipsoid, --frames")
    parent = Path(args.output).resolve().parent
    if not parent.is_dir():
        raise ShrmError(f"{args.output}: directory {parent} does not exist")
    from ._deps import require
    from .forces_figure import read_forces, write_forces_html

    require("plotly")
    table = read_forces(args.config)
    write_forces_html(table, args.output, title=f"{Path(args.config).name}: leg forces and power")
    return 0


def view_forces(sol, arm_path, forces_file):
    """The leg forces (N_samples, n, dof) N of ``forces_file`` on the samples of ``arm_path``."""
    from .forces_figure import read_forces
    from .forces_layer import path_forces

    return path_forces(sol, arm_path, read_forces(forces_file), name=forces_file)
