"""Damaged and interrupted stores: a done flag means the chunk's data are there and readable.

``--resume`` checks every done chunk (its files, their checksums, its statuses) and recomputes
the damaged ones, saying so; a fuzz over damaged stores (chunk files deleted, truncated or
garbled, done flags flipped, attributes and array metadata removed) and sweeps killed mid-run
(SIGKILL, SIGINT) ends either with the store an uninterrupted sweep writes, bit for bit, or with
one clear line and exit 2.  Sweeps in this process (workers=0, numpy engine): seconds."""
import json
import os
import random
import shutil
import signal
import subprocess

import numpy as np
import pytest

zarr = pytest.importorskip("zarr", reason="zarr (extra 'sweep') not installed")

from shrm.cli import main  # noqa: E402
from shrm.errors import ShrmError  # noqa: E402
from shrm.sweep import open_map, run_sweep  # noqa: E402
from shrm.sweep.store import FIELDS as STORE_FIELDS  # noqa: E402
from sweep_helpers import (ENGINE, FIELDS, assert_same_as, chunks_done, env, interruptible_shrm_cmd,  # noqa: E402
                           serial_reference, stop, wait_for, write_config)

N, M = 60, 10
#: fuzz cases (each a copy of the store, 1 to 3 damages, a resume): about 0.5 s each
FUZZ_CASES = 24
#: an interrupted sweep: many small chunks, so that a kill lands mid-run
N_KILL, M_KILL = 240, 6
RUN_TIMEOUT_S = 240


@pytest.fixture(scope="module")
def base(tmp_path_factory):
    """(config, an uninterrupted store, its arrays)."""
    tmp = tmp_path_factory.mktemp("damage")
    cfg = write_config(tmp)
    out = tmp / "base.zarr"
    run_sweep(cfg, N, out, chunk=M, workers=0, engine=ENGINE)
    g = zarr.open_group(str(out), mode="r")
    return cfg, out, {f: g[f][:] for f in FIELDS}


def _copy(base, tmp_path, name="m.zarr"):
    out = tmp_path / name
    shutil.copytree(base[1], out)
    return out


def _resume_cli(cfg, out, capsys):
    """(exit code, stdout, stderr) of ``shrm sweep --resume`` in this process."""
    capsys.readouterr()
    rc = main(["sweep", str(cfg), "-n", str(N), "-o", str(out), "--chunk", str(M), "--workers", "0",
               "--engine", ENGINE, "--resume"])
    o = capsys.readouterr()
    return rc, o.out, o.err


#: the number of axes of each array of a store of the paper arm (n = 4)
NDIM = {"legs": 3, "poses": 3, "status": 1, "end_position": 2, "end_rotation": 3, "sigma_min": 2, "cond": 1,
        "k_trans_min": 1, "k_rot_min": 1, "deformation": 2}


def _chunk(out, name, c):
    nd = NDIM[name]
    return out.joinpath(name, "c", str(c), *["0"] * (nd - 1))


def test_resume_recomputes_deleted_and_truncated_chunks_and_says_so(base, tmp_path, capsys):
    cfg, _, ref = base
    out = _copy(base, tmp_path)
    _chunk(out, "poses", 1).unlink()
    with open(_chunk(out, "k_rot_min", 4), "r+b") as f:
        f.truncate(5)
    with pytest.raises(ShrmError, match="'k_rot_min' cannot be read, a chunk is damaged.*--resume"):
        open_map(out)["k_rot_min"]
    rc, stdout, err = _resume_cli(cfg, out, capsys)
    assert rc == 0, err
    assert "(2 computed now (2 of them done before but damaged: data missing or unreadable), 4 done before)" in stdout
    assert_same_as(out, ref)
    assert open_map(out).complete
    assert _resume_cli(cfg, out, capsys)[1].count("(0 computed now, 6 done before)") == 1


