"""Which constraints a household sample asks for: the options, the scene context and single commands.

:func:`draw_record` draws one constraint record for a scene (DS.1's command, and the commands that fill
a DS.2/3 set, :mod:`gelato.datasets.household_sets`) — one of the paper's three categories
(cartesian, speed, object-relative distance) or ``above`` / ``below`` — with an intensity or, in about
a third of the cases, a metric target (``amount``, ``factor``, ``within``, ``min_distance``,
``max_distance``, ``clearance``). Targets are mostly objects the initial path passes within the usual
influence range, and sometimes objects beyond it, so that the refinement loop matters.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.agents.verdict import ObserverConfig
from gelato.datasets import household_proofs as proofs
from gelato.datasets.household import HouseholdScene

__all__ = ["CommandConfig", "SceneContext", "draw_record", "refer"]

_INTENSITIES = (0.7, 1.0, 1.5)
_MAX_DISTANCES_M = (0.02, 0.03, 0.05, 0.08, 0.1)
_MIN_DISTANCES_M = (0.1, 0.15, 0.2, 0.25, 0.3)
_AMOUNTS_M = (0.03, 0.05, 0.1, 0.15, 0.2)
_SLOWER_FACTORS = (0.25, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8)
_FASTER_FACTORS = (1.2, 1.3, 1.5, 2.0, 3.0)
_WITHIN_M = (0.05, 0.1, 0.15, 0.2)
_ZONE_ROOM_M = 0.005  #: a drawn ``within`` reaches at least this far past the path's nearest approach
_CLEARANCES_M = (0.03, 0.05, 0.08, 0.1, 0.15)
_DIRECTIONS = ("left", "right", "front", "back", "up", "down")


@dataclass(frozen=True)
class CommandConfig:
    """How commands are drawn."""

    type_weights: tuple[tuple[str, float], ...] = (
        ("cartesian", 0.25),
        ("speed", 0.25),
        ("distance", 0.30),
        ("above_below", 0.20),
    )
    metric_probability: float = 0.3  #: a metric target instead of an intensity word
    intensity_p: tuple[float, float, float] = (0.25, 0.5, 0.25)  #: of weights 0.7, 1.0, 1.5
    influence_range_m: float = 0.3  #: "near" objects: the initial path passes closer than this
    far_target_probability: float = 0.35  #: a target beyond the influence range, when there is one
    category_reference_probability: float = 0.3  #: "the vase" for the only vase
    cartesian_target_probability: float = 0.2  #: "go higher when passing the bowl"
    global_speed_probability: float = 0.2  #: "slow down" with no object
    below_probability: float = 0.35  #: of above/below commands, when something hangs above the table
    interaction_probability: float = 0.6  #: DS.2/3, feasible sets: built around a deliberate interaction
    infeasible_probability: float = 0.15  #: DS.2/3: a set built so that its constraints cannot all hold
    proof_slack_m: float = 0.01  #: metric infeasible sets miss the observer's bound by at least this
    neighbours_m: float = 0.35  #: "next to each other": centres closer than this
    commands: tuple[int, int] = (2, 5)  #: DS.2/3: U{2..4} commands
    #: the thresholds the proofs and witnesses are stated in (the observer's defaults)
    observer: ObserverConfig = field(default_factory=ObserverConfig)


@dataclass(frozen=True)
class SceneContext:
    """A scene with its initial path ``(N, 4)`` and the path's clearance to each object (metres)."""

    household: HouseholdScene
    clearance_m: dict[str, float] = field(default_factory=dict)
    path: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 4)), repr=False, compare=False)

    @cached_property
    def distances(self) -> NDArray[np.float64]:
        """``(N, M)`` signed distance (m) of each waypoint of ``path`` to each object's surface."""
        return self.household.scene.signed_distances(np.asarray(self.path, dtype=np.float64)[:, :3])

    def split_by_range(self, names: list[str], range_m: float) -> tuple[list[str], list[str]]:
        near = [n for n in names if self.clearance_m[n] < range_m]
        return near, [n for n in names if self.clearance_m[n] >= range_m]


def _choice(rng: np.random.Generator, values: tuple[Any, ...] | list[Any]) -> Any:
    return values[int(rng.integers(len(values)))]


