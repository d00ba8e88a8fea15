"""gelato: reshape a robot trajectory from plain-language instructions.

Scene objects are exact geometric primitives; instructions become explicit, checkable constraints; an
elastic-band vector-field optimiser reshapes the path; agents, an observer and a refinement planner
make sure every constraint is met, and say so with numbers.

The top-level API (``shared/contracts.md``)::

    import gelato
    scene = gelato.load_scene("sample.json")
    traj = gelato.load_trajectory("sample.json")
    result = gelato.reshape(traj, scene, "slow down near the vase")
    session = gelato.Session(traj, scene)              # turn by turn: apply, more, less, undo, save
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from gelato._version import __version__
from gelato.errors import (
    AmbiguousObjectError,
    ConstraintError,
    GelatoError,
    InputError,
    LLMError,
    SessionError,
    UnknownObjectError,
    ValidationError,
)
from gelato.scene import Scene, SceneObject, load_scene, save_scene
from gelato.trajectory import Trajectory, load_trajectory

if TYPE_CHECKING:
    from gelato.api import parse_instruction, reshape
    from gelato.session import Session

__all__ = [
    "AmbiguousObjectError",
    "ConstraintError",
    "GelatoError",
    "InputError",
    "LLMError",
    "Scene",
    "SceneObject",
    "Session",
    "SessionError",
    "Trajectory",
    "UnknownObjectError",
    "ValidationError",
    "__version__",
    "load_scene",
    "load_trajectory",
    "parse_instruction",
    "reshape",
    "save_scene",
]


def __getattr__(name: str) -> Any:
    # The pipeline entry points live in gelato.api, imported on first use so that `import gelato`
    # stays light for users who only need the geometry.
    if name in ("reshape", "parse_instruction"):
        from gelato import api

        return getattr(api, name)
    if name == "Session":
        from gelato.session import Session

        return Session
    raise AttributeError(f"module 'gelato' has no attribute {name!r}")
