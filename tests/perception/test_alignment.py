"""ICP between cameras, restricted to the directions the overlap constrains."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("open3d")
pytestmark = pytest.mark.perception

from gelato.perception.alignment import AlignmentConfig, align_views, constrained_step  # noqa: E402
from gelato.perception.cameras import rigid_correction  # noqa: E402
from gelato.perception.clouds import Cloud  # noqa: E402
from gelato.perception.fitting import rotation_from_rotvec  # noqa: E402


def _T(omega: list[float], t: list[float]) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = rotation_from_rotvec(np.asarray(omega, dtype=float))
    T[:3, 3] = t
    return T


def test_a_plane_constrains_height_and_tilt_but_not_sliding_or_yaw() -> None:
    """Point-to-plane residuals of a table: the step removes lift and tilt, and moves nothing in-plane."""
    rng = np.random.default_rng(0)
    plane = np.column_stack([rng.uniform(-0.5, 0.5, (2000, 2)), np.zeros(2000)])
    normals = np.tile([0.0, 0.0, 1.0], (2000, 1))
    error = _T([0, 0, 0.02], [0.004, -0.003, 0.0]) @ _T([0.01, -0.005, 0], [0.0, 0.0, 0.002])
    p = plane @ error[:3, :3].T + error[:3, 3]
    step, n = constrained_step(p, normals, p[:, 2], 0.05)  # residual: height above the plane
    assert n == 3
    fixed = p @ step[:3, :3].T + step[:3, 3]
    assert np.max(np.abs(fixed[:, 2])) < 1e-4  # flat again (to second order in the angles)
    assert np.max(np.abs(fixed[:, :2] - p[:, :2])) < 1e-4  # no sliding, no yaw
    assert abs(np.arctan2(step[1, 0], step[0, 0])) < 1e-4  # versus the 0.02 rad yaw error


def test_well_spread_normals_constrain_every_direction() -> None:
    rng = np.random.default_rng(1)
    axis = rng.integers(0, 3, 3000)  # points on the six faces of a box: every motion moves some face
    sign = rng.choice([-1.0, 1.0], 3000)
    normals = np.zeros((3000, 3))
    normals[np.arange(3000), axis] = sign
    half = np.array([0.2, 0.1, 0.05])
    points = rng.uniform(-1, 1, (3000, 3)) * half
    points[np.arange(3000), axis] = sign * half[axis]
    T = _T([0.001, -0.002, 0.0015], [0.0003, 0.0002, -0.0001])
    moved = points @ T[:3, :3].T + T[:3, 3]
    residuals = np.einsum("ij,ij->i", moved - points, normals)
    step, n = constrained_step(moved, normals, residuals, 0.05)
    assert n == 6
    np.testing.assert_allclose(step @ T, np.eye(4), atol=2e-5)


def _cloud(points: np.ndarray) -> Cloud:
    return Cloud(points, np.zeros(points.shape, dtype=np.uint8))


def test_icp_undoes_a_height_and_tilt_error_between_two_views_of_a_table() -> None:
    """Two clouds of the same table and boxes; the second is lifted and tilted: ICP brings it back."""
    rng = np.random.default_rng(2)
    table = np.column_stack([rng.uniform(-0.5, 0.5, (20000, 2)), np.zeros(20000)])
    boxes = []
    for cx, cy in [(0.1, 0.1), (-0.2, 0.15), (0.0, -0.2)]:  # box tops and one side each
        top = np.column_stack([rng.uniform(-0.04, 0.04, (1500, 2)) + np.array([cx, cy]), np.full(1500, 0.08)])
        side = np.column_stack(
            [np.full(1500, cx + 0.04), rng.uniform(-0.04, 0.04, 1500) + cy, rng.uniform(0, 0.08, 1500)]
        )
        boxes += [top, side]
    scene_points = np.vstack([table, *boxes])
    error = _T([0.004, -0.003, 0.0], [0.0, 0.0, 0.004])
    moved = scene_points @ error[:3, :3].T + error[:3, 3] + 0.0005 * rng.normal(size=scene_points.shape)
    reports = align_views(["a", "b"], [_cloud(scene_points), _cloud(moved)], AlignmentConfig(voxel_m=0.01))
    fix = reports[1]
    assert fix.applied and fix.constrained >= 3 and fix.fitness > 0.5
    residual = fix.correction @ error
    translation, rotation = rigid_correction(residual)
    before_t, before_r = rigid_correction(error)
    assert translation < 0.25 * before_t and rotation < 0.25 * before_r


def test_disabled_or_single_view_icp_reports_identity() -> None:
    cloud = _cloud(np.random.default_rng(3).normal(size=(100, 3)))
    reports = align_views(["a", "b"], [cloud, cloud], AlignmentConfig(enabled=False))
    assert [r.applied for r in reports] == [False, False] and reports[1].reason == "ICP disabled"
    assert len(align_views(["a"], [cloud], AlignmentConfig())) == 1
