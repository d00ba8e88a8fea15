"""The observer judges the posture ``gelato robot`` will plan: a path recorded in joint space is judged on
the arm planned from its demonstrated joints (``original_joints``), the seeded IK with its fallback, in
the reshaping loop (``RobotChecks``), the certified stage's rows, ``gelato reshape --robot``, the API, a
session's later turns and the server — so the verdict's reach, joint limits, joint speed and arm
clearance are those of the plan ``gelato robot OUT.json`` then writes, not of another elbow."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
import pytest

pytest.importorskip("coal")

import gelato
from gelato.api import with_robot
from gelato.cli.main import main
from gelato.errors import InputError
from gelato.robot import Robot, RobotChecks, plan_path, robot_checks
from gelato.robot.collision import ArmCollision
from gelato.sample import load_sample
from gelato.scene import scene_from_dict
from gelato.trajectory import JointPath, tcp_path_from_joints

HOME = np.array([0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4])
#: the elbow swung out: joint 3 (the arm's redundancy) 1.2 rad off the middle of its range, where the IK
#: alone (pulled to the middle) never puts it
SWIVEL_RAD = -1.2
START = HOME + np.array([-1.1, 0.1, SWIVEL_RAD, 0.1, 0.0, 0.0, 0.0])
GOAL = HOME + np.array([1.1, 0.3, SWIVEL_RAD, 0.35, 0.0, -0.05, 0.2])
INSTRUCTION = "go 3 cm higher near the red bowl"
#: the bowl 12 cm under waypoint 65 of 81: the edit lifts the last part, the first 40-odd waypoints stay
BOWL_AT = 65
POSTURE_RAD = 0.05
ROBOT_KINDS = ("reachable", "joint_limits", "joint_velocity", "arm_clearance")


def demonstrated_joints(rate_hz: float = 20.0, duration_s: float = 4.0) -> JointPath:
    """A smooth kinesthetic sweep with the elbow out: minimum-jerk from START to GOAL (at rest at both
    ends), the shoulder and the elbow lifting the hand in the middle; 81 samples at 20 Hz."""
    t = np.arange(round(rate_hz * duration_s) + 1) / rate_hz
    tau = np.clip(t / duration_s, 0.0, 1.0)
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    q = START + np.outer(s, GOAL - START)
    q[:, 1] += 0.15 * np.sin(np.pi * s)
    q[:, 3] += 0.25 * np.sin(np.pi * s)
    return JointPath(tuple(f"panda_joint{j}" for j in range(1, 8)), q, t)


@pytest.fixture(scope="module")
def demo(panda: Robot) -> tuple[JointPath, np.ndarray, np.ndarray]:
    """``(joints, path (N, 4), orientations (N, 4))``: the TCP path by the Panda's forward kinematics."""
    joints = demonstrated_joints()
    path, quaternions, ordered = tcp_path_from_joints(joints, panda, "demo")
    return ordered, path.waypoints, quaternions


