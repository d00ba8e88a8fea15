"""Bounding boxes: minimum-area rectangles, support-aligned boxes, the canonical box orientation."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("open3d")
pytestmark = pytest.mark.perception

from gelato.perception.fitting import rotation_from_rotvec  # noqa: E402
from gelato.perception.obb import (  # noqa: E402
    box_closest_to_identity,
    box_symmetries,
    min_area_rectangle,
    pca_box,
    support_aligned_box,
)


def _corners(R: np.ndarray, sizes: np.ndarray) -> np.ndarray:
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
    c = (signs * sizes / 2) @ R.T
    return c[np.lexsort(np.round(c, 9).T)]


@pytest.mark.parametrize("seed", range(5))
def test_min_area_rectangle_holds_the_points_and_finds_a_rotated_rectangle(seed: int) -> None:
    rng = np.random.default_rng(seed)
    angle, (a, b) = rng.uniform(0, np.pi), rng.uniform(0.05, 0.5, 2)
    R = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    local = rng.uniform(-0.5, 0.5, (300, 2)) * [a, b]
    local[:4] = np.array([[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]) * [a, b]  # its corners
    pts = local @ R.T + rng.normal(size=2)
    center, axes, ext = min_area_rectangle(pts)
    np.testing.assert_allclose(sorted(ext), sorted([a, b]), atol=1e-9)
    assert ext[0] >= ext[1]
    assert np.linalg.det(axes) == pytest.approx(1.0)
    inside = (pts - center) @ axes
    assert np.all(np.abs(inside) <= ext / 2 + 1e-9)
    assert ext.prod() <= np.ptp(pts, axis=0).prod() + 1e-12


def test_degenerate_rectangles() -> None:
    c, _, ext = min_area_rectangle(np.array([[1.0, 2.0]]))
    np.testing.assert_allclose(c, [1, 2])
    assert ext.tolist() == [0.0, 0.0]
    _, _, ext = min_area_rectangle(np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]))  # collinear
    assert ext[0] > 0


def test_support_aligned_box_reaches_down_to_the_plane() -> None:
    rng = np.random.default_rng(1)
    pts = rng.uniform([-0.05, -0.03, 0.7], [0.05, 0.03, 0.8], (500, 3))
    box = support_aligned_box(pts, np.array([0.0, 0.0, 1.0]), 0.65)
    assert box.extents[2] == pytest.approx(pts[:, 2].max() - 0.65)
    assert box.center[2] == pytest.approx((0.65 + pts[:, 2].max()) / 2)
    np.testing.assert_allclose(box.R[:, 2], [0, 0, 1])


def test_pca_box_is_a_proper_rotation_holding_the_points() -> None:
    rng = np.random.default_rng(2)
    pts = rng.normal(size=(400, 3)) * [0.3, 0.1, 0.02] @ rotation_from_rotvec(rng.normal(size=3)).T
    box = pca_box(pts)
    assert np.linalg.det(box.R) == pytest.approx(1.0)
    local = (pts - box.center) @ box.R
    assert np.all(np.abs(local) <= box.extents / 2 + 1e-9)
    assert box.extents[0] >= box.extents[1] >= box.extents[2]


def test_the_24_box_symmetries_are_distinct_proper_rotations() -> None:
    sym = box_symmetries()
    assert len(sym) == 24
    assert len({G.tobytes() for G, _ in sym}) == 24
    assert all(np.allclose(G @ G.T, np.eye(3)) and np.linalg.det(G) == pytest.approx(1) for G, _ in sym)


@pytest.mark.parametrize("seed", range(4))
def test_canonical_box_is_the_same_box_closest_to_the_identity(seed: int) -> None:
    rng = np.random.default_rng(seed)
    R = rotation_from_rotvec(rng.normal(size=3) * 2)
    sizes = rng.uniform(0.05, 0.3, 3)
    R2, sizes2 = box_closest_to_identity(R, sizes)
    np.testing.assert_allclose(_corners(R2, sizes2), _corners(R, sizes), atol=1e-9)
    best = max(np.trace(R @ G) for G, _ in box_symmetries())
    assert np.trace(R2) == pytest.approx(best)
