"""LaTTe's initial trajectories and point objects (normalised units, not metres).

A 3-D lattice random walk (``N`` unit steps along ±x, ±y or ±z) with a parallel 1-D speed walk (−1, 0,
+1 with probabilities 1/6, 4/6, 1/6) is smoothed twice: an interpolating cubic B-spline through the walk
is sampled at ``n_int`` points, and a second cubic spline through those is sampled at 40 waypoints.
Positions are then normalised with one scale for all axes, ``p' = (p − min_axis) / max_range · 0.6 − 0.3``
(every axis starts at −0.3, the longest spans [−0.3, 0.3]); speeds are min-max scaled to exactly
[−0.3, 0.3].

Ranges follow the facts page: N ~ U{50..99}, n_int ~ U{3..14}. (The reference code passes
``N=[50, 100]``, ``n_int=[3, 15]``; reading them as closed ranges instead changes the copy-the-input MSE
by about 1 %, within its sampling noise, and lengthens the mean spacing ``L̄`` from 0.047 to 0.048.)

A cubic spline needs four distinct points, so a draw of ``n_int = 3``, or one whose resampled points
coincide (the walk revisits a lattice point exactly there), cannot be smoothed a second time; as with the
reference generator, where scipy refuses such a draw, it is redrawn (the effective ``n_int`` is
``U{4..14}``, and ``L̄ ≈ 0.047`` as in the reference; a quadratic spline for 3 points would give 0.045).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import interpolate

__all__ = ["LatteShapeConfig", "initial_trajectory", "point_objects"]

_UNIT_STEPS = np.array(
    [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=np.float64
)
_SPEED_STEPS = np.array([-1.0, 0.0, 1.0])
_SPEED_STEP_P = np.array([1.0, 4.0, 1.0]) / 6.0


@dataclass(frozen=True)
class LatteShapeConfig:
    """Sizes of LaTTe's synthetic scenes (closed integer ranges ``[low, high]``)."""

    walk_steps: tuple[int, int] = (50, 99)  #: random-walk length N ~ U{50..99}
    intermediate_points: tuple[int, int] = (3, 14)  #: n_int ~ U{3..14} (3 is redrawn, see module doc)
    n_waypoints: int = 40
    half_extent: float = 0.3  #: the box [−0.3, 0.3]³ (margin 0.4 of the unit cube)
    objects: tuple[int, int] = (2, 6)  #: 2–6 point objects


def _smooth(
    walk: NDArray[np.float64], speeds: NDArray[np.float64], n_int: int, n_out: int
) -> NDArray[np.float64] | None:
    """Two cubic-spline passes: walk -> ``n_int`` points -> ``n_out`` rows ``[x, y, z, v]`` (None: redraw)."""
    if n_int < 4:
        return None
    tck, u = interpolate.splprep(walk.T, s=0, k=3)
    u_int = np.linspace(0.0, 1.0, n_int)
    middle = np.column_stack(interpolate.splev(u_int, tck))
    if np.any(np.linalg.norm(np.diff(middle, axis=0), axis=1) < 1e-9):
        return None
    v_middle = interpolate.splev(u_int, interpolate.splrep(u, speeds, k=3, s=0))
    tck2, u2 = interpolate.splprep(middle.T, s=0, k=3)
    u_out = np.linspace(0.0, 1.0, n_out)
    positions = np.column_stack(interpolate.splev(u_out, tck2))
    v_out = interpolate.splev(u_out, interpolate.splrep(u2, v_middle, k=3, s=0))
    return np.column_stack([positions, v_out])


def _normalise(rows: NDArray[np.float64], half_extent: float) -> NDArray[np.float64]:
    out = rows.copy()
    low = rows[:, :3].min(axis=0)
    scale = float((rows[:, :3].max(axis=0) - low).max())
    out[:, :3] = (rows[:, :3] - low) / scale * (2.0 * half_extent) - half_extent
    v = rows[:, 3]
    span = float(v.max() - v.min())
    out[:, 3] = (v - v.min()) / span * (2.0 * half_extent) - half_extent if span > 1e-12 else 0.0
    return out


def initial_trajectory(rng: np.random.Generator, config: LatteShapeConfig) -> NDArray[np.float64]:
    """One initial trajectory ``(n_waypoints, 4)``, normalised; deterministic for the generator's state."""
    while True:
        n_steps = int(rng.integers(*config.walk_steps, endpoint=True))
        steps = _UNIT_STEPS[rng.integers(0, len(_UNIT_STEPS), n_steps)]
        walk = np.vstack([np.zeros(3), np.cumsum(steps, axis=0)])
        speeds = np.concatenate([[0.0], np.cumsum(rng.choice(_SPEED_STEPS, size=n_steps, p=_SPEED_STEP_P))])
        n_int = int(rng.integers(*config.intermediate_points, endpoint=True))
        rows = _smooth(walk, speeds, n_int, config.n_waypoints)
        if rows is not None:
            return _normalise(rows, config.half_extent)


def point_objects(rng: np.random.Generator, config: LatteShapeConfig) -> NDArray[np.float64]:
    """``(M, 3)`` point objects, M ~ U{2..6}, uniform in the normalised box."""
    m = int(rng.integers(*config.objects, endpoint=True))
    h = config.half_extent
    return rng.uniform(-h, h, size=(m, 3))
