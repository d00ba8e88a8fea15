"""Edits of the path as a whole: a moved end, a speed profile (outside the compiled loop).

Both are explicit, not forces:

* **endpoint** — before the iterations the named end ``e`` is displaced by ``d`` (the amount along the
  direction word, or to ``standoff`` metres outside the target along the normal at the end's closest
  point), and every waypoint by ``w_i d`` with ``w_i = smoothstep(s_i)`` (the goal; ``s_i`` the arc
  length fraction) or ``smoothstep(1 - s_i)`` (the start): the other end stays, the path in between
  follows smoothly, and Algorithm 1 then runs from the edited path (its ``F_self`` holds the edit).
* **profile** — after the iterations the speed channel is multiplied by ``g(s)``: ``accelerate`` ramps
  ``g`` from 1 to ``F = default_faster_factor^I`` over the last ``profile_fraction`` of the path,
  ``decelerate`` from 1 to ``S = default_slower_factor^I`` (to 0 with ``stop``, as a running minimum so
  no speed rises on the way), ``start_slow`` from ``S`` up to 1 over the first part; ``constant`` sets
  every speed to the given one, else to the mean speed.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["apply_endpoint", "apply_profile", "arc_fraction", "smoothstep"]

Array = NDArray[np.float64]


def smoothstep(x: Array) -> Array:
    """``3x^2 - 2x^3`` on ``[0, 1]`` (0 below, 1 above)."""
    t = np.clip(x, 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def arc_fraction(positions: Array) -> Array:
    """``(N,)`` arc length from the start as a fraction of the whole (zeros for a single point)."""
    seg = np.linalg.norm(np.diff(positions, axis=0), axis=1)
    arc = np.concatenate([[0.0], np.cumsum(seg)])
    return arc / arc[-1] if arc[-1] > 0.0 else np.zeros(len(positions))


def apply_endpoint(positions: Array, field: Any, scene: Any) -> Array:
    """Positions ``(N, 3)`` with the end of ``field`` (an endpoint :class:`~gelato.engine.fields.Field`)
    moved and the rest following (see the module)."""
    rec = field.constraint
    p = np.array(positions, dtype=np.float64)
    e = 0 if rec.end == "start" else len(p) - 1
    if field.target_index >= 0:
        q = scene.query(p[e : e + 1])
        closest = q.closest_points[0, field.target_index]
        normal = q.normals[0, field.target_index]
        shift = closest + field.goal_m * normal - p[e]
    else:
        shift = field.amount_m * np.asarray(field.direction, dtype=np.float64)
    s = arc_fraction(p)
    weight = smoothstep(s if rec.end == "goal" else 1.0 - s)
    return p + weight[:, None] * shift


def apply_profile(speeds: Array, positions: Array, field: Any, fraction: float) -> Array:
    """Speeds ``(N,)`` after the profile of ``field`` (see the module), on the path ``positions``."""
    rec = field.constraint
    v = np.array(speeds, dtype=np.float64)
    if rec.kind == "constant":
        return np.full_like(v, rec.speed if rec.speed is not None else float(np.mean(v)))
    s = arc_fraction(positions)
    if rec.kind == "start_slow":
        g = field.speed_factor + (1.0 - field.speed_factor) * smoothstep(s / fraction)
        return v * g
    ramp = smoothstep((s - (1.0 - fraction)) / fraction)
    if rec.kind == "accelerate":
        return v * (1.0 + (field.speed_factor - 1.0) * ramp)
    end = 0.0 if rec.stop else field.speed_factor
    out = v * (1.0 - (1.0 - end) * ramp)
    if rec.stop:  # to a stop: no speed rises on the way down
        stretch = s >= 1.0 - fraction
        out[stretch] = np.minimum.accumulate(out[stretch])
        out[-1] = 0.0
    return out
