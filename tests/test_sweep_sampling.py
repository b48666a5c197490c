"""shrm.sweep.sampling and .settings: every chunk is reproducible on its own (bit for bit),
within its stroke limits; sobol chunks are slices of one long sequence; the grid is the tensor
grid; the [sweep] table, its defaults, overrides and one-line errors."""
import numpy as np
import pytest
from scipy.stats import qmc

from conftest import EXAMPLES
from shrm import load_config, parse_config
from shrm.errors import ShrmError
from shrm.sweep import METHODS, sample_chunk, sweep_settings
from shrm.sweep.sampling import SOBOL_BITS, chunk_bounds, grid_points_per_leg, n_chunks
from shrm.sweep.settings import STROKE_FRACTION_DEFAULT

LO = np.array([[0.9, 1.0, 1.1], [0.8, 0.8, 0.8]])
HI = np.array([[1.3, 1.2, 1.5], [1.6, 1.1, 0.9]])
N, M = 530, 64


def _all_chunks(method, seed, order, n=N, m=M, lo=LO, hi=HI):
    parts = {c: sample_chunk(lo, hi, method, seed, c, m, n) for c in order}
    return np.concatenate([parts[c] for c in range(n_chunks(n, m))])


@pytest.mark.parametrize("method", ["uniform", "sobol"])
def test_a_chunk_alone_equals_that_chunk_of_a_full_run(method):
    forward = _all_chunks(method, 5, range(n_chunks(N, M)))
    backward = _all_chunks(method, 5, reversed(range(n_chunks(N, M))))
    assert forward.shape == (N, 2, 3)
    assert np.array_equal(forward.view(np.uint8), backward.view(np.uint8))
    c = 4
    alone = sample_chunk(LO, HI, method, 5, c, M, N)
    assert np.array_equal(alone.view(np.uint8), forward[c * M:(c + 1) * M].view(np.uint8))
    last = sample_chunk(LO, HI, method, 5, n_chunks(N, M) - 1, M, N)
    assert last.shape == (N - (n_chunks(N, M) - 1) * M, 2, 3)
    other = _all_chunks(method, 6, range(n_chunks(N, M)))
    assert not np.array_equal(forward, other)  # the seed matters


@pytest.mark.parametrize("method", ["uniform", "sobol"])
def test_samples_are_within_the_limits_and_fill_them(method):
    x = _all_chunks(method, 1, range(n_chunks(N, M)))
    assert (x >= LO).all() and (x <= HI).all()
    u = (x - LO) / (HI - LO)
    assert (u.min(0) < 0.05).all() and (u.max(0) > 0.95).all()  # spread over each leg's stroke


def test_sobol_chunks_are_slices_of_one_scrambled_sequence_whatever_the_chunk_size():
    one = sample_chunk(LO, HI, "sobol", 9, 0, N, N)
    for m in (1, 7, 64, 128):
        assert np.array_equal(_all_chunks("sobol", 9, range(n_chunks(N, m)), m=m), one), m
    # the sequence is scipy's scrambled Sobol' sequence seeded by default_rng(seed)
    try:
        s = qmc.Sobol(6, scramble=True, bits=SOBOL_BITS, rng=np.random.default_rng(9))
    except TypeError:
        s = qmc.Sobol(6, scramble=True, bits=SOBOL_BITS, seed=np.random.default_rng(9))
    with pytest.warns(UserWarning):
        u = s.random(N)
    assert np.array_equal(one, np.minimum(LO + u.reshape(N, 2, 3) * (HI - LO), HI))


def test_uniform_chunks_are_independent_streams():
    # chunk c's stream is SeedSequence([seed, c]): not a slice of chunk 0's longer stream
    a = sample_chunk(LO, HI, "uniform", 3, 1, M, N)
    b = sample_chunk(LO, HI, "uniform", 3, 0, 2 * M, N)[M:]
    assert not np.array_equal(a, b)
    u = np.random.default_rng(np.random.SeedSequence([3, 1])).random((M, 6)).reshape(M, 2, 3)
    assert np.array_equal(a, LO + u * (HI - LO))


def test_grid_is_the_tensor_grid_over_all_legs_last_leg_fastest():
    lo, hi = LO[:1], HI[:1]
    x = _all_chunks("grid", 0, range(n_chunks(27, 5)), n=27, m=5, lo=lo, hi=hi)
    assert x.shape == (27, 1, 3)
    assert len({tuple(r) for r in x.reshape(27, 3)}) == 27
    for j in range(3):
        assert np.allclose(np.unique(x[:, 0, j]), np.linspace(lo[0, j], hi[0, j], 3))
    assert np.array_equal(x[0, 0], lo[0]) and np.allclose(x[-1, 0], hi[0])
    assert np.allclose(x[1, 0], [lo[0, 0], lo[0, 1], (lo[0, 2] + hi[0, 2]) / 2])  # the last leg first
    assert grid_points_per_leg(4 ** 6, 6) == 4
    with pytest.raises(ShrmError, match=r"N = k\^12.*got 5000, nearest 4096 or 531441"):
        grid_points_per_leg(5000, 12)
    with pytest.raises(ShrmError, match="nearest 8$"):
        sample_chunk(lo, hi, "grid", 0, 0, 5, 5)


