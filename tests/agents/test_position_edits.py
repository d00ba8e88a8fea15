"""The position edits of issue #21 (extend, stop, smooth_corners, pattern, bound, not_over): the engine
does them, the observer passes them and fails the paths that only pass the letter, the certified stage
repairs them, the conflicts are proved, and the public ``gelato.reshape`` goes through all of it."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

import gelato
from gelato.agents import AgentContext, observe
from gelato.agents.certified import CertifyConfig, _feasibility, certify
from gelato.agents.checks import CHECKS
from gelato.agents.conflicts import RULES, find_conflicts
from gelato.agents.linear import LINEARIZERS, build_system, subset
from gelato.agents.position_edit_checks import edit_view
from gelato.agents.strategies import Adjustments, Attempt
from gelato.constraints import parse_constraints
from gelato.engine import EngineConfig, build_fields, reshape_once, solve, where
from gelato.engine import position_edits as pe
from gelato.engine.whole_path import smoothstep
from gelato.errors import ConstraintError
from gelato.scene import scene_from_dict
from gelato.trajectory import Trajectory

SCENE = scene_from_dict(
    {
        "objects": [
            {"name": "table", "shape": "cuboid", "position": [0.0, 0.2, 0.7], "size": [1.4, 0.8, 0.04]},
            {"name": "mug", "shape": "cylinder", "position": [0.0, 0.0, 0.77], "radius": 0.04, "height": 0.1},
            {"name": "bowl", "shape": "sphere", "position": [0.3, 0.12, 0.80], "radius": 0.05},
            {"name": "lamp", "shape": "cuboid", "position": [-0.25, 0.0, 1.2], "size": [0.1, 0.1, 0.04]},
        ]
    }
)
TYPES = ("extend", "stop", "smooth_corners", "pattern", "bound", "not_over")


def arch(n: int = 100) -> np.ndarray:
    """From x = -0.5 to 0.5 at y = 0, arching from 0.95 to 1.0 m: over the mug, beside the bowl."""
    s = np.linspace(0.0, 1.0, n)
    return np.column_stack(
        [-0.5 + s, np.zeros(n), 0.95 + 0.05 * np.sin(np.pi * s), 0.05 + 0.2 * np.sin(np.pi * s)]
    )


def corner(n: int = 100) -> np.ndarray:
    """Along x, then a right angle to along y, 0.95 m high; at rest at the goal."""
    s = np.linspace(0.0, 1.0, n)
    xy = np.where(s[:, None] < 0.5, np.column_stack([-0.5 + s, 0 * s]), np.column_stack([0 * s, s - 0.5]))
    v = 0.05 + 0.2 * np.sin(np.pi * s)
    v[-1] = 0.0
    return np.column_stack([xy, np.full(n, 0.95), v])


def failing(original: np.ndarray, modified: np.ndarray, constraints: list[dict]) -> set[str]:
    v = observe(original, modified, SCENE, constraints)
    return {c.kind for c in v.checks if not c.passed} | set(v.failed_sanity)


def engine(original: np.ndarray, constraints: list[dict], **cfg: object) -> np.ndarray:
    return reshape_once(original, SCENE, constraints, EngineConfig(**cfg)).trajectory.waypoints  # type: ignore[arg-type]


# -- the tables ----------------------------------------------------------------------------------------
def test_every_layer_knows_every_type() -> None:
    from gelato.engine.fields import FIELD_BUILDERS

    for t in TYPES:
        assert t in FIELD_BUILDERS and t in CHECKS and t in LINEARIZERS
        assert CHECKS[t].changes == "positions"
    mine = {"bound_fixed_start", "not_over_fixed_start", "bound_and_above", "stop_never_near"}
    assert mine | {"stop_and_extend", "goal_past_bound"} <= set(RULES)


# -- the engine does it ------------------------------------------------------------------------------
def test_extend_follows_the_original_then_goes_on() -> None:
    original = arch()
    out = engine(original, [{"type": "extend", "direction": "front", "amount": 0.15}])
    assert out.shape == original.shape
    np.testing.assert_allclose(out[-1, :3], original[-1, :3] + [0.0, 0.15, 0.0], atol=1e-9)
    np.testing.assert_allclose(out[0], original[0])
    # the last 15 cm run straight along +y at the goal's speed
    s = where.arc_length(out[:, :3])
    tail = s[-1] - s < 0.14
    assert np.allclose(out[tail, 0], original[-1, 0]) and np.allclose(out[tail, 3], original[-1, 3])
    # without a direction: along the motion at the goal (the arch ends going +x and down)
    on = engine(original, [{"type": "extend"}])
    motion = pe.motion_direction(original[:, :3])
    np.testing.assert_allclose(on[-1, :3], original[-1, :3] + 0.1 * motion, atol=1e-9)


def test_extend_from_a_goal_at_rest_moves_at_the_mean_speed_and_stops_again() -> None:
    original = corner()
    out = engine(original, [{"type": "extend", "direction": "up", "amount": 0.1}])
    s = where.arc_length(out[:, :3])
    on = (s[-1] - s < 0.09) & (s[-1] - s > 0)
    assert np.allclose(out[on, 3], original[:, 3].mean())
    assert out[-1, 3] == 0.0


def test_stop_cuts_where_the_path_first_comes_near() -> None:
    original = arch()
    out = engine(original, [{"type": "stop", "target": "bowl", "within": 0.2}])
    assert out.shape == original.shape
    d = SCENE.signed_distances(out[:, :3])[:, SCENE.index("bowl")]
    assert d[-1] == pytest.approx(0.2, abs=2e-4)
    assert np.all(d[:-1] > 0.2 - 1e-9)  # nothing of the original beyond the cut
    from gelato.agents.checks import distance_to_polyline

    assert distance_to_polyline(out[:, :3], original[:, :3]).max() < 1e-9  # on the original


def test_pattern_swings_across_the_motion_and_keeps_the_ends() -> None:
    original = arch()
    out = engine(original, [{"type": "pattern", "kind": "sine", "amplitude": 0.03, "periods": 3}])
    change = out[:, :3] - original[:, :3]
    assert np.abs(change[:, 2]).max() < 1e-12  # horizontal
    np.testing.assert_array_equal(out[:, 3], original[:, 3])  # positions only
    assert np.abs(change[:, 1]).max() == pytest.approx(0.03, abs=1e-3)  # across +x: along y
    np.testing.assert_allclose(out[[0, -1]], original[[0, -1]], atol=1e-12)
    signs = np.sign(change[np.abs(change[:, 1]) > 0.015, 1])
    assert int(np.sum(signs[1:] != signs[:-1])) == 5  # 3 periods: 6 half waves


def test_smooth_corners_rounds_the_corner_only() -> None:
    original = corner()
    out = engine(original, [{"type": "smooth_corners"}])
    assert np.degrees(where.course_turns(original[:, :3]).max()) > 70
    assert np.degrees(where.course_turns(out[:, :3]).max()) < 30
    moved = np.linalg.norm(out[:, :3] - original[:, :3], axis=1)
    s = where.arc_length(original[:, :3])
    assert moved.max() < 0.05 and np.all(moved[np.abs(s - 0.5) > 0.25] == 0.0)
    np.testing.assert_array_equal(out[[0, -1]], original[[0, -1]])


def test_bound_projects_only_what_is_outside() -> None:
    original = arch()
    out = engine(original, [{"type": "bound", "direction": "up", "limit": 0.97}])
    assert out[:, 2].max() <= 0.97 + 1e-12
    inside = original[:, 2] <= 0.97
    np.testing.assert_array_equal(out[inside], original[inside])
    np.testing.assert_allclose(out[~inside, :2], original[~inside, :2])
    floor = engine(
        original,
        [{"type": "bound", "axis": "y", "min": 0.02}, {"type": "bound", "direction": "down", "limit": 0.96}],
    )
    assert floor[1:, 1].min() >= 0.02 - 1e-12 and floor[1:, 2].min() >= 0.96 - 1e-12
    assert floor[0, 1] == 0.0  # the fixed start is not moved (a conflict, proved below)


def test_not_over_goes_around_sideways_by_the_least_shift() -> None:
    original = arch()
    original[:, 1] = 0.01  # leaning to +y: around that side
    out = engine(original, [{"type": "not_over", "target": "mug"}])
    fp = pe.footprint(SCENE.object("mug").primitive, SCENE.axes.up)
    assert fp.gap(out[:, :3]).min() >= 0.01
    change = out[:, :3] - original[:, :3]
    assert np.abs(change[:, [0, 2]]).max() == 0.0 and change[:, 1].min() >= 0.0  # sideways, one side
    assert change[:, 1].max() == pytest.approx(0.04 + 0.012 - 0.01, abs=1e-3)  # radius + margin + buffer


def test_the_iterations_do_not_undo_a_shape_edit() -> None:
    # a compiled field (closer to the bowl) runs from the extended path: its springs hold the extension
    original = arch()
    cons = [
        {"type": "extend", "direction": "front", "amount": 0.15},
        {"type": "distance", "direction": "closer", "target": "bowl"},
    ]
    out = engine(original, cons)
    np.testing.assert_allclose(out[-1, :3], original[-1, :3] + [0.0, 0.15, 0.0], atol=1e-9)
    assert gelato.reshape(original, SCENE, cons, concurrent=False).success


def test_a_bound_is_exact_and_last_even_against_the_margin() -> None:
    # z <= 0.725 over a table whose top is at 0.72 (margin 1 cm): the bound holds, the solve says unsafe
    original = arch()
    original[:, 2] = 0.74
    fields = build_fields(SCENE, [{"type": "bound", "direction": "up", "limit": 0.725}])
    res = solve(original, fields)
    assert res.trajectory.waypoints[1:, 2].max() <= 0.725 + 1e-12
    assert not res.safe


def test_bound_holds_at_intensity_zero() -> None:
    out = engine(arch(), [{"type": "bound", "direction": "up", "limit": 0.97, "intensity": 0.0}])
    assert out[:, 2].max() <= 0.97 + 1e-12


# -- the observer passes the right result and fails the degenerate ones -----------------------------
@pytest.mark.parametrize(
    ("original", "constraint"),
    [
        (arch(), {"type": "extend", "direction": "left", "amount": 0.15}),
        (arch(), {"type": "extend"}),
        (corner(), {"type": "extend", "direction": "back", "amount": 0.1}),
        (arch(), {"type": "stop", "target": "bowl", "within": 0.2}),
        (arch(), {"type": "pattern", "kind": "zigzag"}),
        (arch(), {"type": "pattern", "kind": "sine", "amplitude": 0.01, "periods": 2}),
        (arch(), {"type": "bound", "direction": "up", "limit": 0.96}),
        (arch(), {"type": "bound", "axis": "y", "min": -0.3, "max": 0.3}),
        (arch(), {"type": "not_over", "target": "mug"}),
        (corner(), {"type": "smooth_corners"}),
        (corner(), {"type": "smooth_corners", "angle_deg": 60}),
    ],
)
def test_each_edit_passes_through_the_public_api(original: np.ndarray, constraint: dict) -> None:
    result = gelato.reshape(original, SCENE, [constraint], concurrent=False)
    assert result.success, result.failures()
    assert result.trajectory.shape == original.shape


def test_a_bound_met_by_moving_the_whole_path_fails() -> None:
    # the example: "never higher than 96 cm" by moving the whole path down a metre
    original = arch()
    bound = [{"type": "bound", "direction": "up", "limit": 0.96}]
    down = original.copy()
    down[1:, 2] -= 1.0
    assert "bound_change" in failing(original, down, bound)
    lower = original.copy()
    s = where.arc_length(original[:, :3])
    lower[:, 2] -= 0.05 * smoothstep(s / 0.3)  # safe, smooth, inside, and not the least change
    assert failing(original, lower, bound) == {"bound_change"}
    assert "bound" in failing(original, original, bound)  # nothing done
    right = engine(original, bound)
    assert failing(original, right, bound) == set()


def test_an_extend_that_wanders_or_goes_elsewhere_fails() -> None:
    original = arch()
    cons = [{"type": "extend", "direction": "front", "amount": 0.15}]
    right = engine(original, cons)
    assert failing(original, right, cons) == set()
    wander = right.copy()
    s = where.arc_length(right[:, :3])
    wander[:, 2] += 0.03 * np.exp(-(((s - 0.5) / 0.08) ** 2))  # a bump in the middle, the goal right
    assert failing(original, wander, cons) == {"extend_path"}
    elsewhere = engine(original, [{"type": "extend", "direction": "back", "amount": 0.15}])
    assert "extend" in failing(original, elsewhere, cons)
    assert "extend" in failing(original, original, cons)  # nothing done
    slow = right.copy()
    slow[s[-1] - s < 0.1, 3] *= 0.3
    assert failing(original, slow, cons) == {"extend_speed", "speeds_unchanged"}


def test_a_stop_that_cuts_elsewhere_fails() -> None:
    original = arch()
    cons = [{"type": "stop", "target": "bowl", "within": 0.2}]
    right = engine(original, cons)
    assert failing(original, right, cons) == set()
    early = engine(original, [{"type": "stop", "target": "bowl", "within": 0.25}])
    assert "stop" in failing(original, early, cons)
    assert "stop" in failing(original, original, cons)
    # to the cut, then on past it and back: the goal is right, the path is not
    k = int(np.argmax(SCENE.signed_distances(original[:, :3])[:, 2] <= 0.2))
    loop = np.vstack([original[: k + 10], original[k + 9 :: -1][: len(original) - k - 10]])
    loop = np.vstack([loop, np.tile(right[-1], (len(original) - len(loop), 1))])
    loop[-1] = right[-1]
    assert "stop_path" in failing(original, loop, cons)


def test_a_stop_that_never_comes_near_fails_and_says_the_nearest_approach() -> None:
    original = arch()
    cons = [{"type": "stop", "target": "bowl", "within": 0.05}]  # a distance said: never reached
    v = observe(original, engine(original, cons), SCENE, cons)
    stop = next(c for c in v.checks if c.kind == "stop")
    assert not stop.passed and "no nearer than 0.16" in stop.detail


def test_a_stop_without_a_distance_never_that_near_stops_at_the_closest_approach() -> None:
    """ "stop when you get near the bowl" on a path that passes it 16 cm away: the goal where the path
    first comes within its nearest waypoint's distance + 1 mm (recomputed here), not a conflict; the
    path that keeps going past it fails."""
    original = arch()
    cons = [{"type": "stop", "target": "bowl"}]
    out = engine(original, cons)
    assert failing(original, out, cons) == set()
    centre, radius = np.array([0.3, 0.12, 0.80]), 0.05
    d = np.linalg.norm(original[:, :3] - centre, axis=1) - radius
    k = int(np.argmax(d <= d.min() + 0.001))  # the first waypoint that near
    assert np.linalg.norm(out[-1, :3] - original[k, :3]) < 0.02  # the cut lies on the segment into it
    assert float(np.linalg.norm(out[-1, :3] - centre) - radius) <= d.min() + 0.001 + 1e-6
    assert "stop" in failing(original, original, cons)
    assert not find_conflicts(_context(original, cons))


def test_a_pattern_of_one_bump_fails() -> None:
    original = arch()
    cons = [{"type": "pattern", "kind": "zigzag"}]
    right = engine(original, cons)
    assert failing(original, right, cons) == set()
    bump = original.copy()
    s = where.arc_length(original[:, :3])
    bump[:, 1] += 0.02 * np.exp(-(((s - 0.5) / 0.15) ** 2))
    assert {"pattern", "pattern_sign_changes"} <= failing(original, bump, cons)
    big = original.copy()
    big[:, 1] += 2.0 * (right[:, 1] - original[:, 1])  # twice the amplitude
    assert "pattern" in failing(original, big, cons)
    assert "pattern" in failing(original, original, cons)
    # twice the periods asked: every half wave reaches the amplitude, but there are too many of them
    two = [{"type": "pattern", "kind": "sine", "amplitude": 0.02, "periods": 2}]
    assert failing(original, engine(original, two), two) == set()
    four = engine(original, [{"type": "pattern", "kind": "sine", "amplitude": 0.02, "periods": 4}])
    assert failing(original, four, two) == {"pattern_sign_changes"}
    # no blend at the ends: a jump to full amplitude next to the start and the goal
    s = where.arc_length(original[:, :3])
    abrupt = original.copy()
    abrupt[1:-1, 1] += 0.02 * np.sin(2.0 * np.pi * 2.0 * s[1:-1] / s[-1] + np.pi / 2)
    assert "pattern_ends" in failing(original, abrupt, two)


def test_a_not_over_that_goes_under_fails() -> None:
    original = arch()
    original[:, 2] = 1.3  # over the lamp (hung at 1.2 m)
    cons = [{"type": "not_over", "target": "lamp"}]
    right = engine(original, cons)
    assert failing(original, right, cons) == set()
    under = original.copy()
    x = original[:, 0]
    under[:, 2] = 1.3 - 0.25 * np.exp(-(((x + 0.25) / 0.12) ** 2))  # dives under the lamp instead
    assert SCENE.signed_distances(under[:, :3])[:, 3].min() > 0.01  # safe, and still under it
    assert "not_over" in failing(original, under, cons)
    aside = original.copy()
    aside[1:, 1] += 1.0  # the whole path a metre aside: clear, but not the least change
    assert {"not_over_change", "not_over_local"} <= failing(original, aside, cons)


def test_a_smoothing_that_straightens_the_whole_path_fails() -> None:
    original = corner()
    cons = [{"type": "smooth_corners"}]
    right = engine(original, cons)
    assert failing(original, right, cons) == set()
    line = original.copy()
    t = np.linspace(0.0, 1.0, len(original))[:, None]
    line[:, :3] = (1 - t) * original[0, :3] + t * original[-1, :3]
    assert {"smooth_deviation", "smooth_local"} <= failing(original, line, cons)
    assert "smooth_corners" in failing(original, original, cons)
    # no corner to round: nothing to do, and nothing done passes
    assert failing(arch(), arch(), cons) == set()


def test_the_shape_edits_are_the_reference_of_the_other_checks() -> None:
    # a Cartesian amount and a zigzag: the shift is judged against the zigzagged original
    original = arch()
    cons = [
        {"type": "cartesian", "direction": "up", "amount": 0.05},
        {"type": "pattern", "kind": "zigzag", "amplitude": 0.01},
    ]
    result = gelato.reshape(original, SCENE, cons, concurrent=False)
    assert result.success, result.failures()
    view = edit_view(original, parse_constraints(cons, SCENE.names), SCENE, None)
    assert np.abs(view.reference[:, 1]).max() == pytest.approx(0.01, abs=1e-3)


@pytest.mark.parametrize(
    ("shape", "cons"),
    [
        (arch, [{"type": "extend", "direction": "front", "amount": 0.1}]),
        (corner, [{"type": "extend", "direction": "back", "amount": 0.1}]),
        (arch, [{"type": "stop", "target": "bowl", "within": 0.2}]),
        (arch, [{"type": "pattern", "kind": "sine"}]),
        (arch, [{"type": "bound", "direction": "up", "limit": 0.97}]),
        (arch, [{"type": "not_over", "target": "mug"}]),
        (corner, [{"type": "smooth_corners"}]),
    ],
)
def test_per_length_at_any_density_and_jitter(shape: object, cons: list[dict]) -> None:
    # the engine's edit passes at 50 to 1,500 waypoints, with 1 mm of recording jitter; the public API
    # (the coarse stage first at 600: lifted from the copy's edited path onto the full one) too
    rng = np.random.default_rng(3)
    for n in (50, 1500):
        path = shape(n)  # type: ignore[operator]
        path[1:-1, :3] += rng.normal(0.0, 1e-3, (n - 2, 3))
        assert failing(path, engine(path, cons), cons) == set(), (n, cons)
    path = shape(600)  # type: ignore[operator]
    path[1:-1, :3] += rng.normal(0.0, 3e-4, (598, 3))
    result = gelato.reshape(path, SCENE, cons, concurrent=False)
    assert result.success, (cons, result.failures())


def test_where_the_path_comes_near_and_turns_at_its_ends() -> None:
    p = arch()[:, :3]
    d = SCENE.signed_distances(p)[:, SCENE.index("mug")]
    k = where.first_entry(SCENE, "mug", p, 0.2)
    assert k is not None and d[k] <= 0.2 < d[k - 1]
    assert where.first_entry(SCENE, "mug", p, 5.0) is None  # near from the start and never leaving
    x = np.concatenate([np.linspace(0.0, 0.4, 40), np.linspace(0.4, 0.02, 40)])
    back = np.column_stack([x, np.zeros(80), np.full(80, 0.9)])  # starts over the mug, leaves, comes back
    assert where.first_within(SCENE, "mug", back, 0.15) == 0
    k = where.first_entry(SCENE, "mug", back, 0.15)
    assert k is not None and k > 40
    dense = arch(1500)[:, :3] + np.random.default_rng(0).normal(0.0, 3e-4, (1500, 3))
    assert np.degrees(where.course_turns(dense)).max() < 10  # no jitter "turn" beside the ends


# -- the certified stage ----------------------------------------------------------------------------
def _context(original: np.ndarray, cons: list[dict]) -> AgentContext:
    return AgentContext(
        Trajectory(original), SCENE, tuple(parse_constraints(cons, SCENE.names)), EngineConfig()
    )


@pytest.mark.parametrize(
    ("shape", "cons"),
    [
        (arch, [{"type": "bound", "direction": "up", "limit": 0.97}]),
        (arch, [{"type": "not_over", "target": "mug"}]),
        (arch, [{"type": "extend", "direction": "front", "amount": 0.1}]),
        (arch, [{"type": "stop", "target": "bowl", "within": 0.2}]),
        (arch, [{"type": "pattern", "kind": "zigzag"}]),
        (corner, [{"type": "smooth_corners"}]),
    ],
)
def test_the_certified_stage_repairs_from_the_original(shape: object, cons: list[dict]) -> None:
    original = shape()  # type: ignore[operator]
    original[:, 1] += 0.01
    ctx = _context(original, cons)
    verdict = ctx.judge.observe(original)  # nothing done
    assert not verdict.success
    start = Attempt("copy", ctx.trajectory, verdict, (), Adjustments.neutral(len(cons)), 1, 0.0)
    done = certify(ctx, start)
    assert done.success, done.attempt.verdict.failures() if done.attempt else "no attempt"


def test_the_bound_rows_are_exact_and_prove_the_fixed_start() -> None:
    from gelato.agents.certified import prove_linear_conflicts

    cons = [{"type": "bound", "direction": "down", "limit": 0.97}]
    ctx = _context(arch(), cons)
    proof = prove_linear_conflicts(ctx, ctx.trajectory.waypoints)
    assert proof and 0 in proof[0]["constraints"]


# -- conflicts --------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("cons", "rule"),
    [
        ([{"type": "bound", "direction": "down", "limit": 0.97}], "bound_fixed_start"),
        ([{"type": "bound", "axis": "x", "min": -0.4}], "bound_fixed_start"),
        (
            [
                {"type": "above", "target": "mug", "clearance": 0.1},
                {"type": "bound", "direction": "up", "limit": 0.9},
            ],
            "bound_and_above",
        ),
        (
            [
                {"type": "below", "target": "lamp", "clearance": 0.05},
                {"type": "bound", "direction": "down", "limit": 1.17},
            ],
            "bound_and_above",
        ),
        ([{"type": "stop", "target": "bowl", "within": 0.05}], "stop_never_near"),
        (
            [{"type": "stop", "target": "bowl", "within": 0.2}, {"type": "extend", "amount": 0.1}],
            "stop_and_extend",
        ),
        (
            [
                {"type": "extend", "direction": "up", "amount": 0.2},
                {"type": "bound", "direction": "up", "limit": 1.0},
            ],
            "goal_past_bound",
        ),
    ],
)
def test_conflicts_are_proved(cons: list[dict], rule: str) -> None:
    found = find_conflicts(_context(arch(), cons))
    assert rule in {c["rule"] for c in found}, found


def test_not_over_with_the_start_over_the_footprint_is_a_conflict() -> None:
    original = arch()
    original[:, 0] += 0.5  # starts over the mug
    found = find_conflicts(_context(original, [{"type": "not_over", "target": "mug"}]))
    assert [c["rule"] for c in found] == ["not_over_fixed_start"]
    result = gelato.reshape(original, SCENE, [{"type": "not_over", "target": "mug"}], concurrent=False)
    assert not result.success and result.conflicts


def test_no_conflict_where_the_edits_can_hold() -> None:
    cons = [
        {"type": "above", "target": "mug", "clearance": 0.05},
        {"type": "bound", "direction": "up", "limit": 1.1},
        {"type": "bound", "direction": "down", "limit": 0.9},
        {"type": "extend", "direction": "front", "amount": 0.1},
    ]
    assert find_conflicts(_context(arch(), cons)) == ()


def test_a_bound_far_outside_the_scene_is_refused() -> None:
    with pytest.raises(ConstraintError, match="z <= 30 lies more than 2 m outside the scene"):
        gelato.reshape(arch(), SCENE, [{"type": "bound", "direction": "up", "limit": 30.0}])
    with pytest.raises(ConstraintError, match="x >= -40"):
        observe(arch(), arch(), SCENE, [{"type": "bound", "axis": "x", "min": -40.0}])
    with pytest.raises(ConstraintError):
        build_fields(SCENE, [{"type": "bound", "direction": "down", "limit": -5.0}])


# -- plots and cost --------------------------------------------------------------------------------
def test_the_plots_draw_every_edit(tmp_path: Path) -> None:
    from gelato.viz import plot_reshape

    original = arch()
    cons = [
        {"type": "bound", "direction": "up", "limit": 0.97},
        {"type": "bound", "axis": "y", "min": -0.2},
        {"type": "not_over", "target": "mug"},
        {"type": "stop", "target": "bowl", "within": 0.2},
        {"type": "pattern", "kind": "sine"},
        {"type": "smooth_corners"},
    ]
    result = gelato.reshape(original, SCENE, cons, concurrent=False)
    out = plot_reshape(
        original, result.trajectory, SCENE, cons, tmp_path / "edits.png", verdict=result.verdict
    )
    assert out.exists() and out.stat().st_size > 10_000
    extended = gelato.reshape(original, SCENE, [{"type": "extend"}], concurrent=False)
    assert plot_reshape(
        original, extended.trajectory, SCENE, [{"type": "extend"}], tmp_path / "e.png"
    ).exists()


def test_each_check_and_edit_is_cheap_at_100_waypoints() -> None:
    original, bent = arch(), corner()
    for cons, path in (
        ([{"type": "extend", "direction": "front", "amount": 0.1}], original),
        ([{"type": "stop", "target": "bowl", "within": 0.2}], original),
        ([{"type": "pattern", "kind": "zigzag"}], original),
        ([{"type": "bound", "direction": "up", "limit": 0.97}], original),
        ([{"type": "not_over", "target": "mug"}], original),
        ([{"type": "smooth_corners"}], bent),
    ):
        fields = build_fields(SCENE, cons)
        out = solve(path, fields).trajectory.waypoints
        judge = gelato.agents.Observer(path, SCENE, cons)
        obs = judge.observation(out)
        rec = judge.constraints[0]
        t0 = time.perf_counter()
        for _ in range(5):
            CHECKS[rec.type].check(rec, 0, obs)
        check_s = (time.perf_counter() - t0) / 5
        assert check_s < 0.02, (rec.type, check_s)  # generous: the measured cost is in docs/observer.md


# -- the certified stage's rows: below an object beside the path, farther under a cap ------------------
ROOM = scene_from_dict(
    {
        "objects": [
            {
                "name": "lampshade",
                "shape": "cone",
                "position": [0.6, 0.4, 1.4],
                "radius": 0.2,
                "height": 0.25,
            },
            {"name": "low table", "shape": "cuboid", "position": [0.2, 0.2, 0.45], "size": [1.0, 0.6, 0.05]},
            {"name": "shelf", "shape": "cuboid", "position": [0.0, 0.5, 1.0], "size": [1.0, 0.35, 0.03]},
            {
                "name": "jar",
                "shape": "cylinder",
                "position": [-0.05, 0.45, 1.07],
                "radius": 0.045,
                "height": 0.11,
            },
        ]
    }
)


def _line(a: list[float], b: list[float], bump: float = 0.0, n: int = 60) -> np.ndarray:
    s = np.linspace(0.0, 1.0, n)
    p = np.outer(1.0 - s, a) + np.outer(s, b)
    p[:, 2] += bump * np.sin(np.pi * s)
    return np.column_stack([p, 0.05 + 0.2 * np.sin(np.pi * s)])


def _room_context(original: np.ndarray, cons: list[dict]) -> AgentContext:
    return AgentContext(
        Trajectory(original), ROOM, tuple(parse_constraints(cons, ROOM.names)), EngineConfig()
    )


def test_below_an_object_beside_and_above_the_path_goes_down_beside_it_then_under() -> None:
    # 0.37 m beside the lampshade and 0.3 m over its bottom: carried across first, the waypoint stood over
    # the shade and could not get through it (no waypoint under it after the certified stage)
    original = _line([0.1, -0.2, 1.6], [1.1, 0.2, 1.62])
    cons = [{"type": "below", "target": "lampshade"}]
    ctx = _room_context(original, cons)
    start = Attempt("copy", ctx.trajectory, ctx.judge.observe(original), (), Adjustments.neutral(1), 1, 0.0)
    done = certify(ctx, start)
    assert done.success and done.attempt is not None, done.attempt.verdict.failures() if done.attempt else ""
    p = done.attempt.trajectory.waypoints[:, :3]
    fp = pe.footprint(ROOM.object("lampshade").primitive, ROOM.axes.up)
    under = fp.gap(p) < 0.0
    assert under.any() and np.all(p[under, 2] <= 1.4 - 0.125 - 0.02 + 1e-6)


def test_farther_rows_under_a_cap_aim_across_the_path_and_stay_sufficient() -> None:
    # the path passes right over the jar and the cap projects it down: there the jar's normal points into
    # the cap, and rows along it ask for what no step within the cap gives
    original = _line([-0.45, 0.85, 1.38], [0.35, 0.05, 1.38], bump=0.075)
    cons = [
        {"type": "bound", "direction": "up", "limit": 1.4},
        {"type": "distance", "direction": "farther", "target": "jar", "min_distance": 0.1},
    ]
    clipped = original.copy()
    clipped[:, 2] = np.minimum(clipped[:, 2], 1.4)
    ctx = _room_context(original, cons)
    verdict = ctx.judge.observe(clipped)
    assert [c.kind for c in verdict.checks if not c.passed] == ["distance"]
    system = build_system(
        ctx, ctx.judge.observation(clipped), verdict, CertifyConfig(), memory={}, radius_m=0.32
    )
    rows = [r for r, g in enumerate(system.groups) if g.constraint is not None]
    assert _feasibility(subset(system, rows)) is None  # the cap and the distance rows hold together
    # every distance row is still a lower bound of the distance: a step that meets it keeps the waypoint away
    main = next(c for c in verdict.checks if c.kind == "distance")
    matrix = system.matrix().tocsr()
    prim = ROOM.object("jar").primitive
    rng = np.random.default_rng(0)
    for r in (r for r, g in enumerate(system.groups) if g.constraint == 1):
        cols = matrix[r].indices
        i = int(cols[0]) // 4
        goal = 0.1 if "at least 0.1 m" in system.groups[r].text else main.before
        for step in rng.uniform(-0.3, 0.3, (20, 3)):
            if matrix[r, cols].toarray().ravel() @ step >= system.lower[r]:
                assert prim.signed_distance(clipped[i, :3] + step) >= goal
    result = gelato.reshape(original, ROOM, cons, concurrent=False)
    assert result.success, result.failures()


def test_a_pattern_flattened_over_one_stretch_and_doubled_over_another_fails() -> None:
    """Counting the half waves that reach the amplitude passes a sine flattened to 30 % over a stretch
    that ends one half wave and starts the next (each keeps its peak elsewhere); the amplitude is asked
    in every window of half a period (``pattern_every_half``), and no more than +25 % (``pattern_peak``)."""
    original = arch(200)
    cons = [{"type": "pattern", "kind": "sine", "amplitude": 0.02, "periods": 4}]
    done = engine(original, cons)
    assert failing(original, done, cons) == set()
    offset = done[:, :3] - original[:, :3]
    s = where.arc_length(original[:, :3]) / where.arc_length(original[:, :3])[-1]
    flat = original.copy()
    flat[:, :3] += offset * np.where((s > 0.4) & (s < 0.47), 0.3, 1.0)[:, None]
    assert failing(original, flat, cons) == {"pattern_every_half"}
    tall = original.copy()
    tall[:, :3] += offset * np.where((s > 0.3) & (s < 0.55), 1.6, 1.0)[:, None]
    assert "pattern_peak" in failing(original, tall, cons)


def test_a_pattern_that_turns_sharply_on_a_steep_climb_is_not_taken_as_asked() -> None:
    """Where the path climbs almost vertically its "across" is the few millimetres it wanders, and a sine
    across them turns 148 degrees; the sharp turns are allowed from the path *before* the pattern (a
    zigzag of centimetres asks for none over 120 degrees), so the observer says so instead of taking the
    kink as part of what was asked."""
    from gelato.trajectory.spacing import measured_course, turning_angles

    flat = np.column_stack([np.linspace(-0.5, 0.0, 50), np.zeros(50), np.full(50, 0.95)])
    t = np.linspace(0.0, 1.0, 21)[1:]
    climb = np.column_stack(
        [
            0.004 * np.sin(9 * np.pi * t),
            0.004 * np.cos(7 * np.pi * t) - 0.004,
            np.linspace(0.95, 1.15, 21)[1:],
        ]
    )
    top = np.column_stack([np.linspace(0.0, 0.5, 51)[1:], np.zeros(50), np.full(50, 1.15)])
    path = np.vstack([flat, climb, top])
    original = np.column_stack([path, np.full(len(path), 0.1)])
    cons = [{"type": "pattern", "kind": "sine", "amplitude": 0.03, "periods": 4}]
    out = engine(original, cons)
    turns = np.degrees(turning_angles(measured_course(out[:, :3])))
    assert turns.max() > 120.0  # recomputed here: the kink is there
    assert "sharp_turns" in failing(original, out, cons)


@pytest.mark.parametrize("sigma", [0.004, 0.011, 0.03])
def test_the_corner_rounding_average_is_the_gaussian_integral(sigma: float) -> None:
    """The smoothing of corners' average (one fixed kernel on a grid) against a quadrature of the
    polyline, continued past its ends by odd reflection, times a Gaussian truncated at 4 sigma."""
    from scipy.integrate import quad
    from scipy.stats import norm

    rng = np.random.default_rng(3)
    p = np.cumsum(rng.normal(0.0, 0.02, (25, 3)), axis=0)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])
    length = float(s[-1])

    def at(t: float, k: int) -> float:
        if t < 0.0:
            return 2.0 * p[0, k] - float(np.interp(-t, s, p[:, k]))
        if t > length:
            return 2.0 * p[-1, k] - float(np.interp(2.0 * length - t, s, p[:, k]))
        return float(np.interp(t, s, p[:, k]))

    queries = np.array([0.0, 0.013, 0.2 * length, 0.5 * length, length - 0.01, length])
    got = pe._gaussian(p, s, queries, sigma)
    mass = norm.cdf(4.0) - norm.cdf(-4.0)
    for q, row in zip(queries, got, strict=True):
        breaks = [b for b in np.concatenate([s, -s[1:], 2.0 * length - s[:-1]]) if abs(b - q) < 4 * sigma]
        for k in range(3):
            value = quad(
                lambda t, k=k, q=q: at(t, k) * norm.pdf((t - q) / sigma) / sigma,
                q - 4 * sigma, q + 4 * sigma, points=breaks or None, limit=200,
            )[0]  # fmt: skip
            # the grid is interpolated between its points (sigma / 4 apart): a query off the grid is
            # within the path's bend over that spacing (measured: under 1.5 % of what the average moves
            # a point; 2 % of sigma is a fifth of that move or less)
            assert row[k] == pytest.approx(value / mass, abs=0.02 * sigma)
