"""The scene's geometric primitives: small frozen dataclasses answering batched closest-point queries.

Every primitive is centred at its pose's ``position`` with its own axis along local ``+z``, rotated by
the pose's quaternion (``shared/contracts.md``). Queries take points of any batch shape ``(..., 3)`` in
the world frame (metres) and never loop over points in Python: they call the compiled kernels of
:mod:`gelato.geometry.kernels`.

Signed distance is exact and negative inside a solid. The finite :class:`Plane` is a thin surface with
no inside (its distance is never negative); the infinite plane bounds the solid half-space below it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import ValidationError
from gelato.geometry import kernels
from gelato.geometry.transforms import Pose

__all__ = [
    "SHAPES",
    "Capsule",
    "Cone",
    "Cuboid",
    "Cylinder",
    "Plane",
    "Primitive",
    "Sphere",
    "SurfaceQuery",
    "as_points",
]


class SurfaceQuery(NamedTuple):
    """All answers of one query. Shapes follow the query points' batch shape ``(...)``."""

    closest_point: NDArray[np.float64]  #: ``(..., 3)`` nearest surface point, world frame, metres
    normal: NDArray[np.float64]  #: ``(..., 3)`` outward unit normal at the closest point
    signed_distance: NDArray[np.float64]  #: ``(...)`` metres, negative inside


