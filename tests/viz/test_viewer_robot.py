"""The arm's motion in the viewer, without a page: planned as ``gelato robot`` plans it, its configuration
over time, the contacts at a time, and what the panel says (reach, contacts, bad input)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from gelato.cli.main import main
from gelato.demo import bottle_sample
from gelato.errors import InputError
from gelato.sample import sample_from_dict

pytest.importorskip("pinocchio", reason="the arm needs gelato[robot]")

from gelato.robot.export import seconds_from_duration
from gelato.viz.viewer_robot import (
    ArmMotion,
    ArmPlanner,
    arm_now_markdown,
    arm_summary_markdown,
    contact_label,
    waypoint_ranges,
)

#: the hand passes through the bottle at 8 cm above the table (demo.bottle_sample), and clears it at 0.42 m
COLLIDING, CLEAR = 0.08, 0.42


def _planner(data: dict) -> ArmPlanner:
    sample = sample_from_dict(data)
    return ArmPlanner.from_sample("panda", sample.raw, sample.scene)


@pytest.fixture(scope="module")
def colliding() -> tuple[dict, ArmMotion]:
    data = bottle_sample(height_m=COLLIDING)
    return data, _planner(data).plan(np.array(data["trajectory"]))


@pytest.fixture(scope="module")
def clear() -> ArmMotion:
    data = bottle_sample(height_m=CLEAR)
    return _planner(data).plan(np.array(data["trajectory"]))


def test_the_joints_and_time_stamps_are_those_gelato_robot_writes(
    colliding: tuple[dict, ArmMotion], tmp_path: Path
) -> None:
    data, motion = colliding
    sample, joints = tmp_path / "bottle.json", tmp_path / "JOINTS.json"
    sample.write_text(json.dumps(data))
    with pytest.raises(SystemExit) as done:
        main(["robot", str(sample), "--out", str(joints), "-q"])
    assert done.value.code == 3  # the hand goes through the bottle
    written = json.loads(joints.read_text())
    q = np.array([p["positions"] for p in written["points"]])
    t = np.array([seconds_from_duration(p["time_from_start"]) for p in written["points"]])
    assert np.allclose(motion.q_rad, q, rtol=0.0, atol=1e-12)
    assert np.allclose(motion.times_s, t, rtol=0.0, atol=1e-9)  # JOINTS.json keeps nanoseconds
    assert [c.to_dict() for c in motion.contacts] == written["report"]["contacts"]


def test_the_configuration_is_the_plan_at_each_time_stamp_and_the_controllers_curve_between(
    clear: ArmMotion,
) -> None:
    from scipy.interpolate import CubicHermiteSpline

    m = clear
    assert m.times_s[0] == 0.0 and np.all(np.diff(m.times_s) > 0)
    for i, t in enumerate(m.times_s):
        assert np.allclose(m.configuration_at(t), m.q_rad[i], atol=1e-12)
        assert m.waypoint_at(t) == i
    rng = np.random.default_rng(0)
    written = CubicHermiteSpline(m.times_s, m.q_rad, m.plan.timing.velocities_radps, axis=0)
    for i in rng.integers(0, len(m.times_s) - 1, 8):
        f = rng.uniform(0.0, 1.0)
        t = (1 - f) * m.times_s[i] + f * m.times_s[i + 1]
        assert np.allclose(m.configuration_at(t), written(t), atol=1e-9)
        assert m.waypoint_at(t) == (i if f < 0.5 else i + 1)
    # before the start and after the end: the end configurations
    assert np.array_equal(m.configuration_at(-1.0), m.q_rad[0])
    assert np.array_equal(m.configuration_at(m.duration_s + 5.0), m.q_rad[-1])
    # the arm's TCP at a time stamp is on the path (every waypoint is reached)
    tcp, _ = m.plan.robot.fk(m.configuration_at(m.times_s[7]))
    assert np.linalg.norm(tcp - m.waypoints[7, :3]) < 1e-3


def test_a_contact_is_shown_exactly_at_its_waypoints(colliding: tuple[dict, ArmMotion]) -> None:
    _, m = colliding
    assert m.contacts and not m.plan.collision_free
    assert {c.link for c in m.contacts} >= {"panda_hand"} and {c.object for c in m.contacts} == {"red bottle"}
    for k, t in enumerate(m.times_s):
        expected = [c for c in m.contacts if k in c.waypoints]
        assert list(m.contacts_at(t)) == expected
    hand = next(c for c in m.contacts if c.link == "panda_hand")
    middle = hand.waypoints[len(hand.waypoints) // 2]
    line = arm_now_markdown(m, m.times_s[middle])
    assert f"waypoint {middle} of" in line and "⚠" in line and "panda\\_hand ↔ red bottle" in line
    assert "no contact" in arm_now_markdown(m, 0.0)  # the path starts clear of the bottle


def test_a_clear_path_has_no_contact_at_any_time(clear: ArmMotion) -> None:
    assert clear.contacts == () and clear.plan.collision_free
    assert all(not clear.contacts_at(t) for t in np.linspace(0.0, clear.duration_s, 50))
    text = arm_summary_markdown(clear)
    assert "✓ every waypoint reached" in text and "keeps 10 mm from every object" in text


def test_the_contact_label_names_link_object_and_clearance(colliding: tuple[dict, ArmMotion]) -> None:
    _, m = colliding
    hand = next(c for c in m.contacts if c.link == "panda_hand")
    assert contact_label(hand) == f"panda_hand ↔ red bottle, −{-hand.clearance_m * 1e3:.1f} mm"
    text = arm_summary_markdown(m)
    assert f"{len(m.contacts)} contacts" in text
    assert f"at waypoints {waypoint_ranges(hand.waypoints)}" in text
    assert waypoint_ranges([3, 4, 5, 9, 11, 12]) == "3–5, 9, 11–12"


def test_an_unreachable_path_shows_the_closest_configurations_and_says_so() -> None:
    data = bottle_sample(height_m=0.3, n_waypoints=20)
    data["trajectory"] = [[x, 0.03, 0.3, 0.1] for x in np.linspace(0.4, 1.3, 20)]
    motion = _planner(data).plan(np.array(data["trajectory"]))
    assert not motion.plan.reachable and motion.unreachable_waypoints[-1] == 19
    assert np.all(np.isfinite(motion.q_rad))  # the closest configurations, drawn all the same
    text = arm_summary_markdown(motion)
    assert f"cannot reach {len(motion.unreachable_waypoints)} of 20 waypoints" in text
    assert "closest configurations" in text
    assert "not reached" in arm_now_markdown(motion, motion.duration_s)


def test_without_a_robot_entry_the_base_is_the_scene_origin() -> None:
    data = bottle_sample(height_m=CLEAR)
    del data["robot"]
    planner = _planner(data)
    assert np.array_equal(planner.robot.base.position, np.zeros(3))
    assert np.array_equal(planner.robot.base.quaternion_xyzw, [0, 0, 0, 1])
    moved = bottle_sample(height_m=CLEAR)
    moved["robot"]["base_position"] = [0.1, -0.05, 0.0]
    assert np.allclose(_planner(moved).robot.base.position, [0.1, -0.05, 0.0])


def test_bad_robots_are_one_sentence() -> None:
    sample = sample_from_dict(bottle_sample())
    with pytest.raises(InputError, match=r"unknown robot 'ur5'; robots: panda"):
        ArmPlanner.from_sample("ur5", {k: v for k, v in sample.raw.items() if k != "robot"}, sample.scene)
    with pytest.raises(InputError, match="its robot entry is a 'panda' but --robot asks for 'ur5'"):
        ArmPlanner.from_sample("ur5", sample.raw, sample.scene)
