"""Time stamps of recorded paths: what is accepted, and the speeds they give.

A recording (a ROS 2 bag, a JointTrajectory JSON, a CSV with a ``t`` column) gives one time stamp per
sample, in seconds. They are accepted when they are finite, never go backwards, do not all coincide and
hold no gap: no step longer than :data:`GAP_FACTOR` times the median of the positive steps (a recorder
that stopped for a while; the motion in between is unknown). Repeated stamps are accepted (drivers that
publish faster than their clock ticks, duplicated messages).

Speeds are arc length over time, measured at the resolution of :data:`SPEED_WINDOW_S`: the samples are
thinned so that the kept ones lie at least one window apart in time (the first and the last always
kept), segment ``k`` of the thinned path moves at ``v_k = L_k / Δt_k``, a kept sample at the mean of
its two segments' (an end at its segment's), and every sample takes the speed interpolated at its own
time. Where the samples are at least half a window apart (a planner's path, a 10 Hz motion capture),
nothing is thinned and this is the plain ``L_k / Δt_k`` of each segment. On a dense recording the
window keeps millimetre jitter out of the speeds — at 1 kHz, 1 mm of noise on every sample would add
about 1 m/s to a per-sample ``L / Δt`` — and repeated stamps take no part in it.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import InputError

__all__ = ["GAP_FACTOR", "SPEED_WINDOW_S", "check_stamps", "speeds_from_stamps"]

#: a step between two stamps longer than this many times the median positive step is a gap.
GAP_FACTOR = 10.0

#: the time resolution of speeds from time stamps, seconds.
SPEED_WINDOW_S = 0.05


def check_stamps(times_s: ArrayLike, source: str, what: str = "sample") -> NDArray[np.float64]:
    """The stamps ``(N,)`` as float64 seconds, or one sentence on what is wrong with them.

    Args:
        times_s: one stamp per sample, seconds.
        source: the file (and topic) the stamps come from, for the message.
        what: what one stamp belongs to in the message ("sample", "point", "message", "row").

    Raises:
        InputError: a NaN or infinite stamp, a stamp before its predecessor, all stamps equal, or a
            gap (a step longer than :data:`GAP_FACTOR` times the median positive step).
    """
    t = np.asarray(times_s, dtype=np.float64).reshape(-1)
    bad = ~np.isfinite(t)
    if bad.any():
        raise InputError(f"{source}: {what} {int(np.argmax(bad))} has a NaN or infinite time stamp")
    if len(t) < 2:
        return t
    dt = np.diff(t)
    back = dt < 0.0
    if back.any():
        k = int(np.argmax(back))
        raise InputError(
            f"{source}: the time stamps go backwards at {what} {k + 1} ({t[k + 1]:.9g} s after "
            f"{t[k]:.9g} s); stamps must not decrease"
        )
    positive = dt[dt > 0.0]
    if not len(positive):
        raise InputError(
            f"{source}: every {what} has the same time stamp ({t[0]:.9g} s); speeds come from the stamps, "
            "so they must increase"
        )
    median = float(np.median(positive))
    gap = dt > GAP_FACTOR * median
    if gap.any():
        k = int(np.argmax(gap))
        raise InputError(
            f"{source}: a gap in the recording: {dt[k]:.3g} s between {what}s {k} and {k + 1} "
            f"({t[k]:.9g} s and {t[k + 1]:.9g} s), more than {GAP_FACTOR:g} times the median step of "
            f"{median:.3g} s; cut the recording there or record it again"
        )
    return t


def _thinned(times_s: NDArray[np.float64], window_s: float) -> NDArray[np.intp]:
    """Indices of samples at least ``window_s`` apart in time, the first and the last included."""
    keep = [0]
    last = times_s[0]
    reach = window_s * (1.0 - 1e-6)  # samples exactly one window apart (20 Hz for 0.05 s) are all kept
    for j in range(1, len(times_s)):
        if times_s[j] - last >= reach:
            keep.append(j)
            last = times_s[j]
    end = len(times_s) - 1
    if keep[-1] != end:
        if len(keep) > 1 and times_s[end] - times_s[keep[-1]] < 0.5 * window_s:
            keep[-1] = end  # a short last piece joins the one before
        else:
            keep.append(end)
    return np.asarray(keep, dtype=np.intp)


def speeds_from_stamps(
    positions: ArrayLike, times_s: ArrayLike, window_s: float = SPEED_WINDOW_S
) -> NDArray[np.float64]:
    """Speeds ``(N,)`` m/s of a path ``(N, 3)`` metres sampled at ``times_s`` ``(N,)`` seconds.

    The stamps must be valid (:func:`check_stamps`). See the module's docstring for the formula; with
    ``window_s = 0`` it is the plain ``L_k / Δt_k`` per segment (repeated stamps then not allowed).
    A sample that is moving never gets speed 0 on both ends of a segment it travels (that segment
    would take forever): such a pair takes the segment's own ``L / Δt``.
    """
    p = np.asarray(positions, dtype=np.float64)
    t = np.asarray(times_s, dtype=np.float64)
    keep = _thinned(t, window_s) if window_s > 0 else np.arange(len(t))
    lengths = np.linalg.norm(np.diff(p[keep], axis=0), axis=1)
    segment = lengths / np.diff(t[keep])
    at_kept = np.concatenate([segment[:1], 0.5 * (segment[:-1] + segment[1:]), segment[-1:]])
    speeds = np.interp(t, t[keep], at_kept)
    fine = np.linalg.norm(np.diff(p, axis=0), axis=1)
    stuck = (fine > 0.0) & (speeds[:-1] <= 0.0) & (speeds[1:] <= 0.0)
    if stuck.any():
        dt = np.diff(t)
        for k in np.flatnonzero(stuck):
            v = fine[k] / dt[k] if dt[k] > 0 else float(segment.max())
            speeds[k] = max(speeds[k], v)
            speeds[k + 1] = max(speeds[k + 1], v)
    return speeds