def test_chunk_bounds_and_bad_arguments():
    assert n_chunks(N, M) == 9 and chunk_bounds(8, M, N) == (512, 530)
    with pytest.raises(ShrmError, match="chunk 9 outside 0..8"):
        chunk_bounds(9, M, N)
    with pytest.raises(ShrmError, match="unknown method 'halton'"):
        sample_chunk(LO, HI, "halton", 0, 0, M, N)
    with pytest.raises(ShrmError, match="shape"):
        sample_chunk(LO[0], HI[0], "uniform", 0, 0, M, N)
    with pytest.raises(ShrmError, match="at most 2\\^30"):
        sample_chunk(LO, HI, "sobol", 0, 0, M, 2 ** 30 + 1)
    assert METHODS[0] == "uniform"


def _paper(**sweep):
    import tomllib

    data = tomllib.loads((EXAMPLES / "paper.toml").read_text())
    if sweep:
        data["sweep"] = sweep
    return parse_config(data)


def test_settings_defaults_table_and_overrides():
    cfg = load_config(EXAMPLES / "paper.toml")
    s = sweep_settings(cfg)
    legs = np.array([m.legs for m in cfg.modules])
    assert np.array_equal(s.leg_min, legs * (1 - STROKE_FRACTION_DEFAULT))
    assert np.array_equal(s.leg_max, legs * (1 + STROKE_FRACTION_DEFAULT))
    assert (s.method, s.seed) == ("uniform", 0)
    t = sweep_settings(_paper(leg_min=[0.9, [0.8, 0.85, 0.9], 1.0, 1.0], leg_max=1.5, method="sobol", seed=4))
    assert t.leg_min[1].tolist() == [0.8, 0.85, 0.9] and t.leg_min[0].tolist() == [0.9] * 3
    assert (t.leg_max == 1.5).all() and (t.method, t.seed) == ("sobol", 4)
    u = sweep_settings(_paper(leg_min=0.9, method="sobol", seed=4), leg_min=0.95, method="grid", seed=0)
    assert (u.leg_min == 0.95).all() and (u.method, u.seed) == ("grid", 0)
    assert np.array_equal(u.leg_max, s.leg_max)  # the default where neither gives it


@pytest.mark.parametrize("sweep,match", [
    ({"leg_min": 2.0, "leg_max": 1.5}, r"^sweep: leg_min must be below leg_max; module 1 leg r1 has 2 m >= 1.5 m$"),
    ({"leg_min": [1.0, 2.0]}, r"^sweep.leg_min: expected one number, or a list of 4"),
    ({"leg_max": float("nan")}, r"^sweep.leg_max: must be finite"),
    ({"leg_min": -1.0}, r"^sweep.leg_min: must be positive"),
    ({"leg_min": [1.0, [1.0, 2.0], 1.0, 1.0]}, r"^sweep.leg_min\[1\]: expected a list of 3"),
    ({"method": "halton"}, r"^sweep.method: unknown method 'halton' \(use uniform, sobol, grid\)$"),
    ({"method": 3}, r"^sweep.method: expected a string"),
    ({"seed": -1}, r"^sweep.seed"),
    ({"seed": 1.5}, r"^sweep.seed"),
    ({"stroke": 0.1}, r"^sweep: unknown key 'stroke'"),
])
def test_bad_sweep_tables_are_one_line_errors(sweep, match):
    with pytest.raises(ShrmError, match=match) as e:
        sweep_settings(_paper(**sweep))
    assert "\n" not in str(e.value)


def test_bad_overrides_are_errors():
    cfg = load_config(EXAMPLES / "paper.toml")
    with pytest.raises(ShrmError, match="leg_min must be below leg_max"):
        sweep_settings(cfg, leg_min=1.2, leg_max=1.1)
    with pytest.raises(ShrmError, match=r"sweep.leg_max: expected one number, 4"):
        sweep_settings(cfg, leg_max=[1.0, 2.0])
    with pytest.raises(ShrmError, match="finite and positive"):
        sweep_settings(cfg, leg_min=float("inf"))
    with pytest.raises(ShrmError, match="sweep.seed"):
        sweep_settings(cfg, seed=True)


def test_sweep_settings_are_frozen():
    """A sweep's settings cannot change after they are made (a running sweep's tasks share them)."""
    import dataclasses
    s = sweep_settings(load_config(EXAMPLES / "paper.toml"))
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.seed = 1
