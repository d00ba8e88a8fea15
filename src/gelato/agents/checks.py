"""The observer's constraint checks: one function per constraint type, in the table :data:`CHECKS`.

Each check compares the original and the modified trajectory (same waypoints, index by index) and
returns one :class:`~gelato.agents.verdict.Check` for the constraint's direction and one per metric
field it carries. Distances are signed distances to the target's **surface** (``Scene.query``), never to
its centre.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from gelato.agents.footprint import line_interval
from gelato.agents.verdict import Check, ObserverConfig
from gelato.agents.whole_path import check_endpoint, check_profile
from gelato.constraints import (
    AboveBelowConstraint,
    CartesianConstraint,
    ConstraintRecord,
    DistanceConstraint,
    SpeedConstraint,
)
from gelato.scene import Scene

__all__ = ["CHECKS", "CheckKind", "Observation"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Observation:
    """Everything a check needs, computed once per call of the observer.

    Attributes:
        original: ``(N, 4)`` waypoints ``[x, y, z, v]`` before, metres and m/s.
        modified: ``(N, 4)`` waypoints after, same N.
        scene: the objects and direction words.
        config: thresholds and tolerances.
        constraints: all constraints of the command (a check may look at the others).
        sd_original: ``(N, M)`` signed distance of each original waypoint to each object's surface.
        sd_modified: ``(N, M)`` the same for the modified waypoints.
    """

    original: Array
    modified: Array
    scene: Scene
    config: ObserverConfig
    constraints: tuple[ConstraintRecord, ...]
    sd_original: Array = field(repr=False)
    sd_modified: Array = field(repr=False)

    def distance_to(self, target: str, which: str) -> Array:
        """``(N,)`` signed distance (m) of the ``which`` ("original"/"modified") waypoints to ``target``."""
        sd = self.sd_original if which == "original" else self.sd_modified
        return sd[:, self.scene.index(target)]

    def nearest(self, distances: Array) -> NDArray[np.int64]:
        """Indices of the ``config.nearest_waypoints`` smallest distances (all of them when N is smaller)."""
        k = min(self.config.nearest_waypoints, len(distances))
        return np.argsort(distances, kind="stable")[:k].astype(np.int64)

    def speed_zone(self, c: SpeedConstraint) -> NDArray[np.bool_]:
        """``(N,)`` waypoints whose speed constraint ``c`` may change: all without a target."""
        if not c.target:
            return np.ones(len(self.modified), dtype=bool)
        d = self.distance_to(c.target, "modified")
        reach = (
            c.within + self.config.within_transition_m
            if c.within is not None
            else self.config.speed_influence_m
        )
        zone = d <= reach
        zone[self.nearest(d)] = True
        return zone


CheckFn = Callable[[Any, int, Observation], list[Check]]


class CheckKind(NamedTuple):
    """A constraint type's check and what the constraint may change ("positions" or "speeds")."""

    check: CheckFn
    changes: str


def _mean(values: Array) -> float:
    return float(np.mean(values)) if values.size else float("nan")


