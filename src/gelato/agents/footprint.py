"""Where a straight line meets a primitive: the footprint and the top / bottom surface under a point.

The above/below checks ask, for each waypoint ``p``, whether the vertical line ``p + t * up`` passes
through an object (the waypoint lies over its *footprint*) and, if so, where the line enters and leaves
it. Every primitive is convex, so that set is one interval ``[t_enter, t_exit]`` of the line parameter
(metres, since ``up`` is a unit vector): the top surface under ``p`` is ``p + t_exit * up`` and the
height of ``p`` above it is ``-t_exit``; the bottom surface is at ``t_enter``, and ``p`` is below it by
``t_enter``.

The interval is found exactly: each shape lists the parameters where the line may cross its boundary
(roots of the quadrics of spheres, cylinder and cone walls; the planes of faces and caps), and the
primitive's own compiled signed distance says which pieces between those crossings lie inside.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import ValidationError
from gelato.geometry.primitives import Capsule, Cone, Cuboid, Cylinder, Plane, Primitive, Sphere

__all__ = ["LineInterval", "line_interval"]

_PARALLEL_EPS = 1e-12  # |direction component| below which a line is parallel to a face
_INSIDE_EPS_M = 1e-10  # a piece of the line is inside when its midpoint is deeper than this
_ON_SURFACE_EPS_M = 1e-9  # a thin plane is hit where the crossing point is this close to it

Array = NDArray[np.float64]


class LineInterval(NamedTuple):
    """The part of each line ``p_i + t * direction`` inside a primitive. Shapes ``(N,)``."""

    hit: NDArray[np.bool_]  #: whether the line meets the primitive at all
    t_enter: Array  #: metres along ``direction`` where it enters (NaN without a hit)
    t_exit: Array  #: metres along ``direction`` where it leaves (NaN without a hit)


def _quadratic_roots(a: Array, b: Array, c: Array) -> Array:
    """Real roots ``(N, 2)`` of ``a t^2 + b t + c = 0`` (NaN where there is none; linear when a = 0)."""
    a, b, c = np.broadcast_arrays(a, b, c)
    roots = np.full((*a.shape, 2), np.nan)
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = b * b - 4.0 * a * c
        quad = (np.abs(a) > _PARALLEL_EPS) & (disc >= 0.0)
        sq = np.sqrt(np.where(quad, disc, 0.0))
        roots[..., 0] = np.where(quad, (-b - sq) / (2.0 * a), np.nan)
        roots[..., 1] = np.where(quad, (-b + sq) / (2.0 * a), np.nan)
        linear = (np.abs(a) <= _PARALLEL_EPS) & (np.abs(b) > _PARALLEL_EPS)
        roots[..., 0] = np.where(linear, -c / b, roots[..., 0])
    return roots


def _plane_crossings(o: Array, d: Array, axis: int, offsets: tuple[float, ...]) -> Array:
    """Parameters ``(N, len(offsets))`` where the line crosses the planes ``x_axis = offset`` (local)."""
    if abs(d[axis]) <= _PARALLEL_EPS:
        return np.full((o.shape[0], len(offsets)), np.nan)
    return np.column_stack([(z - o[:, axis]) / d[axis] for z in offsets])


def _sphere_roots(o: Array, d: Array, radius: float, z_centre: float = 0.0) -> Array:
    """``|o + t d - (0, 0, z_centre)|^2 = r^2`` (d is a unit vector)."""
    oc = o - np.array([0.0, 0.0, z_centre])
    return _quadratic_roots(np.ones(len(o)), 2.0 * oc @ d, np.sum(oc * oc, axis=1) - radius**2)


def _wall_roots(o: Array, d: Array, radius: float) -> Array:
    """The infinite cylinder ``x^2 + y^2 = r^2`` about local z."""
    a = np.full(len(o), d[0] ** 2 + d[1] ** 2)
    b = 2.0 * (o[:, 0] * d[0] + o[:, 1] * d[1])
    c = o[:, 0] ** 2 + o[:, 1] ** 2 - radius**2
    return _quadratic_roots(a, b, c)


def _sphere(prim: Primitive, o: Array, d: Array) -> Array:
    assert isinstance(prim, Sphere)
    return _sphere_roots(o, d, prim.radius)


def _cuboid(prim: Primitive, o: Array, d: Array) -> Array:
    assert isinstance(prim, Cuboid)
    half = 0.5 * np.asarray(prim.size)
    return np.hstack([_plane_crossings(o, d, k, (-half[k], half[k])) for k in range(3)])


def _cylinder(prim: Primitive, o: Array, d: Array) -> Array:
    assert isinstance(prim, Cylinder)
    h = 0.5 * prim.height
    return np.hstack([_wall_roots(o, d, prim.radius), _plane_crossings(o, d, 2, (-h, h))])


def _capsule(prim: Primitive, o: Array, d: Array) -> Array:
    assert isinstance(prim, Capsule)
    h = 0.5 * prim.height
    return np.hstack(
        [
            _wall_roots(o, d, prim.radius),
            _sphere_roots(o, d, prim.radius, -h),
            _sphere_roots(o, d, prim.radius, h),
            _plane_crossings(o, d, 2, (-h, h)),
        ]
    )


def _cone(prim: Primitive, o: Array, d: Array) -> Array:
    """Wall ``x^2 + y^2 = k^2 w^2`` with ``w = h/2 - z`` and ``k = r / h``, plus the base and apex planes."""
    assert isinstance(prim, Cone)
    h = 0.5 * prim.height
    k2 = (prim.radius / prim.height) ** 2
    w0 = h - o[:, 2]  # w along the line is w0 - t d_z
    a = np.full(len(o), d[0] ** 2 + d[1] ** 2 - k2 * d[2] ** 2)
    b = 2.0 * (o[:, 0] * d[0] + o[:, 1] * d[1] + k2 * w0 * d[2])
    c = o[:, 0] ** 2 + o[:, 1] ** 2 - k2 * w0**2
    return np.hstack([_quadratic_roots(a, b, c), _plane_crossings(o, d, 2, (-h, h))])


def _plane(prim: Primitive, o: Array, d: Array) -> Array:
    return _plane_crossings(o, d, 2, (0.0,))


#: primitive class -> the line parameters where a line may cross its boundary (local frame).
_CROSSINGS: dict[type[Primitive], Callable[[Primitive, Array, Array], Array]] = {
    Sphere: _sphere,
    Cuboid: _cuboid,
    Cylinder: _cylinder,
    Capsule: _capsule,
    Cone: _cone,
    Plane: _plane,
}


def line_interval(prim: Primitive, points: ArrayLike, direction: ArrayLike) -> LineInterval:
    """Where the lines ``points_i + t * direction`` run inside ``prim``.

    Args:
        prim: any primitive of :data:`gelato.geometry.SHAPES`.
        points: ``(N, 3)`` points on the lines, world frame, metres.
        direction: ``(3,)`` direction of every line, world frame (normalised here).

    Returns:
        The interval per line. An infinite plane's half-space is cut off at a finite distance well
        beyond the points, so its unbounded end is a large finite number. A finite plane (a thin
        surface) gives ``t_enter == t_exit`` where the line pierces it.
    """
    crossings_of = _CROSSINGS.get(type(prim))
    if crossings_of is None:
        names = ", ".join(cls.__name__ for cls in _CROSSINGS)
        raise ValidationError(f"no line intersection for {type(prim).__name__}; supported: {names}")
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    u = np.asarray(direction, dtype=np.float64)
    u = u / np.linalg.norm(u)
    o = prim.pose.local_from_world(pts)
    d = prim.pose.R_world_local.T @ u
    if len(pts) == 0:
        return LineInterval(np.zeros(0, dtype=bool), np.zeros(0), np.zeros(0))
    # beyond +-far the line is surely outside every finite primitive
    radius = prim.bounding_radius()
    far = np.linalg.norm(o, axis=1) + (radius if np.isfinite(radius) else 0.0) + 1.0
    cand = crossings_of(prim, o, d)
    cand = np.where(np.isfinite(cand), np.clip(cand, -far[:, None], far[:, None]), far[:, None])
    cand = np.sort(np.hstack([-far[:, None], cand, far[:, None]]), axis=1)

    if not prim.solid:  # a thin surface: hit at a crossing that lies on it
        on = np.abs(prim.signed_distance(pts[:, None, :] + cand[..., None] * u)) <= _ON_SURFACE_EPS_M
        on[:, [0, -1]] = False
        hit = np.asarray(on.any(axis=1), dtype=bool)
        t_hit = np.where(hit, np.where(on, cand, np.inf).min(axis=1), np.nan)
        return LineInterval(hit, t_hit, t_hit.copy())

    lo, hi = cand[:, :-1], cand[:, 1:]
    mid = 0.5 * (lo + hi)
    inside = (hi - lo > _INSIDE_EPS_M) & (
        prim.signed_distance(pts[:, None, :] + mid[..., None] * u) < -_INSIDE_EPS_M
    )
    hit = np.asarray(inside.any(axis=1), dtype=bool)
    t_enter = np.where(hit, np.where(inside, lo, np.inf).min(axis=1), np.nan)
    t_exit = np.where(hit, np.where(inside, hi, -np.inf).max(axis=1), np.nan)
    return LineInterval(hit, t_enter, t_exit)
