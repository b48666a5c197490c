"""``shrm warmup`` and the compile notice: no command is silent for a minute.

numba compiles a kernel on its first call (about a minute for all of them); after ``shrm warmup``
no command compiles anything (each runs in a fresh process and would print the notice), and a
command that is about to compile says so on stderr before it waits.
"""
import io
import os
import subprocess
import sys

import pytest

from shrm import _numba_cache
from shrm._numba_cache import COMPILE_NOTICE, compile_notice, watch_compilation
from shrm.cli import main

from conftest import EXAMPLES, ROOT

pytest.importorskip("numba")

PAPER = str(EXAMPLES / "paper.toml")
LIMITS = str(EXAMPLES / "paper_limits.toml")
RPS3 = str(EXAMPLES / "rps3.toml")
HEXAPODS = str(EXAMPLES / "hexapods.toml")


def _run(*argv):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src"), env.get("PYTHONPATH", "")])
    return subprocess.run([sys.executable, "-m", "shrm", *argv], capture_output=True, text=True, timeout=1800,
                          env=env, cwd=str(ROOT))


def _fresh_kernel():
    """A numba function never compiled before in this process (no disk cache)."""
    from numba import njit

    return njit(cache=False)(lambda x: x + 1.0)


def test_the_notice_comes_once_before_the_first_compilation():
    import shrm.modules.ups_ps_rps._kernels  # noqa: F401  (the guard registers the listener)

    seen, out = [], io.StringIO()
    notice = compile_notice(out)

    def record(name, starting):
        seen.append((name, starting, out.getvalue()))

    with watch_compilation(notice), watch_compilation(record):
        _fresh_kernel()(1.0)
        _fresh_kernel()(2.0)
    assert out.getvalue() == COMPILE_NOTICE + "\n"
    assert seen[0][1] and seen[0][2] == COMPILE_NOTICE + "\n"  # said before the first compilation
    assert sum(s for _, s, _ in seen) == 2
    assert not _numba_cache._watchers
    _fresh_kernel()(3.0)  # outside the block: nothing more
    assert out.getvalue() == COMPILE_NOTICE + "\n"


def test_a_command_that_compiles_says_so_on_stderr_first(tmp_path):
    code = ("import shrm.arm.solve as s\nfrom numba import njit\nsolve = s.solve_arm\n"
            "def first(*a, **k):\n    njit(cache=False)(lambda x: x * 2.0)(1.0)\n    return solve(*a, **k)\n"
            "s.solve_arm = first\nfrom shrm._entry import main\n"
            f"raise SystemExit(main(['solve', {PAPER!r}]))\n")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src"), env.get("PYTHONPATH", "")])
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=1800, env=env)
    assert r.returncode == 0, r.stderr
    assert r.stderr.splitlines()[0] == COMPILE_NOTICE
    assert "Table I" in r.stdout


#: every command that runs kernels, as a user first runs it
COMMANDS = [
    ["solve", PAPER],
    ["ik", LIMITS, "--target", "0.5", "0.5", "3.5"],
    ["ik", LIMITS, "--target", "0.5", "0.5", "3.5", "--rpy", "0", "10", "0"],
    ["path", LIMITS, "--line", "0.5", "0.5", "3.5", "--to", "0.6", "0.5", "3.4", "--steps", "10"],
    # a module changes branch at one sample: the continuity check's finer steps on one sample
    ["path", LIMITS, "--line", "0.5", "0.5", "3.5", "--to", "0.6", "0.5", "3.4", "--steps", "50"],
    ["path", LIMITS, "--circle", "0.5", "0.5", "3.5", "--radius", "0.05", "--steps", "10", "--position-only"],
    ["view", PAPER, "-o", "{tmp}/v.html"],
    ["plot", PAPER, "-o", "{tmp}/a.png"],
    ["sweep", LIMITS, "-n", "50", "-o", "{tmp}/m.zarr", "--workers", "0"],
    # the other types' kernels (the warm-up's arms of every registered type with a warm-up module)
    ["sweep", RPS3, "-n", "50", "-o", "{tmp}/r.zarr", "--workers", "0"],
    ["solve", HEXAPODS],
]


