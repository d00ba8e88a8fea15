"""08 — The whole arm as geometry: the TCP is clear but the hand is in a bottle; found, then steered clear."""

from __future__ import annotations

import importlib.util
import sys

import numpy as np

import gelato
from gelato.demo import bottle_sample
from gelato.sample import sample_from_dict

if any(importlib.util.find_spec(m) is None for m in ("pinocchio", "coal", "toppra")):
    print("this example needs the robot extra: pip install gelato[robot]")
    sys.exit(0)

from gelato.robot import plan_path, robot_from_entry

# a Panda at the edge of a table; the path passes 3.5 cm beside a bottle, 8 cm above the table
sample = sample_from_dict(bottle_sample(0.08))
path = sample.trajectory.waypoints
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
