"""The scene: named objects, each a geometric primitive with attributes, plus the direction words.

A :class:`Scene` answers batched queries against all of its objects at once — signed distances
``(N, M)``, nearest surface points ``(N, M, 3)``, the nearest object per point — the building blocks
of every field and observer check downstream.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import UnknownObjectError, ValidationError
from gelato.geometry import kernels
from gelato.geometry.primitives import Primitive, as_points

__all__ = ["DIRECTION_WORDS", "Axes", "Scene", "SceneObject", "SceneQuery"]


#: direction word -> (base axis, sign). ``top``/``bottom`` are synonyms of ``up``/``down``.
DIRECTION_WORDS: dict[str, tuple[str, float]] = {
    "right": ("right", 1.0),
    "left": ("right", -1.0),
    "front": ("front", 1.0),
    "back": ("front", -1.0),
    "up": ("up", 1.0),
    "down": ("up", -1.0),
    "top": ("up", 1.0),
    "bottom": ("up", -1.0),
}


def _unit(value: ArrayLike, what: str) -> NDArray[np.float64]:
    v = np.asarray(value, dtype=np.float64)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise ValidationError(f"{what} must be 3 finite numbers, got {value!r}")
    norm = float(np.linalg.norm(v))
    if norm < 1e-9:
        raise ValidationError(f"{what} must not be the zero vector")
    v = v / norm
    v.setflags(write=False)
    return v


@dataclass(frozen=True)
class Axes:
    """What the direction words mean in the scene frame: unit vectors for ``right``, ``front``, ``up``.

    The remaining words follow by negation (left = -right, back = -front, down = -up). The default is
    the LaTTe/OVITA convention right = +x, front = +y, up = +z.
    """

    right: NDArray[np.float64] = field(default_factory=lambda: np.array([1.0, 0.0, 0.0]))
    front: NDArray[np.float64] = field(default_factory=lambda: np.array([0.0, 1.0, 0.0]))
    up: NDArray[np.float64] = field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))

    def __post_init__(self) -> None:
        for name in ("right", "front", "up"):
            object.__setattr__(self, name, _unit(getattr(self, name), f"axes.{name}"))
        dots = (self.right @ self.front, self.right @ self.up, self.front @ self.up)
        if max(abs(d) for d in dots) > 1e-6:
            raise ValidationError("axes.right, axes.front and axes.up must be mutually perpendicular")

    def direction(self, word: str) -> NDArray[np.float64]:
        """Unit vector ``(3,)`` of a direction word (right, left, front, back, up, down, top, bottom)."""
        key = word.strip().lower()
        if key not in DIRECTION_WORDS:
            raise ValidationError(f"unknown direction {word!r}; directions: {', '.join(DIRECTION_WORDS)}")
        base, sign = DIRECTION_WORDS[key]
        return sign * getattr(self, base)

    def is_default(self) -> bool:
        return bool(
            np.allclose(self.right, [1, 0, 0])
            and np.allclose(self.front, [0, 1, 0])
            and np.allclose(self.up, [0, 0, 1])
        )

    def to_dict(self) -> dict[str, list[float]]:
        return {name: getattr(self, name).tolist() for name in ("right", "front", "up")}

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Axes):
            return NotImplemented
        return all(np.array_equal(getattr(self, k), getattr(other, k)) for k in ("right", "front", "up"))

    def __hash__(self) -> int:
        return hash(tuple(getattr(self, k).tobytes() for k in ("right", "front", "up")))


@dataclass(frozen=True)
class SceneObject:
    """One named object of the scene.

    Attributes:
        name: the exact name constraints refer to (unique within a scene).
        primitive: its geometry in the scene frame.
        attributes: free-form facts (``color``, ``fragile``, ...) used by grounding and priorities.
    """

    name: str
    primitive: Primitive
    attributes: Mapping[str, Any] = field(default_factory=dict)

    @property
    def shape(self) -> str:
        return self.primitive.shape

    @property
    def position(self) -> NDArray[np.float64]:
        return self.primitive.pose.position


class SceneQuery(NamedTuple):
    """Answers of a scene query for points ``(N, 3)`` against M objects."""

    closest_points: NDArray[np.float64]  #: ``(N, M, 3)`` nearest surface point on each object
    normals: NDArray[np.float64]  #: ``(N, M, 3)`` outward unit normal at each closest point
    signed_distances: NDArray[np.float64]  #: ``(N, M)`` metres, negative inside


@dataclass(frozen=True)
class Scene:
    """Objects in file order, plus the meaning of direction words, in one frame (robot base)."""

    objects: tuple[SceneObject, ...] = ()
    axes: Axes = field(default_factory=Axes)
    _kernel: tuple[NDArray[Any], ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        objects = tuple(self.objects)
        object.__setattr__(self, "objects", objects)
        seen: set[str] = set()
        for obj in objects:
            if obj.name in seen:
                raise ValidationError(f"two objects are named {obj.name!r}; object names must be unique")
            seen.add(obj.name)
        codes = np.array([o.primitive.code for o in objects], dtype=np.int64)
        params = np.array([o.primitive.kernel_params for o in objects], dtype=np.float64).reshape(-1, 3)
        Rs = np.array([o.primitive.pose.R_world_local for o in objects], dtype=np.float64).reshape(-1, 3, 3)
        ts = np.array([o.primitive.pose.position for o in objects], dtype=np.float64).reshape(-1, 3)
        object.__setattr__(self, "_kernel", (codes, params, Rs, ts))

    # -- lookup -----------------------------------------------------------------------------------
    @property
    def names(self) -> list[str]:
        return [o.name for o in self.objects]

    def __len__(self) -> int:
        return len(self.objects)

    def __iter__(self) -> Iterator[SceneObject]:
        return iter(self.objects)

    def __contains__(self, name: object) -> bool:
        return any(o.name == name for o in self.objects)

    def index(self, name: str) -> int:
        """Position of the object called exactly ``name``; lists every name when there is none."""
        for i, obj in enumerate(self.objects):
            if obj.name == name:
                return i
        raise UnknownObjectError(name, self.names)

    def object(self, name: str) -> SceneObject:
        return self.objects[self.index(name)]

    def kernel_arrays(self) -> tuple[NDArray[Any], ...]:
        """``(codes (M,), params (M, 3), R_world_local (M, 3, 3), positions (M, 3))`` for compiled loops."""
        return self._kernel

    def subset(self, names: list[str]) -> Scene:
        return Scene(tuple(self.object(n) for n in names), self.axes)

    # -- batched queries --------------------------------------------------------------------------
    def query(self, points: ArrayLike) -> SceneQuery:
        """Closest points, normals and signed distances of points ``(N, 3)`` to every object."""
        pts, batch = as_points(points)
        codes, params, Rs, ts = self._kernel
        q, n, sd = kernels.query_scene(codes, params, Rs, ts, pts)
        m = len(self.objects)
        return SceneQuery(q.reshape(*batch, m, 3), n.reshape(*batch, m, 3), sd.reshape(*batch, m))

    def signed_distances(self, points: ArrayLike) -> NDArray[np.float64]:
        """``(N, M)`` signed distance of every point to every object, metres."""
        return self.query(points).signed_distances

    def closest_points(self, points: ArrayLike) -> NDArray[np.float64]:
        """``(N, M, 3)`` nearest surface point of every object to every point."""
        return self.query(points).closest_points

    def nearest_object(self, points: ArrayLike) -> tuple[NDArray[np.int64], NDArray[np.float64]]:
        """Index ``(N,)`` of the nearest object to each point and its signed distance ``(N,)``.

        Objects that are thin surfaces count by their unsigned distance; with no objects the index is
        -1 and the distance +inf.
        """
        sd = self.signed_distances(points)
        if sd.shape[-1] == 0:
            shape = sd.shape[:-1]
            return np.full(shape, -1, dtype=np.int64), np.full(shape, np.inf)
        idx = np.argmin(sd, axis=-1)
        return idx.astype(np.int64), np.take_along_axis(sd, idx[..., None], axis=-1)[..., 0]

    def min_clearance(self, points: ArrayLike) -> float:
        """Smallest signed distance from any point to any object (+inf without objects)."""
        sd = self.signed_distances(points)
        return float(sd.min()) if sd.size else float("inf")
