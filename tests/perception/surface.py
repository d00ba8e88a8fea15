"""Test helper: points on the part of a primitive's surface that cameras in given directions see."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from gelato.geometry import Primitive
from gelato.geometry.mesh import tessellate


def visible_surface_points(
    prim: Primitive,
    view_directions: list[NDArray[np.float64]] | NDArray[np.float64],
    n: int,
    rng: np.random.Generator,
    noise_m: float = 0.0,
    min_z: float | None = None,
) -> NDArray[np.float64]:
    """``n`` area-uniform surface points whose outward normal faces at least one viewing direction.

    ``view_directions`` point from the cameras towards the object; a point is kept when
    ``normal . direction < -0.1`` for some direction (self-occlusion of convex shapes only). Points
    below ``min_z`` (under a table) are dropped. Gaussian noise of ``noise_m`` is added.
    """
    verts, tris = tessellate(prim, 96)
    a, b, c = verts[tris[:, 0]], verts[tris[:, 1]], verts[tris[:, 2]]
    cross = np.cross(b - a, c - a)
    area = 0.5 * np.linalg.norm(cross, axis=1)
    normals = cross / np.maximum(2 * area, 1e-300)[:, None]
    dirs = np.atleast_2d(np.asarray(view_directions, dtype=np.float64))
    dirs = dirs / np.linalg.norm(dirs, axis=1, keepdims=True)
    seen = np.any(normals @ dirs.T < -0.1, axis=1) & (area > 0)
    probs = np.where(seen, area, 0.0)
    k = rng.choice(len(tris), size=4 * n, p=probs / probs.sum())
    r1, r2 = rng.random(4 * n), rng.random(4 * n)
    s = np.sqrt(r1)
    pts = (1 - s)[:, None] * a[k] + (s * (1 - r2))[:, None] * b[k] + (s * r2)[:, None] * c[k]
    if min_z is not None:
        pts = pts[pts[:, 2] >= min_z]
    pts = pts[:n]
    return pts + noise_m * rng.normal(size=pts.shape)
