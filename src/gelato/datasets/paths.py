"""Initial trajectories for household scenes: a smooth pass across the table among the objects.

The path starts beyond one edge of the table and ends beyond the opposite one, at random heights above
the top. On its way it passes 1–3 chosen objects at a drawn clearance from their surface — tight
(1.5–5 cm), medium (5–18 cm) or wide (18–35 cm) — above or beside them (below, for a hanging object).
A cubic spline through start, via points and goal is resampled evenly by arc length. A path that comes
closer than ``min_clearance_m`` to any surface (or dips towards the table top) is drawn again, so no
waypoint ever starts inside an object. Objects not passed are often farther than the usual ~0.3 m
influence range, so commands about them need the refinement loop.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from gelato.datasets.household import HouseholdScene

__all__ = ["PathConfig", "initial_path", "object_clearances"]


@dataclass(frozen=True)
class PathConfig:
    """How initial paths are drawn (metres, metres per second)."""

    waypoints: tuple[int, int] = (30, 61)  #: U{30..60} waypoints
    height_m: tuple[float, float] = (0.06, 0.32)  #: start / goal above the table top
    overshoot_m: tuple[float, float] = (0.05, 0.20)  #: start / goal beyond the table edge
    via_objects: tuple[int, int] = (1, 4)  #: objects passed on purpose, U{1..3}
    clearance_bands_m: tuple[tuple[float, float], ...] = ((0.015, 0.05), (0.05, 0.18), (0.18, 0.35))
    clearance_band_p: tuple[float, ...] = (0.35, 0.45, 0.20)
    min_clearance_m: float = 0.01  #: to every surface, along the whole path
    min_height_m: float = 0.015  #: above the table top, everywhere
    cruise_speed_mps: tuple[float, float] = (0.06, 0.25)
    attempts: int = 60
    decimals: int = 4


def _via_points(
    rng: np.random.Generator,
    hs: HouseholdScene,
    names: list[str],
    lateral: NDArray[np.float64],
    clearances: list[float],
) -> list[NDArray[np.float64]]:
    """Points ``clearance`` metres off each named object's surface, above / beside it (below if overhead)."""
    if not names:
        return []
    up = np.array([0.0, 0.0, 1.0])
    far = []
    for name in names:
        if name in hs.overhead:
            direction = -up + 0.3 * rng.uniform(-1, 1) * lateral
        else:
            a = rng.uniform(0.0, 1.0)
            direction = a * up + (1.0 - a) * lateral * (1.0 if rng.random() < 0.5 else -1.0)
        far.append(hs.scene.object(name).position + direction / np.linalg.norm(direction))
    query = hs.scene.query(np.asarray(far))  # one batched call: (k, M, 3)
    points = []
    for row, (name, clearance) in enumerate(zip(names, clearances, strict=True)):
        j = hs.scene.index(name)
        point = query.closest_points[row, j] + query.normals[row, j] * clearance
        point[2] = max(point[2], hs.top_z + 0.03)
        points.append(point)
    return points


def _catmull_rom(control: NDArray[np.float64], per_segment: int) -> NDArray[np.float64]:
    """A C¹ curve through every control point ``(K, 3)`` (uniform Catmull–Rom, end tangents mirrored).

    Segment ``i`` runs from ``p1 = P_i`` to ``p2 = P_{i+1}`` with neighbours ``p0``, ``p3``:
    ``C(t) = ½ (2 p1 + (p2 − p0) t + (2 p0 − 5 p1 + 4 p2 − p3) t² + (3 p1 − p0 − 3 p2 + p3) t³)``.
    """
    ext = np.vstack([2 * control[0] - control[1], control, 2 * control[-1] - control[-2]])
    p0, p1, p2, p3 = (ext[k : k + len(control) - 1, None, :] for k in range(4))
    t = np.linspace(0.0, 1.0, per_segment, endpoint=False)[None, :, None]
    curve = 0.5 * (
        2 * p1 + (p2 - p0) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t**2 + (3 * p1 - p0 - 3 * p2 + p3) * t**3
    )
    return np.vstack([curve.reshape(-1, 3), control[-1:]])


def object_clearances(hs: HouseholdScene, points: NDArray[np.float64]) -> dict[str, float]:
    """Smallest signed distance (metres) from ``points`` ``(N, 3)`` to each object, by name."""
    sd = hs.scene.signed_distances(points)
    return {name: float(sd[:, j].min()) for j, name in enumerate(hs.scene.names)}


