"""The four agents: orderings, the extensible table, and that each strategy is what it says."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from gelato.agents import (
    AGENTS,
    Adjustments,
    AgentContext,
    orchestrate,
    priority_order,
    resolve_agents,
    user_order,
)
from gelato.agents.strategies import parallel, parallel_importance, sequential, sequential_priority
from gelato.constraints import parse_constraints
from gelato.engine import EngineConfig, build_fields, solve
from gelato.errors import ValidationError
from gelato.trajectory import Trajectory

from .observer_scene import dinner_scene, straight_path


def records(raw: list[dict]) -> tuple:
    return tuple(parse_constraints(raw, dinner_scene().names))


RAW = [
    {"type": "distance", "direction": "closer", "target": "red bowl", "importance": 1.0, "order": 2},
    {"type": "speed", "direction": "slower", "target": "ball", "importance": 2.0, "order": 0},
    {"type": "cartesian", "direction": "left", "importance": 0.5, "order": 1},
]


def context(raw: list[dict] = RAW) -> AgentContext:
    return AgentContext(Trajectory(straight_path(40)), dinner_scene(), records(raw), EngineConfig())


def test_user_and_priority_orders() -> None:
    recs = records(RAW)
    assert user_order(recs) == [1, 2, 0]  # by `order`
    assert priority_order(recs) == [2, 0, 1]  # least important first, the most important applied last
    unordered = records([{**r, "order": None} for r in RAW])
    assert user_order(unordered) == [0, 1, 2]  # by position without `order`


def test_agent_table_and_names() -> None:
    assert list(AGENTS) == ["parallel", "sequential", "sequential-priority", "parallel-importance"]
    assert list(resolve_agents(["Parallel", "sequential_priority"])) == ["parallel", "sequential-priority"]
    with pytest.raises(ValidationError, match="unknown agent 'oracle'; agents: parallel, sequential"):
        resolve_agents(["oracle"])


def test_sequential_is_one_solve_per_constraint_in_user_order() -> None:
    ctx = context()
    adj = Adjustments.neutral(3)
    got, solves = sequential(ctx, adj)
    assert len(solves) == 3
    current = ctx.trajectory
    cfg = EngineConfig(weigh_by_importance=False)
    for i in user_order(ctx.constraints):
        current = solve(current, build_fields(ctx.scene, [ctx.constraints[i]], cfg), cfg).trajectory
    np.testing.assert_array_equal(got.waypoints, current.waypoints)
    # each solve started where the previous one ended
    for a, b in itertools.pairwise(solves):
        np.testing.assert_array_equal(a.trajectory.waypoints, b.initial.waypoints)
    _, prio = sequential_priority(ctx, adj)
    # one single-constraint solve each, least important first
    assert [s.fields.fields[0].constraint.type for s in prio] == ["cartesian", "distance", "speed"]


def test_parallel_agents_differ_only_by_importance() -> None:
    ctx = context()
    adj = Adjustments.neutral(3)
    plain, (s1,) = parallel(ctx, adj)
    weighted, _ = parallel_importance(ctx, adj)
    assert len(s1.fields.fields) == 3
    assert not np.array_equal(plain.waypoints, weighted.waypoints)
    equal = context([{**r, "importance": 1.0} for r in RAW])
    a, _ = parallel(equal, adj)
    b, _ = parallel_importance(equal, adj)
    np.testing.assert_array_equal(a.waypoints, b.waypoints)


def test_users_can_add_an_agent(monkeypatch: pytest.MonkeyPatch) -> None:
    calls = []

    def cautious(ctx, adj):  # the same fields at half the weight
        calls.append(adj)
        half = Adjustments(adj.range_scale, tuple(0.5 * g for g in adj.gain_scale))
        return parallel(ctx, half)

    monkeypatch.setitem(AGENTS, "cautious", cautious)
    outcome = orchestrate(context(RAW[:1]), agents=["cautious", "parallel"])
    assert {a.agent for a in outcome.attempts} == {"cautious", "parallel"}
    assert calls and outcome.chosen.verdict is not None


def test_no_constraints_return_the_input() -> None:
    ctx = AgentContext(Trajectory(straight_path(20)), dinner_scene(), (), EngineConfig())
    outcome = orchestrate(ctx)
    np.testing.assert_array_equal(outcome.chosen.trajectory.waypoints, straight_path(20))
    assert outcome.rounds == 1
