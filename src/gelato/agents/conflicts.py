"""Conflicts that hold by construction, proved from the geometry before any solve.

Each rule reads the constraints, the scene and the original path and returns the conflicts it can
prove, each ``{"constraints": [i, ...], "reason": "...", "rule": name}`` (plus ``"with"`` naming a
fixed part such as ``"fixed_start"``). A rule only speaks when the observer's own checks cannot all
pass, whatever the path; :data:`RULES` is the one table of them. The conflicts among linear conditions
(opposite shifts, contradicting speed factors) are proved by the certified stage's solver instead
(:func:`gelato.agents.certified.prove_linear_conflicts`).

Numbers: ``tol`` is the observer's ``metric_tolerance_m``; distances are signed distances to surfaces.
"""

from __future__ import annotations

from collections.abc import Callable
from itertools import combinations
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.agents.checks import CHECKS, _cartesian_affected, weighted_share
from gelato.agents.position_edit_conflicts import POSITION_RULES
from gelato.agents.speed_edit_checks import impossible_speed, no_such_part, speed_edits_disagree
from gelato.agents.strategies import AgentContext
from gelato.constraints import AboveBelowConstraint, CartesianConstraint, DistanceConstraint, SpeedConstraint
from gelato.geometry.mesh import tessellate, tessellation_error
from gelato.scene import Scene

__all__ = ["RULES", "farthest_surface_distance", "find_conflicts", "sweep_room"]

Array = NDArray[np.float64]
Conflict = dict[str, Any]


def _words(rec: Any) -> str:
    if getattr(rec, "text", None):
        return f"'{rec.text}'"
    parts = [rec.type, getattr(rec, "direction", None) or getattr(rec, "kind", None)]
    if getattr(rec, "target", None):
        parts += ["near" if rec.type in ("cartesian", "speed") else "", rec.target]
    return "'" + " ".join(p for p in parts if p) + "'"


def farthest_surface_distance(ctx: AgentContext, source: str, target: str) -> float:
    """An upper bound (m) of ``max_{q in source} sd(q, target)``: how far the solid ``source`` reaches
    from ``target``'s surface.

    ``sd(., target)`` is convex, so over the convex hull of an inscribed mesh of ``source`` its maximum
    is at a vertex; every point of the solid lies within the tessellation error of that hull, and ``sd``
    is 1-Lipschitz, so the vertices' maximum plus that error bounds it. Infinite for an infinite plane.
    """
    scene = ctx.scene
    prim = scene.object(source).primitive
    if not np.isfinite(prim.bounding_radius()):
        return float("inf")
    vertices, _ = tessellate(prim, 64)
    sd = scene.signed_distances(vertices)[:, scene.index(target)]
    return float(sd.max()) + tessellation_error(prim, 64)


def fixed_start_min_distance(ctx: AgentContext) -> list[Conflict]:
    """``min_distance`` from X holds at every waypoint, but the first one cannot move."""
    obs = ctx.observer
    if not obs.fixed_start:
        return []
    start = ctx.trajectory.waypoints[:1, :3]
    out = []
    for i, rec in enumerate(ctx.constraints):
        if isinstance(rec, DistanceConstraint) and rec.min_distance is not None:
            d = float(ctx.scene.signed_distances(start)[0, ctx.scene.index(rec.target)])
            # the start may move by the observer's position tolerance, the bound has its own slack
            if d + obs.position_tolerance_m < rec.min_distance - obs.metric_tolerance_m:
                out.append(
                    {
                        "constraints": [i],
                        "with": ["fixed_start"],
                        "rule": "fixed_start_min_distance",
                        "reason": f"the path starts {d:.3f} m from {rec.target!r} and its first waypoint "
                        f"may move {obs.position_tolerance_m:g} m at most, so {_words(rec)} "
                        f"(at least {rec.min_distance:g} m at every waypoint) cannot hold",
                    }
                )
    return out


def above_and_below(ctx: AgentContext) -> list[Conflict]:
    """Above X and below X: the waypoints over X's footprint would be over its top and under its bottom."""
    out = []
    recs = list(enumerate(ctx.constraints))
    for (i, a), (j, b) in combinations(recs, 2):
        if (
            isinstance(a, AboveBelowConstraint)
            and isinstance(b, AboveBelowConstraint)
            and a.target == b.target
            and a.type != b.type
        ):
            out.append(
                {
                    "constraints": [i, j],
                    "rule": "above_and_below",
                    "reason": f"{_words(a)} and {_words(b)} ask the waypoints over the footprint of "
                    f"{a.target!r} to pass both over its top and under its bottom, and at least one "
                    "waypoint must pass over it",
                }
            )
    return out


