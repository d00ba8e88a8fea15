"""Conflicts of the position edits that hold by construction (issue #21; in :data:`~gelato.agents.RULES`).

Each rule speaks only when the observer's own checks cannot all pass, whatever the path:

* ``bound_fixed_start`` — the start lies beyond a bound's plane by more than it may move
  (``position_tolerance_m``) and the bound's tolerance: the first waypoint cannot be inside.
* ``not_over_fixed_start`` — the start stands over the target's footprint widened by the margin, deeper
  than it may move: ``not_over`` checks every waypoint, the first one too.
* ``bound_and_above`` — above X (below X) with a clearance ``h`` and a bound that caps the height (floors
  it): every waypoint over X's footprint is at least ``h`` over X's top there, the top's lowest point
  over the footprint (:func:`gelato.engine.position_edits.lowest_side`) plus ``h`` (less the check's
  tolerance and the estimate's) lies beyond the bound, and the above check needs one waypoint over X.
* ``stop_never_near`` — the original never comes within ``within`` of the stop's target: the cut is a
  property of the original, so no path has a goal there.
* ``stop_and_extend`` — a stop puts the goal where the path comes near its target, an extension
  ``amount`` beyond it: further apart than their two tolerances.
* ``goal_past_bound`` — the goal an extension (a stop) asks for lies beyond a bound by more than the
  goal's tolerance.
* ``bound_sharp_clip`` — with only bounds moving the path, the clip (the one path within
  ``bound_change_m``) turns sharper than ``sharp_turns`` allows by more than a millimetre could mend.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from gelato.engine import position_edits as pe

if TYPE_CHECKING:
    from gelato.agents.strategies import AgentContext

__all__ = ["POSITION_RULES"]

Conflict = dict[str, Any]


def _words(rec: Any, axes: Any = None) -> str:
    """The record in words: its text, else (a bound) its half-spaces, else its type and target."""
    from gelato.agents.conflicts import _words as words

    if getattr(rec, "type", None) == "bound" and not getattr(rec, "text", None) and axes is not None:
        return "'" + " and ".join(h.words for h in pe.bound_halfspaces(rec, axes)) + "'"
    return words(rec)


def _of(ctx: AgentContext, kind: str) -> list[tuple[int, Any]]:
    return [(i, r) for i, r in enumerate(ctx.constraints) if r.type == kind]


def _bound_halfspaces(ctx: AgentContext) -> list[tuple[int, Any, pe.HalfSpace]]:
    """``(index, record, half-space)`` of each half-space of the command's bounds, in order."""
    return [(j, b, h) for j, b in _of(ctx, "bound") for h in pe.bound_halfspaces(b, ctx.scene.axes)]


def _start_fixed(ctx: AgentContext) -> bool:
    from gelato.agents.whole_path import moves_start

    return bool(ctx.observer.fixed_start) and not moves_start(ctx.constraints)


def bound_fixed_start(ctx: AgentContext) -> list[Conflict]:
    """A bound the fixed start breaks by more than it may move."""
    if not _start_fixed(ctx):
        return []
    cfg = ctx.observer
    start = ctx.trajectory.waypoints[0, :3]
    out = []
    for i, rec, h in _bound_halfspaces(ctx):
        excess = float(h.excess(start))
        if excess - cfg.position_tolerance_m > cfg.bound_tolerance_m:
            out.append(
                {
                    "constraints": [i],
                    "with": ["fixed_start"],
                    "rule": "bound_fixed_start",
                    "reason": f"the path starts {excess:.3f} m beyond {h.words} and its first waypoint "
                    f"may move {cfg.position_tolerance_m:g} m at most, so "
                    f"{_words(rec, ctx.scene.axes)} cannot hold",
                }
            )
    return out


def not_over_fixed_start(ctx: AgentContext) -> list[Conflict]:
    """``not over X`` where the fixed start stands over X's footprint (widened by the margin)."""
    if not _start_fixed(ctx):
        return []
    cfg = ctx.observer
    start = ctx.trajectory.waypoints[:1, :3]
    out = []
    for i, rec in _of(ctx, "not_over"):
        fp = pe.footprint(ctx.scene.object(rec.target).primitive, ctx.scene.axes.up)
        gap = float(fp.gap(start)[0])
        if gap + cfg.position_tolerance_m < cfg.margin_m - 1e-9:
            where = "over" if gap < 0.0 else f"{gap:.3f} m beside"
            out.append(
                {
                    "constraints": [i],
                    "with": ["fixed_start"],
                    "rule": "not_over_fixed_start",
                    "reason": f"the path starts {where} the footprint of {rec.target!r} (it must keep "
                    f"{cfg.margin_m:g} m from it) and its first waypoint may move "
                    f"{cfg.position_tolerance_m:g} m at most, so {_words(rec)} cannot hold",
                }
            )
    return out


