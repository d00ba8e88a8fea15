"""The four core agents: how a set of constraints is turned into optimiser calls.

Each agent is a function ``(context, adjustments) -> Attempt`` and the set of agents is the plain
dict :data:`AGENTS`, which users may extend with their own strategy (same signature).

============================  ===============================================================
agent                         strategy
============================  ===============================================================
``parallel``                  every field at once, weights from intensity alone (equal footing)
``sequential``                one solve per constraint in the user's order, each from the last
``sequential-priority``       one solve per constraint, least important first, so the most
                              important one has the last word
``parallel-importance``       every field at once, ``k_cos`` weighted by importance x intensity
============================  ===============================================================
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Any

import numpy as np

from gelato.agents.observer import Observer
from gelato.agents.verdict import ObserverConfig, Verdict
from gelato.engine import EngineConfig, SolveResult, build_fields, solve
from gelato.scene import Scene
from gelato.trajectory import Trajectory

__all__ = [
    "AGENTS",
    "Adjustments",
    "AgentContext",
    "Attempt",
    "Strategy",
    "priority_order",
    "user_order",
]


@dataclass(frozen=True)
class AgentContext:
    """What every agent works from: the original path, the scene, the constraints and the options."""

    trajectory: Trajectory
    scene: Scene
    constraints: tuple[Any, ...]  # validated constraint records
    engine: EngineConfig = field(default_factory=EngineConfig)
    observer: ObserverConfig = field(default_factory=ObserverConfig)

    @cached_property
    def judge(self) -> Observer:
        """The observer of every constraint against the original, built once for all agents and rounds."""
        return Observer(self.trajectory, self.scene, self.constraints, self.observer)


@dataclass(frozen=True)
class Adjustments:
    """Per-constraint multipliers set by the refinement planner (1.0 = as parsed).

    Attributes:
        range_scale: multiplier of each constraint's region of influence.
        gain_scale: multiplier of each constraint's weight ``k_cos``.
    """

    range_scale: tuple[float, ...]
    gain_scale: tuple[float, ...]

    @classmethod
    def neutral(cls, n: int) -> Adjustments:
        return cls((1.0,) * n, (1.0,) * n)

    def scaled(self, index: int, *, range_factor: float = 1.0, gain_factor: float = 1.0) -> Adjustments:
        rs, gs = list(self.range_scale), list(self.gain_scale)
        rs[index] *= range_factor
        gs[index] *= gain_factor
        return Adjustments(tuple(rs), tuple(gs))

    def is_neutral(self) -> bool:
        return all(v == 1.0 for v in (*self.range_scale, *self.gain_scale))


@dataclass(frozen=True)
class Attempt:
    """One agent's result in one round.

    Attributes:
        agent: the agent's name.
        trajectory: its reshaped path.
        verdict: the observer's verdict on it (against the original and every constraint).
        solves: the optimiser calls it made, in order.
        adjustments: the refinement multipliers it ran with.
        round: 1 for the first round.
        elapsed_s: wall time of the agent, seconds.
    """

    agent: str
    trajectory: Trajectory
    verdict: Verdict
    solves: tuple[SolveResult, ...]
    adjustments: Adjustments
    round: int
    elapsed_s: float

    @property
    def success(self) -> bool:
        return self.verdict.success

    @property
    def passed_checks(self) -> int:
        v = self.verdict
        return sum(c.passed for c in v.checks) + sum(c.passed for c in v.sanity) + int(v.safety.passed)


Strategy = Callable[[AgentContext, Adjustments], tuple[Trajectory, tuple[SolveResult, ...]]]


def user_order(constraints: Sequence[Any]) -> list[int]:
    """Indices in the user's order: by ``order`` where given, then by position."""
    return sorted(
        range(len(constraints)), key=lambda i: (constraints[i].order is None, constraints[i].order or 0, i)
    )


