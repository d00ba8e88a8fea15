"""Scene-level batched queries agree with per-primitive queries."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.errors import UnknownObjectError
from gelato.geometry import Cone, Cuboid, Cylinder, Plane, Pose, Sphere
from gelato.scene import Scene, SceneObject


def make_scene() -> Scene:
    return Scene(
        (
            SceneObject("table", Cuboid(size=(1.2, 0.8, 0.04), pose=Pose(position=np.array([0, 0.2, 0.72])))),
            SceneObject(
                "red bowl",
                Cylinder(radius=0.08, height=0.06, pose=Pose(position=np.array([0.1, 0.25, 0.77]))),
            ),
            SceneObject("ball", Sphere(radius=0.05, pose=Pose(position=np.array([-0.3, 0.1, 0.79])))),
            SceneObject(
                "cone", Cone(radius=0.04, height=0.1, pose=Pose(position=np.array([0.3, 0.4, 0.79])))
            ),
            SceneObject("mat", Plane(size=(0.2, 0.2), pose=Pose(position=np.array([0.0, 0.0, 0.741])))),
        )
    )


def test_batched_queries_match_each_primitive() -> None:
    scene = make_scene()
    rng = np.random.default_rng(0)
    for n in (1, 17, 5000):  # 5000 x 5 objects takes the parallel path
        p = rng.uniform([-0.7, -0.3, 0.6], [0.7, 0.7, 1.0], (n, 3))
        q, nrm, sd = scene.query(p)
        assert q.shape == (n, 5, 3) and sd.shape == (n, 5)
        for m, obj in enumerate(scene):
            ref = obj.primitive.query(p)
            np.testing.assert_array_equal(q[:, m], ref.closest_point)
            np.testing.assert_array_equal(nrm[:, m], ref.normal)
            np.testing.assert_array_equal(sd[:, m], ref.signed_distance)
        idx, dist = scene.nearest_object(p)
        np.testing.assert_array_equal(idx, sd.argmin(axis=1))
        np.testing.assert_array_equal(dist, sd.min(axis=1))
        assert scene.min_clearance(p) == sd.min()


def test_lookup_lists_every_name() -> None:
    scene = make_scene()
    assert scene.index("ball") == 2 and "cone" in scene and "piano" not in scene
    with pytest.raises(UnknownObjectError, match="objects: table, red bowl, ball, cone, mat"):
        scene.object("piano")


def test_empty_scene() -> None:
    scene = Scene()
    idx, dist = scene.nearest_object(np.zeros((3, 3)))
    assert idx.tolist() == [-1, -1, -1] and np.isinf(dist).all()
    assert scene.signed_distances(np.zeros((3, 3))).shape == (3, 0)
