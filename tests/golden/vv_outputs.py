"""The verification models and pictures of examples/paper.toml as text, for tests/test_vv_golden.py.

    PYTHONPATH=src .venv/bin/python tests/golden/vv_outputs.py   # writes tests/golden/vv/*

Each output is a text (floats written by ``repr``, exact): the MJCF document, the OpenSees,
MuJoCo and Bertini checks (their JSON without wall times), the data of every line, scatter and
text of the arm and assembly-mode figures, and the plotly JSON of the viewer (working state
only, and an 8-step leg path).  Recorded from the code before viz/ and verify/ were made
type-generic (issue 25); regenerate only in a commit of its own that says why the bits changed.

The bits depend on the CPU as well as the code (numpy's SIMD loops: tests/golden/record.py's
``platform``): ``vv_outputs.py --platform`` writes, into vv-<platform>/ beside vv/, this
machine's outputs that differ from vv/'s, made by the code on PYTHONPATH (not src/: the
recording's code, its commit in the commit message), and the test accepts either.
"""
import json
import pathlib
import sys

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
TARGET = HERE / "vv"
#: the outputs that need an optional engine, by engine module
ENGINE_OF = {"opensees": "openseespy", "mujoco": "mujoco", "bertini": "bertini"}


def _solution():
    from shrm import load_config, solve_arm

    return solve_arm(load_config(ROOT / "examples" / "paper.toml"))


def _dump(obj):
    return json.dumps(obj, indent=0, sort_keys=True) + "\n"


def _figure_data(fig):
    """Every line's 3-D data, every scatter's offsets and every text of a matplotlib figure."""
    out = []
    for ax in fig.axes:
        lines = [[np.asarray(a, float).tolist() for a in ln.get_data_3d()] if hasattr(ln, "get_data_3d")
                 else [np.asarray(a, float).tolist() for a in ln.get_data()] for ln in ax.get_lines()]
        scat = [[np.asarray(a, float).tolist() for a in c._offsets3d] for c in ax.collections
                if hasattr(c, "_offsets3d")]
        polys = [np.asarray(v, float).tolist() for c in ax.collections if hasattr(c, "_vec")
                 for v in [c._vec]]
        texts = [t.get_text() for t in ax.texts] + [ax.get_title()]
        out.append(dict(lines=lines, scatter=scat, polys=polys, texts=texts))
    labels = [t.get_text() for lg in fig.legends for t in lg.get_texts()]
    labels += [t.get_text() for ax in fig.axes if ax.get_legend() for t in ax.get_legend().get_texts()]
    return dict(axes=out, legend=labels, suptitle=fig._suptitle.get_text() if fig._suptitle else "")


def _viewer(sol, steps):
    from shrm.viz.viewer import viewer_figure

    fig = viewer_figure(sol, steps=steps)
    return _dump(dict(data=[t.to_plotly_json() for t in fig.data],
                      frames=[[t.to_plotly_json() for t in f.data] for f in fig.frames]))


def outputs(names=None):
    """{file name: text} of the outputs (all, or those in ``names``)."""
    import matplotlib

    matplotlib.use("Agg")
    from shrm.verify.bertini_check import check_bertini
    from shrm.verify.mjcf import solution_mjcf
    from shrm.verify.mujoco_check import check_mujoco
    from shrm.verify.opensees_check import check_opensees
    from shrm.verify.bertini_check import module_modes_bertini
    from shrm.viz.arm_figure import plot_arm, plot_modes

    sol = _solution()

    def bertini():
        d = check_bertini(sol).to_json()
        for m in d["modules"]:
            m.pop("seconds")
        d["modes"] = [module_modes_bertini(m, r).poses.tolist() for m, r in zip(sol.arm.modules, sol.legs)]
        return _dump(d)

    makers = {
        "mjcf.xml": lambda: solution_mjcf(sol).xml,
        "opensees.json": lambda: _dump(check_opensees(sol).to_json()),
        "mujoco.json": lambda: _dump(check_mujoco(sol).to_json()),
        "bertini.json": bertini,
        "arm_figure.json": lambda: _dump(_figure_data(plot_arm(sol))),
        "arm_figure_frames.json": lambda: _dump(_figure_data(plot_arm(sol, frames=True))),
        "modes_figure.json": lambda: _dump(_figure_data(plot_modes(sol, 2, frames=True))),
        "viewer_0.json": lambda: _viewer(sol, 0),
        "viewer_8.json": lambda: _viewer(sol, 8),
    }
    return {k: f() for k, f in makers.items() if names is None or k in names}


def platform_target():
    """This machine's folder of the outputs that differ from vv/'s: vv-<platform>."""
    import record

    return HERE / f"vv-{record.platform()}"


if __name__ == "__main__":
    if "--platform" in sys.argv[1:]:
        sys.path.insert(0, str(HERE))
        where = platform_target()
        for name, text in outputs().items():
            if (TARGET / name).read_text(encoding="utf-8") != text:
                where.mkdir(exist_ok=True)
                (where / name).write_text(text, encoding="utf-8")
                print(where.name, name, len(text))
        sys.exit(0)
    sys.path.insert(0, str(ROOT / "src"))
    TARGET.mkdir(exist_ok=True)
    for name, text in outputs().items():
        (TARGET / name).write_text(text, encoding="utf-8")
        print(name, len(text))