def bound_and_above(ctx: AgentContext) -> list[Conflict]:
    """Above X needs a height the bound caps (below X a depth the bound floors)."""
    cfg = ctx.observer
    up = np.asarray(ctx.scene.axes.up, dtype=np.float64)
    out = []
    for i, rec in enumerate(ctx.constraints):
        if rec.type not in ("above", "below"):
            continue
        side = up if rec.type == "above" else -up
        required = rec.clearance if rec.clearance is not None else rec.intensity * cfg.above_clearance_m
        tol = cfg.metric_tolerance_m if rec.clearance is not None else 0.0
        prim = ctx.scene.object(rec.target).primitive
        radius = prim.bounding_radius()
        if not np.isfinite(radius):
            continue
        lowest = pe.lowest_side(prim, side)
        need = lowest + required - tol - (0.002 + 0.02 * radius)  # the estimate is from above
        for j, b, h in _bound_halfspaces(ctx):
            if float(h.normal @ side) < 1.0 - 1e-9:
                continue
            if need > h.offset + cfg.bound_tolerance_m:
                top = "top" if rec.type == "above" else "bottom"
                height = lowest if rec.type == "above" else -lowest
                out.append(
                    {
                        "constraints": sorted([i, j]),
                        "rule": "bound_and_above",
                        "reason": f"{_words(rec)} needs every waypoint over {rec.target!r} at least "
                        f"{required:g} m {'over its top' if rec.type == 'above' else 'under its bottom'} "
                        f"(its {top} is nowhere {'lower' if rec.type == 'above' else 'higher'} than "
                        f"{height:.3f} m there) and one waypoint over it, and "
                        f"{_words(b, ctx.scene.axes)} keeps every waypoint where {h.words}",
                    }
                )
    return out


def stop_never_near(ctx: AgentContext) -> list[Conflict]:
    """A stop whose target the original never comes near enough."""
    view = ctx.judge.edits
    defaults = pe.EditDefaults.of(ctx.observer)
    out = []
    for i, rec in _of(ctx, "stop"):
        if float(rec.intensity) <= 0.0:
            continue
        before = view.before(i)
        within = pe.stop_within(rec, defaults, before, ctx.scene)
        if pe.stop_cut(before, ctx.scene, rec.target, within) is not None:
            continue
        d = ctx.scene.signed_distances(before[:, :3])[:, ctx.scene.index(rec.target)]
        k = int(np.argmin(d))
        if rec.within is None and within > defaults.stop_within_m:  # the closest approach: the start
            why = f"is nearest to {rec.target!r} at its start ({float(d[0]):.3f} m)"
        elif d[0] <= within:
            why = f"starts within {within:g} m of {rec.target!r} and never leaves"
        else:
            why = f"comes no nearer than {float(d.min()):.3f} m to {rec.target!r} (waypoint {k})"
        out.append(
            {
                "constraints": [i],
                "rule": "stop_never_near",
                "object": rec.target,
                "nearest_m": round(float(d.min()), 4),
                "reason": f"the path {why}, so there is no point where {_words(rec)} could stop it",
            }
        )
    return out


def _asked_goals(ctx: AgentContext) -> list[tuple[int, Any, np.ndarray, float]]:
    """``(index, record, the goal it asks for, its tolerance)`` of the extensions and stops."""
    view = ctx.judge.edits
    cfg = ctx.observer
    defaults = pe.EditDefaults.of(cfg)
    out = []
    for i, rec in enumerate(ctx.constraints):
        if rec.type not in ("extend", "stop") or float(rec.intensity) <= 0.0:
            continue
        before = view.before(i)
        if rec.type == "extend":
            amount = pe.extend_amount(rec, defaults)
            u = pe.extend_direction(rec, before[:, :3], ctx.scene.axes)
            if u is not None:
                out.append((i, rec, before[-1, :3] + amount * u, cfg.amount_tolerance(amount)))
        else:
            cut = pe.stop_cut(before, ctx.scene, rec.target, pe.stop_within(rec, defaults, before, ctx.scene))
            if cut is not None:
                out.append((i, rec, cut[2], cfg.stop_tolerance_m))
    return out


