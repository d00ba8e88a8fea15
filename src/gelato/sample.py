"""Sample files: a scene, a trajectory and an instruction in one JSON (``shared/contracts.md``).

OVITA-format samples (``{"trajectory", "objects": [{"name", "x", "y", "z"}], "instruction",
"constraints"}``) are valid as they are; their free-text ``constraints`` is kept as ``notes``.

Two optional entries serve robot export: ``orientations_xyzw`` (one unit quaternion ``[x, y, z, w]`` per
waypoint, the tool's orientation in the scene frame; reshaping keeps them) and ``robot`` (the arm and
its base pose, see :func:`gelato.scene.robot_entry_from_dict`).

A path recorded in joint space (a JointTrajectory JSON or a ROS 2 bag of ``JointState`` /
``JointTrajectory``, given with ``--trajectory`` or as the sample's own ``trajectory``: inline in the
JointTrajectory layout, or the name of a file next to the sample) needs a robot — the sample's entry or
``--robot`` — and becomes its TCP path by forward kinematics with the demonstrated orientations; the
joints themselves are kept as ``original_joints`` (the JointTrajectory layout), which an OUT.json
carries over so that ``gelato robot OUT.json`` starts its IK from them. A sample given with
``--trajectory`` needs no path of its own.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato._jsonio import read_json
from gelato.errors import InputError
from gelato.geometry.transforms import QUATERNION_NORM_TOLERANCE
from gelato.scene import Scene, scene_from_dict
from gelato.scene.io import robot_entry_from_dict
from gelato.trajectory import Trajectory, trajectory_from_data
from gelato.trajectory.io import Recording, read_recording
from gelato.trajectory.joints import (
    NEEDS_A_ROBOT,
    JointPath,
    is_joint_trajectory,
    joint_path_from_dict,
    tcp_path_from_joints,
)

__all__ = [
    "Sample",
    "load_sample",
    "orientations_from_data",
    "original_joints_from_data",
    "robot_for",
    "sample_from_dict",
]


@dataclass(frozen=True)
class Sample:
    """One reshaping task.

    Attributes:
        scene: the objects and the direction words.
        trajectory: the initial path.
        instructions: the instruction strings: one (``instruction``) or several separate ones
            (``instructions``); empty when the file holds none.
        raw: the parsed JSON, for fields this class does not model (``id``, ``expected``, ...).
        orientations_xyzw: ``(N, 4)`` the tool's orientation at each waypoint (unit quaternions, scene
            frame, read-only), or None.
        robot: the ``robot`` entry (``model``, ``base_position``, ``base_quaternion_xyzw``), or None.
        original_joints: the demonstrated joints of a path recorded in joint space (one sample per
            waypoint of the original path, in the robot's joint order), or None.
    """

    scene: Scene
    trajectory: Trajectory
    instructions: tuple[str, ...] = ()
    raw: Mapping[str, Any] = field(default_factory=dict, repr=False)
    orientations_xyzw: NDArray[np.float64] | None = field(default=None, repr=False)
    robot: Mapping[str, Any] | None = None
    original_joints: JointPath | None = field(default=None, repr=False)

    def carried_over(self) -> dict[str, Any]:
        """The entries an OUT.json carries over from its sample: ``objects`` (so that ``gelato robot
        OUT.json`` checks the arm against the scene the path was reshaped in), ``robot``,
        ``orientations_xyzw`` and ``original_joints`` (so that it seeds the IK from them)."""
        from gelato.scene.io import scene_to_dict

        out: dict[str, Any] = {"objects": scene_to_dict(self.scene)["objects"]}
        if self.robot is not None:
            out["robot"] = dict(self.robot)
        if self.orientations_xyzw is not None:
            out["orientations_xyzw"] = self.orientations_xyzw.tolist()
        if self.original_joints is not None:
            out["original_joints"] = self.original_joints.to_dict()
        return out

    @property
    def instruction(self) -> str | list[str] | None:
        """The instruction as :func:`gelato.reshape` takes it: a string, a list of strings, or None."""
        if not self.instructions:
            return None
        if "instructions" in self.raw:
            return list(self.instructions)
        return self.instructions[0]


def orientations_from_data(data: Any, n_waypoints: int, source: str = "sample") -> NDArray[np.float64] | None:
    """The ``orientations_xyzw`` entry as ``(N, 4)`` unit quaternions, or None when there is none.

    Raises:
        InputError: not a list of ``[x, y, z, w]`` rows of numbers, not one row per waypoint, or a row
            whose norm is not 1 (within :data:`~gelato.geometry.transforms.QUATERNION_NORM_TOLERANCE`).
    """
    rows = data.get("orientations_xyzw") if isinstance(data, Mapping) else None
    if rows is None:
        return None
    if not isinstance(rows, list) or not all(
        isinstance(r, list)
        and len(r) == 4
        and all(isinstance(v, int | float) and not isinstance(v, bool) for v in r)
        for r in rows
    ):
        raise InputError(f"{source}: 'orientations_xyzw' must be a list of [x, y, z, w] rows of numbers")
    if len(rows) != n_waypoints:
        raise InputError(
            f"{source}: 'orientations_xyzw' has {len(rows)} rows for {n_waypoints} waypoints; "
            "give one [x, y, z, w] per waypoint"
        )
    q = np.asarray(rows, dtype=np.float64).reshape(-1, 4)
    if not np.all(np.isfinite(q)):
        raise InputError(f"{source}: 'orientations_xyzw' must be finite numbers")
    norms = np.linalg.norm(q, axis=1)
    bad = np.abs(norms - 1.0) > QUATERNION_NORM_TOLERANCE
    if bad.any():
        i = int(np.argmax(bad))
        raise InputError(
            f"{source}: 'orientations_xyzw' row {i} is not a unit quaternion [x, y, z, w] "
            f"(norm {norms[i]:.6g})"
        )
    q = q / norms[:, None]
    q.setflags(write=False)
    return q


def original_joints_from_data(data: Any, n_waypoints: int, source: str = "sample") -> JointPath | None:
    """The ``original_joints`` entry (the JointTrajectory layout), one point per waypoint, or None.

    Raises:
        InputError: not a valid joint trajectory, or not one point per waypoint.
    """
    raw = data.get("original_joints") if isinstance(data, Mapping) else None
    if raw is None:
        return None
    joints = joint_path_from_dict(raw, f"{source}: original_joints")
    if len(joints) != n_waypoints:
        raise InputError(
            f"{source}: 'original_joints' has {len(joints)} points for {n_waypoints} waypoints; "
            "give one point per waypoint"
        )
    return joints


def robot_for(name: str | None, entry: Mapping[str, Any] | None, source: str) -> Any:
    """The :class:`gelato.robot.Robot` of ``--robot`` (``name``, placed by the sample's ``entry``) or of
    the entry alone; None when there is neither.

    Raises:
        InputError: ``name`` contradicts the entry's model, or names no known robot.
    """
    if name is None and entry is None:
        return None
    from gelato.robot import load_robot, robot_from_entry

    if entry is None:
        assert name is not None
        return load_robot(name)
    model = entry.get("model")
    if name is not None and model is not None and str(model).strip().lower() != name.strip().lower():
        raise InputError(f"{source}: its robot entry is a {model!r} but --robot asks for {name!r}")
    return robot_from_entry(entry, default_model=name)


def _default_entry(name: str) -> dict[str, Any]:
    """The robot entry of ``--robot NAME`` without one in the sample: the base at the scene origin."""
    return {
        "model": name.strip().lower(),
        "base_position": [0.0, 0.0, 0.0],
        "base_quaternion_xyzw": [0.0, 0.0, 0.0, 1.0],
    }


def sample_from_dict(
    data: Any,
    source: str = "sample",
    *,
    robot: str | None = None,
    recording: Recording | None = None,
    base_dir: str | os.PathLike[str] | None = None,
) -> Sample:
    """Build a :class:`Sample` from parsed JSON.

    Args:
        data: the parsed sample.
        source: the file, for messages.
        robot: the ``--robot`` name, for a path in joint space when the sample has no robot entry
            (the entry written then places the base at the scene origin).
        recording: a path read from another file (``--trajectory``): it replaces the sample's own,
            which may then be missing.
        base_dir: the sample file's folder: a ``trajectory`` that is a string names a file there (a
            sample that is not a file, such as a request to ``gelato serve``, cannot point to files).
    """
    if not isinstance(data, Mapping):
        raise InputError(f"{source}: a sample must be a JSON object with 'objects' and 'trajectory'")
    scene = scene_from_dict(data, source)
    entry = robot_entry_from_dict(data, source)
    own = data.get("trajectory")
    if recording is None and isinstance(own, str):
        if base_dir is None:
            raise InputError(
                f"{source}: 'trajectory' must be rows of numbers [x, y, z, v] or a JointTrajectory object; "
                f"a file name ({own!r}) is read only from a sample file"
            )
        recording = read_recording(Path(base_dir) / own, robot=lambda: robot_for(robot, entry, source))
    elif recording is None and is_joint_trajectory(own):
        arm = robot_for(robot, entry, source)
        if arm is None:
            raise InputError(f"{source}: 'trajectory' holds joint positions; {NEEDS_A_ROBOT}")
        path, quaternions, ordered = tcp_path_from_joints(joint_path_from_dict(own, source), arm, source)
        recording = Recording(path, quaternions, True, ordered, source)
    if recording is not None:
        trajectory = recording.trajectory
        orientations = recording.orientations_xyzw if recording.orientations_given else None
        joints = recording.joints
        if joints is not None and entry is None and robot is not None:
            entry = _default_entry(robot)
    else:
        trajectory = trajectory_from_data(data, source)
        orientations = orientations_from_data(data, len(trajectory), source)
        joints = original_joints_from_data(data, len(trajectory), source)
    instructions: tuple[str, ...] = ()
    if "instructions" in data:
        items = data["instructions"]
        if not isinstance(items, list) or not all(isinstance(i, str) for i in items):
            raise InputError(f"{source}: 'instructions' must be a list of strings")
        instructions = tuple(items)
    elif "instruction" in data:
        if not isinstance(data["instruction"], str):
            raise InputError(f"{source}: 'instruction' must be a string")
        instructions = (data["instruction"],)
    return Sample(scene, trajectory, instructions, data, orientations, entry, joints)


def load_sample(
    path: str | os.PathLike[str],
    *,
    trajectory: str | os.PathLike[str] | None = None,
    topic: str | None = None,
    robot: str | None = None,
) -> Sample:
    """Read a sample (or OVITA-format) JSON file.

    Args:
        path: the sample.
        trajectory: a file whose path replaces the sample's (``--trajectory``: any format
            :func:`gelato.trajectory.read_recording` reads); the sample then needs no path of its own.
        topic: the topic of a ``trajectory`` bag.
        robot: the ``--robot`` name, for a path in joint space (else the sample's robot entry).
    """
    source = str(path)
    data = read_json(path)
    recording = None
    if trajectory is not None:
        entry = robot_entry_from_dict(data, source) if isinstance(data, Mapping) else None
        recording = read_recording(trajectory, topic, robot=lambda: robot_for(robot, entry, source))
    elif topic is not None:
        raise InputError("--topic chooses the topic of a --trajectory bag; give --trajectory BAG_DIR too")
    return sample_from_dict(data, source, robot=robot, recording=recording, base_dir=Path(path).parent)
