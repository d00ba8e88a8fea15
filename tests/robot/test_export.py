"""gelato.robot.export: JOINTS.json in the layout of ROS 2 trajectory_msgs/JointTrajectory."""

from __future__ import annotations

import json

import numpy as np
import pytest

from gelato.robot import Robot, joint_trajectory_dict, plan_path
from gelato.robot.export import duration_from_seconds, seconds_from_duration
from tests.robot.conftest import arc


def test_joints_json_layout(panda: Robot) -> None:
    w = arc(25, speed=0.2)
    plan = plan_path(panda, w)
    data = json.loads(json.dumps(joint_trajectory_dict(plan)))  # plain JSON all the way down
    assert data["joint_names"] == [f"panda_joint{j}" for j in range(1, 8)]
    assert len(data["points"]) == len(w)
    first = data["points"][0]
    assert first["time_from_start"] == {"sec": 0, "nanosec": 0}
    times = []
    for point in data["points"]:
        assert len(point["positions"]) == 7 and len(point["velocities"]) == 7
        assert set(point["time_from_start"]) == {"sec", "nanosec"}
        assert isinstance(point["time_from_start"]["sec"], int)
        assert 0 <= point["time_from_start"]["nanosec"] < 1_000_000_000
        times.append(seconds_from_duration(point["time_from_start"]))
    assert np.all(np.diff(times) > 0)
    np.testing.assert_allclose(times, plan.timing.times_s, atol=1e-9)
    np.testing.assert_allclose([p["positions"] for p in data["points"]], plan.ik.q_rad)
    report = data["report"]
    for key in ("reachable", "unreachable_waypoints", "max_position_error_m", "within_joint_limits"):
        assert key in report
    assert report["time_scaled"] is False
    assert report["duration_s"] == pytest.approx(times[-1], abs=1e-9)


def test_durations_carry_over_a_second() -> None:
    assert duration_from_seconds(1.9999999999) == {"sec": 2, "nanosec": 0}
    assert duration_from_seconds(2.5) == {"sec": 2, "nanosec": 500_000_000}
    assert seconds_from_duration(duration_from_seconds(12.345678912)) == 12.345678912
