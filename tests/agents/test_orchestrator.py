"""The multi-agent system against its single agents, and the refinement planner's two levels."""

from __future__ import annotations

import json
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from gelato.agents import AGENTS, AgentContext, RefinementConfig, orchestrate
from gelato.constraints import parse_constraints
from gelato.engine import EngineConfig
from gelato.scene import scene_from_dict
from gelato.trajectory import Trajectory

DATA = json.loads((Path(__file__).parent / "data" / "conflicts.json").read_text())["cases"]


def straight(n: int = 50) -> Trajectory:
    s = np.linspace(0, 1, n)
    return Trajectory(np.column_stack([-0.5 + s, np.zeros(n), np.full(n, 0.95), np.full(n, 0.2)]))


def context(objects: list[dict], constraints: list[dict]) -> AgentContext:
    scene = scene_from_dict({"objects": objects})
    return AgentContext(straight(), scene, tuple(parse_constraints(constraints, scene.names)), EngineConfig())


@cache
def runs(index: int, rounds: int, agent: str | None) -> tuple[bool, tuple[tuple[str, bool], ...]]:
    case = DATA[index]
    out = orchestrate(
        context(case["objects"], case["constraints"]),
        None if agent is None else [agent],
        RefinementConfig(max_rounds=rounds),
        concurrent=False,
    )
    first = tuple((a.agent, a.success) for a in out.attempts if a.round == 1)
    return out.success, first


def test_round_one_succeeds_exactly_when_some_agent_does() -> None:
    for i in range(len(DATA)):
        success, per_agent = runs(i, 1, None)
        assert success == any(ok for _, ok in per_agent), DATA[i]["constraints"]


def test_the_agents_disagree_in_both_directions() -> None:
    patterns = [dict(runs(i, 1, None)[1]) for i in range(len(DATA))]
    assert any(p["parallel"] and not p["sequential"] for p in patterns), "no case where only parallel works"
    assert any(p["sequential"] and not p["parallel"] for p in patterns), "no case where only sequential works"


def test_multi_agent_beats_every_single_agent() -> None:
    multi = sum(runs(i, 3, None)[0] for i in range(len(DATA)))
    for name in AGENTS:
        single = sum(runs(i, 3, name)[0] for i in range(len(DATA)))
        assert multi >= single, f"{name} alone solved {single}, the multi-agent system {multi}"
    best = max(sum(runs(i, 3, name)[0] for i in range(len(DATA))) for name in AGENTS)
    assert multi > best or multi == len(DATA), "the system should solve cases no single agent solves"


def test_field_level_widens_the_range_of_a_far_target() -> None:
    # the bowl's surface is 0.56 m from the path: beyond every default range
    ctx = context(
        [{"name": "bowl", "shape": "cylinder", "position": [0.0, 0.6, 0.95], "radius": 0.04, "height": 0.1}],
        [{"type": "distance", "direction": "closer", "target": "bowl"}],
    )
    out = orchestrate(ctx, refinement=RefinementConfig(max_rounds=3), concurrent=False)
    assert not any(a.success for a in out.attempts if a.round == 1)
    assert out.refinements and out.refinements[0].level == "field"
    assert out.refinements[0].range_scale == 2.0
    assert out.success and out.rounds >= 2


def test_conflict_level_raises_the_weight_of_a_constraint_met_alone() -> None:
    objects = [
        {"name": "A", "shape": "cylinder", "position": [0.0, 0.15, 0.95], "radius": 0.04, "height": 0.1}
    ]
    constraints = [
        {"type": "distance", "direction": "closer", "target": "A", "importance": 2.0},
        {"type": "cartesian", "direction": "left", "amount": 0.1},
    ]
    out = orchestrate(
        context(objects, constraints), refinement=RefinementConfig(max_rounds=2), concurrent=False
    )
    conflicts = [s for s in out.refinements if s.level == "conflict"]
    assert conflicts, [s.to_dict() for s in out.refinements]
    for step in conflicts:
        alone = orchestrate(
            context(objects, [constraints[step.constraint]]),
            refinement=RefinementConfig(max_rounds=1),
            concurrent=False,
        )
        assert alone.chosen.verdict.constraint_passed(0)  # its checks pass when solved alone
        assert step.gain_scale == pytest.approx(RefinementConfig().conflict_gain_factor)
        assert step.range_scale == 1.0


def test_when_nothing_succeeds_the_best_attempt_is_returned_with_reasons() -> None:
    # closer to and farther from the same object at once cannot both hold
    ctx = context(
        [{"name": "A", "shape": "sphere", "position": [0.0, 0.15, 0.95], "radius": 0.05}],
        [
            {"type": "distance", "direction": "closer", "target": "A"},
            {"type": "distance", "direction": "farther", "target": "A"},
        ],
    )
    out = orchestrate(ctx, refinement=RefinementConfig(max_rounds=3), concurrent=False)
    assert not out.success and out.rounds == 3
    assert len(out.attempts) == 3 * len(AGENTS)  # a proved conflict leaves the certified stage out
    assert out.chosen.passed_checks == max(a.passed_checks for a in out.attempts)
    assert out.chosen.verdict.failures()
    assert [c["constraints"] for c in out.conflicts] == [[0, 1]]
    assert out.conflicts[0]["rule"] == "closer_and_farther"


def test_concurrent_and_serial_runs_agree() -> None:
    case = DATA[0]
    a = orchestrate(context(case["objects"], case["constraints"]), concurrent=True)
    b = orchestrate(context(case["objects"], case["constraints"]), concurrent=False)
    assert a.chosen.agent == b.chosen.agent
    np.testing.assert_array_equal(a.chosen.trajectory.waypoints, b.chosen.trajectory.waypoints)


def test_threads_or_not_the_result_is_the_same(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """The default runs the agents one after another on an interpreter with a global lock, in threads
    without one; threads or not, every attempt is bitwise the same."""
    import sys
    from concurrent.futures import ThreadPoolExecutor

    from gelato.agents import orchestrator

    assert orchestrator.threads_help() is (hasattr(sys, "_is_gil_enabled") and not sys._is_gil_enabled())
    case = DATA[0]
    pools: list[int] = []

    class Counting(ThreadPoolExecutor):
        def __init__(self, *args, **kwargs) -> None:  # type: ignore[no-untyped-def]
            pools.append(1)
            super().__init__(*args, **kwargs)

    monkeypatch.setattr(orchestrator, "ThreadPoolExecutor", Counting)
    outs = {}
    for mode in (None, True, False):
        ctx = context(case["objects"], case["constraints"])
        outs[mode] = orchestrate(ctx, refinement=RefinementConfig(max_rounds=3), concurrent=mode)
    assert len(pools) == 1 + int(orchestrator.threads_help())  # True always; None only without a lock
    for mode in (True, False):
        assert [a.agent for a in outs[mode].attempts] == [a.agent for a in outs[None].attempts]
        for a, b in zip(outs[mode].attempts, outs[None].attempts, strict=True):
            np.testing.assert_array_equal(a.trajectory.waypoints, b.trajectory.waypoints)
