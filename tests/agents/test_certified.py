"""The certified final stage and the conflicts it (and the rules) prove."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.agents import AgentContext, CertifyConfig, RefinementConfig, certify, orchestrate
from gelato.agents.checks import CHECKS
from gelato.agents.conflicts import RULES, farthest_surface_distance, find_conflicts
from gelato.agents.linear import LINEARIZERS
from gelato.constraints import parse_constraints
from gelato.engine import EngineConfig
from gelato.errors import ValidationError
from gelato.scene import scene_from_dict
from gelato.trajectory import Trajectory

TABLE = {"name": "table", "shape": "cuboid", "position": [0.0, 0.2, 0.7], "size": [1.4, 0.8, 0.04]}
BOX = {"name": "box", "shape": "cuboid", "position": [0.0, 0.35, 0.77], "size": [0.1, 0.1, 0.1]}
CUP = {"name": "cup", "shape": "cylinder", "position": [0.3, 0.3, 0.77], "radius": 0.04, "height": 0.1}
SHELF = {"name": "shelf", "shape": "cuboid", "position": [-0.2, 0.0, 1.2], "size": [0.2, 0.2, 0.02]}


def straight(n: int = 50, speed: float = 0.2) -> Trajectory:
    s = np.linspace(0.0, 1.0, n)
    xyz = np.column_stack([-0.5 + s, np.zeros(n), np.full(n, 0.95)])
    return Trajectory(np.column_stack([xyz, np.full(n, speed)]))


def context(constraints: list[dict], objects: list[dict] | None = None) -> AgentContext:
    scene = scene_from_dict({"objects": objects or [TABLE, BOX, CUP, SHELF]})
    return AgentContext(straight(), scene, tuple(parse_constraints(constraints, scene.names)), EngineConfig())


def test_every_constraint_type_has_linear_conditions() -> None:
    assert set(LINEARIZERS) == set(CHECKS)


def test_config_rejects_bad_values() -> None:
    with pytest.raises(ValidationError, match="trust_m"):
        CertifyConfig(trust_m=0.0)
    with pytest.raises(ValidationError, match="iterations"):
        CertifyConfig(iterations=-1)


def test_a_path_beside_the_target_is_brought_over_it() -> None:
    # the path passes 35 cm beside the box: the agents lift nothing there, the stage brings it over
    ctx = context([{"type": "above", "target": "box", "intensity": 1.0}])
    out = orchestrate(ctx, refinement=RefinementConfig(max_rounds=1), concurrent=False)
    assert out.success, out.chosen.verdict.failures()
    assert out.chosen.agent == "certified"
    assert out.chosen.verdict.safety.penetrating_waypoints == 0
    assert out.certified_s > 0.0
    np.testing.assert_array_equal(out.chosen.trajectory.waypoints[0], ctx.trajectory.waypoints[0])


def test_stage_off_leaves_the_agents_result() -> None:
    ctx = context([{"type": "above", "target": "box", "intensity": 1.0}])
    out = orchestrate(
        ctx,
        refinement=RefinementConfig(max_rounds=1),
        concurrent=False,
        certified=CertifyConfig(enabled=False),
    )
    assert out.chosen.agent != "certified"
    assert all(a.agent != "certified" for a in out.attempts)


def test_certify_from_the_original_meets_a_max_distance() -> None:
    cup = {**CUP, "position": [0.3, 0.12, 0.77]}
    ctx = context(
        [{"type": "distance", "direction": "closer", "target": "cup", "max_distance": 0.05}],
        [TABLE, BOX, cup, SHELF],
    )
    original = ctx.judge.observe(ctx.trajectory)
    assert not original.success
    from gelato.agents.strategies import Adjustments, Attempt

    start = Attempt("copy", ctx.trajectory, original, (), Adjustments.neutral(1), 1, 0.0)
    done = certify(ctx, start)
    assert done.success, done.attempt.verdict.failures() if done.attempt else "no attempt"
    assert done.conflicts == ()


@pytest.mark.parametrize(
    ("constraints", "rule", "group"),
    [
        (
            [
                {"type": "cartesian", "direction": "left", "intensity": 1.0},
                {"type": "cartesian", "direction": "right", "intensity": 1.0},
            ],
            "linear_infeasibility",
            [0, 1],
        ),
        (
            [
                {"type": "speed", "direction": "faster", "intensity": 1.0},
                {"type": "cartesian", "direction": "up", "intensity": 1.0},
                {"type": "speed", "direction": "slower", "intensity": 1.0},
            ],
            "two_global_speeds",
            [0, 2],
        ),
        (
            [
                {"type": "speed", "direction": "slower", "factor": 0.5, "intensity": 1.0},
                {"type": "speed", "direction": "faster", "factor": 2.0, "intensity": 1.0},
            ],
            "two_global_speeds",
            [0, 1],
        ),
        (
            [
                {"type": "above", "target": "cup", "intensity": 1.0},
                {"type": "below", "target": "cup", "intensity": 1.0},
            ],
            "above_and_below",
            [0, 1],
        ),
        (
            [
                {"type": "cartesian", "direction": "left", "amount": 0.1, "intensity": 1.0},
                {"type": "cartesian", "direction": "left", "amount": 0.3, "intensity": 1.0},
            ],
            "two_amounts",
            [0, 1],
        ),
        (
            [
                {"type": "distance", "direction": "closer", "target": "box", "max_distance": 0.02},
                {"type": "distance", "direction": "farther", "target": "table", "min_distance": 0.2},
            ],
            "near_and_far",
            [0, 1],
        ),
        (
            [{"type": "distance", "direction": "farther", "target": "table", "min_distance": 0.4}],
            "fixed_start_min_distance",
            [0],
        ),
        (
            [
                {"type": "endpoint", "end": "goal", "target": "cup"},
                {"type": "distance", "direction": "farther", "target": "cup", "min_distance": 0.2},
            ],
            "end_at_and_away",
            [0, 1],
        ),
        (
            [
                {"type": "profile", "kind": "accelerate"},
                {"type": "profile", "kind": "decelerate"},
            ],
            "linear_infeasibility",
            [0, 1],
        ),
    ],
)
def test_impossible_sets_come_back_with_the_right_conflict(
    constraints: list[dict], rule: str, group: list[int]
) -> None:
    ctx = context(constraints)
    out = orchestrate(ctx, refinement=RefinementConfig(max_rounds=1), concurrent=False)
    assert not out.success
    assert [c["rule"] for c in out.conflicts] == [rule], out.conflicts
    assert out.conflicts[0]["constraints"] == group
    assert out.conflicts[0]["reason"]


def test_feasible_sets_prove_no_conflict() -> None:
    ctx = context(
        [
            {"type": "cartesian", "direction": "left", "intensity": 1.0},
            {"type": "speed", "direction": "slower", "intensity": 1.0},
            {"type": "above", "target": "cup", "intensity": 1.0},
        ]
    )
    assert find_conflicts(ctx) == ()
    out = orchestrate(ctx, refinement=RefinementConfig(max_rounds=3), concurrent=False)
    assert out.success, out.chosen.verdict.failures()
    assert out.conflicts == ()


def test_farthest_surface_distance_bounds_the_true_value() -> None:
    ctx = context([], [TABLE, BOX])
    # the box stands on the table: its top corners are 0.1 m over the table's top face, and the
    # farthest point of the box is a top corner
    bound = farthest_surface_distance(ctx, "box", "table")
    assert 0.1 - 1e-9 <= bound <= 0.1 + 1e-3
    assert set(RULES) >= {"fixed_start_min_distance", "above_and_below", "near_and_far", "two_amounts"}


def _surface_distance_to_cup(points: np.ndarray, cup: dict) -> np.ndarray:
    """Distance of each point to the surface of the upright cylinder ``cup`` (recomputed here)."""
    c, r, h = np.asarray(cup["position"]), cup["radius"], cup["height"]
    radial = np.linalg.norm(points[:, :2] - c[:2], axis=1) - r
    axial = np.abs(points[:, 2] - c[2]) - 0.5 * h
    outside = np.hypot(np.maximum(radial, 0.0), np.maximum(axial, 0.0))
    return np.where((radial < 0) & (axial < 0), np.maximum(radial, axial), outside)


@pytest.mark.parametrize("far", [0.12, 0.2])
@pytest.mark.parametrize("seed", [0, 2, 3])
def test_a_jittered_path_is_brought_near_a_cup_without_bending_past_the_bound(far: float, seed: int) -> None:
    """1 mm of noise on a 60-waypoint path: the first convex step that meets the max_distance bends the
    result past the smoothness bound (the noise already uses up part of it), and the descent, which has
    no row for smoothness, stood there; it now weighs bending more after such a step (``max_bend_scale``;
    with it at 1 each of these fails)."""
    import gelato

    cup = {**CUP, "position": [0.3, far, 0.77]}
    scene = scene_from_dict({"objects": [TABLE, BOX, cup, SHELF]})
    w = straight(60).waypoints.copy()
    w[1:, :3] += np.random.default_rng(seed).normal(0.0, 0.001, (len(w) - 1, 3))
    request = [{"type": "distance", "direction": "closer", "target": "cup", "max_distance": 0.05}]
    result = gelato.reshape(w, scene, request, concurrent=False)
    assert result.success, result.verdict.failures()
    out = np.asarray(result.trajectory)
    d = _surface_distance_to_cup(out, cup)
    near = np.sort(d)[:12]  # the nearest 20 cm of a 1 m path of 60 waypoints
    assert near.max() <= 0.05 + 0.005 and d.min() > 0.0
    np.testing.assert_allclose(out[0], w[0], atol=1e-9)
    plain = gelato.reshape(w, scene, request, concurrent=False, certified=CertifyConfig(max_bend_scale=1.0))
    assert not plain.success
