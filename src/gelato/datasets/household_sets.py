"""DS.2 / DS.3 command sets: deliberate interactions with room, and sets that provably cannot hold.

:func:`draw_command_set` draws 2–4 records. Most sets are feasible: often built around a deliberate
interaction of :data:`INTERACTIONS` whose two commands pull against each other but leave room (a
witness of :mod:`gelato.datasets.household_proofs` says so); the other commands are refused when they
repeat, pull against one already chosen, or provably conflict with one (or with the fixed start).
About one set in seven is built around a family of :data:`INFEASIBLE` instead — e.g. within 3 cm of
A but at least 25 cm from B, where no point within 3.5 cm of A is farther than 16 cm from B — and
carries the proof (:func:`~gelato.datasets.household_proofs.find_conflicts`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from gelato.datasets import household_proofs as proofs
from gelato.datasets.commands import (
    _AMOUNTS_M,
    _CLEARANCES_M,
    _DIRECTIONS,
    _FASTER_FACTORS,
    _MAX_DISTANCES_M,
    _MIN_DISTANCES_M,
    _SLOWER_FACTORS,
    CommandConfig,
    SceneContext,
    _choice,
    _intensity,
    _target,
    draw_record,
)

__all__ = ["INFEASIBLE", "INTERACTIONS", "CommandSet", "Family", "draw_command_set"]


# -- DS.2 / DS.3: deliberate interactions that leave room -------------------------------------------
def _neighbour_pairs(ctx: SceneContext, cfg: CommandConfig) -> list[tuple[str, str]]:
    """Ordered pairs of distinct tabletop objects whose centres are closer than ``cfg.neighbours_m``."""
    scene = ctx.household.scene
    names = list(ctx.household.tabletop)
    return [
        (a, b)
        for a in names
        for b in names
        if a != b
        and float(np.linalg.norm(scene.object(a).position - scene.object(b).position)) < cfg.neighbours_m
    ]


def _closer_farther_neighbours(
    rng: np.random.Generator, ctx: SceneContext, cfg: CommandConfig
) -> list[dict[str, Any]]:
    pairs = _neighbour_pairs(ctx, cfg)
    i_near, i_far = _intensity(rng, cfg), _intensity(rng, cfg)
    for k in rng.permutation(len(pairs)):
        a, b = pairs[int(k)]
        if proofs.room_closer_farther(ctx, cfg.observer, a, b, i_near, i_far):
            return [
                {"type": "distance", "direction": "closer", "target": a, "intensity": i_near},
                {"type": "distance", "direction": "farther", "target": b, "intensity": i_far},
            ]
    return []


def _local_and_global_speed(
    rng: np.random.Generator, ctx: SceneContext, cfg: CommandConfig
) -> list[dict[str, Any]]:
    slower_near = bool(rng.random() < 0.5)
    target = _target(rng, ctx, list(ctx.household.tabletop), cfg)
    i_near, i_global = _intensity(rng, cfg), _intensity(rng, cfg)
    if not proofs.room_speed_near_and_global(ctx, cfg.observer, target, slower_near, i_near, i_global):
        return []
    return [
        {
            "type": "speed",
            "direction": "slower" if slower_near else "faster",
            "target": target,
            "intensity": i_near,
        },
        {"type": "speed", "direction": "faster" if slower_near else "slower", "intensity": i_global},
    ]


def _above_and_down(rng: np.random.Generator, ctx: SceneContext, cfg: CommandConfig) -> list[dict[str, Any]]:
    names = list(ctx.household.tabletop)
    i_down = _intensity(rng, cfg)
    for k in rng.permutation(len(names)):
        target = names[int(k)]
        if proofs.room_above_and_down(ctx, cfg.observer, target, i_down):
            return [
                {"type": "above", "direction": "up", "target": target, "intensity": 1.0},
                {"type": "cartesian", "direction": "down", "intensity": i_down},
            ]
    return []


def _closer_and_slower(
    rng: np.random.Generator, ctx: SceneContext, cfg: CommandConfig
) -> list[dict[str, Any]]:
    target = _target(rng, ctx, list(ctx.household.tabletop), cfg)
    i_near = _intensity(rng, cfg)
    if not proofs.room_closer_and_slower(ctx, cfg.observer, target, i_near):
        return []
    return [
        {"type": "distance", "direction": "closer", "target": target, "intensity": i_near},
        {"type": "speed", "direction": "slower", "target": target, "intensity": _intensity(rng, cfg)},
    ]


def _farther_and_sideways(
    rng: np.random.Generator, ctx: SceneContext, cfg: CommandConfig
) -> list[dict[str, Any]]:
    target = _target(rng, ctx, list(ctx.household.tabletop), cfg)
    i_far, direction, i_side = _intensity(rng, cfg), str(_choice(rng, _DIRECTIONS[:4])), _intensity(rng, cfg)
    if not proofs.room_farther_sideways(ctx, cfg.observer, target, i_far, direction, i_side):
        return []
    return [
        {"type": "distance", "direction": "farther", "target": target, "intensity": i_far},
        {"type": "cartesian", "direction": direction, "intensity": i_side},
    ]


Builder = Callable[[np.random.Generator, SceneContext, CommandConfig], list[dict[str, Any]]]


class Family(NamedTuple):
    """How a deliberate interaction is built: its records (none when the scene has no room for it)."""

    build: Builder
    tension: bool  #: its commands pull against each other (DS.3 joins them with "but" more often)
    weight: float = 1.0  #: how often it is tried first, relative to the others of its table


#: feasible interaction -> its family. Each builder returns its pair only when a witness of
#: :mod:`~gelato.datasets.household_proofs` shows room for both commands together.
INTERACTIONS: dict[str, Family] = {
    "closer_farther_neighbours": Family(_closer_farther_neighbours, True),
    "local_and_global_speed": Family(_local_and_global_speed, True),
    "above_and_down": Family(_above_and_down, True),
    "closer_and_slower": Family(_closer_and_slower, False),
    "farther_and_sideways": Family(_farther_and_sideways, False),
}


# -- DS.2 / DS.3: sets built so that their constraints cannot all hold -------------------------------
_FAR_FROM_START_M = (0.4, 0.5)  #: beyond_the_start may also ask for these
_OPPOSITE = {"left": "right", "right": "left", "front": "back", "back": "front", "up": "down", "down": "up"}


def _global_shift(rng: np.random.Generator, direction: str, cfg: CommandConfig) -> dict[str, Any]:
    record: dict[str, Any] = {"type": "cartesian", "direction": direction}
    if rng.random() < cfg.metric_probability:
        return record | {"intensity": 1.0, "amount": float(_choice(rng, _AMOUNTS_M))}
    return record | {"intensity": _intensity(rng, cfg)}


def _global_speed(rng: np.random.Generator, slower: bool, cfg: CommandConfig) -> dict[str, Any]:
    record: dict[str, Any] = {"type": "speed", "direction": "slower" if slower else "faster"}
    if rng.random() < cfg.metric_probability:
        return record | {
            "intensity": 1.0,
            "factor": float(_choice(rng, _SLOWER_FACTORS if slower else _FASTER_FACTORS)),
        }
    return record | {"intensity": _intensity(rng, cfg)}


def _opposite_shifts(rng: np.random.Generator, ctx: SceneContext, cfg: CommandConfig) -> list[dict[str, Any]]:
    direction = str(_choice(rng, _DIRECTIONS))
    return [_global_shift(rng, direction, cfg), _global_shift(rng, _OPPOSITE[direction], cfg)]


def _two_amounts(rng: np.random.Generator, ctx: SceneContext, cfg: CommandConfig) -> list[dict[str, Any]]:
    tol = cfg.observer
    pairs = [
        (a, b)
        for a in _AMOUNTS_M
        for b in _AMOUNTS_M
        if a + proofs.amount_tolerance(a, tol) < b - proofs.amount_tolerance(b, tol)
    ]
    direction = str(_choice(rng, _DIRECTIONS))
    pair = list(_choice(rng, pairs))
    if rng.random() < 0.5:
        pair.reverse()
    return [{"type": "cartesian", "direction": direction, "intensity": 1.0, "amount": float(a)} for a in pair]


def _speed_both_ways(rng: np.random.Generator, ctx: SceneContext, cfg: CommandConfig) -> list[dict[str, Any]]:
    slower_first = bool(rng.random() < 0.5)
    return [_global_speed(rng, slower_first, cfg), _global_speed(rng, not slower_first, cfg)]


def _two_global_factors(
    rng: np.random.Generator, ctx: SceneContext, cfg: CommandConfig
) -> list[dict[str, Any]]:
    slower = bool(rng.random() < 0.5)
    values = _SLOWER_FACTORS if slower else _FASTER_FACTORS
    phi = cfg.observer.factor_tolerance_fraction
    pairs = [(a, b) for a in values for b in values if a * (1.0 + phi) < b * (1.0 - phi)]
    pair = list(_choice(rng, pairs))
    if rng.random() < 0.5:
        pair.reverse()
    direction = "slower" if slower else "faster"
    return [{"type": "speed", "direction": direction, "intensity": 1.0, "factor": float(f)} for f in pair]


def _above_and_below(rng: np.random.Generator, ctx: SceneContext, cfg: CommandConfig) -> list[dict[str, Any]]:
    hs = ctx.household
    names = list(hs.overhead) if hs.overhead and rng.random() < 0.7 else list(hs.tabletop)
    target = str(_choice(rng, names))
    out = []
    for kind, direction in (("above", "up"), ("below", "down")):
        record: dict[str, Any] = {"type": kind, "direction": direction, "target": target, "intensity": 1.0}
        if rng.random() < cfg.metric_probability:
            record["clearance"] = float(_choice(rng, _CLEARANCES_M))
        out.append(record)
    if rng.random() < 0.5:
        out.reverse()
    return out


def _within_and_beyond_neighbours(
    rng: np.random.Generator, ctx: SceneContext, cfg: CommandConfig
) -> list[dict[str, Any]]:
    tol = cfg.observer.metric_tolerance_m
    options = [
        (a, b, within, beyond)
        for a, b in _neighbour_pairs(ctx, cfg)
        for reach in [proofs.reach_bound(ctx, a, b)]
        for within in _MAX_DISTANCES_M
        for beyond in _MIN_DISTANCES_M
        if within + tol + reach + cfg.proof_slack_m < beyond - tol
    ]
    if not options:
        return []
    a, b, within, beyond = options[int(rng.integers(len(options)))]
    return [
        {"type": "distance", "direction": "closer", "target": a, "intensity": 1.0, "max_distance": within},
        {"type": "distance", "direction": "farther", "target": b, "intensity": 1.0, "min_distance": beyond},
    ]


def _beyond_the_start(
    rng: np.random.Generator, ctx: SceneContext, cfg: CommandConfig
) -> list[dict[str, Any]]:
    hs, obs = ctx.household, cfg.observer
    options = [
        (name, beyond)
        for name in (*hs.tabletop, *hs.overhead)
        for d0 in [float(ctx.distances[0, hs.scene.index(name)])]
        for beyond in (*_MIN_DISTANCES_M, *_FAR_FROM_START_M)
        if d0 + obs.position_tolerance_m + cfg.proof_slack_m < beyond - obs.metric_tolerance_m
    ]
    if not options:
        return []
    name, beyond = options[int(rng.integers(len(options)))]
    return [
        {"type": "distance", "direction": "farther", "target": name, "intensity": 1.0, "min_distance": beyond}
    ]


#: infeasible family -> its family. Every one is proved by
#: :func:`gelato.datasets.household_proofs.find_conflicts`; ``beyond_the_start`` is one command against
#: the fixed first waypoint. The two that need the scene's geometry (and are not always available) are
#: tried first twice as often.
INFEASIBLE: dict[str, Family] = {
    "opposite_shifts": Family(_opposite_shifts, True),
    "two_amounts": Family(_two_amounts, True),
    "speed_both_ways": Family(_speed_both_ways, True),
    "two_global_factors": Family(_two_global_factors, True),
    "above_and_below": Family(_above_and_below, True),
    "within_and_beyond_neighbours": Family(_within_and_beyond_neighbours, True, 2.0),
    "beyond_the_start": Family(_beyond_the_start, True, 2.0),
}


def _tries(rng: np.random.Generator, table: dict[str, Family]) -> list[str]:
    """The table's names in a random order, heavier ones more often first."""
    names = list(table)
    weights = np.array([table[n].weight for n in names], dtype=np.float64)
    return [
        names[int(i)]
        for i in rng.choice(len(names), size=len(names), replace=False, p=weights / weights.sum())
    ]