def near_and_far(ctx: AgentContext) -> list[Conflict]:
    """Within ``a`` of A (the nearest waypoints) but at least ``b`` from B (every waypoint), where no
    point within ``a`` of A is ``b`` from B: ``a + max_{q in A} sd(q, B) < b`` (triangle inequality)."""
    tol = ctx.observer.metric_tolerance_m
    out = []
    for (i, a), (j, b) in _pairs(ctx, DistanceConstraint):
        for near_i, near, far_i, far in ((i, a, j, b), (j, b, i, a)):
            if near.max_distance is None or far.min_distance is None or near.target == far.target:
                continue
            reach = farthest_surface_distance(ctx, near.target, far.target)
            bound = near.max_distance + tol + reach
            if bound < far.min_distance - tol:
                out.append(
                    {
                        "constraints": sorted([near_i, far_i]),
                        "rule": "near_and_far",
                        "reason": f"every point of {near.target!r} lies within {reach:.3f} m of "
                        f"{far.target!r}, so a waypoint within {near.max_distance:g} m of {near.target!r} "
                        f"is at most {bound:.3f} m from {far.target!r}: {_words(near)} and {_words(far)} "
                        f"(at least {far.min_distance:g} m) cannot both hold",
                    }
                )
    return out


def closer_and_farther(ctx: AgentContext) -> list[Conflict]:
    """Closer to X and farther from X: one mean distance would have to fall and rise at once.

    Impossible as soon as the two thresholds add up to more than nothing: a fall of at least ``ta``
    and a rise of at least ``tb`` need ``ta + tb <= 0``; a hold at intensity 0 has a threshold of 0 or below
    (minus the room it may give back), so it conflicts only with a demand larger than that room.
    """
    verdict = ctx.judge.observe(ctx.trajectory)  # the thresholds, as the observer sets them
    out = []
    for (i, a), (j, b) in _pairs(ctx, DistanceConstraint):
        if a.target != b.target or a.direction == b.direction:
            continue
        ta = next(c.threshold for c in verdict.checks_for(i) if c.kind == "distance")
        tb = next(c.threshold for c in verdict.checks_for(j) if c.kind == "distance")
        if ta + tb > 1e-9:
            out.append(
                {
                    "constraints": [i, j],
                    "rule": "closer_and_farther",
                    "reason": f"{_words(a)} and {_words(b)} ask the mean distance of the waypoints nearest "
                    f"{a.target!r} to fall by {ta if a.direction == 'closer' else tb:.3g} m and to rise by "
                    f"{tb if a.direction == 'closer' else ta:.3g} m at once",
                }
            )
    return out


def end_at_and_away(ctx: AgentContext) -> list[Conflict]:
    """An end moved at / next to X (at most ``bound`` from it) and at least ``b > bound`` from X at every
    waypoint."""
    cfg = ctx.observer
    out = []
    recs = list(enumerate(ctx.constraints))
    for i, a in recs:
        if getattr(a, "type", None) != "endpoint" or a.target is None:
            continue
        bound = cfg.endpoint_next_to_m if a.relation == "next_to" else cfg.endpoint_at_m
        for j, b in recs:
            if (
                isinstance(b, DistanceConstraint)
                and b.target == a.target
                and b.min_distance is not None
                and bound < b.min_distance - cfg.metric_tolerance_m
            ):
                out.append(
                    {
                        "constraints": sorted([i, j]),
                        "rule": "end_at_and_away",
                        "reason": f"{_words(a)} puts the {a.end} within {bound:g} m of {a.target!r}, "
                        f"and {_words(b)} keeps every waypoint at least {b.min_distance:g} m from it",
                    }
                )
    return out