@pytest.fixture(scope="module")
def warmed():
    r = _run("warmup", "--all-types")
    assert r.returncode == 0, r.stderr
    assert "the kernels of solve, view, ik, path, sweep, dynamics, follow for " in r.stdout
    return r


@pytest.mark.parametrize("argv", COMMANDS, ids=[f"{k}-{a[0]}" for k, a in enumerate(COMMANDS)])
def test_after_warmup_no_command_compiles(warmed, argv, tmp_path):
    r = _run(*[a.replace("{tmp}", str(tmp_path)) for a in argv])
    assert r.returncode in (0, 1), r.stderr
    assert COMPILE_NOTICE not in r.stderr, f"shrm {argv[0]} compiled after shrm warmup"


def test_the_warm_up_has_an_arm_of_every_type_with_a_warm_up_module():
    """One warm-up arm per registered type that gives a warm-up module (the default type's first),
    each a valid config of four modules of that type, found through the registry only."""
    from shrm.io.config import parse_config
    from shrm.modules import DEFAULT_MODULE_TYPE, MODULE_TYPES
    from shrm.warmup import WARMUP_SCALES, _scaled, warmup_configs

    configs = warmup_configs("all")
    kinds = [k for k, c in MODULE_TYPES.items() if c.warmup_table is not None or k == DEFAULT_MODULE_TYPE]
    assert [name for name, _ in configs] == [DEFAULT_MODULE_TYPE] + [k for k in kinds if k != DEFAULT_MODULE_TYPE]
    assert len(configs) == len(MODULE_TYPES) >= 3
    for name, config in configs:
        for s in WARMUP_SCALES:
            cfg = parse_config(_scaled(config, s), source=f"warm-up arm of {name}")
            assert [m.type for m in cfg.modules] == [name] * 4


def test_the_default_warm_up_is_the_default_type_only_and_a_config_asks_for_its_types(tmp_path):
    """A new user's ``shrm warmup`` compiles the paper's type's kernels only; a config's types or
    every type on request; an unknown type or both requests are one line, exit 2."""
    from shrm.modules import DEFAULT_MODULE_TYPE, MODULE_TYPES
    from shrm.warmup import warmup_configs, warmup_types

    assert warmup_types() == (DEFAULT_MODULE_TYPE,)
    assert [k for k, _ in warmup_configs()] == [DEFAULT_MODULE_TYPE]
    other = next(k for k, c in MODULE_TYPES.items() if k != DEFAULT_MODULE_TYPE and c.warmup_table is not None)
    assert warmup_types([other]) == (other,)
    assert warmup_types([other, DEFAULT_MODULE_TYPE]) == (DEFAULT_MODULE_TYPE, other)
    assert len(warmup_types("all")) == len(MODULE_TYPES)
    r = _run("warmup", RPS3, "--all-types")
    assert r.returncode == 2 and "not both" in r.stderr and "Traceback" not in r.stderr, r.stderr
    bad = tmp_path / "bad.toml"
    bad.write_text((EXAMPLES / "rps3.toml").read_text().replace('type = "3-RPS"', 'type = "no-such-type"'))
    r = _run("warmup", str(bad))
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr


def test_after_warmup_shrm_dynamics_compiles_nothing(warmed, tmp_path):
    """``shrm dynamics`` on a path file of legs (the poses by the continuation) after the warm-up."""
    import numpy as np

    from shrm.io.config import load_config

    cfg = load_config(EXAMPLES / "paper_dynamics.toml")
    t = np.linspace(0.0, 1.0, 5)
    legs = np.array([m.legs for m in cfg.modules]) + 0.01 * np.sin(t)[:, None, None]
    head = ["t_s"] + [f"m{i}_r{j}_m" for i in range(1, cfg.n + 1) for j in range(1, 4)]
    rows = [",".join(head)] + [",".join(repr(float(x)) for x in [tk, *lk.ravel()]) for tk, lk in zip(t, legs)]
    (tmp_path / "p.csv").write_text("\n".join(rows) + "\n")
    r = _run("dynamics", str(EXAMPLES / "paper_dynamics.toml"), "--path", str(tmp_path / "p.csv"))
    assert r.returncode == 0, r.stderr
    assert COMPILE_NOTICE not in r.stderr, "shrm dynamics compiled after shrm warmup"


