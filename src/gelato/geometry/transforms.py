"""Rigid transforms: quaternions ``[x, y, z, w]`` (scalar last) and the :class:`Pose` of a primitive.

Naming follows pytransform3d: ``R_world_local`` maps local coordinates to world coordinates, so a point
in the primitive's frame ``p_local`` is ``p_world = R_world_local @ p_local + position``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import ValidationError

__all__ = [
    "QUATERNION_NORM_TOLERANCE",
    "Pose",
    "matrix_from_quaternion_xyzw",
    "quaternion_xyzw_from_matrix",
]

#: A quaternion whose norm differs from 1 by more than this is rejected; within it, it is normalised.
#: Loose enough for values written by hand with four decimals ([0, 0, 0.7071, 0.7071]).
QUATERNION_NORM_TOLERANCE = 1e-3


def _vector(value: ArrayLike, length: int, what: str) -> NDArray[np.float64]:
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValidationError(f"{what} must be {length} numbers, got {value!r}") from None
    if array.shape != (length,):
        raise ValidationError(f"{what} must be {length} numbers, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValidationError(f"{what} must be finite, got {array.tolist()}")
    return array


def matrix_from_quaternion_xyzw(
    quaternion_xyzw: ArrayLike, what: str = "quaternion_xyzw"
) -> NDArray[np.float64]:
    """Rotation matrix ``(3, 3)`` of a unit quaternion ``[x, y, z, w]``.

    Raises:
        ValidationError: the quaternion is not 4 finite numbers or its norm is not 1 (within
            :data:`QUATERNION_NORM_TOLERANCE`).
    """
    q = _vector(quaternion_xyzw, 4, what)
    norm = float(np.linalg.norm(q))
    if abs(norm - 1.0) > QUATERNION_NORM_TOLERANCE:
        raise ValidationError(f"{what} must be a unit quaternion [x, y, z, w], got norm {norm:.6g}")
    x, y, z, w = q / norm
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def quaternion_xyzw_from_matrix(R: ArrayLike) -> NDArray[np.float64]:
    """Unit quaternion ``[x, y, z, w]`` with ``w >= 0`` of a rotation matrix ``(3, 3)``."""
    from scipy.spatial.transform import Rotation

    q = Rotation.from_matrix(np.asarray(R, dtype=np.float64)).as_quat()
    return q if q[3] >= 0 else -q


@dataclass(frozen=True)
class Pose:
    """A rigid 6-D pose: the primitive's frame expressed in the world (scene) frame.

    Attributes:
        position: ``(3,)`` metres, origin of the local frame in the world frame.
        quaternion_xyzw: ``(4,)`` unit quaternion, scalar last, rotating local into world axes.
        R_world_local: ``(3, 3)`` derived rotation matrix (not a constructor argument).
    """

    position: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    quaternion_xyzw: NDArray[np.float64] = field(default_factory=lambda: np.array([0.0, 0.0, 0.0, 1.0]))
    R_world_local: NDArray[np.float64] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        position = _vector(self.position, 3, "position")
        R = matrix_from_quaternion_xyzw(self.quaternion_xyzw)
        q = _vector(self.quaternion_xyzw, 4, "quaternion_xyzw")
        q = q / np.linalg.norm(q)
        for name, value in (("position", position), ("quaternion_xyzw", q), ("R_world_local", R)):
            value.setflags(write=False)
            object.__setattr__(self, name, value)

    @classmethod
    def identity(cls) -> Pose:
        return cls()

    @classmethod
    def from_matrix(cls, T_world_local: ArrayLike) -> Pose:
        """Pose from a homogeneous ``(4, 4)`` matrix (its rotation block must be orthonormal)."""
        T = np.asarray(T_world_local, dtype=np.float64)
        if T.shape != (4, 4) or not np.all(np.isfinite(T)):
            raise ValidationError(f"a pose matrix must be a finite 4x4 array, got shape {T.shape}")
        R = T[:3, :3]
        if not np.allclose(R @ R.T, np.eye(3), atol=1e-6) or np.linalg.det(R) < 0:
            raise ValidationError("the rotation block of a pose matrix must be a proper rotation")
        return cls(position=T[:3, 3].copy(), quaternion_xyzw=quaternion_xyzw_from_matrix(R))

    def as_matrix(self) -> NDArray[np.float64]:
        """Homogeneous ``(4, 4)`` matrix ``T_world_local``."""
        T = np.eye(4)
        T[:3, :3] = self.R_world_local
        T[:3, 3] = self.position
        return T

    def world_from_local(self, points_local: ArrayLike) -> NDArray[np.float64]:
        """Map points ``(..., 3)`` from the local frame to the world frame."""
        return np.asarray(points_local, dtype=np.float64) @ self.R_world_local.T + self.position

    def local_from_world(self, points_world: ArrayLike) -> NDArray[np.float64]:
        """Map points ``(..., 3)`` from the world frame to the local frame."""
        return (np.asarray(points_world, dtype=np.float64) - self.position) @ self.R_world_local

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Pose):
            return NotImplemented
        return bool(
            np.array_equal(self.position, other.position)
            and np.array_equal(self.quaternion_xyzw, other.quaternion_xyzw)
        )

    def __hash__(self) -> int:
        return hash((self.position.tobytes(), self.quaternion_xyzw.tobytes()))
