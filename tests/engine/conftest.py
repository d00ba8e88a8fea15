"""Shared scenes for the engine tests: the paper's dinner table and a few objects around a path."""

from __future__ import annotations

from types import ModuleType

import numpy as np
import pytest

from gelato.geometry import Cuboid, Cylinder, Pose, Sphere
from gelato.scene import Scene, SceneObject
from gelato.trajectory import Trajectory

#: The paper's table: a 1.2 x 0.8 m cuboid, 4 cm thick, top surface at z = 0.74 m.
TABLE = SceneObject("table", Cuboid.from_center_size([0.0, 0.2, 0.72], [1.2, 0.8, 0.04]))
TABLE_TOP_Z = 0.74


def table_scene() -> Scene:
    return Scene((TABLE,))


def dinner_scene() -> Scene:
    bowl = SceneObject("bowl", Cylinder(radius=0.08, height=0.06, pose=Pose(position=[0.1, 0.25, 0.77])))
    vase = SceneObject("vase", Sphere(radius=0.06, pose=Pose(position=[-0.4, 0.1, 0.86])))
    return Scene((TABLE, bowl, vase))


def straight_pass(n: int = 100, height: float = 0.95, speed: float = 0.2) -> Trajectory:
    """A straight 2 m pass along x over the table's middle (y = 0.2), ``height`` metres up."""
    x = np.linspace(-1.0, 1.0, n)
    return Trajectory.from_positions(np.column_stack([x, np.full(n, 0.2), np.full(n, height)]), speed)


def wavy_pass(n: int = 80) -> Trajectory:
    s = np.linspace(0.0, 1.0, n)
    positions = np.column_stack(
        [-1.0 + 2.0 * s, 0.1 + 0.1 * np.sin(2 * np.pi * s), 0.93 + 0.04 * np.cos(3 * s)]
    )
    return Trajectory.from_positions(positions, 0.15 + 0.05 * s)


@pytest.fixture(scope="session")
def reference() -> ModuleType:
    """``benchmarks/reshape.py`` (it holds the per-waypoint reference implementation of Algorithm 1)."""
    from tests.benchmark_modules import load_benchmark

    return load_benchmark("reshape")