def _long_legged_paper(tmp_path, r):
    """examples/paper.toml with module 1's legs all ``r`` (m; the module: L = 1.1 m)."""
    src = (EXAMPLES / "paper.toml").read_text()
    assert src.count("legs = [1.10, 1.30, 1.40]") == 1
    cfg = tmp_path / "long.toml"
    cfg.write_text(src.replace("legs = [1.10, 1.30, 1.40]", f"legs = [{r}, {r}, {r}]"))
    return str(cfg)


@pytest.mark.parametrize("r", ["3000.0", "1e6"])
def test_after_warmup_a_long_legged_solve_compiles_nothing(warmed, tmp_path, r):
    """Legs long compared with the module (rms leg > 4 L) take kernels ordinary legs do not (the
    lane roots of two polynomials, kernels().poly_roots; past ~1e4 L the tolerances' rounding
    floors too): the warm-up solves such modules as well (warmup_extra_tables).  Before, the
    first long-legged ``shrm solve`` after ``shrm warmup`` compiled poly_roots."""
    res = _run("solve", _long_legged_paper(tmp_path, r))
    assert res.returncode == 0, res.stderr
    assert COMPILE_NOTICE not in res.stderr, f"a solve with legs of {r} m compiled after shrm warmup"


def test_the_warm_up_solves_long_legs_of_the_default_type():
    """The default type's extra warm-up modules are valid, solvable one-module arms with long legs
    (both routes: as given, and with the rounding floors), warmed with the default type."""
    import numpy as np

    from shrm.arm.solve import solve_arm
    from shrm.io.config import parse_config
    from shrm.modules import DEFAULT_MODULE_TYPE
    from shrm.modules.ups_ps_rps.fk_all import _needs_floors
    from shrm.modules.ups_ps_rps.polynomial import long_legs
    from shrm.warmup import warmup_extra_configs

    configs = warmup_extra_configs()
    assert [name for name, _ in configs] == [DEFAULT_MODULE_TYPE] * 2
    floors = []
    for name, config in configs:
        cfg = parse_config(config, source=config["title"])
        assert [m.type for m in cfg.modules] == [name]
        assert solve_arm(cfg, engine="numpy").poses.shape == (1, 3)  # (solvable: real modes)
        (table,) = config["modules"]
        L, legs = np.array([table["L"]]), np.array([table["legs"]])
        assert long_legs(L, legs).all()
        floors.append(bool(_needs_floors(L, legs)))
    assert floors == [False, True]


def test_warmup_without_numba_says_there_is_nothing_to_compile(monkeypatch, capsys):
    import shrm.engine

    monkeypatch.setattr(shrm.engine, "numba_available", lambda: False)
    assert main(["warmup"]) == 0
    assert "numba is not installed" in capsys.readouterr().out


def test_warmup_shows_its_progress_on_a_terminal(monkeypatch):
    """The bar names the step and the kernel numba is compiling (a fake warm-up of two steps)."""
    import shrm.warmup as w
    from shrm.progress import Progress

    class TTY(io.StringIO):
        def isatty(self):
            return True

    tty = TTY()
    monkeypatch.setattr(w, "STEPS", (("solve", lambda state: _fresh_kernel()(1.0)), ("ik", lambda state: None)))
    report = w.warm_up(progress=Progress("compiling", stream=tty))
    assert report.compiled == 1 and report.steps == ("solve", "ik")
    text = tty.getvalue()
    assert "compiling [" in text and "solve: _fresh_kernel" in text and "2/2" in text, text