# -- distance ---------------------------------------------------------------------------------------
def check_distance(c: DistanceConstraint, index: int, obs: Observation) -> list[Check]:
    """Mean distance of the nearest waypoints to the target's surface, plus ``min_distance``/``max_distance``.

    closer:  ``before - after >= I * min(d_change, f * (before - floor))`` where ``floor`` is the safety
             margin (or ``min_distance``) the path may not cross — the room left to get closer; with a
             ``max_distance`` at most ``before - max_distance``;
    farther: ``after - before >= I * d_change``, with a ``min_distance`` at most ``min_distance -
             min_i d0_i``.
    A metric target is the request: the change asked for is no more than it needs (and at least 0:
    "closer" never passes a path that moved away). At intensity 0 — a bound to keep, not a move to make,
    as the session carries an earlier turn — the threshold may go below 0: where the original meets the
    bound with room to spare the mean may give back that room, never more than the bound's own check
    allows.
    ``min_distance`` holds at every waypoint; ``max_distance`` at each of the nearest waypoints.
    """
    cfg = obs.config
    d0, d1 = obs.distance_to(c.target, "original"), obs.distance_to(c.target, "modified")
    n0, n1 = obs.nearest(d0), obs.nearest(d1)
    before, after = _mean(d0[n0]), _mean(d1[n1])
    k = len(n1)
    measure = f"mean distance of the {k} waypoints nearest the surface of {c.target!r} (m)"
    if c.direction == "closer":
        floor = max(cfg.margin_m, c.min_distance or 0.0)
        threshold = c.intensity * min(
            cfg.distance_change_m, cfg.distance_headroom_fraction * max(before - floor, 0.0)
        )
        if c.max_distance is not None:
            room = before - c.max_distance
            threshold = min(threshold, room if c.intensity == 0 else max(room, 0.0))
        passed, rule = before - after >= threshold - 1e-12, "before - after >= threshold"
    else:
        threshold = c.intensity * cfg.distance_change_m
        if c.min_distance is not None:  # the metric target is the request: no more than it is needed
            room = c.min_distance - float(d0.min())
            threshold = min(threshold, room if c.intensity == 0 else max(room, 0.0))
        passed, rule = after - before >= threshold - 1e-12, "after - before >= threshold"
    checks = [Check(index, "distance", bool(passed), measure, before, after, threshold, rule)]
    tol = cfg.metric_tolerance_m
    if c.min_distance is not None:
        worst = int(np.argmin(d1))
        checks.append(
            Check(
                index,
                "min_distance",
                bool(d1[worst] >= c.min_distance - tol),
                f"smallest distance of any waypoint to the surface of {c.target!r} (m)",
                float(d0.min()),
                float(d1[worst]),
                c.min_distance,
                f"after >= threshold - {tol:g}",
                f"waypoint {worst}",
            )
        )
    if c.max_distance is not None:
        worst = int(n1[np.argmax(d1[n1])])
        checks.append(
            Check(
                index,
                "max_distance",
                bool(d1[worst] <= c.max_distance + tol),
                f"largest distance among the {k} waypoints nearest the surface of {c.target!r} (m)",
                float(d0[n0].max()),
                float(d1[worst]),
                c.max_distance,
                f"after <= threshold + {tol:g}",
                f"waypoint {worst}",
            )
        )
    return checks


# -- cartesian --------------------------------------------------------------------------------------
def _cartesian_affected(c: CartesianConstraint, obs: Observation) -> tuple[NDArray[np.int64], str]:
    n = len(obs.original)
    if not c.target:
        start = 1 if obs.config.fixed_start and n > 1 else 0
        return np.arange(start, n, dtype=np.int64), "all waypoints after the start"
    d0 = obs.distance_to(c.target, "original")
    zone = d0 <= obs.config.cartesian_influence_m
    zone[obs.nearest(d0)] = True
    return np.flatnonzero(zone).astype(np.int64), (
        f"{int(zone.sum())} waypoints within {obs.config.cartesian_influence_m:g} m of {c.target!r} "
        "(or nearest it)"
    )


def check_cartesian(c: CartesianConstraint, index: int, obs: Observation) -> list[Check]:
    """Displacement along the direction word ``u`` over the affected waypoints, plus ``amount``.

    direction: ``mean(p_mod . u) - mean(p_orig . u) >= I * c_change`` (capped at half the amount);
    amount:    ``|max_i (p_mod_i - p_orig_i) . u - amount| <= max(tol, f * amount)``.
    """
    cfg = obs.config
    u = obs.scene.axes.direction(c.direction)
    idx, which = _cartesian_affected(c, obs)
    s0, s1 = obs.original[idx, :3] @ u, obs.modified[idx, :3] @ u
    before, after = _mean(s0), _mean(s1)
    threshold = c.intensity * cfg.cartesian_change_m
    if c.amount is not None:
        threshold = min(threshold, 0.5 * c.amount)
    checks = [
        Check(
            index,
            "cartesian",
            bool(after - before >= threshold - 1e-12),
            f"mean position along {c.direction!r} of the affected waypoints (m)",
            before,
            after,
            threshold,
            "after - before >= threshold",
            which,
        )
    ]
    if c.amount is not None:
        shift = s1 - s0
        i = int(np.argmax(shift))
        tol = max(cfg.amount_tolerance_m, cfg.amount_tolerance_fraction * c.amount)
        checks.append(
            Check(
                index,
                "amount",
                bool(abs(shift[i] - c.amount) <= tol),
                f"largest displacement along {c.direction!r} (m)",
                0.0,
                float(shift[i]),
                c.amount,
                f"|after - threshold| <= {tol:g}",
                f"waypoint {int(idx[i])}; {which}",
            )
        )
    return checks


