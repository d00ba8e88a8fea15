"""Numbers measured on one (original, result) pair: LaTTe's metrics, deviation, and the speed zone.

* :func:`latte_metrics` — LaTTe's four numbers of a prediction against a ground truth, over waypoints
  ``1 .. N−1`` (waypoint 0 is the robot's position and never changes): MSE and MAE over every element,
  the discrete Fréchet distance and the cumulative DTW (:mod:`gelato.evaluation.kernels`), in 4-D
  ``[x, y, z, v]`` and separately for xyz and speed.
* :func:`deviation` — how far the result moved from the original (positions in metres, speeds in m/s).
* :func:`speed_zone_share` — for a speed constraint with a target, the share of the intended region
  (waypoints within the zone of the target's real *surface*) whose speed actually changed.

All trajectories are ``(N, 4)`` rows ``[x, y, z, v]`` in the scene frame; units are the dataset's
(metres and m/s for DS.1–3, LaTTe's normalised units for ``latte``).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import ValidationError
from gelato.evaluation.kernels import discrete_frechet, dtw_cumulative
from gelato.scene import Scene

__all__ = ["LATTE_METRICS", "deviation", "latte_metrics", "speed_zone_share"]

#: the keys of :func:`latte_metrics`, in report order
LATTE_METRICS: tuple[str, ...] = (
    "mse", "mae", "dfd", "dtw",
    "mse_xyz", "mae_xyz", "dfd_xyz", "dtw_xyz",
    "mse_speed", "mae_speed", "dfd_speed", "dtw_speed",
)  # fmt: skip

Array = NDArray[np.float64]


def _pair(prediction: ArrayLike, truth: ArrayLike) -> tuple[Array, Array]:
    p = np.ascontiguousarray(np.asarray(prediction, dtype=np.float64))
    t = np.ascontiguousarray(np.asarray(truth, dtype=np.float64))
    if p.ndim != 2 or p.shape[1] != 4 or p.shape != t.shape:
        raise ValidationError(
            f"LaTTe metrics compare two (N, 4) trajectories of the same length; got {p.shape} and {t.shape}"
        )
    return p, t


def latte_metrics(prediction: ArrayLike, truth: ArrayLike, start: int = 1) -> dict[str, float]:
    """LaTTe's metrics of ``prediction`` against ``truth`` over waypoints ``start .. N−1``.

    Args:
        prediction: ``(N, 4)`` the method's result ``[x, y, z, v]``.
        truth: ``(N, 4)`` the ground truth, in the same units and with the same speed shift.
        start: the first waypoint compared (LaTTe: 1, waypoint 0 is fixed).

    Returns:
        ``mse``, ``mae`` (over all ``4 (N − start)`` elements), ``dfd`` (discrete Fréchet distance) and
        ``dtw`` (cumulative DTW) in 4-D, and the same with suffix ``_xyz`` (positions only) and
        ``_speed`` (the speed channel only).
    """
    p, t = _pair(prediction, truth)
    p, t = p[start:], t[start:]
    out: dict[str, float] = {}
    for suffix, cols in (("", slice(0, 4)), ("_xyz", slice(0, 3)), ("_speed", slice(3, 4))):
        a, b = np.ascontiguousarray(p[:, cols]), np.ascontiguousarray(t[:, cols])
        err = a - b
        out["mse" + suffix] = float(np.mean(err * err))
        out["mae" + suffix] = float(np.mean(np.abs(err)))
        out["dfd" + suffix] = discrete_frechet(a, b)
        out["dtw" + suffix] = dtw_cumulative(a, b)
    return {k: out[k] for k in LATTE_METRICS}


def deviation(original: ArrayLike, modified: ArrayLike) -> dict[str, float]:
    """How much ``modified`` differs from ``original`` (both ``(N, 4)``).

    Returns:
        ``deviation_rms`` and ``deviation_max`` (position change per waypoint, RMS and largest, in the
        positions' units) and ``speed_change_rms`` (RMS speed change, speed units).
    """
    w0, w1 = _pair(original, modified)
    step = np.linalg.norm(w1[:, :3] - w0[:, :3], axis=1)
    return {
        "deviation_rms": float(np.sqrt(np.mean(step * step))),
        "deviation_max": float(step.max()) if len(step) else 0.0,
        "speed_change_rms": float(np.sqrt(np.mean((w1[:, 3] - w0[:, 3]) ** 2))),
    }


def speed_zone_share(
    original: ArrayLike,
    modified: ArrayLike,
    scene: Scene,
    constraint: Mapping[str, Any],
    *,
    zone_m: float = 0.15,
    change_fraction: float = 0.05,
) -> float | None:
    """Share of the intended speed zone where the speed actually changed (the paper's Fig. "geo", right).

    The intended zone is the waypoints of the original path within ``within`` (when the constraint
    gives it) or ``zone_m`` of the target's real surface — for a table, all along the table, not only
    near its centre. A waypoint counts as changed when ``|v_mod / v_orig − 1| >= change_fraction``.

    Args:
        original, modified: ``(N, 4)`` trajectories.
        scene: the real primitives.
        constraint: a speed constraint dict with a ``target``.
        zone_m: the zone without ``within`` (the observer's ``speed_influence_m``), metres.
        change_fraction: the smallest relative change that counts.

    Returns:
        The share in [0, 1], or None when the constraint has no target or no waypoint lies in the zone.
    """
    target = constraint.get("target")
    if constraint.get("type") != "speed" or not target:
        return None
    w0, w1 = _pair(original, modified)
    d = scene.signed_distances(w0[:, :3])[:, scene.index(str(target))]
    within = constraint.get("within")
    zone = d <= (float(within) if within is not None else zone_m)
    moving = np.abs(w0[:, 3]) > 1e-9
    zone &= moving
    if not zone.any():
        return None
    ratio = w1[zone, 3] / w0[zone, 3]
    return float(np.mean(np.abs(ratio - 1.0) >= change_fraction))
