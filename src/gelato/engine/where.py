"""Where on the path: an event or a condition as a waypoint mask (issue #21; docs/edits.md).

One helper for every edit that names a part of the path — the engine's edits, the observer's checks and
the certified stage's rows all take their waypoints from here, so that "after passing the bowl" or "in
the sharp turns" means the same waypoints to the one that changes the path and the one that judges it.

* **events**: the closest approach to an object (:func:`closest_approach`) and the waypoints after it or
  until it (:func:`after`, :func:`until`); the first waypoint within a distance (:func:`first_within`)
  and where the path first *comes* that near (:func:`first_entry`);
* **zones**: the waypoints within a distance of an object's surface (:func:`within`);
* **conditions of the path itself**, measured per length on chords of 3 cm either side of a waypoint so
  that neither the sampling nor its jitter decides: rising / falling segments (:func:`climbing`), turns
  sharper than an angle (:func:`turning`).

Every function takes the path's positions ``(N, 3)`` and returns ``(N,)`` booleans (or an index); the
positions are the path the condition is read on (the original, for the edits and the checks alike).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.trajectory.spacing import thinned_length

__all__ = [
    "after",
    "arc_distance",
    "arc_length",
    "climbing",
    "closest_approach",
    "course_slopes",
    "course_turns",
    "first_entry",
    "first_within",
    "near_arc",
    "turning",
    "until",
    "within",
]

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]

#: a segment climbs (drops) when its course rises (falls) more steeply than this, degrees.
CLIMB_ANGLE_DEG = 5.0
#: a turn's zone: the waypoints within this much arc length of it, metres.
TURN_REACH_M = 0.05
#: slopes and turns are read on chords this long either side of a waypoint, metres.
WINDOW_M = 0.03


def _positions(positions: ArrayLike) -> Array:
    p = np.asarray(positions, dtype=np.float64)
    if p.ndim != 2 or p.shape[1] < 3:
        raise ValueError(f"positions must be (N, 3), got shape {p.shape}")
    return p[:, :3]


def arc_length(positions: ArrayLike) -> Array:
    """``(N,)`` the arc length from the start to each waypoint, metres."""
    p = _positions(positions)
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    return np.concatenate([[0.0], np.cumsum(seg)])


def _distances(scene: Any, target: str, positions: Array, distances: ArrayLike | None = None) -> Array:
    if distances is not None:  # the caller's signed distances to ``target`` (N,), already computed
        return np.asarray(distances, dtype=np.float64)
    return np.asarray(scene.signed_distances(positions)[:, scene.index(target)], dtype=np.float64)


def closest_approach(
    scene: Any, target: str, positions: ArrayLike, distances: ArrayLike | None = None
) -> int:
    """The waypoint where the path comes nearest ``target``'s surface (the first of equals): the moment
    the path "passes" it. ``distances``: the path's signed distances to ``target`` when already known."""
    return int(np.argmin(_distances(scene, target, _positions(positions), distances)))


def after(scene: Any, target: str, positions: ArrayLike, distances: ArrayLike | None = None) -> Mask:
    """The waypoints after the closest approach to ``target`` (not the approach itself)."""
    p = _positions(positions)
    mask = np.zeros(len(p), dtype=bool)
    mask[closest_approach(scene, target, p, distances) + 1 :] = True
    return mask


def until(scene: Any, target: str, positions: ArrayLike, distances: ArrayLike | None = None) -> Mask:
    """The waypoints up to and with the closest approach to ``target``."""
    p = _positions(positions)
    mask = np.zeros(len(p), dtype=bool)
    mask[: closest_approach(scene, target, p, distances) + 1] = True
    return mask


def within(scene: Any, target: str, positions: ArrayLike, distance_m: float) -> Mask:
    """The waypoints no farther than ``distance_m`` from ``target``'s surface."""
    return _distances(scene, target, _positions(positions)) <= distance_m


def first_within(scene: Any, target: str, positions: ArrayLike, distance_m: float) -> int | None:
    """The first waypoint within ``distance_m`` of ``target``'s surface; None when the path never comes
    that near."""
    hits = np.flatnonzero(within(scene, target, positions, distance_m))
    return int(hits[0]) if len(hits) else None


def first_entry(scene: Any, target: str, positions: ArrayLike, distance_m: float) -> int | None:
    """The first waypoint within ``distance_m`` of ``target``'s surface whose predecessor is not: where
    the path *comes* that near (a path that starts near it comes near when it returns after leaving);
    None when it never does (never that near, or near from the start and never leaving)."""
    inside = within(scene, target, positions, distance_m)
    hits = np.flatnonzero(inside[1:] & ~inside[:-1]) + 1
    return int(hits[0]) if len(hits) else None


def _window(p: Array, window_m: float) -> int:
    """Waypoints in ``window_m`` of path at its mean spacing (at least 1)."""
    n = len(p)
    mean = thinned_length(p) / max(n - 1, 1)
    return max(1, round(window_m / mean)) if mean > 0.0 else 1


