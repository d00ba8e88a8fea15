"""gelato.robot.plan: IK and timing together, the report's keys and what success means."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.errors import InputError
from gelato.robot import Robot, plan_path
from gelato.trajectory import Trajectory
from tests.robot.conftest import arc

CONTRACT_KEYS = {
    "reachable",
    "unreachable_waypoints",
    "max_position_error_m",
    "within_joint_limits",
    "time_scaled",
    "duration_s",
}


def test_a_reachable_fast_path_succeeds_and_says_it_was_slowed(panda: Robot) -> None:
    plan = plan_path(panda, Trajectory(arc(60, speed=2.0)))
    report = plan.report()
    assert set(report) >= CONTRACT_KEYS
    assert plan.success and report["reachable"] and report["within_joint_limits"]
    assert report["time_scaled"] and report["duration_s"] > report["asked_duration_s"]
    assert report["scaled_waypoints"] and report["max_stretch"] > 1.0
    assert report["unreachable_waypoints"] == []
    assert report["max_position_error_m"] <= 1e-4
    assert "time stretched" in plan.sentence()


def test_an_unreachable_path_is_no_success(panda: Robot) -> None:
    w = arc(40)
    w[:, 0] += 0.8 * np.exp(-0.5 * ((np.arange(40) - 20) / 3.0) ** 2)  # a bump 0.8 m out of reach and back
    plan = plan_path(panda, w)
    assert not plan.success and not plan.reachable
    missed = plan.report()["unreachable_waypoints"]
    assert 20 in missed and missed == list(range(missed[0], missed[-1] + 1))  # one block around the bump
    assert missed[0] >= 10 and missed[-1] <= 30  # reached again once the path is back within reach
    assert plan.report()["within_joint_limits"]  # the closest configurations stay inside the limits
    assert f"{len(missed)} of 40 waypoints not reached" in plan.sentence()


def test_a_path_entirely_out_of_reach_still_plans(panda: Robot) -> None:
    w = arc(20)
    w[:, 2] += 3.0
    plan = plan_path(panda, w)
    assert plan.report()["unreachable_waypoints"] == list(range(20))
    assert np.isfinite(plan.timing.duration_s)


def test_bad_waypoints(panda: Robot) -> None:
    with pytest.raises(InputError, match="at least 2 rows"):
        plan_path(panda, np.zeros((1, 4)))
