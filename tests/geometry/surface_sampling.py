"""Independent oracle: points sampled exactly on each primitive's surface, from its analytic definition."""

from __future__ import annotations

import numpy as np

from gelato.geometry import Capsule, Cone, Cuboid, Cylinder, Plane, Primitive, Sphere


def _disk(rng: np.random.Generator, n: int, radius: float) -> np.ndarray:
    r = radius * np.sqrt(rng.uniform(0, 1, n))
    a = rng.uniform(0, 2 * np.pi, n)
    return np.column_stack([r * np.cos(a), r * np.sin(a)])


def _directions(rng: np.random.Generator, n: int) -> np.ndarray:
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def sample_surface_local(prim: Primitive, n: int, rng: np.random.Generator) -> np.ndarray:
    """``(n', 3)`` points on the surface in the local frame (n' close to n)."""
    if isinstance(prim, Sphere):
        return prim.radius * _directions(rng, n)
    if isinstance(prim, Cuboid):
        h = 0.5 * np.asarray(prim.size)
        pts = rng.uniform(-h, h, size=(n, 3))
        axis = rng.integers(0, 3, n)
        side = rng.choice([-1.0, 1.0], n)
        pts[np.arange(n), axis] = side * h[axis]
        return pts
    if isinstance(prim, Cylinder):
        r, hh = prim.radius, 0.5 * prim.height
        k = n // 3
        caps = np.column_stack([_disk(rng, 2 * k, r), np.repeat([-hh, hh], k)])
        a = rng.uniform(0, 2 * np.pi, n - 2 * k)
        side = np.column_stack([r * np.cos(a), r * np.sin(a), rng.uniform(-hh, hh, n - 2 * k)])
        return np.vstack([caps, side])
    if isinstance(prim, Cone):
        R, hh = prim.radius, 0.5 * prim.height
        k = n // 3
        base = np.column_stack([_disk(rng, k, R), np.full(k, -hh)])
        z = rng.uniform(-hh, hh, n - k)
        rad = R * (hh - z) / (2 * hh)
        a = rng.uniform(0, 2 * np.pi, n - k)
        slant = np.column_stack([rad * np.cos(a), rad * np.sin(a), z])
        return np.vstack([base, slant])
    if isinstance(prim, Capsule):
        r, hh = prim.radius, 0.5 * prim.height
        d = r * _directions(rng, n // 2)
        d[:, 2] += np.where(d[:, 2] >= 0, hh, -hh)
        a = rng.uniform(0, 2 * np.pi, n - n // 2)
        side = np.column_stack([r * np.cos(a), r * np.sin(a), rng.uniform(-hh, hh, n - n // 2)])
        return np.vstack([d, side])
    if isinstance(prim, Plane):
        lx, ly = prim.size if prim.size is not None else (4.0, 4.0)
        return np.column_stack(
            [rng.uniform(-lx / 2, lx / 2, n), rng.uniform(-ly / 2, ly / 2, n), np.zeros(n)]
        )
    raise TypeError(type(prim).__name__)


def sample_surface(prim: Primitive, n: int, rng: np.random.Generator) -> np.ndarray:
    return prim.pose.world_from_local(sample_surface_local(prim, n, rng))