def course_slopes(positions: ArrayLike, up: ArrayLike, window_m: float = WINDOW_M) -> Array:
    """``(N,)`` the slope of the path at each waypoint, radians above the horizontal (negative: falling):
    of the chord from ``window_m`` of path before it to ``window_m`` after (clipped at the ends), so a
    slope is read over a length, not between two jittered neighbours."""
    p = _positions(positions)
    n = len(p)
    if n < 2:
        return np.zeros(n)
    u = np.asarray(up, dtype=np.float64)
    u = u / np.linalg.norm(u)
    k = _window(p, window_m)
    index = np.arange(n)
    chord = p[np.clip(index + k, 0, n - 1)] - p[np.clip(index - k, 0, n - 1)]
    length = np.linalg.norm(chord, axis=1)
    return np.where(length > 1e-12, np.arcsin(np.clip(chord @ u / np.maximum(length, 1e-12), -1.0, 1.0)), 0.0)


def climbing(positions: ArrayLike, up: ArrayLike, rising: bool, angle_deg: float = CLIMB_ANGLE_DEG) -> Mask:
    """The waypoints on rising (``rising``) or falling segments: slope beyond ``angle_deg``."""
    slope = course_slopes(positions, up)
    limit = np.radians(angle_deg)
    return slope > limit if rising else slope < -limit


def course_turns(
    positions: ArrayLike,
    window_m: float = WINDOW_M,
    *,
    at: NDArray[np.int64] | None = None,
    k: int | None = None,
) -> Array:
    """``(N,)`` the turning angle at each waypoint, radians: between the chord from ``window_m`` of path
    before it to it and the chord from it to ``window_m`` after (0 at the ends, and where an end cuts
    either chord to fewer than half its waypoints: 0.3 mm of jitter on a 0.7 mm chord reads 30 deg, and
    is no turn). A corner reads its
    full angle at any spacing (the mean of a course run across it would split it in two); a smooth bend
    of radius ``R`` reads about ``2 window_m / R``; 1 mm of jitter moves a 3 cm chord by about 2 deg.

    ``at``: only those waypoints (``(K,)``; the same values as ``course_turns(positions)[at]``); ``k``:
    the chord's waypoint count when already known (the path's spacing does not change under a small
    edit: the smoothing of corners tries several widths on one path)."""
    p = _positions(positions)
    n = len(p)
    index = np.arange(n) if at is None else np.asarray(at, dtype=np.int64)
    out = np.zeros(len(index))
    if n < 3:
        return out
    k = _window(p, window_m) if k is None else k
    here = p[index]
    # (np.maximum / np.minimum rather than np.clip, and sums of squares rather than norms: this runs
    # for every width the smoothing of corners tries, and numpy's per-call overhead is most of its cost)
    a = here - p[np.maximum(index - k, 0)]
    b = p[np.minimum(index + k, n - 1)] - here
    la2, lb2 = (a * a).sum(axis=1), (b * b).sum(axis=1)
    # a chord an end cuts to fewer than half its waypoints (a few of a dense recording) measures the
    # recording's jitter, not a turn
    half = (k + 1) // 2
    ok = (la2 > 1e-24) & (lb2 > 1e-24) & (index >= half) & (index <= n - 1 - half)
    cos = (a * b).sum(axis=1)[ok] / np.sqrt(la2[ok] * lb2[ok])
    out[ok] = np.arccos(np.minimum(np.maximum(cos, -1.0), 1.0))
    return out


def arc_distance(positions: ArrayLike, seeds: Mask) -> Array:
    """``(N,)`` the arc length (m) from each waypoint to the nearest ``seeds`` waypoint (0 on a seed,
    inf without seeds); O(N log N)."""
    s = arc_length(positions)
    at = s[np.flatnonzero(np.asarray(seeds, dtype=bool))]
    if not len(at):
        return np.full(len(s), np.inf)
    j = np.clip(np.searchsorted(at, s), 1, len(at)) - 1  # the seed at or before, and the one after
    k = np.minimum(j + 1, len(at) - 1)
    return np.minimum(np.abs(s - at[j]), np.abs(s - at[k]))


def near_arc(positions: ArrayLike, seeds: Mask, reach_m: float) -> Mask:
    """The waypoints within ``reach_m`` of arc length of any ``seeds`` waypoint."""
    return arc_distance(positions, seeds) <= reach_m


def turning(positions: ArrayLike, angle_deg: float, reach_m: float = TURN_REACH_M) -> Mask:
    """The waypoints within ``reach_m`` of arc of a turn sharper than ``angle_deg``
    (:func:`course_turns`)."""
    sharp = course_turns(positions) > np.radians(angle_deg)
    return near_arc(positions, sharp, reach_m)