# -- speed ------------------------------------------------------------------------------------------
def _speed_waypoints(c: SpeedConstraint, obs: Observation) -> tuple[NDArray[np.int64], str, bool]:
    """Indices of the waypoints a speed constraint is judged on, their description, and whether the
    nearest waypoints stand in because none lies within ``within``."""
    if not c.target:
        return np.arange(len(obs.modified), dtype=np.int64), "the whole path", False
    d = obs.distance_to(c.target, "modified")
    if c.within is not None:
        idx = np.flatnonzero(d <= c.within).astype(np.int64)
        if len(idx):
            return idx, f"the {len(idx)} waypoints within {c.within:g} m of {c.target!r}", False
    near = obs.nearest(d)
    which = f"the {len(near)} waypoints nearest {c.target!r}"
    if c.within is not None:
        which += f" (none within {c.within:g} m; the nearest is {float(d.min()):.3g} m away)"
    return near, which, c.within is not None


def check_speed(c: SpeedConstraint, index: int, obs: Observation) -> list[Check]:
    """Speed change near the target (or along the whole path), plus ``factor`` and ``within``.

    The waypoints are those within ``within`` of the target's surface when given, else the nearest
    ones, else (no target) all; zones use the modified positions, where the robot really is.
    direction: ``mean(v_mod) / mean(v_orig)`` at most ``1 - I * f`` (slower) or at least ``1 + I * f``;
    factor:    every waypoint's ``v_mod / v_orig`` within ``tol * factor`` of ``factor`` (vacuous when
               no waypoint lies within ``within``: the direction is then checked at the nearest ones);
    within:    beyond ``within + transition`` (and outside every other speed zone) speeds unchanged.
    """
    cfg = obs.config
    v0, v1 = obs.original[:, 3], obs.modified[:, 3]
    idx, which, stand_in = _speed_waypoints(c, obs)
    before, after = _mean(v0[idx]), _mean(v1[idx])
    ratio = after / max(before, cfg.speed_floor_mps)
    threshold = c.intensity * cfg.speed_change_fraction
    if c.factor is not None:  # an exact factor closer to 1 than the default change still counts
        threshold = min(threshold, 0.5 * abs(1.0 - c.factor))
    if c.direction == "slower":
        passed, rule = ratio <= 1.0 - threshold + 1e-12, "after / before <= 1 - threshold"
    else:
        passed, rule = ratio >= 1.0 + threshold - 1e-12, "after / before >= 1 + threshold"
    measure = f"mean speed over {which} (m/s)"
    checks = [
        Check(index, "speed", bool(passed), measure, before, after, threshold, rule, f"ratio {ratio:.3f}")
    ]
    if c.factor is not None:
        checks.append(_factor(c, index, obs, np.zeros(0, np.int64) if stand_in else idx, which))
    if c.target and c.within is not None:
        checks.append(_outside_unchanged(c, index, obs, idx))
    return checks


def _factor(c: SpeedConstraint, index: int, obs: Observation, idx: NDArray[np.int64], which: str) -> Check:
    assert c.factor is not None
    v0, v1 = obs.original[:, 3], obs.modified[:, 3]
    tol = obs.config.factor_tolerance_fraction * c.factor
    moving = idx[v0[idx] >= obs.config.speed_floor_mps]
    measure = f"speed ratio farthest from the factor over {which}"
    rule = f"|after - threshold| <= {tol:.3g}"
    if len(moving) == 0:
        why = "no waypoint within the range" if len(idx) == 0 else "no moving waypoint to compare"
        return Check(
            index, "factor", True, measure, 1.0, float("nan"), c.factor, rule, f"{why}: nothing to scale"
        )
    ratios = v1[moving] / v0[moving]
    worst = int(np.argmax(np.abs(ratios - c.factor)))
    value = float(ratios[worst])
    return Check(
        index, "factor", abs(value - c.factor) <= tol, measure, 1.0, value, c.factor, rule,
        f"waypoint {int(moving[worst])}",
    )  # fmt: skip


