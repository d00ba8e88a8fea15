"""What a household command set provably cannot do, and witnesses that its deliberate pairs can.

Every statement here is made in the observer's own terms (:mod:`gelato.agents.checks`,
:mod:`gelato.agents.safety`, thresholds of :class:`~gelato.agents.verdict.ObserverConfig`), on the
initial path ``P`` (``(N, 4)``, metres and m/s) and the scene's exact primitives. Two kinds:

**Proofs of conflict** (:func:`find_conflicts`): constraints that no modified path can satisfy together.

* opposite untargeted Cartesian shifts — both are judged on the mean displacement of the same waypoints
  (all after the fixed start): ``mean(Δ·u) >= t1`` and ``mean(Δ·(−u)) >= t2`` with ``t1, t2 > 0``;
* two untargeted ``amount`` in one direction — the same largest shift ``M`` must satisfy
  ``|M − a1| <= tol1`` and ``|M − a2| <= tol2``, impossible when ``a1 + tol1 < a2 − tol2``;
* untargeted "slower" and "faster" — one whole-path ratio ``r`` with ``r <= 1 − t1`` and ``r >= 1 + t2``;
* two untargeted ``factor`` — every moving waypoint's ratio in ``[f1 (1 ∓ φ)]`` and ``[f2 (1 ∓ φ)]``,
  impossible when those intervals are disjoint;
* ``above`` and ``below`` one target — each needs a waypoint over the footprint, and every such waypoint
  would need ``−t_exit >= c1 − tol`` and ``t_enter >= c2 − tol``, while ``t_enter <= t_exit``;
* ``max_distance a`` to A and ``min_distance b`` from B — a waypoint ``p`` with ``d_A(p) <= a + tol``
  has ``d_B(p) <= a + tol + R`` (the signed distance is 1-Lipschitz), ``R >= max over solid A of d_B``;
  :func:`reach_bound` takes ``R = d_B(centre of A) + bounding radius of A``; impossible when
  ``a + tol + R < b − tol``;
* ``min_distance b`` from X and the fixed start — the first waypoint moves at most ``position_tolerance``,
  so it stays within ``d_X(p_0) + position_tolerance`` of X; impossible when that is ``< b − tol``.

**Witnesses of room** (``room_*``): for the deliberate pairs that pull against each other, an explicit
change of the path (or of its speeds) that passes both constraints' checks. Each witness ignores the
rest of the command set, the safety margin to other objects and the smoothness bound; it shows that the
pair is not a contradiction, not that a solver will find a path.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from gelato.agents.checks import arc_weights, nearest_stretch, weighted_share
from gelato.agents.conflicts import sweep_room
from gelato.agents.footprint import line_interval
from gelato.agents.verdict import ObserverConfig
from gelato.trajectory.spacing import local_spacing

if TYPE_CHECKING:
    from gelato.datasets.commands import SceneContext

__all__ = [
    "PAIR_PROOFS",
    "adds_conflict",
    "amount_tolerance",
    "blocked_shift",
    "empty_zone",
    "find_conflicts",
    "free_shift_share",
    "pair_conflict",
    "reach_bound",
    "room_above_and_down",
    "room_closer_and_slower",
    "room_closer_farther",
    "room_farther_sideways",
    "room_speed_near_and_global",
    "start_conflict",
]

Record = Mapping[str, Any]
Array = NDArray[np.float64]

_EPS_M = 1e-6  #: a witness aims this far past a bound the observer checks without tolerance

_WORDS = {
    "left": "to the left",
    "right": "to the right",
    "front": "to the front",
    "back": "to the back",
    "up": "up",
    "down": "down",
}


def _cm(metres: float) -> str:
    return f"{metres * 100.0:.3g} cm"


def _pct(ratio: float) -> str:
    return f"{ratio * 100.0:.3g} %"


# -- the observer's thresholds, as checks.py computes them ------------------------------------------
def _intensity(r: Record) -> float:
    return float(r.get("intensity", 1.0))


def _cartesian_threshold(r: Record, cfg: ObserverConfig) -> float:
    t = _intensity(r) * cfg.cartesian_change_m
    return min(t, 0.5 * float(r["amount"])) if r.get("amount") is not None else t


def amount_tolerance(amount: float, cfg: ObserverConfig) -> float:
    """How far the largest shift may miss ``amount`` (m): ``max(tol, fraction * amount)``."""
    return cfg.amount_tolerance(amount)


def _speed_threshold(r: Record, cfg: ObserverConfig) -> float:
    t = _intensity(r) * cfg.speed_change_fraction
    return min(t, 0.5 * abs(1.0 - float(r["factor"]))) if r.get("factor") is not None else t


def _closer_threshold(before: float, intensity: float, cfg: ObserverConfig) -> float:
    room = cfg.distance_headroom_fraction * max(before - cfg.margin_m, 0.0)
    return intensity * min(cfg.distance_change_m, room)


def _nearest(d: Array, ctx: SceneContext, cfg: ObserverConfig) -> NDArray[np.int64]:
    """The waypoints of the path nearest a target, as the observer takes them (a stretch of
    ``nearest_length_m``; :func:`gelato.agents.checks.nearest_stretch`)."""
    return nearest_stretch(d, local_spacing(np.asarray(ctx.path, dtype=np.float64)[:, :3]), cfg)


def _untargeted(r: Record, kind: str) -> bool:
    return r.get("type") == kind and not r.get("target")


# -- proofs of conflict -----------------------------------------------------------------------------
def _opposite_shifts(a: Record, b: Record, ctx: SceneContext, cfg: ObserverConfig) -> str | None:
    if not (_untargeted(a, "cartesian") and _untargeted(b, "cartesian")):
        return None
    axes = ctx.household.scene.axes
    if float(axes.direction(a["direction"]) @ axes.direction(b["direction"])) > -1.0 + 1e-9:
        return None
    n = len(ctx.path) - (1 if cfg.fixed_start else 0)
    return (
        f"the mean position of the {n} waypoints after the start cannot move at least "
        f"{_cm(_cartesian_threshold(a, cfg))} {_WORDS[a['direction']]} and at least "
        f"{_cm(_cartesian_threshold(b, cfg))} {_WORDS[b['direction']]} at once"
    )


def _two_amounts(a: Record, b: Record, ctx: SceneContext, cfg: ObserverConfig) -> str | None:
    if not (_untargeted(a, "cartesian") and _untargeted(b, "cartesian")):
        return None
    if a["direction"] != b["direction"] or a.get("amount") is None or b.get("amount") is None:
        return None
    a1, a2 = float(a["amount"]), float(b["amount"])
    tol1, tol2 = amount_tolerance(a1, cfg), amount_tolerance(a2, cfg)
    if not a1 + tol1 < a2 - tol2:
        return None
    return (
        f"the largest shift {_WORDS[a['direction']]} of the waypoints after the start cannot be within "
        f"{_cm(tol1)} of {_cm(a1)} and within {_cm(tol2)} of {_cm(a2)} at once"
    )


def _speed_both_ways(a: Record, b: Record, ctx: SceneContext, cfg: ObserverConfig) -> str | None:
    if not (_untargeted(a, "speed") and _untargeted(b, "speed")):
        return None
    if not (a["direction"] == "slower" and b["direction"] == "faster"):
        return None
    return (
        f"the mean speed over the whole path cannot fall to at most {_pct(1.0 - _speed_threshold(a, cfg))} "
        f"and rise to at least {_pct(1.0 + _speed_threshold(b, cfg))} of the original at once"
    )


def _two_global_factors(a: Record, b: Record, ctx: SceneContext, cfg: ObserverConfig) -> str | None:
    if not (_untargeted(a, "speed") and _untargeted(b, "speed")):
        return None
    if a.get("factor") is None or b.get("factor") is None or a["direction"] != b["direction"]:
        return None
    moving = ctx.path[:, 3] >= cfg.speed_floor_mps
    f1, f2 = float(a["factor"]), float(b["factor"])
    phi = cfg.factor_tolerance_fraction
    if not (moving.any() and f1 * (1.0 + phi) < f2 * (1.0 - phi)):
        return None
    return (
        f"no waypoint's speed can be {f1 * (1 - phi):.3g}–{f1 * (1 + phi):.3g} and "
        f"{f2 * (1 - phi):.3g}–{f2 * (1 + phi):.3g} times the original at once "
        f"({int(moving.sum())} moving waypoints)"
    )


def _vertical_clearance(r: Record, cfg: ObserverConfig) -> tuple[float, float]:
    """(required height, tolerance) of an above/below check."""
    if r.get("clearance") is not None:
        return float(r["clearance"]), cfg.metric_tolerance_m
    return _intensity(r) * cfg.above_clearance_m, 0.0


def _above_and_below(a: Record, b: Record, ctx: SceneContext, cfg: ObserverConfig) -> str | None:
    if not (a.get("type") == "above" and b.get("type") == "below" and a.get("target") == b.get("target")):
        return None
    (c1, tol1), (c2, tol2) = _vertical_clearance(a, cfg), _vertical_clearance(b, cfg)
    if not (c1 - tol1) + (c2 - tol2) > 0.0:
        return None
    return (
        f"each command needs a waypoint over the footprint of the {a['target']}, and none can be "
        f"{_cm(c1 - tol1)} above its top and {_cm(c2 - tol2)} below its bottom at once"
    )


def reach_bound(ctx: SceneContext, a: str, b: str) -> float:
    """An upper bound (m) on the largest signed distance from any point of solid ``a`` to ``b``'s surface.

    ``d_B(centre of A) + bounding radius of A`` (``d_B`` is 1-Lipschitz); 0 when ``a == b``.
    """
    if a == b:
        return 0.0
    scene = ctx.household.scene
    prim_a = scene.object(a).primitive
    centre = np.asarray(prim_a.position, dtype=np.float64)[None, :]
    return float(scene.object(b).primitive.signed_distance(centre)[0]) + prim_a.bounding_radius()


def _within_and_beyond(a: Record, b: Record, ctx: SceneContext, cfg: ObserverConfig) -> str | None:
    if a.get("type") != "distance" or b.get("type") != "distance":
        return None
    if a.get("max_distance") is None or b.get("min_distance") is None:
        return None
    tol = cfg.metric_tolerance_m
    near, far = str(a["target"]), str(b["target"])
    reach = reach_bound(ctx, near, far)
    within, beyond = float(a["max_distance"]), float(b["min_distance"])
    if not within + tol + reach < beyond - tol:
        return None
    if near == far:
        return (
            f"the waypoints nearest the {near} must come within {_cm(within + tol)} of it and every "
            f"waypoint must stay at least {_cm(beyond - tol)} from it"
        )
    return (
        f"the {near} reaches at most {_cm(reach)} from the surface of the {far}, so a waypoint within "
        f"{_cm(within + tol)} of the {near} is at most {_cm(within + tol + reach)} from the {far}, short "
        f"of the {_cm(beyond - tol)} that every waypoint must keep from it"
    )


#: proofs over an ordered pair of records (each is tried both ways round): the one table of families.
PAIR_PROOFS: tuple[Callable[[Record, Record, SceneContext, ObserverConfig], str | None], ...] = (
    _opposite_shifts,
    _two_amounts,
    _speed_both_ways,
    _two_global_factors,
    _above_and_below,
    _within_and_beyond,
)


def start_conflict(r: Record, ctx: SceneContext, cfg: ObserverConfig) -> str | None:
    """Why ``r`` cannot hold on its own (with the fixed first waypoint, the path's own geometry), or None.

    ``min_distance`` against the fixed start; a shift ``amount`` whose straight way is blocked on more
    than ``1 - cartesian_share`` of the path (:func:`gelato.agents.conflicts.sweep_room`); a speed change
    ``within`` a range the path never enters (a speed command may not move the path there).
    """
    return _start_min_distance(r, ctx, cfg) or blocked_shift(r, ctx, cfg) or empty_zone(r, ctx, cfg)


def _start_min_distance(r: Record, ctx: SceneContext, cfg: ObserverConfig) -> str | None:
    if not cfg.fixed_start or r.get("type") != "distance" or r.get("min_distance") is None:
        return None
    target = str(r["target"])
    d0 = float(ctx.distances[0, ctx.household.scene.index(target)])
    need = float(r["min_distance"]) - cfg.metric_tolerance_m
    if not d0 + cfg.position_tolerance_m < need:
        return None
    return (
        f"the first waypoint, which may move at most {_cm(cfg.position_tolerance_m)}, is {_cm(d0)} from "
        f"the {target}, so no path keeps every waypoint at least {_cm(need)} from it"
    )


_MOVES_POSITIONS = ("distance", "cartesian", "above", "below", "endpoint")


def _named_part(ctx: SceneContext, cfg: ObserverConfig, others: Sequence[Record]) -> NDArray[np.bool_]:
    """The waypoints an untargeted shift is judged on: after the start, away from the targets of the
    other position-changing records (the observer's ``_cartesian_affected``)."""
    n = len(ctx.path)
    part = np.zeros(n, dtype=bool)
    part[1 if cfg.fixed_start else 0 :] = True
    rest = part.copy()
    names = ctx.household.scene.names
    for o in others:
        if o.get("type") in _MOVES_POSITIONS and o.get("target") in names:
            d0 = ctx.distances[:, ctx.household.scene.index(str(o["target"]))]
            rest &= d0 > max(cfg.cartesian_influence_m, float(d0.min()) + cfg.cartesian_transition_m)
    return rest if rest.any() else part


def free_shift_share(
    direction: str, amount: float, ctx: SceneContext, cfg: ObserverConfig, others: Sequence[Record] = ()
) -> float:
    """The share (by length) of the waypoints an untargeted shift is judged on that can move ``amount``
    along ``direction`` in a straight line, keeping the margin from every object."""
    scene = ctx.household.scene
    need = amount - amount_tolerance(amount, cfg)
    path = np.asarray(ctx.path, dtype=np.float64)[:, :3]
    part = _named_part(ctx, cfg, others)
    if need <= 0.0 or not part.any():
        return 1.0
    room, _ = sweep_room(scene, cfg.margin_m, path[part], scene.axes.direction(direction), need)
    return weighted_share(arc_weights(path)[part], room >= need)


def blocked_shift(
    r: Record, ctx: SceneContext, cfg: ObserverConfig, others: Sequence[Record] = ()
) -> str | None:
    """Why an untargeted shift ``amount`` cannot move enough of the path, or None."""
    if not _untargeted(r, "cartesian") or r.get("amount") is None:
        return None
    free = free_shift_share(str(r["direction"]), float(r["amount"]), ctx, cfg, others)
    if free >= cfg.cartesian_share:
        return None
    return (
        f"only {_pct(free)} of the path has room to move {_cm(float(r['amount']))} "
        f"{_WORDS[r['direction']]} without meeting an object, and {_pct(cfg.cartesian_share)} must"
    )


def empty_zone(r: Record, ctx: SceneContext, cfg: ObserverConfig) -> str | None:
    """Why a speed change ``within`` a range of X has no waypoint to act on, or None."""
    if r.get("type") != "speed" or not r.get("target") or r.get("within") is None:
        return None
    target = str(r["target"])
    nearest = float(ctx.distances[:, ctx.household.scene.index(target)].min())
    if not nearest - cfg.position_tolerance_m > float(r["within"]) + cfg.metric_tolerance_m:
        return None
    return f"the path comes no nearer than {_cm(nearest)} to the {target}, beyond {_cm(float(r['within']))}"


def pair_conflict(a: Record, b: Record, ctx: SceneContext, cfg: ObserverConfig) -> str | None:
    """Why ``a`` and ``b`` cannot hold together, or None (every family of :data:`PAIR_PROOFS`)."""
    for proof in PAIR_PROOFS:
        reason = proof(a, b, ctx, cfg) or proof(b, a, ctx, cfg)
        if reason:
            return reason
    return None


def find_conflicts(records: Sequence[Record], ctx: SceneContext, cfg: ObserverConfig) -> list[dict[str, Any]]:
    """Every provable conflict of ``records``: ``{"constraints": [i, j], "reason"}`` for a pair, and
    ``{"constraints": [i], "with": ..., "reason"}`` for one record against a fixed part of the problem:
    ``"fixed_start"`` (``min_distance``), ``"obstacles"`` (a blocked shift) or ``"positions"`` (a speed range
    the path never enters)."""
    out: list[dict[str, Any]] = []
    for i, r in enumerate(records):
        rest = [o for j, o in enumerate(records) if j != i]
        for reason, fixed in (
            (_start_min_distance(r, ctx, cfg), "fixed_start"),
            (blocked_shift(r, ctx, cfg, rest), "obstacles"),
            (empty_zone(r, ctx, cfg), "positions"),
        ):
            if reason:
                out.append({"constraints": [i], "with": fixed, "reason": reason})
                break
    for i in range(len(records)):
        for j in range(i + 1, len(records)):
            reason = pair_conflict(records[i], records[j], ctx, cfg)
            if reason:
                out.append({"constraints": [i, j], "reason": reason})
    return out


def adds_conflict(r: Record, others: Sequence[Record], ctx: SceneContext, cfg: ObserverConfig) -> bool:
    """Whether ``r`` conflicts with the fixed start or with any of ``others`` (or, beside them, makes a
    shift among them blocked: it takes its stretch of the path from the shift's named part)."""
    if start_conflict(r, ctx, cfg) is not None or any(pair_conflict(r, o, ctx, cfg) for o in others):
        return True
    group = [r, *others]
    return any(blocked_shift(o, ctx, cfg, [x for x in group if x is not o]) is not None for o in group)


# -- witnesses of room ------------------------------------------------------------------------------
def room_closer_farther(
    ctx: SceneContext, cfg: ObserverConfig, near: str, far: str, i_near: float, i_far: float
) -> bool:
    """ "closer to ``near``" and "farther from ``far``" (plain intensities) have a witness.

    The waypoints nearest ``near`` (the observer's stretch) move straight towards it, waypoint i by
    ``m_i = (d_i − margin) t1 / (before − margin)`` (their mean distance drops by the threshold ``t1``,
    none closer than the margin); every other waypoint closer to ``far`` than ``before_far + t2`` moves
    straight away from it to that distance (for a convex solid the distance then grows by exactly the
    move). The witness holds when neither set holds the fixed start and the moved waypoints still keep
    ``before_far + t2`` from ``far`` (their distance falls by at most the move, 1-Lipschitz).
    """
    j_near, j_far = (ctx.household.scene.index(n) for n in (near, far))
    d_near, d_far = ctx.distances[:, j_near], ctx.distances[:, j_far]
    idx = _nearest(d_near, ctx, cfg)
    before = float(d_near[idx].mean())
    t1 = _closer_threshold(before, i_near, cfg)
    moves = (d_near[idx] - cfg.margin_m) * (t1 / (before - cfg.margin_m)) if t1 > 0 else 0.0 * idx
    goal = float(d_far[_nearest(d_far, ctx, cfg)].mean()) + i_far * cfg.distance_change_m
    start_free = 0 not in idx.tolist() and d_far[0] >= goal
    return bool(start_free and (d_far[idx] - moves >= goal).all())


def room_closer_and_slower(ctx: SceneContext, cfg: ObserverConfig, target: str, i_near: float) -> bool:
    """ "closer to X" and "slower near X" have a witness: the nearest waypoints move towards X (as in
    :func:`room_closer_farther`, the fixed start left out) and every speed drops by the asked fraction."""
    d = ctx.distances[:, ctx.household.scene.index(target)]
    idx = _nearest(d, ctx, cfg)
    t1 = _closer_threshold(float(d[idx].mean()), i_near, cfg)
    movable = idx[idx != 0]
    return bool(float(np.sum(d[movable] - cfg.margin_m)) >= len(idx) * t1)


def room_speed_near_and_global(
    ctx: SceneContext,
    cfg: ObserverConfig,
    target: str,
    slower_near: bool,
    i_near: float,
    i_global: float,
    floor_ratio: float = 0.25,
) -> bool:
    """A speed change near ``target`` and the opposite one over the whole path have a witness.

    Positions stay put; the waypoints nearest the target (the observer's stretch) change by the asked
    fraction ``t1``. Slower near, faster overall: the others speed up without bound, always enough.
    Faster near, slower overall: the others drop to ``floor_ratio`` of their speed, enough when
    ``s (1 + t1) + floor_ratio (1 − s) <= 1 − t2`` (``s``: their share of the speed sum).
    """
    idx = _nearest(ctx.distances[:, ctx.household.scene.index(target)], ctx, cfg)
    if slower_near:
        return len(ctx.path) > len(idx)
    v = ctx.path[:, 3]
    share = float(v[idx].sum() / v.sum())
    t1, t2 = i_near * cfg.speed_change_fraction, i_global * cfg.speed_change_fraction
    return share * (1.0 + t1) + floor_ratio * (1.0 - share) <= 1.0 - t2


def room_above_and_down(
    ctx: SceneContext, cfg: ObserverConfig, target: str, i_down: float, drop_cap_m: float = 0.1
) -> bool:
    """ "stay above X" (intensity 1) and an untargeted "go down" have a witness.

    The waypoints over X's footprint rise to the asked height above its top where they are lower (a
    vertical move keeps a waypoint over or off the footprint); every other waypoint after the start drops
    by ``min(clearance − margin, drop_cap_m)``, which keeps it the margin from every surface. The witness
    holds when the path crosses the footprint, each rise keeps the margin from the other objects, and
    the mean drop of the waypoints after the start reaches ``i_down * cartesian_change_m``.
    """
    scene = ctx.household.scene
    j = scene.index(target)
    interval = line_interval(scene.object(target).primitive, ctx.path[:, :3], scene.axes.up)
    over = np.asarray(interval.hit, dtype=bool)
    if not over.any() or over[0]:
        return False
    rise = np.where(over, np.maximum(cfg.above_clearance_m + _EPS_M + interval.t_exit, 0.0), 0.0)
    others = np.delete(ctx.distances, j, axis=1)
    clearance_others = others.min(axis=1) if others.shape[1] else np.full(len(over), np.inf)
    if (rise[over] > clearance_others[over] - cfg.margin_m).any():
        return False
    drop = np.where(over, 0.0, np.clip(ctx.distances.min(axis=1) - cfg.margin_m, 0.0, drop_cap_m))
    mean_drop = float((drop[1:] - rise[1:]).mean())
    return mean_drop >= i_down * cfg.cartesian_change_m


def room_farther_sideways(
    ctx: SceneContext,
    cfg: ObserverConfig,
    target: str,
    i_far: float,
    direction: str,
    i_side: float,
    shifts: tuple[float, ...] = (1.0, 1.5, 2.0, 3.0),
) -> bool:
    """ "farther from X" and an untargeted shift along ``u`` have a witness.

    Every waypoint after the start moves by ``s u`` (``s`` a few times the shift threshold ``t2``); those
    then closer to X than ``before + t1`` move straight away from it to that distance. The witness holds
    when the start already keeps that distance and the mean displacement along ``u`` stays ``>= t2``.
    """
    scene = ctx.household.scene
    j = scene.index(target)
    prim = scene.object(target).primitive
    u = scene.axes.direction(direction)
    d = ctx.distances[:, j]
    goal = float(d[_nearest(d, ctx, cfg)].mean()) + i_far * cfg.distance_change_m
    t2 = i_side * cfg.cartesian_change_m
    if d[0] < goal:
        return False
    for k in shifts:
        moved = ctx.path[1:, :3] + k * t2 * u
        q = prim.query(moved)
        push = np.maximum(goal - q.signed_distance, 0.0)
        if float(np.mean(k * t2 + push * (q.normal @ u))) >= t2:
            return True
    return False
