"""shrm.verify.pinocchio_tree: the spanning tree built through Pinocchio's API against the one
its MJCF parser reads from the same exported model (same joints, frames, inertias; rnea at the
same state), and SegmentedRnea (the tree cut into segments) against one rnea of the whole."""
import functools

import numpy as np
import pytest

from shrm.verify.mjcf import arm_mjcf
from test_dynamics import _arm, _random_inertia, _random_ten_module_arm

pin = pytest.importorskip("pinocchio")

#: 1 (relative to the largest joint force).  The same model (the same floats, the same joint
#: order) gives the same tau; by segments the same recursion re-associated: rounding only,
#: measured 0 .. 7e-16 at n = 4, 10.
TREE_REL = 1e-12


def _paper():
    _, arm, legs = _arm("paper.toml")
    return arm, legs, _random_inertia(arm, np.random.default_rng(1))


@functools.lru_cache(maxsize=1)
def _ten():
    arm, inert, (r, _, _, _) = _random_ten_module_arm()
    return arm, r(0.0), inert


def _models(arm, legs, inert):
    from shrm.verify.pinocchio_dynamics import _build
    from shrm.verify.pinocchio_tree import build_tree

    poses = arm.per_module(lambda m, _, x: m.continuation(x)[0], legs, tail=(3,))
    mj = arm_mjcf(arm, legs, poses, inertia=inert)
    return mj.xml, _build(pin, mj, inert.gravity)[0], build_tree(pin, mj.xml)


def _state(model, seed=0):
    rng = np.random.default_rng(seed)
    return pin.normalize(model, rng.normal(size=model.nq)), *rng.normal(size=(2, model.nv))


def _rel(t, ref):
    return np.abs(np.asarray(t) - ref).max() / np.abs(ref).max()


@pytest.mark.parametrize("case", [_paper, _ten], ids=["paper n=4", "mixed n=10"])
def test_api_tree_is_the_parsers_tree(case):
    xml, parsed, tree = _models(*case())
    assert (tree.nq, tree.nv, list(tree.names)) == (parsed.nq, parsed.nv, list(parsed.names))
    assert [f.name for f in tree.frames] == [f.name for f in parsed.frames]
    q, v, a = _state(parsed)
    ref = np.array(pin.rnea(parsed, parsed.createData(), q, v, a))
    assert np.abs(ref).max() > 1.0                       # a real load: gravity, masses, rates
    assert _rel(pin.rnea(tree, tree.createData(), q, v, a), ref) <= TREE_REL
    dp, dt = parsed.createData(), tree.createData()
    pin.framesForwardKinematics(parsed, dp, q)
    pin.framesForwardKinematics(tree, dt, q)
    assert max(np.abs(dp.oMf[k].homogeneous - dt.oMf[k].homogeneous).max() for k in range(tree.nframes)) < 1e-12


@pytest.mark.parametrize("case, per", [(_paper, 1), (_ten, 3)], ids=["paper n=4 by 1", "mixed n=10 by 3"])
def test_segmented_rnea_is_one_rnea(case, per):
    from shrm.verify.pinocchio_tree import SegmentedRnea

    arm, legs, inert = case()
    xml, _, tree = _models(arm, legs, inert)
    seg = SegmentedRnea(pin, xml, [f"m{k}_base" for k in range(1 + per, arm.n + 1, per)])
    assert len(seg.segs) == -(-arm.n // per) and (seg.nq, seg.nv) == (tree.nq, tree.nv)
    q, v, a = _state(tree, 1)
    assert _rel(seg.rnea(q, v, a), np.array(pin.rnea(tree, tree.createData(), q, v, a))) <= TREE_REL


def test_root_with_joints_is_refused():
    from shrm.errors import ShrmError
    from shrm.verify.pinocchio_tree import build_tree

    xml = _models(*_paper())[0]
    with pytest.raises(ShrmError, match="root body 'm1_leg1' has joints"):
        build_tree(pin, xml, root="m1_leg1")
