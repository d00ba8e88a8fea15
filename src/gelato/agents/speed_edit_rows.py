"""The certified stage's rows of the speed edits (issue #21): their checks as linear conditions on a step.

A step changes waypoint ``i``'s speed by ``delta[4i + 3]``; every row here is on speeds only
(:mod:`gelato.agents.linear` lists the rows of the other types):

=====================  ===========================================================================
check                  rows
=====================  ===========================================================================
section, turn_speed,   ``lo_i <= v_i + delta_i <= hi_i`` at every judged waypoint, the interval of
climb                  :func:`~gelato.agents.speed_edit_checks.speed_bounds` aimed at from
                       ``buffer_fraction`` inside; ``elsewhere``: ``|v_i + delta_i - v0_i| <= 0.9
                       allowed``
trapezoidal            cruise ``|v + delta - V| <= 0.9 tol`` over the middle, the ends at ``V / 5``,
                       the ramps monotone (pairs ``delta_b - delta_a >= -(v_b - v_a) - 0.9 tol``) and
                       inside ``[V / 5, V]``
constant_acceleration  ``|v + delta - v*| <= 0.3 * residual limit`` around the engine's straight line
                       ``v*`` (:func:`gelato.engine.speed_edits.constant_acceleration_speeds`) on the
                       current path: sufficient, never exact (time depends on the speeds)
=====================  ===========================================================================

Exactness: the parts are read on the original, so a zone edit's rows state its check exactly on any
path — unless a speed constraint with a target is present and positions move (its zone, which the
judged waypoints leave out, moves with the path). A trapezoid's stretches follow the path's arc length:
exact when positions stay. Exact rows may prove a conflict (``linear_infeasibility``).
"""

from __future__ import annotations

import itertools
from typing import TYPE_CHECKING, Any

import numpy as np

from gelato.agents.linear_system import LinearSystem, RowGroup
from gelato.agents.speed_edit_checks import (
    judged,
    others_change,
    parts,
    profile_judged,
    speed_bounds,
    trapezoid_target,
)
from gelato.engine import speed_edits as se
from gelato.engine.whole_path import arc_fraction

if TYPE_CHECKING:
    from gelato.agents.linearizers import Linearization

__all__ = ["linearize_profile_kind", "linearize_speed_edit"]

_INF = np.inf


def _group(index: int, lin: Linearization, text: str, exact: bool) -> RowGroup:
    rec = lin.obs.constraints[index]
    words = getattr(rec, "text", None) or f"{rec.type} {getattr(rec, 'direction', '') or ''}".strip()
    return RowGroup(f"constraint {index}", index, f"constraint {index} ({words}): {text}", exact)


def _exact_zones(lin: Linearization) -> bool:
    """The judged waypoints do not move with the path: no targeted speed, or positions stay."""
    targeted = any(r.type == "speed" and getattr(r, "target", None) for r in lin.obs.constraints)
    return not (targeted and lin.moves_positions)


