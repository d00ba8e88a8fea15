"""Trajectory files: a sample JSON's ``trajectory`` rows, a bare JSON list of rows, a CSV ``x,y,z,v``,
or a ROS 2 bag (a folder with ``metadata.yaml``) holding a ``nav_msgs/msg/Path`` or a
``geometry_msgs/msg/PoseStamped`` topic.

Bags are read with the optional ``rosbags`` package (``pip install gelato[robot]``). A Path topic's
last message is the path (its poses in order); a PoseStamped topic is one waypoint per message. The
speeds come from the time stamps (the poses' header stamps; for a PoseStamped topic whose header stamps
do not increase, the times the bag recorded): segment ``k`` moves at ``L_k / Δt_k`` and a waypoint's
speed is the mean of its two segments'. A path whose stamps do not increase (common for planners'
``nav_msgs/Path``) has no timing: it gets :data:`UNTIMED_SPEED_MPS` with a warning.
"""

from __future__ import annotations

import csv
import io
import os
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from gelato._jsonio import read_json, write_json
from gelato.errors import GelatoError, InputError
from gelato.trajectory.model import Trajectory

__all__ = [
    "BAG_PATH_TYPES",
    "CSV_HEADER",
    "UNTIMED_SPEED_MPS",
    "BagPath",
    "is_bag",
    "load_trajectory",
    "read_path_from_bag",
    "save_trajectory_csv",
    "trajectory_from_data",
]

CSV_HEADER = ("x", "y", "z", "v")

#: message types a bag's path topic may have.
BAG_PATH_TYPES = ("nav_msgs/msg/Path", "geometry_msgs/msg/PoseStamped")

#: speed given to every waypoint of a bag path whose time stamps do not increase, m/s.
UNTIMED_SPEED_MPS = 0.1


def trajectory_from_data(data: Any, source: str = "trajectory") -> Trajectory:
    """A trajectory from parsed JSON: a sample with a ``trajectory`` key or a list of rows."""
    rows = data.get("trajectory") if isinstance(data, Mapping) else data
    if rows is None:
        raise InputError(f"{source}: no 'trajectory' list of [x, y, z, v] rows")
    if not isinstance(rows, list) or not all(
        isinstance(r, list) and all(isinstance(v, int | float) and not isinstance(v, bool) for v in r)
        for r in rows
    ):
        raise InputError(f"{source}: 'trajectory' must be a list of [x, y, z, v] rows of numbers")
    try:
        return Trajectory(np.asarray(rows, dtype=np.float64) if rows else np.zeros((0, 4)))
    except GelatoError as exc:
        raise InputError(f"{source}: {exc}") from None
    except ValueError:
        raise InputError(f"{source}: every trajectory row must have 4 numbers [x, y, z, v]") from None


def _read_csv(path: Path) -> Trajectory:
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot be read ({exc})") from None
    reader = csv.reader(io.StringIO(text))
    try:
        header = [h.strip().lower() for h in next(reader)]
    except StopIteration:
        raise InputError(f"{path}: empty CSV; expected a header x,y,z,v") from None
    if tuple(header[:4]) != CSV_HEADER:
        raise InputError(f"{path}: the CSV header must start with x,y,z,v, got {','.join(header)}")
    rows = []
    for line_no, row in enumerate(reader, start=2):
        if not row or all(not c.strip() for c in row):
            continue
        try:
            rows.append([float(c) for c in row[:4]])
        except ValueError:
            raise InputError(f"{path}: line {line_no} is not four numbers: {','.join(row)}") from None
        if len(row) < 4:
            raise InputError(f"{path}: line {line_no} has {len(row)} values; expected x,y,z,v")
    try:
        return Trajectory(np.asarray(rows, dtype=np.float64) if rows else np.zeros((0, 4)))
    except GelatoError as exc:
        raise InputError(f"{path}: {exc}") from None


@dataclass(frozen=True)
class BagPath:
    """A path read from a ROS 2 bag.

    Attributes:
        trajectory: the waypoints ``[x, y, z, v]`` in the messages' frame.
        orientations_xyzw: ``(N, 4)`` the poses' orientations ``[x, y, z, w]``.
        topic, msgtype: where it came from.
        frame_id: the frame the poses are given in (their header's).
        timed: the speeds come from time stamps (else :data:`UNTIMED_SPEED_MPS`).
    """

    trajectory: Trajectory
    orientations_xyzw: np.ndarray
    topic: str
    msgtype: str
    frame_id: str
    timed: bool


def is_bag(path: str | os.PathLike[str]) -> bool:
    """A ROS 2 bag: a folder that holds ``metadata.yaml``."""
    p = Path(path)
    return p.is_dir() and (p / "metadata.yaml").is_file()


def _speeds_from_times(positions: np.ndarray, times_s: np.ndarray) -> np.ndarray:
    segment = np.linalg.norm(np.diff(positions, axis=0), axis=1) / np.diff(times_s)
    return np.concatenate([segment[:1], 0.5 * (segment[:-1] + segment[1:]), segment[-1:]])


def _stamp_s(header: Any) -> float:
    return float(header.stamp.sec) + 1e-9 * float(header.stamp.nanosec)


