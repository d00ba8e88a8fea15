"""How far apart a path's waypoints are, measured so that neither the sampling nor its noise decides.

The terms that depend on waypoint spacing — the certified stage's smoothing (a discrete ``∫|b''|² ds``),
its speed smoothing (``∫|v'|² ds``), the course the smoothness checks measure — are written per length
with the spacings given here, so that the same request on the same path means the same at 50 or 5,000
waypoints.

A segment's own length is not the spacing of a recorded path: 1 mm of jitter at 1.3 mm spacing makes the
segments about twice as long as the path they sample (``sqrt(h² + 6 σ²)``), and the fourth power a
second difference is divided by would turn that into a smoothing sixteen times too weak. The spacing is
therefore a **chord over a window**: ``|p_{i+K} - p_{i-K}| / 2K``, the window about ``window_m`` long, so
that the noise is divided by the window's length and a slow stretch of a recording (waypoints bunched
where the hand moved slowly) still reads as dense.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "COURSE_SPACING_M",
    "course_points",
    "local_spacing",
    "measured_course",
    "thinned_length",
    "turning_angles",
]

Array = NDArray[np.float64]

#: the window over which :func:`local_spacing` measures a chord, metres.
SPACING_WINDOW_M = 0.02


def thinned_length(positions: ArrayLike, points: int = 200) -> float:
    """The length of the path through about ``points`` of its waypoints (the ends kept), metres: the
    course's length, which jitter between the kept waypoints does not inflate."""
    p = np.asarray(positions, dtype=np.float64)
    n = len(p)
    if n < 2:
        return 0.0
    step = max(1, n // points)
    thinned = p[::step]
    if (n - 1) % step:
        thinned = np.vstack([thinned, p[-1:]])
    return float(np.linalg.norm(np.diff(thinned, axis=0), axis=1).sum())


def local_spacing(positions: ArrayLike, window_m: float = SPACING_WINDOW_M, floor: float = 0.25) -> Array:
    """``(N,)`` the spacing of the path at each waypoint, metres: the chord across ``±K`` waypoints over
    ``2K``, with ``K`` the half window (``window_m / 2`` over the mean spacing, at least 1; clipped at the
    ends), and never below ``floor`` times the mean spacing (a recording at rest bunches waypoints in one
    place: they then count as closely spaced, not as infinitely so). A path of no length: all zeros.

    On an evenly sampled straight line every entry is the segment length; on a curve the chord makes it
    a little shorter, by ``1 - (κ w)² / 24`` over a window ``w`` (0.2 % for a 10 cm radius).
    """
    p = np.asarray(positions, dtype=np.float64)
    n = len(p)
    if n < 2:
        return np.zeros(n)
    mean = thinned_length(p) / (n - 1)
    if mean <= 0.0:
        return np.zeros(n)
    k = max(1, round(0.5 * window_m / mean))
    index = np.arange(n)
    lo, hi = np.maximum(index - k, 0), np.minimum(index + k, n - 1)
    d = p[hi] - p[lo]
    chord = np.sqrt((d * d).sum(axis=1)) / (hi - lo)
    return np.maximum(chord, floor * mean)


# -- the course: the path as the smoothness checks (and the edits that look for turns) see it ------
COURSE_SPACING_M = 0.02


def course_points(positions: Array, spacing_m: float = COURSE_SPACING_M) -> int:
    """How many points :func:`measured_course` keeps of ``positions`` (``len(positions)``: all of them)."""
    n = len(positions)
    if n <= 3:
        return n
    length = thinned_length(positions)  # from a thinned copy: jitter does not inflate it
    target = max(3, int(np.ceil(length / spacing_m)) + 1)
    return n if n <= 1.5 * target else target


def course_runs(n: int, points: int) -> list[NDArray[np.int64]]:
    """The waypoint indices averaged into each point of :func:`measured_course` of an ``n``-waypoint path at
    ``points`` points: the ends alone, the inner waypoints in consecutive runs (every index its own run when
    ``points >= n``). Its points are linear in the waypoints — the certified stage's rows on the course."""
    if points >= n or n <= 3:
        return [np.array([i], dtype=np.int64) for i in range(n)]
    m, k = n - 2, points - 2
    sizes = np.full(k, m // k)
    sizes[: m % k] += 1
    starts = 1 + np.concatenate([[0], np.cumsum(sizes)[:-1]])
    inner = [np.arange(a, a + b, dtype=np.int64) for a, b in zip(starts, sizes, strict=True)]
    return [np.array([0], dtype=np.int64), *inner, np.array([n - 1], dtype=np.int64)]


def measured_course(positions: Array, points: int | None = None) -> Array:
    """The path as the smoothness checks see it: a dense path averaged in consecutive runs of waypoints to
    ``points`` points (:func:`course_points`: about one per 2 cm), the ends kept exactly; a path already
    that coarse, as it is.

    The checks measure the path, not its sampling or its noise: a bending energy summed at 5,000
    waypoints charges millimetre jitter ``theta^2 / h`` at ``h = 0.3 mm``, and a curve that looks smooth
    at 100 waypoints has sharper vertices at 1,500 than its coarse polyline shows. Averaging runs of
    waypoints (by index, with the count of the *original*, so that an original and a modified path are
    split alike) keeps the course and divides the noise by the square root of the run length.
    """
    n = len(positions)
    target = course_points(positions) if points is None else points
    if target >= n or n <= 3:
        return positions
    # the runs of np.array_split(range(1, n - 1), target - 2): the first (n - 2) % (target - 2) one longer
    m, k = n - 2, target - 2
    sizes = np.full(k, m // k)
    sizes[: m % k] += 1
    starts = 1 + np.concatenate([[0], np.cumsum(sizes)[:-1]])
    inner = np.asarray(positions[1 : n - 1], dtype=np.float64)
    means = np.add.reduceat(inner, starts - 1, axis=0) / sizes[:, None]
    return np.vstack([positions[:1], means, positions[-1:]])


def turning_angles(positions: Array) -> Array:
    """``(N,)`` the turning angle (rad) at each waypoint: 0 at the ends and beside a zero-length segment."""
    seg = np.diff(positions, axis=0)
    length = np.linalg.norm(seg, axis=1)
    out = np.zeros(len(positions))
    if len(seg) < 2:
        return out
    ok = (length[:-1] > 1e-12) & (length[1:] > 1e-12)
    cos = np.sum(seg[:-1] * seg[1:], axis=1) / np.where(ok, length[:-1] * length[1:], 1.0)
    out[1:-1] = np.where(ok, np.arccos(np.clip(cos, -1.0, 1.0)), 0.0)
    return out