_AXIS = {"left": "x", "right": "x", "front": "y", "back": "y", "up": "z", "down": "z"}


def _clash(a: dict[str, Any], b: dict[str, Any]) -> bool:
    """Whether two records repeat or pull against each other (only deliberate interactions may)."""
    ta, tb = a["type"], b["type"]
    same_target = a.get("target") == b.get("target")
    if ta == tb and a["direction"] == b["direction"] and same_target:
        return True
    if ta == tb == "distance":
        return same_target
    if ta == tb == "speed":
        # opposite changes at one place, or a global change beside a local one in the other sense
        return a["direction"] != b["direction"] and (
            same_target or not a.get("target") or not b.get("target")
        )
    if ta == tb == "cartesian":
        return _AXIS[a["direction"]] == _AXIS[b["direction"]]
    vertical = {ta, tb} & {"above", "below"}
    if vertical and "cartesian" in (ta, tb):
        box, cart = (a, b) if ta != "cartesian" else (b, a)
        against = "down" if box["type"] == "above" else "up"
        return cart["direction"] == against and cart.get("target") in (None, box["target"])
    return False


class CommandSet(NamedTuple):
    """A DS.2/3 command set: records in the user's order, the deliberate interactions, the proofs."""

    records: list[dict[str, Any]]  #: constraint records with ``order``
    interactions: list[dict[str, Any]]  #: ``{"kind", "constraints", "tension", "feasible"}``
    #: :func:`~gelato.datasets.household_proofs.find_conflicts` (empty: feasible)
    conflicts: list[dict[str, Any]]


