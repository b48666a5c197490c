"""The two guards of a sweep's statuses, each pinned to its documented value: the numpy route
flags a sample whose module Jacobian is singular (SINGULAR_JACOBIAN, docs/maps.md "Status
codes"), and the tables of working modes trust only cells whose 8 node paths stay at
sigma_min >= 0.05 and take a sample from them only at sigma_min >= 0.05 (docs/maps.md "How it
is fast", SWEEP_TABLE_SIGMA_MIN)."""
import dataclasses
import importlib
import re
from pathlib import Path

import numpy as np
import pytest

from conftest import EXAMPLES
from shrm import load_config
from shrm.arm.model import Arm
from shrm.sweep import OK, SINGULAR_JACOBIAN, evaluate, sweep_settings
from shrm.sweep.sampling import sample_chunk

#: the documented trust bound of the tables (docs/maps.md, tolerances.SWEEP_TABLE_SIGMA_MIN)
TRUST_SIGMA = 0.05
#: ten times closer to a singularity: a bound this loose must not be what the tables use
LOOSE_SIGMA = 0.005
#: one module (L = 1 m, l = 0.8 m) and a box across a fold (tests/test_sweep_fast.py's FOLD_BOX)
FOLD_MODULE = (1.0, 0.8)
FOLD_BOX = ([1.41, 0.62, 1.38], [1.61, 0.82, 1.58])
DOCS = Path(__file__).resolve().parents[1] / "docs" / "maps.md"


@pytest.fixture(scope="module")
def paper():
    cfg = load_config(EXAMPLES / "paper.toml")
    s = sweep_settings(cfg)
    return cfg, Arm.from_config(cfg), sample_chunk(s.leg_min, s.leg_max, "uniform", 3, 0, 12, 12)


def test_the_numpy_route_flags_a_singular_module_jacobian(paper, monkeypatch):
    ev = importlib.import_module("shrm.sweep.evaluator")
    cfg, arm, legs = paper
    clean = evaluate(arm, legs, cfg.wrench, engine="numpy")
    assert (clean.status == OK).all()
    real = ev.deflection_maps_modules

    def one_singular_module(*a, **kw):
        G, module_cond = real(*a, **kw)
        module_cond = np.array(module_cond)
        module_cond[4, 2] = np.inf  # sample 4, module 3: a singular module Jacobian, G itself finite
        return G, module_cond

    monkeypatch.setattr(ev, "deflection_maps_modules", one_singular_module)
    s = evaluate(arm, legs, cfg.wrench, engine="numpy")
    assert s.status[4] == SINGULAR_JACOBIAN and (np.delete(s.status, 4) == OK).all()
    assert np.isnan(s.k_trans_min[4]) and np.isnan(s.deformation[4]).all()
    np.testing.assert_array_equal(s.end_position, clean.end_position)  # the pose is kept
    np.testing.assert_array_equal(np.delete(s.k_rot_min, 4), np.delete(clean.k_rot_min, 4))


def test_the_trust_bound_is_the_documented_one():
    from shrm.tolerances import SWEEP_TABLE_SIGMA_MIN

    assert SWEEP_TABLE_SIGMA_MIN == TRUST_SIGMA
    assert re.search(r"sigma_min >= 0\.05 \(`SWEEP_TABLE_SIGMA_MIN`\)", DOCS.read_text())


@pytest.fixture(scope="module")
def fold_table():
    pytest.importorskip("numba", reason="numba (extra 'fast') not installed")
    from shrm.modules.ups_ps_rps.sweep_table import mode_table

    return mode_table(*FOLD_MODULE, *FOLD_BOX)


def _corners(a, k):
    g = a.reshape(k, k, k)
    return np.stack([g[i:i + k - 1, j:j + k - 1, c:c + k - 1].ravel() for i in (0, 1) for j in (0, 1)
                     for c in (0, 1)])


def test_trusted_cells_stay_away_from_the_fold(fold_table):
    t = fold_table
    corners = _corners(np.nan_to_num(t.path_sigma, nan=-1.0), t.nodes)
    trusted = t.cell_sign != 0
    assert trusted.any() and (~trusted).any()
    assert (corners[:, trusted] >= TRUST_SIGMA).all()
    # cells a ten times looser bound would trust: all 8 paths regular above LOOSE_SIGMA, one of
    # them below TRUST_SIGMA; the table must not trust any
    near = (corners >= LOOSE_SIGMA).all(0) & (corners < TRUST_SIGMA).any(0)
    assert near.any() and not trusted[near].any()


def test_a_sample_is_taken_from_the_table_only_far_from_the_fold(fold_table):
    from shrm.modules.ups_ps_rps.sweep import table_modes

    L, l = FOLD_MODULE
    cfg = load_config(EXAMPLES / "paper.toml")
    arm = Arm.from_config(cfg.replace(modules=(dataclasses.replace(cfg.modules[0], module=type(cfg.modules[0].module)(L, l)),)))
    lo, hi = np.array([FOLD_BOX[0]]), np.array([FOLD_BOX[1]])
    legs = sample_chunk(lo, hi, "uniform", 7, 0, 4000, 4000)
    _, _, sigma, status, from_table = table_modes(arm, legs, np.array([L]), np.array([l]), (lo, hi))
    assert from_table.any()
    assert (sigma[from_table] >= TRUST_SIGMA).all()
    near = (status == OK) & (sigma[:, 0] >= LOOSE_SIGMA) & (sigma[:, 0] < TRUST_SIGMA)
    assert near.any() and not from_table[near, 0].any()
