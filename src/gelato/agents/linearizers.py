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
from gelato.agents.position_edit_rows import POSITION_LINEARIZERS
from gelato.agents.speed_edit_checks import edit_cover
from gelato.agents.speed_edit_rows import linearize_profile_kind, linearize_speed_edit
from gelato.agents.verdict import Check, Verdict
from gelato.agents.whole_path import _stretch, end_index, ends_moved
from gelato.constraints import SpeedConstraint
from gelato.engine import position_edits as pe
from gelato.engine.speed_edits import NEW_PROFILE_KINDS

if TYPE_CHECKING:
    from gelato.agents.certified import CertifyConfig
    from gelato.agents.strategies import AgentContext

__all__ = ["LINEARIZERS", "Linearization"]

_INF = np.inf
#: waypoints brought over two different objects stand more than this much path apart, metres
_CLAIM_GAP_M = 0.12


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
    """``d_i + n_i . delta_i >= bound`` at every movable waypoint that could come nearer than it (aimed
    past a bound of the command where one blocks the normal: :func:`_aimed`)."""
    idx = np.flatnonzero(lin.movable & (d < bound + reach))
    normals, lower = _aimed(lin, idx, m, d, bound)
    system.add_rows(pos_cols(idx), normals, lower, _INF, _group(index, lin, words, False))