def draw_command_set(rng: np.random.Generator, ctx: SceneContext, cfg: CommandConfig) -> CommandSet:
    """2–4 records in the user's order (``order`` set), the deliberate interactions and the conflicts.

    With ``cfg.infeasible_probability`` the set is built around a family of :data:`INFEASIBLE`, else
    (with ``cfg.interaction_probability``) around an interaction of :data:`INTERACTIONS`; the other
    records are drawn like DS.1's and refused when they clash with one already chosen or provably
    conflict with it (or with the fixed start), so the conflicts are exactly the family's.

    Raises:
        RuntimeError: a family's records were not proved in conflict, or a feasible set was (a bug).
    """
    k = int(rng.integers(*cfg.commands))
    records: list[dict[str, Any]] = []
    interactions: list[dict[str, Any]] = []
    u = rng.random()
    infeasible = u < cfg.infeasible_probability
    if (
        infeasible
        or u < cfg.infeasible_probability + (1.0 - cfg.infeasible_probability) * cfg.interaction_probability
    ):
        table = INFEASIBLE if infeasible else INTERACTIONS
        for name in _tries(rng, table):
            built = table[name].build(rng, ctx, cfg)
            if built:
                records.extend(built)
                interactions.append(
                    {"kind": name, "constraints": list(range(len(built))), "tension": table[name].tension,
                     "feasible": not infeasible}
                )  # fmt: skip
                break
    for _ in range(40):
        if len(records) >= k:
            break
        record = draw_record(rng, ctx, cfg)
        if not any(_clash(record, other) for other in records) and not proofs.adds_conflict(
            record, records, ctx, cfg.observer
        ):
            records.append(record)
    order = [int(i) for i in rng.permutation(len(records))]
    position = {old: new for new, old in enumerate(order)}
    ordered = [dict(records[old], order=new) for new, old in enumerate(order)]
    for item in interactions:
        item["constraints"] = sorted(position[i] for i in item["constraints"])
    conflicts = proofs.find_conflicts(ordered, ctx, cfg.observer)
    groups = [sorted(c["constraints"]) for c in conflicts]
    for item in interactions:
        if not item["feasible"] and item["constraints"] not in groups:
            raise RuntimeError(f"the {item['kind']} set {ordered} was not proved infeasible")
    if bool(conflicts) != any(not item["feasible"] for item in interactions):
        raise RuntimeError(f"a set meant to be feasible has provable conflicts: {conflicts}")
    return CommandSet(ordered, interactions, conflicts)
