"""Joint-space recordings: joint positions over time, and the TCP path they drive.

A :class:`JointPath` is what a kinesthetic demonstration, a ``/joint_states`` log or a JOINTS.json
holds: joint names, one configuration per sample (radians) and one time stamp per sample (seconds).
With a robot (:class:`gelato.robot.Robot`) it becomes a TCP path: positions and orientations by the
robot's own forward kinematics (scene frame, the robot's base placed by its entry), speeds from the
stamps (:func:`gelato.trajectory.stamps.speeds_from_stamps`).

Its dict form is the JointTrajectory layout of JOINTS.json (``shared/contracts.md``)::

    {"joint_names": ["panda_joint1", ...],
     "points": [{"positions": [7 rad], "time_from_start": {"sec": 0, "nanosec": 0}}, ...]}

Joint names are matched by name: every joint of the robot must be there, in any order; joints the
robot's model does not move (the Panda's fingers, locked open) are ignored.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.errors import GelatoError, InputError
from gelato.trajectory.model import MIN_WAYPOINTS, Trajectory
from gelato.trajectory.stamps import check_stamps, speeds_from_stamps

__all__ = [
    "LIMIT_SLACK_RAD",
    "NEEDS_A_ROBOT",
    "JointPath",
    "is_joint_trajectory",
    "joint_path_from_dict",
    "tcp_path_from_joints",
]

#: how far a recorded joint may lie outside its position limits before the file is refused, radians
#: (encoders read a little past the limits; degrees or another robot read far past them).
LIMIT_SLACK_RAD = 0.1

#: the end of the sentence that refuses joint positions without a robot.
NEEDS_A_ROBOT = "forward kinematics needs a robot: name it with --robot panda or a robot entry in the sample"


@dataclass(frozen=True)
class JointPath:
    """Joint positions over time.

    Attributes:
        joint_names: ``(J,)`` the joints, in the order of the columns.
        positions_rad: ``(N, J)`` one configuration per sample, radians (read-only).
        times_s: ``(N,)`` seconds from the first sample (read-only).
    """

    joint_names: tuple[str, ...]
    positions_rad: NDArray[np.float64] = field(repr=False)
    times_s: NDArray[np.float64] = field(repr=False)

    def __post_init__(self) -> None:
        q = np.array(self.positions_rad, dtype=np.float64)
        t = np.array(self.times_s, dtype=np.float64).reshape(-1)
        if q.ndim != 2 or q.shape[1] != len(self.joint_names) or len(t) != len(q):
            raise InputError(
                f"joint positions must be (N, {len(self.joint_names)}) with one time stamp each, got "
                f"{q.shape} and {t.shape}"
            )
        if len(t):
            t = t - t[0]  # seconds from the first sample, as ``time_from_start``
        q.setflags(write=False)
        t.setflags(write=False)
        object.__setattr__(self, "joint_names", tuple(self.joint_names))
        object.__setattr__(self, "positions_rad", q)
        object.__setattr__(self, "times_s", t)

    def __len__(self) -> int:
        return len(self.times_s)

    def for_robot(self, joint_names: Sequence[str], source: str) -> JointPath:
        """The same path with the columns of ``joint_names`` in that order (the robot's).

        Raises:
            InputError: a joint of the robot that the recording does not have (the message lists both).
        """
        names = tuple(joint_names)
        if names == self.joint_names:
            return self
        missing = [n for n in names if n not in self.joint_names]
        if missing:
            raise InputError(
                f"{source}: the joint names ({', '.join(self.joint_names) or 'none'}) do not match the "
                f"robot's ({', '.join(names)}): {', '.join(missing)} missing"
            )
        columns = [self.joint_names.index(n) for n in names]
        return JointPath(names, self.positions_rad[:, columns], self.times_s)

    def to_dict(self) -> dict[str, Any]:
        """The JointTrajectory layout of JOINTS.json (``joint_names``, ``points`` with ``positions`` and
        ``time_from_start``)."""
        total_ns = np.round(self.times_s * 1e9).astype(np.int64)
        return {
            "joint_names": list(self.joint_names),
            "points": [
                {
                    "positions": q.tolist(),
                    "time_from_start": {"sec": int(ns // 1_000_000_000), "nanosec": int(ns % 1_000_000_000)},
                }
                for q, ns in zip(self.positions_rad, total_ns, strict=True)
            ],
        }


def is_joint_trajectory(data: Any) -> bool:
    """A JSON object in the JointTrajectory layout (``joint_names`` and ``points``)."""
    return isinstance(data, Mapping) and "joint_names" in data and "points" in data


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _seconds(value: Any, source: str, i: int) -> float:
    """``time_from_start`` as seconds: ``{"sec", "nanosec"}`` (builtin_interfaces/Duration) or a number."""
    if _number(value):
        return float(value)
    if isinstance(value, Mapping) and _number(value.get("sec")) and _number(value.get("nanosec", 0)):
        return float(value["sec"]) + 1e-9 * float(value.get("nanosec", 0))
    raise InputError(f'{source}: point {i} needs a time_from_start {{"sec": s, "nanosec": ns}} (or seconds)')


def joint_path_from_dict(data: Any, source: str = "joint trajectory") -> JointPath:
    """A :class:`JointPath` from the JointTrajectory layout (JOINTS.json as ``gelato robot`` writes it).

    Velocities, accelerations, efforts, a ``header`` and a ``report`` may be there and are not used.

    Raises:
        InputError: no list of joint names, no points, a point without ``positions`` of one number per
            joint or without ``time_from_start``, a NaN, fewer than 2 points, or bad stamps
            (:func:`~gelato.trajectory.stamps.check_stamps`).
    """
    if not is_joint_trajectory(data):
        raise InputError(f"{source}: a joint trajectory needs 'joint_names' and 'points'")
    names = data["joint_names"]
    if not isinstance(names, list) or not names or not all(isinstance(n, str) for n in names):
        raise InputError(f"{source}: 'joint_names' must be a non-empty list of strings")
    if len(set(names)) != len(names):
        raise InputError(f"{source}: 'joint_names' names a joint twice ({', '.join(names)})")
    points = data["points"]
    if not isinstance(points, list):
        raise InputError(f"{source}: 'points' must be a list of {{positions, time_from_start}} objects")
    if len(points) < MIN_WAYPOINTS:
        raise InputError(f"{source}: {len(points)} point(s); a path needs at least {MIN_WAYPOINTS}")
    rows, times = [], []
    for i, point in enumerate(points):
        positions = point.get("positions") if isinstance(point, Mapping) else None
        if (
            not isinstance(positions, list)
            or len(positions) != len(names)
            or not all(map(_number, positions))
        ):
            raise InputError(
                f"{source}: point {i} needs 'positions', one number per joint ({len(names)} joints)"
            )
        rows.append(positions)
        times.append(_seconds(point.get("time_from_start"), source, i))
    q = np.asarray(rows, dtype=np.float64)
    bad = ~np.isfinite(q).all(axis=1)
    if bad.any():
        raise InputError(f"{source}: point {int(np.argmax(bad))} has a NaN or infinite joint position")
    return JointPath(tuple(names), q, check_stamps(times, source, "point"))


def _check_limits(joints: JointPath, robot: Any, source: str) -> None:
    lower = np.asarray(robot.limits.lower_rad) - LIMIT_SLACK_RAD
    upper = np.asarray(robot.limits.upper_rad) + LIMIT_SLACK_RAD
    q = joints.positions_rad
    outside = (q < lower) | (q > upper)
    if outside.any():
        i, j = (int(a) for a in np.argwhere(outside)[0])
        raise InputError(
            f"{source}: sample {i} has {joints.joint_names[j]} at {q[i, j]:.4g} rad, outside its limits "
            f"[{robot.limits.lower_rad[j]:.4g}, {robot.limits.upper_rad[j]:.4g}] rad of the "
            f"{robot.name}; joint positions are radians"
        )


def tcp_path_from_joints(
    joints: JointPath, robot: Any, source: str
) -> tuple[Trajectory, NDArray[np.float64], JointPath]:
    """The TCP path a joint recording drives on ``robot``.

    Args:
        joints: the recording (any joint order).
        robot: a :class:`gelato.robot.Robot` (its base places the path in the scene frame).
        source: the file, for messages.

    Returns:
        ``(trajectory, orientations_xyzw (N, 4), joints in the robot's order)``: the TCP positions by
        the robot's forward kinematics with speeds from the stamps, and the TCP orientations
        ``[x, y, z, w]`` (``w >= 0``), both in the scene frame.

    Raises:
        InputError: joint names that do not match the robot, positions outside its limits by more
            than :data:`LIMIT_SLACK_RAD`.
    """
    from scipy.spatial.transform import Rotation

    ordered = joints.for_robot(robot.joint_names, source)
    _check_limits(ordered, robot, source)
    positions, rotations = robot.fk(ordered.positions_rad)
    quaternions = Rotation.from_matrix(rotations).as_quat()
    quaternions *= np.where(quaternions[:, 3:] < 0.0, -1.0, 1.0)
    speeds = speeds_from_stamps(positions, ordered.times_s)
    try:
        trajectory = Trajectory(np.column_stack([positions, speeds]))
    except GelatoError as exc:
        raise InputError(f"{source}: {exc}") from None
    quaternions.setflags(write=False)
    return trajectory, quaternions, ordered
