"""The robot in the reshaping loop: RobotChecks, gelato.reshape(robot=...), --robot, and sessions."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import gelato
from gelato.demo import demo_sample
from gelato.errors import InputError
from gelato.robot import RobotChecks, robot_checks
from gelato.session import Session

#: a base on the table from which the Panda reaches every waypoint of the demo path
ENTRY = {"model": "panda", "base_position": [-0.1, 0.5, 0.75], "base_quaternion_xyzw": [0.0, 0.0, 0.0, 1.0]}
KINDS = ("reachable", "joint_limits", "joint_velocity")


def robot_sanity(result: object) -> dict[str, dict]:
    return {c["kind"]: c for c in result.to_dict()["sanity"] if c["kind"] in KINDS}  # type: ignore[attr-defined]


@pytest.fixture(scope="module")
def checks() -> RobotChecks:
    return robot_checks(ENTRY)


def test_a_reachable_path_passes_and_one_out_of_reach_names_its_waypoints(checks: RobotChecks) -> None:
    w = demo_sample().trajectory.waypoints
    records = {r["kind"]: r for r in checks(w, w)}
    assert set(records) == set(KINDS)
    assert all(r["passed"] for r in records.values())
    assert records["reachable"]["after"] <= 1e-3 and records["joint_limits"]["after"] >= 0.0
    far = w.copy()
    far[-5:, 0] += 0.6  # the last waypoints 0.6 m farther along x: beyond the arm's reach
    missed = {r["kind"]: r for r in checks(w, far)}["reachable"]
    assert not missed["passed"] and missed["after"] > 0.05
    assert missed["before"] <= 1e-3  # the numbers say the original was reachable
    assert str(len(w) - 1) in missed["detail"]


def test_reshape_with_the_robot_judges_every_result_on_the_arm() -> None:
    sample = demo_sample()
    w = sample.trajectory.waypoints
    ok = gelato.reshape(w, sample.scene, "move closer to the red bowl", robot=ENTRY)
    assert ok.success and all(c["passed"] for c in robot_sanity(ok).values())
    assert all(  # every attempt the agents compared was judged on the arm as well
        any(c.kind == "reachable" for c in a.verdict.sanity) for a in ok.attempts
    )
    free = gelato.reshape(w, sample.scene, "move the goal 20 cm to the right")
    assert free.success and not robot_sanity(free)  # without the robot nothing checks the reach
    held = gelato.reshape(w, sample.scene, "move the goal 20 cm to the right", robot=ENTRY)
    assert not held.success
    reach = robot_sanity(held)["reachable"]
    assert not reach["passed"] and reach["after"] > 1e-3
    assert any("reachable" in f for f in held.failures())


def test_robot_arguments_are_checked() -> None:
    with pytest.raises(InputError, match="unknown robot 'kuka'"):
        robot_checks("kuka")
    with pytest.raises(InputError, match="the sample's robot is 'panda', not 'ur5'"):
        robot_checks("ur5", entry=ENTRY)
    with pytest.raises(InputError, match="quaternion"):
        robot_checks({"model": "panda", "base_quaternion_xyzw": [0.0, 0.0, 0.0, 2.0]})
    with pytest.raises(InputError):
        robot_checks(3.5)


def test_a_session_with_the_robot_judges_each_turn_on_it() -> None:
    sample = dict(demo_sample().raw)
    sample["robot"] = ENTRY
    s = Session.from_sample(sample, robot="panda")
    turn = s.apply("move closer to the red bowl")
    kinds = {c["kind"]: c["passed"] for c in turn.sanity}
    assert turn.success and kinds["reachable"] and kinds["joint_limits"]
    away = s.apply("move the goal 20 cm to the right")
    assert not away.success
    assert {c["kind"]: c["passed"] for c in away.sanity}["reachable"] is False


def _reshape_cli(tmp_path: Path, instruction: str, *extra: str) -> subprocess.CompletedProcess[str]:
    sample = dict(demo_sample().raw)
    sample["robot"] = ENTRY
    path = tmp_path / "sample.json"
    path.write_text(json.dumps(sample))
    return subprocess.run(
        [sys.executable, "-m", "gelato", "reshape", str(path), "-i", instruction, "-o",
         str(tmp_path / "out.json"), *extra],
        capture_output=True, text=True, timeout=300, check=False,
    )  # fmt: skip


def test_gelato_reshape_robot_panda(tmp_path: Path) -> None:
    done = _reshape_cli(tmp_path, "move closer to the red bowl", "--robot", "panda")
    assert done.returncode == 0, done.stdout + done.stderr
    out = json.loads((tmp_path / "out.json").read_text())
    assert out["robot"] == ENTRY  # OUT.json carries the sample's robot entry over
    assert {c["kind"] for c in out["sanity"]} >= set(KINDS)
    assert "robot: reachable" in done.stdout
    away = _reshape_cli(tmp_path, "move the goal 20 cm to the right", "--robot", "panda")
    assert away.returncode == 3 and "reachable" in away.stdout
    wrong = _reshape_cli(tmp_path, "go higher", "--robot", "kuka")
    assert wrong.returncode == 2
    assert wrong.stderr.strip() == "gelato: the sample's robot is 'panda', not 'kuka'."


def test_the_checker_plans_each_path_once(checks: RobotChecks) -> None:
    w = np.array(demo_sample().trajectory.waypoints)
    checks.plan(w)
    first = checks.plan(w)
    assert checks.plan(w.copy()) is first  # the same numbers: the cached plan