def _speeds(rng: np.random.Generator, n: int, cfg: PathConfig) -> NDArray[np.float64]:
    """A cruise speed with smooth ramps at both ends and a gentle ripple, strictly positive."""
    s = np.linspace(0.0, 1.0, n)
    cruise = rng.uniform(*cfg.cruise_speed_mps)
    ramp = rng.uniform(0.1, 0.3)
    t = np.clip(np.minimum(s, 1.0 - s) / ramp, 0.0, 1.0)
    envelope = 0.3 + 0.7 * t * t * (3.0 - 2.0 * t)  # smoothstep from 30 % to full speed
    ripple = 1.0 + rng.uniform(0.0, 0.15) * np.sin(2 * np.pi * (rng.uniform(0.5, 2.0) * s + rng.uniform()))
    return cruise * envelope * ripple


def _draw(rng: np.random.Generator, hs: HouseholdScene, cfg: PathConfig) -> NDArray[np.float64]:
    long_axis = int(rng.random() < 0.3)  # mostly along the table's long side
    along, across = hs.table_axes[long_axis], hs.table_axes[1 - long_axis]
    half_along, half_across = hs.table_half[long_axis], hs.table_half[1 - long_axis]
    sign = 1.0 if rng.random() < 0.5 else -1.0
    ends = []
    for side in (-sign, sign):
        offset = side * (half_along + rng.uniform(*cfg.overshoot_m)) * along
        offset = offset + rng.uniform(-0.8, 0.8) * half_across * across
        ends.append(hs.table_center + offset + np.array([0.0, 0.0, rng.uniform(*cfg.height_m)]))
    start, goal = ends
    candidates = list(hs.tabletop) + list(hs.overhead)
    k = min(int(rng.integers(*cfg.via_objects)), len(candidates))
    chosen = [int(i) for i in rng.choice(len(candidates), size=k, replace=False)] if k else []
    axis = goal - start
    lateral = np.array([-axis[1], axis[0], 0.0]) / float(np.hypot(axis[0], axis[1]))  # z × axis
    bands = rng.choice(len(cfg.clearance_bands_m), size=k, p=cfg.clearance_band_p)
    clearances = [float(rng.uniform(*cfg.clearance_bands_m[int(b)])) for b in bands]
    vias = _via_points(rng, hs, [candidates[int(i)] for i in chosen], lateral, clearances)
    vias.sort(key=lambda p: float((p - start) @ axis))
    control = np.vstack([start, *vias, goal])
    keep = np.concatenate([[True], np.linalg.norm(np.diff(control, axis=0), axis=1) > 1e-6])
    dense = _catmull_rom(control[keep], 64)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
    n = int(rng.integers(*cfg.waypoints))
    s = np.linspace(0.0, arc[-1], n)
    return np.column_stack([np.interp(s, arc, dense[:, j]) for j in range(3)])


def _valid(hs: HouseholdScene, positions: NDArray[np.float64], cfg: PathConfig) -> bool:
    # check the segments too, not only the waypoints: 4 samples per segment (< 1 cm apart)
    t = np.linspace(0.0, 1.0, 4, endpoint=False)
    dense = positions[:-1, None, :] * (1 - t)[None, :, None] + positions[1:, None, :] * t[None, :, None]
    dense = np.vstack([dense.reshape(-1, 3), positions[-1:]])
    if float(dense[:, 2].min()) < hs.top_z + cfg.min_height_m:
        return False
    return bool(hs.scene.signed_distances(dense).min() >= cfg.min_clearance_m)


def initial_path(rng: np.random.Generator, hs: HouseholdScene, cfg: PathConfig) -> NDArray[np.float64]:
    """Waypoints ``(N, 4)`` ``[x, y, z, v]`` (metres, m/s) passing among the scene's objects.

    Falls back to a straight pass just above the tallest tabletop object when no drawn path keeps its
    clearance (very rare).
    """
    for _ in range(cfg.attempts):
        positions = np.round(_draw(rng, hs, cfg), cfg.decimals)
        if _valid(hs, positions, cfg):
            break
    else:
        top = max(
            [hs.top_z]
            + [
                float(hs.scene.object(n).position[2] + hs.scene.object(n).primitive.bounding_radius())
                for n in hs.tabletop
            ]
        )
        n = int(rng.integers(*cfg.waypoints))
        a = hs.table_center - 1.2 * hs.table_half[0] * hs.table_axes[0]
        b = hs.table_center + 1.2 * hs.table_half[0] * hs.table_axes[0]
        positions = np.round(np.linspace(a, b, n) + np.array([0.0, 0.0, top - hs.top_z + 0.05]), cfg.decimals)
    return np.column_stack([positions, np.round(_speeds(rng, len(positions), cfg), cfg.decimals)])
