"""Sub-commands ``shrm plot``, ``shrm plot-map`` and ``shrm view`` (plugin of :mod:`shrm.cli`).

matplotlib and plotly are imported inside the handlers only; a missing one raises
:class:`~shrm.errors.MissingExtraError` (exit 2 with one line naming ``pip install 'shrm[plot]'``).
"""
from pathlib import Path

from ..cliargs import int_range, positive_float
from ..errors import ShrmError
from ..sweep.fields import FIELD_DEFAULT, FIELDS
from ..tolerances import VOXEL_DEFAULT, VOXEL_MAX
from ._output import output_file

#: the largest --dpi of ``shrm plot`` (a 10 x 8 in figure at 1200 dpi is 12000 x 9600 pixels)
DPI_MAX = 1200.0
#: the most --steps of ``shrm view`` (frames of the leg path held in the HTML file)
STEPS_MAX = 2000

IMAGE_SUFFIXES = (".png", ".pdf", ".svg")


def add_subcommands(subparsers):
    p = subparsers.add_parser(
        "plot", help="static figure: the arm in 3D, the modes of one module, or bar charts of the statics; "
                     "of a forces file (shrm dynamics -o forces.csv): leg forces and power against time")
    p.add_argument("config", help="TOML config file, or a forces file forces.csv (shrm dynamics -o)")
    p.add_argument("-o", "--output", required=True, metavar="FILE",
                   help="image file (.png, .pdf or .svg); of a forces file: an HTML file (.html)")
    p.add_argument("--kind", choices=("arm", "bars"), default="arm",
                   help="arm: 3D picture (default); bars: leg and constraint forces and deformations")
    p.add_argument("--modes", type=int, metavar="MODULE",
                   help="draw every real assembly mode of module MODULE (1-based) side by side")
    p.add_argument("--ellipsoid", action="store_true",
                   help="add the translational deflection ellipsoid at o_n under the config's load")
    p.add_argument("--frames", action="store_true", help="draw the module frames m_i0 (and m_n1)")
    p.add_argument("--dpi", type=positive_float(DPI_MAX), default=100.0,
                   help=f"resolution of raster images (default 100, at most {DPI_MAX:g})")
    p.add_argument("--tol", type=positive_float(), default=None,
                   help="leg residual bound for modes (m, finite, > 0)")
    p.add_argument("--scene", metavar="SCENE.toml",
                   help="draw this scene's obstacles and the closest pair (the arm picture only)")
    p.add_argument("--follow", metavar="RESULT.json",
                   help="draw a follow-the-leader result (shrm follow -o): the leader curve, the tip's trace and "
                        "the platform centres of its last step (the arm picture only)")
    p.set_defaults(func=cmd_plot)

    add_plot_map(subparsers)

    v = subparsers.add_parser("view", help="offline interactive 3D viewer: one self-contained HTML file")
    v.add_argument("config", help="TOML config file")
    v.add_argument("-o", "--output", required=True, metavar="FILE.html", help="HTML file to write")
    v.add_argument("--steps", type=int_range(0, STEPS_MAX), default=None,
                   help="intervals of the leg path from the home lengths to the config's (default 40; "
                        f"0: no slider; at most {STEPS_MAX})")
    v.add_argument("--path", metavar="PATH.csv",
                   help="animate this path of the arm (shrm path -o, .csv or .json) instead of the leg path")
    v.add_argument("--forces", metavar="FORCES.csv",
                   help="colour the legs by their force (shrm dynamics --path PATH.csv -o, of the --path animated)")
    v.add_argument("--scene", metavar="SCENE.toml",
                   help="draw this scene's obstacles and colour the legs by their clearance (the config's "
                        "leg_radius, platform_radius; docs/redundancy.md)")
    v.add_argument("--follow", metavar="RESULT.json",
                   help="draw a follow-the-leader result (shrm follow -o): the leader curve, the tip's trace "
                        "and the platform centres of its last step")
    v.add_argument("--screenshot", metavar="PNG",
                   help="also save a PNG of the page drawn by headless Chromium (needs chromium)")
    v.add_argument("--map", metavar="MAP.zarr",
                   help="add the ok end positions of a sweep of this arm (shrm sweep) as a point cloud")
    v.add_argument("--field", choices=tuple(FIELDS), default=None,
                   help=f"colour of the --map cloud (default {FIELD_DEFAULT})")
    v.add_argument("--tol", type=positive_float(), default=None,
                   help="leg residual bound for modes (m, finite, > 0)")
    v.set_defaults(func=cmd_view)