def _outside_unchanged(c: SpeedConstraint, index: int, obs: Observation, judged: NDArray[np.int64]) -> Check:
    cfg = obs.config
    v0, v1 = obs.original[:, 3], obs.modified[:, 3]
    assert c.target is not None and c.within is not None
    outside = obs.distance_to(c.target, "modified") > c.within + cfg.within_transition_m
    outside[judged] = False  # the waypoints the change is judged on (the nearest, when none is within)
    for other in obs.constraints:
        if isinstance(other, SpeedConstraint) and other is not c:
            outside &= ~obs.speed_zone(other)
    allowed = np.maximum(cfg.speed_tolerance_mps, cfg.speed_tolerance_fraction * v0)
    excess = np.where(outside, np.abs(v1 - v0) - allowed, -np.inf)
    worst = int(np.argmax(excess))
    passed = not outside.any() or excess[worst] <= 0.0
    return Check(
        index,
        "within",
        bool(passed),
        f"largest speed change beyond {c.within + cfg.within_transition_m:g} m of {c.target!r} (m/s)",
        0.0,
        float(abs(v1[worst] - v0[worst])) if outside.any() else 0.0,
        float(allowed[worst]),
        "after <= threshold",
        f"{int(outside.sum())} waypoints outside; worst waypoint {worst}",
    )


# -- above / below ----------------------------------------------------------------------------------
def _height_over_footprint(
    points: Array, c: AboveBelowConstraint, obs: Observation
) -> tuple[NDArray[np.int64], Array]:
    """Indices ``(K,)`` of the points over (under) the target's footprint and their clearance ``(K,)``, m.

    above: height of the point over the top surface under it, ``-t_exit``; below: depth under the bottom
    surface, ``t_enter`` (the line is ``p + t * up``).
    """
    interval = line_interval(obs.scene.object(c.target).primitive, points, obs.scene.axes.up)
    idx = np.flatnonzero(interval.hit).astype(np.int64)
    gap = -interval.t_exit[idx] if c.type == "above" else interval.t_enter[idx]
    return idx, gap


def check_above_below(c: AboveBelowConstraint, index: int, obs: Observation) -> list[Check]:
    """Every waypoint over the target's footprint stays ``clearance`` above its top (or below its bottom).

    ``clearance`` defaults to ``I * above_clearance_m``; at least one waypoint must pass over the footprint.
    """
    cfg = obs.config
    required = c.clearance if c.clearance is not None else c.intensity * cfg.above_clearance_m
    n = len(obs.original)
    idx, gap = _height_over_footprint(np.vstack([obs.original[:, :3], obs.modified[:, :3]]), c, obs)
    idx0, gap0 = idx[idx < n], gap[idx < n]
    idx1, gap1 = idx[idx >= n] - n, gap[idx >= n]
    before = float(gap0.min()) if len(idx0) else float("nan")
    after = float(gap1.min()) if len(idx1) else float("nan")
    side = "top" if c.type == "above" else "bottom"
    word = "above" if c.type == "above" else "below"
    if len(idx1) == 0:
        detail = f"no waypoint passes {'over' if c.type == 'above' else 'under'} {c.target!r}"
    else:
        lowest = int(idx1[np.argmin(gap1)])
        detail = f"{len(idx1)} waypoints over the footprint; lowest margin at waypoint {lowest}"
    tol = cfg.metric_tolerance_m if c.clearance is not None else 0.0
    passed = len(idx1) > 0 and after >= required - tol
    return [
        Check(
            index,
            c.type,
            bool(passed),
            f"smallest height {word} the {side} of {c.target!r} over its footprint (m)",
            before,
            after,
            required,
            "after >= threshold" + (f" - {tol:g}" if tol else ""),
            detail,
        )
    ]


#: constraint ``type`` -> its check and what it may change: the one table of that dispatch.
CHECKS: dict[str, CheckKind] = {
    "distance": CheckKind(check_distance, "positions"),
    "cartesian": CheckKind(check_cartesian, "positions"),
    "speed": CheckKind(check_speed, "speeds"),
    "above": CheckKind(check_above_below, "positions"),
    "below": CheckKind(check_above_below, "positions"),
    "endpoint": CheckKind(check_endpoint, "positions"),
    "profile": CheckKind(check_profile, "speeds"),
}
