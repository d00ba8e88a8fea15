"""The built-in example: a dinner table, eight objects and a path across it (``gelato demo``)."""

from __future__ import annotations

import json
from importlib import resources

import numpy as np

from gelato.sample import Sample, sample_from_dict
from gelato.trajectory import Trajectory

__all__ = ["DEMO_INSTRUCTION", "bottle_sample", "demo_sample", "demo_trajectory"]

DEMO_INSTRUCTION = "move closer to the red bowl but stay above the table, and slow down near the vase"


def demo_trajectory(n_waypoints: int = 40) -> Trajectory:
    """A smooth path over the table: a cubic Bezier curve ~0.2 m above the tabletop, 0.05 -> 0.25 m/s."""
    s = np.linspace(0.0, 1.0, n_waypoints)[:, None]
    p0, p1, p2, p3 = (
        np.array(p) for p in ([-0.6, -0.05, 1.0], [-0.2, 0.0, 0.96], [0.2, 0.5, 0.98], [0.62, 0.62, 1.02])
    )
    positions = (1 - s) ** 3 * p0 + 3 * (1 - s) ** 2 * s * p1 + 3 * (1 - s) * s**2 * p2 + s**3 * p3
    speed = 0.05 + 0.2 * np.sin(np.pi * s[:, 0]) ** 0.5
    return Trajectory(np.column_stack([positions, speed]))


def demo_sample() -> Sample:
    """The dinner-table scene, its path and the paper's multi-instruction command."""
    data = json.loads(resources.files("gelato.data").joinpath("dinner_table.json").read_text("utf-8"))
    data["trajectory"] = demo_trajectory().to_list()
    return sample_from_dict(data, source="the built-in dinner-table scene")


def bottle_sample(height_m: float = 0.08, n_waypoints: int = 30, instruction: str = "slow down") -> dict:
    """A Panda at a table's edge and a path passing 3.5 cm beside a bottle ``height_m`` above the table:
    at 8 cm the TCP is clear but the hand, wrist and forearm go through the bottle; at 0.42 m all is
    clear. The sample's JSON (``shared/contracts.md``), with its ``robot`` entry."""
    x = np.linspace(0.35, 0.65, n_waypoints)
    path = np.column_stack(
        [x, np.full(n_waypoints, 0.03), np.full(n_waypoints, height_m), np.full(n_waypoints, 0.1)]
    )
    return {
        "trajectory": path.tolist(),
        "objects": [
            {"name": "table", "shape": "cuboid", "position": [0.55, 0.0, -0.02], "size": [0.8, 1.2, 0.04]},
            {
                "name": "red bottle",
                "shape": "cylinder",
                "position": [0.5, 0.1, 0.13],
                "radius": 0.035,
                "height": 0.26,
            },
        ],
        "instruction": instruction,
        "robot": {
            "model": "panda",
            "base_position": [0.0, 0.0, 0.0],
            "base_quaternion_xyzw": [0.0, 0.0, 0.0, 1.0],
        },
    }