def refer(rng: np.random.Generator, ctx: SceneContext, name: str, cfg: CommandConfig) -> str:
    """How the instruction calls an object: its name, or its category when that is unique."""
    categories = ctx.household.categories
    category = categories.get(name, name)
    unique = sum(1 for c in categories.values() if c == category) == 1
    return category if unique and rng.random() < cfg.category_reference_probability else name


def _target(rng: np.random.Generator, ctx: SceneContext, names: list[str], cfg: CommandConfig) -> str:
    near, far = ctx.split_by_range(names, cfg.influence_range_m)
    if far and (not near or rng.random() < cfg.far_target_probability):
        return str(_choice(rng, far))
    return str(_choice(rng, near))


def _prefer(rng: np.random.Generator, values: tuple[float, ...], keep: Callable[[float], bool]) -> float:
    """A value that makes the command non-trivial (``keep``), else any value."""
    good = [v for v in values if keep(v)]
    return float(_choice(rng, good or list(values)))


def _intensity(rng: np.random.Generator, cfg: CommandConfig) -> float:
    return float(_INTENSITIES[int(rng.choice(3, p=cfg.intensity_p))])


def draw_record(
    rng: np.random.Generator, ctx: SceneContext, cfg: CommandConfig, kind: str | None = None
) -> dict[str, Any]:
    """One constraint record (keys in the contract's order; no ``text`` yet)."""
    hs = ctx.household
    if kind is None:
        kinds, weights = zip(*cfg.type_weights, strict=True)
        kind = str(kinds[int(rng.choice(len(kinds), p=np.asarray(weights) / sum(weights)))])
    metric = bool(rng.random() < cfg.metric_probability)
    tabletop = list(hs.tabletop)
    if kind == "distance":
        target = _target(rng, ctx, tabletop + list(hs.overhead), cfg)
        closer = bool(rng.random() < 0.5)
        record: dict[str, Any] = {
            "type": "distance",
            "direction": "closer" if closer else "farther",
            "target": target,
        }
        now = ctx.clearance_m[target]
        if not metric:
            record["intensity"] = _intensity(rng, cfg)
        elif closer:
            record.update(intensity=1.0, max_distance=_prefer(rng, _MAX_DISTANCES_M, lambda v: v < now))
        else:
            record.update(intensity=1.0, min_distance=_prefer(rng, _MIN_DISTANCES_M, lambda v: v > now))
        return record
    if kind == "cartesian":
        record = {"type": "cartesian", "direction": str(_choice(rng, _DIRECTIONS))}
        if metric:
            # an amount the path has room for along the way (a table under a path told to go 20 cm down
            # blocks it): proofs.blocked_shift would make a DS.1 command be drawn again
            free = lambda a: proofs.free_shift_share(record["direction"], a, ctx, cfg.observer)  # noqa: E731
            amount = _prefer(rng, _AMOUNTS_M, lambda a: free(a) >= cfg.observer.cartesian_share + 0.1)
            record.update(intensity=1.0, amount=amount)
        else:
            if rng.random() < cfg.cartesian_target_probability:
                record["target"] = _target(rng, ctx, tabletop, cfg)
            record["intensity"] = _intensity(rng, cfg)
        return record
    if kind == "speed":
        slower = bool(rng.random() < 0.5)
        record = {"type": "speed", "direction": "slower" if slower else "faster"}
        if rng.random() >= cfg.global_speed_probability:
            record["target"] = _target(rng, ctx, tabletop + list(hs.overhead), cfg)

        def enters(within: float) -> bool:
            return ctx.clearance_m[record["target"]] + _ZONE_ROOM_M < within

        if not metric:
            record["intensity"] = _intensity(rng, cfg)
        elif "target" in record and rng.random() < 0.4 and any(enters(v) for v in _WITHIN_M):
            # a range the path enters: "within 5 cm of the vase" 20 cm from the path has nothing to act on
            record.update(intensity=1.0, within=_prefer(rng, _WITHIN_M, enters))
        else:
            record.update(
                intensity=1.0, factor=float(_choice(rng, _SLOWER_FACTORS if slower else _FASTER_FACTORS))
            )
        return record
    below = bool(hs.overhead) and rng.random() < cfg.below_probability
    record = {
        "type": "below" if below else "above",
        "direction": "down" if below else "up",
        "target": _target(rng, ctx, list(hs.overhead) if below else tabletop, cfg),
        "intensity": 1.0,
    }
    if metric:
        record["clearance"] = float(_choice(rng, _CLEARANCES_M))
    return record
