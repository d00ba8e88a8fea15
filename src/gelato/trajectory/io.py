"""Trajectory files: wherever a path is read (``gelato.load_trajectory``, ``gelato reshape --trajectory``,
``gelato robot``), one of

- a sample JSON's ``trajectory`` rows ``[x, y, z, v]``, or a bare JSON list of them;
- a JointTrajectory JSON (JOINTS.json as ``gelato robot`` writes it: ``joint_names``, ``points`` with
  ``positions`` and ``time_from_start``), with a robot (:mod:`gelato.trajectory.joints`);
- a CSV whose header names ``x,y,z,v``, or ``t,x,y,z`` (seconds, metres; ``v`` optional: without it
  the speeds come from the stamps, :mod:`gelato.trajectory.stamps`); columns in any order, others ignored;
- a ROS 2 bag folder holding ``nav_msgs/msg/Path``, ``geometry_msgs/msg/PoseStamped``,
  ``sensor_msgs/msg/JointState`` or ``trajectory_msgs/msg/JointTrajectory`` (:mod:`gelato.trajectory.bags`).

Joint input becomes the robot's TCP path by forward kinematics, with the demonstrated orientations and
the joints themselves kept (:class:`Recording`), so that the reshaped path can be run from them again.
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato._jsonio import read_json, write_json
from gelato.errors import GelatoError, InputError
from gelato.trajectory.bags import (
    BAG_JOINT_TYPES,
    BAG_PATH_TYPES,
    UNTIMED_SPEED_MPS,
    BagPath,
    is_bag,
    read_path_from_bag,
)
from gelato.trajectory.joints import (
    NEEDS_A_ROBOT,
    JointPath,
    is_joint_trajectory,
    joint_path_from_dict,
    tcp_path_from_joints,
)
from gelato.trajectory.model import Trajectory
from gelato.trajectory.stamps import check_stamps, speeds_from_stamps

__all__ = [
    "BAG_JOINT_TYPES",
    "BAG_PATH_TYPES",
    "CSV_HEADER",
    "CSV_TIMED_HEADER",
    "UNTIMED_SPEED_MPS",
    "BagPath",
    "Recording",
    "is_bag",
    "load_trajectory",
    "read_path_from_bag",
    "read_recording",
    "resolve_robot",
    "save_trajectory_csv",
    "save_trajectory_json",
    "trajectory_from_data",
]

CSV_HEADER = ("x", "y", "z", "v")

#: the header :func:`save_trajectory_csv` writes with ``with_time=True``.
CSV_TIMED_HEADER = ("t", "x", "y", "z", "v")


def trajectory_from_data(data: Any, source: str = "trajectory") -> Trajectory:
    """A trajectory from parsed JSON: a sample with a ``trajectory`` key or a list of rows."""
    rows = data.get("trajectory") if isinstance(data, Mapping) else data
    if rows is None:
        raise InputError(
            f"{source}: no 'trajectory' list of [x, y, z, v] rows (a scene-only sample takes its path from "
            "--trajectory FILE)"
        )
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


def _csv_columns(header: list[str], path: Path) -> dict[str, int]:
    """Column of each of ``t, x, y, z, v`` the header names; x, y, z and one of t, v are required."""
    columns: dict[str, int] = {n: header.index(n) for n in ("t", "x", "y", "z", "v") if n in header}
    if not {"x", "y", "z"} <= columns.keys() or not {"t", "v"} & columns.keys():
        raise InputError(
            f"{path}: the CSV header must start with x,y,z,v or name t,x,y,z (seconds, metres; v optional), "
            f"got {','.join(header)}"
        )
    return columns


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
        raise InputError(f"{path}: empty CSV; expected a header x,y,z,v or t,x,y,z") from None
    columns = _csv_columns(header, path)
    names = ",".join(columns)
    need = max(columns.values()) + 1
    rows = []
    for line_no, row in enumerate(reader, start=2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) < need:
            raise InputError(f"{path}: line {line_no} has {len(row)} values; expected {names}")
        try:
            rows.append([float(row[columns[name]]) for name in columns])
        except ValueError:
            raise InputError(
                f"{path}: line {line_no} is not {len(columns)} numbers: {','.join(row)}"
            ) from None
    table = np.asarray(rows, dtype=np.float64).reshape(-1, len(columns))
    column = {name: table[:, k] for k, name in enumerate(columns)}
    positions = np.column_stack([column["x"], column["y"], column["z"]])
    if "t" in column and len(table) >= 2:
        bad = ~np.isfinite(table).all(axis=1)
        if bad.any():
            raise InputError(f"{path}: line {int(np.argmax(bad)) + 2} has a NaN or infinite value")
        times = check_stamps(column["t"], str(path), "row")
        speeds = column["v"] if "v" in column else speeds_from_stamps(positions, times)
    else:
        speeds = column["v"] if "v" in column else np.zeros(len(table))
    try:
        return Trajectory(np.column_stack([positions, speeds]))
    except GelatoError as exc:
        raise InputError(f"{path}: {exc}") from None


def resolve_robot(robot: Any) -> Any:
    """The :class:`gelato.robot.Robot` that ``robot`` names: a Robot as it is, a model name
    (``"panda"``), a sample's ``robot`` entry, a callable without arguments that returns one of
    these, or None."""
    if callable(robot) and not hasattr(robot, "fk"):
        robot = robot()
    if robot is None or hasattr(robot, "fk"):
        return robot
    if isinstance(robot, str):
        from gelato.robot import load_robot

        return load_robot(robot)
    if isinstance(robot, Mapping):
        from gelato.robot import robot_from_entry

        return robot_from_entry(robot)
    raise InputError(f"a robot is a model name such as 'panda', a robot entry or a Robot, not {robot!r}")


@dataclass(frozen=True)
class Recording:
    """A path read from a file, with what the file said beyond ``[x, y, z, v]``.

    Attributes:
        trajectory: the waypoints, scene frame.
        orientations_xyzw: ``(N, 4)`` the TCP's orientations ``[x, y, z, w]`` the file gives (a bag's
            poses, the forward kinematics of joints), or None.
        orientations_given: the orientations are real, to be followed (False for a bag whose poses
            are all the identity, what a planner that sets none writes).
        joints: the demonstrated joints in the robot's order (joint input only), else None.
        source: the file (and topic).
    """

    trajectory: Trajectory
    orientations_xyzw: NDArray[np.float64] | None = None
    orientations_given: bool = False
    joints: JointPath | None = None
    source: str = ""


def _from_joints(joints: JointPath, robot: Any, source: str) -> Recording:
    arm = resolve_robot(robot)
    if arm is None:
        raise InputError(f"{source} holds joint positions (a JointTrajectory); {NEEDS_A_ROBOT}")
    trajectory, quaternions, ordered = tcp_path_from_joints(joints, arm, source)
    return Recording(trajectory, quaternions, True, ordered, source)


def read_recording(path: str | os.PathLike[str], topic: str | None = None, robot: Any = None) -> Recording:
    """Read a path from any file format gelato accepts (see the module's docstring).

    Args:
        path: the file, or the bag folder.
        topic: a bag's topic (default: its only path topic, else its only joint topic).
        robot: for joint input, the robot whose forward kinematics gives the TCP path (anything
            :func:`resolve_robot` takes; a callable is called only when the file holds joints).

    Raises:
        InputError: the file cannot be read, or holds no valid path; joint input without a robot or
            with other joints; time stamps that go backwards or leave a gap; NaN values.
    """
    p = Path(path)
    if is_bag(p):
        bag = read_path_from_bag(p, topic, lambda: resolve_robot(robot))
        identity = bool(np.allclose(np.abs(bag.orientations_xyzw), [0.0, 0.0, 0.0, 1.0]))
        source = f"{p} topic {bag.topic}"
        return Recording(bag.trajectory, bag.orientations_xyzw, not identity, bag.joints, source)
    if topic is not None:
        raise InputError(f"{p}: a topic is given but {p} is not a ROS 2 bag (a folder with metadata.yaml)")
    if p.is_dir():
        raise InputError(f"{p}: a folder without metadata.yaml is no ROS 2 bag")
    if p.suffix.lower() == ".csv":
        return Recording(_read_csv(p), source=str(p))
    data = read_json(p)
    inline = data.get("trajectory") if isinstance(data, Mapping) else None
    for candidate in (data, inline):
        if is_joint_trajectory(candidate):
            return _from_joints(joint_path_from_dict(candidate, str(p)), robot, str(p))
    return Recording(trajectory_from_data(data, source=str(p)), source=str(p))


def load_trajectory(path: str | os.PathLike[str], topic: str | None = None, robot: Any = None) -> Trajectory:
    """Read a trajectory from a sample/trajectory JSON file, a JointTrajectory JSON (with ``robot``), a
    CSV file (``x,y,z,v`` or ``t,x,y,z``), or a ROS 2 bag folder (``topic`` chooses its topic; see
    :func:`read_recording`)."""
    return read_recording(path, topic, robot).trajectory


def save_trajectory_csv(
    trajectory: Trajectory, path: str | os.PathLike[str], *, with_time: bool = False
) -> None:
    """Write ``x,y,z,v`` rows, or with ``with_time`` ``t,x,y,z,v`` (``t`` from
    :meth:`Trajectory.timestamps`, seconds)."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    rows = trajectory.waypoints
    if with_time:
        rows = np.column_stack([trajectory.timestamps(), rows])
    with p.open("w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(CSV_TIMED_HEADER if with_time else CSV_HEADER)
        writer.writerows(rows.tolist())


def save_trajectory_json(trajectory: Trajectory, path: str | os.PathLike[str]) -> None:
    write_json(path, {"trajectory": trajectory.to_list()})
