"""Sample files: a scene, a trajectory and an instruction in one JSON (``shared/contracts.md``).

OVITA-format samples (``{"trajectory", "objects": [{"name", "x", "y", "z"}], "instruction",
"constraints"}``) are valid as they are; their free-text ``constraints`` is kept as ``notes``.

Two optional entries serve robot export: ``orientations_xyzw`` (one unit quaternion ``[x, y, z, w]`` per
waypoint, the tool's orientation in the scene frame; reshaping keeps them) and ``robot`` (the arm and
its base pose, see :func:`gelato.scene.robot_entry_from_dict`).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato._jsonio import read_json
from gelato.errors import InputError
from gelato.geometry.transforms import QUATERNION_NORM_TOLERANCE
from gelato.scene import Scene, scene_from_dict
from gelato.scene.io import robot_entry_from_dict
from gelato.trajectory import Trajectory, trajectory_from_data

__all__ = ["Sample", "load_sample", "orientations_from_data", "sample_from_dict"]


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
    """

    scene: Scene
    trajectory: Trajectory
    instructions: tuple[str, ...] = ()
    raw: Mapping[str, Any] = field(default_factory=dict, repr=False)
    orientations_xyzw: NDArray[np.float64] | None = field(default=None, repr=False)
    robot: Mapping[str, Any] | None = None

    def carried_over(self) -> dict[str, Any]:
        """The entries an OUT.json carries over from its sample: ``objects`` (so that ``gelato robot
        OUT.json`` checks the arm against the scene the path was reshaped in), ``robot`` and
        ``orientations_xyzw``."""
        from gelato.scene.io import scene_to_dict

        out: dict[str, Any] = {"objects": scene_to_dict(self.scene)["objects"]}
        if self.robot is not None:
            out["robot"] = dict(self.robot)
        if self.orientations_xyzw is not None:
            out["orientations_xyzw"] = self.orientations_xyzw.tolist()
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


def sample_from_dict(data: Any, source: str = "sample") -> Sample:
    """Build a :class:`Sample` from parsed JSON."""
    if not isinstance(data, Mapping):
        raise InputError(f"{source}: a sample must be a JSON object with 'objects' and 'trajectory'")
    scene = scene_from_dict(data, source)
    trajectory = trajectory_from_data(data, source)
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
    orientations = orientations_from_data(data, len(trajectory), source)
    robot = robot_entry_from_dict(data, source)
    return Sample(scene, trajectory, instructions, data, orientations, robot)


def load_sample(path: str | os.PathLike[str]) -> Sample:
    """Read a sample (or OVITA-format) JSON file."""
    return sample_from_dict(read_json(path), source=str(path))