def add_plot_map(subparsers):
    p = subparsers.add_parser(
        "plot-map", help="static figure of a sweep's map: the reachable cloud coloured by a field, slabs, "
                         "histograms, the workspace volume")
    p.add_argument("map", metavar="MAP.zarr", help="the store written by shrm sweep")
    p.add_argument("-o", "--output", required=True, metavar="FILE", help="image file (.png, .pdf or .svg)")
    p.add_argument("--field", choices=tuple(FIELDS), default=FIELD_DEFAULT,
                   help=f"colour of the cloud (default {FIELD_DEFAULT}; sigma_min: the smallest over the "
                        "modules; deformation: |dp|, m)")
    p.add_argument("--voxel", type=positive_float(VOXEL_MAX / 4), default=VOXEL_DEFAULT,
                   help=f"voxel edge of the workspace volume (m, default {VOXEL_DEFAULT:g}, at most {VOXEL_MAX / 4:g})")
    p.add_argument("--convergence", action="store_true",
                   help="instead: the workspace volume of the first N samples against N (voxels v, 2v, 4v)")
    p.add_argument("--dpi", type=positive_float(DPI_MAX), default=100.0,
                   help=f"resolution of raster images (default 100, at most {DPI_MAX:g})")
    p.set_defaults(func=cmd_plot_map)


def _image_suffix(path):
    suffix = Path(path).suffix.lower()
    if suffix not in IMAGE_SUFFIXES:
        raise ShrmError(f"{path}: unknown image type {suffix or '(none)'!r} "
                        f"(use {', '.join(IMAGE_SUFFIXES)})")


def _map_field(path, field):
    from ..sweep.fields import map_field
    from ..sweep.map import open_map

    if not Path(path).is_dir():
        raise ShrmError(f"{path}: no such map (a directory written by shrm sweep)")
    m = open_map(path)
    return m, map_field(m, field)


def cmd_plot_map(args):
    try:
        return _plot_map(args)
    except KeyboardInterrupt:
        import sys
        print(f"shrm: interrupted; {args.output} not written", file=sys.stderr)
        return 130


def _plot_map(args):
    _image_suffix(args.output)
    _check_parent(args.output)
    from ._deps import require
    require("matplotlib")
    m, f = _map_field(args.map, args.field)
    from . import map_figure

    n = int(m.attrs.get("n_samples", f.status.size))
    title = f"{Path(args.map).name}: {n} samples ({m.attrs.get('method')}), {len(f.values)} ok"
    if args.convergence:  # (the volumes computed once, for the figure and the table printed)
        table = map_figure.convergence_table(f, (args.voxel, 2 * args.voxel, 4 * args.voxel), n)
        fig = map_figure.plot_volume_convergence(f, voxel=args.voxel, n_samples=n, title=title, table=table)
        sizes, convs = table
        for c in convs:
            print(f"voxel {c.voxel:g} m: " + ", ".join(f"N={s}: {v:.4g} m^3" for s, v in zip(sizes, c.volumes)))
    else:
        from ..sweep.volume import workspace_volume
        vol = workspace_volume(f.positions, args.voxel)
        fig = map_figure.plot_map(f, voxel=args.voxel, title=title, volume=vol)
        print(f"workspace volume {vol.volume:.6g} m^3 at voxel {vol.voxel:g} m "
              f"({vol.count} voxels, {vol.points} ok samples of {f.status.size})")
    save_figure(fig, args.output, dpi=args.dpi)
    return 0


def _solve(args, label):
    from ..io.config import load_config
    from ..progress import Progress
    from ..arm.solve import solve_arm

    cfg = load_config(args.config)
    bar = Progress(label)
    sol = solve_arm(cfg, tol=args.tol, progress=bar if cfg.n > 50 else None)
    bar.close()
    return sol


def _check_parent(path):
    parent = Path(path).resolve().parent
    if not parent.is_dir():
        raise ShrmError(f"{path}: directory {parent} does not exist")


