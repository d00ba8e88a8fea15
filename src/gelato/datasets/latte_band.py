"""LaTTe's ground truth: an elastic band relaxed under a force field (the generator's hot loop).

The input trajectory ``p⁰`` (40 waypoints ``[x, y, z, v]``, normalised units) relaxes for ``steps``
explicit Euler steps with waypoint 0 pinned and the end free::

    p_i ← p_i + L̄ · (F_ext + F_wp + F_self + F_ang)_i          i = 1 .. N−1

with ``L̄`` the mean spacing of consecutive input waypoints (xyz) and

* ``F_self,i = −k_self (p_i − p⁰_i)``                       pull back to the original point;
* ``F_wp``: for each segment ``j`` with length ``l_j`` (``l⁰_j`` originally) and unit vector ``ê_j``
  from ``p_j`` to ``p_{j+1}``, ``−k_wp (l_j − l⁰_j) ê_j`` on ``p_{j+1}`` and the opposite on ``p_j``;
* ``F_ang,i = k_ang (c_i − c⁰_i)`` for interior points, ``c_i = (p_{i+1} − p_{i−1})/2 − (p_i − p_{i−1})``;
* ``F_ext`` by change type, with ``u_i`` the unit vector from the object to ``p_i`` and ``d_i`` its
  distance, recomputed every step:
  distance: ``k_dist · s · w · u_i`` where ``r_min < d_i < R`` (else 0);
  cartesian: ``k_cart · direction`` on every waypoint.

A speed command moves no position, so its per-step change ``Δv_i = k_speed · L̄ · s · w · max(0, 1 − d_i/R)``
(``i ≥ 1``, a linear cone kernel; 1 everywhere for a global command) accumulates in closed form to
``steps`` times that. Forces act on xyz only; the speed channel has no restoring force.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = [
    "FORCE_CARTESIAN",
    "FORCE_DISTANCE",
    "FORCE_NONE",
    "FORCE_SPEED",
    "FORCE_SPEED_GLOBAL",
    "BandConstants",
    "mean_spacing",
    "relax_band",
]

FORCE_DISTANCE = 0
FORCE_CARTESIAN = 1
FORCE_SPEED = 2
FORCE_SPEED_GLOBAL = 3
FORCE_NONE = 4


@dataclass(frozen=True)
class BandConstants:
    """The reference generator's constants (unitless: the data live in normalised coordinates)."""

    steps: int = 1000  #: explicit Euler steps
    k_self: float = 0.05  #: pull back to the original waypoint
    k_wp: float = 0.1  #: segment-length springs
    k_ang: float = 0.5  #: second-difference (bending) springs
    k_dist: float = 0.005  #: radial push of a distance command (equilibrium ≈ k_dist / k_self = 0.1)
    k_cart: float = 0.004  #: uniform push of a cartesian command (≈ 0.07 after 1000 steps)
    k_speed: float = 0.01  #: speed change per step, times L̄ (10 L̄ over 1000 steps at the object)
    r_min: float = 0.05  #: waypoints nearer the object than this get no distance force (a defect)


def mean_spacing(waypoints: NDArray[np.float64]) -> float:
    """``L̄``: mean xyz distance between consecutive waypoints of ``(N, 4)`` rows."""
    return float(np.linalg.norm(np.diff(waypoints[:, :3], axis=0), axis=1).mean())