def _aimed(lin: Linearization, idx: NDArray[np.int64], m: int, d: Array, bound: float) -> tuple[Array, Array]:
    """The rows ``e_i . delta_i >= lower_i`` that keep waypoints ``idx`` at least ``bound`` from object
    ``m``: ``e = n``, ``lower = bound - d`` (the tangent plane) where the way out along the normal is
    open. Where a bound of the command blocks it (a cap right over a jar: the normal points into the
    plane, and the row asks what no step gives while the neighbours flee along theirs, a kink), the row
    is the supporting plane of the object at the point ``q`` the waypoint can reach: moved along its
    normal with the blocked part and the part along the path taken out (across the path in the plane
    where nothing is left, to the side the others go) until ``q`` is ``bound`` from the object.
    ``e = n(q)``, ``e . (p + delta) - h(e) >= bound`` (``h`` the support function, ``e . q - sd(q)``) is a
    lower bound of the distance everywhere (the object is convex), so the row is still sufficient."""
    obs = lin.obs
    normals, lower = lin.normals[idx, m].copy(), bound - d[idx]
    planes = [h for o in obs.constraints if o.type == "bound" for h in pe.bound_halfspaces(o, obs.scene.axes)]
    if not planes or not len(idx):
        return normals, lower
    p = obs.modified[:, :3]
    reach = 2.0 * lin.step_m + lin.cfg.activation_m
    active = [(h, h.excess(p[idx]) > -reach) for h in planes]
    blocked = np.zeros(len(idx), dtype=bool)
    for h, near in active:
        blocked |= near & (normals @ h.normal > 1e-9)
    if not blocked.any():
        return normals, lower
    k = idx[blocked]
    chord = p[np.minimum(k + 1, len(p) - 1)] - p[np.maximum(k - 1, 0)]
    t = chord / np.maximum(np.linalg.norm(chord, axis=1), 1e-12)[:, None]
    w = normals[blocked]
    across = np.zeros_like(w)  # across the path in the first blocking plane: the way out when none is left
    for _ in range(2):  # the plane's and the path's parts out, twice (two passes reach both)
        for h, near in active:
            into = near[blocked] & (w @ h.normal > 0.0)
            w[into] -= np.outer(w[into] @ h.normal, h.normal)
            fresh = into & ~across.any(axis=1)
            across[fresh] = np.cross(h.normal, t[fresh])
        w -= np.sum(w * t, axis=1)[:, None] * t
    size = np.linalg.norm(w, axis=1)
    open_ = size > 0.1
    side = lin.memory.get(("aim side", m))
    if side is None and open_.any():
        side = lin.memory[("aim side", m)] = (w[open_] / size[open_, None]).sum(axis=0)
    if side is None:
        side = across.sum(axis=0)
    dirs = np.where(open_[:, None], w / np.maximum(size, 1e-12)[:, None], across)
    dirs[~open_] *= np.where(dirs[~open_] @ side < 0.0, -1.0, 1.0)[:, None]
    dirs /= np.maximum(np.linalg.norm(dirs, axis=1), 1e-12)[:, None]
    prim = obs.scene.objects[m].primitive
    start = p[k]
    s = np.maximum(bound - d[k], 0.0)
    for _ in range(8):  # Newton along the ray on the exact distance (any s gives a sufficient row)
        q = prim.query(start + s[:, None] * dirs)
        short = bound - q.signed_distance
        if np.all(short <= 1e-4):
            break
        s = s + np.maximum(short, 0.0) / np.maximum(np.sum(q.normal * dirs, axis=1), 0.25)
    q = prim.query(start + s[:, None] * dirs)
    e = q.normal
    normals[blocked] = e
    lower[blocked] = bound - q.signed_distance + np.sum(e * s[:, None] * dirs, axis=1)
    return normals, lower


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
        rows = np.asarray(near, dtype=np.int64)
        system.add_rows(
            pos_cols(rows), lin.normals[rows, m], -_INF, bound - d[rows],
            _group(index, lin, f"the nearest waypoints within {c.max_distance:g} m of {c.target!r}", False),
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


def _share_score(c: Any, lin: Linearization, idx: NDArray[np.int64], fit: Array, shift_m: float) -> Array:
    """Which waypoints a share condition goes on, best first: clear of the ramp from the fixed start (a
    shift of ``shift_m`` needs ``max(5 cm, 1.5 shift_m)`` of path to rise smoothly: a waypoint next to the
    start moved by the whole amount is a step, at any spacing), then away from the other constraints'
    targets (they need the rest of the path: a waypoint brought over a bowl, a detour to a ball), then
    those that already fit (``fit`` in [0, 1]). Waypoints in the ramp are chosen only when the rest of
    the part cannot make the share."""
    obs = lin.obs
    away = np.full(len(idx), 0.3)
    for other in obs.constraints:
        target = getattr(other, "target", None)
        if other is not c and target and target in obs.scene.names:
            away = np.minimum(away, np.clip(obs.distance_to(target, "original")[idx], 0.0, 0.3))
    ramp = max(0.05, 1.5 * abs(shift_m))
    from_start = (obs.arc_weights.cumsum() - obs.arc_weights[0])[idx]  # arc length from the start
    clear = np.clip(from_start / ramp, 0.0, 1.0) if obs.config.fixed_start else np.ones(len(idx))
    return np.round(clear, 1) + 0.1 * np.round(away / 0.3, 1) + 0.01 * np.clip(fit, 0.0, 1.0)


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
            score = _share_score(c, lin, idx, shift / max(need, 1e-12), need)
            rows = _movable(lin, _share_set(lin, (index, "share"), idx, score))
            system.add_rows(
                pos_cols(rows), np.tile(u, (len(rows), 1)), need - shift_all[rows], _INF,
                _group(index, lin, f"{obs.config.cartesian_share:.0%} of {which} shifted at least "
                       f"{main.threshold:.4g} m along {c.direction!r}", False),
            )  # fmt: skip
    amount = lin.check(index, "amount")
    if c.amount is not None and amount is not None:
        tol = obs.config.amount_tolerance(c.amount)
        top, bottom = c.amount + tol - cfg.buffer_m, c.amount - tol + cfg.buffer_m
        over = np.flatnonzero(lin.movable & (shift_all > top - lin.step_m))
        system.add_rows(
            pos_cols(over), np.tile(u, (len(over), 1)), -_INF, top - shift_all[over],
            _group(index, lin, f"no waypoint shifted more than {c.amount + tol:.4g} m along "
                   f"{c.direction!r}", True),
        )  # fmt: skip
        fit = 1.0 - np.abs(shift - c.amount) / max(tol, 1e-12)
        rows = _movable(
            lin, _share_set(lin, (index, "amount"), idx, _share_score(c, lin, idx, fit, c.amount))
        )
        system.add_rows(
            pos_cols(rows), np.tile(u, (len(rows), 1)), bottom - shift_all[rows], top - shift_all[rows],
            _group(index, lin, f"{obs.config.cartesian_share:.0%} of {which} shifted {c.amount:g} m "
                   f"along {c.direction!r}", False),
        )  # fmt: skip
    local = lin.check(index, "local")
    if local is not None and c.target:
        _keep_course(c, index, lin, system, local.threshold)


def _movable(lin: Linearization, chosen: Any) -> NDArray[np.int64]:
    """The movable waypoints among ``chosen``, in its order."""
    idx = np.asarray(list(chosen), dtype=np.int64)
    return idx[lin.movable[idx]] if len(idx) else idx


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
        rows = idx[v0[idx] >= ocfg.speed_floor_mps]
        system.add_rows(
            4 * rows + 3, 1.0, v0[rows] * (c.factor - tol + slack) - v1[rows],
            v0[rows] * (c.factor + tol - slack) - v1[rows],
            _group(index, lin, f"speed ratio {c.factor:g} +- {tol:.3g} over {which}", exact),
        )  # fmt: skip
    if c.target and c.within is not None:
        outside = obs.distance_to(c.target, "modified") > c.within + ocfg.within_transition_m
        outside[idx] = False
        for other in obs.constraints:
            if isinstance(other, SpeedConstraint) and other is not c:
                outside &= ~obs.speed_zone(other)
        outside &= ~edit_cover(obs, profiles=True)  # what the speed edits may change (issue #21)
        allowed = 0.9 * np.maximum(ocfg.speed_tolerance_mps, ocfg.speed_tolerance_fraction * v0)
        rows = np.flatnonzero(outside)
        system.add_rows(
            4 * rows + 3, 1.0, v0[rows] - allowed[rows] - v1[rows], v0[rows] + allowed[rows] - v1[rows],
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
    # a waypoint over the footprint on the far side of X (under it for "above", over it for "below") cannot
    # be pushed through X to the clear side: it moves off the footprint first
    fp = pe.footprint(prim, up)
    far_side = interval.hit & ((interval.t_enter if c.type == "above" else -interval.t_exit) > 0.0)
    far_side &= not fp.everywhere  # an infinite floor has no edge to move off
    over = np.flatnonzero(interval.hit & ~far_side & lin.movable)
    gap = -interval.t_exit if c.type == "above" else interval.t_enter
    word = "over" if c.type == "above" else "under"
    system.add_rows(
        pos_cols(over), np.tile(u, (len(over), 1)), want - gap[over], _INF,
        _group(index, lin, f"waypoints {word} {c.target!r} at least {required:g} m clear", False),
    )  # fmt: skip
    if not fp.everywhere:
        extreme = float(pe._support(prim, u[None, :])[0]) if np.isfinite(prim.bounding_radius()) else _INF
        _keep_off(c, index, lin, system, fp, far_side, extreme + required)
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
        arc = np.cumsum(obs.spacing) - obs.spacing[0]
        free = [j for j in candidates if all(abs(arc[int(j)] - arc[k]) > _CLAIM_GAP_M for k in claimed)]
        pool = np.asarray(free if free else candidates, dtype=np.int64)
        i = lin.memory[(index, "over")] = _claim_over(lin, pool, np.linalg.norm(lateral[pool], axis=1))
        claimed.add(i)
    half = lin.memory.get((index, "half"))
    if half is None:
        half = lin.memory[(index, "half")] = _inscribed_half_size(prim, centre, up, e1, e2)
    reach = 0.95 * lin.radius_m  # a square out of reach is approached by one trust step
    through = line_interval(prim, centre[None, :], up)
    t_face = float(through.t_exit[0]) if c.type == "above" else -float(through.t_enter[0])
    if (interval.hit[i] and not far_side[i]) or float(rel[i] @ u) >= t_face + required or fp.everywhere:
        for e in (e1, e2):
            # the square about the centre, widened to the waypoint where it already stands over X
            side = half if not interval.hit[i] else max(half, abs(float(rel[i] @ e)))
            lo, hi = _within_reach(-side - float(rel[i] @ e), side - float(rel[i] @ e), reach)
            system.add(
                pos_cols(i), e, lo, hi, _group(index, lin, f"some waypoint passes {word} {c.target!r}", False)
            )
    elif not interval.hit[i]:
        # beside X and not yet clear of its face: to the edge of the footprint (not over it) while it
        # gets there, then in (a waypoint carried over X first would stand over its far side)
        k = int(np.argmax(pts[i] @ fp.dirs.T - fp.support))
        edge = obs.config.margin_m + cfg.buffer_m - float(pts[i] @ fp.dirs[k] - fp.support[k])
        lo, hi = _within_reach(edge, edge, reach)
        system.add(
            pos_cols(i), fp.dirs[k], lo, hi,
            _group(index, lin, f"some waypoint passes {word} {c.target!r}", False),
        )  # fmt: skip
    if far_side[i]:
        return  # off the footprint first (the rows of _keep_off): X stands between it and its face
    lift, _ = _within_reach(t_face + want - float(rel[i] @ u), _INF, reach)
    system.add(
        pos_cols(i), u, lift, _INF,
        _group(index, lin, f"waypoints {word} {c.target!r} at least {required:g} m clear", False),
    )  # fmt: skip


def _keep_off(
    c: Any,
    index: int,
    lin: Linearization,
    system: LinearSystem,
    fp: pe.Footprint,
    far_side: NDArray[np.bool_],
    clear: float,
) -> None:
    """Waypoints not clear of X stay off its footprint: those over it on its far side move off it (along
    the edge nearest them), those beside it that could come over it in this step and do not stand past
    ``clear`` (X's extreme along the side's direction plus the clearance) stay beside it. Both rows are
    sufficient (the footprint's gap is at least any one of its linear terms), and the check allows them:
    a waypoint that is not over the footprint is not judged."""
    obs, cfg = lin.obs, lin.cfg
    u = obs.scene.axes.up if c.type == "above" else -obs.scene.axes.up
    pts = obs.modified[:, :3]
    rel = pts @ fp.dirs.T - fp.support  # (N, D): the footprint's gap is the largest
    k = rel.argmax(axis=1)
    gap = rel[np.arange(len(pts)), k]
    beside = obs.config.margin_m + cfg.buffer_m
    reach = beside + 2.0 * lin.step_m + cfg.activation_m
    keep = lin.movable & (far_side | ((gap > 0.0) & (gap < reach) & (pts @ u < clear)))
    idx = np.flatnonzero(keep)
    word = "over" if c.type == "above" else "under"
    system.add_rows(
        pos_cols(idx), fp.dirs[k[idx]], beside - gap[idx], _INF,
        _group(index, lin, f"waypoints not clear {word} {c.target!r} stay off its footprint", False),
    )  # fmt: skip


def _claim_over(lin: Linearization, pool: NDArray[np.int64], lateral: Array) -> int:
    """The waypoint of ``pool`` to bring over (under) an object, ``lateral`` its distance across from the
    footprint's centre: the nearest, among those with room to get there smoothly from the fixed start
    (``1.5 lateral`` of path before them: a waypoint next to the start carried 40 cm aside is a step at
    any spacing); when none has that room, the one with the most room for its distance."""
    obs = lin.obs
    if not obs.config.fixed_start:
        return int(pool[np.argmin(lateral)])
    from_start = (obs.arc_weights.cumsum() - obs.arc_weights[0])[pool]
    roomy = from_start >= 1.5 * lateral
    if roomy.any():
        return int(pool[roomy][np.argmin(lateral[roomy])])
    return int(pool[np.argmax(from_start / np.maximum(lateral, 1e-9))])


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
    if c.kind in NEW_PROFILE_KINDS:  # trapezoidal, constant_acceleration (agents/speed_edit_rows.py)
        linearize_profile_kind(c, index, lin, system)
        return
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
        every = _stretch(c, obs)[0]  # outside the parts the speed edits name (issue #21)
        cols = (4 * every + 3)[:, None]
        words = f"every speed {target:.3g} m/s"
        system.add_rows(
            cols, 1.0, target - tol - v1[every], target + tol - v1[every], _group(index, lin, words, True)
        )
        return
    idx = _stretch(c, obs)[0]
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
    # speed edits of parts of the path (issue #21; agents/speed_edit_rows.py)
    "section": linearize_speed_edit,
    "turn_speed": linearize_speed_edit,
    "climb": linearize_speed_edit,
    # position edits (issue #21; agents/position_edit_rows.py)
    **POSITION_LINEARIZERS,
}
