"""The observer's constraint checks: one function per constraint type, in the table :data:`CHECKS`.

Each check compares the original and the modified trajectory (same waypoints, index by index) and
returns one :class:`~gelato.agents.verdict.Check` for the constraint's direction and one per metric
field it carries. Distances are signed distances to the target's **surface** (``Scene.query``), never to
its centre.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from gelato.agents.footprint import line_interval
from gelato.agents.position_edit_checks import POSITION_CHECKS
from gelato.agents.speed_edit_checks import check_speed_edit, edit_cover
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
from gelato.trajectory.spacing import local_spacing

__all__ = ["CHECKS", "CheckKind", "Observation"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class Observation:
    """Everything a check needs, computed once per call of the observer.

    Attributes:
        original: ``(N, 4)`` waypoints ``[x, y, z, v]`` before, metres and m/s: the reference — the path
            given after the shape edits the command asks for (stop, extend, smooth_corners, pattern;
            ``edits``), the path itself without them.
        modified: ``(N, 4)`` waypoints after, same N.
        scene: the objects and direction words.
        config: thresholds and tolerances.
        constraints: all constraints of the command (a check may look at the others).
        sd_original: ``(N, M)`` signed distance of each original waypoint to each object's surface.
        sd_modified: ``(N, M)`` the same for the modified waypoints.
        edits: the shape edits' stages (:class:`gelato.agents.position_edit_checks.EditView`: the path
            as given and after each edit); None: computed when a check needs it.
    """

    original: Array
    modified: Array
    scene: Scene
    config: ObserverConfig
    constraints: tuple[ConstraintRecord, ...]
    sd_original: Array = field(repr=False)
    sd_modified: Array = field(repr=False)
    edits: Any = field(default=None, repr=False)

    @cached_property
    def arc_weights(self) -> Array:
        """``(N,)`` the length of the original path each waypoint stands for (m)."""
        return arc_weights(self.original[:, :3])

    def distance_to(self, target: str, which: str) -> Array:
        """``(N,)`` signed distance (m) of the ``which`` ("original"/"modified") waypoints to ``target``."""
        sd = self.sd_original if which == "original" else self.sd_modified
        return sd[:, self.scene.index(target)]

    @cached_property
    def spacing(self) -> Array:
        """``(N,)`` the original's spacing at each waypoint (m), robust to jitter
        (:func:`gelato.trajectory.spacing.local_spacing`): the length of path each waypoint stands for."""
        return local_spacing(self.original[:, :3])

    def nearest(self, distances: Array) -> NDArray[np.int64]:
        """The waypoints nearest a target (:func:`nearest_stretch`): the smallest ``distances`` that stand
        for ``config.nearest_length_m`` of the path, at least ``config.nearest_waypoints`` of them."""
        return nearest_stretch(distances, self.spacing, self.config)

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


def nearest_stretch(distances: Array, spacing: Array, config: ObserverConfig) -> NDArray[np.int64]:
    """Indices of the waypoints nearest a target, nearest first: the smallest ``distances`` until their
    ``spacing`` (the length of path each stands for) adds up to ``config.nearest_length_m``, and at least
    ``config.nearest_waypoints`` of them (all when N is smaller).

    Per length, not per waypoint (issue #20): "the five nearest waypoints" are 20 cm of a path sampled
    every 4 cm and 6 mm of the same path at 1,500 waypoints, where the mean of their distances measures
    one point of the path and its jitter. The nearest 20 cm are the same stretch at any density.
    """
    n = len(distances)
    order = np.argsort(distances, kind="stable")
    covered = np.cumsum(np.asarray(spacing, dtype=np.float64)[order])
    k = int(np.searchsorted(covered, config.nearest_length_m - 1e-12)) + 1
    k = min(max(k, config.nearest_waypoints), n)
    return order[:k].astype(np.int64)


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
def arc_weights(points: Array) -> Array:
    """``(N,)`` the length of path each waypoint stands for: half of each segment beside it (m).

    Shares of a path measured with these weights do not depend on how densely it is sampled.
    """
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1) if len(points) > 1 else np.zeros(0)
    w = np.zeros(len(points))
    w[:-1] += 0.5 * seg
    w[1:] += 0.5 * seg
    return w


def weighted_share(weights: Array, mask: NDArray[np.bool_]) -> float:
    """The share of ``weights`` where ``mask`` holds (a plain count share when all weights are 0)."""
    total = float(weights.sum())
    if len(mask) == 0:
        return 0.0
    return float(weights[mask].sum() / total) if total > 0.0 else float(mask.mean())


def _cartesian_affected(c: CartesianConstraint, obs: Observation) -> tuple[NDArray[np.int64], str]:
    """The part of the path a Cartesian constraint names.

    Without a target: all but the fixed start, except near the targets of the command's other
    position-changing constraints (the original's waypoints within ``cartesian_influence_m`` of them, or
    ``cartesian_transition_m`` beyond the path's nearest approach to a far one):
    there the more specific words win ("move to the front" beside "go over the bowl" behind the path);
    the whole path when they would leave nothing. With a target: the original's waypoints within
    ``cartesian_influence_m`` of it (at least the nearest)."""
    n = len(obs.original)
    cfg = obs.config
    if not c.target:
        start = 1 if cfg.fixed_start and n > 1 else 0
        part = np.zeros(n, dtype=bool)
        part[start:] = True
        rest = part.copy()
        for other in obs.constraints:
            target = getattr(other, "target", None)
            if other is c or not target or CHECKS[other.type].changes != "positions":
                continue
            if target in obs.scene.names:  # near it: within the influence, or the transition beyond
                d0 = obs.distance_to(target, "original")  # the nearest approach of a far target
                rest &= d0 > max(cfg.cartesian_influence_m, float(d0.min()) + cfg.cartesian_transition_m)
        if rest.any() and not rest[start:].all():
            return np.flatnonzero(rest).astype(np.int64), (
                f"the {int(rest.sum())} waypoints after the start away from the other constraints' targets"
            )
        return np.arange(start, n, dtype=np.int64), "all waypoints after the start"
    d0 = obs.distance_to(c.target, "original")
    zone = d0 <= obs.config.cartesian_influence_m
    zone[obs.nearest(d0)] = True
    return np.flatnonzero(zone).astype(np.int64), (
        f"{int(zone.sum())} waypoints within {obs.config.cartesian_influence_m:g} m of {c.target!r} "
        "(or nearest it)"
    )


def cartesian_far(c: CartesianConstraint, obs: Observation) -> NDArray[np.bool_]:
    """``(N,)`` the waypoints a targeted Cartesian change must leave on their course (``local``).

    Beyond ``cartesian_influence_m + cartesian_transition_m`` of the target (and at least the transition
    beyond the path's nearest approach). None when another constraint of the command changes positions:
    which change moved a waypoint cannot then be told apart (a path pulled 18 cm towards a bowl moves a
    wide stretch with it).
    """
    cfg = obs.config
    assert c.target is not None
    d0 = obs.distance_to(c.target, "original")
    if any(o is not c and CHECKS[o.type].changes == "positions" for o in obs.constraints):
        return np.zeros(len(d0), dtype=bool)
    reach = cfg.cartesian_influence_m + cfg.cartesian_transition_m
    return d0 > max(reach, float(d0.min()) + cfg.cartesian_transition_m)


def check_cartesian(c: CartesianConstraint, index: int, obs: Observation) -> list[Check]:
    """Displacement ``s_i = (p_mod_i - p_orig_i) . u`` of the named part ``P``, plus ``amount`` and ``local``.

    Shares are taken by the original's arc length (:func:`arc_weights`); ``rho = cartesian_share``.
    direction: ``mean_P(s) >= t`` and ``share_P(s_i >= t) >= rho``, ``t = I * c_change`` (at most half
               the amount): a few waypoints dipping is not a shift of the path;
    amount:    ``share_P(|s_i - amount| <= tol) >= rho`` and ``max_i s_i <= amount + tol`` on the whole path;
    local:     (with a target) beyond the transition, ``|s_i| <= max(local_tol, f * A)``.
    """
    cfg = obs.config
    u = obs.scene.axes.direction(c.direction)
    idx, which = _cartesian_affected(c, obs)
    shift_all = (obs.modified[:, :3] - obs.original[:, :3]) @ u
    s0, s1 = obs.original[idx, :3] @ u, obs.modified[idx, :3] @ u
    shift = shift_all[idx]
    weights = obs.arc_weights[idx]
    before, after = _mean(s0), _mean(s1)
    threshold = c.intensity * cfg.cartesian_change_m
    if c.amount is not None:
        threshold = min(threshold, 0.5 * c.amount)
    share = weighted_share(weights, shift >= threshold - 1e-12)
    checks = [
        Check(
            index,
            "cartesian",
            bool(after - before >= threshold - 1e-12 and share >= cfg.cartesian_share - 1e-12),
            f"mean position along {c.direction!r} of the affected waypoints (m)",
            before,
            after,
            threshold,
            f"after - before >= threshold, on at least {cfg.cartesian_share:.0%} of the part (by length)",
            f"{which}; {share:.0%} of it moved at least the threshold",
        )
    ]
    if c.amount is not None:
        tol = cfg.amount_tolerance(c.amount)
        moved = weighted_share(weights, np.abs(shift - c.amount) <= tol)
        top = int(np.argmax(shift_all))
        over = float(shift_all[top]) > c.amount + tol
        checks.append(
            Check(
                index,
                "amount",
                bool(moved >= cfg.cartesian_share - 1e-12 and not over),
                f"share of the named part (by length) moved {c.amount:g} m +- {tol:g} along {c.direction!r}",
                0.0,
                moved,
                cfg.cartesian_share,
                f"after >= threshold and no waypoint moved more than {c.amount + tol:g} m",
                f"{which}; largest displacement {float(shift_all[top]):.3g} m at waypoint {top}",
            )
        )
    if c.target:
        checks.append(_local(c, index, obs, float(shift.max()) if len(shift) else 0.0))
    return checks


def distance_to_polyline(points: Array, polyline: Array, block: int = 1 << 20) -> Array:
    """``(K,)`` distance (m) of each point ``(K, 3)`` from the polyline through ``(N, 3)`` vertices.

    Exact (every segment is tried), coordinate by coordinate on ``(K', N - 1)`` arrays — seven times
    faster than one ``einsum`` over ``(K', N - 1, 3)`` at N = 100 — in blocks of about ``block`` pairs."""
    if len(polyline) == 1:
        return np.linalg.norm(points - polyline[0], axis=1)
    a, ab = polyline[:-1], np.diff(polyline, axis=0)
    length2 = np.maximum((ab * ab).sum(axis=1), 1e-300)
    out = np.empty(len(points))
    chunk = max(1, block // max(len(a), 1))
    for k in range(0, len(points), chunk):
        p = points[k : k + chunk]
        q = [p[:, j : j + 1] - a[:, j] for j in range(3)]  # (K', N-1) each
        t = np.clip((q[0] * ab[:, 0] + q[1] * ab[:, 1] + q[2] * ab[:, 2]) / length2, 0.0, 1.0)
        gap2 = sum((q[j] - t * ab[:, j]) ** 2 for j in range(3))
        out[k : k + chunk] = np.sqrt(np.min(gap2, axis=1))
    return out


def _local(c: CartesianConstraint, index: int, obs: Observation, peak: float) -> Check:
    """Far from the target the path keeps its course: each far waypoint of the result lies within the
    allowance of the original *path* (a waypoint sliding along its own course has not moved the path)."""
    cfg = obs.config
    far = cartesian_far(c, obs)
    scale = c.amount if c.amount is not None else max(peak, 0.0)
    allowed = max(cfg.cartesian_local_tolerance_m, cfg.cartesian_local_fraction * scale)
    reach = cfg.cartesian_influence_m + cfg.cartesian_transition_m
    measure = f"largest distance from the original path farther than {reach:g} m from {c.target!r} (m)"
    if not far.any():
        detail = "not judged: no waypoint is far from it, or another constraint moves the path too"
        return Check(index, "local", True, measure, 0.0, 0.0, allowed, "after <= threshold", detail)
    idx = np.flatnonzero(far)
    gap = distance_to_polyline(obs.modified[idx, :3], obs.original[:, :3])
    worst = int(np.argmax(gap))
    return Check(
        index, "local", bool(gap[worst] <= allowed + 1e-12), measure, 0.0, float(gap[worst]), allowed,
        "after <= threshold", f"{len(idx)} waypoints far from it; worst waypoint {int(idx[worst])}",
    )  # fmt: skip


# -- speed ------------------------------------------------------------------------------------------
def _speed_waypoints(c: SpeedConstraint, obs: Observation) -> tuple[NDArray[np.int64], str, bool]:
    """Indices of the waypoints a speed constraint is judged on, their description, and whether its zone
    is empty (``within`` given and no waypoint of the modified path within it: nothing to judge on).

    A global change is judged outside the zones of the command's speed constraints with a target: the
    more specific words win there (the whole path when those zones cover it).
    """
    if not c.target:
        n = len(obs.modified)
        rest = np.ones(n, dtype=bool)
        for other in obs.constraints:
            if isinstance(other, SpeedConstraint) and other.target:
                rest &= ~obs.speed_zone(other)
        rest &= ~edit_cover(obs)  # the speed edits of parts of the path are more specific (issue #21)
        if rest.all() or not rest.any():
            return np.arange(n, dtype=np.int64), "the whole path", False
        return (
            np.flatnonzero(rest).astype(np.int64),
            (f"the {int(rest.sum())} waypoints outside the zones of the targeted speed changes"),
            False,
        )
    d = obs.distance_to(c.target, "modified")
    if c.within is not None:
        reach = c.within + obs.config.metric_tolerance_m
        idx = np.flatnonzero(d <= reach).astype(np.int64)
        if len(idx):
            return idx, f"the {len(idx)} waypoints within {c.within:g} m of {c.target!r}", False
        i = int(np.argmin(d))
        return (
            idx,
            (
                f"no waypoint within {c.within:g} m of {c.target!r}: the nearest approach is "
                f"{float(d[i]):.3g} m (waypoint {i})"
            ),
            True,
        )
    near = obs.nearest(d)
    return near, f"the {len(near)} waypoints nearest {c.target!r}", False


def check_speed(c: SpeedConstraint, index: int, obs: Observation) -> list[Check]:
    """Speed change near the target (or along the whole path), plus ``factor`` and ``within``.

    The waypoints are those within ``within`` of the target's surface when given, else the nearest
    ones, else (no target) the path outside the other speed constraints' zones; zones use the modified
    positions, where the robot really is.
    direction: ``mean(v_mod) / mean(v_orig)`` at most ``1 - I * f`` (slower) or at least ``1 + I * f``;
    factor:    every waypoint's ``v_mod / v_orig`` within ``tol * factor`` of ``factor``;
    within:    beyond ``within + transition`` (and outside every other speed zone) speeds unchanged.
    An empty zone (no waypoint within ``within``) fails the direction and the factor: doing nothing is
    not going faster there; the detail says the nearest approach.
    """
    cfg = obs.config
    v0, v1 = obs.original[:, 3], obs.modified[:, 3]
    idx, which, empty = _speed_waypoints(c, obs)
    threshold = c.intensity * cfg.speed_change_fraction
    if c.factor is not None:  # an exact factor closer to 1 than the default change still counts
        threshold = min(threshold, 0.5 * abs(1.0 - c.factor))
    rule = "after / before <= 1 - threshold" if c.direction == "slower" else "after / before >= 1 + threshold"
    if empty:
        nan = float("nan")
        measure = "mean speed in the zone (m/s)"
        checks = [Check(index, "speed", False, measure, nan, nan, threshold, rule, which)]
        if c.factor is not None:
            checks.append(
                Check(index, "factor", False, "speed ratio in the zone", 1.0, nan, c.factor,
                      "a waypoint in the zone", which)
            )  # fmt: skip
        return checks
    before, after = _mean(v0[idx]), _mean(v1[idx])
    ratio = after / max(before, cfg.speed_floor_mps)
    slower = c.direction == "slower"
    passed = ratio <= 1.0 - threshold + 1e-12 if slower else ratio >= 1.0 + threshold - 1e-12
    measure = f"mean speed over {which} (m/s)"
    checks = [
        Check(index, "speed", bool(passed), measure, before, after, threshold, rule, f"ratio {ratio:.3f}")
    ]
    if c.factor is not None:
        checks.append(_factor(c, index, obs, idx, which))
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
    judged = _inside_transition(moving, obs.spacing, obs.config.factor_transition_m)
    ratios = v1[judged] / v0[judged]
    worst = int(np.argmax(np.abs(ratios - c.factor)))
    value = float(ratios[worst])
    left = len(moving) - len(judged)
    return Check(
        index, "factor", abs(value - c.factor) <= tol, measure, 1.0, value, c.factor, rule,
        f"waypoint {int(judged[worst])}" + (f"; {left} in the transitions not judged" if left else ""),
    )  # fmt: skip


def _inside_transition(idx: NDArray[np.int64], spacing: Array, transition_m: float) -> NDArray[np.int64]:
    """The waypoints of a zone ``idx`` farther than ``transition_m`` of path from its edges (an edge lies
    half way between a waypoint in the zone and its neighbour outside), or all of ``idx`` when that
    leaves none. A speed cannot jump at a zone's edge: the change takes some path, and per length — on a
    path sampled every 4 cm the waypoints beside an edge are 2 cm from it and judged, at 1,500
    waypoints the millimetres of the ramp next to it are not (issue #20)."""
    n = len(spacing)
    if len(idx) == 0 or transition_m <= 0.0:
        return idx
    inside = np.zeros(n, dtype=bool)
    inside[idx] = True
    s = np.cumsum(spacing) - spacing[0]  # arc length along the original, jitter-free
    edges = np.flatnonzero(inside[:-1] != inside[1:])
    if len(edges) == 0:
        return idx
    edge_s = 0.5 * (s[edges] + s[edges + 1])
    far = np.min(np.abs(s[idx][:, None] - edge_s[None, :]), axis=1) >= transition_m
    return idx[far] if far.any() else idx


def _outside_unchanged(c: SpeedConstraint, index: int, obs: Observation, judged: NDArray[np.int64]) -> Check:
    cfg = obs.config
    v0, v1 = obs.original[:, 3], obs.modified[:, 3]
    assert c.target is not None and c.within is not None
    outside = obs.distance_to(c.target, "modified") > c.within + cfg.within_transition_m
    outside[judged] = False  # the waypoints the change is judged on (the nearest, when none is within)
    for other in obs.constraints:
        if isinstance(other, SpeedConstraint) and other is not c:
            outside &= ~obs.speed_zone(other)
    outside &= ~edit_cover(obs, profiles=True)  # what the speed edits may change (issue #21)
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
    # speed edits of parts of the path (issue #21; agents/speed_edit_checks.py)
    "section": CheckKind(check_speed_edit, "speeds"),
    "turn_speed": CheckKind(check_speed_edit, "speeds"),
    "climb": CheckKind(check_speed_edit, "speeds"),
    # position edits (issue #21; agents/position_edit_checks.py)
    **{name: CheckKind(check, "positions") for name, check in POSITION_CHECKS.items()},
}
