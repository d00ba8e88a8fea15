"""08 — The whole arm as geometry: the TCP is clear but the hand is in a bottle; found, then steered clear."""

from __future__ import annotations

import importlib.util
import sys

import numpy as np

import gelato
from gelato.sample import sample_from_dict

if any(importlib.util.find_spec(m) is None for m in ("pinocchio", "coal", "toppra")):
    print("this example needs the robot extra: pip install gelato[robot]")
    sys.exit(0)

from gelato.robot import plan_path, robot_from_entry

# a Panda at the edge of a table; the path passes 3 cm beside a bottle, 8 cm above the table
n = 30
path = np.column_stack([np.linspace(0.35, 0.65, n), np.full(n, 0.03), np.full(n, 0.08), np.full(n, 0.1)])
sample = sample_from_dict(
    {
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
        "trajectory": path.tolist(),
        "robot": {"model": "panda", "base_position": [0, 0, 0], "base_quaternion_xyzw": [0, 0, 0, 1]},
    }
)
robot = robot_from_entry(sample.robot or {})
tcp = sample.scene.signed_distances(path[:, :3]).min()
print(f"the TCP keeps {tcp * 100:.1f} cm from everything")

instruction = "move a bit to the right"
# the TCP alone: "safe" — and the arm as it would run that result
plain = gelato.reshape(sample.trajectory, sample.scene, instruction)
print(f"without the robot: success={plain.success}")
print(
    f"  the arm on that path: {plan_path(robot, plain.trajectory, scene=sample.scene).collision.sentence()}"
)

# with the robot named, the whole arm is a check, and the certified stage steers the path
armed = gelato.reshape(sample.trajectory, sample.scene, instruction, robot=sample.robot)
arm = next(c for c in armed.to_dict()["sanity"] if c["kind"] == "arm_clearance")
print(f"with the robot: success={armed.success}; arm_clearance at least {arm['after']:.3f} m")
report = plan_path(robot, armed.trajectory, scene=sample.scene).report()
print(f"  JOINTS.json: collision_free={report['collision_free']}, closest {report['min_link_clearance_m']} m")
moved = np.abs(armed.trajectory[:, :3] - plain.trajectory[:, :3]).max(axis=0)
print(f"  against the TCP-only result the path moved up to {np.round(moved * 100, 1).tolist()} cm (x, y, z)")
