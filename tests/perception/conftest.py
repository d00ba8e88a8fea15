"""Shared fixtures of the perception tests: one known tabletop scene, rendered small and fast."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.geometry import Cone, Cuboid, Cylinder, Pose, Sphere
from gelato.scene import Scene, SceneObject

#: image size of the test renders (a quarter of a D435's pixels keeps every test quick)
WIDTH, HEIGHT, FX = 320, 240, 307.5


def _at(x: float, y: float, z: float, yaw_deg: float = 0.0) -> Pose:
    half = np.radians(yaw_deg) / 2
    return Pose(
        position=np.array([x, y, z]), quaternion_xyzw=np.array([0.0, 0.0, np.sin(half), np.cos(half)])
    )


def known_scene() -> Scene:
    """A table (top at z = 0.74 m) with a red bowl, a blue box, an orange ball and a green cone."""
    top = 0.74
    return Scene(
        (
            SceneObject(
                "table", Cuboid(size=(1.0, 0.7, 0.04), pose=_at(0.0, 0.5, top - 0.02)), {"color": "brown"}
            ),
            SceneObject(
                "red bowl",
                Cylinder(radius=0.06, height=0.07, pose=_at(0.12, 0.42, top + 0.035)),
                {"color": "red"},
            ),
            SceneObject(
                "blue box",
                Cuboid(size=(0.12, 0.08, 0.10), pose=_at(-0.12, 0.56, top + 0.05, 30.0)),
                {"color": "blue"},
            ),
            SceneObject(
                "orange ball", Sphere(radius=0.045, pose=_at(0.08, 0.63, top + 0.045)), {"color": "orange"}
            ),
            SceneObject(
                "green cone",
                Cone(radius=0.05, height=0.12, pose=_at(-0.14, 0.36, top + 0.06)),
                {"color": "green"},
            ),
        )
    )


@pytest.fixture(scope="session")
def scene() -> Scene:
    return known_scene()


@pytest.fixture(scope="session")
def views(scene: Scene) -> list:
    """Two noisy D435-like views from opposite sides, with masks."""
    pytest.importorskip("open3d")
    from gelato.perception import RenderConfig, camera_rig, render_views

    cameras = camera_rig(scene, 2, azimuth_deg=20.0, width=WIDTH, height=HEIGHT, fx=FX)
    return render_views(scene, cameras, RenderConfig(masks=True), np.random.default_rng(5))
