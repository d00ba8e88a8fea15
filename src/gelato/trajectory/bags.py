"""Paths from ROS 2 bags (a folder with ``metadata.yaml``), read with the optional ``rosbags`` package.

Four message types give a path:

=================================== =======================================================================
``nav_msgs/msg/Path``               the last message is the path, its poses in order (the TCP)
``geometry_msgs/msg/PoseStamped``   one waypoint per message (the TCP)
``sensor_msgs/msg/JointState``      one sample per message: joint positions, matched by name; messages
                                    that hold none of the robot's joints (a gripper's own) are skipped
``trajectory_msgs/msg/JointTrajectory`` the last message is the path: its points' positions and
                                    ``time_from_start``
=================================== =======================================================================

Joint topics need a robot: the path is its TCP by forward kinematics, with the demonstrated
orientations (:func:`gelato.trajectory.joints.tcp_path_from_joints`). Without ``topic``, the bag's only
Path or PoseStamped topic is read; a bag without one, its only joint topic.

Stamps are the messages' header stamps (a JointTrajectory's ``time_from_start``); for PoseStamped and
JointState topics whose header stamps are all equal (drivers that leave them zero), the times the bag
recorded. Speeds come from them (:mod:`gelato.trajectory.stamps`); a Path whose stamps are all equal
(planners often leave them zero) has no timing and gets :data:`UNTIMED_SPEED_MPS` with a warning.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from gelato.errors import GelatoError, InputError
from gelato.trajectory.joints import NEEDS_A_ROBOT, JointPath, joint_path_from_dict, tcp_path_from_joints
from gelato.trajectory.model import Trajectory
from gelato.trajectory.stamps import check_stamps, speeds_from_stamps

__all__ = [
    "BAG_JOINT_TYPES",
    "BAG_PATH_TYPES",
    "UNTIMED_SPEED_MPS",
    "BagPath",
    "is_bag",
    "read_path_from_bag",
]

#: message types of a TCP path topic.
BAG_PATH_TYPES = ("nav_msgs/msg/Path", "geometry_msgs/msg/PoseStamped")

#: message types of a joint-space topic (read with a robot).
BAG_JOINT_TYPES = ("sensor_msgs/msg/JointState", "trajectory_msgs/msg/JointTrajectory")

#: speed given to every waypoint of a bag path whose time stamps do not increase, m/s.
UNTIMED_SPEED_MPS = 0.1


@dataclass(frozen=True)
class BagPath:
    """A path read from a ROS 2 bag.

    Attributes:
        trajectory: the waypoints ``[x, y, z, v]`` in the messages' frame (joint topics: the scene frame).
        orientations_xyzw: ``(N, 4)`` the poses' orientations ``[x, y, z, w]`` (joint topics: the TCP's).
        topic, msgtype: where it came from.
        frame_id: the frame the poses are given in (their header's; empty for joint topics).
        timed: the speeds come from time stamps (else :data:`UNTIMED_SPEED_MPS`).
        joints: a joint topic's samples, in the robot's joint order (None for a TCP topic).
    """

    trajectory: Trajectory
    orientations_xyzw: np.ndarray
    topic: str
    msgtype: str
    frame_id: str
    timed: bool
    joints: JointPath | None = None


def is_bag(path: str | os.PathLike[str]) -> bool:
    """A ROS 2 bag: a folder that holds ``metadata.yaml``."""
    p = Path(path)
    return p.is_dir() and (p / "metadata.yaml").is_file()


def _ns(stamp: Any) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def _seconds(stamps_ns: Sequence[int]) -> np.ndarray:
    """Seconds from the first stamp (integer nanoseconds first: epoch stamps keep their precision)."""
    ns = np.asarray(stamps_ns, dtype=np.int64)
    return (ns - ns[0]).astype(np.float64) * 1e-9 if len(ns) else np.zeros(0)


def _pick_topic(connections: list[Any], topic: str | None, source: str) -> list[Any]:
    listing = ", ".join(f"{c.topic} ({c.msgtype})" for c in connections) or "(none)"
    known = BAG_PATH_TYPES + BAG_JOINT_TYPES
    if topic is not None:
        chosen = [c for c in connections if c.topic == topic]
        if not chosen:
            raise InputError(f"{source}: no topic {topic!r} in the bag; topics: {listing}")
        if chosen[0].msgtype not in known:
            raise InputError(
                f"{source}: topic {topic!r} is a {chosen[0].msgtype}, not one of {', '.join(known)}"
            )
        return chosen
    for types, what in ((BAG_PATH_TYPES, "path"), (BAG_JOINT_TYPES, "joint")):
        names = sorted({c.topic for c in connections if c.msgtype in types})
        if len(names) > 1:
            raise InputError(f"{source}: several {what} topics ({', '.join(names)}); choose one with --topic")
        if names:
            return [c for c in connections if c.topic == names[0]]
    raise InputError(
        f"{source}: no {' or '.join(BAG_PATH_TYPES)} topic, nor a {' or '.join(BAG_JOINT_TYPES)} one, "
        f"in the bag; topics: {listing}"
    )


def _messages(p: Path, topic: str | None, source: str) -> tuple[str, str, list[tuple[int, Any]]]:
    """``(topic, message type, [(recorded time ns, message)])`` of the path topic."""
    try:
        from rosbags.highlevel import AnyReader
        from rosbags.typesys import Stores, get_typestore
    except ImportError:
        raise InputError(
            f"{source}: reading a ROS 2 bag needs the package 'rosbags', which is not installed: "
            "install gelato[robot]"
        ) from None
    try:
        with AnyReader([p], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as reader:
            conns = _pick_topic(list(reader.connections), topic, source)
            messages = [
                (t_ns, reader.deserialize(raw, conn.msgtype)) for conn, t_ns, raw in reader.messages(conns)
            ]
    except InputError:
        raise
    except Exception as exc:  # rosbags raises its own errors for a broken metadata.yaml or storage file
        raise InputError(f"{source}: cannot be read as a ROS 2 bag ({exc})") from None
    return conns[0].topic, conns[0].msgtype, messages


def _joint_states(messages: list[tuple[int, Any]], names: Sequence[str], where: str) -> JointPath:
    """The samples of a ``sensor_msgs/msg/JointState`` topic, in the order of ``names``."""
    rows, header_ns, recorded_ns = [], [], []
    seen: list[str] = []
    for k, (t_ns, msg) in enumerate(messages):
        given = [str(n) for n in msg.name]
        seen = seen or given
        present = [n for n in names if n in given]
        if not present:
            continue  # another publisher's joints on the same topic (a gripper's)
        if len(present) < len(names):
            missing = ", ".join(n for n in names if n not in given)
            raise InputError(
                f"{where}: the joint names of message {k} ({', '.join(given)}) do not match the robot's "
                f"({', '.join(names)}): {missing} missing"
            )
        position = np.asarray(msg.position, dtype=np.float64)
        if len(position) != len(given):
            raise InputError(
                f"{where}: message {k} has {len(position)} positions for {len(given)} joint names"
            )
        row = position[[given.index(n) for n in names]]
        if not np.all(np.isfinite(row)):
            raise InputError(f"{where}: message {k} has a NaN or infinite joint position")
        rows.append(row)
        header_ns.append(_ns(msg.header.stamp))
        recorded_ns.append(int(t_ns))
    if not rows:
        raise InputError(
            f"{where}: the joint names ({', '.join(seen) or 'none'}) do not match the robot's "
            f"({', '.join(names)})"
        )
    stamps = header_ns if len(set(header_ns)) > 1 else recorded_ns
    return JointPath(tuple(names), np.asarray(rows), check_stamps(_seconds(stamps), where, "message"))


def _joint_trajectory(messages: list[tuple[int, Any]], where: str) -> JointPath:
    """The last ``trajectory_msgs/msg/JointTrajectory`` message as a :class:`JointPath`."""
    if not messages:
        raise InputError(f"{where}: no message")
    msg = messages[-1][1]
    data = {
        "joint_names": [str(n) for n in msg.joint_names],
        "points": [
            {
                "positions": np.asarray(pt.positions, dtype=np.float64).tolist(),
                "time_from_start": {
                    "sec": int(pt.time_from_start.sec),
                    "nanosec": int(pt.time_from_start.nanosec),
                },
            }
            for pt in msg.points
        ],
    }
    return joint_path_from_dict(data, where)


def read_path_from_bag(path: str | os.PathLike[str], topic: str | None = None, robot: Any = None) -> BagPath:
    """Read a path from a ROS 2 bag folder.

    Args:
        path: the bag folder (with ``metadata.yaml``).
        topic: the topic to read; by default the bag's only Path or PoseStamped topic, else its only
            JointState or JointTrajectory topic.
        robot: for a joint topic, the :class:`gelato.robot.Robot` whose forward kinematics gives the
            TCP path, or a callable without arguments that returns it (called only for a joint topic).

    Raises:
        InputError: not a bag, an unreadable bag, no such topic (the message lists the bag's topics),
            a topic of another type, several candidates without ``topic``, fewer than two poses, a joint
            topic without a robot or with other joints, stamps that go backwards or leave a gap, a NaN.
    """
    p = Path(path)
    source = str(p)
    if not is_bag(p):
        raise InputError(f"{source}: not a ROS 2 bag (a folder with metadata.yaml)")
    chosen, msgtype, messages = _messages(p, topic, source)
    where = f"{source} topic {chosen}"
    if msgtype in BAG_JOINT_TYPES:
        arm = robot() if callable(robot) else robot
        if arm is None:
            raise InputError(f"{where} holds joint positions ({msgtype}); {NEEDS_A_ROBOT}")
        if msgtype == "sensor_msgs/msg/JointState":
            joints = _joint_states(messages, arm.joint_names, where)
        else:
            joints = _joint_trajectory(messages, where)
        trajectory, quaternions, ordered = tcp_path_from_joints(joints, arm, where)
        return BagPath(trajectory, quaternions, chosen, msgtype, "", True, ordered)
    if msgtype == "nav_msgs/msg/Path":
        if not messages:
            raise InputError(f"{where}: no message")
        msg = messages[-1][1]
        stamped = [(ps.pose, _ns(ps.header.stamp)) for ps in msg.poses]
        frame = msg.header.frame_id
    else:
        stamped = [(m.pose, _ns(m.header.stamp)) for _, m in messages]
        frame = messages[0][1].header.frame_id if messages else ""
    if len(stamped) < 2:
        raise InputError(f"{source}: topic {chosen!r} holds {len(stamped)} pose(s); a path needs at least 2")
    positions = np.asarray([[s.position.x, s.position.y, s.position.z] for s, _ in stamped], dtype=np.float64)
    quats = np.asarray(
        [[s.orientation.x, s.orientation.y, s.orientation.z, s.orientation.w] for s, _ in stamped],
        dtype=np.float64,
    )
    if not np.all(np.isfinite(positions)):
        raise InputError(
            f"{where}: pose {int(np.argmax(~np.isfinite(positions).all(axis=1)))} is NaN or infinite"
        )
    stamps = [t for _, t in stamped]
    if msgtype != "nav_msgs/msg/Path" and len(set(stamps)) == 1:
        stamps = [int(t_ns) for t_ns, _ in messages]
    timed = len(set(stamps)) > 1
    if timed:
        speeds = speeds_from_stamps(positions, check_stamps(_seconds(stamps), where, "pose"))
    else:
        warnings.warn(
            f"{source}: the poses of {chosen!r} carry no increasing time stamps; "
            f"every waypoint gets {UNTIMED_SPEED_MPS} m/s",
            stacklevel=2,
        )
        speeds = np.full(len(positions), UNTIMED_SPEED_MPS)
    try:
        trajectory = Trajectory(np.column_stack([positions, speeds]))
    except GelatoError as exc:
        raise InputError(f"{source}: {exc}") from None
    return BagPath(trajectory, quats, chosen, msgtype, frame, timed)
