"""07 — A reshaped path on a Franka Panda: joint trajectory inside its limits, JOINTS.json and a ROS 2 bag."""

from __future__ import annotations

import importlib.util
import sys
import tempfile
from pathlib import Path

import numpy as np

import gelato
from gelato._jsonio import write_json
from gelato.sample import sample_from_dict

if any(importlib.util.find_spec(m) is None for m in ("pinocchio", "toppra", "rosbags")):
    print("this example needs the robot extra: pip install gelato[robot]")
    sys.exit(0)

from gelato.robot import joint_trajectory_dict, plan_path, read_path_from_bag, robot_from_entry, write_bag

out_dir = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="gelato-robot-"))

# a table in front of the arm; the Panda stands at its back edge, at the table top (the sample's robot entry)
s = np.linspace(0.0, 1.0, 60)
sample = sample_from_dict(
    {
        "objects": [
            {"name": "table", "shape": "cuboid", "position": [0.0, 0.45, 0.70], "size": [1.0, 0.7, 0.04]},
            {
                "name": "mug",
                "shape": "cylinder",
                "position": [0.1, 0.45, 0.77],
                "radius": 0.04,
                "height": 0.1,
            },
        ],
        "trajectory": np.column_stack(
            [-0.3 + 0.6 * s, 0.35 + 0.15 * np.sin(np.pi * s), np.full_like(s, 0.95), np.full_like(s, 0.6)]
        ).tolist(),
        "robot": {
            "model": "panda",
            "base_position": [0.0, 0.1, 0.72],
            "base_quaternion_xyzw": [0, 0, 0.7071, 0.7071],
        },
    }
)
robot = robot_from_entry(sample.robot or {})

# reshape without the robot, then ask the robot: reachable? inside the joint limits? how fast?
result = gelato.reshape(sample.trajectory, sample.scene, "go a bit lower near the mug and go much faster")
plan = plan_path(robot, result.trajectory)
print(f"reshaped: success={result.success}")
print(f"panda: {plan.sentence()}")
print(f"  exit status gelato robot would give: {0 if plan.success else 3}")
p, _ = robot.fk(plan.ik.q_rad)
fk_error_mm = np.linalg.norm(p - result.trajectory[:, :3], axis=1).max() * 1e3
print(f"  forward kinematics against the path: {fk_error_mm:.4f} mm")

# JOINTS.json (ROS 2 trajectory_msgs/JointTrajectory layout) and a bag that ros2 bag / Foxglove open
joints = joint_trajectory_dict(plan)
write_json(out_dir / "joints.json", joints)
bag = out_dir / "bag"
write_bag(bag, plan)
first, last = joints["points"][0], joints["points"][-1]
print(f"wrote {out_dir / 'joints.json'}: {len(joints['points'])} points, last at {last['time_from_start']}")
print(f"  first point: {np.round(first['positions'], 3).tolist()} rad")

# the bag's /tcp_path is a path again (nav_msgs/Path): what the arm will actually trace
back = read_path_from_bag(bag, "/tcp_path")
print(
    f"read back {back.topic} ({back.msgtype}): {len(back.trajectory)} waypoints,"
    f" {back.trajectory.duration_s:.2f} s"
)
