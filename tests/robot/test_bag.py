"""gelato.robot.bag and the bag reader of gelato.trajectory.io: ROS 2 bags written, read back, paths read."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from rosbags.highlevel import AnyReader
from rosbags.rosbag2 import Writer
from rosbags.typesys import Stores, get_typestore
from scipy.spatial.transform import Rotation

from gelato.errors import InputError
from gelato.robot import BAG_TOPICS, Robot, plan_path, read_path_from_bag, write_bag
from gelato.trajectory import Trajectory, load_trajectory
from tests.robot.conftest import arc

STORE = get_typestore(Stores.ROS2_HUMBLE)
T = STORE.types


def stamp(t_s: float) -> object:
    sec = int(t_s)
    return T["builtin_interfaces/msg/Time"](sec=sec, nanosec=round((t_s - sec) * 1e9))


def pose(p: np.ndarray, t_s: float, q: tuple[float, ...] = (0.0, 0.0, 0.0, 1.0)) -> object:
    return T["geometry_msgs/msg/PoseStamped"](
        header=T["std_msgs/msg/Header"](stamp=stamp(t_s), frame_id="world"),
        pose=T["geometry_msgs/msg/Pose"](
            position=T["geometry_msgs/msg/Point"](x=p[0], y=p[1], z=p[2]),
            orientation=T["geometry_msgs/msg/Quaternion"](x=q[0], y=q[1], z=q[2], w=q[3]),
        ),
    )


def write_path_bag(
    folder: Path, positions: np.ndarray, times: np.ndarray, *, kind: str, extra: bool = False
) -> None:
    """A bag with a nav_msgs/Path topic ``/plan`` or a PoseStamped topic ``/tcp``, as ROS nodes write them."""
    with Writer(folder, version=8) as writer:
        if kind == "path":
            conn = writer.add_connection("/plan", "nav_msgs/msg/Path", typestore=STORE)
            msg = T["nav_msgs/msg/Path"](
                header=T["std_msgs/msg/Header"](stamp=stamp(0.0), frame_id="world"),
                poses=[pose(p, t) for p, t in zip(positions, times, strict=True)],
            )
            writer.write(conn, 1, STORE.serialize_cdr(msg, "nav_msgs/msg/Path"))
        else:
            conn = writer.add_connection("/tcp", "geometry_msgs/msg/PoseStamped", typestore=STORE)
            for p, t in zip(positions, times, strict=True):
                msg = pose(p, t, (1.0, 0.0, 0.0, 0.0))
                writer.write(
                    conn, int(t * 1e9) + 1, STORE.serialize_cdr(msg, "geometry_msgs/msg/PoseStamped")
                )
        if extra:
            other = writer.add_connection("/chatter", "std_msgs/msg/String", typestore=STORE)
            writer.write(
                other, 5, STORE.serialize_cdr(T["std_msgs/msg/String"](data="hi"), "std_msgs/msg/String")
            )


@pytest.mark.parametrize("storage", ["sqlite3", "mcap"])
def test_bag_written_then_read_back(panda: Robot, tmp_path: Path, storage: str) -> None:
    w = arc(30, speed=0.2)
    plan = plan_path(panda, w)
    folder = tmp_path / "bag"
    topics = write_bag(folder, plan, storage=storage, start_ns=1_700_000_000_000_000_000)
    assert topics == BAG_TOPICS and (folder / "metadata.yaml").is_file()
    with AnyReader([folder], default_typestore=STORE) as reader:
        assert {c.topic: c.msgtype for c in reader.connections} == BAG_TOPICS
        messages: dict[str, list[object]] = {}
        for conn, t_ns, raw in reader.messages():
            messages.setdefault(conn.topic, []).append((t_ns, reader.deserialize(raw, conn.msgtype)))
    ((t0, trajectory),) = messages["/joint_trajectory"]
    assert t0 == 1_700_000_000_000_000_000
    assert list(trajectory.joint_names) == list(panda.joint_names)
    np.testing.assert_allclose([p.positions for p in trajectory.points], plan.ik.q_rad)
    np.testing.assert_allclose([p.velocities for p in trajectory.points], plan.timing.velocities_radps)
    times = [p.time_from_start.sec + 1e-9 * p.time_from_start.nanosec for p in trajectory.points]
    np.testing.assert_allclose(times, plan.timing.times_s, atol=1e-9)
    states = messages["/joint_states"]
    assert len(states) == len(w)
    np.testing.assert_allclose([s.position for _, s in states], plan.ik.q_rad)
    np.testing.assert_allclose([(t - t0) * 1e-9 for t, _ in states], plan.timing.times_s, atol=1e-8)
    ((_, tcp_path),) = messages["/tcp_path"]
    assert tcp_path.header.frame_id == "world" and len(tcp_path.poses) == len(w)


def test_a_written_bag_reads_back_as_the_path(panda: Robot, tmp_path: Path) -> None:
    w = arc(40, speed=0.15)
    w[:, 3] += 0.05 * np.linspace(0, 1, 40)
    plan = plan_path(panda, w)
    write_bag(tmp_path / "bag", plan)
    back = read_path_from_bag(tmp_path / "bag")  # the only path topic: /tcp_path
    assert back.topic == "/tcp_path" and back.msgtype == "nav_msgs/msg/Path" and back.timed
    np.testing.assert_allclose(back.trajectory.positions, w[:, :3], atol=1e-4)
    # speeds from the stamps: the same duration, the same speeds up to the averaging of two segments
    assert back.trajectory.duration_s == pytest.approx(Trajectory(w).duration_s, rel=1e-2)
    np.testing.assert_allclose(back.trajectory.speeds_mps, w[:, 3], rtol=3e-2)
    z_axes = Rotation.from_quat(back.orientations_xyzw).apply([0.0, 0.0, 1.0])
    np.testing.assert_allclose(z_axes, np.tile([0.0, 0.0, -1.0], (40, 1)), atol=1e-3)  # the hand pointed down
    again = plan_path(panda, back.trajectory, back.orientations_xyzw)
    assert again.success


def test_path_topic_of_a_bag(tmp_path: Path) -> None:
    positions = np.column_stack([np.linspace(0.3, 0.6, 10), np.zeros(10), np.full(10, 0.3)])
    times = np.linspace(0.0, 3.0, 10)  # 0.3 m in 3 s: 0.1 m/s
    write_path_bag(tmp_path / "b", positions, times, kind="path")
    path = read_path_from_bag(tmp_path / "b", "/plan")
    np.testing.assert_allclose(path.trajectory.positions, positions)
    np.testing.assert_allclose(path.trajectory.speeds_mps, 0.1, rtol=1e-6)
    assert path.frame_id == "world"
    traj = load_trajectory(tmp_path / "b")  # wherever a trajectory file is accepted
    np.testing.assert_allclose(traj.waypoints, path.trajectory.waypoints)


def test_pose_stamped_topic_of_a_bag(tmp_path: Path) -> None:
    positions = np.column_stack([np.zeros(8), np.linspace(0.0, 0.7, 8), np.full(8, 0.4)])
    times = np.cumsum(np.r_[0.0, np.full(7, 0.5)])  # 0.1 m every 0.5 s: 0.2 m/s
    write_path_bag(tmp_path / "b", positions, times, kind="pose", extra=True)
    path = read_path_from_bag(tmp_path / "b")
    assert path.topic == "/tcp" and path.msgtype == "geometry_msgs/msg/PoseStamped"
    np.testing.assert_allclose(path.trajectory.speeds_mps, 0.2, rtol=1e-6)
    np.testing.assert_allclose(path.orientations_xyzw, np.tile([1.0, 0, 0, 0], (8, 1)))


def test_untimed_paths_get_a_default_speed_and_a_warning(tmp_path: Path) -> None:
    positions = np.column_stack([np.linspace(0.3, 0.6, 5), np.zeros(5), np.full(5, 0.3)])
    write_path_bag(tmp_path / "b", positions, np.zeros(5), kind="path")
    with pytest.warns(UserWarning, match="no increasing time stamps"):
        path = read_path_from_bag(tmp_path / "b")
    assert not path.timed
    np.testing.assert_allclose(path.trajectory.speeds_mps, 0.1)


def test_bags_without_the_topic_are_one_sentence(tmp_path: Path) -> None:
    positions = np.column_stack([np.linspace(0.3, 0.6, 5), np.zeros(5), np.full(5, 0.3)])
    write_path_bag(tmp_path / "b", positions, np.arange(5.0), kind="path", extra=True)
    with pytest.raises(
        InputError, match=r"no topic '/nope' in the bag; topics: .*/plan \(nav_msgs/msg/Path\)"
    ):
        read_path_from_bag(tmp_path / "b", "/nope")
    with pytest.raises(InputError, match=r"'/chatter' is a std_msgs/msg/String, not one of"):
        read_path_from_bag(tmp_path / "b", "/chatter")
    only_chatter = tmp_path / "c"
    with Writer(only_chatter, version=8) as writer:
        conn = writer.add_connection("/chatter", "std_msgs/msg/String", typestore=STORE)
        writer.write(conn, 1, STORE.serialize_cdr(T["std_msgs/msg/String"](data="x"), "std_msgs/msg/String"))
    with pytest.raises(InputError, match="no nav_msgs/msg/Path or geometry_msgs/msg/PoseStamped topic"):
        load_trajectory(only_chatter)
    with pytest.raises(InputError, match="not a ROS 2 bag"):
        read_path_from_bag(tmp_path)
    with pytest.raises(InputError, match="is not a ROS 2 bag"):
        load_trajectory(tmp_path / "x.csv", topic="/plan")


def test_several_path_topics_need_a_choice(panda: Robot, tmp_path: Path) -> None:
    folder = tmp_path / "b"
    with Writer(folder, version=8) as writer:
        for topic in ("/a", "/b"):
            conn = writer.add_connection(topic, "geometry_msgs/msg/PoseStamped", typestore=STORE)
            for i in range(3):
                msg = pose(np.array([0.4, 0.1 * i, 0.3]), float(i))
                writer.write(conn, i + 1, STORE.serialize_cdr(msg, "geometry_msgs/msg/PoseStamped"))
    with pytest.raises(InputError, match=r"several path topics \(/a, /b\); choose one with --topic"):
        read_path_from_bag(folder)
    assert len(read_path_from_bag(folder, "/b").trajectory) == 3


def test_a_broken_bag_is_one_sentence(tmp_path: Path) -> None:
    folder = tmp_path / "b"
    folder.mkdir()
    (folder / "metadata.yaml").write_text("not: [a bag")
    with pytest.raises(InputError, match="cannot be read as a ROS 2 bag"):
        read_path_from_bag(folder)


def test_write_bag_refuses_an_existing_folder(panda: Robot, tmp_path: Path) -> None:
    plan = plan_path(panda, arc(5))
    with pytest.raises(InputError, match="already exists"):
        write_bag(tmp_path, plan)
    with pytest.raises(InputError, match="unknown bag storage"):
        write_bag(tmp_path / "new", plan, storage="zip")