def as_points(points: ArrayLike) -> tuple[NDArray[np.float64], tuple[int, ...]]:
    """Validate query points ``(..., 3)``; return a contiguous ``(N, 3)`` array and the batch shape."""
    array = np.asarray(points, dtype=np.float64)
    if array.ndim == 0 or array.shape[-1] != 3:
        raise ValidationError(f"query points must have shape (..., 3), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValidationError("query points must be finite (no NaN or infinity)")
    batch = array.shape[:-1]
    return np.ascontiguousarray(array.reshape(-1, 3)), batch


def _positive(owner: str, name: str, value: float) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValidationError(f"{owner}: {name} must be a number, got {value!r}") from None
    if not np.isfinite(v) or v <= 0.0:
        raise ValidationError(f"{owner}: {name} must be a positive finite number of metres, got {value!r}")
    return v


@dataclass(frozen=True)
class Primitive:
    """Base class: a pose plus shape parameters, reduced to a kernel code and three numbers.

    Attributes:
        pose: the primitive's frame in the world frame.
        name: used in error messages only (the scene object's name).
    """

    shape: ClassVar[str] = ""
    code: ClassVar[int] = -1
    solid: ClassVar[bool] = True

    pose: Pose = field(default_factory=Pose, kw_only=True)
    name: str = field(default="", kw_only=True, compare=False)

    # -- kernel interface -------------------------------------------------------------------------
    @property
    def kernel_params(self) -> NDArray[np.float64]:
        """``(3,)`` parameters in the kernel layout of :mod:`gelato.geometry.kernels`."""
        raise NotImplementedError

    @property
    def position(self) -> NDArray[np.float64]:
        return self.pose.position

    def _owner(self) -> str:
        return f"{self.shape} {self.name!r}" if self.name else self.shape

    # -- queries ----------------------------------------------------------------------------------
    def query(self, points: ArrayLike) -> SurfaceQuery:
        """Closest surface point, outward normal and signed distance for points ``(..., 3)``."""
        pts, batch = as_points(points)
        q, n, sd = kernels.query_points(
            self.code, self.kernel_params, self.pose.R_world_local, self.pose.position, pts
        )
        return SurfaceQuery(q.reshape(*batch, 3), n.reshape(*batch, 3), sd.reshape(batch))

    def closest_point(self, points: ArrayLike) -> NDArray[np.float64]:
        """Nearest point on the surface ``(..., 3)`` for points ``(..., 3)`` inside or outside."""
        pts, batch = as_points(points)
        q, _, _ = kernels.query_points(
            self.code,
            self.kernel_params,
            self.pose.R_world_local,
            self.pose.position,
            pts,
            mode=kernels.MODE_CLOSEST,
        )
        return q.reshape(*batch, 3)

    def signed_distance(self, points: ArrayLike) -> NDArray[np.float64]:
        """Exact Euclidean distance to the surface ``(...)``, metres, negative inside."""
        pts, batch = as_points(points)
        _, _, sd = kernels.query_points(
            self.code,
            self.kernel_params,
            self.pose.R_world_local,
            self.pose.position,
            pts,
            mode=kernels.MODE_DISTANCE,
        )
        return sd.reshape(batch)

    def normal(self, points: ArrayLike) -> NDArray[np.float64]:
        """Outward unit normal ``(..., 3)`` of the surface at each point's closest point."""
        return self.query(points).normal

    def contains(self, points: ArrayLike) -> NDArray[np.bool_]:
        """Whether each point ``(..., 3)`` lies in the closed solid (always False for a finite plane)."""
        sd = self.signed_distance(points)
        if not self.solid:
            return np.zeros(sd.shape, dtype=bool)
        return sd <= 0.0

    # -- description ------------------------------------------------------------------------------
    def parameters(self) -> dict[str, float | list[float]]:
        """The contract's shape parameters (``radius``, ``height``, ``size``) as JSON-ready values."""
        raise NotImplementedError

    def bounding_radius(self) -> float:
        """Radius of a ball about ``position`` that holds the whole primitive (inf for an infinite plane)."""
        raise NotImplementedError

    def with_pose(self, pose: Pose) -> Primitive:
        """The same shape at another pose."""
        from dataclasses import replace

        return replace(self, pose=pose)


@dataclass(frozen=True)
class Sphere(Primitive):
    """A ball of ``radius`` metres centred at the pose's position."""

    shape: ClassVar[str] = "sphere"
    code: ClassVar[int] = kernels.CODE_SPHERE
    radius: float = 0.05

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", _positive(self._owner(), "radius", self.radius))

    @classmethod
    def from_center_radius(cls, center: ArrayLike, radius: float, name: str = "") -> Sphere:
        return cls(radius=radius, pose=Pose(position=np.asarray(center, dtype=float)), name=name)

    @property
    def kernel_params(self) -> NDArray[np.float64]:
        return np.array([self.radius, 0.0, 0.0])

    def parameters(self) -> dict[str, float | list[float]]:
        return {"radius": self.radius}

    def bounding_radius(self) -> float:
        return self.radius


@dataclass(frozen=True)
class Cuboid(Primitive):
    """An oriented box with full edge lengths ``size = (lx, ly, lz)`` metres along its local axes."""

    shape: ClassVar[str] = "cuboid"
    code: ClassVar[int] = kernels.CODE_CUBOID
    size: tuple[float, float, float] = (0.05, 0.05, 0.05)

    def __post_init__(self) -> None:
        object.__setattr__(self, "size", _size(self._owner(), self.size, 3))

    @classmethod
    def from_center_size(
        cls,
        center: ArrayLike,
        size: ArrayLike,
        quaternion_xyzw: ArrayLike = (0.0, 0.0, 0.0, 1.0),
        name: str = "",
    ) -> Cuboid:
        pose = Pose(
            position=np.asarray(center, dtype=float), quaternion_xyzw=np.asarray(quaternion_xyzw, float)
        )
        return cls(size=tuple(np.asarray(size, dtype=float).tolist()), pose=pose, name=name)

    @property
    def kernel_params(self) -> NDArray[np.float64]:
        return 0.5 * np.asarray(self.size)

    def parameters(self) -> dict[str, float | list[float]]:
        return {"size": list(self.size)}

    def bounding_radius(self) -> float:
        return 0.5 * float(np.linalg.norm(self.size))


def _size(owner: str, value: object, length: int) -> tuple[float, ...]:
    try:
        items = [float(v) for v in value]  # type: ignore[attr-defined]
    except (TypeError, ValueError):
        raise ValidationError(f"{owner}: size must be {length} positive numbers, got {value!r}") from None
    if len(items) != length:
        raise ValidationError(f"{owner}: size must be {length} positive numbers, got {len(items)}")
    for axis, v in zip("xyz", items, strict=False):
        _positive(owner, f"size along {axis}", v)
    return tuple(items)


@dataclass(frozen=True)
class _Axial(Primitive):
    """Shared fields of the shapes defined by a radius and a height along local z."""

    radius: float = 0.05
    height: float = 0.1

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", _positive(self._owner(), "radius", self.radius))
        object.__setattr__(self, "height", _positive(self._owner(), "height", self.height))

    @property
    def kernel_params(self) -> NDArray[np.float64]:
        return np.array([self.radius, 0.5 * self.height, 0.0])

    def parameters(self) -> dict[str, float | list[float]]:
        return {"radius": self.radius, "height": self.height}


@dataclass(frozen=True)
class Cylinder(_Axial):
    """A solid cylinder: axis along local z, ``height`` metres long, centred at the pose."""

    shape: ClassVar[str] = "cylinder"
    code: ClassVar[int] = kernels.CODE_CYLINDER

    def bounding_radius(self) -> float:
        return float(np.hypot(self.radius, 0.5 * self.height))


@dataclass(frozen=True)
class Cone(_Axial):
    """A solid right circular cone: base disk at local ``z = -height/2``, apex at ``z = +height/2``."""

    shape: ClassVar[str] = "cone"
    code: ClassVar[int] = kernels.CODE_CONE

    @property
    def kernel_params(self) -> NDArray[np.float64]:
        # the third slot carries 1 / slant length, so the kernel does not take a square root for it
        return np.array([self.radius, 0.5 * self.height, 1.0 / float(np.hypot(self.radius, self.height))])

    def bounding_radius(self) -> float:
        return float(np.hypot(self.radius, 0.5 * self.height))


@dataclass(frozen=True)
class Capsule(_Axial):
    """A segment of length ``height`` along local z swept by a ball of ``radius`` (total length h + 2r)."""

    shape: ClassVar[str] = "capsule"
    code: ClassVar[int] = kernels.CODE_CAPSULE

    def bounding_radius(self) -> float:
        return 0.5 * self.height + self.radius


@dataclass(frozen=True)
class Plane(Primitive):
    """A plane through the pose's position with normal local ``+z``.

    With ``size = (lx, ly)`` it is a finite rectangle in local xy: a thin surface with no inside, whose
    distance is never negative. With ``size=None`` it is the infinite plane bounding the solid
    half-space below it (negative below).
    """

    shape: ClassVar[str] = "plane"
    size: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if self.size is not None:
            object.__setattr__(self, "size", _size(self._owner(), self.size, 2))

    @property
    def code(self) -> int:  # type: ignore[override]
        return kernels.CODE_PLANE if self.size is not None else kernels.CODE_INFINITE_PLANE

    @property
    def solid(self) -> bool:  # type: ignore[override]
        return self.size is None

    @property
    def infinite(self) -> bool:
        return self.size is None

    @property
    def kernel_params(self) -> NDArray[np.float64]:
        if self.size is None:
            return np.zeros(3)
        return np.array([0.5 * self.size[0], 0.5 * self.size[1], 0.0])

    def parameters(self) -> dict[str, float | list[float]]:
        return {} if self.size is None else {"size": list(self.size)}

    def bounding_radius(self) -> float:
        return float("inf") if self.size is None else 0.5 * float(np.hypot(*self.size))


#: shape name (``shared/contracts.md``) -> primitive class: the one table of that dispatch.
SHAPES: dict[str, type[Primitive]] = {
    "sphere": Sphere,
    "cuboid": Cuboid,
    "cylinder": Cylinder,
    "cone": Cone,
    "capsule": Capsule,
    "plane": Plane,
}
