"""The observer accepts correct hand-made reshapings and rejects deliberately wrong ones."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from gelato.agents import CHECKS, Check, Observer, ObserverConfig, Verdict, observe
from gelato.constraints import parse_constraints
from gelato.errors import ConstraintError, UnknownObjectError, ValidationError
from gelato.geometry import Pose
from gelato.scene import Axes, Scene, SceneObject
from gelato.trajectory import Trajectory

from .observer_scene import bump, dinner_scene, displaced, ramp, rescaled_speed, straight_path

SCENE = dinner_scene()
PATH = straight_path()
BOWL_X = 0.1  # the red bowl sits at x = 0.1, y = 0.25, its top at z = 0.80
# The distance and speed checks average over the waypoints nearest a target that stand for 20 cm of the
# original path, at least 3 of them (issue #20: per length, not "the 5 nearest" of old). PATH is
# evenly sampled, every 1/99 m: that is ceil(0.2 m / spacing) = 20 waypoints.
NEAREST = max(3, math.ceil(0.2 / (1.0 / (len(PATH) - 1)) - 1e-9))


def closer_to_bowl(depth_m: float = 0.12, width_m: float = 0.12) -> np.ndarray:
    """Bend the path towards the bowl (sideways and down) by up to ``depth_m``, over ``width_m``."""
    return displaced(PATH, np.array([0.0, 0.8, -0.6]) * depth_m, bump(PATH, BOWL_X, width_m))


def check(verdict: Verdict, kind: str, index: int = 0) -> Check:
    (found,) = [c for c in verdict.checks if c.kind == kind and c.constraint == index]
    return found


def sanity(verdict: Verdict, kind: str) -> Check:
    (found,) = [c for c in verdict.sanity if c.kind == kind]
    return found


def observe1(modified: np.ndarray, constraint: dict, **config: object) -> Verdict:
    return observe(PATH, modified, SCENE, [constraint], ObserverConfig(**config))  # type: ignore[arg-type]


# -- distance ---------------------------------------------------------------------------------------
CLOSER = {"type": "distance", "direction": "closer", "target": "red bowl", "intensity": 1.0}
FARTHER = {"type": "distance", "direction": "farther", "target": "red bowl", "intensity": 1.0}


def test_closer_accepts_a_path_bent_towards_the_bowl() -> None:
    verdict = observe1(closer_to_bowl(), CLOSER)
    c = check(verdict, "distance")
    assert verdict.success and c.passed
    assert c.before - c.after > 0.05
    assert c.threshold == pytest.approx(0.02)


def test_closer_rejects_moving_away_and_moving_too_little() -> None:
    away = displaced(PATH, [0.0, -0.1, 0.0], bump(PATH, BOWL_X))
    assert not check(observe1(away, CLOSER), "distance").passed
    tiny = closer_to_bowl(0.005)
    verdict = observe1(tiny, CLOSER)
    assert not verdict.success and verdict.failed_constraints == (0,)
    assert 0.0 < check(verdict, "distance").before - check(verdict, "distance").after < 0.02


def test_unchanged_path_fails_every_direction_check() -> None:
    for constraint in (
        CLOSER,
        FARTHER,
        {"type": "cartesian", "direction": "up"},
        {"type": "speed", "direction": "slower"},
        {"type": "speed", "direction": "faster"},
    ):
        assert not observe1(PATH, constraint).success, constraint


def test_farther_is_the_mirror_of_closer() -> None:
    assert observe1(displaced(PATH, [0.0, -0.12, 0.05], bump(PATH, BOWL_X)), FARTHER).success
    assert not observe1(closer_to_bowl(), FARTHER).success


def test_distance_is_measured_to_the_surface_not_the_centre() -> None:
    # the ball is a sphere: the mean distance of the NEAREST (20) waypoints nearest it is |p - c| - r
    ball = SCENE.object("ball").primitive
    verdict = observe1(PATH, {"type": "distance", "direction": "closer", "target": "ball"})
    d = np.sort(np.linalg.norm(PATH[:, :3] - ball.position, axis=1) - 0.05)[:NEAREST]
    assert NEAREST == 20 and d[-1] > d[0] + 0.01  # the stretch reaches well past the nearest point
    assert check(verdict, "distance").before == pytest.approx(d.mean(), abs=1e-12)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_distance_threshold_grows_with_intensity(seed: int) -> None:
    rng = np.random.default_rng(seed)
    depth = rng.uniform(0.0, 0.06)
    modified = closer_to_bowl(depth)
    passed = [observe1(modified, {**CLOSER, "intensity": i}).success for i in (0.5, 0.7, 1.0, 1.5, 3.0)]
    assert passed == sorted(passed, reverse=True)  # once it fails at some intensity it fails above it
    thresholds = [
        check(observe1(modified, {**CLOSER, "intensity": i}), "distance").threshold for i in (0.7, 1.5)
    ]
    assert thresholds[1] == pytest.approx(thresholds[0] * 1.5 / 0.7)


def test_closer_asks_less_when_little_room_is_left() -> None:
    near = PATH.copy()
    near[:, 1:3] = [0.25 - 0.08 - 0.03, 0.77]  # 3 cm beside the bowl's wall, 3 cm over the table
    # the nearest 20 cm of the path (4.4 cm from the wall on average) move in by about 1 cm: less than
    # the default change of 2 cm, more than a quarter of the room left to the 1 cm margin
    verdict = observe(near, displaced(near, [0.0, 0.012, 0.0], bump(near, BOWL_X, 0.15)), SCENE, [CLOSER])
    c = check(verdict, "distance")
    assert c.threshold < 0.02
    assert c.threshold == pytest.approx(0.25 * (c.before - 0.01))
    assert c.threshold < c.before - c.after < 0.02
    assert c.passed


def test_min_distance_holds_at_every_waypoint() -> None:
    constraint = {**CLOSER, "min_distance": 0.05}
    good = closer_to_bowl(0.12)  # nearest waypoint about 0.11 m from the bowl
    assert observe1(good, constraint).success
    too_close = closer_to_bowl(0.22)  # about 0.02 m
    verdict = observe1(too_close, constraint)
    c = check(verdict, "min_distance")
    assert not c.passed and c.after < 0.05 - 0.005
    assert check(verdict, "distance").passed  # it did get closer, just too close


def test_max_distance_holds_at_the_nearest_waypoints() -> None:
    constraint = {**CLOSER, "max_distance": 0.06}
    # a bend as wide as the nearest 20 cm of the path: the bound holds at each of its waypoints
    assert not check(observe1(closer_to_bowl(0.08, 0.3), constraint), "max_distance").passed
    verdict = observe1(closer_to_bowl(0.24, 0.3), constraint)
    assert check(verdict, "max_distance").passed and check(verdict, "max_distance").after <= 0.065


# -- cartesian --------------------------------------------------------------------------------------
def test_global_left_shifts_everything_after_the_start() -> None:
    left = displaced(PATH, [-0.1, 0.0, 0.0], ramp(PATH))
    verdict = observe1(left, {"type": "cartesian", "direction": "left"})
    assert verdict.success, verdict.failures()
    assert not observe1(left, {"type": "cartesian", "direction": "right"}).success
    assert not observe1(left, {"type": "cartesian", "direction": "front"}).success


def test_cartesian_amount_is_checked_exactly() -> None:
    constraint = {"type": "cartesian", "direction": "up", "amount": 0.1}
    for amount, ok in ((0.1, True), (0.095, True), (0.05, False), (0.2, False)):
        verdict = observe1(displaced(PATH, [0.0, 0.0, amount], ramp(PATH)), constraint)
        assert check(verdict, "amount").passed is ok, amount
        assert check(verdict, "amount").after > 0.6 if ok else True  # the share moved by the amount


def test_a_dip_of_a_few_waypoints_is_not_a_shift() -> None:
    """Issue #19: "shift the path 20 cm down" passed with four waypoints dipping 20 cm and the rest moving
    3 mm — the old amount check wanted only the largest displacement near the amount."""
    constraint = {"type": "cartesian", "direction": "down", "amount": 0.2}
    profile = np.zeros(len(PATH))
    profile[1:5] = 1.0  # the first four waypoints after the start dip the whole amount
    profile[5:] = 0.015  # the rest moves 3 mm
    dip = displaced(PATH, [0.0, 0.0, -0.2], profile)
    verdict = observe1(dip, constraint)
    assert not check(verdict, "amount").passed
    assert not check(verdict, "cartesian").passed  # nor is it "down" by the direction's share
    assert check(observe1(displaced(PATH, [0.0, 0.0, -0.2], ramp(PATH)), constraint), "amount").passed
    overshoot = displaced(PATH, [0.0, 0.0, -0.2], ramp(PATH))
    overshoot[-3:, 2] -= 0.1  # the end goes 10 cm farther than asked
    assert not check(observe1(overshoot, constraint), "amount").passed


def test_small_amount_is_not_blocked_by_the_default_change() -> None:
    verdict = observe1(
        displaced(PATH, [0.0, 0.0, 0.01], ramp(PATH)),
        {"type": "cartesian", "direction": "up", "amount": 0.01},
    )
    assert verdict.success, verdict.failures()


def test_targeted_cartesian_is_measured_near_the_target() -> None:
    constraint = {"type": "cartesian", "direction": "up", "target": "vase"}
    near_vase = displaced(PATH, [0.0, 0.0, 0.08], bump(PATH, -0.25, 0.08))
    assert observe1(near_vase, constraint).success
    near_ball = displaced(PATH, [0.0, 0.0, 0.08], bump(PATH, 0.35, 0.08))  # the wrong place
    verdict = observe1(near_ball, constraint)
    assert not verdict.success and verdict.failed_constraints == (0,)


def test_direction_words_follow_the_scene_axes() -> None:
    rep103 = Axes(right=np.array([0.0, -1.0, 0.0]), front=np.array([1.0, 0.0, 0.0]), up=np.array([0, 0, 1.0]))
    scene = Scene(SCENE.objects, rep103)
    constraint = [{"type": "cartesian", "direction": "left", "amount": 0.05}]
    plus_y = displaced(PATH, [0.0, 0.05, 0.0], ramp(PATH))
    minus_x = displaced(PATH, [-0.05, 0.0, 0.0], ramp(PATH))
    assert observe(PATH, plus_y, scene, constraint).success
    assert not observe(PATH, minus_x, scene, constraint).success
    assert observe(PATH, minus_x, SCENE, constraint).success


# -- speed ------------------------------------------------------------------------------------------
SLOWER_VASE = {"type": "speed", "direction": "slower", "target": "vase"}


def test_slower_near_the_vase() -> None:
    slow = rescaled_speed(PATH, 0.5, bump(PATH, -0.25, 0.1))
    verdict = observe1(slow, SLOWER_VASE)
    assert verdict.success, verdict.failures()
    assert check(verdict, "speed").after < check(verdict, "speed").before
    assert not observe1(slow, {**SLOWER_VASE, "direction": "faster"}).success
    barely = rescaled_speed(PATH, 0.95, bump(PATH, -0.25, 0.1))
    assert not observe1(barely, SLOWER_VASE).success
    elsewhere = rescaled_speed(PATH, 0.5, bump(PATH, 0.35, 0.05))  # slowed near the ball instead
    assert not observe1(elsewhere, SLOWER_VASE).success


def test_speed_factor_is_checked_exactly() -> None:
    constraint = {**SLOWER_VASE, "factor": 0.5}
    # every waypoint of the nearest 20 cm is judged: the change reaches over them (a bump 40 cm wide)
    exact = rescaled_speed(PATH, 0.5, bump(PATH, -0.25, 0.4))
    assert observe1(exact, constraint).success
    weak = rescaled_speed(PATH, 0.7, bump(PATH, -0.25, 0.4))
    verdict = observe1(weak, constraint)
    assert check(verdict, "speed").passed and not check(verdict, "factor").passed


def test_global_speed_factor() -> None:
    constraint = {"type": "speed", "direction": "faster", "factor": 2.0}
    assert observe1(rescaled_speed(PATH, 2.0, np.ones(len(PATH))), constraint).success
    assert not observe1(rescaled_speed(PATH, 1.5, np.ones(len(PATH))), constraint).success
    # a global change must reach the whole path, not a part of it
    assert not observe1(rescaled_speed(PATH, 2.0, bump(PATH, 0.0, 0.2)), constraint).success


def test_within_leaves_the_speed_alone_farther_away() -> None:
    constraint = {**SLOWER_VASE, "factor": 0.5, "within": 0.15}
    local = PATH.copy()
    d = SCENE.signed_distances(PATH[:, :3])[:, SCENE.index("vase")]
    local[d <= 0.16, 3] *= 0.5
    assert observe1(local, constraint).success
    everywhere = rescaled_speed(PATH, 0.5, np.ones(len(PATH)))
    verdict = observe1(everywhere, constraint)
    assert not check(verdict, "within").passed and check(verdict, "factor").passed


def test_an_empty_zone_fails_with_the_nearest_approach() -> None:
    """Issue #19: a speed change within a range the path never enters is not met by doing nothing (nor by
    changing the speed where the path comes closest): it fails and says how near the path comes."""
    constraint = {**SLOWER_VASE, "factor": 0.5, "within": 0.1}  # the path passes 0.11 m from the vase
    slowed = rescaled_speed(PATH, 0.5, bump(PATH, -0.25, 0.05))
    for candidate in (PATH, slowed):
        verdict = observe1(candidate, constraint)
        assert not verdict.success
        speed = check(verdict, "speed")
        assert not speed.passed and not check(verdict, "factor").passed
        assert "no waypoint within 0.1 m" in speed.detail and "nearest approach is 0.11" in speed.detail
    inside = observe1(slowed, {**constraint, "within": 0.12})  # a range the path enters
    assert check(inside, "speed").passed, inside.failures()


def test_within_ignores_the_zone_of_another_speed_constraint() -> None:
    constraints = [
        {**SLOWER_VASE, "within": 0.15},
        {"type": "speed", "direction": "faster", "target": "ball", "within": 0.1},
    ]
    d = SCENE.signed_distances(PATH[:, :3])
    modified = PATH.copy()
    modified[d[:, SCENE.index("vase")] <= 0.15, 3] *= 0.6
    modified[d[:, SCENE.index("ball")] <= 0.1, 3] *= 1.5
    verdict = observe(PATH, modified, SCENE, constraints)
    assert verdict.success, verdict.failures()


# -- above / below ----------------------------------------------------------------------------------
ABOVE_TABLE = {"type": "above", "target": "table"}


def test_above_accepts_a_path_over_the_table_and_rejects_one_through_it() -> None:
    verdict = observe1(closer_to_bowl(), ABOVE_TABLE)
    assert check(verdict, "above").passed
    assert check(verdict, "above").before == pytest.approx(0.95 - 0.74)
    through = displaced(PATH, [0.0, 0.0, -0.23], bump(PATH, -0.3, 0.05))
    verdict = observe1(through, ABOVE_TABLE)
    assert not check(verdict, "above").passed and check(verdict, "above").after < 0.0


def test_above_clearance_is_exact() -> None:
    low = displaced(PATH, [0.0, 0.0, -0.19], bump(PATH, -0.3, 0.08))  # 2 cm over the table top
    assert check(observe1(low, {**ABOVE_TABLE, "clearance": 0.02}), "above").passed
    assert not check(observe1(low, {**ABOVE_TABLE, "clearance": 0.05}), "above").passed


def test_above_needs_the_path_over_the_footprint() -> None:
    off_table = PATH.copy()
    off_table[:, 0] += 2.0  # beside the table, well above its height
    verdict = observe(off_table, off_table, SCENE, [ABOVE_TABLE])
    assert not check(verdict, "above").passed
    assert "no waypoint" in check(verdict, "above").detail


def test_below_the_shelf() -> None:
    verdict = observe1(PATH, {"type": "below", "target": "shelf", "clearance": 0.1})
    assert check(verdict, "below").passed and check(verdict, "below").after == pytest.approx(1.24 - 0.95)
    up = displaced(PATH, [0.0, 0.0, 0.25], bump(PATH, 0.0, 0.1))
    assert not check(observe1(up, {"type": "below", "target": "shelf", "clearance": 0.1}), "below").passed


# -- nothing changed that was not asked -------------------------------------------------------------
def test_speed_only_command_must_not_move_the_path() -> None:
    moved = rescaled_speed(closer_to_bowl(0.03), 0.5, bump(PATH, -0.25, 0.1))
    verdict = observe1(moved, SLOWER_VASE)
    assert check(verdict, "speed").passed
    assert not sanity(verdict, "positions_unchanged").passed and not verdict.success


def test_geometric_only_command_must_not_change_speeds() -> None:
    faster = rescaled_speed(closer_to_bowl(), 1.3, np.ones(len(PATH)))
    verdict = observe1(faster, CLOSER)
    assert check(verdict, "distance").passed
    assert not sanity(verdict, "speeds_unchanged").passed and not verdict.success


def test_mixed_command_may_change_both() -> None:
    both = rescaled_speed(closer_to_bowl(), 0.5, bump(PATH, BOWL_X, 0.1))
    verdict = observe(
        PATH, both, SCENE, [CLOSER, {"type": "speed", "direction": "slower", "target": "red bowl"}]
    )
    assert verdict.success, verdict.failures()
    assert {c.kind for c in verdict.sanity} == {"smoothness", "sharp_turns", "kinks", "fixed_start"}


def test_the_start_must_not_move() -> None:
    moved = closer_to_bowl()
    moved[0, :3] += [0.0, 0.02, 0.0]
    verdict = observe1(moved, CLOSER)
    assert not sanity(verdict, "fixed_start").passed and not verdict.success
    eased = closer_to_bowl()  # a start moved 2 cm, eased in over ten waypoints (no kink of its own)
    eased[:10, 1] += np.linspace(0.02, 0.0, 10)
    assert not observe1(eased, CLOSER).success
    assert observe(PATH, eased, SCENE, [CLOSER], ObserverConfig(fixed_start=False)).success


def test_a_jagged_path_fails_smoothness() -> None:
    rng = np.random.default_rng(7)
    jagged = closer_to_bowl()
    jagged[1:, :3] += rng.normal(scale=0.004, size=(len(PATH) - 1, 3))
    verdict = observe1(jagged, CLOSER)
    assert check(verdict, "distance").passed
    assert not sanity(verdict, "smoothness").passed


# -- safety ------------------------------------------------------------------------------------------
def test_penetrating_path_is_rejected() -> None:
    into_bowl = displaced(PATH, [0.0, 0.25, -0.17], bump(PATH, BOWL_X, 0.1))
    verdict = observe1(into_bowl, CLOSER)
    assert check(verdict, "distance").passed
    assert not verdict.safety.passed and verdict.safety.penetrating_waypoints > 0
    assert verdict.safety.nearest_object == "red bowl"
    assert not verdict.success


# -- the verdict as a whole -------------------------------------------------------------------------
def test_success_needs_every_constraint() -> None:
    constraints = [CLOSER, ABOVE_TABLE, {"type": "cartesian", "direction": "up", "amount": 0.1}]
    verdict = observe(PATH, closer_to_bowl(), SCENE, constraints)
    assert verdict.failed_constraints == (2,)
    assert verdict.constraint_passed(0) and verdict.constraint_passed(1) and not verdict.constraint_passed(2)
    assert not verdict.success
    assert len(verdict.failures()) == len([c for c in verdict.checks if not c.passed])


def test_to_dict_matches_the_contract_and_is_strict_json() -> None:
    verdict = observe(PATH, closer_to_bowl(), SCENE, [CLOSER, ABOVE_TABLE])
    out = json.loads(json.dumps(verdict.to_dict(), allow_nan=False))
    assert set(out) == {"checks", "safety", "sanity", "success"}
    for record in out["checks"]:
        assert {"constraint", "passed", "measure", "before", "after", "threshold"} <= set(record)
        assert isinstance(record["measure"], str) and isinstance(record["passed"], bool)
    assert [r["constraint"] for r in out["checks"]] == [0, 1]
    assert {"min_clearance", "penetrating_waypoints"} <= set(out["safety"])
    empty = observe(PATH, PATH, Scene(), [])
    assert json.loads(json.dumps(empty.to_dict(), allow_nan=False))["safety"]["min_clearance"] is None


def test_accepts_records_and_trajectory_objects() -> None:
    records = parse_constraints([CLOSER], SCENE.names)
    a = observe(Trajectory(PATH), Trajectory(closer_to_bowl()), SCENE, records)
    b = observe(PATH, closer_to_bowl(), SCENE, [CLOSER])
    assert a.to_dict() == b.to_dict()


def test_bad_input_raises_one_clear_error() -> None:
    with pytest.raises(ValidationError, match="waypoints"):
        observe(PATH, PATH[:50], SCENE, [CLOSER])
    with pytest.raises(UnknownObjectError, match="piano"):
        observe(PATH, PATH, SCENE, [{**CLOSER, "target": "piano"}])
    with pytest.raises(ConstraintError):
        observe(PATH, PATH, SCENE, [{"type": "spiral"}])
    with pytest.raises(ValidationError, match="NaN"):
        observe(PATH, np.where(np.arange(4) == 1, np.nan, PATH), SCENE, [CLOSER])
    with pytest.raises(ValidationError, match="margin_m"):
        ObserverConfig(margin_m=-1.0)
    with pytest.raises(ValidationError, match="nearest_waypoints"):
        ObserverConfig(nearest_waypoints=0)


def test_every_constraint_type_has_a_check() -> None:
    from gelato.constraints import CONSTRAINT_TYPES

    assert set(CHECKS) == set(CONSTRAINT_TYPES)
    assert {kind.changes for kind in CHECKS.values()} == {"positions", "speeds"}


def _rigidly_moved(scene: Scene, R: np.ndarray, t: np.ndarray) -> Scene:
    from gelato.geometry import quaternion_xyzw_from_matrix

    objects = []
    for obj in scene.objects:
        pose = obj.primitive.pose
        new = Pose(
            position=R @ pose.position + t,
            quaternion_xyzw=quaternion_xyzw_from_matrix(R @ pose.R_world_local),
        )
        objects.append(SceneObject(obj.name, obj.primitive.with_pose(new), obj.attributes))
    axes = Axes(right=R @ scene.axes.right, front=R @ scene.axes.front, up=R @ scene.axes.up)
    return Scene(tuple(objects), axes)


@pytest.mark.parametrize("seed", [3, 4])
def test_verdict_does_not_depend_on_the_frame(seed: int) -> None:
    rng = np.random.default_rng(seed)
    q = rng.normal(size=4)
    from gelato.geometry import matrix_from_quaternion_xyzw

    R, t = matrix_from_quaternion_xyzw(q / np.linalg.norm(q)), rng.uniform(-1, 1, 3)
    moved = _rigidly_moved(SCENE, R, t)

    def move(path: np.ndarray) -> np.ndarray:
        return np.column_stack([path[:, :3] @ R.T + t, path[:, 3]])

    constraints = [
        CLOSER,
        ABOVE_TABLE,
        {"type": "cartesian", "direction": "down", "target": "red bowl"},
        {"type": "speed", "direction": "slower", "target": "vase", "within": 0.2},
    ]
    modified = rescaled_speed(closer_to_bowl(), 0.6, bump(PATH, -0.25, 0.1))
    a = observe(PATH, modified, SCENE, constraints)
    b = observe(move(PATH), move(modified), moved, constraints)
    for x, y in zip(a.checks + a.sanity, b.checks + b.sanity, strict=True):
        assert (x.kind, x.passed) == (y.kind, y.passed)
        if x.kind == "cartesian":  # positions along a direction shift with the origin; the change does not
            x, y = (
                replace(x, before=0.0, after=x.after - x.before),
                replace(y, before=0.0, after=y.after - y.before),
            )
        np.testing.assert_allclose(
            [x.before, x.after, x.threshold], [y.before, y.after, y.threshold], atol=1e-9
        )
    assert a.safety.min_clearance == pytest.approx(b.safety.min_clearance, abs=1e-9)


def test_config_is_frozen_and_replaceable() -> None:
    cfg = ObserverConfig()
    with pytest.raises(AttributeError):
        cfg.margin_m = 0.5  # type: ignore[misc]
    assert replace(cfg, margin_m=0.02).margin_m == 0.02


def test_observer_object_gives_the_same_verdicts_as_observe() -> None:
    constraints = [
        CLOSER,
        ABOVE_TABLE,
        {"type": "speed", "direction": "slower", "target": "vase", "within": 0.1},
    ]
    observer = Observer(PATH, SCENE, constraints)
    for modified in (PATH, closer_to_bowl(), rescaled_speed(closer_to_bowl(), 0.5, bump(PATH, -0.25, 0.1))):
        assert observer(modified).to_dict() == observe(PATH, modified, SCENE, constraints).to_dict()
    with pytest.raises(ValidationError, match="waypoints"):
        observer.observe(PATH[:10])


def test_a_single_kinked_waypoint_fails_smoothness_but_a_sharp_smooth_detour_passes() -> None:
    kinked = closer_to_bowl()
    kinked[70, :3] += [0.0, 0.02, 0.0]
    # at 1 cm spacing the smoothness check measures the course (2 cm runs averaged): the kink is
    # caught by `kinks`, the change's bend between waypoints
    verdict = observe1(kinked, CLOSER)
    assert not sanity(verdict, "kinks").passed and not verdict.success
    detour = displaced(PATH, [0.0, 0.2, 0.0], bump(PATH, BOWL_X, 0.05 * np.sqrt(2.0)))  # sigma 5 cm
    assert sanity(observe1(detour, CLOSER), "smoothness").passed


def _resampled(path: np.ndarray, factor: int, jitter_m: float, seed: int = 0) -> np.ndarray:
    """``path`` with ``factor`` times as many segments (linear between its waypoints), every waypoint but
    the first moved by Gaussian noise of ``jitter_m`` per axis: the same course, sampled as a recording."""
    t = np.linspace(0.0, len(path) - 1.0, (len(path) - 1) * factor + 1)
    out = np.column_stack([np.interp(t, np.arange(len(path)), path[:, j]) for j in range(4)])
    out[1:, :3] += np.random.default_rng(seed).normal(0.0, jitter_m, (len(out) - 1, 3))
    return out


def test_distance_and_speed_verdicts_are_per_length() -> None:
    """Issue #20: "closer to the bowl" and "slower near the vase" read the same numbers on a path sampled
    every 4 cm (the paper's spacing) and on the same path resampled 4x denser, with and without 1 mm of
    jitter: the checks average over the nearest 20 cm of the path, not over a number of waypoints.

    The old rule (the 5 nearest waypoints: 20 cm at 4 cm, 5 cm at 1 cm) read, coarse -> 4x dense with
    jitter, a distance before of 0.2315 -> 0.2272 m (4.3 mm apart), after 0.1358 -> 0.1099 m (26 mm) and a
    speed ratio of 0.626 -> 0.514 (18 %): the dense path's five nearest sit at the bend's tip and the
    slow-down's peak, the coarse path's reach 8 cm either side of them.
    """
    coarse = straight_path(26)  # every 4 cm

    def modified(path: np.ndarray) -> np.ndarray:  # the same change, as a function of x
        bent = displaced(path, np.array([0.0, 0.8, -0.6]) * 0.12, bump(path, BOWL_X))
        return rescaled_speed(bent, 0.5, bump(path, -0.25, 0.1))

    def numbers(path: np.ndarray, cfg: ObserverConfig) -> tuple[float, float, float, bool, bool]:
        verdict = observe(path, modified(path), SCENE, [CLOSER, SLOWER_VASE], cfg)
        d, v = check(verdict, "distance", 0), check(verdict, "speed", 1)
        return d.before, d.after, v.after / v.before, d.passed, v.passed

    dense = (_resampled(coarse, 4, 0.0), _resampled(coarse, 4, 0.001))
    new = ObserverConfig()
    old = ObserverConfig(nearest_length_m=1e-9, nearest_waypoints=5)  # exactly the five nearest
    ref = numbers(coarse, new)
    assert ref[3] and ref[4]  # both checks pass on the coarse path
    for path in dense:
        got = numbers(path, new)
        assert got[0] == pytest.approx(ref[0], abs=0.002)  # before, within 2 mm
        assert got[1] == pytest.approx(ref[1], abs=0.002)  # after, within 2 mm
        assert got[2] == pytest.approx(ref[2], rel=0.03)  # the speed ratio, within 3 %
        assert got[3:] == ref[3:]
        # the five nearest of old: the same path read as another request once it is sampled densely
        was, was_ref = numbers(path, old), numbers(coarse, old)
        assert abs(was[0] - was_ref[0]) > 0.003 and abs(was[1] - was_ref[1]) > 0.02
        assert abs(was[2] - was_ref[2]) > 0.1 * was_ref[2]


def _nearest_d(path: np.ndarray) -> np.ndarray:
    """The distances of the NEAREST waypoints of ``path`` nearest the red bowl (the nearest 20 cm)."""
    return np.sort(SCENE.object("red bowl").primitive.signed_distance(path[:, :3]))[:NEAREST]


@pytest.mark.parametrize("direction", ["closer", "farther"])
def test_a_bound_at_intensity_0_may_give_back_its_room_and_no_more(direction: str) -> None:
    """A held bound ("within d", "at least d": what a session carries) lets the path drift up to the
    bound; at intensity 1 the same target never passes a path that moved the wrong way."""
    drift = [0.0, -0.01, 0.0] if direction == "closer" else [0.0, 0.01, -0.004]  # the wrong way, a little
    moved = displaced(PATH, drift, bump(PATH, BOWL_X))
    d0, d1 = _nearest_d(PATH), _nearest_d(moved)
    if direction == "closer":
        assert d1.mean() > d0.mean() + 1e-3  # it did drift away
        bound = {"max_distance": float(d1.max()) + 0.002}  # the drift stays within it
        too_tight = {"max_distance": float(d0.max())}  # the original's own worst: no room for the drift
    else:
        assert d1.mean() < d0.mean() - 1e-3
        bound = {
            "min_distance": float(SCENE.object("red bowl").primitive.signed_distance(moved[:, :3]).min())
        }
        too_tight = {
            "min_distance": float(SCENE.object("red bowl").primitive.signed_distance(PATH[:, :3]).min())
        }
    base = {"type": "distance", "direction": direction, "target": "red bowl"}
    held = observe1(moved, {**base, **bound, "intensity": 0.0})
    assert check(held, "distance").passed and check(held, "distance").threshold < 0
    assert all(c.passed for c in held.checks)
    asked = observe1(moved, {**base, **bound, "intensity": 1.0})
    assert not check(asked, "distance").passed and check(asked, "distance").threshold >= 0
    kind = "max_distance" if direction == "closer" else "min_distance"
    tight = observe1(moved, {**base, **too_tight, "intensity": 0.0}, metric_tolerance_m=0.0)
    assert not all(c.passed for c in tight.checks), [(c.kind, c.passed) for c in tight.checks]
    assert any(not c.passed for c in tight.checks if c.kind in (kind, "distance"))