def linearize_speed_edit(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    """A section, turn_speed or climb: the speed band at each judged waypoint, the rest held."""
    obs, cfg = lin.obs, lin.cfg
    ocfg = obs.config
    v0, v1 = obs.original[:, 3], obs.modified[:, 3]
    part = parts(obs)[index]
    exact = _exact_zones(lin)
    if not part.empty:
        idx = judged(index, obs)
        if len(idx):
            lo, hi = speed_bounds(c, ocfg, v0[idx])
            can = hi >= np.maximum(lo, 0.0)  # below zero: no row (conflicts.impossible_speed says so)
            idx, lo, hi = idx[can], lo[can], hi[can]
            ref = (
                np.full(len(idx), float(c.speed)) if c.type == "section" and c.speed is not None else v0[idx]
            )
            width = np.where(np.isfinite(hi), hi - lo, _INF)
            inset = np.minimum(cfg.buffer_fraction * ref, 0.25 * width)
            lo = np.where(lo > 0.0, lo + inset, lo)
            hi = np.where(np.isfinite(hi), hi - inset, hi)
            system.add_rows(
                (4 * idx + 3)[:, None], 1.0, lo - v1[idx], hi - v1[idx],
                _group(index, lin, "the speed asked on the part of the path it names", exact),
            )  # fmt: skip
    rest = np.flatnonzero(~part.cover & ~others_change(index, obs))
    if len(rest):
        allowed = 0.9 * np.maximum(ocfg.speed_tolerance_mps, ocfg.speed_tolerance_fraction * v0[rest])
        system.add_rows(
            (4 * rest + 3)[:, None], 1.0, v0[rest] - allowed - v1[rest], v0[rest] + allowed - v1[rest],
            _group(index, lin, "speeds unchanged beyond the part and its transition", exact),
        )  # fmt: skip


def linearize_profile_kind(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    """A trapezoidal or constant_acceleration profile (see the module)."""
    if c.kind == "trapezoidal":
        _trapezoid_rows(c, index, lin, system)
    else:
        _acceleration_rows(c, index, lin, system)


def _trapezoid_rows(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    obs = lin.obs
    ocfg = obs.config
    v1 = obs.modified[:, 3]
    n = len(v1)
    exact = not lin.moves_positions  # the stretches follow the path's arc length
    cruise, low, tol, tol_low = trapezoid_target(c, obs)
    r = ocfg.trapezoid_ramp_fraction
    s = arc_fraction(obs.modified[:, :3])
    ok = profile_judged(obs, index)
    keep, keep_low = 0.9 * tol, 0.9 * tol_low
    middle = np.flatnonzero(ok & (s >= r) & (s <= 1.0 - r))
    system.add_rows(
        (4 * middle + 3)[:, None], 1.0, cruise - keep - v1[middle], cruise + keep - v1[middle],
        _group(index, lin, f"cruise at {cruise:.3g} m/s over the middle", exact),
    )  # fmt: skip
    ends = np.array([i for i in (0, n - 1) if ok[i]], dtype=np.int64)
    system.add_rows(
        (4 * ends + 3)[:, None], 1.0, low - keep_low - v1[ends], low + keep_low - v1[ends],
        _group(index, lin, f"start and end at {low:.3g} m/s", exact),
    )  # fmt: skip
    step = 0.9 * ocfg.ramp_tolerance_mps
    for mask, sign in ((ok & (s <= r), 1.0), (ok & (s >= 1.0 - r), -1.0)):
        ramp = np.flatnonzero(mask)
        system.add_rows(
            (4 * ramp + 3)[:, None], 1.0, low - keep_low - v1[ramp], cruise + keep - v1[ramp],
            _group(index, lin, "the ramps between the end and the cruise speed", exact),
        )  # fmt: skip
        for a, b in itertools.pairwise(ramp):
            if b != a + 1:
                continue
            gap = sign * (v1[b] - v1[a])  # >= -step: no step against the ramp
            system.add(
                [4 * b + 3, 4 * a + 3], [sign, -sign], -step - gap, _INF,
                _group(index, lin, "monotone ramps", exact),
            )  # fmt: skip


def _acceleration_rows(c: Any, index: int, lin: Linearization, system: LinearSystem) -> None:
    obs, ecfg = lin.obs, lin.ctx.engine
    ocfg = obs.config
    p, v1 = obs.modified[:, :3], obs.modified[:, 3]
    mean = se.mean_speed(obs.original[:, :3], obs.original[:, 3])
    change = se.default_factor(
        "slower" if c.direction == "slower" else "faster",
        float(c.intensity),
        ecfg.default_slower_factor,
        ecfg.default_faster_factor,
    )
    target, _ = se.constant_acceleration_speeds(p, mean, c.direction, c.acceleration, change)
    idx = np.flatnonzero(profile_judged(obs, index))
    band = 0.3 * ocfg.acceleration_residual_fraction * mean
    system.add_rows(
        (4 * idx + 3)[:, None], 1.0, target[idx] - band - v1[idx], target[idx] + band - v1[idx],
        _group(index, lin, "speeds on a straight line in time", False),
    )  # fmt: skip
