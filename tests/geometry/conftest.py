"""Shared fixtures of the geometry tests: every primitive x several random poses."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from gelato.geometry import Capsule, Cone, Cuboid, Cylinder, Plane, Pose, Primitive, Sphere

FACTORIES: dict[str, Callable[[Pose], Primitive]] = {
    "sphere": lambda pose: Sphere(radius=0.11, pose=pose, name="ball"),
    "cuboid": lambda pose: Cuboid(size=(0.3, 0.12, 0.05), pose=pose, name="book"),
    "cube": lambda pose: Cuboid(size=(0.1, 0.1, 0.1), pose=pose, name="cube"),
    "cylinder": lambda pose: Cylinder(radius=0.08, height=0.2, pose=pose, name="mug"),
    "flat_cylinder": lambda pose: Cylinder(radius=0.2, height=0.03, pose=pose, name="plate"),
    "cone": lambda pose: Cone(radius=0.07, height=0.25, pose=pose, name="cone"),
    "wide_cone": lambda pose: Cone(radius=0.3, height=0.05, pose=pose, name="lampshade"),
    "capsule": lambda pose: Capsule(radius=0.04, height=0.2, pose=pose, name="bottle"),
    "plane": lambda pose: Plane(size=(0.6, 0.4), pose=pose, name="mat"),
    "infinite_plane": lambda pose: Plane(pose=pose, name="floor"),
}


def random_pose(rng: np.random.Generator) -> Pose:
    q = rng.normal(size=4)
    return Pose(position=rng.uniform(-1.0, 1.0, 3), quaternion_xyzw=q / np.linalg.norm(q))


POSES = [Pose()] + [random_pose(np.random.default_rng(seed)) for seed in (1, 2, 3)]


@pytest.fixture(params=list(FACTORIES), ids=list(FACTORIES))
def shape_name(request: pytest.FixtureRequest) -> str:
    return str(request.param)


@pytest.fixture(params=range(len(POSES)), ids=[f"pose{i}" for i in range(len(POSES))])
def primitive(request: pytest.FixtureRequest, shape_name: str) -> Primitive:
    return FACTORIES[shape_name](POSES[request.param])


def query_points(prim: Primitive, rng: np.random.Generator, n: int = 600) -> np.ndarray:
    """Points near, inside and far from a primitive (world frame)."""
    scale = min(prim.bounding_radius(), 0.6)
    local = np.vstack(
        [
            rng.uniform(-1.6 * scale, 1.6 * scale, (n // 2, 3)),  # around, many inside
            rng.uniform(-0.6 * scale, 0.6 * scale, (n // 4, 3)),  # mostly inside
            rng.normal(scale=4 * scale, size=(n - n // 2 - n // 4, 3)),  # far
        ]
    )
    return prim.pose.world_from_local(local)
