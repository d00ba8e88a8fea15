"""The support plane by RANSAC and the clusters standing on it."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("open3d")
pytestmark = pytest.mark.perception

from gelato.perception.clouds import Cloud  # noqa: E402
from gelato.perception.segmentation import SegmentationConfig, find_support_plane, segment_tabletop  # noqa: E402


def _cloud(points: np.ndarray) -> Cloud:
    return Cloud(points, np.full(points.shape, 128, dtype=np.uint8))


def _tabletop(rng: np.random.Generator, tilt: float = 0.0) -> tuple[Cloud, list[np.ndarray]]:
    table = np.column_stack([rng.uniform(-0.4, 0.4, 30000), rng.uniform(0.2, 0.8, 30000), np.zeros(30000)])
    table[:, 2] = 0.74 + tilt * table[:, 0] + 0.001 * rng.normal(size=30000)
    wall = np.column_stack([np.full(40000, -0.5), rng.uniform(0.0, 1.0, 40000), rng.uniform(0.7, 1.5, 40000)])
    objects = []
    for cx, cy in [(0.1, 0.4), (-0.15, 0.6), (0.2, 0.65)]:
        d = rng.normal(size=(2000, 3))
        ball = 0.04 * d / np.linalg.norm(d, axis=1, keepdims=True) + [cx, cy, 0.74 + 0.045]
        objects.append(ball[ball[:, 2] > 0.75])
    return _cloud(np.vstack([table, wall, *objects])), objects


def test_support_plane_skips_walls_and_finds_the_table() -> None:
    rng = np.random.default_rng(0)
    cloud, _ = _tabletop(rng)
    plane = find_support_plane(cloud.voxel_downsample(0.01), SegmentationConfig())
    assert plane is not None
    assert plane.normal[2] > 0.999 and plane.offset_m == pytest.approx(0.74, abs=1e-3)
    np.testing.assert_allclose(sorted(plane.box.extents[:2]), [0.6, 0.8], atol=0.03)
    table = plane.table(0.04)
    assert table.pose.position[2] == pytest.approx(0.72, abs=1e-3) and table.size[2] == 0.04


def test_no_horizontal_plane_means_none() -> None:
    rng = np.random.default_rng(1)
    wall = np.column_stack([np.zeros(5000), rng.uniform(0, 1, 5000), rng.uniform(0, 1, 5000)])
    assert find_support_plane(_cloud(wall), SegmentationConfig()) is None


def test_clusters_on_the_table_are_the_objects() -> None:
    rng = np.random.default_rng(2)
    cloud, objects = _tabletop(rng)
    plane = find_support_plane(cloud.voxel_downsample(0.01), SegmentationConfig())
    assert plane is not None
    clusters = segment_tabletop(cloud, plane, SegmentationConfig(), voxel_m=0.004)
    assert len(clusters) == 3
    found = np.array([c.points.mean(axis=0) for c in clusters])
    for obj in objects:  # each object is one cluster
        assert np.sum(np.linalg.norm(found - obj.mean(axis=0), axis=1) < 0.01) == 1