def cmd_plot(args):
    if Path(args.config).suffix.lower() == ".csv":
        from .forces_cli import plot_forces
        return plot_forces(args)
    _image_suffix(args.output)
    if args.kind == "bars" and (args.modes is not None or args.ellipsoid or args.frames):
        raise ShrmError("--kind bars takes none of --modes, --ellipsoid, --frames")
    if args.modes is not None and args.ellipsoid:
        raise ShrmError("--ellipsoid belongs to the arm picture, not to --modes")
    if args.scene is not None and (args.kind == "bars" or args.modes is not None):
        raise ShrmError("--scene belongs to the arm picture, not to --kind bars or --modes")
    if args.follow is not None and (args.kind == "bars" or args.modes is not None):
        raise ShrmError("--follow belongs to the arm picture, not to --kind bars or --modes")
    _check_parent(args.output)
    follow = None
    if args.follow is not None:
        from .follow_layer import read_follow
        follow = read_follow(args.follow)
    scene = None
    if args.scene is not None:
        from ..scene import load_scene
        scene = load_scene(args.scene)
    # import the plotting package before solving: a missing extra is reported at once
    from ._deps import require
    require("matplotlib")
    sol = _solve(args, "plot")
    if args.kind == "bars":
        from .bars_figure import plot_bars
        fig = plot_bars(sol)
    elif args.modes is not None:
        from .arm_figure import plot_modes
        fig = plot_modes(sol, args.modes, frames=args.frames)
    else:
        from .arm_figure import plot_arm
        fig = plot_arm(sol, frames=args.frames, ellipsoid=args.ellipsoid)
        if scene is not None:
            from ..scene import ArmBody
            from .scene_layer import draw_scene_mpl
            draw_scene_mpl(fig.axes[0], ArmBody.from_config(sol.config, sol.arm), scene, sol.poses)
        if follow is not None:
            from .follow_layer import check_follow_arm, draw_follow_mpl
            check_follow_arm(sol, follow[1], args.follow)
            draw_follow_mpl(fig.axes[0], *follow)
    save_figure(fig, args.output, dpi=args.dpi)
    return 0


def save_figure(fig, path, *, dpi):
    """Write a matplotlib figure to ``path`` (its suffix names the format) whole or not at all
    (:func:`._output.output_file`); matplotlib failing to draw it is a ShrmError."""
    with output_file(path) as tmp:
        try:
            fig.savefig(tmp, dpi=dpi, format=Path(path).suffix.lower()[1:])
        except (ValueError, OverflowError) as e:
            raise ShrmError(f"{path}: matplotlib cannot draw the figure ({' '.join(str(e).split())}); "
                            "check the config's numbers ([[modules]], [material], [load])") from None


def cmd_view(args):
    from ..progress import Progress

    suffix = Path(args.output).suffix.lower()
    if suffix not in (".html", ".htm"):
        raise ShrmError(f"{args.output}: the viewer is an HTML file (.html), got {suffix or '(none)'!r}")
    if args.screenshot and Path(args.screenshot).suffix.lower() != ".png":
        raise ShrmError(f"--screenshot {args.screenshot}: must be a .png file")
    _check_parent(args.output)
    if args.screenshot:
        _check_parent(args.screenshot)
    if args.field is not None and args.map is None:
        raise ShrmError("--field colours the --map cloud; give --map MAP.zarr")
    if args.path is not None and args.steps is not None:
        raise ShrmError("--steps sets the leg path from the home lengths; --path animates a path instead: give one")
    if args.forces is not None and args.path is None:
        raise ShrmError("--forces colours the legs along a path: give --path PATH.csv, the path of shrm dynamics")
    arm_path = None
    if args.path is not None:
        from ..arm.path.io import read_path
        arm_path = read_path(args.path)
    scene = None
    if args.scene is not None:
        from ..scene import load_scene
        scene = load_scene(args.scene)
    from ._deps import require
    require("plotly")
    layers = ()
    if args.map is not None:
        from ..io.config import load_config
        from .map_layer import check_same_arm, map_trace
        m, f = _map_field(args.map, args.field or FIELD_DEFAULT)
        check_same_arm(load_config(args.config), m)
        layers = (map_trace(f),)
    follow = None
    if args.follow is not None:
        from .follow_layer import read_follow
        follow = read_follow(args.follow)
    sol = _solve(args, "view")
    if follow is not None:
        from .follow_layer import check_follow_arm, follow_traces
        check_follow_arm(sol, follow[1], args.follow)
        layers = layers + tuple(follow_traces(*follow))
    forces = None
    if args.forces is not None:
        from .forces_cli import view_forces
        forces = view_forces(sol, arm_path, args.forces)
    frame_layer = None
    if scene is not None:
        from ..scene import ArmBody
        from .scene_layer import scene_layer
        frame_layer = scene_layer(ArmBody.from_config(sol.config, sol.arm), scene)
    from .viewer import write_viewer
    bar = Progress("leg path")
    write_viewer(sol, args.output, steps=40 if args.steps is None else args.steps, progress=bar, layers=layers,
                 arm_path=arm_path, forces=forces, frame_layer=frame_layer)
    bar.close()
    if args.screenshot:
        from .browser import screenshot
        with output_file(args.screenshot) as tmp:
            screenshot(args.output, tmp)
    return 0
