"""Geometry: poses and primitives with exact, batched closest points and signed distances."""

from gelato.geometry.primitives import (
    SHAPES,
    Capsule,
    Cone,
    Cuboid,
    Cylinder,
    Plane,
    Primitive,
    Sphere,
    SurfaceQuery,
)
from gelato.geometry.transforms import Pose, matrix_from_quaternion_xyzw, quaternion_xyzw_from_matrix

__all__ = [
    "SHAPES",
    "Capsule",
    "Cone",
    "Cuboid",
    "Cylinder",
    "Plane",
    "Pose",
    "Primitive",
    "Sphere",
    "SurfaceQuery",
    "matrix_from_quaternion_xyzw",
    "quaternion_xyzw_from_matrix",
]
