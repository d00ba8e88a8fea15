"""Coloured clouds: the voxel grid, and the paper's cleaning steps."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("open3d")
pytestmark = pytest.mark.perception

from gelato.perception.clouds import CleaningConfig, Cloud, clean_object_cloud  # noqa: E402


def _cloud(points: np.ndarray) -> Cloud:
    return Cloud(points, np.full(points.shape, 128, dtype=np.uint8))


def test_voxel_grid_averages_each_cube_and_ignores_input_order() -> None:
    rng = np.random.default_rng(0)
    points = rng.uniform(-0.1, 0.1, (5000, 3))
    colors = rng.integers(0, 256, (5000, 3), dtype=np.uint8)
    cloud = Cloud(points, colors)
    grid = cloud.voxel_downsample(0.02)
    cells = np.unique(np.floor(points / 0.02), axis=0)
    assert len(grid) == len(cells)
    # each output point is the mean of its cube's points, hence inside that cube
    assert len(np.unique(np.floor(grid.points / 0.02), axis=0)) == len(cells)
    shuffled = cloud.select(rng.permutation(5000)).voxel_downsample(0.02)
    np.testing.assert_allclose(shuffled.points, grid.points, atol=1e-12)
    assert np.array_equal(shuffled.colors, grid.colors)
    one = _cloud(np.array([[0.001, 0.001, 0.001], [0.003, 0.003, 0.003]])).voxel_downsample(0.01)
    np.testing.assert_allclose(one.points, [[0.002, 0.002, 0.002]])


def test_voxel_grid_of_nothing_or_without_a_size_is_the_cloud() -> None:
    assert len(Cloud.empty().voxel_downsample(0.01)) == 0
    cloud = _cloud(np.zeros((3, 3)))
    assert cloud.voxel_downsample(0.0) is cloud


def test_cleaning_drops_stray_points_and_keeps_the_main_cluster() -> None:
    rng = np.random.default_rng(3)
    main = rng.normal(size=(1500, 3)) * 0.02
    far = rng.normal(size=(40, 3)) * 0.01 + [0.3, 0, 0]  # a second, small cluster
    stray = rng.uniform(-0.2, 0.2, (20, 3))
    cleaned = clean_object_cloud(_cloud(np.vstack([main, far, stray])), CleaningConfig())
    assert 1300 < len(cleaned) <= 1500
    assert np.all(np.linalg.norm(cleaned.points, axis=1) < 0.15)
    paper = CleaningConfig.paper()
    assert (
        paper.outlier_neighbors,
        paper.outlier_std_ratio,
        paper.dbscan_eps_m,
        paper.dbscan_min_points,
    ) == (20, 1.0, 0.15, 15)