def priority_order(constraints: Sequence[Any]) -> list[int]:
    """Indices by ascending importance (ties in the user's order): the most important runs last."""
    rank = {i: r for r, i in enumerate(user_order(constraints))}
    return sorted(range(len(constraints)), key=lambda i: (constraints[i].importance, rank[i]))


def _together(ctx: AgentContext, adj: Adjustments, weigh_by_importance: bool) -> Any:
    cfg = replace(ctx.engine, weigh_by_importance=weigh_by_importance)
    fields = build_fields(
        ctx.scene, ctx.constraints, cfg, range_scale=adj.range_scale, gain_scale=adj.gain_scale
    )
    result = solve(ctx.trajectory, fields, cfg)
    return result.trajectory, (result,)


def _one_by_one(ctx: AgentContext, adj: Adjustments, order: list[int], weigh_by_importance: bool) -> Any:
    cfg = replace(ctx.engine, weigh_by_importance=weigh_by_importance)
    current = ctx.trajectory
    results = []
    for i in order:
        fields = build_fields(
            ctx.scene,
            [ctx.constraints[i]],
            cfg,
            range_scale=[adj.range_scale[i]],
            gain_scale=[adj.gain_scale[i]],
        )
        result = solve(current, fields, cfg)
        results.append(result)
        current = result.trajectory
    return current, tuple(results)


def parallel(ctx: AgentContext, adj: Adjustments) -> tuple[Trajectory, tuple[SolveResult, ...]]:
    """All fields at once; each weighted by its intensity, importance ignored."""
    return _together(ctx, adj, weigh_by_importance=False)


def parallel_importance(ctx: AgentContext, adj: Adjustments) -> tuple[Trajectory, tuple[SolveResult, ...]]:
    """All fields at once; ``k_cos`` weighted by importance x intensity."""
    return _together(ctx, adj, weigh_by_importance=True)


def sequential(ctx: AgentContext, adj: Adjustments) -> tuple[Trajectory, tuple[SolveResult, ...]]:
    """One solve per constraint in the user's order, each starting from the previous result."""
    return _one_by_one(ctx, adj, user_order(ctx.constraints), weigh_by_importance=False)


def sequential_priority(ctx: AgentContext, adj: Adjustments) -> tuple[Trajectory, tuple[SolveResult, ...]]:
    """One solve per constraint by ascending importance: the most important constraint is applied last."""
    return _one_by_one(ctx, adj, priority_order(ctx.constraints), weigh_by_importance=True)


#: agent name -> strategy: the one table of that dispatch (extend it with your own).
AGENTS: dict[str, Strategy] = {
    "parallel": parallel,
    "sequential": sequential,
    "sequential-priority": sequential_priority,
    "parallel-importance": parallel_importance,
}


def run_agent(name: str, strategy: Strategy, ctx: AgentContext, adj: Adjustments, round_no: int) -> Attempt:
    """Run one strategy and let the observer judge its path against the original."""
    t0 = time.perf_counter()
    trajectory, solves = strategy(ctx, adj)
    verdict = ctx.judge.observe(trajectory)
    return Attempt(name, trajectory, verdict, solves, adj, round_no, time.perf_counter() - t0)


def deviation_score(original: Trajectory, modified: Trajectory) -> float:
    """How much a path changed beyond what it had to (lower is better), used to choose among successes.

    ``rms(position change) [m] + 0.1 * rms(speed change) [m/s] + 1e-4 * |bending-energy change| [1/m]``:
    the least deviation from the original, and the least change of curvature, wins.
    """
    from gelato.agents.safety import bending_energy

    w0, w1 = original.waypoints, modified.waypoints
    pos = float(np.sqrt(np.mean(np.sum((w1[:, :3] - w0[:, :3]) ** 2, axis=1))))
    spd = float(np.sqrt(np.mean((w1[:, 3] - w0[:, 3]) ** 2)))
    bend = abs(bending_energy(w1[:, :3]) - bending_energy(w0[:, :3]))
    return pos + 0.1 * spd + 1e-4 * bend