def stop_and_extend(ctx: AgentContext) -> list[Conflict]:
    """A stop's goal and an extension's goal further apart than their tolerances."""
    goals = _asked_goals(ctx)
    out = []
    for i, a, ga, ta in goals:
        for j, b, gb, tb in goals:
            if a.type == "stop" and b.type == "extend":
                gap = float(np.linalg.norm(ga - gb))
                if gap > ta + tb:
                    out.append(
                        {
                            "constraints": sorted([i, j]),
                            "rule": "stop_and_extend",
                            "reason": f"{_words(a)} ends the path where it comes near {a.target!r}, and "
                            f"{_words(b)} ends it {gap:.3f} m from there (the goals may be {ta:g} m and "
                            f"{tb:.3g} m off)",
                        }
                    )
    return out


def goal_past_bound(ctx: AgentContext) -> list[Conflict]:
    """The goal an extension or a stop asks for lies beyond a bound."""
    cfg = ctx.observer
    out = []
    for i, rec, goal, tol in _asked_goals(ctx):
        for j, b, h in _bound_halfspaces(ctx):
            excess = float(h.excess(goal))
            if excess - tol > cfg.bound_tolerance_m:
                out.append(
                    {
                        "constraints": sorted([i, j]),
                        "rule": "goal_past_bound",
                        "reason": f"{_words(rec)} puts the goal {excess:.3f} m beyond {h.words} "
                        f"(it may be {tol:.3g} m off), and {_words(b, ctx.scene.axes)} keeps every "
                        "waypoint inside",
                    }
                )
    return out


def bound_sharp_clip(ctx: AgentContext) -> list[Conflict]:
    """The least change a bound allows folds a corner into a turn the sanity checks refuse.

    With only bounds moving the path, ``bound_change`` keeps every waypoint within ``bound_change_m``
    (δ) of the reference projected onto the bounds (P). A turn of the course of any such path differs
    from P's by at most ``asin(2δ / l1) + asin(2δ / l2)`` (``l1``, ``l2`` P's course segments beside it);
    when P turns by more than that beyond what ``sharp_turns`` allows somewhere — a corner beyond a wall
    flattened onto it turns back on itself — no path passes both."""
    from gelato.agents.checks import CHECKS
    from gelato.agents.position_edit_checks import _start_held
    from gelato.trajectory.spacing import course_points, measured_course, turning_angles

    cfg = ctx.observer
    bounds = _of(ctx, "bound")
    if not bounds or any(
        CHECKS[r.type].changes == "positions" and r.type != "bound" for r in ctx.constraints
    ):
        return []
    judge = ctx.judge
    reference = judge.original[:, :3]
    spaces = [h for _, _, h in _bound_halfspaces(ctx)]
    movable = np.ones(len(reference), dtype=bool)
    movable[0] = not _start_held(judge.observation(judge.original))
    clip = pe.project_halfspaces(reference, spaces, movable)
    k = course_points(reference)
    c0, c1 = measured_course(reference, k), measured_course(clip, k)
    a0, a1 = turning_angles(c0), turning_angles(c1)
    allowed = np.maximum(cfg.sharp_turn_rad, a0 + cfg.sharp_turn_slack_rad)
    seg = np.linalg.norm(np.diff(c1, axis=0), axis=1)
    delta = cfg.bound_change_m
    slack = np.full(len(c1), np.pi)
    with np.errstate(divide="ignore"):
        room = np.arcsin(np.clip(2.0 * delta / np.maximum(seg, 1e-12), 0.0, 1.0))
    slack[1:-1] = room[:-1] + room[1:]
    excess = a1 - slack - allowed
    i = int(np.argmax(excess))
    if excess[i] <= 0.0:
        return []
    words = " and ".join(_words(r, ctx.scene.axes) for _, r in bounds)
    return [
        {
            "constraints": sorted(j for j, _ in bounds),
            "with": ["sharp_turns"],
            "rule": "bound_sharp_clip",
            "reason": f"the least change {words} allow (the path projected onto the plane, the rest "
            f"within {delta:g} m) turns by {np.degrees(a1[i]):.0f} deg at course point {i} (the original "
            f"{np.degrees(a0[i]):.0f} deg), more than the {np.degrees(allowed[i]):.0f} deg a path may turn",
        }
    ]


#: rule name -> rule (registered in :data:`gelato.agents.conflicts.RULES`).
POSITION_RULES = {
    "bound_fixed_start": bound_fixed_start,
    "not_over_fixed_start": not_over_fixed_start,
    "bound_and_above": bound_and_above,
    "stop_never_near": stop_never_near,
    "stop_and_extend": stop_and_extend,
    "goal_past_bound": goal_past_bound,
    "bound_sharp_clip": bound_sharp_clip,
}
