"""shrm.sweep.volume: voxel counts of hand-made point clouds (the counts are exact by
construction: points at voxel centres of a known box, or several points in one voxel)."""
import numpy as np
import pytest

from shrm.errors import ShrmError
from shrm.sweep.volume import doubling_sizes, volume_convergence, workspace_volume


def _box(a, b, c, v, offset=(0.0, 0.0, 0.0)):
    """One point at the centre of each voxel of an a x b x c box of voxels of edge v."""
    i, j, k = np.meshgrid(np.arange(a), np.arange(b), np.arange(c), indexing="ij")
    return (np.stack([i, j, k], -1).reshape(-1, 3) + 0.5) * v + np.asarray(offset) * v


def test_a_box_of_voxel_centres_counts_its_voxels():
    v = 0.1
    p = _box(4, 5, 6, v, offset=(-2, 3, -7))  # anywhere on the grid, negative indices too
    r = workspace_volume(p, v)
    assert r.count == 4 * 5 * 6 and r.points == 120
    assert r.volume == pytest.approx(120 * v**3, rel=1e-12)
    assert r.voxel == v


def test_points_sharing_a_voxel_count_once():
    v = 0.5
    p = _box(3, 3, 3, v)
    jitter = np.random.default_rng(1).uniform(-0.45, 0.45, (5,) + p.shape) * v  # stays in each voxel
    many = (p[None] + jitter).reshape(-1, 3)
    assert workspace_volume(many, v).count == 27
    # half the edge: each voxel of edge v holds 8 voxels of edge v/2, the jittered points touch
    # at most all of them
    assert 27 < workspace_volume(many, v / 2).count <= 27 * 8


def test_a_voxel_is_half_open_and_anchored_at_the_origin():
    v = 1.0
    p = np.array([[0.0, 0.0, 0.0], [0.999, 0.5, 0.5], [1.0, 0.0, 0.0], [-1e-12, 0.0, 0.0]])
    assert workspace_volume(p, v).count == 3  # [0,1) holds the first two; 1.0 and -1e-12 are out


def test_the_count_does_not_depend_on_the_order_of_the_points():
    rng = np.random.default_rng(7)
    p = rng.normal(size=(2000, 3))
    base = workspace_volume(p, 0.3).count
    for _ in range(3):
        assert workspace_volume(p[rng.permutation(len(p))], 0.3).count == base


def test_convergence_is_the_volume_of_each_prefix_and_non_decreasing():
    rng = np.random.default_rng(3)
    p = rng.uniform(-1, 1, (5000, 3))
    sizes = doubling_sizes(len(p), 100)
    assert sizes.tolist() == [156, 312, 625, 1250, 2500, 5000]
    assert doubling_sizes(150, 100).tolist() == [150] and doubling_sizes(8, 1).tolist() == [1, 2, 4, 8]
    c = volume_convergence(p, 0.2, sizes)
    assert np.all(np.diff(c.counts) >= 0)
    assert c.counts.tolist() == [workspace_volume(p[:n], 0.2).count for n in sizes]
    np.testing.assert_allclose(c.volumes, c.counts * 0.2**3, rtol=1e-12)
    # 10 x 10 x 10 voxels fill the cube [-1, 1)^3; 5000 uniform points leave almost none empty
    assert c.counts[-1] <= 1000 and c.counts[-1] > 990
    assert volume_convergence(p, 0.2, [0, 0, 5000]).counts.tolist() == [0, 0, c.counts[-1]]


def test_an_empty_cloud_has_no_volume():
    assert workspace_volume(np.zeros((0, 3)), 0.1).count == 0
    assert volume_convergence(np.zeros((0, 3)), 0.1, [0]).counts.tolist() == [0]


@pytest.mark.parametrize("points,voxel,match", [
    (np.zeros((3, 3)), 0.0, "voxel must be positive"),
    (np.zeros((3, 3)), -0.1, "voxel must be positive"),
    (np.zeros((3, 3)), np.nan, "voxel must be finite"),
    (np.zeros((3, 3)), np.inf, "voxel must be finite"),
    (np.zeros((3, 3)), [0.1, 0.2], "one number"),
    (np.zeros((3, 2)), 0.1, r"shape \(\.\.\., 3\)"),
    (np.zeros((2, 3, 3)), 0.1, r"shape \(k, 3\)"),
    (np.array([[0.0, np.nan, 0.0]]), 0.1, "points must be finite"),
    (np.array([[1e300, 0.0, 0.0]]), 1e-300, "too small"),
], ids=["zero", "negative", "nan", "inf", "two", "cols", "3d", "nan-point", "overflow"])
def test_bad_input_is_one_shrm_error(points, voxel, match):
    with pytest.raises(ShrmError, match=match):
        workspace_volume(points, voxel)


@pytest.mark.parametrize("sizes,match", [
    ([3, 2], "non-decreasing"), ([11], r"0\.\.10"), ([-1], r"0\.\.10"), ([1.5], "integers"),
    ([[1]], "1-D"),
])
def test_bad_sizes_are_one_shrm_error(sizes, match):
    with pytest.raises(ShrmError, match=match):
        volume_convergence(np.zeros((10, 3)), 0.1, sizes)
