"""The speed edits of issue #21 through every layer: section, turn_speed, climb and the profile kinds
trapezoidal / constant_acceleration — the engine does them, the observer passes them and fails the paths
that only look like them, the certified stage repairs a near miss, conflicts are proved, figures draw."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import gelato
from gelato.agents import AgentContext, certify, observe
from gelato.agents.certified import CertifyConfig
from gelato.agents.checks import CHECKS
from gelato.agents.conflicts import RULES, find_conflicts
from gelato.agents.linear import LINEARIZERS, build_system
from gelato.agents.strategies import Adjustments, Attempt
from gelato.constraints import parse_constraints
from gelato.engine import EngineConfig, build_fields, solve, where
from gelato.engine import speed_edits as se
from gelato.scene import scene_from_dict
from gelato.trajectory import Trajectory

SCENE = scene_from_dict(
    {
        "objects": [
            {"name": "table", "shape": "cuboid", "position": [0.0, 0.2, 0.7], "size": [1.4, 0.8, 0.04]},
            {
                "name": "bowl",
                "shape": "cylinder",
                "position": [0.0, 0.12, 0.77],
                "radius": 0.06,
                "height": 0.06,
            },
            {
                "name": "mug",
                "shape": "cylinder",
                "position": [-0.6, 0.0, 0.77],
                "radius": 0.04,
                "height": 0.1,
            },
        ]
    }
)
V = 0.2  # m/s, the original's speed


def corner(n: int = 100) -> np.ndarray:
    """60 cm along x, then a 90 degree corner into a 40 cm climb of 0.3 m along y: passes the bowl
    before the corner (waypoint ~41), one sharp turn (~50), rising segments after it."""
    s = np.linspace(0.0, 1.0, n)
    first = s < 0.5
    x = np.where(first, -0.5 + 1.2 * s, 0.1)
    y = np.where(first, 0.0, (s - 0.5) * 0.8)
    z = np.where(first, 0.95, 0.95 + 0.3 * (s - 0.5))
    return np.column_stack([x, y, z, np.full(n, V)])


def straight(n: int = 100) -> np.ndarray:
    s = np.linspace(0.0, 1.0, n)
    return np.column_stack([-0.5 + s, np.zeros(n), np.full(n, 0.95), np.full(n, V)])


def engine(path: np.ndarray, constraints: list[dict]) -> np.ndarray:
    return solve(path, build_fields(SCENE, constraints)).trajectory.waypoints.copy()


def verdict_of(path: np.ndarray, modified: np.ndarray, constraints: list[dict]):  # type: ignore[no-untyped-def]
    return observe(path, modified, SCENE, constraints)


def kinds_failed(verdict) -> set[str]:  # type: ignore[no-untyped-def]
    return {c.kind for c in verdict.checks if not c.passed}


def part_of(rec: dict, path: np.ndarray) -> np.ndarray:
    return se.zone(parse_constraints([rec], SCENE.names)[0], path[:, :3], SCENE)


EDITS = [
    {"type": "section", "event": "after", "target": "bowl", "direction": "slower"},
    {"type": "section", "event": "until", "target": "bowl", "speed": 0.1},
    {"type": "section", "event": "after", "target": "bowl", "factor": 2.0},
    {"type": "turn_speed", "direction": "slower"},
    {"type": "turn_speed", "direction": "faster", "angle_deg": 45, "factor": 1.3},
    {"type": "climb", "slope": "rising", "direction": "faster", "delta": 0.1},
    {"type": "climb", "slope": "rising", "direction": "slower"},
]
PROFILES = [
    {"type": "profile", "kind": "trapezoidal"},
    {"type": "profile", "kind": "trapezoidal", "speed": 0.3},
    {"type": "profile", "kind": "constant_acceleration"},
    {"type": "profile", "kind": "constant_acceleration", "direction": "slower"},
    {"type": "profile", "kind": "constant_acceleration", "acceleration": 0.02},
    {"type": "profile", "kind": "constant_acceleration", "direction": "slower", "acceleration": 0.3},
]


def test_every_type_is_in_every_table() -> None:
    for t in ("section", "turn_speed", "climb"):
        assert CHECKS[t].changes == "speeds"
        assert t in LINEARIZERS
    assert {"no_such_part", "speed_edits_disagree", "impossible_speed"} <= set(RULES)


# -- the engine ------------------------------------------------------------------------------------
@pytest.mark.parametrize("rec", EDITS, ids=lambda r: f"{r['type']}-{r.get('event', r.get('slope', ''))}")
def test_the_engine_sets_the_part_and_leaves_the_rest(rec: dict) -> None:
    path = corner()
    out = engine(path, [rec])
    np.testing.assert_array_equal(out[:, :3], path[:, :3])  # speeds only
    part = part_of(rec, path)
    assert 3 <= part.sum() < len(path) - 10
    v = out[:, 3]
    if "factor" in rec:
        np.testing.assert_allclose(v[part], V * rec["factor"])
    elif "speed" in rec:
        np.testing.assert_allclose(v[part], rec["speed"])
    elif "delta" in rec:
        np.testing.assert_allclose(
            v[part], V + (rec["delta"] if rec["direction"] == "faster" else -rec["delta"])
        )
    else:
        np.testing.assert_allclose(v[part], V * (0.5 if rec["direction"] == "slower" else 1.5))
    reach = se.TURN_TRANSITION_M if rec["type"] == "turn_speed" else 0.0  # sections, climbs: no blend
    far = where.arc_distance(path[:, :3], part) > reach
    np.testing.assert_array_equal(v[far], V)


def test_the_parts_are_where_the_words_say() -> None:
    path = corner()
    k = where.closest_approach(SCENE, "bowl", path[:, :3])
    after = part_of({"type": "section", "event": "after", "target": "bowl", "factor": 0.5}, path)
    assert after[k + 1 :].all() and not after[: k + 1].any()
    turn = np.flatnonzero(part_of({"type": "turn_speed", "direction": "slower"}, path))
    s = where.arc_length(path[:, :3])
    # within 5 cm of arc of the waypoints whose 3 cm chords span the corner
    assert np.all(np.abs(s[turn] - s[50]) <= where.WINDOW_M + where.TURN_REACH_M + 1e-9)
    assert len(turn) < 20
    rising = part_of({"type": "climb", "slope": "rising", "direction": "faster"}, path)
    assert rising[55:].all() and not rising[:45].any()


def test_the_trapezoid_is_a_trapezoid_in_time() -> None:
    path = corner()
    out = engine(path, [{"type": "profile", "kind": "trapezoidal", "speed": 0.3}])
    s = se.whole_path.arc_fraction(path[:, :3])
    v = out[:, 3]
    np.testing.assert_allclose(v[(s >= 0.2) & (s <= 0.8)], 0.3)
    assert v[0] == pytest.approx(0.06) and v[-1] == pytest.approx(0.06)
    t = se.time_stamps(path, v)
    up = s <= 0.2
    accel = np.diff(v[up]) / np.diff(t[up])  # constant acceleration on the ramp
    np.testing.assert_allclose(accel, accel[0], rtol=1e-9)


@pytest.mark.parametrize("rec", PROFILES[2:], ids=lambda r: f"{r.get('direction')}-{r.get('acceleration')}")
def test_constant_acceleration_is_a_straight_line_in_time(rec: dict) -> None:
    path = corner()
    out = engine(path, [rec])
    v = out[:, 3]
    assert np.all(v > 0.0)  # positive speeds kept, even for 0.3 m/s^2 over a metre at 0.2 m/s
    t = se.time_stamps(path, v)
    accel = np.diff(v) / np.diff(t)
    np.testing.assert_allclose(accel, accel[0], rtol=1e-9)
    assert (accel[0] < 0) == (rec.get("direction") == "slower")
    if "acceleration" in rec:
        assert abs(accel[0]) == pytest.approx(rec["acceleration"])
    else:  # the duration is kept: the mean speed in time is the original's
        assert se.duration(path, v) == pytest.approx(se.duration(path, path[:, 3]))


# -- the observer passes what the engine did, and reshape does it ------------------------------------
@pytest.mark.parametrize("rec", EDITS + PROFILES, ids=lambda r: r.get("kind", r["type"]))
def test_reshape_does_each_edit(rec: dict) -> None:
    path = corner()
    result = gelato.reshape(path, SCENE, [rec], concurrent=False)
    assert result.success, result.failures()
    np.testing.assert_array_equal(result.trajectory[:, :3], path[:, :3])


# -- adversarial: what passes the letter and not the words fails --------------------------------------
def test_a_section_that_slowed_the_whole_path_fails() -> None:
    path = corner()
    rec = {"type": "section", "event": "after", "target": "bowl", "direction": "slower"}
    slowed = path.copy()
    slowed[:, 3] *= 0.5
    assert "elsewhere" in kinds_failed(verdict_of(path, slowed, [rec]))
    half = engine(path, [rec])  # the section half done: only its first half slowed
    part = np.flatnonzero(part_of(rec, path))
    half[part[len(part) // 2 :], 3] = V
    assert "section" in kinds_failed(verdict_of(path, half, [rec]))
    assert "section" in kinds_failed(verdict_of(path, path, [rec]))  # nothing done


def test_a_turn_speed_that_slowed_everything_fails() -> None:
    path = corner()
    rec = {"type": "turn_speed", "direction": "slower"}
    slowed = path.copy()
    slowed[:, 3] *= 0.5
    v = verdict_of(path, slowed, [rec])
    assert kinds_failed(v) == {"elsewhere"}


def two_corners(n: int = 90) -> np.ndarray:
    """Three 40 cm legs with a 90 deg and a 60 deg corner between them, level, at 0.95 m."""
    a, b = np.array([-0.6, -0.2]), np.array([-0.2, -0.2])
    c = b + np.array([0.0, 0.4])
    d = c + 0.4 * np.array([np.cos(np.radians(30.0)), np.sin(np.radians(30.0))])
    legs = [np.linspace(p, q, n // 3, endpoint=k == 2) for k, (p, q) in enumerate([(a, b), (b, c), (c, d)])]
    xy = np.vstack(legs)
    return np.column_stack([xy, np.full(len(xy), 0.95), np.full(len(xy), V)])


def test_the_turns_rounded_corners_slow_in_are_the_turns_as_given() -> None:
    """'round the corners and slow down in the sharp turns': the rounding makes the corners gentler
    than the angle, and they are still the turns the words name — both are slowed, judged from the
    corners' places as built (not from the engine's zone)."""
    path = two_corners()
    recs = [{"type": "smooth_corners"}, {"type": "turn_speed", "direction": "slower"}]
    out = engine(path, recs)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path[:, :2], axis=0), axis=1))])
    for corner_arc in (0.4, 0.8):  # the corners, by construction
        near = np.abs(arc - corner_arc) <= 0.03
        assert np.all(out[near, 3] <= 0.85 * V + 1e-9), corner_arc
    assert observe(path, out, SCENE, recs).success
    # the degenerate result: the corners rounded, only the sharper one slowed — fails
    one = out.copy()
    second = np.abs(arc - 0.8) <= 0.1
    one[second, 3] = V
    assert "turn_speed" in kinds_failed(verdict_of(path, one, recs))


def test_a_climb_that_changed_the_wrong_segments_fails() -> None:
    path = corner()
    rec = {"type": "climb", "slope": "rising", "direction": "faster", "delta": 0.1}
    wrong = path.copy()
    wrong[:, 3] += 0.1  # everywhere
    assert "elsewhere" in kinds_failed(verdict_of(path, wrong, [rec]))
    short = engine(path, [rec])
    short[part_of(rec, path), 3] = V + 0.05  # half the delta
    assert "climb" in kinds_failed(verdict_of(path, short, [rec]))


def test_a_constant_acceleration_that_is_a_constant_speed_fails() -> None:
    path = corner()
    rec = {"type": "profile", "kind": "constant_acceleration"}
    v = verdict_of(path, path, [rec])  # constant speed: a straight line, but of slope 0
    assert kinds_failed(v) == {"acceleration"}
    step = path.copy()  # faster, but in one jump: not a straight line in time
    step[50:, 3] = 0.4
    assert "profile" in kinds_failed(verdict_of(path, step, [rec]))
    given = {"type": "profile", "kind": "constant_acceleration", "acceleration": 0.3}
    assert "acceleration" in kinds_failed(verdict_of(path, engine(path, [rec]), [given]))


def test_a_trapezoid_with_no_cruise_fails() -> None:
    path = corner()
    rec = {"type": "profile", "kind": "trapezoidal"}
    s = se.whole_path.arc_fraction(path[:, :3])
    triangle = path.copy()
    triangle[:, 3] = V * (0.2 + 1.6 * np.minimum(s, 1.0 - s))  # ramps all the way: no cruise
    assert "profile" in kinds_failed(verdict_of(path, triangle, [rec]))
    assert "ramp_ends" in kinds_failed(verdict_of(path, path, [rec]))  # a constant speed: no ramps
    wobbly = engine(path, [rec])
    wobbly[5, 3] += 0.05  # a bump on the way up
    assert "ramps" in kinds_failed(verdict_of(path, wobbly, [rec]))


@pytest.mark.parametrize(
    ("path", "rec", "words"),
    [
        (straight(), {"type": "turn_speed", "direction": "slower"}, "the sharpest is"),
        (straight(), {"type": "climb", "slope": "rising", "direction": "faster"}, "the steepest rise"),
        (corner(), {"type": "climb", "slope": "falling", "direction": "slower"}, "it never falls"),
        (
            corner(),
            {"type": "section", "event": "after", "target": "mug", "direction": "slower"},
            "never passes",
        ),
    ],
    ids=["no-turn", "no-rise", "no-fall", "never-passed"],
)
def test_an_empty_part_fails_names_the_nearest_and_is_a_conflict(
    path: np.ndarray, rec: dict, words: str
) -> None:
    # doing nothing is not "slower in the turns" on a path without turns, nor is slowing all of it
    for candidate in (path, engine(path, [rec])):
        v = verdict_of(path, candidate, [rec])
        main = next(c for c in v.checks if c.kind == rec["type"])
        assert not main.passed and words in main.detail
    result = gelato.reshape(path, SCENE, [rec], concurrent=False)
    assert not result.success
    assert [c["rule"] for c in result.conflicts] == ["no_such_part"]
    assert words in result.conflicts[0]["reason"]


# -- composition: the more specific words win ----------------------------------------------------------
def test_a_turn_inside_a_section_is_the_turns() -> None:
    path = corner()
    recs = [
        {"type": "section", "event": "after", "target": "bowl", "direction": "slower"},
        {"type": "turn_speed", "direction": "faster", "factor": 1.2},
    ]
    out = engine(path, recs)
    turn = part_of(recs[1], path)
    np.testing.assert_allclose(out[turn, 3], 1.2 * V)
    assert verdict_of(path, out, recs).success
    result = gelato.reshape(path, SCENE, recs, concurrent=False)
    assert result.success, result.failures()


@pytest.mark.parametrize(
    "general",
    [
        {"type": "speed", "direction": "slower"},
        {"type": "profile", "kind": "accelerate"},
        {"type": "profile", "kind": "constant", "speed": 0.15},
        {"type": "profile", "kind": "trapezoidal"},
        {"type": "speed", "direction": "slower", "target": "bowl"},
    ],
    ids=["global-speed", "accelerate", "constant", "trapezoidal", "near-the-bowl"],
)
def test_speed_edits_compose_with_speed_and_profile(general: dict) -> None:
    path = corner()
    recs = [general, {"type": "climb", "slope": "rising", "direction": "faster", "delta": 0.1}]
    result = gelato.reshape(path, SCENE, recs, concurrent=False)
    assert result.success, result.failures()
    rising = part_of(recs[1], path)
    rising &= SCENE.signed_distances(path[:, :3])[:, SCENE.index("bowl")] > 0.3  # "near the bowl" wins
    np.testing.assert_allclose(result.trajectory[rising, 3], V + 0.1, atol=0.011)


# -- the certified stage -------------------------------------------------------------------------------
def test_the_certified_stage_repairs_a_near_miss() -> None:
    path = corner()
    recs = [
        {"type": "section", "event": "after", "target": "bowl", "factor": 0.5},
        {"type": "profile", "kind": "trapezoidal"},
    ]
    ctx = AgentContext(Trajectory(path), SCENE, tuple(parse_constraints(recs, SCENE.names)), EngineConfig())
    near = engine(path, recs)
    near[60:63, 3] *= 1.3  # three waypoints of the section missed, a bump on the first ramp
    near[3, 3] += 0.03
    verdict = ctx.judge.observe(near)
    assert not verdict.success
    system = build_system(ctx, ctx.judge.observation(near), verdict, CertifyConfig(), exact_only=True)
    assert system.n_rows > 0  # speeds on a path that cannot move: exact rows
    start = Attempt("near", Trajectory(near), verdict, (), Adjustments.neutral(1), 1, 0.0)
    done = certify(ctx, start)
    assert done.success, done.attempt.verdict.failures() if done.attempt else "no attempt"
    np.testing.assert_allclose(done.attempt.trajectory.waypoints[:, :3], path[:, :3], atol=1e-9)


def test_the_certified_stage_meets_a_constant_acceleration_from_afar() -> None:
    path = corner()
    recs = [{"type": "profile", "kind": "constant_acceleration", "direction": "slower"}]
    ctx = AgentContext(Trajectory(path), SCENE, tuple(parse_constraints(recs, SCENE.names)), EngineConfig())
    start = Attempt("copy", Trajectory(path), ctx.judge.observe(path), (), Adjustments.neutral(1), 1, 0.0)
    done = certify(ctx, start)
    assert done.success, done.attempt.verdict.failures() if done.attempt else "no attempt"


# -- conflicts -------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "recs",
    [
        [
            {"type": "section", "event": "after", "target": "bowl", "direction": "slower"},
            {"type": "section", "event": "after", "target": "bowl", "speed": 0.3},
        ],
        [
            {"type": "climb", "slope": "rising", "direction": "slower"},
            {"type": "climb", "slope": "rising", "direction": "faster", "delta": 0.05},
        ],
    ],
    ids=["slower-and-0.3-after-the-bowl", "two-opposite-climbs"],
)
def test_contradicting_speed_edits_are_a_proved_conflict(recs: list[dict]) -> None:
    result = gelato.reshape(corner(), SCENE, recs, concurrent=False)
    assert not result.success
    assert [c["rule"] for c in result.conflicts] == ["speed_edits_disagree"], result.conflicts
    assert result.conflicts[0]["constraints"] == [0, 1]
    assert "m/s" in result.conflicts[0]["reason"]


def test_a_speed_below_zero_is_a_proved_conflict() -> None:
    # "0.1 m/s slower uphill" on a path that climbs at 0.05 m/s: no speed is 0.1 m/s slower
    path = corner()
    path[:, 3] = 0.05
    rec = {"type": "climb", "slope": "rising", "direction": "slower", "delta": 0.1}
    result = gelato.reshape(path, SCENE, [rec], concurrent=False)
    assert not result.success
    assert [c["rule"] for c in result.conflicts] == ["impossible_speed"]
    assert "below zero" in result.conflicts[0]["reason"]


def test_compatible_speed_edits_prove_no_conflict() -> None:
    recs = [
        {"type": "section", "event": "after", "target": "bowl", "direction": "slower"},
        {"type": "section", "event": "after", "target": "bowl", "speed": 0.08},
        {"type": "turn_speed", "direction": "faster"},  # more specific: judged apart
    ]
    ctx = AgentContext(
        Trajectory(corner()), SCENE, tuple(parse_constraints(recs, SCENE.names)), EngineConfig()
    )
    assert find_conflicts(ctx) == ()
    result = gelato.reshape(corner(), SCENE, recs, concurrent=False)
    assert result.success, result.failures()


# -- figures ---------------------------------------------------------------------------------------------
def test_figures_draw_every_speed_edit(tmp_path: Path) -> None:
    from gelato.viz import plot_reshape

    path = corner()
    for k, rec in enumerate(EDITS + PROFILES):
        out = engine(path, [rec])
        written = plot_reshape(
            path, out, SCENE, [rec], tmp_path / f"edit{k}.png", verdict=verdict_of(path, out, [rec])
        )
        assert written.stat().st_size > 10_000
    # a part the path does not have draws nothing, and does not fail
    rec = {"type": "turn_speed", "direction": "slower"}
    assert plot_reshape(straight(), straight(), SCENE, [rec], tmp_path / "none.png").exists()
