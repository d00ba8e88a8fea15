"""Pinhole cameras: the contract's pixel convention, back-projection, projection, look-at."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("open3d")
pytestmark = pytest.mark.perception

from gelato.errors import InputError  # noqa: E402
from gelato.perception.cameras import Camera, transform_points  # noqa: E402


def _camera(T: np.ndarray | None = None) -> Camera:
    return Camera(
        "cam", 8, 6, fx=100.0, fy=120.0, cx=3.5, cy=2.0, T_base_camera=np.eye(4) if T is None else T
    )


def test_pixel_centres_are_integer_coordinates() -> None:
    """A reading z at pixel (u, v) back-projects to ((u - cx) z / fx, (v - cy) z / fy, z): no half pixel."""
    cam = _camera()
    depth = np.zeros((6, 8))
    depth[2, 7] = 2.0  # row v = 2, column u = 7
    points, pixels = cam.points_camera_from_depth(depth)
    np.testing.assert_allclose(points, [[(7 - 3.5) * 2.0 / 100.0, (2 - 2.0) * 2.0 / 120.0, 2.0]])
    assert pixels.tolist() == [2 * 8 + 7]


def test_tilted_plane_backprojects_onto_itself() -> None:
    """Depth of the plane z = 1 + 0.5 x (analytic per pixel centre) lands back on that plane."""
    cam = _camera()
    u, _ = np.meshgrid(np.arange(8.0), np.arange(6.0))
    a = (u - cam.cx) / cam.fx  # x = a z, so z = 1 + 0.5 a z
    depth = 1.0 / (1.0 - 0.5 * a)
    points, _ = cam.points_camera_from_depth(depth)
    np.testing.assert_allclose(points[:, 2], 1.0 + 0.5 * points[:, 0], atol=1e-12)


def test_zero_and_nonfinite_depth_are_no_reading() -> None:
    depth = np.full((6, 8), 1.0)
    depth[0, 0], depth[1, 1], depth[2, 2] = 0.0, np.nan, -1.0
    points, pixels = _camera().points_camera_from_depth(depth)
    assert len(points) == 48 - 3 and {0, 9, 18}.isdisjoint(pixels.tolist())


def test_project_inverts_backprojection_in_the_base_frame() -> None:
    rng = np.random.default_rng(0)
    T = Camera.looking_at("c", [0.5, -0.4, 1.2], [0.0, 0.3, 0.7]).T_base_camera
    cam = _camera(T)
    depth = rng.uniform(0.3, 2.0, size=(6, 8))
    points, pixels = cam.points_base_from_depth(depth)
    uv, z = cam.project(points)
    np.testing.assert_allclose(uv[:, 0], pixels % 8, atol=1e-9)
    np.testing.assert_allclose(uv[:, 1], pixels // 8, atol=1e-9)
    np.testing.assert_allclose(z, depth.reshape(-1)[pixels], atol=1e-12)


def test_looking_at_points_the_optical_axis_at_the_target() -> None:
    eye, target = np.array([0.8, 0.1, 1.3]), np.array([0.0, 0.5, 0.75])
    cam = Camera.looking_at("c", eye, target, width=640, height=480)
    uv, z = cam.project(target[None])
    np.testing.assert_allclose(uv[0], [cam.cx, cam.cy], atol=1e-9)
    assert z[0] == pytest.approx(np.linalg.norm(target - eye))
    assert (cam.cx, cam.cy) == (319.5, 239.5)
    # image rows run downwards: a point above the target appears higher (smaller v)
    uv_up, _ = cam.project((target + np.array([0, 0, 0.05]))[None])
    assert uv_up[0, 1] < cam.cy
    R = cam.T_base_camera[:3, :3]
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)


def test_transform_points_matches_matrix_product() -> None:
    rng = np.random.default_rng(1)
    T = Camera.looking_at("c", rng.normal(size=3), rng.normal(size=3)).T_base_camera
    p = rng.normal(size=(50, 3))
    np.testing.assert_allclose(transform_points(T, p), p @ T[:3, :3].T + T[:3, 3], atol=1e-12)


@pytest.mark.parametrize(
    ("change", "phrase"),
    [
        ({"width": 0}, "width"),
        ({"fx": -1.0}, "fx"),
        ({"depth_scale": 0}, "depth_scale"),
        ({"name": "a/b"}, "slashes"),
        ({"T_base_camera": np.diag([1.0, 1.0, -1.0, 1.0])}, "proper rotation"),
        ({"T_base_camera": np.eye(3)}, "4x4"),
    ],
)
def test_invalid_cameras_are_one_clear_error(change: dict, phrase: str) -> None:
    args = {"name": "cam", "width": 8, "height": 6, "fx": 100.0, "fy": 100.0, "cx": 3.5, "cy": 2.5}
    args.update(change)
    with pytest.raises(InputError, match=phrase):
        Camera(**args)


def test_from_dict_names_missing_keys() -> None:
    with pytest.raises(InputError, match="lacks fx, T_base_camera"):
        Camera.from_dict({"name": "cam0", "width": 4, "height": 4, "fy": 1, "cx": 1, "cy": 1})
