"""Paths recorded in joint space: JointTrajectory JSON and bags of JointState / JointTrajectory, read
with the Panda (forward kinematics, speeds from the stamps, the orientations kept), round trips through
the project's own writers, and the sentences for bad recordings."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from rosbags.rosbag2 import Writer
from rosbags.typesys import Stores, get_typestore
from scipy.spatial.transform import Rotation

from gelato.cli.main import main
from gelato.errors import InputError
from gelato.robot import Robot, plan_path, write_bag
from gelato.trajectory import JointPath, read_recording, tcp_path_from_joints
from tests.robot.conftest import arc
from tests.robot.demonstration import demonstration, true_speeds

STORE = get_typestore(Stores.ROS2_HUMBLE)
T = STORE.types
NAMES = [f"panda_joint{j}" for j in range(1, 8)]


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    with pytest.raises(SystemExit) as info:
        main(args)
    out, err = capsys.readouterr()
    return int(info.value.code or 0), out, err


def write_joint_states(
    folder: Path,
    joints: JointPath,
    *,
    names: list[str] | None = None,
    header_stamps: bool = True,
    fingers: bool = True,
    gripper_topic: bool = True,
    t0_ns: int = 1_700_000_000_123_456_789,
) -> None:
    """A bag as a Franka driver records it: ``/joint_states`` with the arm's joints (and the fingers),
    stamped in epoch time, interleaved with a gripper's own JointState messages on the same topic."""
    names = names or NAMES
    received = 0  # the bag's own times increase, whatever the headers say
    with Writer(folder, version=8) as writer:
        conn = writer.add_connection("/joint_states", "sensor_msgs/msg/JointState", typestore=STORE)
        for k, (q, t) in enumerate(zip(joints.positions_rad, joints.times_s, strict=True)):
            t_ns = t0_ns + round(t * 1e9)
            stamp = t_ns if header_stamps else 0
            msg_names = [*names, "panda_finger_joint1", "panda_finger_joint2"] if fingers else list(names)
            position = np.concatenate([q, [0.04, 0.04]]) if fingers else q
            msg = T["sensor_msgs/msg/JointState"](
                header=T["std_msgs/msg/Header"](
                    stamp=T["builtin_interfaces/msg/Time"](sec=stamp // 10**9, nanosec=stamp % 10**9),
                    frame_id="",
                ),
                name=msg_names,
                position=np.ascontiguousarray(position, dtype=np.float64),
                velocity=np.zeros(0),
                effort=np.zeros(0),
            )
            received = max(received + 10, t_ns + 1000)
            writer.write(conn, received, STORE.serialize_cdr(msg, "sensor_msgs/msg/JointState"))
            if gripper_topic and k % 50 == 0:
                grip = T["sensor_msgs/msg/JointState"](
                    header=msg.header,
                    name=["panda_finger_joint1"],
                    position=np.array([0.04]),
                    velocity=np.zeros(0),
                    effort=np.zeros(0),
                )
                received += 10
                writer.write(conn, received, STORE.serialize_cdr(grip, "sensor_msgs/msg/JointState"))


def test_a_joint_space_demonstration_gives_the_tcp_path_and_its_speeds(panda: Robot) -> None:
    demo = demonstration(rate_hz=200.0)
    assert len(demo) == 801
    trajectory, quaternions, ordered = tcp_path_from_joints(demo, panda, "demo")
    p, R = panda.fk(demo.positions_rad)
    np.testing.assert_allclose(trajectory.positions, p, atol=1e-12)  # the project's own Panda model
    np.testing.assert_allclose(Rotation.from_quat(quaternions).as_matrix(), R, atol=1e-9)  # orientations kept
    np.testing.assert_array_equal(ordered.positions_rad, demo.positions_rad)
    truth = true_speeds(panda, demo.times_s)
    error = np.abs(trajectory.speeds_mps - truth)
    # the figure: 0.26 m/s at most; speeds within 1 mm/s of what the stamps say the arm did
    assert truth.max() > 0.2 and error.max() < 1e-3 and np.median(error) < 5e-4
    # with 0.5 mrad of encoder noise (about 0.4 mm at the TCP) the speeds stay within a few cm/s
    noisy, _, _ = tcp_path_from_joints(demonstration(rate_hz=200.0, noise_rad=5e-4), panda, "demo")
    noisy_error = np.abs(noisy.speeds_mps - truth)
    assert np.median(noisy_error) < 5e-3 and noisy_error.max() < 0.03


def test_joints_json_from_gelato_robot_round_trips(
    panda: Robot, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    w = arc(60, speed=0.1)
    sample = tmp_path / "sample.json"
    sample.write_text(json.dumps({"trajectory": w.tolist(), "robot": {"model": "panda"}}))
    joints_file = tmp_path / "joints.json"
    code, _, err = run(["robot", str(sample), "-o", str(joints_file)], capsys)
    assert code == 0, err
    written = json.loads(joints_file.read_text())
    assert not written["report"]["time_scaled"]
    back = read_recording(joints_file, robot=panda)
    np.testing.assert_allclose(back.trajectory.positions, w[:, :3], atol=1e-4)  # IK within 0.01 mm, FK back
    np.testing.assert_allclose(back.trajectory.speeds_mps, w[:, 3], rtol=1e-3)  # the stamps: 0.1 m/s
    z_axes = Rotation.from_quat(back.orientations_xyzw).apply([0.0, 0.0, 1.0])
    np.testing.assert_allclose(z_axes, np.tile([0.0, 0.0, -1.0], (60, 1)), atol=1e-3)  # it pointed down
    assert back.joints is not None and back.orientations_given
    np.testing.assert_allclose(back.joints.positions_rad, [p["positions"] for p in written["points"]])
    # and gelato robot on the JOINTS.json itself gives the same joints back (seeded from them)
    again = tmp_path / "again.json"
    code, out, err = run(["robot", str(joints_file), "--robot", "panda", "-o", str(again)], capsys)
    assert code == 0, err
    assert "60 of 60 waypoints within 0.05 rad" in out
    q_again = np.array([p["positions"] for p in json.loads(again.read_text())["points"]])
    np.testing.assert_allclose(q_again, back.joints.positions_rad, atol=1e-9)


@pytest.mark.parametrize("topic", ["/joint_states", "/joint_trajectory"])
def test_a_bag_from_write_bag_reads_back_from_its_joints(panda: Robot, tmp_path: Path, topic: str) -> None:
    w = arc(50, speed=0.12)
    plan = plan_path(panda, w)
    write_bag(tmp_path / "bag", plan, start_ns=1_700_000_000_000_000_000)
    back = read_recording(tmp_path / "bag", topic, robot=panda)
    assert back.joints is not None
    np.testing.assert_allclose(back.joints.positions_rad, plan.ik.q_rad, atol=1e-12)
    np.testing.assert_allclose(back.joints.times_s, plan.timing.times_s, atol=1e-8)
    np.testing.assert_allclose(back.trajectory.positions, w[:, :3], atol=1e-4)
    np.testing.assert_allclose(back.trajectory.speeds_mps, w[:, 3], rtol=1e-3)
    # without --topic the bag's TCP path is read, as before: the same path
    tcp = read_recording(tmp_path / "bag")
    assert tcp.joints is None
    np.testing.assert_allclose(tcp.trajectory.waypoints, back.trajectory.waypoints, atol=1e-6)


def test_a_recorded_joint_states_log_at_1_khz(panda: Robot, tmp_path: Path) -> None:
    demo = demonstration(rate_hz=1000.0, duration_s=2.0)
    write_joint_states(tmp_path / "bag", demo)
    back = read_recording(tmp_path / "bag", robot=panda)  # the only joint topic; fingers and gripper skipped
    assert back.joints is not None and len(back.trajectory) == 2001
    np.testing.assert_allclose(back.joints.positions_rad, demo.positions_rad)
    np.testing.assert_allclose(back.joints.times_s, demo.times_s, atol=1e-9)  # epoch stamps, ns kept
    truth = true_speeds(panda, demo.times_s, duration_s=2.0)
    assert np.abs(back.trajectory.speeds_mps - truth).max() < 0.01 * truth.max()  # 1 % of the top speed
    # header stamps left at zero by the driver: the times the bag recorded
    write_joint_states(tmp_path / "zero", demo, header_stamps=False, gripper_topic=False)
    zero = read_recording(tmp_path / "zero", robot=panda)
    np.testing.assert_allclose(zero.trajectory.speeds_mps, back.trajectory.speeds_mps, atol=1e-6)
    # joints listed in another order are matched by name
    order = [6, 2, 0, 1, 3, 5, 4]
    shuffled = JointPath(tuple(NAMES[i] for i in order), demo.positions_rad[:, order], demo.times_s)
    write_joint_states(tmp_path / "shuffled", shuffled, names=[NAMES[i] for i in order], fingers=False)
    again = read_recording(tmp_path / "shuffled", robot=panda)
    np.testing.assert_allclose(again.trajectory.positions, back.trajectory.positions, atol=1e-12)


def joints_file(tmp_path: Path, q: np.ndarray, times: np.ndarray, names: list[str] | None = None) -> Path:
    data: dict[str, Any] = {
        "joint_names": names or NAMES,
        "points": [
            {"positions": row.tolist(), "time_from_start": {"sec": int(t), "nanosec": round((t % 1) * 1e9)}}
            for row, t in zip(q, times, strict=True)
        ],
    }
    path = tmp_path / "joints.json"
    path.write_text(json.dumps(data))
    return path


def bad_joint_recordings() -> list[tuple[str, dict[str, Any], str]]:
    return [
        ("names", {"names": [f"shoulder_{j}" for j in range(7)]}, "do not match the robot's (panda_joint1"),
        ("backwards", {"swap": True}, "the time stamps go backwards at point 41"),
        ("gap", {"gap": True}, "a gap in the recording: 2 s between points 40 and 41"),
        ("degrees", {"scale": 57.3}, "outside its limits"),
        ("no robot", {"robot": False}, "name the arm with --robot panda"),
    ]


@pytest.mark.parametrize(
    ("kind", "change", "message"), bad_joint_recordings(), ids=[b[0] for b in bad_joint_recordings()]
)
def test_bad_joint_recordings_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], kind: str, change: dict[str, Any], message: str
) -> None:
    demo = demonstration(rate_hz=20.0)
    q, t = demo.positions_rad * change.get("scale", 1.0), demo.times_s.copy()
    if change.get("swap"):
        t[[40, 41]] = t[[41, 40]]
    if change.get("gap"):
        t[41:] += 2.0 - 0.05
    path = joints_file(tmp_path, q, t, change.get("names"))
    robot = [] if change.get("robot") is False else ["--robot", "panda"]
    code, _, err = run(["robot", str(path), *robot, "-o", str(tmp_path / "out.json")], capsys)
    assert code == 2 and message in err, err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not (tmp_path / "out.json").exists()


