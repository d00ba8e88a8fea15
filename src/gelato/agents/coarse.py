"""The coarse stage: a long path the rounds could not reshape is reshaped at a coarse resolution.

The elastic band smooths a change over a few waypoints per iteration, so on a long path (1,000
waypoints) a local pull against a global one — "go higher" while staying near a bowl — leaves a narrow
dip that the smoothness check refuses, in every agent and every round. The same command on a resampled
copy of ~100 waypoints bends over a length ten times longer. The stage therefore

1. resamples the original at evenly spaced arc length (:func:`resample`; all four channels),
2. runs the agents, the planner and the certified stage on that copy (the caller's orchestration),
3. lifts each successful coarse result back: the original plus the coarse change of position (times
   the coarse factor of speed), interpolated over the arc length with a monotone cubic (PCHIP,
   :func:`lift`) — smooth, and with no overshoot between the coarse waypoints (a change never swings
   past its neighbours towards an object),
4. lets the observer judge the lifted path **at the full resolution**, against the full original.

Nothing is taken on trust from the coarse copy: a lifted path that fails any check at full resolution
(safety, smoothness, a constraint) is just another failed attempt. A channel the coarse result left
unchanged is unchanged in the lifted one (a speed-only command still moves no waypoint); the ends follow
the coarse ends exactly.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from gelato.trajectory import Trajectory
from gelato.trajectory.spacing import COURSE_SPACING_M, local_spacing

__all__ = ["arc_parameter", "course_average", "lift", "resample"]

Array = NDArray[np.float64]


def arc_parameter(waypoints: Array) -> Array:
    """``(N,)`` the arc length of each waypoint as a fraction of the path's, 0 to 1 (the index fraction
    for a path of no length).

    The arc length is that of the path, not of its noise: each step is the mean of the two waypoints'
    spacings (:func:`gelato.trajectory.spacing.local_spacing`, a chord over about 2 cm), so 1 mm of
    jitter at 1.3 mm spacing does not make the steps uneven — the change lifted onto them would be as
    jittery as the steps (a 0.8 m detour lifted onto raw segment lengths kinks by 3 mm)."""
    n = len(waypoints)
    h = local_spacing(waypoints[:, :3])
    if n < 2 or not np.all(h > 0.0):
        return np.linspace(0.0, 1.0, n)
    length = np.concatenate([[0.0], np.cumsum(0.5 * (h[:-1] + h[1:]))])
    return length / length[-1]  # exactly 1 at the end: the last waypoint gets the coarse end's change


def resample(trajectory: Trajectory, n: int) -> tuple[Trajectory, Array, Array]:
    """The path at ``n`` waypoints evenly spaced in arc length, with ``(u_fine, u_coarse)``: the arc
    parameters of the original's and the copy's waypoints."""
    if n < 3:
        raise ValueError(f"a coarse path needs at least 3 waypoints, got {n}")
    fine = trajectory.waypoints
    u_fine = arc_parameter(fine)
    u_coarse = np.linspace(0.0, 1.0, n)
    path = fine.copy()
    path[:, :3] = course_average(fine[:, :3])
    coarse = np.column_stack([np.interp(u_coarse, u_fine, path[:, k]) for k in range(fine.shape[1])])
    return Trajectory(coarse), u_fine, u_coarse


def course_average(positions: Array, window_m: float = COURSE_SPACING_M) -> Array:
    """``positions`` averaged over a window of about ``window_m`` of arc (a centred running mean of
    ``2K + 1`` waypoints, ``K`` half the window over the mean spacing, narrowed at the ends; the ends
    exact). The course the checks measure (:func:`gelato.trajectory.spacing.measured_course`), sampled
    at every waypoint: a copy taken from it holds the path, not its jitter — 1 mm of noise on every
    waypoint of a 500-point recording left each coarse waypoint 1 mm off, a turn of several degrees at
    the copy's 1.5 cm spacing that its smoothness check counted as the path's. A path sparser than the
    window comes back as it is; the lift adds the coarse *change* to the full path, so what the average
    cuts off a corner is never lost."""
    p = np.asarray(positions, dtype=np.float64)
    n = len(p)
    if n < 3:
        return p.copy()
    mean = float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum()) / (n - 1)
    half = round(0.5 * window_m / mean) if mean > 0.0 else 0
    if half < 1:
        return p.copy()
    csum = np.vstack([np.zeros((1, 3)), np.cumsum(p, axis=0)])
    i = np.arange(n)
    k = np.minimum(np.minimum(i, n - 1 - i), half)  # symmetric windows: no pull towards one side at an end
    out = (csum[i + k + 1] - csum[i - k]) / (2 * k + 1)[:, None]
    out[[0, -1]] = p[[0, -1]]  # bitwise: the sums' rounding would move them by 1e-14
    return out


def lift(
    original: Trajectory, coarse_before: Trajectory, coarse_after: Trajectory, u_fine: Array, u_coarse: Array
) -> Trajectory:
    """The original plus the coarse change, interpolated at ``u_fine``.

    Positions get the change ``after - before``; the speed gets the factor ``A(u) / B(u)``, where
    ``A`` and ``B`` interpolate the coarse speeds after and before (speeds change by factors, and a
    factor keeps a slow waypoint slow and above zero); where ``B`` is 0 (a path that starts or stops at
    rest) the change ``A - B`` is added instead, clipped at 0. Each is a monotone piecewise cubic
    through the coarse values (scipy's PCHIP): smooth, through every coarse value, never beyond its
    neighbours. A channel the coarse result left unchanged stays bitwise as it was.
    """
    from scipy.interpolate import PchipInterpolator

    before, after = coarse_before.waypoints, coarse_after.waypoints
    fine = original.waypoints.copy()
    for k in range(3):
        change = after[:, k] - before[:, k]
        if np.any(change != 0.0):
            fine[:, k] += PchipInterpolator(u_coarse, change)(u_fine)
    if np.any(after[:, 3] != before[:, 3]):
        a = PchipInterpolator(u_coarse, after[:, 3])(u_fine)
        b = PchipInterpolator(u_coarse, before[:, 3])(u_fine)
        moving = b > 1e-12
        fine[:, 3] = np.where(
            moving,
            fine[:, 3] * np.divide(a, b, out=np.ones_like(a), where=moving),
            np.maximum(fine[:, 3] + a - b, 0.0),
        )
    return Trajectory(fine)