def two_amounts(ctx: AgentContext) -> list[Conflict]:
    """Two shifts of the whole path along one direction by amounts further apart than their tolerances."""
    cfg = ctx.observer
    out = []
    for (i, a), (j, b) in _pairs(ctx, CartesianConstraint):
        if a.target or b.target or a.amount is None or b.amount is None or a.direction != b.direction:
            continue
        ta = cfg.amount_tolerance(a.amount)
        tb = cfg.amount_tolerance(b.amount)
        lo, hi = sorted([(a.amount, ta), (b.amount, tb)])
        if hi[0] - hi[1] > lo[0] + lo[1]:
            out.append(
                {
                    "constraints": [i, j],
                    "rule": "two_amounts",
                    "reason": f"{_words(a)} and {_words(b)} ask more than half of the path to move "
                    f"{a.amount:g} m (+- {ta:.3g}) and {b.amount:g} m (+- {tb:.3g}) along {a.direction!r}",
                }
            )
    return out


#: spacing (m) of the points a shift's straight sweep is sampled at
_SWEEP_STEP_M = 0.002


def sweep_room(
    scene: Scene, margin: float, start: Array, u: Array, length: float
) -> tuple[Array, NDArray[np.int64]]:
    """How far each point of ``start (K, 3)`` can move along ``u`` (up to ``length``) before it comes
    nearer an object than the margin, *and* nearer than it started (a point beside an object may move
    away from it); ``(room (K,), object index (K,), -1 where nothing is met)``.

    The sweep is sampled every :data:`_SWEEP_STEP_M`; ``room`` is the last clear sample (a lower bound of
    the true room by at most one step).
    """
    steps = np.arange(0.0, length + _SWEEP_STEP_M, _SWEEP_STEP_M)
    points = start[:, None, :] + steps[None, :, None] * u[None, None, :]
    sd = scene.signed_distances(points.reshape(-1, 3)).reshape(len(start), len(steps), -1)
    bad = (sd < margin) & (sd < sd[:, :1, :] - 1e-9)  # (K, T, M)
    hit = bad.any(axis=1)  # (K, M)
    first = np.where(hit, bad.argmax(axis=1), len(steps))  # (K, M)
    which = first.argmin(axis=1)
    t_first = first[np.arange(len(start)), which]
    room = np.where(t_first < len(steps), steps[np.maximum(t_first - 1, 0)], np.inf)
    return room, np.where(np.isfinite(room), which, -1).astype(np.int64)


def blocked_shift(ctx: AgentContext) -> list[Conflict]:
    """A Cartesian amount whose straight sweep is blocked on too much of the part it names.

    The observer wants ``cartesian_share`` of the named part (by length) moved by the amount; a waypoint
    whose straight way ``p + t u``, ``0 <= t <= amount - tol``, comes nearer an object than the margin
    cannot be shifted so: the part would have to pass through the object (the table under a path told to
    go 20 cm down). The rule speaks when the unblocked share is below ``cartesian_share``.
    """
    cfg = ctx.observer
    obs = ctx.judge.observation(ctx.trajectory.waypoints)
    out = []
    for i, rec in enumerate(ctx.constraints):
        if not isinstance(rec, CartesianConstraint) or rec.amount is None:
            continue
        idx, which = _cartesian_affected(rec, obs)
        need = rec.amount - cfg.amount_tolerance(rec.amount)
        if len(idx) == 0 or need <= 0.0:
            continue
        u = ctx.scene.axes.direction(rec.direction)
        room, blocker = sweep_room(ctx.scene, cfg.margin_m, obs.original[idx, :3], u, need)
        blocked = room < need
        free = weighted_share(obs.arc_weights[idx], ~blocked)
        if free >= cfg.cartesian_share:
            continue
        names = ctx.scene.names
        counts = np.bincount(blocker[blocked], weights=obs.arc_weights[idx][blocked], minlength=len(names))
        m = int(np.argmax(counts)) if counts.any() else int(blocker[blocked][0])
        left = float(np.max(room[blocked & (blocker == m)]))
        out.append(
            {
                "constraints": [i],
                "rule": "blocked_shift",
                "object": names[m],
                "room_m": round(left, 4),
                "reason": f"{names[m]!r} blocks {_words(rec)}: moving {rec.direction} leaves at most "
                f"{left:.3f} m of room (with the {cfg.margin_m:g} m margin) on {1.0 - free:.0%} of "
                f"{which}, and at least {cfg.cartesian_share:.0%} of it must move {rec.amount:g} m",
            }
        )
    return out