def test_bad_joint_state_bags_are_one_sentence(panda: Robot, tmp_path: Path) -> None:
    demo = demonstration(rate_hz=50.0)
    q = demo.positions_rad.copy()
    q[17, 3] = np.nan
    write_joint_states(tmp_path / "nan", JointPath(demo.joint_names, q, demo.times_s))
    with pytest.raises(InputError, match=r"message 1[78] has a NaN or infinite joint position"):
        read_recording(tmp_path / "nan", robot=panda)
    write_joint_states(tmp_path / "partial", demo, names=[*NAMES[:6], "elbow"])
    with pytest.raises(InputError, match=r"do not match the robot's .*: panda_joint7 missing"):
        read_recording(tmp_path / "partial", robot=panda)
    with pytest.raises(InputError, match=r"topic /joint_states holds joint positions .*needs a robot"):
        read_recording(tmp_path / "partial")
    t = demo.times_s.copy()
    t[30:] -= 0.5
    write_joint_states(
        tmp_path / "back", JointPath(demo.joint_names, demo.positions_rad, t), gripper_topic=False
    )
    with pytest.raises(InputError, match="the time stamps go backwards at message 30"):
        read_recording(tmp_path / "back", robot=panda)


def test_a_sample_may_hold_its_joint_recording(
    panda: Robot, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from gelato.sample import load_sample, sample_from_dict

    demo = demonstration(rate_hz=20.0)
    path, quaternions, _ = tcp_path_from_joints(demo, panda, "demo")
    inline = sample_from_dict({"objects": [], "trajectory": demo.to_dict(), "robot": {"model": "panda"}})
    np.testing.assert_allclose(inline.trajectory.waypoints, path.waypoints, atol=1e-9)
    assert inline.original_joints is not None
    np.testing.assert_allclose(inline.orientations_xyzw, quaternions)
    carried = inline.carried_over()
    assert carried["original_joints"] == demo.to_dict() and len(carried["orientations_xyzw"]) == 81
    (tmp_path / "demo.json").write_text(json.dumps(demo.to_dict()))
    (tmp_path / "sample.json").write_text(json.dumps({"objects": [], "trajectory": "demo.json"}))
    with pytest.raises(InputError, match="needs a robot"):
        load_sample(tmp_path / "sample.json")
    named = load_sample(tmp_path / "sample.json", robot="panda")
    np.testing.assert_allclose(named.trajectory.waypoints, path.waypoints, atol=1e-9)
    assert named.robot is not None and named.robot["model"] == "panda"
    with pytest.raises(InputError, match="is read only from a sample file"):
        sample_from_dict({"objects": [], "trajectory": "demo.json"})  # e.g. a request to gelato serve
    # gelato robot on such a sample: the recording next to it, seeded from its joints
    code, out, err = run(
        ["robot", str(tmp_path / "sample.json"), "--robot", "panda", "-o", str(tmp_path / "j.json")], capsys
    )
    assert code == 0 and "81 of 81 waypoints within 0.05 rad" in out, err
