"""One linearizer per constraint type: its checks as rows on the step, and the table that picks it.

Each function reads a :class:`Linearization` (the observation at the current path and its geometry)
and adds its rows to a :class:`~gelato.agents.linear_system.LinearSystem`; the rows each one writes are
listed in :mod:`gelato.agents.linear`.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from gelato.agents.checks import (
    Observation,
    _cartesian_affected,
    _speed_waypoints,
    cartesian_far,
    distance_to_polyline,
)
from gelato.agents.footprint import line_interval
from gelato.agents.linear_system import Array, LinearSystem, RowGroup, pos_cols
from gelato.agents.verdict import Check, Verdict
from gelato.agents.whole_path import end_index, ends_moved
from gelato.constraints import SpeedConstraint
from gelato.engine.whole_path import arc_fraction

if TYPE_CHECKING:
    from gelato.agents.certified import CertifyConfig
    from gelato.agents.strategies import AgentContext

__all__ = ["LINEARIZERS", "Linearization"]

_INF = np.inf
_CLAIM_GAP = 3  #: waypoints brought over two different objects stand more than this many apart


@dataclass(frozen=True)
class Linearization:
    """Everything a linearizer reads: the observation at the current path and its geometry."""

    ctx: AgentContext
    obs: Observation
    verdict: Verdict
    cfg: CertifyConfig
    normals: Array  #: ``(N, M, 3)`` outward normals at the closest points of the current waypoints
    movable: NDArray[np.bool_]  #: ``(N,)`` waypoints the step may move
    moves_positions: bool  #: some constraint changes positions
    memory: dict[Any, Any]  #: choices kept from step to step (which waypoints a condition is put on)
    radius_m: float  #: the trust region of this step: no coordinate moves more, metres

    @property
    def step_m(self) -> float:
        """The farthest a waypoint can move in this step (the diagonal of the trust box), metres."""
        return float(np.sqrt(3.0) * self.radius_m)

    def check(self, index: int, kind: str) -> Check | None:
        return next((c for c in self.verdict.checks_for(index) if c.kind == kind), None)


def _group(index: int, lin: Linearization, text: str, exact: bool) -> RowGroup:
    rec = lin.obs.constraints[index]
    words = getattr(rec, "text", None) or f"{rec.type} {getattr(rec, 'direction', '') or ''}".strip()
    return RowGroup(f"constraint {index}", index, f"constraint {index} ({words}): {text}", exact)


# -- distance ---------------------------------------------------------------------------------------
def _at_least(
    system: LinearSystem,
    lin: Linearization,
    index: int,
    m: int,
    d: Array,
    bound: float,
    reach: float,
    words: str,
) -> None:
    """``d_i + n_i . delta_i >= bound`` at every movable waypoint that could come nearer than it."""
    idx = np.flatnonzero(lin.movable & (d < bound + reach))
    system.add_rows(
        pos_cols(idx), lin.normals[idx, m], bound - d[idx], _INF, _group(index, lin, words, False)
    )


def linearize_distance(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    obs, cfg = lin.obs, lin.cfg
    m = obs.scene.index(c.target)
    d = obs.sd_modified[:, m]
    # the waypoints first nearest stay the ones the condition is put on: the nearest set of a moving
    # path changes from step to step, and chasing it never settles
    near = lin.memory.setdefault((index, "nearest"), obs.nearest(d))
    reach = 2.0 * lin.step_m + cfg.activation_m
    main = lin.check(index, "distance")
    if main is not None:
        if c.direction == "closer":
            goal = main.before - main.threshold - cfg.buffer_m
            k = len(near)
            system.add(
                pos_cols(near), lin.normals[near, m] / k, -_INF, goal - float(d[near].mean()) ,
                _group(index, lin, f"mean distance of the {k} nearest waypoints to {c.target!r} "
                       f"<= {goal:.4g} m", False),
            )  # fmt: skip
        else:
            goal = main.before + main.threshold + cfg.buffer_m
            fixed = np.flatnonzero(~lin.movable & (d < goal))
            k = len(near)
            # fixed waypoints among the nearest count at their distance: the others make up for them
            need = (k * goal - float(d[fixed].sum())) / max(k - len(fixed), 1) if len(fixed) < k else goal
            _at_least(
                system,
                lin,
                index,
                m,
                d,
                need,
                reach,
                f"every waypoint at least {need:.4g} m from {c.target!r}",
            )
    if c.min_distance is not None:
        words = f"every waypoint at least {c.min_distance:g} m from {c.target!r}"
        _at_least(system, lin, index, m, d, c.min_distance + cfg.buffer_m, reach, words)
    if c.max_distance is not None:
        bound = c.max_distance - cfg.buffer_m
        for i in near:
            system.add(
                pos_cols(i), lin.normals[i, m], -_INF, bound - d[i],
                _group(index, lin, f"the nearest waypoints within {c.max_distance:g} m of {c.target!r}",
                       False),
            )  # fmt: skip


# -- cartesian --------------------------------------------------------------------------------------
def _share_set(lin: Linearization, key: Any, idx: NDArray[np.int64], score: Array) -> NDArray[np.int64]:
    """The waypoints of ``idx`` a share condition is put on: the best ``score`` first, until they stand for
    ``cartesian_share`` of the part's length and a margin; kept from step to step. Rows on a chosen set
    are not exact (another set might do): they never prove a conflict."""
    chosen = lin.memory.get(key)
    if chosen is None:
        w = lin.obs.arc_weights[idx]
        order = np.argsort(-score, kind="stable")
        total = max(float(w.sum()), 1e-12)
        need = min(lin.obs.config.cartesian_share + lin.cfg.share_margin, 1.0)
        covered = np.cumsum(w[order]) / total if w.sum() > 0 else np.arange(1, len(idx) + 1) / len(idx)
        k = int(np.searchsorted(covered, need - 1e-12)) + 1
        chosen = lin.memory[key] = np.sort(idx[order[: min(k, len(idx))]])
    return np.asarray(chosen, dtype=np.int64)


def _share_score(c: Any, lin: Linearization, idx: NDArray[np.int64], fit: Array) -> Array:
    """Which waypoints a share condition goes on, best first: away from the other constraints' targets
    (they need the rest of the path: a waypoint brought over a bowl, a detour to a ball), then away from
    the fixed start (a shift there costs a kink), then those that already fit (``fit`` in [0, 1])."""
    obs = lin.obs
    away = np.full(len(idx), 0.3)
    for other in obs.constraints:
        target = getattr(other, "target", None)
        if other is not c and target and target in obs.scene.names:
            away = np.minimum(away, np.clip(obs.distance_to(target, "original")[idx], 0.0, 0.3))
    arc = obs.arc_weights.cumsum()[idx]
    start = np.clip(arc / max(0.1 * float(arc[-1]), 1e-12), 0.0, 1.0)
    return np.round(away / 0.3, 1) + 0.1 * np.round(start, 1) + 0.01 * np.clip(fit, 0.0, 1.0)


def linearize_cartesian(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    """Mean shift; the share of the part at the threshold (at the amount); no overshoot; far waypoints on
    their course."""
    obs, cfg = lin.obs, lin.cfg
    u = obs.scene.axes.direction(c.direction)
    idx, which = _cartesian_affected(c, obs)
    if len(idx) == 0:
        return
    shift_all = (obs.modified[:, :3] - obs.original[:, :3]) @ u
    shift = shift_all[idx]
    main = lin.check(index, "cartesian")
    if main is not None:
        need = main.threshold + cfg.buffer_m
        system.add(
            pos_cols(idx), np.tile(u / len(idx), (len(idx), 1)), need - float(shift.mean()), _INF,
            _group(index, lin, f"mean shift along {c.direction!r} of {which} >= {main.threshold:.4g} m",
                   True),
        )  # fmt: skip
        if c.amount is None:
            score = _share_score(c, lin, idx, shift / max(need, 1e-12))
            for i in _share_set(lin, (index, "share"), idx, score):
                if lin.movable[i]:
                    system.add(
                        pos_cols(i), u, need - shift_all[i], _INF,
                        _group(index, lin, f"{obs.config.cartesian_share:.0%} of {which} shifted at least "
                               f"{main.threshold:.4g} m along {c.direction!r}", False),
                    )  # fmt: skip
    amount = lin.check(index, "amount")
    if c.amount is not None and amount is not None:
        tol = obs.config.amount_tolerance(c.amount)
        top, bottom = c.amount + tol - cfg.buffer_m, c.amount - tol + cfg.buffer_m
        for i in np.flatnonzero(lin.movable & (shift_all > top - lin.step_m)):
            system.add(
                pos_cols(int(i)), u, -_INF, top - shift_all[i],
                _group(index, lin, f"no waypoint shifted more than {c.amount + tol:.4g} m along "
                       f"{c.direction!r}", True),
            )  # fmt: skip
        fit = 1.0 - np.abs(shift - c.amount) / max(tol, 1e-12)
        for i in _share_set(lin, (index, "amount"), idx, _share_score(c, lin, idx, fit)):
            if lin.movable[i]:
                system.add(
                    pos_cols(i), u, bottom - shift_all[i], top - shift_all[i],
                    _group(index, lin, f"{obs.config.cartesian_share:.0%} of {which} shifted {c.amount:g} m "
                           f"along {c.direction!r}", False),
                )  # fmt: skip
    local = lin.check(index, "local")
    if local is not None and c.target:
        _keep_course(c, index, lin, system, local.threshold)


def _keep_course(c: Any, index: int, lin: Linearization, system: LinearSystem, allowed: float) -> None:
    """Far waypoints that stray near the allowance from the original path are held within it:
    ``n . delta <= 0.9 allowance - gap``, ``n`` pointing from the closest point of the original path."""
    obs = lin.obs
    far = np.flatnonzero(cartesian_far(c, obs) & lin.movable)
    if len(far) == 0:
        return
    p = obs.modified[far, :3]
    gap = distance_to_polyline(p, obs.original[:, :3])
    cap = 0.9 * allowed
    for j in np.flatnonzero(gap > cap - lin.step_m):
        i = int(far[j])
        # the closest point of the original path: the nearest vertex's two segments
        k = int(np.argmin(np.linalg.norm(obs.original[:, :3] - p[j], axis=1)))
        lo, hi = max(k - 1, 0), min(k + 1, len(obs.original) - 1)
        near = _closest_on(p[j], obs.original[lo : hi + 1, :3])
        n = p[j] - near
        norm = float(np.linalg.norm(n))
        if norm < 1e-9:
            continue
        system.add(
            pos_cols(i), n / norm, -_INF, cap - norm,
            _group(index, lin, f"waypoints farther than the transition from {c.target!r} within "
                   f"{allowed:.3g} m of the original path", False),
        )  # fmt: skip


def _closest_on(q: Array, vertices: Array) -> Array:
    best, best_d = vertices[0], np.inf
    for a, b in itertools.pairwise(vertices):
        ab = b - a
        t = float(np.clip((q - a) @ ab / max(float(ab @ ab), 1e-300), 0.0, 1.0))
        x = a + t * ab
        d = float(np.linalg.norm(q - x))
        if d < best_d:
            best, best_d = x, d
    return best


# -- speed ------------------------------------------------------------------------------------------
def linearize_speed(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    obs, cfg = lin.obs, lin.cfg
    ocfg = obs.config
    v0, v1 = obs.original[:, 3], obs.modified[:, 3]
    idx, which, empty = _speed_waypoints(c, obs)
    zoned = c.target or any(isinstance(o, SpeedConstraint) and o.target for o in obs.constraints)
    exact = not zoned or not lin.moves_positions  # the zones move with the path otherwise
    main = lin.check(index, "speed")
    if main is not None and len(idx):
        base = max(float(v0[idx].mean()), ocfg.speed_floor_mps) * len(idx)
        now = float(v1[idx].sum())
        if c.direction == "slower":
            lo, hi = -_INF, (1.0 - main.threshold - cfg.buffer_fraction) * base - now
            words = f"mean speed over {which} at most {1.0 - main.threshold:.3g} of the original"
        else:
            lo, hi = (1.0 + main.threshold + cfg.buffer_fraction) * base - now, _INF
            words = f"mean speed over {which} at least {1.0 + main.threshold:.3g} of the original"
        system.add(4 * idx + 3, np.ones(len(idx)), lo, hi, _group(index, lin, words, exact))
    if c.factor is not None and not empty:
        tol = ocfg.factor_tolerance_fraction * c.factor
        slack = min(cfg.buffer_fraction * c.factor, 0.5 * tol)
        for i in idx[v0[idx] >= ocfg.speed_floor_mps]:
            system.add(
                [4 * i + 3], [1.0], v0[i] * (c.factor - tol + slack) - v1[i],
                v0[i] * (c.factor + tol - slack) - v1[i],
                _group(index, lin, f"speed ratio {c.factor:g} +- {tol:.3g} over {which}", exact),
            )  # fmt: skip
    if c.target and c.within is not None:
        outside = obs.distance_to(c.target, "modified") > c.within + ocfg.within_transition_m
        outside[idx] = False
        for other in obs.constraints:
            if isinstance(other, SpeedConstraint) and other is not c:
                outside &= ~obs.speed_zone(other)
        allowed = 0.9 * np.maximum(ocfg.speed_tolerance_mps, ocfg.speed_tolerance_fraction * v0)
        for i in np.flatnonzero(outside):
            system.add(
                [4 * i + 3], [1.0], v0[i] - allowed[i] - v1[i], v0[i] + allowed[i] - v1[i],
                _group(index, lin, f"speeds unchanged beyond {c.within:g} m of {c.target!r}", exact),
            )  # fmt: skip


# -- above / below ----------------------------------------------------------------------------------
def _inscribed_half_size(prim: Any, centre: Array, up: Array, e1: Array, e2: Array) -> float:
    """Half the side of a square about ``centre`` that lies over ``prim``'s footprint (metres)."""
    radius = prim.bounding_radius()
    if not np.isfinite(radius):
        return 0.5
    dirs = [np.cos(a) * e1 + np.sin(a) * e2 for a in np.linspace(0.0, 2.0 * np.pi, 8, endpoint=False)]
    lo = np.zeros(len(dirs))
    hi = np.full(len(dirs), radius)
    for _ in range(12):  # bisection on each ray: the largest r still over the footprint
        mid = 0.5 * (lo + hi)
        pts = np.array([centre + r * dvec for r, dvec in zip(mid, dirs, strict=True)])
        hit = line_interval(prim, pts, up).hit
        lo = np.where(hit, mid, lo)
        hi = np.where(hit, hi, mid)
    return float(0.6 * lo.min() / np.sqrt(2.0))