def empty_zone(ctx: AgentContext) -> list[Conflict]:
    """A speed change ``within`` d of X where the path never comes that near and nothing may move it."""
    if any(CHECKS[r.type].changes == "positions" for r in ctx.constraints):
        return []
    cfg = ctx.observer
    start = ctx.trajectory.waypoints[:, :3]
    out = []
    for i, rec in enumerate(ctx.constraints):
        if not isinstance(rec, SpeedConstraint) or not rec.target or rec.within is None:
            continue
        d = ctx.scene.signed_distances(start)[:, ctx.scene.index(rec.target)]
        # positions may move by the observer's position tolerance, the zone has its own slack
        nearest = float(d.min())
        if nearest - cfg.position_tolerance_m > rec.within + cfg.metric_tolerance_m:
            out.append(
                {
                    "constraints": [i],
                    "with": ["positions_unchanged"],
                    "rule": "empty_zone",
                    "object": rec.target,
                    "nearest_m": round(nearest, 4),
                    "reason": f"the path comes no nearer than {nearest:.3f} m to {rec.target!r} "
                    f"(waypoint {int(np.argmin(d))}), so no waypoint lies within {rec.within:g} m of it "
                    f"for {_words(rec)}, and a speed command may not move the path",
                }
            )
    return out


def _ratio_words(rec: Any, threshold: float) -> str:
    return f"at most {1 - threshold:.3g}" if rec.direction == "slower" else f"at least {1 + threshold:.3g}"


def two_global_speeds(ctx: AgentContext) -> list[Conflict]:
    """Two speed changes of the whole path that no ratio meets at once: slower and faster, or two factors
    whose tolerance bands do not meet.

    Both are judged on the same waypoints (the whole path outside the zones of the targeted speed
    changes, or all of it), whatever the path does, so the proof needs no solver — which cannot make
    the rows exact when those zones move with the path.
    """
    cfg = ctx.observer
    moving = bool((ctx.trajectory.waypoints[:, 3] >= cfg.speed_floor_mps).any())
    verdict = ctx.judge.observe(ctx.trajectory)
    out = []
    for (i, a), (j, b) in _pairs(ctx, SpeedConstraint):
        if a.target or b.target:
            continue
        ta = next(c.threshold for c in verdict.checks_for(i) if c.kind == "speed")
        tb = next(c.threshold for c in verdict.checks_for(j) if c.kind == "speed")
        if a.direction != b.direction and ta > 0.0 and tb > 0.0:
            why = f"one ratio of mean speeds would be {_ratio_words(a, ta)} and {_ratio_words(b, tb)}"
        elif a.factor is not None and b.factor is not None and moving:
            phi = cfg.factor_tolerance_fraction
            lo, hi = sorted([a.factor, b.factor])
            if lo * (1 + phi) >= hi * (1 - phi):
                continue
            why = (
                f"no waypoint's speed can be {lo * (1 - phi):.3g}–{lo * (1 + phi):.3g} and "
                f"{hi * (1 - phi):.3g}–{hi * (1 + phi):.3g} times the original at once"
            )
        else:
            continue
        out.append(
            {
                "constraints": [i, j],
                "rule": "two_global_speeds",
                "reason": f"{_words(a)} and {_words(b)} are judged on the same waypoints: {why}",
            }
        )
    return out


def _pairs(ctx: AgentContext, kind: type) -> list[tuple[tuple[int, Any], tuple[int, Any]]]:
    recs = [(i, r) for i, r in enumerate(ctx.constraints) if isinstance(r, kind)]
    return list(combinations(recs, 2))


#: rule name -> rule: the one table of the conflicts proved by construction.
RULES: dict[str, Callable[[AgentContext], list[Conflict]]] = {
    "fixed_start_min_distance": fixed_start_min_distance,
    "above_and_below": above_and_below,
    "near_and_far": near_and_far,
    "closer_and_farther": closer_and_farther,
    "two_amounts": two_amounts,
    "two_global_speeds": two_global_speeds,
    "end_at_and_away": end_at_and_away,
    "blocked_shift": blocked_shift,
    "empty_zone": empty_zone,
    # speed edits of parts of the path (issue #21; agents/speed_edit_checks.py)
    "no_such_part": no_such_part,
    "impossible_speed": impossible_speed,
    "speed_edits_disagree": speed_edits_disagree,
    # position edits (issue #21; agents/position_edit_conflicts.py)
    **POSITION_RULES,
}


def find_conflicts(ctx: AgentContext) -> tuple[Conflict, ...]:
    """Every conflict the rules of :data:`RULES` prove for ``ctx``'s constraints."""
    found: list[Conflict] = []
    for rule in RULES.values():
        found.extend(rule(ctx))
    return tuple(found)