@njit(cache=True)
def _relax_positions(
    p0: NDArray[np.float64],
    kind: int,
    obj: NDArray[np.float64],
    sw: float,
    radius: float,
    direction: NDArray[np.float64],
    r_min: float,
    steps: int,
    step: float,
    k_self: float,
    k_wp: float,
    k_ang: float,
    k_dist: float,
    k_cart: float,
) -> NDArray[np.float64]:
    n = p0.shape[0]
    p = p0.copy()
    q = p0.copy()
    rest = np.empty(n - 1)
    for j in range(n - 1):
        rest[j] = np.sqrt(((p0[j + 1] - p0[j]) ** 2).sum())
    bend0 = np.zeros((n, 3))
    for i in range(1, n - 1):
        for k in range(3):
            bend0[i, k] = 0.5 * (p0[i + 1, k] + p0[i - 1, k]) - p0[i, k]
    spring = np.empty((n - 1, 3))  # F_wp of segment j on its far end p_{j+1} (the near end gets −)
    for _ in range(steps):
        for j in range(n - 1):
            e0 = p[j + 1, 0] - p[j, 0]
            e1 = p[j + 1, 1] - p[j, 1]
            e2 = p[j + 1, 2] - p[j, 2]
            length = np.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
            g = -k_wp * (length - rest[j]) / length if length > 1e-12 else 0.0
            spring[j, 0] = g * e0
            spring[j, 1] = g * e1
            spring[j, 2] = g * e2
        for i in range(1, n):  # waypoint 0 is pinned
            ext0 = ext1 = ext2 = 0.0
            if kind == 0:
                u0 = p[i, 0] - obj[0]
                u1 = p[i, 1] - obj[1]
                u2 = p[i, 2] - obj[2]
                d = np.sqrt(u0 * u0 + u1 * u1 + u2 * u2)
                if d > r_min and d < radius and d > 1e-12:
                    g = k_dist * sw / d
                    ext0, ext1, ext2 = g * u0, g * u1, g * u2
            elif kind == 1:
                ext0, ext1, ext2 = k_cart * direction[0], k_cart * direction[1], k_cart * direction[2]
            for k in range(3):
                f = -k_self * (p[i, k] - p0[i, k]) + spring[i - 1, k]
                if i < n - 1:
                    f -= spring[i, k]
                    f += k_ang * (0.5 * (p[i + 1, k] + p[i - 1, k]) - p[i, k] - bend0[i, k])
                q[i, k] = p[i, k] + step * (f + (ext0 if k == 0 else ext1 if k == 1 else ext2))
        p, q = q, p
    return p


def relax_band(
    waypoints: NDArray[np.float64],
    kind: int,
    *,
    obj: NDArray[np.float64] | None = None,
    sign: float = 1.0,
    weight: float = 1.0,
    radius: float = 0.6,
    direction: NDArray[np.float64] | None = None,
    constants: BandConstants = BandConstants(),  # frozen, so a shared default is safe
) -> NDArray[np.float64]:
    """The ground-truth modified trajectory of one LaTTe command.

    Args:
        waypoints: ``(N, 4)`` input rows ``[x, y, z, v]`` (unshifted speeds).
        kind: one of ``FORCE_DISTANCE``, ``FORCE_CARTESIAN``, ``FORCE_SPEED``, ``FORCE_SPEED_GLOBAL``,
            ``FORCE_NONE``.
        obj: ``(3,)`` the point object (distance and local speed commands).
        sign: ``s``: −1 closer / slower, +1 farther / faster.
        weight: ``w``, the intensity weight (0.7, 1.0, 1.5).
        radius: ``R``, the locality radius.
        direction: ``(3,)`` unit push of a cartesian command.
        constants: the band's constants.

    Returns:
        ``(N, 4)`` modified rows; waypoint 0 is unchanged.
    """
    wp = np.ascontiguousarray(waypoints, dtype=np.float64)
    out = wp.copy()
    step = mean_spacing(wp)
    c = constants
    if kind in (FORCE_DISTANCE, FORCE_CARTESIAN):
        o = np.zeros(3) if obj is None else np.asarray(obj, dtype=np.float64)
        dvec = np.zeros(3) if direction is None else np.asarray(direction, dtype=np.float64)
        out[:, :3] = _relax_positions(
            np.ascontiguousarray(wp[:, :3]),
            kind,
            o,
            sign * weight,
            radius,
            dvec,
            c.r_min,
            c.steps,
            step,
            c.k_self,
            c.k_wp,
            c.k_ang,
            c.k_dist,
            c.k_cart,
        )
    elif kind in (FORCE_SPEED, FORCE_SPEED_GLOBAL):
        if kind == FORCE_SPEED:
            d = np.linalg.norm(wp[1:, :3] - np.asarray(obj, dtype=np.float64), axis=1)
            cone = np.maximum(0.0, 1.0 - d / radius)
        else:
            cone = np.ones(len(wp) - 1)
        # Δv per step = k_speed · L̄ · s · w · cone, unchanged over the steps (positions stay put)
        out[1:, 3] += c.steps * c.k_speed * step * sign * weight * cone
    return out
