"""Sample files: a scene, a trajectory and an instruction in one JSON (``shared/contracts.md``).

OVITA-format samples (``{"trajectory", "objects": [{"name", "x", "y", "z"}], "instruction",
"constraints"}``) are valid as they are; their free-text ``constraints`` is kept as ``notes``.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from gelato._jsonio import read_json
from gelato.errors import InputError
from gelato.scene import Scene, scene_from_dict
from gelato.trajectory import Trajectory, trajectory_from_data

__all__ = ["Sample", "load_sample", "sample_from_dict"]


@dataclass(frozen=True)
class Sample:
    """One reshaping task.

    Attributes:
        scene: the objects and the direction words.
        trajectory: the initial path.
        instructions: the instruction strings: one (``instruction``) or several separate ones
            (``instructions``); empty when the file holds none.
        raw: the parsed JSON, for fields this class does not model (``id``, ``expected``, ...).
    """

    scene: Scene
    trajectory: Trajectory
    instructions: tuple[str, ...] = ()
    raw: Mapping[str, Any] = field(default_factory=dict, repr=False)

    @property
    def instruction(self) -> str | list[str] | None:
        """The instruction as :func:`gelato.reshape` takes it: a string, a list of strings, or None."""
        if not self.instructions:
            return None
        if "instructions" in self.raw:
            return list(self.instructions)
        return self.instructions[0]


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
    return Sample(scene, trajectory, instructions, data)


def load_sample(path: str | os.PathLike[str]) -> Sample:
    """Read a sample (or OVITA-format) JSON file."""
    return sample_from_dict(read_json(path), source=str(path))