def _pick_topic(connections: list[Any], topic: str | None, source: str) -> Any:
    listing = ", ".join(f"{c.topic} ({c.msgtype})" for c in connections) or "(none)"
    if topic is not None:
        chosen = [c for c in connections if c.topic == topic]
        if not chosen:
            raise InputError(f"{source}: no topic {topic!r} in the bag; topics: {listing}")
        if chosen[0].msgtype not in BAG_PATH_TYPES:
            raise InputError(
                f"{source}: topic {topic!r} is a {chosen[0].msgtype}, not one of {', '.join(BAG_PATH_TYPES)}"
            )
        return chosen
    paths = [c for c in connections if c.msgtype in BAG_PATH_TYPES]
    names = sorted({c.topic for c in paths})
    if not names:
        raise InputError(f"{source}: no {' or '.join(BAG_PATH_TYPES)} topic in the bag; topics: {listing}")
    if len(names) > 1:
        raise InputError(f"{source}: several path topics ({', '.join(names)}); choose one with --topic")
    return [c for c in paths if c.topic == names[0]]


def read_path_from_bag(path: str | os.PathLike[str], topic: str | None = None) -> BagPath:
    """Read a path from a ROS 2 bag folder.

    Args:
        path: the bag folder (with ``metadata.yaml``).
        topic: the topic to read; by default the bag's only ``nav_msgs/msg/Path`` or
            ``geometry_msgs/msg/PoseStamped`` topic.

    Raises:
        InputError: not a bag, an unreadable bag, no such topic (the message lists the bag's topics),
            a topic of another type, several candidates without ``topic``, fewer than two poses.
    """
    p = Path(path)
    source = str(p)
    if not is_bag(p):
        raise InputError(f"{source}: not a ROS 2 bag (a folder with metadata.yaml)")
    try:
        from rosbags.highlevel import AnyReader
        from rosbags.typesys import Stores, get_typestore
    except ImportError:
        raise InputError(
            f"{source}: reading a ROS 2 bag needs the package 'rosbags', which is not installed: "
            "install gelato[robot]"
        ) from None
    rows: list[list[float]] = []
    quats: list[list[float]] = []
    times: list[float] = []
    recorded: list[float] = []
    try:
        with AnyReader([p], default_typestore=get_typestore(Stores.ROS2_HUMBLE)) as reader:
            conns = _pick_topic(list(reader.connections), topic, source)
            msgtype = conns[0].msgtype
            chosen = conns[0].topic
            messages: list[tuple[int, Any]] = [
                (t_ns, reader.deserialize(raw, conn.msgtype)) for conn, t_ns, raw in reader.messages(conns)
            ]
    except InputError:
        raise
    except Exception as exc:  # rosbags raises its own errors for a broken metadata.yaml or storage file
        raise InputError(f"{source}: cannot be read as a ROS 2 bag ({exc})") from None
    if msgtype == "nav_msgs/msg/Path":
        if not messages:
            raise InputError(f"{source}: topic {chosen!r} has no message")
        msg = messages[-1][1]
        stamped = [(ps.pose, _stamp_s(ps.header)) for ps in msg.poses]
        frame = msg.header.frame_id
    else:
        stamped = [(m.pose, _stamp_s(m.header)) for _, m in messages]
        recorded = [1e-9 * t_ns for t_ns, _ in messages]
        frame = messages[0][1].header.frame_id if messages else ""
    for pose, t in stamped:
        rows.append([pose.position.x, pose.position.y, pose.position.z])
        quats.append([pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w])
        times.append(t)
    if len(rows) < 2:
        raise InputError(f"{source}: topic {chosen!r} holds {len(rows)} pose(s); a path needs at least 2")
    positions = np.asarray(rows, dtype=np.float64)
    t_s = np.asarray(times)
    if msgtype != "nav_msgs/msg/Path" and not np.all(np.diff(t_s) > 0):
        t_s = np.asarray(recorded)
    timed = bool(np.all(np.diff(t_s) > 0))
    if timed:
        speeds = _speeds_from_times(positions, t_s)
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
    return BagPath(trajectory, np.asarray(quats, dtype=np.float64), chosen, msgtype, frame, timed)


def load_trajectory(path: str | os.PathLike[str], topic: str | None = None) -> Trajectory:
    """Read a trajectory from a sample/trajectory JSON file, a CSV file with header ``x,y,z,v``, or a ROS 2
    bag folder (``topic`` chooses its path topic; see :func:`read_path_from_bag`)."""
    p = Path(path)
    if is_bag(p):
        return read_path_from_bag(p, topic).trajectory
    if topic is not None:
        raise InputError(f"{p}: a topic is given but {p} is not a ROS 2 bag (a folder with metadata.yaml)")
    if p.suffix.lower() == ".csv":
        return _read_csv(p)
    return trajectory_from_data(read_json(p), source=str(p))


def save_trajectory_csv(trajectory: Trajectory, path: str | os.PathLike[str]) -> None:
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    with p.open("w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(CSV_HEADER)
        writer.writerows(trajectory.waypoints.tolist())


def save_trajectory_json(trajectory: Trajectory, path: str | os.PathLike[str]) -> None:
    write_json(path, {"trajectory": trajectory.to_list()})
