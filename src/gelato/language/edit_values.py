"""Values of the edits of issue #21 that only the scene can refuse: a bound far outside it.

The path is not known when an instruction is read, so a bound is checked against the box around the
scene's objects (each object's position +- its bounding radius): a limit more than
:data:`BOUND_MARGIN_M` outside that box along its axis is a typo ("never higher than 30 m" in a
kitchen), refused with one sentence (:class:`~gelato.errors.ConstraintError`, exit 2 in the CLI).
Both language backends go through :func:`check_scene_values`.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

from gelato.errors import ConstraintError

__all__ = ["BOUND_MARGIN_M", "check_scene_values"]

#: how far (metres) outside the box of the scene's objects a bound may lie.
BOUND_MARGIN_M = 2.0
_POSITIVE = {"left": "right", "right": "right", "back": "front", "front": "front", "down": "up", "up": "up"}
_WORLD = {"x": np.array([1.0, 0.0, 0.0]), "y": np.array([0.0, 1.0, 0.0]), "z": np.array([0.0, 0.0, 1.0])}


def _extent(scene: Any, axis: np.ndarray) -> tuple[float, float] | None:
    """(lowest, highest) coordinate of the scene's objects along the unit vector ``axis``."""
    lows, highs = [], []
    for obj in getattr(scene, "objects", ()):
        primitive = getattr(obj, "primitive", None)
        if primitive is None:
            continue
        centre = float(np.asarray(primitive.pose.position, dtype=float) @ axis)
        radius = float(primitive.bounding_radius())
        lows.append(centre - radius)
        highs.append(centre + radius)
    if not lows:
        return None
    return min(lows), max(highs)


def _refuse(value: float, what: str, extent: tuple[float, float], record: Any) -> None:
    low, high = extent
    if low - BOUND_MARGIN_M <= value <= high + BOUND_MARGIN_M:
        return
    text = getattr(record, "text", None) or getattr(record, "model_extra", {}).get("text") or "a bound"
    span = f"{round(low, 2) + 0.0:.2f} to {round(high, 2) + 0.0:.2f} m"
    raise ConstraintError(
        f"{what} at {value:g} m in '{text}' is more than {BOUND_MARGIN_M:g} m outside the scene (its objects "
        f"span {span} along that axis); give a limit inside the workspace"
    )


def check_scene_values(records: Iterable[Any], scene: Any) -> None:
    """Refuse a bound far outside the scene's objects (see the module docstring).

    Raises:
        ConstraintError: one sentence naming the bound, the scene's extent and what would be valid.
    """
    axes = getattr(scene, "axes", None)
    for record in records:
        if getattr(record, "type", None) != "bound":
            continue
        direction = getattr(record, "direction", None)
        if direction is not None and axes is not None and record.limit is not None:
            vector = np.asarray(getattr(axes, _POSITIVE[direction]), dtype=float)
            extent = _extent(scene, vector)
            if extent is not None:
                _refuse(float(record.limit), f"the bound '{direction}'", extent, record)
        elif record.axis is not None:
            extent = _extent(scene, _WORLD[record.axis])
            for side in ("min", "max"):
                value = getattr(record, side)
                if value is not None and extent is not None:
                    _refuse(float(value), f"the bound {record.axis} {side}", extent, record)
