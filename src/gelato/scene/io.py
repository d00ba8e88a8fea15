"""Scene files (``shared/contracts.md``): JSON with ``objects`` and optional ``axes`` and ``robot`` entries.

Also reads OVITA/LaTTe point objects (``{"name", "x", "y", "z"}`` -> a 0.05 m cuboid, or
``dimensions``). Every error names the file, the object (index and name) and the field.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any

import numpy as np

from gelato._jsonio import read_json, write_json
from gelato.errors import GelatoError, InputError, ValidationError
from gelato.geometry import SHAPES, Cuboid, Plane, Pose, Primitive
from gelato.scene.model import Axes, Scene, SceneObject

__all__ = [
    "OVITA_POINT_SIZE_M",
    "ROBOT_ENTRY_KEYS",
    "load_scene",
    "robot_entry_from_dict",
    "save_scene",
    "scene_from_dict",
    "scene_to_dict",
]

#: Edge length of the cube that stands for an OVITA/LaTTe point object without ``dimensions``.
OVITA_POINT_SIZE_M = 0.05

_PARAMETERS: dict[str, tuple[str, ...]] = {
    "sphere": ("radius",),
    "cuboid": ("size",),
    "cylinder": ("radius", "height"),
    "cone": ("radius", "height"),
    "capsule": ("radius", "height"),
    "plane": (),
}
_AMBIGUOUS_ROTATION_KEYS = ("quaternion", "orientation", "rotation", "quat")


def _object_from_dict(raw: Any, index: int) -> SceneObject:
    if not isinstance(raw, Mapping):
        raise InputError(f"object {index} must be a JSON object, got {type(raw).__name__}")
    name = raw.get("name")
    if not isinstance(name, str) or not name.strip():
        raise InputError(f"object {index} needs a non-empty string 'name'")
    where = f"object {index} ({name!r})"
    for key in _AMBIGUOUS_ROTATION_KEYS:
        if key in raw:
            raise InputError(
                f"{where}: '{key}' does not say its order; "
                "write the rotation as 'quaternion_xyzw' [x, y, z, w]"
            )
    attributes = raw.get("attributes", {})
    if not isinstance(attributes, Mapping):
        raise InputError(f"{where}: 'attributes' must be a JSON object")
    attributes = dict(attributes)
    try:
        primitive = _primitive_from_dict(raw, name)
    except GelatoError as exc:
        raise InputError(f"{where}: {exc}") from None
    # Top-level colour and fragility words are attributes too (common in hand-written scenes).
    for key in ("color", "colour", "fragile", "category"):
        if key in raw and key not in attributes:
            attributes["color" if key == "colour" else key] = raw[key]
    return SceneObject(name=name.strip(), primitive=primitive, attributes=attributes)


def _primitive_from_dict(raw: Mapping[str, Any], name: str) -> Primitive:
    shape = raw.get("shape")
    if shape is None:
        if all(k in raw for k in ("x", "y", "z")):
            return _point_object(raw, name)
        raise InputError("needs a 'shape' (one of " + ", ".join(SHAPES) + ") or point coordinates x, y, z")
    if not isinstance(shape, str) or shape.lower() not in SHAPES:
        raise InputError(f"unknown shape {shape!r}; shapes: {', '.join(SHAPES)}")
    shape = shape.lower()
    if "position" not in raw:
        raise InputError("needs a 'position' [x, y, z] in metres")
    pose = Pose(
        position=_numbers(raw["position"], "position"),
        quaternion_xyzw=_numbers(raw.get("quaternion_xyzw", [0.0, 0.0, 0.0, 1.0]), "quaternion_xyzw"),
    )
    kwargs: dict[str, Any] = {}
    for key in _PARAMETERS[shape]:
        if key not in raw:
            raise InputError(f"a {shape} needs '{key}'")
        kwargs[key] = raw[key]
    if shape == "plane" and raw.get("size") is not None:
        kwargs["size"] = raw["size"]
    if "size" in kwargs and not isinstance(kwargs["size"], list | tuple):
        raise InputError(f"'size' must be a list of numbers, got {kwargs['size']!r}")
    for key in ("radius", "height"):
        if key in kwargs and (isinstance(kwargs[key], bool) or not isinstance(kwargs[key], int | float)):
            raise InputError(f"'{key}' must be a number of metres, got {kwargs[key]!r}")
    return SHAPES[shape](pose=pose, name=name, **kwargs)


def _point_object(raw: Mapping[str, Any], name: str) -> Primitive:
    position = _numbers([raw["x"], raw["y"], raw["z"]], "x, y, z")
    dims = raw.get("dimensions")
    if dims is None:
        size = [OVITA_POINT_SIZE_M] * 3
    elif isinstance(dims, int | float) and not isinstance(dims, bool):
        size = [float(dims)] * 3
    elif isinstance(dims, Mapping):
        size = [dims.get(k) for k in ("x", "y", "z")]  # type: ignore[misc]
    else:
        size = dims
    return Cuboid(size=tuple(_numbers(size, "dimensions").tolist()), pose=Pose(position=position), name=name)


def _numbers(value: Any, what: str) -> np.ndarray:
    if not isinstance(value, list | tuple) or not all(
        isinstance(v, int | float) and not isinstance(v, bool) for v in value
    ):
        raise InputError(f"'{what}' must be a list of numbers, got {value!r}")
    array = np.asarray(value, dtype=np.float64)
    if not np.all(np.isfinite(array)):
        raise InputError(f"'{what}' must be finite numbers, got {value!r}")
    return array


def _axes_from_dict(raw: Any) -> Axes:
    if raw is None:
        return Axes()
    if not isinstance(raw, Mapping):
        raise InputError('\'axes\' must be a JSON object such as {"right": [1, 0, 0], "front": [0, 1, 0]}')
    unknown = set(raw) - {"right", "front", "up", "left", "back", "down"}
    if unknown:
        raise InputError(f"'axes' has unknown words {sorted(unknown)}; use right, front and up")
    vectors: dict[str, np.ndarray] = {}
    for word, base in (
        ("right", "right"),
        ("left", "right"),
        ("front", "front"),
        ("back", "front"),
        ("up", "up"),
        ("down", "up"),
    ):
        if word in raw:
            v = _numbers(raw[word], f"axes.{word}")
            vectors.setdefault(base, v if word == base else -v)
    defaults = Axes()
    right = vectors.get("right")
    front = vectors.get("front")
    up = vectors.get("up")
    # Missing words follow from the others by the right-handed rule up = right x front.
    if up is None and right is not None and front is not None:
        up = np.cross(right, front)
    if right is None and front is not None and up is not None:
        right = np.cross(front, up)
    if front is None and right is not None and up is not None:
        front = np.cross(up, right)
    return Axes(
        right=defaults.right if right is None else right,
        front=defaults.front if front is None else front,
        up=defaults.up if up is None else up,
    )


def scene_from_dict(data: Any, source: str = "scene") -> Scene:
    """Build a :class:`Scene` from parsed JSON (a scene alone or a whole sample)."""
    if isinstance(data, list):
        data = {"objects": data}
    if not isinstance(data, Mapping):
        raise InputError(f"{source}: a scene must be a JSON object with an 'objects' list")
    raw_objects = data.get("objects")
    if raw_objects is None:
        raise InputError(f"{source}: no 'objects' list")
    if not isinstance(raw_objects, list):
        raise InputError(f"{source}: 'objects' must be a list")
    try:
        objects = tuple(_object_from_dict(raw, i) for i, raw in enumerate(raw_objects))
        axes = _axes_from_dict(data.get("axes"))
        return Scene(objects=objects, axes=axes)
    except GelatoError as exc:
        raise InputError(f"{source}: {exc}") from None


#: the keys of a scene's ``robot`` entry; the base pose defaults to the scene origin.
ROBOT_ENTRY_KEYS = ("model", "base_position", "base_quaternion_xyzw")


def robot_entry_from_dict(data: Any, source: str = "scene") -> dict[str, Any] | None:
    """The scene's ``robot`` entry, checked: ``{"model", "base_position", "base_quaternion_xyzw"}``.

    ``model`` is a robot name (which names exist is :mod:`gelato.robot`'s business); the base pose is
    where the robot's base frame sits in the scene frame (default: the origin, no rotation), its
    quaternion unit within :data:`gelato.geometry.transforms.QUATERNION_NORM_TOLERANCE`.

    Returns:
        None when there is no entry; else the entry with both base keys filled in (floats).

    Raises:
        InputError: the entry is not an object, has unknown keys, no string ``model``, or a base pose that
            is not 3 numbers and a unit quaternion.
    """
    raw = data.get("robot") if isinstance(data, Mapping) else None
    if raw is None:
        return None
    where = f"{source}: 'robot'"
    if not isinstance(raw, Mapping):
        raise InputError(
            f'{where} must be a JSON object such as {{"model": "panda", "base_position": [0, 0, 0]}}'
        )
    unknown = sorted(set(raw) - set(ROBOT_ENTRY_KEYS))
    if unknown:
        raise InputError(f"{where} has unknown keys {unknown}; keys: {', '.join(ROBOT_ENTRY_KEYS)}")
    model = raw.get("model")
    if not isinstance(model, str) or not model.strip():
        raise InputError(f"{where} needs a 'model' string, e.g. \"panda\"")
    try:
        pose = Pose(
            position=_numbers(raw.get("base_position", [0.0, 0.0, 0.0]), "base_position"),
            quaternion_xyzw=_numbers(
                raw.get("base_quaternion_xyzw", [0.0, 0.0, 0.0, 1.0]), "base_quaternion_xyzw"
            ),
        )
    except ValidationError as exc:
        message = str(exc)
        if message.startswith(("position", "quaternion_xyzw")):
            message = "base_" + message
        raise InputError(f"{where}: {message}") from None
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None
    return {
        "model": model.strip(),
        "base_position": pose.position.tolist(),
        "base_quaternion_xyzw": pose.quaternion_xyzw.tolist(),
    }


def load_scene(path: str | os.PathLike[str]) -> Scene:
    """Read a scene (or the scene part of a sample) from a JSON file."""
    return scene_from_dict(read_json(path), source=str(path))


def _object_to_dict(obj: SceneObject) -> dict[str, Any]:
    prim = obj.primitive
    out: dict[str, Any] = {
        "name": obj.name,
        "shape": prim.shape,
        "position": prim.pose.position.tolist(),
        "quaternion_xyzw": prim.pose.quaternion_xyzw.tolist(),
    }
    out.update(prim.parameters())
    if isinstance(prim, Plane) and prim.infinite:
        out.pop("size", None)
    if obj.attributes:
        out["attributes"] = dict(obj.attributes)
    return out


def scene_to_dict(scene: Scene) -> dict[str, Any]:
    """The JSON form of a scene (round-trips through :func:`scene_from_dict`)."""
    out: dict[str, Any] = {"objects": [_object_to_dict(o) for o in scene.objects]}
    if not scene.axes.is_default():
        out["axes"] = scene.axes.to_dict()
    return out


def save_scene(scene: Scene, path: str | os.PathLike[str]) -> None:
    """Write a scene file atomically."""
    write_json(path, scene_to_dict(scene))
