"""A small dinner-table scene and hand-made trajectories for the observer tests (no engine involved)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from gelato.scene import Scene
from gelato.scene.io import scene_from_dict

Array = NDArray[np.float64]

N_WAYPOINTS = 100
SPEED_MPS = 0.2

SCENE_DICT = {
    "objects": [
        {"name": "table", "shape": "cuboid", "position": [0.0, 0.2, 0.72], "size": [1.2, 0.8, 0.04]},
        {
            "name": "red bowl",
            "shape": "cylinder",
            "position": [0.1, 0.25, 0.77],
            "radius": 0.08,
            "height": 0.06,
        },
        {"name": "vase", "shape": "capsule", "position": [-0.25, -0.15, 0.88], "radius": 0.04, "height": 0.2},
        {"name": "ball", "shape": "sphere", "position": [0.35, -0.12, 0.95], "radius": 0.05},
        {"name": "shelf", "shape": "cuboid", "position": [0.0, 0.0, 1.25], "size": [0.5, 0.3, 0.02]},
    ]
}


def dinner_scene() -> Scene:
    return scene_from_dict(SCENE_DICT)


def straight_path(n: int = N_WAYPOINTS) -> Array:
    """From x = -0.5 to x = 0.5 at y = 0, z = 0.95 (23 cm above the table), constant speed."""
    s = np.linspace(0.0, 1.0, n)
    return np.column_stack([-0.5 + s, np.zeros(n), np.full(n, 0.95), np.full(n, SPEED_MPS)])


def bump(path: Array, centre_x: float, width_m: float = 0.12) -> Array:
    """``(N,)`` smooth bump profile in [0, 1] centred on the waypoint nearest ``centre_x``."""
    return np.exp(-(((path[:, 0] - centre_x) / width_m) ** 2))


def ramp(path: Array, length_m: float = 0.2) -> Array:
    """``(N,)`` smooth 0 -> 1 transition over the first ``length_m`` of the path (0 at the start)."""
    s = np.clip((path[:, 0] - path[0, 0]) / length_m, 0.0, 1.0)
    return 0.5 - 0.5 * np.cos(np.pi * s)


def displaced(path: Array, offset: Array, profile: Array) -> Array:
    """``path`` with its positions moved by ``profile[:, None] * offset``."""
    out = path.copy()
    out[:, :3] += profile[:, None] * np.asarray(offset, dtype=np.float64)
    return out


def rescaled_speed(path: Array, factor: float, profile: Array) -> Array:
    """Speeds multiplied by ``1 + (factor - 1) * profile``."""
    out = path.copy()
    out[:, 3] *= 1.0 + (factor - 1.0) * profile
    return out
