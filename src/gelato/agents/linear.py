"""The observer's checks as linear conditions on a step of the path (for :mod:`gelato.agents.certified`).

A step ``delta`` changes every waypoint ``i`` of the current path ``P`` by ``delta[4i : 4i + 3]``
(metres) and its speed by ``delta[4i + 3]`` (m/s). Each check becomes rows ``l <= c . delta <= u``:

==================  =====================================================================================
check               rows (``d`` signed distance, ``n`` outward normal at the closest point, both at ``P``)
==================  =====================================================================================
closer              ``mean_S (d_i + n_i . delta_i) <= before - threshold`` over the nearest waypoints S
farther             ``d_i + n_i . delta_i >= before + threshold`` at every movable waypoint near enough
min_distance        ``d_i + n_i . delta_i >= min_distance`` at every movable waypoint near enough
max_distance        ``d_i + n_i . delta_i <= max_distance`` over S
cartesian           ``mean_idx (P_i + delta_i - O_i) . u >= threshold`` (exact)
amount              ``(P_i + delta_i - O_i) . u <= amount + tol`` (exact), and ``>= amount - tol`` at
                    the waypoint of the largest shift
speed               ``sum_idx v_i <= (1 - t) sum_idx v0_i`` (``>= (1 + t)`` faster)
factor / within     ``v0_i (f - tol) <= v_i <= v0_i (f + tol)``; ``|v_i - v0_i| <= allowed`` outside
above / below       ``gap_i + u . delta_i >= clearance`` over the footprint; with no waypoint over it,
                    the waypoint nearest it is brought over its centre (a square inside the footprint)
safety              ``d + n . delta >= margin`` at waypoints and segment samples near an object
fixed start         ``delta_0 = 0``; unchanged positions / speeds pinned to the original
==================  =====================================================================================

A row is *exact* when it states its check exactly (not a local linearisation): only exact rows may
prove a conflict. The table :data:`LINEARIZERS` maps constraint type to its function.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from gelato.agents.checks import CHECKS, Observation, _cartesian_affected, _speed_waypoints
from gelato.agents.footprint import line_interval
from gelato.agents.safety import sample_segments
from gelato.agents.verdict import Check, Verdict
from gelato.agents.whole_path import end_index, ends_moved, moves_start
from gelato.constraints import SpeedConstraint
from gelato.engine.whole_path import arc_fraction

if TYPE_CHECKING:
    import scipy.sparse as sp

    from gelato.agents.certified import CertifyConfig
    from gelato.agents.strategies import AgentContext

__all__ = ["LINEARIZERS", "LinearSystem", "RowGroup", "build_system", "subset"]

Array = NDArray[np.float64]
_INF = np.inf
_CLAIM_GAP = 3  #: waypoints brought over two different objects stand more than this many apart


@dataclass(frozen=True)
class RowGroup:
    """What a block of rows states: its key (``"constraint 2"``, ``"fixed_start"``), words, exactness."""

    key: str
    constraint: int | None
    text: str
    exact: bool


@dataclass
class LinearSystem:
    """Rows ``lower <= C delta <= upper`` over ``4N`` unknowns, each with its :class:`RowGroup`."""

    n_waypoints: int
    rows: list[NDArray[np.int64]] = field(default_factory=list)
    cols: list[NDArray[np.int64]] = field(default_factory=list)
    vals: list[Array] = field(default_factory=list)
    lo: list[float] = field(default_factory=list)
    hi: list[float] = field(default_factory=list)
    groups: list[RowGroup] = field(default_factory=list)

    @property
    def n_rows(self) -> int:
        return len(self.lo)

    @property
    def lower(self) -> Array:
        return np.asarray(self.lo, dtype=np.float64)

    @property
    def upper(self) -> Array:
        return np.asarray(self.hi, dtype=np.float64)

    def add(self, cols: Any, vals: Any, lo: float, hi: float, group: RowGroup) -> None:
        """One row ``lo <= sum vals * delta[cols] <= hi``."""
        self.add_rows(np.reshape(cols, (1, -1)), np.reshape(vals, (1, -1)), [lo], [hi], group)

    def add_rows(self, cols: Any, vals: Any, lo: Any, hi: Any, group: RowGroup) -> None:
        """``K`` rows at once: ``cols``, ``vals`` ``(K, C)`` (C terms a row), ``lo``, ``hi`` ``(K,)``."""
        cols_a = np.asarray(cols, dtype=np.int64)
        k = len(cols_a)
        if k == 0:
            return
        cols_a = cols_a.reshape(k, -1)
        vals_a = np.asarray(vals, dtype=np.float64)
        vals_a = np.broadcast_to(vals_a if vals_a.ndim == 0 else vals_a.reshape(k, -1), cols_a.shape)
        r0 = self.n_rows
        self.rows.append(np.repeat(np.arange(r0, r0 + k), cols_a.shape[1]))
        self.cols.append(cols_a.ravel())
        self.vals.append(np.ascontiguousarray(vals_a).ravel())
        self.lo.extend(np.broadcast_to(np.asarray(lo, dtype=np.float64), (k,)).tolist())
        self.hi.extend(np.broadcast_to(np.asarray(hi, dtype=np.float64), (k,)).tolist())
        self.groups.extend([group] * k)

    def triplets(self) -> tuple[NDArray[np.int64], NDArray[np.int64], Array]:
        """``(row, column, value)`` of every nonzero coefficient."""
        if not self.rows:
            return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
        return np.concatenate(self.rows), np.concatenate(self.cols), np.concatenate(self.vals)

    def matrix(self) -> sp.csr_matrix:
        import scipy.sparse as sp  # here, not at import: most reshapes never build the matrix

        if not self.rows:
            return sp.csr_matrix((self.n_rows, 4 * self.n_waypoints))
        data = (np.concatenate(self.vals), (np.concatenate(self.rows), np.concatenate(self.cols)))
        return sp.csr_matrix(data, shape=(self.n_rows, 4 * self.n_waypoints), dtype=np.float64)


def pos_cols(i: int | NDArray[np.int64]) -> NDArray[np.int64]:
    """Columns of waypoint ``i``'s position change ``(..., 3)``."""
    return 4 * np.asarray(i, dtype=np.int64)[..., None] + np.arange(3)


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
def linearize_cartesian(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    obs, cfg = lin.obs, lin.cfg
    u = obs.scene.axes.direction(c.direction)
    idx, which = _cartesian_affected(c, obs)
    if len(idx) == 0:
        return
    shift = (obs.modified[idx, :3] - obs.original[idx, :3]) @ u
    main = lin.check(index, "cartesian")
    if main is not None:
        need = main.threshold + cfg.buffer_m
        system.add(
            pos_cols(idx), np.tile(u / len(idx), (len(idx), 1)), need - float(shift.mean()), _INF,
            _group(index, lin, f"mean shift along {c.direction!r} of {which} >= {main.threshold:.4g} m",
                   True),
        )  # fmt: skip
    amount = lin.check(index, "amount")
    if c.amount is not None and amount is not None:
        tol = max(obs.config.amount_tolerance_m, obs.config.amount_tolerance_fraction * c.amount)
        top = c.amount + tol - cfg.buffer_m
        for j, i in enumerate(idx):
            if not lin.movable[i]:
                continue
            system.add(
                pos_cols(i), u, -_INF, top - shift[j],
                _group(index, lin, f"no waypoint shifted more than {c.amount + tol:.4g} m along "
                       f"{c.direction!r}", True),
            )  # fmt: skip
        j = int(np.argmax(np.where(lin.movable[idx], shift, -_INF)))
        if np.isfinite(shift[j]):
            system.add(
                pos_cols(idx[j]), u, c.amount - tol + cfg.buffer_m - shift[j], _INF,
                _group(index, lin, f"some waypoint shifted {c.amount:g} m along {c.direction!r}", False),
            )  # fmt: skip


# -- speed ------------------------------------------------------------------------------------------
def linearize_speed(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    obs, cfg = lin.obs, lin.cfg
    ocfg = obs.config
    v0, v1 = obs.original[:, 3], obs.modified[:, 3]
    idx, which, stand_in = _speed_waypoints(c, obs)
    exact = not c.target or not lin.moves_positions  # the zone moves with the path otherwise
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
    if c.factor is not None and not stand_in:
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
            tol = (
                max(obs.config.amount_tolerance_m, obs.config.amount_tolerance_fraction * c.amount)
                - cfg.buffer_m
            )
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


# -- what every path must keep ------------------------------------------------------------------------
def _safety_rows(lin: Linearization, system: LinearSystem) -> None:
    ctx, obs, cfg = lin.ctx, lin.obs, lin.cfg
    scene = obs.scene
    if not len(scene):
        return
    margin = obs.config.margin_m
    required = np.full(len(scene), margin)
    original = ctx.judge.original_clearance
    if original is not None and obs.config.inherit_original_violations:
        required = np.minimum(required, original - 1e-9)
    reach = required + cfg.activation_m + lin.step_m
    group = RowGroup("safety", None, f"every point at least {margin:g} m from every object", False)
    sd = obs.sd_modified
    wi, wm = np.nonzero((sd < reach[None, :]) & lin.movable[:, None])
    system.add_rows(pos_cols(wi), lin.normals[wi, wm], required[wm] + cfg.buffer_m - sd[wi, wm], _INF, group)
    pts = obs.modified[:, :3]
    samples, segment = sample_segments(pts, obs.config.segment_spacing_m)
    if not len(samples):
        return
    lower = scene.signed_distances(samples)
    si, sm = np.nonzero(lower < reach[None, :])
    if not len(si):
        return
    q = scene.query(samples[np.unique(si)])
    where = {int(s_): k for k, s_ in enumerate(np.unique(si))}
    rows_at = np.array([where[int(s_)] for s_ in si], dtype=np.int64)
    normal = q.normals[rows_at, sm]
    seg = pts[segment + 1] - pts[segment]
    frac = np.einsum("ij,ij->i", samples - pts[segment], seg) / np.maximum(
        np.einsum("ij,ij->i", seg, seg), 1e-18
    )
    a, b = segment[si], segment[si] + 1
    w_a = ((1.0 - frac[si]) * lin.movable[a])[:, None]
    w_b = (frac[si] * lin.movable[b])[:, None]
    keep = (w_a[:, 0] > 0.0) | (w_b[:, 0] > 0.0)
    cols = np.concatenate([pos_cols(a), pos_cols(b)], axis=1)[keep]
    vals = np.concatenate([w_a * normal, w_b * normal], axis=1)[keep]
    system.add_rows(cols, vals, (required[sm] + cfg.buffer_m - lower[si, sm])[keep], _INF, group)


def _fixed_rows(lin: Linearization, system: LinearSystem, slack_m: float = 0.0) -> None:
    """The fixed ends (each coordinate within ``slack_m`` of where it was) and the unchanged channels."""
    obs = lin.obs
    n = len(obs.original)
    changes = {CHECKS[rec.type].changes for rec in obs.constraints}
    for i in np.flatnonzero(~lin.movable):
        key = "fixed_start" if i == 0 else "fixed_goal"
        group = RowGroup(key, None, f"waypoint {i} stays where it is ({key.replace('_', ' ')})", True)
        target = obs.original[i, :3] - obs.modified[i, :3] if i == 0 else np.zeros(3)
        for a in range(3):
            system.add([4 * i + a], [1.0], target[a] - slack_m, target[a] + slack_m, group)
    if "positions" not in changes:
        group = RowGroup("positions_unchanged", None, "positions stay (no geometric constraint)", True)
        idx = np.flatnonzero(lin.movable)
        back = (obs.original[idx, :3] - obs.modified[idx, :3]).ravel()
        system.add_rows(pos_cols(idx).reshape(-1, 1), 1.0, back, back, group)
    if "speeds" not in changes:
        v0, v1 = obs.original[:, 3], obs.modified[:, 3]
        allowed = 0.9 * np.maximum(obs.config.speed_tolerance_mps, obs.config.speed_tolerance_fraction * v0)
        group = RowGroup("speeds_unchanged", None, "speeds stay (no speed constraint)", True)
        system.add_rows((4 * np.arange(n) + 3)[:, None], 1.0, v0 - allowed - v1, v0 + allowed - v1, group)


def build_system(
    ctx: AgentContext,
    obs: Observation,
    verdict: Verdict,
    cfg: CertifyConfig,
    *,
    exact_only: bool = False,
    memory: dict[Any, Any] | None = None,
    radius_m: float | None = None,
) -> LinearSystem:
    """Every check of ``verdict`` at the path ``obs.modified`` as rows on the step (see the module).

    With ``exact_only`` only the rows that state their check exactly are kept (for proving conflicts).
    ``memory`` carries the waypoints chosen for a condition from one step to the next; ``radius_m`` is
    the step's trust region (``cfg.trust_m`` when None).
    """
    n = len(obs.modified)
    movable = np.ones(n, dtype=bool)
    if obs.config.fixed_start and not moves_start(obs.constraints):
        movable[0] = False
    if ctx.engine.goal == "fixed":
        movable[-1] = False
    changes = {CHECKS[rec.type].changes for rec in obs.constraints}
    normals = obs.scene.query(obs.modified[:, :3]).normals if len(obs.scene) else np.zeros((n, 0, 3))
    lin = Linearization(
        ctx,
        obs,
        verdict,
        cfg,
        normals,
        movable,
        "positions" in changes,
        {} if memory is None else memory,
        cfg.trust_m if radius_m is None else radius_m,
    )
    system = LinearSystem(n)
    for i, rec in enumerate(obs.constraints):
        LINEARIZERS[rec.type](rec, i, lin, system)
    if not exact_only:
        _safety_rows(lin, system)
    # a proof may not lean on pinning the start harder than the observer does: it allows a move of
    # position_tolerance_m, and the box of that half-width holds every such move
    _fixed_rows(lin, system, obs.config.position_tolerance_m if exact_only else 0.0)
    if exact_only:
        keep = [r for r, g in enumerate(system.groups) if g.exact]
        return subset(system, keep)
    return system


def subset(system: LinearSystem, keep: list[int]) -> LinearSystem:
    """The rows ``keep`` of ``system`` (in that order) as a system of their own."""
    out = LinearSystem(system.n_waypoints)
    if not keep:
        return out
    coo = system.matrix()[keep].tocoo()
    out.rows, out.cols, out.vals = [coo.row.astype(np.int64)], [coo.col.astype(np.int64)], [coo.data]
    out.lo = [system.lo[r] for r in keep]
    out.hi = [system.hi[r] for r in keep]
    out.groups = [system.groups[r] for r in keep]
    return out
