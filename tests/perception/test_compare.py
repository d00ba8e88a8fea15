"""Accuracy metrics: matching, symmetry-aware orientation, size, recall."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("open3d")
pytestmark = pytest.mark.perception

from gelato.geometry import Cone, Cuboid, Cylinder, Pose, Sphere  # noqa: E402
from gelato.perception.compare import compare_scenes  # noqa: E402
from gelato.scene import Scene, SceneObject  # noqa: E402


def _q(axis: list[float], deg: float) -> np.ndarray:
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    h = np.radians(deg) / 2
    return np.array([*(np.sin(h) * a), np.cos(h)])


def _scene(*objs: SceneObject) -> Scene:
    return Scene(objs)


def test_same_scene_has_no_error(scene: Scene) -> None:
    cmp = compare_scenes(scene, scene)
    assert cmp.recall == cmp.precision == 1.0 and len(cmp.matches) == len(scene) - 1  # the table is left out
    assert all(m.center_error_m == 0 and m.size_error_m == 0 and m.shape_correct for m in cmp.matches)


def test_a_box_described_differently_is_the_same_box() -> None:
    a = Cuboid(size=(0.1, 0.2, 0.3), pose=Pose(position=np.zeros(3)))
    # turned 90 degrees about z with x and y edges swapped: the same solid
    b = Cuboid(size=(0.2, 0.1, 0.3), pose=Pose(position=np.zeros(3), quaternion_xyzw=_q([0, 0, 1], 90)))
    (m,) = compare_scenes(_scene(SceneObject("a", a)), _scene(SceneObject("b", b))).matches
    assert m.orientation_error_deg == pytest.approx(0, abs=1e-6) and m.size_error_m == pytest.approx(
        0, abs=1e-12
    )
    c = Cuboid(size=(0.1, 0.2, 0.3), pose=Pose(position=np.zeros(3), quaternion_xyzw=_q([0, 0, 1], 10)))
    (m,) = compare_scenes(_scene(SceneObject("a", a)), _scene(SceneObject("c", c))).matches
    assert m.orientation_error_deg == pytest.approx(10)


def test_cylinders_are_symmetric_end_to_end_cones_are_not() -> None:
    flip = _q([1, 0, 0], 180)
    cyl, cyl_flipped = (
        Cylinder(radius=0.05, height=0.1, pose=Pose(position=np.zeros(3), quaternion_xyzw=q))
        for q in (np.array([0, 0, 0, 1.0]), flip)
    )
    (m,) = compare_scenes(_scene(SceneObject("a", cyl)), _scene(SceneObject("b", cyl_flipped))).matches
    assert m.orientation_error_deg == pytest.approx(0, abs=1e-6)
    cone, cone_flipped = (
        Cone(radius=0.05, height=0.1, pose=Pose(position=np.zeros(3), quaternion_xyzw=q))
        for q in (np.array([0, 0, 0, 1.0]), flip)
    )
    (m,) = compare_scenes(_scene(SceneObject("a", cone)), _scene(SceneObject("b", cone_flipped))).matches
    assert m.orientation_error_deg == pytest.approx(180)


def test_sizes_misses_and_wrong_types() -> None:
    truth = _scene(
        SceneObject("ball", Sphere(radius=0.05, pose=Pose(position=np.zeros(3)))),
        SceneObject("far", Sphere(radius=0.05, pose=Pose(position=np.array([1.0, 0, 0])))),
    )
    est = _scene(
        SceneObject("box", Cuboid(size=(0.1, 0.1, 0.12), pose=Pose(position=np.array([0.003, 0, 0])))),
        SceneObject("ghost", Sphere(radius=0.05, pose=Pose(position=np.array([0, 2.0, 0])))),
    )
    cmp = compare_scenes(truth, est)
    (m,) = cmp.matches
    assert not m.shape_correct and m.center_error_m == pytest.approx(0.003)
    assert m.size_error_m == pytest.approx(0.02 / 3) and np.isnan(m.orientation_error_deg)
    assert cmp.missed == ("far",) and cmp.spurious == ("ghost",) and cmp.recall == 0.5