def test_a_garbled_chunk_is_caught_by_its_checksum(base, tmp_path):
    cfg, _, ref = base
    out = _copy(base, tmp_path)
    p = _chunk(out, "end_position", 2)
    raw = bytearray(p.read_bytes())
    raw[len(raw) // 2] ^= 0x40  # one bit of the data: same length, still a zstd frame
    p.write_bytes(bytes(raw))
    r = run_sweep(cfg, N, out, chunk=M, workers=0, engine=ENGINE, resume=True)
    assert (r.computed, r.recomputed) == (1, 1)
    assert_same_as(out, ref)


def test_a_done_flag_on_a_chunk_never_written_is_recomputed(base, tmp_path):
    cfg, _, ref = base
    out = _copy(base, tmp_path)
    for name in STORE_FIELDS:  # chunk 3 as a sweep killed before it leaves it, then its flag set
        _chunk(out, name, 3).unlink()
    r = run_sweep(cfg, N, out, chunk=M, workers=0, engine=ENGINE, resume=True)
    assert (r.computed, r.recomputed) == (1, 1) and r.status == {k: v for k, v in r.status.items() if v}
    assert_same_as(out, ref)


def _damage(out, rng):
    """One random damage of the store at ``out``; returns what it did."""
    kind = rng.choice(["delete", "truncate", "garble", "flag-off", "flag-garbage", "attr", "array-meta",
                       "root-meta"])
    c, name = rng.randrange(N // M), rng.choice(list(STORE_FIELDS))
    if kind in ("delete", "truncate", "garble"):
        p = _chunk(out, name, c)
        if not p.exists():
            return f"{kind} {name} {c}: already gone"
        raw = p.read_bytes()
        if kind == "delete":
            p.unlink()
        elif kind == "truncate":
            p.write_bytes(raw[:rng.randrange(len(raw))])
        else:
            b = bytearray(raw)
            b[rng.randrange(len(b))] ^= 1 << rng.randrange(8)
            p.write_bytes(bytes(b))
    elif kind == "flag-off":
        zarr.open_group(str(out), mode="r+")["done"][c] = 0
    elif kind == "flag-garbage":
        out.joinpath("done", "c", str(c)).write_bytes(bytes(rng.randrange(256) for _ in range(rng.randrange(1, 12))))
    elif kind == "attr":
        try:
            meta = json.loads(out.joinpath("zarr.json").read_text())
        except ValueError:
            return "attr: the group's zarr.json already damaged"
        key = rng.choice(sorted(meta["attributes"]))
        del meta["attributes"][key]
        out.joinpath("zarr.json").write_text(json.dumps(meta))
        return f"attr {key}"
    elif kind == "array-meta":
        out.joinpath(name, "zarr.json").unlink(missing_ok=True)
    else:
        p = out.joinpath("zarr.json")
        p.write_bytes(p.read_bytes()[:rng.randrange(1, 200)])
    return f"{kind} {name} {c}"


def test_fuzz_damaged_stores_resume_to_the_same_bits_or_one_line(base, tmp_path, capsys):
    cfg, _, ref = base
    rng = random.Random(20261223)
    outcomes = {"repaired": 0, "refused": 0}
    for case in range(FUZZ_CASES):
        out = _copy(base, tmp_path, f"case{case}.zarr")
        what = [_damage(out, rng) for _ in range(rng.randint(1, 3))]
        rc, stdout, err = _resume_cli(cfg, out, capsys)
        if rc == 0:
            assert_same_as(out, ref)
            outcomes["repaired"] += 1
        else:
            assert rc == 2 and err.startswith("shrm: error: ") and err.count("\n") == 1, (what, err)
            assert "internal error" not in err and "Traceback" not in err, (what, err)
            outcomes["refused"] += 1
        shutil.rmtree(out)
    assert outcomes["repaired"] >= FUZZ_CASES // 2 and outcomes["refused"] >= 1, outcomes


def test_an_interruption_while_the_store_is_made_leaves_nothing(base, tmp_path, monkeypatch):
    cfg, _, ref = base
    from shrm.sweep import store

    made = store._make

    def interrupted(path, *args):
        made(path, *args)
        raise KeyboardInterrupt  # after every array, before the rename

    monkeypatch.setattr(store, "_make", interrupted)
    out = tmp_path / "m.zarr"
    with pytest.raises(KeyboardInterrupt):
        run_sweep(cfg, N, out, chunk=M, workers=0, engine=ENGINE)
    assert os.listdir(tmp_path) == []
    monkeypatch.setattr(store, "_make", made)
    run_sweep(cfg, N, out, chunk=M, workers=0, engine=ENGINE, resume=True)
    assert_same_as(out, ref)


@pytest.fixture(scope="module")
def kill_reference(base):
    return serial_reference(base[0], N_KILL, M_KILL)


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT])
def test_a_sweep_killed_mid_run_is_finished_by_resume(base, kill_reference, tmp_path, capsys, sig):
    cfg = base[0]
    out = tmp_path / "m.zarr"
    args = ("sweep", cfg, "-n", N_KILL, "-o", out, "--chunk", M_KILL, "--engine", ENGINE, "--workers", 0)
    p = subprocess.Popen(interruptible_shrm_cmd(*args), env=env(), stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        wait_for(lambda: chunks_done(out) >= 2 or p.poll() is not None, RUN_TIMEOUT_S, "two chunks done")
        os.killpg(p.pid, sig)  # the whole group, as a terminal's Ctrl-C
        _, stderr = p.communicate(timeout=RUN_TIMEOUT_S)
    finally:
        stop(p, signal.SIGKILL)
    total = N_KILL // M_KILL
    done = chunks_done(out)
    assert 2 <= done < total, "not interrupted mid-sweep"
    if sig == signal.SIGINT:
        assert p.returncode == 130 and stderr.count("\n") == 1 and stderr.startswith("shrm: interrupted"), stderr
    capsys.readouterr()
    assert main([str(a) for a in args] + ["--resume"]) == 0
    assert f"({total - done} computed now" in capsys.readouterr().out
    assert_same_as(out, kill_reference)
    assert np.isnan(kill_reference["cond"]).any()
