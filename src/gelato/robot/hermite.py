"""The joint motion a trajectory controller runs between time-stamped points: cubic Hermite segments.

A joint trajectory of positions ``q_i`` and velocities ``q̇_i`` at times ``t_i`` (JOINTS.json, a ROS
``JointTrajectory`` without accelerations) is executed as one cubic per segment and joint; for segment
``i`` of length ``h = t_{i+1} − t_i`` and ``s = (t − t_i)/h``::

    q(t) = (2s³ − 3s² + 1) q_i + (s³ − 2s² + s) h q̇_i + (−2s³ + 3s²) q_{i+1} + (s³ − s²) h q̇_{i+1}

Between its points this curve leaves the straight line in joint space. :func:`densify` samples it
finely enough that the straight lines between the samples stay within a stated distance of it:
on a sub-interval of length ``δ`` every joint's curve lies within ``δ²/8 · max|q̈_j|`` of its chord
(the linear interpolation error; ``q̈`` of a cubic is linear in time, so its largest magnitude on a
segment is at one of the segment's ends), and a point that joint ``j`` carries at most ``R_j`` from its
axis moves at most ``Σ_j R_j |Δq_j|`` between two configurations. The whole-arm check
(:meth:`gelato.robot.collision.ArmCollision.check_motion`) judges the chords and subtracts that bound.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import ValidationError

__all__ = ["DenseMotion", "densify", "hermite"]

Array = NDArray[np.float64]


def hermite(times_s: Array, q: Array, qd: Array, at_s: ArrayLike) -> tuple[Array, Array, Array]:
    """``q (K, dof)``, ``q̇``, ``q̈`` of the cubic Hermite curve through ``(times_s (N,), q (N, dof),
    qd (N, dof))`` at ``at_s (K,)``, clamped to the curve's span (held at its ends)."""
    t = np.clip(np.asarray(at_s, dtype=np.float64).reshape(-1), times_s[0], times_s[-1])
    i = np.clip(np.searchsorted(times_s, t, side="right") - 1, 0, len(times_s) - 2)
    h = np.maximum(times_s[i + 1] - times_s[i], 1e-12)[:, None]
    s = np.clip((t - times_s[i])[:, None] / h, 0.0, 1.0)
    p0, p1 = q[i], q[i + 1]
    m0, m1 = h * qd[i], h * qd[i + 1]
    s2, s3 = s * s, s * s * s
    pos = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1
    vel = (6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (6 * s - 6 * s2) * p1 + (3 * s2 - 2 * s) * m1
    vel /= h
    acc = ((12 * s - 6) * p0 + (6 * s - 4) * m0 + (6 - 12 * s) * p1 + (6 * s - 2) * m1) / (h * h)
    return pos, vel, acc


def end_accelerations(times_s: Array, q: Array, qd: Array) -> tuple[Array, Array]:
    """``(N − 1, dof)`` twice: each segment's ``q̈`` at its start and at its end."""
    h = np.maximum(np.diff(times_s), 1e-12)[:, None]
    dq = q[1:] - q[:-1]
    m0, m1 = h * qd[:-1], h * qd[1:]
    start = (6 * dq - 4 * m0 - 2 * m1) / (h * h)
    end = (-6 * dq + 2 * m0 + 4 * m1) / (h * h)
    return start, end


@dataclass(frozen=True)
class DenseMotion:
    """A Hermite motion sampled for judging by chords.

    Attributes:
        q_rad: ``(K, dof)`` the samples, the original points among them.
        knots: ``(N,)`` each original point's row in ``q_rad``.
        segment: ``(K − 1,)`` the original segment each chord lies in.
        deviation_rad: ``(K − 1, dof)`` per chord and joint, a bound on the curve's distance from it.
    """

    q_rad: Array
    knots: NDArray[np.int64]
    segment: NDArray[np.int64]
    deviation_rad: Array

    @property
    def added(self) -> int:
        """Samples added between the original points."""
        return len(self.q_rad) - len(self.knots)


def densify(
    times_s: ArrayLike,
    q_rad: ArrayLike,
    qd_radps: ArrayLike,
    reach_m: ArrayLike,
    tolerance_m: float,
    most_per_segment: int = 64,
    fine: ArrayLike | None = None,
) -> DenseMotion:
    """Sample the Hermite motion so that every chord stays within ``tolerance_m`` of the curve for a
    point ``reach_m (dof,)`` from the joint axes (the arm's largest ``R_j``; see the module), with at
    most ``most_per_segment`` chords per segment (then the deviation bound is larger, and says so).
    Only the segments ``fine (N − 1,)`` marks are sampled (None: all); the others keep one chord, with
    its deviation bound. Segments of zero duration keep their one chord (the curve there is the chord)."""
    t = np.asarray(times_s, dtype=np.float64).reshape(-1)
    q = np.asarray(q_rad, dtype=np.float64)
    qd = np.asarray(qd_radps, dtype=np.float64)
    reach = np.asarray(reach_m, dtype=np.float64).reshape(-1)
    if q.ndim != 2 or qd.shape != q.shape or len(t) != len(q) or len(t) < 2 or len(reach) != q.shape[1]:
        raise ValidationError(
            f"a Hermite motion needs (N, dof) positions and velocities at N >= 2 stamps, got {q.shape}, "
            f"{qd.shape}, {t.shape} and a reach of {reach.shape}"
        )
    if not tolerance_m > 0.0:
        raise ValidationError("densify: tolerance_m must be positive")
    h = np.diff(t)
    a0, a1 = end_accelerations(t, q, qd)
    peak = np.maximum(np.abs(a0), np.abs(a1))  # (N-1, dof): |q̈| on each segment is at most this
    peak = np.where(h[:, None] > 0.0, peak, 0.0)
    whole = h * h / 8.0 * (peak @ reach)  # the deviation bound with one chord per segment, metres
    parts = np.clip(np.ceil(np.sqrt(whole / tolerance_m)), 1, most_per_segment).astype(np.int64)
    parts = np.where(h > 0.0, parts, 1)
    if fine is not None:
        parts = np.where(np.asarray(fine, dtype=bool).reshape(-1), parts, 1)
    starts = np.concatenate([[0], np.cumsum(parts)])
    fractions = np.concatenate([np.arange(k) / k for k in parts])
    segment = np.repeat(np.arange(len(h)), parts)
    at = np.append(t[segment] + fractions * h[segment], t[-1])
    dense, _, _ = hermite(t, q, qd, at)
    knots = starts.astype(np.int64)
    dense[knots] = q  # the points themselves, exactly
    sub = (h / parts)[segment]
    deviation = (sub * sub / 8.0)[:, None] * peak[segment]
    return DenseMotion(dense, knots, segment.astype(np.int64), deviation)
