"""The demonstrated posture survives: a path recorded in joint space is reshaped, OUT.json carries its
joints (``original_joints``), and ``gelato robot OUT.json`` starts its IK from them — the arm keeps the
demonstrated joints where the path did not move and leaves them smoothly where it did."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from gelato.cli.main import main
from gelato.errors import InputError
from gelato.robot import Robot, plan_path
from gelato.trajectory import tcp_path_from_joints
from tests.robot.demonstration import demonstration

#: a table under the base's reach and a bowl 10-18 cm under the demonstrated path
SCENE = {
    "objects": [
        {"name": "table", "shape": "cuboid", "position": [0.5, 0.0, -0.03], "size": [1.0, 1.2, 0.04]},
        {
            "name": "red bowl",
            "shape": "cylinder",
            "position": [0.42, 0.05, 0.40],
            "radius": 0.05,
            "height": 0.05,
        },
    ]
}
POSTURE_RAD = 0.05


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as info:
        main(args)
    out, err = capsys.readouterr()
    return int(info.value.code or 0), out, err


@pytest.fixture(scope="module")
def files(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """``(SCENE_ONLY.json, JOINTS.json)``: the 801-sample demonstration at 200 Hz as a JointTrajectory."""
    folder = tmp_path_factory.mktemp("demo")
    (folder / "scene.json").write_text(json.dumps(SCENE))
    (folder / "joints.json").write_text(json.dumps(demonstration(rate_hz=200.0).to_dict()))
    return folder / "scene.json", folder / "joints.json"


def joints_of(data: dict[str, Any]) -> np.ndarray:
    return np.array([p["positions"] for p in data["points"]])


def reshape_then_robot(
    files: tuple[Path, Path], tmp_path: Path, instruction: str, capsys: pytest.CaptureFixture[str]
) -> tuple[int, dict[str, Any], dict[str, Any], str]:
    scene, joints = files
    out = tmp_path / "out.json"
    args = [
        "reshape",
        str(scene),
        "--trajectory",
        str(joints),
        "--robot",
        "panda",
        instruction,
        "-o",
        str(out),
    ]
    code, _, err = run([*args, "-q"], capsys)
    assert code in (0, 3), err
    result = json.loads(out.read_text())
    robot_code, stdout, err = run(["robot", str(out), "-o", str(tmp_path / "joints_out.json")], capsys)
    assert robot_code == 0, err  # the robot entry came along: no --robot needed
    return code, result, json.loads((tmp_path / "joints_out.json").read_text()), stdout


def test_slow_down_keeps_the_demonstrated_joints(
    files: tuple[Path, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, result, planned, stdout = reshape_then_robot(files, tmp_path, "slow down", capsys)
    assert code == 0 and result["success"]
    demo = demonstration(rate_hz=200.0)
    # OUT.json: the same N, the demonstrated joints (JointTrajectory layout), the robot entry, orientations
    assert len(result["trajectory"]) == len(result["original_joints"]["points"]) == 801
    assert result["original_joints"]["joint_names"] == list(demo.joint_names)
    np.testing.assert_allclose(joints_of(result["original_joints"]), demo.positions_rad, atol=1e-12)
    assert result["robot"]["model"] == "panda" and len(result["orientations_xyzw"]) == 801
    after = np.asarray(result["trajectory"])
    np.testing.assert_allclose(after[:, :3], np.asarray(result["original"])[:, :3], atol=1e-9)  # speeds only
    assert after[:, 3].mean() < 0.75 * np.asarray(result["original"])[:, 3].mean()
    # the figure: no joint farther than 0.05 rad from the demonstration (in fact none moves at all)
    deviation = np.abs(joints_of(planned) - demo.positions_rad).max(axis=1)
    assert deviation.max() <= POSTURE_RAD and deviation.max() < 1e-6
    assert planned["report"]["seeded_from_joints"] and planned["report"]["max_seed_deviation_rad"] < 1e-6
    assert "801 of 801 waypoints within 0.05 rad" in stdout


def test_a_local_edit_keeps_the_posture_where_the_path_did_not_move(
    files: tuple[Path, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _, result, planned, _ = reshape_then_robot(files, tmp_path, "go 5 cm higher near the red bowl", capsys)
    moved = np.linalg.norm(
        np.asarray(result["trajectory"])[:, :3] - np.asarray(result["original"])[:, :3], axis=1
    )
    assert moved.max() > 0.02 and (moved < 1e-4).sum() > 50  # a local edit: part moved, part did not
    demo = demonstration(rate_hz=200.0).positions_rad
    q = joints_of(planned)
    deviation = np.abs(q - demo).max(axis=1)
    assert deviation[moved < 1e-4].max() <= POSTURE_RAD
    # and where it moved, smoothly: no joint step larger than twice the demonstration's
    assert np.abs(np.diff(q, axis=0)).max() <= 2.0 * np.abs(np.diff(demo, axis=0)).max()


def test_a_bump_moves_the_arm_smoothly_away_and_back(
    panda: Robot, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    demo = demonstration(rate_hz=200.0)
    path, quaternions, joints = tcp_path_from_joints(demo, panda, "demo")
    s = path.arc_length() / path.length_m
    bump = 0.05 * np.exp(-0.5 * ((s - 0.5) / 0.08) ** 2)  # 5 cm up around the middle
    edited = path.waypoints.copy()
    edited[:, 2] += np.where(bump > 1e-5, bump, 0.0)
    out = {
        "trajectory": edited.tolist(),
        "original": path.waypoints.tolist(),
        "robot": {"model": "panda"},
        "orientations_xyzw": quaternions.tolist(),
        "original_joints": joints.to_dict(),
    }
    (tmp_path / "out.json").write_text(json.dumps(out))
    code, _, err = run(["robot", str(tmp_path / "out.json"), "-o", str(tmp_path / "j.json")], capsys)
    assert code == 0, err
    q = joints_of(json.loads((tmp_path / "j.json").read_text()))
    deviation = np.abs(q - demo.positions_rad).max(axis=1)
    still = bump <= 1e-5
    assert deviation[still].max() < 1e-3 and deviation.max() > 0.05  # kept where still, moved in the bump
    # smoothly: the joint path's second difference stays small (no jump into another posture)
    assert np.abs(np.diff(q, 2, axis=0)).max() < 1e-3 and np.abs(np.diff(q, axis=0)).max() < 0.01
    # without the seeds the IK chooses its own elbow: far from the demonstration even where nothing moved
    plain = plan_path(panda, edited, quaternions)
    assert np.abs(plain.ik.q_rad - demo.positions_rad).max(axis=1)[still].max() > 0.1


def test_seeds_that_lead_nowhere_fall_back_to_the_plain_ik(panda: Robot) -> None:
    demo = demonstration(rate_hz=20.0)
    path, quaternions, joints = tcp_path_from_joints(demo, panda, "demo")
    bad = joints.positions_rad.copy()
    bad[30:40] = panda.limits.lower_rad + 0.06  # a folded-up arm, nowhere near those waypoints
    plan = plan_path(panda, path, quaternions, q_seeds=bad)
    assert plan.reachable and plan.ik.seeds_rad is not None
    with pytest.raises(InputError, match="q_seeds must be 81 rows of 7 finite joint positions"):
        plan_path(panda, path, quaternions, q_seeds=bad[:-1])


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ("short", "'original_joints' has 80 points for 81 waypoints"),
        ("names", "original_joints: the joint names (a1, a2, a3, a4, a5, a6, a7) do not match the robot's"),
    ],
)
def test_bad_original_joints_exit_2(
    panda: Robot, tmp_path: Path, capsys: pytest.CaptureFixture[str], change: str, message: str
) -> None:
    demo = demonstration(rate_hz=20.0)
    path, _, joints = tcp_path_from_joints(demo, panda, "demo")
    entry = joints.to_dict()
    if change == "short":
        entry["points"] = entry["points"][:-1]
    else:
        entry["joint_names"] = [f"a{j}" for j in range(1, 8)]
    sample = {"trajectory": path.waypoints.tolist(), "robot": {"model": "panda"}, "original_joints": entry}
    (tmp_path / "out.json").write_text(json.dumps(sample))
    code, _, err = run(["robot", str(tmp_path / "out.json"), "-o", str(tmp_path / "j.json")], capsys)
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1
