"""Triangle meshes of the primitives, for plots, synthetic rendering and independent test oracles.

Curved surfaces are approximated by inscribed polygons; :func:`tessellation_error` bounds how far the
mesh can be from the true surface (the sagitta ``r (1 - cos(pi / segments))``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from gelato.geometry.primitives import Capsule, Cone, Cuboid, Cylinder, Plane, Primitive, Sphere

__all__ = ["INFINITE_PLANE_DISPLAY_SIZE_M", "tessellate", "tessellation_error"]

#: Edge length of the square that stands for an infinite plane in a mesh.
INFINITE_PLANE_DISPLAY_SIZE_M = 2.0

Mesh = tuple[NDArray[np.float64], NDArray[np.int64]]


def _ring(radius: float, z: float, segments: int) -> NDArray[np.float64]:
    a = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
    return np.column_stack([radius * np.cos(a), radius * np.sin(a), np.full(segments, z)])


def _stack(rings: list[NDArray[np.float64]], bottom: float | None, top: float | None) -> Mesh:
    """Close a stack of equal-size rings (bottom to top) with optional centre points on the axis."""
    seg = rings[0].shape[0]
    verts = [*rings]
    tris = []
    for k in range(len(rings) - 1):
        a0, b0 = k * seg, (k + 1) * seg
        for j in range(seg):
            j1 = (j + 1) % seg
            tris.append((a0 + j, a0 + j1, b0 + j1))
            tris.append((a0 + j, b0 + j1, b0 + j))
    n = len(rings) * seg
    if bottom is not None:
        verts.append(np.array([[0.0, 0.0, bottom]]))
        tris.extend((n, (j + 1) % seg, j) for j in range(seg))
        n += 1
    if top is not None:
        verts.append(np.array([[0.0, 0.0, top]]))
        base = (len(rings) - 1) * seg
        tris.extend((n, base + j, base + (j + 1) % seg) for j in range(seg))
    return np.vstack(verts), np.asarray(tris, dtype=np.int64)


def _sphere_local(radius: float, segments: int, z0: float = 0.0, z1: float = 0.0) -> Mesh:
    """A UV sphere; with z0 < z1 its upper half is lifted to z1 and its lower half to z0 (a capsule)."""
    n_lat = max(2 * (segments // 4), 2)  # even, so the equator is one of the rings
    rings = []  # from the top pole down
    for i in range(1, n_lat):
        theta = np.pi * i / n_lat
        ring = _ring(radius * np.sin(theta), radius * np.cos(theta), segments)
        if 2 * i <= n_lat:
            rings.append(ring + np.array([0.0, 0.0, z1]))
        if 2 * i >= n_lat and (2 * i > n_lat or z1 > z0):
            rings.append(ring + np.array([0.0, 0.0, z0]))
    return _stack(rings[::-1], bottom=z0 - radius, top=z1 + radius)


def _local_mesh(prim: Primitive, segments: int) -> Mesh:
    if isinstance(prim, Sphere):
        return _sphere_local(prim.radius, segments)
    if isinstance(prim, Capsule):
        h = 0.5 * prim.height
        return _sphere_local(prim.radius, segments, -h, h)
    if isinstance(prim, Cylinder):
        h = 0.5 * prim.height
        return _stack([_ring(prim.radius, -h, segments), _ring(prim.radius, h, segments)], -h, h)
    if isinstance(prim, Cone):
        h = 0.5 * prim.height
        return _stack([_ring(prim.radius, -h, segments)], bottom=-h, top=h)
    if isinstance(prim, Cuboid):
        hx, hy, hz = 0.5 * np.asarray(prim.size)
        v = np.array([[sx * hx, sy * hy, sz * hz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
        tris = [t for a, b, c, d in faces for t in ((a, b, c), (a, c, d))]
        return v, np.asarray(tris, dtype=np.int64)
    if isinstance(prim, Plane):
        lx, ly = prim.size if prim.size is not None else (INFINITE_PLANE_DISPLAY_SIZE_M,) * 2
        v = np.array([[-lx / 2, -ly / 2, 0], [lx / 2, -ly / 2, 0], [lx / 2, ly / 2, 0], [-lx / 2, ly / 2, 0]])
        return v.astype(np.float64), np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int64)
    raise TypeError(f"no mesh for {type(prim).__name__}")


def tessellate(prim: Primitive, segments: int = 48) -> Mesh:
    """Vertices ``(V, 3)`` (world frame, metres) and triangles ``(T, 3)`` of a primitive's surface.

    Triangles are wound counter-clockwise seen from outside (outward normals). Solids give closed,
    watertight meshes; a plane gives a single rectangle.
    """
    verts, tris = _local_mesh(prim, segments)
    return prim.pose.world_from_local(verts), tris


def tessellation_error(prim: Primitive, segments: int = 48) -> float:
    """Upper bound (metres) on the distance between the mesh of :func:`tessellate` and the surface."""
    if isinstance(prim, Cuboid | Plane):
        return 0.0
    radius = float(getattr(prim, "radius", 0.0))
    sagitta = radius * (1.0 - np.cos(np.pi / segments))
    if isinstance(prim, Sphere | Capsule):
        # latitude and longitude both polygonal: the bound of a spherical patch
        sagitta = radius * (1.0 - np.cos(np.pi / segments) * np.cos(np.pi / max(2 * (segments // 4), 2)))
    return float(sagitta)
