"""The renderer: depth along the optical axis through integer pixel centres, masks, determinism."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("open3d")
pytestmark = pytest.mark.perception

from gelato.geometry import Cuboid, Pose, Sphere  # noqa: E402
from gelato.geometry.mesh import tessellation_error  # noqa: E402
from gelato.perception import NOISELESS, RenderConfig, render_views  # noqa: E402
from gelato.perception.cameras import Camera  # noqa: E402
from gelato.perception.render import mask_label, object_rgb, perturb_calibration  # noqa: E402
from gelato.scene import Scene, SceneObject  # noqa: E402

IDEAL = RenderConfig(noise=NOISELESS, masks=True, color_sigma=0.0)


def _ball_scene() -> tuple[Scene, Sphere]:
    ball = Sphere(radius=0.1, pose=Pose(position=np.array([0.03, -0.02, 1.0])))
    return Scene((SceneObject("ball", ball),)), ball


def test_depth_matches_an_independent_ray_sphere_intersection() -> None:
    """For each pixel centre (u, v) the ray d = ((u - cx)/fx, (v - cy)/fy, 1) meets the sphere at t = z."""
    scene, ball = _ball_scene()
    cam = Camera("c", 40, 30, fx=50.0, fy=55.0, cx=19.5, cy=14.5)
    (view,) = render_views(scene, [cam], IDEAL)
    u, v = np.meshgrid(np.arange(40.0), np.arange(30.0))
    d = np.stack([(u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, np.ones_like(u)], axis=-1)
    c, r = ball.pose.position, ball.radius
    # |t d - c|^2 = r^2  ->  (d.d) t^2 - 2 (d.c) t + c.c - r^2 = 0, nearest root
    a, b, cc = np.sum(d * d, -1), np.sum(d * c, -1), c @ c - r * r
    disc = b * b - a * cc
    hit = disc > 0
    t = np.where(hit, (b - np.sqrt(np.where(hit, disc, 0))) / a, 0)
    inside = hit & (disc > 1e-4)  # away from the silhouette, where the polygon and the sphere differ
    assert np.array_equal(view.depth_m > 0, hit) or np.mean((view.depth_m > 0) != hit) < 0.03
    tol = tessellation_error(ball, IDEAL.segments) / 0.2 + 0.5e-3  # sagitta at grazing < this, plus one unit
    assert np.max(np.abs(view.depth_m[inside] - t[inside])) < 2 * tol


def test_ideal_depth_backprojects_onto_the_surfaces(scene: Scene) -> None:
    from gelato.perception import camera_rig

    cams = camera_rig(scene, 3, width=96, height=72, fx=92.0)
    for view in render_views(scene, cams, IDEAL):
        points, _ = view.camera.points_base_from_depth(view.depth_m)
        sd = np.min(np.abs(scene.signed_distances(points)), axis=1)
        assert np.quantile(sd, 0.99) < 1.5e-3 and len(points) > 1000


def test_masks_are_the_visible_pixels_of_each_object(scene: Scene) -> None:
    from gelato.perception import camera_rig

    (view,) = render_views(scene, camera_rig(scene, 1, width=96, height=72, fx=92.0), IDEAL)
    assert set(view.masks) == {mask_label(o.name) for o in scene.objects}
    union = np.zeros(view.depth_m.shape, dtype=bool)
    for label, mask in view.masks.items():
        assert not np.any(union & mask), "masks overlap"
        union |= mask
        obj = scene.object(label.replace("_", " "))
        points, _ = view.camera.points_base_from_depth(view.depth_m, mask)
        assert np.quantile(np.abs(obj.primitive.signed_distance(points)), 0.95) < 2e-3
    assert np.array_equal(union, view.depth_m > 0)


def test_same_seed_same_images_other_seed_other_noise(scene: Scene) -> None:
    from gelato.perception import camera_rig

    cams = camera_rig(scene, 1, width=64, height=48, fx=61.0)
    a = render_views(scene, cams, RenderConfig(), np.random.default_rng(3))[0]
    b = render_views(scene, cams, RenderConfig(), np.random.default_rng(3))[0]
    c = render_views(scene, cams, RenderConfig(), np.random.default_rng(4))[0]
    assert np.array_equal(a.depth_m, b.depth_m) and np.array_equal(a.color, b.color)
    assert not np.array_equal(a.depth_m, c.depth_m)


def test_colours_follow_attributes_then_name_words() -> None:
    box = Cuboid(size=(0.1, 0.1, 0.1))
    assert object_rgb(SceneObject("thing", box, {"color": "blue"}), 0) == (30, 80, 200)
    assert object_rgb(SceneObject("orange", box), 0) == (240, 140, 20)
    assert object_rgb(SceneObject("red mug", box), 5) == (200, 30, 30)


def test_perturbed_calibration_moves_all_but_the_first_camera_by_the_asked_amount() -> None:
    rng = np.random.default_rng(0)
    cams = [Camera.looking_at(f"c{k}", [np.cos(k), np.sin(k), 1.0], [0, 0, 0]) for k in range(3)]
    out = perturb_calibration(cams, 0.005, 0.5, rng)
    np.testing.assert_array_equal(out[0].T_base_camera, cams[0].T_base_camera)
    for a, b in zip(cams[1:], out[1:], strict=True):
        E = np.linalg.inv(a.T_base_camera) @ b.T_base_camera
        assert np.linalg.norm(E[:3, 3]) == pytest.approx(0.005)
        angle = np.degrees(np.arccos((np.trace(E[:3, :3]) - 1) / 2))
        assert angle == pytest.approx(0.5, abs=1e-6)