@pytest.fixture(scope="module")
def elbows(panda: Robot, demo: tuple[JointPath, np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """``(demonstrated, unseeded)`` ``(N, 3)`` the elbow (``panda_link4``) in the scene frame along the
    demonstration and along the plan the IK alone makes of its TCP path (pinocchio's FK)."""
    joints, w, quaternions = demo
    plain = plan_path(panda, w, quaternions)
    model = panda._model
    data = model.createData()
    frame = model.getFrameId("panda_link4")

    def elbow(q: np.ndarray) -> np.ndarray:
        pin.framesForwardKinematics(model, data, q)
        return np.asarray(panda.base_to_scene(data.oMf[frame].translation[None])[0])

    return (
        np.array([elbow(q) for q in joints.positions_rad]),
        np.array([elbow(q) for q in plain.ik.q_rad]),
    )


def bowl(w: np.ndarray) -> dict[str, Any]:
    x, y, z = w[BOWL_AT, :3]
    return {
        "name": "red bowl",
        "shape": "cylinder",
        "position": [x, y, z - 0.12],
        "radius": 0.05,
        "height": 0.05,
    }


def lamp(centre: np.ndarray, radius: float) -> dict[str, Any]:
    return {"name": "lamp", "shape": "sphere", "position": [float(c) for c in centre], "radius": radius}


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as info:
        main(args)
    out, err = capsys.readouterr()
    return int(info.value.code or 0), out, err


def robot_records(sanity: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    return {c["kind"]: c for c in sanity if c["kind"] in ROBOT_KINDS}


def same_records(verdict: dict[str, dict[str, Any]], fresh: list[dict[str, Any]]) -> None:
    """The verdict's robot records are those of ``fresh`` (a checker's own), number for number."""
    mine = {r["kind"]: r for r in fresh}
    assert set(verdict) == set(mine)
    for kind, record in verdict.items():
        assert record["passed"] == mine[kind]["passed"], kind
        for key in ("before", "after"):
            assert record[key] == pytest.approx(mine[kind][key], rel=1e-9, abs=1e-12), (kind, key)


def joints_of(data: dict[str, Any]) -> np.ndarray:
    return np.array([p["positions"] for p in data["points"]])


def test_the_ik_alone_would_choose_another_elbow(
    panda: Robot, demo: tuple[JointPath, np.ndarray, np.ndarray], elbows: tuple[np.ndarray, np.ndarray]
) -> None:
    """The premise: planned without the seeds, no waypoint is within 0.5 rad of the demonstration and the
    elbow is 8 cm or more from the demonstrated one everywhere; planned from them, nothing moves."""
    joints, w, quaternions = demo
    plain = plan_path(panda, w, quaternions)
    assert plain.success
    assert np.abs(plain.ik.q_rad - joints.positions_rad).max(axis=1).min() > 0.5
    shown, own = elbows
    assert np.linalg.norm(shown - own, axis=1).min() > 0.08
    seeded = plan_path(panda, w, quaternions, q_seeds=joints.positions_rad)
    assert seeded.success and seeded.ik.seed_deviation_rad is not None
    assert seeded.ik.seed_deviation_rad.max() < 1e-6


def test_the_verdict_judges_the_posture_gelato_robot_plans(
    panda: Robot,
    demo: tuple[JointPath, np.ndarray, np.ndarray],
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """``gelato reshape --trajectory JOINTS --robot panda`` then ``gelato robot OUT.json``: the verdict's
    robot records are the numbers of the seeded plan, which keeps the demonstrated joints where the
    edit left the path alone and is, joint for joint, the plan ``gelato robot`` writes."""
    joints, w, _ = demo
    (tmp_path / "scene.json").write_text(json.dumps({"objects": [bowl(w)]}))
    (tmp_path / "joints.json").write_text(json.dumps(joints.to_dict()))
    scene_file, joints_file, out = tmp_path / "scene.json", tmp_path / "joints.json", tmp_path / "out.json"
    args = ["reshape", str(scene_file), "--trajectory", str(joints_file), "--robot", "panda"]
    code, _, err = run([*args, INSTRUCTION, "-o", str(out), "-q"], capsys)
    assert code == 0, err
    result = json.loads(out.read_text())
    after = np.asarray(result["trajectory"])
    moved = np.linalg.norm(after[:, :3] - w[:, :3], axis=1)
    still = moved < 1e-4
    assert moved.max() > 0.02 and still.sum() >= 30  # a local edit: most of the start did not move
    code, stdout, err = run(["robot", str(out), "-o", str(tmp_path / "planned.json")], capsys)
    assert code == 0, err
    planned = json.loads((tmp_path / "planned.json").read_text())
    q_robot = joints_of(planned)

    # the observer `gelato reshape` built (the same sample, the same arm, the same seeds)
    loaded = load_sample(scene_file, trajectory=joints_file, robot="panda")
    observer = with_robot(
        None, "panda", loaded.orientations_xyzw, loaded.robot, scene=loaded.scene,
        original_joints=loaded.original_joints,
    )  # fmt: skip
    checks = observer.extra_checks[-1]
    assert isinstance(checks, RobotChecks) and checks.seeds_rad is not None
    np.testing.assert_array_equal(checks.seeds_rad, joints.positions_rad)
    verdict = robot_records(result["sanity"])
    same_records(verdict, checks(np.asarray(result["original"]), after))  # OUT.json's verdict: this plan
    plan = checks.plan(after)
    # the unchanged part keeps the demonstrated joints, in the verdict and in `gelato robot` alike
    demonstrated = joints.positions_rad
    assert np.abs(plan.ik.q_rad - demonstrated).max(axis=1)[still].max() <= POSTURE_RAD
    assert np.abs(q_robot - demonstrated).max(axis=1)[still].max() <= POSTURE_RAD
    np.testing.assert_allclose(plan.ik.q_rad, q_robot, atol=1e-9)  # one plan: joint for joint
    report = planned["report"]
    assert report["seeded_from_joints"] and "started from the demonstrated joints" in stdout
    assert verdict["joint_limits"]["after"] == pytest.approx(report["min_joint_margin_rad"], abs=1e-12)
    assert verdict["reachable"]["after"] == pytest.approx(report["max_position_error_m"], abs=1e-12)
    assert verdict["arm_clearance"]["passed"] is report["collision_free"] is True
    # what the verdict judged before: the IK's own elbow, nowhere near the demonstration
    unseeded = checks.plan(after, seeded=False)
    assert np.abs(unseeded.ik.q_rad - demonstrated).max(axis=1)[still].min() > 0.5


def test_a_lamp_over_the_ik_s_own_elbow_fails_only_the_posture_the_arm_will_not_take(
    panda: Robot, demo: tuple[JointPath, np.ndarray, np.ndarray], elbows: tuple[np.ndarray, np.ndarray],
    tmp_path: Path, capsys: pytest.CaptureFixture[str],
) -> None:  # fmt: skip
    """Adversarial: a lamp 10 cm over the elbow the IK alone chooses at the end of the path, clear of
    the demonstrated elbow. Judged on the unseeded plan (as before), every reshape hits the lamp; judged
    on the seeded one, the arm is clear — and ``gelato robot`` agrees, on the same joints."""
    joints, w, quaternions = demo
    _, own = elbows
    scene_dict = {"objects": [bowl(w), lamp(own[-1] + np.array([0.0, 0.0, 0.10]), 0.04)]}
    scene = scene_from_dict(scene_dict)
    collision = ArmCollision(panda, scene)
    assert collision.check(joints.positions_rad).collision_free  # the demonstrated posture is clear
    blind = robot_checks("panda", quaternions, scene=scene)  # the checks without the seeds
    assert not blind.plan(w).collision_free  # the IK's own elbow hits the lamp, avoidance or not

    result = gelato.reshape(
        w, scene, INSTRUCTION, robot="panda", orientations_xyzw=quaternions, original_joints=joints
    )
    assert result.success
    verdict = robot_records(result.to_dict()["sanity"])
    assert verdict["arm_clearance"]["passed"] and verdict["arm_clearance"]["before"] >= 0.01
    seeded = robot_checks("panda", quaternions, scene=scene, original_joints=joints)
    same_records(verdict, seeded(w, result.trajectory))
    assert not {r["kind"]: r for r in blind(w, result.trajectory)}["arm_clearance"]["passed"]

    out = {**result.to_dict(), **scene_dict, "robot": {"model": "panda"}}
    out |= {"orientations_xyzw": quaternions.tolist(), "original_joints": joints.to_dict()}
    (tmp_path / "out.json").write_text(json.dumps(out))
    code, _, err = run(["robot", str(tmp_path / "out.json"), "-o", str(tmp_path / "j.json")], capsys)
    assert code == 0, err  # collision-free, as the verdict said
    planned = json.loads((tmp_path / "j.json").read_text())
    np.testing.assert_allclose(joints_of(planned), seeded.plan(result.trajectory).ik.q_rad, atol=1e-9)
    assert planned["report"]["collision_free"] is True

    # the certified stage's rows come from the same plan: the seeded arm is clear, so no row asks for
    # clearance the way the unseeded one (in contact) does
    rows = seeded.linear_rows(w)
    assert all(lower <= 0.01 + 1e-9 for _, _, lower in rows)  # margin + aim - d, d >= the margin
    assert max(lower for _, _, lower in blind.linear_rows(w)) > 0.01


def test_a_lamp_at_the_demonstrated_elbow_falls_back_as_gelato_robot_does(
    panda: Robot, demo: tuple[JointPath, np.ndarray, np.ndarray], elbows: tuple[np.ndarray, np.ndarray],
    tmp_path: Path, capsys: pytest.CaptureFixture[str],
) -> None:  # fmt: skip
    """Adversarial the other way: a lamp just outside the demonstrated elbow at the start. The seeded
    posture hits it, the IK's own does not; the verdict follows the same fallback as ``gelato robot``
    (the unseeded plan, which reaches as much and collides less) — the same joints, a clear arm."""
    joints, w, quaternions = demo
    shown, own = elbows
    out_of_plane = (shown[0] - own[0]) / np.linalg.norm(shown[0] - own[0])
    scene_dict = {"objects": [bowl(w), lamp(shown[0] + 0.02 * out_of_plane, 0.06)]}
    scene = scene_from_dict(scene_dict)
    assert not ArmCollision(panda, scene).check(joints.positions_rad).collision_free  # the demonstration hits
    checks = robot_checks("panda", quaternions, scene=scene, original_joints=joints)
    assert checks.plan(w, seeded=False).collision_free  # the IK alone clears it

    result = gelato.reshape(
        w, scene, INSTRUCTION, observer=with_robot(None, checks), concurrent=False
    )  # a RobotChecks passes through with_robot with its seeds
    verdict = robot_records(result.to_dict()["sanity"])
    assert verdict["arm_clearance"]["passed"]
    same_records(verdict, checks(w, result.trajectory))
    plan = checks.plan(result.trajectory)
    assert plan.ik.seed_deviation_rad is not None and plan.ik.seed_deviation_rad.max() > 0.5  # fell back

    out = {**result.to_dict(), **scene_dict, "robot": {"model": "panda"}}
    out |= {"orientations_xyzw": quaternions.tolist(), "original_joints": joints.to_dict()}
    (tmp_path / "out.json").write_text(json.dumps(out))
    code, _, err = run(["robot", str(tmp_path / "out.json"), "-o", str(tmp_path / "j.json")], capsys)
    assert code == 0, err
    planned = json.loads((tmp_path / "j.json").read_text())
    np.testing.assert_allclose(joints_of(planned), plan.ik.q_rad, atol=1e-9)
    assert planned["report"]["seeded_from_joints"] and planned["report"]["collision_free"] is True


def test_a_session_judges_its_later_turns_from_the_demonstrated_joints(
    panda: Robot, demo: tuple[JointPath, np.ndarray, np.ndarray], tmp_path: Path
) -> None:
    """A session on a joint-space sample: the second turn starts from the first's path (not the
    demonstration), and is still judged on the arm planned from the demonstrated joints (same N); a
    saved session keeps them."""
    from gelato.sample import sample_from_dict
    from gelato.session import Session

    joints, w, _ = demo
    sample = sample_from_dict({"objects": [bowl(w)], "trajectory": joints.to_dict()}, robot="panda")
    session = Session.from_sample(sample, robot="panda")
    checks = session._observer.extra_checks[-1]
    assert isinstance(checks, RobotChecks) and checks.seeds_rad is not None
    first = session.apply("slow down")
    second = session.apply(INSTRUCTION)
    assert first.success and second.success
    start = first.trajectory
    same_records(robot_records(list(second.sanity)), checks(start, second.trajectory))
    moved = np.linalg.norm(second.trajectory[:, :3] - w[:, :3], axis=1)
    deviation = np.abs(checks.plan(second.trajectory).ik.q_rad - joints.positions_rad).max(axis=1)
    assert deviation[moved < 1e-4].max() <= POSTURE_RAD and (moved < 1e-4).sum() >= 30

    session.save(tmp_path / "session.json")
    again = Session.load(tmp_path / "session.json", robot="panda")
    kept = again._observer.extra_checks[-1]
    np.testing.assert_array_equal(kept.seeds_rad, joints.positions_rad)
    np.testing.assert_allclose(kept.orientations_xyzw, checks.orientations_xyzw, atol=1e-12)


def test_the_server_judges_on_the_seeded_plan(
    demo: tuple[JointPath, np.ndarray, np.ndarray], monkeypatch: pytest.MonkeyPatch
) -> None:
    """``POST /reshape?robot=panda`` with an OUT.json-like sample carrying ``original_joints``."""
    from gelato.serve.jobs import reshape_job
    from gelato.serve.limits import Limits

    joints, w, quaternions = demo
    seen: dict[str, Any] = {}

    class _Result:
        def to_dict(self) -> dict[str, Any]:
            return {}

    def fake(*args: Any, **kwargs: Any) -> _Result:
        seen.update(kwargs)
        return _Result()

    monkeypatch.setattr(gelato, "reshape", fake)
    body = {
        "objects": [bowl(w)],
        "trajectory": w.tolist(),
        "orientations_xyzw": quaternions.tolist(),
        "robot": {"model": "panda"},
        "original_joints": joints.to_dict(),
        "instruction": INSTRUCTION,
    }
    reshape_job(json.dumps(body).encode(), Limits(), {}, robot="panda")
    checks = seen["observer"].extra_checks[-1]
    np.testing.assert_array_equal(checks.seeds_rad, joints.positions_rad)


def test_the_seeds_fit_the_arm_and_a_path_of_another_length_is_planned_without_them(
    panda: Robot, demo: tuple[JointPath, np.ndarray, np.ndarray]
) -> None:
    joints, w, quaternions = demo
    shuffled = JointPath(joints.joint_names[::-1], joints.positions_rad[:, ::-1], joints.times_s)
    checks = robot_checks("panda", original_joints=shuffled)  # put in the robot's order by the names
    np.testing.assert_array_equal(checks.seeds_rad, joints.positions_rad)
    assert checks.seeds_for(w) is not None and checks.seeds_for(w[::2]) is None
    assert checks.plan(w[::2]).ik.seeds_rad is None  # another N: unseeded
    assert robot_checks(checks).seeds_rad is checks.seeds_rad  # kept through robot_checks
    renamed = JointPath(tuple(f"a{j}" for j in range(1, 8)), joints.positions_rad, joints.times_s)
    with pytest.raises(InputError, match="do not match the robot's"):
        robot_checks("panda", original_joints=renamed)
    with pytest.raises(InputError, match="one row of 7 joint positions per waypoint"):
        RobotChecks(panda, seeds_rad=joints.positions_rad[:, :6])
    with pytest.raises(InputError, match="81 rows for 40 orientations"):
        RobotChecks(panda, quaternions[:40], seeds_rad=joints.positions_rad)
