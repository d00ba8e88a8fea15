"""The whole arm in the reshaping loop and in `gelato robot`: the arm_clearance check, the rows that steer
the certified stage, JOINTS.json's collision keys and exit codes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("coal")

import gelato
from gelato.demo import bottle_sample
from gelato.robot import plan_path, robot_checks, robot_from_entry
from gelato.scene import scene_from_dict

ENTRY = bottle_sample()["robot"]
OBJECTS = bottle_sample()["objects"]


def _sample(z: float, n: int = 30) -> dict:
    return bottle_sample(z, n)


def test_the_tcp_clear_but_the_hand_in_the_bottle_is_not_safe() -> None:
    """Adversarial: the TCP passes 3 cm from the bottle (the point check is satisfied), the hand goes
    through it. Without the arm the observer says safe; with it, arm_clearance fails with the names."""
    sample = _sample(0.08)
    scene = scene_from_dict(sample)
    w = np.array(sample["trajectory"])
    assert scene.signed_distances(w[:, :3]).min() > 0.02  # the TCP alone is clear
    checks = robot_checks(ENTRY, scene=scene)
    record = {r["kind"]: r for r in checks(w, w)}["arm_clearance"]
    assert not record["passed"] and record["after"] < 0.01
    assert "red bottle" in record["detail"] and "panda_" in record["detail"]
    assert "waypoints" in record["detail"]
    plain = gelato.reshape(w, scene, "slow down")
    assert plain.success  # what a user got before: "safe"
    armed = gelato.reshape(w, scene, "slow down", robot=ENTRY)
    assert not armed.success
    arm = next(c for c in armed.to_dict()["sanity"] if c["kind"] == "arm_clearance")
    assert not arm["passed"] and "red bottle" in arm["detail"]


def test_a_claimed_success_with_the_robot_has_a_clear_arm() -> None:
    sample = _sample(0.42)
    scene = scene_from_dict(sample)
    w = np.array(sample["trajectory"])
    result = gelato.reshape(w, scene, "move closer to the red bottle", robot=ENTRY)
    assert result.success
    plan = plan_path(robot_from_entry(ENTRY), result.trajectory, scene=scene)
    assert plan.collision is not None and plan.collision.collision_free


def test_the_rows_lift_the_path_where_the_hand_would_hit() -> None:
    """The certified stage's rows: at a waypoint where the hand is in the bottle, moving the TCP away
    from the bottle (or up) increases the clearance, and the missing clearance is positive."""
    sample = _sample(0.08)
    scene = scene_from_dict(sample)
    w = np.array(sample["trajectory"])
    checks = robot_checks(ENTRY, scene=scene)
    rows = checks.linear_rows(w)
    assert rows
    bottle = np.array(OBJECTS[1]["position"][:2])
    for _i, g, lower in rows[:10]:
        assert np.isfinite(g).all() and np.isfinite(lower)
    worst = max(rows, key=lambda r: r[2])
    i, g, lower = worst
    assert lower > 0.0
    away = np.append(w[i, :2] - bottle, 0.0)
    up = np.array([0.0, 0.0, 1.0])
    assert max(g @ away / np.linalg.norm(away), g @ up) > 0.0


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "gelato", *args], capture_output=True, text=True, timeout=300, check=False
    )


def test_gelato_robot_reports_the_arm(tmp_path: Path) -> None:
    hit, clear = tmp_path / "hit.json", tmp_path / "clear.json"
    hit.write_text(json.dumps(_sample(0.08)))
    clear.write_text(json.dumps(_sample(0.42)))
    out = tmp_path / "joints.json"
    run = _run("robot", str(hit), "--out", str(out))
    assert run.returncode == 3, run.stderr
    report = json.loads(out.read_text())["report"]
    assert report["collision_free"] is False and report["min_link_clearance_m"] < 0.01
    contact = report["contacts"][0]
    assert contact["object"] == "red bottle" and contact["link"].startswith("panda_") and contact["waypoints"]
    out2 = tmp_path / "joints2.json"
    run = _run("robot", str(clear), "--out", str(out2))
    assert run.returncode == 0, run.stdout + run.stderr
    assert json.loads(out2.read_text())["report"]["collision_free"] is True


def test_a_base_inside_an_object_exits_2(tmp_path: Path) -> None:
    sample = _sample(0.42)
    sample["objects"] = [
        *OBJECTS,
        {"name": "crate", "shape": "cuboid", "position": [0.0, 0.0, 0.1], "size": [0.6, 0.6, 0.6]},
    ]
    path = tmp_path / "s.json"
    path.write_text(json.dumps(sample))
    run = _run("robot", str(path), "--out", str(tmp_path / "j.json"))
    assert run.returncode == 2
    assert "crate" in run.stderr and "Traceback" not in run.stderr
    run = _run("reshape", str(path), "--robot", "panda", "--out", str(tmp_path / "o.json"))
    assert run.returncode == 2 and "crate" in run.stderr and "Traceback" not in run.stderr


def test_a_session_judges_every_turn_on_the_whole_arm(tmp_path: Path) -> None:
    from gelato.session import Session

    path = tmp_path / "s.json"
    path.write_text(json.dumps(_sample(0.08)))
    session = Session.from_sample(str(path), robot="panda")
    turn = session.apply("slow down")
    arm = next(c for c in turn.sanity if c["kind"] == "arm_clearance")
    assert not turn.success and not arm["passed"] and "red bottle" in arm["detail"]


def test_a_contact_where_the_robot_starts_is_said_so() -> None:
    """The first waypoint is where the robot is: a contact there cannot be reshaped away."""
    sample = _sample(0.08)
    path = np.array(sample["trajectory"])
    start_in = path[path[:, 0] >= 0.5]  # the path from beside the bottle onwards
    scene = scene_from_dict(sample)
    checks = robot_checks(ENTRY, scene=scene)
    record = {r["kind"]: r for r in checks(start_in, start_in)}["arm_clearance"]
    assert not record["passed"] and "at the start (waypoint 0" in record["detail"]
    clear_start = {r["kind"]: r for r in checks(path, path)}["arm_clearance"]
    assert "at the start" not in clear_start["detail"]


def test_gelato_robot_takes_the_scene_of_a_csv_path_from_scene(tmp_path: Path) -> None:
    sample = _sample(0.08)
    csv = tmp_path / "path.csv"
    csv.write_text("x,y,z,v\n" + "\n".join(",".join(f"{v:.6f}" for v in row) for row in sample["trajectory"]))
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps({"objects": OBJECTS}))
    out = tmp_path / "joints.json"
    alone = _run("robot", str(csv), "--robot", "panda", "--out", str(out))
    assert alone.returncode == 0, alone.stdout + alone.stderr  # no scene: the TCP path alone, reachable
    assert "collision_free" not in json.loads(out.read_text())["report"]
    out2 = tmp_path / "joints2.json"
    run = _run("robot", str(csv), "--robot", "panda", "--scene", str(scene), "--out", str(out2))
    assert run.returncode == 3, run.stdout + run.stderr
    assert json.loads(out2.read_text())["report"]["collision_free"] is False
    missing = _run(
        "robot", str(csv), "--robot", "panda", "--scene", str(tmp_path / "nope.json"), "--out", str(out2)
    )
    assert missing.returncode == 2 and "Traceback" not in missing.stderr


def test_a_plan_seeded_otherwise_is_not_taken_from_the_cache() -> None:
    sample = _sample(0.42)
    checks = robot_checks(ENTRY, scene=scene_from_dict(sample))
    w = np.array(sample["trajectory"])
    plain = checks.plan(w)
    other = plain.ik.q_rad[0].copy()
    other[6] = -other[6]  # the other end of the wrist's range: another posture for the first waypoint
    seeded = checks.plan(w, q_start=other)
    assert seeded is not plain
    assert checks.plan(w) is plain and checks.plan(w, q_start=other) is seeded


def test_the_verdict_in_the_loop_is_the_one_gelato_robot_gives() -> None:
    """The observer plans a candidate exactly as `gelato robot OUT.json` plans the result: the same joints,
    so a claimed success is collision-free there too."""
    sample = _sample(0.08)
    scene = scene_from_dict(sample)
    w = np.array(sample["trajectory"])
    moved = w.copy()
    moved[5:, 1] -= 0.05
    checks = robot_checks(ENTRY, scene=scene)
    checks(w, moved)
    fresh = plan_path(robot_from_entry(ENTRY), moved, scene=scene)
    np.testing.assert_array_equal(checks.plan(moved).ik.q_rad, fresh.ik.q_rad)
    assert checks.plan(moved).collision.collision_free == fresh.collision.collision_free