def linearize_above_below(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    obs, cfg = lin.obs, lin.cfg
    required = c.clearance if c.clearance is not None else c.intensity * obs.config.above_clearance_m
    want = required + cfg.buffer_m
    up = obs.scene.axes.up
    u = up if c.type == "above" else -up
    prim = obs.scene.object(c.target).primitive
    pts = obs.modified[:, :3]
    interval = line_interval(prim, pts, up)
    over = np.flatnonzero(interval.hit & lin.movable)
    gap = -interval.t_exit if c.type == "above" else interval.t_enter
    word = "over" if c.type == "above" else "under"
    system.add_rows(
        pos_cols(over), np.tile(u, (len(over), 1)), want - gap[over], _INF,
        _group(index, lin, f"waypoints {word} {c.target!r} at least {required:g} m clear", False),
    )  # fmt: skip
    # one waypoint is claimed to pass over X and kept there from step to step: the one nearest the
    # footprint's centre (among those over it, when some are), else a later step that serves another
    # constraint moves the path off again
    centre = prim.pose.position
    e1 = np.cross(up, [1.0, 0.0, 0.0])
    if np.linalg.norm(e1) < 1e-6:
        e1 = np.cross(up, [0.0, 1.0, 0.0])
    e1 = e1 / np.linalg.norm(e1)
    e2 = np.cross(up, e1)
    rel = pts - centre
    lateral = rel - np.outer(rel @ up, up)
    candidates = np.flatnonzero(lin.movable)
    if len(over):
        candidates = over
    if len(candidates) == 0:
        return
    i = lin.memory.get((index, "over"))
    if i is None:  # nearest the centre, and not next to a waypoint another object already claimed
        claimed = lin.memory.setdefault("claimed", set())
        free = [j for j in candidates if all(abs(int(j) - k) > _CLAIM_GAP for k in claimed)]
        pool = np.asarray(free if free else candidates, dtype=np.int64)
        i = lin.memory[(index, "over")] = int(pool[np.argmin(np.linalg.norm(lateral[pool], axis=1))])
        claimed.add(i)
    half = lin.memory.get((index, "half"))
    if half is None:
        half = lin.memory[(index, "half")] = _inscribed_half_size(prim, centre, up, e1, e2)
    reach = 0.95 * lin.radius_m  # a square out of reach is approached by one trust step
    for e in (e1, e2):
        # the square about the centre, widened to the waypoint where it already stands over X
        side = half if not interval.hit[i] else max(half, abs(float(rel[i] @ e)))
        lo, hi = _within_reach(-side - float(rel[i] @ e), side - float(rel[i] @ e), reach)
        system.add(
            pos_cols(i), e, lo, hi, _group(index, lin, f"some waypoint passes {word} {c.target!r}", False)
        )
    through = line_interval(prim, centre[None, :], up)
    t_face = float(through.t_exit[0]) if c.type == "above" else -float(through.t_enter[0])
    lift, _ = _within_reach(t_face + want - float(rel[i] @ u), _INF, reach)
    system.add(
        pos_cols(i), u, lift, _INF,
        _group(index, lin, f"waypoints {word} {c.target!r} at least {required:g} m clear", False),
    )  # fmt: skip


def _within_reach(lo: float, hi: float, reach: float) -> tuple[float, float]:
    """``[lo, hi]`` cut to ``[-reach, reach]``; the nearest point of that range when they do not meet."""
    if lo > reach:
        return reach, reach
    if hi < -reach:
        return -reach, -reach
    return max(lo, -reach), min(hi, reach)


# -- edits of the path as a whole ------------------------------------------------------------------
def linearize_endpoint(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    obs, cfg = lin.obs, lin.cfg
    e, other = end_index(c, len(obs.original))
    moved = obs.modified[e, :3] - obs.original[e, :3]
    if c.target is None:
        u = obs.scene.axes.direction(c.direction)
        main = lin.check(index, "endpoint")
        if main is not None:
            need = main.threshold + cfg.buffer_m
            words = f"the {c.end} moved at least {main.threshold:.3g} m {c.direction}"
            system.add(pos_cols(e), u, need - float(moved @ u), _INF, _group(index, lin, words, True))
        if c.amount is not None:
            tol = obs.config.amount_tolerance(c.amount) - cfg.buffer_m
            words = f"the {c.end} moved {c.amount:g} m {c.direction}"
            lo, hi = c.amount - tol - float(moved @ u), c.amount + tol - float(moved @ u)
            system.add(pos_cols(e), u, lo, hi, _group(index, lin, words, True))
    else:
        m = obs.scene.index(c.target)
        bound = obs.config.endpoint_next_to_m if c.relation == "next_to" else obs.config.endpoint_at_m
        d = float(obs.sd_modified[e, m])
        system.add(
            pos_cols(e), lin.normals[e, m], -_INF, bound - cfg.buffer_m - d,
            _group(index, lin, f"the {c.end} within {bound:g} m of {c.target!r}", False),
        )  # fmt: skip
    if ("goal" if other else "start") in ends_moved(obs.constraints):
        return  # the other end is another edit's to move
    keep = 0.9 * obs.config.position_tolerance_m / np.sqrt(3.0)
    back = obs.original[other, :3] - obs.modified[other, :3]
    words = f"the {'goal' if other else 'start'} stays"
    system.add_rows(
        pos_cols(other).reshape(-1, 1), 1.0, back - keep, back + keep, _group(index, lin, words, False)
    )


def linearize_profile(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    obs, cfg = lin.obs, lin.cfg
    ocfg = obs.config
    v0, v1 = obs.original[:, 3], obs.modified[:, 3]
    exact = not lin.moves_positions  # the judged stretch follows the path's arc length otherwise
    main = lin.check(index, "profile")
    if main is None:
        return
    n = len(v0)
    if c.kind == "constant":
        target = main.threshold
        tol = 0.9 * max(ocfg.speed_tolerance_mps, ocfg.factor_tolerance_fraction * target)
        cols = (4 * np.arange(n) + 3)[:, None]
        words = f"every speed {target:.3g} m/s"
        system.add_rows(cols, 1.0, target - tol - v1, target + tol - v1, _group(index, lin, words, True))
        return
    s = arc_fraction(obs.modified[:, :3])
    f = ocfg.profile_fraction
    idx = np.flatnonzero(s <= f) if c.kind == "start_slow" else np.flatnonzero(s >= 1.0 - f)
    if not len(idx):
        return
    base = max(float(v0[idx].mean()), ocfg.speed_floor_mps) * len(idx)
    now = float(v1[idx].sum())
    if c.kind == "accelerate":
        lo, hi = (1.0 + main.threshold + cfg.buffer_fraction) * base - now, _INF
    else:
        lo, hi = -_INF, (1.0 - main.threshold - cfg.buffer_fraction) * base - now
    words = f"mean speed over the {c.kind} stretch"
    system.add(4 * idx + 3, np.ones(len(idx)), lo, hi, _group(index, lin, words, exact))
    if c.kind == "decelerate" and c.stop:
        cap = 0.9 * ocfg.speed_tolerance_mps
        system.add(
            [4 * (n - 1) + 3], [1.0], -_INF, cap - v1[-1], _group(index, lin, "stop at the goal", True)
        )
        for a, b in itertools.pairwise(idx):  # no speed rises on the way down
            system.add([4 * b + 3, 4 * a + 3], [1.0, -1.0], -_INF, cap - (v1[b] - v1[a]),
                       _group(index, lin, "no speed rises towards the stop", exact))  # fmt: skip


#: constraint ``type`` -> its linear conditions: the one table of that dispatch.
LINEARIZERS: dict[str, Callable[[Any, int, Linearization, LinearSystem], None]] = {
    "distance": linearize_distance,
    "cartesian": linearize_cartesian,
    "speed": linearize_speed,
    "above": linearize_above_below,
    "below": linearize_above_below,
    "endpoint": linearize_endpoint,
    "profile": linearize_profile,
}
