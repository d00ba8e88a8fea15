"""The independent checker's rules for the edits of issue #21 (``docs/edits.md``, "Semantics").

Each new type gets a correct reshaping made by hand (numpy, no gelato) that the checker accepts, and the
degenerate ones that pass the letter of a weaker rule without doing what the words mean, which it must
reject: a bound met by moving the whole path down a metre, a section that slowed everything, a constant
acceleration done as a constant speed, a stop that cut elsewhere, a one-bump "pattern", ...
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from .independent import Checker, IndependentScene, check, failures, halfspaces

FAR_BOX = {"name": "box", "shape": "cuboid", "position": [3.0, 3.0, 0.0], "size": [0.1, 0.1, 0.1]}
MUG = {"name": "mug", "shape": "cylinder", "position": [0.5, 0.08, 1.0], "radius": 0.03, "height": 0.1}
PLANE = {"name": "toy airplane", "shape": "cuboid", "position": [0.5, 0.0, 0.54], "size": [0.3, 0.28, 0.08]}


def scene(*objects: dict[str, Any], axes: dict[str, Any] | None = None) -> dict[str, Any]:
    data: dict[str, Any] = {"objects": [FAR_BOX, *objects]}
    if axes:
        data["axes"] = axes
    return data


def arc(p: np.ndarray) -> np.ndarray:
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])


def at(poly: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Points at arc lengths ``s`` along the polyline ``poly``."""
    a = arc(poly)
    return np.column_stack([np.interp(s, a, poly[:, k]) for k in range(poly.shape[1])])


def line(n: int = 51, length: float = 1.0, z: float = 1.0, v: Any = None) -> np.ndarray:
    """A straight path along +x from the origin at height ``z``; speeds ``v`` (default 0.05 .. 0.25)."""
    s = np.linspace(0.0, 1.0, n)
    speeds = 0.05 + 0.2 * np.sin(np.pi * s) if v is None else np.broadcast_to(v, (n,))
    return np.column_stack([length * s, np.zeros(n), np.full(n, z), speeds])


def ell(n: int = 61, leg: float = 0.6, v: float = 0.1) -> np.ndarray:
    """An L: +x then +y, a 90 degree corner at the middle waypoint (2 cm spacing by default)."""
    half = (n - 1) // 2
    a = np.column_stack([np.linspace(0.0, leg, half + 1), np.zeros(half + 1)])
    b = np.column_stack([np.full(half, leg), np.linspace(0.0, leg, half + 1)[1:]])
    xy = np.vstack([a, b])
    return np.column_stack([xy, np.ones(len(xy)), np.full(len(xy), v)])


def judge(data: dict[str, Any], original: np.ndarray, modified: np.ndarray, constraints: list) -> list:
    return failures(check(data, original, modified, constraints))


def rules(bad: list) -> set[str]:
    return {f.rule for f in bad}


def assert_passes(
    data: dict[str, Any], original: np.ndarray, modified: np.ndarray, constraints: list
) -> None:
    bad = judge(data, original, modified, constraints)
    assert not bad, "\n".join(map(str, bad))


def assert_fails(
    data: dict[str, Any], original: np.ndarray, modified: np.ndarray, constraints: list, *words: str
) -> None:
    bad = judge(data, original, modified, constraints)
    assert bad, "the degenerate reshaping passed every rule"
    for word in words:
        assert any(word in f.rule for f in bad), f"no failed rule with {word!r}: {rules(bad)}"


def resample(poly: np.ndarray, speed_at: Any, n: int) -> np.ndarray:
    """``n`` waypoints equally spaced along the polyline ``poly`` (3 columns), speeds ``speed_at(s)``."""
    s = np.linspace(0.0, arc(poly)[-1], n)
    return np.column_stack([at(poly, s), speed_at(s)])


# -- extend -----------------------------------------------------------------------------------------
def extended(original: np.ndarray, u: np.ndarray, amount: float, v_goal: float | None = None) -> np.ndarray:
    """The original and then ``amount`` along ``u``, resampled along the arc length with a waypoint at
    the old goal (so that a reversal keeps its tip), the extension at the goal's speed."""
    p, v = original[:, :3], original[:, 3]
    a0 = arc(p)
    n = len(original)
    k = max(2, min(n - 1, round((n - 1) * a0[-1] / (a0[-1] + amount)) + 1))  # waypoints up to the goal
    s = np.concatenate([np.linspace(0.0, a0[-1], k), a0[-1] + np.linspace(0.0, amount, n - k + 1)[1:]])
    poly = np.vstack([p, p[-1] + amount * u])
    speed = np.where(s <= a0[-1], np.interp(s, a0, v), v[-1] if v_goal is None else v_goal)
    return np.column_stack([at(poly, s), speed])


@pytest.mark.parametrize(
    ("direction", "u"),
    [("front", (0.0, 1.0, 0.0)), (None, (1.0, 0.0, 0.0)), ("left", (-1.0, 0.0, 0.0)), ("up", (0, 0, 1.0))],
)
def test_extend_done_by_hand_passes(direction: str | None, u: tuple[float, float, float]) -> None:
    original = line()
    c = [{"type": "extend", "direction": direction, "amount": 0.15}]
    assert_passes(scene(), original, extended(original, np.array(u, dtype=float), 0.15), c)


def test_extend_without_amount_goes_ten_centimetres() -> None:
    original = line()
    c = [{"type": "extend", "direction": None, "amount": None}]
    assert_passes(scene(), original, extended(original, np.array([1.0, 0, 0]), 0.1), c)
    assert_fails(scene(), original, extended(original, np.array([1.0, 0, 0]), 0.3), c, "goal")


def test_extend_degenerate_reshapings_fail() -> None:
    original = line()
    c = [{"type": "extend", "direction": "front", "amount": 0.15}]
    # nothing done
    assert_fails(scene(), original, original, c, "goal")
    # the whole path shifted by the amount: the goal is right, the original is not followed
    shifted = original.copy()
    shifted[:, 1] += 0.15
    assert_fails(scene(), original, shifted, c, "followed")
    # the goal moved (an endpoint edit bending the end towards it): not the original, then straight on
    bent = original.copy()
    bent[:, 1] += 0.15 * np.linspace(0.0, 1.0, len(bent)) ** 2
    assert_fails(scene(), original, bent, c, "followed")
    # the extension reached by a detour
    detour = extended(original, np.array([0.0, 1.0, 0.0]), 0.15)
    tail = np.flatnonzero(detour[:, 1] > 1e-6)
    detour[tail[:-1], 0] += 0.05
    assert_fails(scene(), original, detour, c, "straight extension")
    # the extension run at another speed
    slow = extended(original, np.array([0.0, 1.0, 0.0]), 0.15)
    slow[tail, 3] = 0.01
    assert_fails(scene(), original, slow, c, "extension")


def test_extend_goal_at_rest_continues_at_the_mean_speed() -> None:
    original = line()
    original[-1, 3] = 0.0
    c = [{"type": "extend", "direction": "front", "amount": 0.1}]
    good = extended(original, np.array([0.0, 1.0, 0.0]), 0.1, v_goal=float(original[:, 3].mean()))
    assert_passes(scene(), original, good, c)
    assert_fails(scene(), original, extended(original, np.array([0.0, 1.0, 0.0]), 0.1), c, "extension")


# -- stop -------------------------------------------------------------------------------------------
def stopped(original: np.ndarray, x_cut: float) -> np.ndarray:
    p, v = original[:, :3], original[:, 3]
    a0 = arc(p)
    keep = p[:, 0] < x_cut
    poly = np.vstack([p[keep], [x_cut, 0.0, 1.0]])
    return resample(poly, lambda s: np.interp(s, a0, v), len(original))


# the path y = 0, z = 1 comes within 10 cm of the mug's surface (radius 3 cm, 8 cm aside) at
# x = 0.5 - sqrt(0.13^2 - 0.08^2), within 5 cm at x = 0.5 - sqrt(0.08^2 - 0.08^2) (never closer: 5 cm)
CUT_10CM = 0.5 - math.sqrt(0.13**2 - 0.08**2)


def test_stop_done_by_hand_passes() -> None:
    original = line()
    c = [{"type": "stop", "target": "mug", "within": None}]
    assert_passes(scene(MUG), original, stopped(original, CUT_10CM), c)
    c = [{"type": "stop", "target": "mug", "within": 0.06}]
    assert_passes(scene(MUG), original, stopped(original, 0.5 - math.sqrt(0.09**2 - 0.08**2)), c)


def test_stop_degenerate_reshapings_fail() -> None:
    original = line()
    c = [{"type": "stop", "target": "mug", "within": 0.1}]
    assert_fails(scene(MUG), original, original, c, "goal")  # not stopped at all
    assert_fails(scene(MUG), original, stopped(original, 0.5), c, "goal")  # at the closest approach
    assert_fails(scene(MUG), original, stopped(original, 0.3), c, "goal")  # too early
    # the right goal, reached by leaving the original (straight at it from a third of the way)
    shortcut = stopped(original, CUT_10CM)
    shortcut[10:, 1] -= 0.03 * np.sin(np.linspace(0.0, np.pi, len(shortcut) - 10))
    assert_fails(scene(MUG), original, shortcut, c, "nothing but the original")
    # N not kept: the waypoints beyond the cut dropped
    cut = original[original[:, 0] < CUT_10CM]
    assert_fails(scene(MUG), original, cut, c, "same number")


def test_a_stop_without_a_distance_on_a_path_never_that_near_is_at_its_closest_approach() -> None:
    """docs/edits.md: no distance said, no waypoint within 0.1 m: the stop is where the path first comes
    within its nearest waypoint's distance + 1 mm (the mug 20 cm aside: 17 cm from its surface at x = 0.5)."""
    far_mug = {**MUG, "position": [0.5, 0.2, 1.0]}
    original = line()
    c = [{"type": "stop", "target": "mug", "within": None}]
    cut = 0.5 - math.sqrt((0.171 + 0.03) ** 2 - 0.2**2)  # where the distance falls to 0.17 + 1 mm
    assert_passes(scene(far_mug), original, stopped(original, cut), c)
    assert_fails(scene(far_mug), original, original, c, "goal")  # not stopped
    assert_fails(scene(far_mug), original, stopped(original, 0.3), c, "goal")  # too early


def test_stop_never_near_fails() -> None:
    original = line()
    c = [{"type": "stop", "target": "mug", "within": 0.02}]  # the path stays 5 cm away
    assert_fails(scene(MUG), original, original, c, "comes near")


# -- section ----------------------------------------------------------------------------------------
def test_section_done_by_hand_passes() -> None:
    original = line()  # closest approach to the mug at x = 0.5, waypoint 25
    after = original.copy()
    after[26:, 3] = 0.1
    assert_passes(
        scene(MUG), original, after, [{"type": "section", "event": "after", "target": "mug", "speed": 0.1}]
    )
    until = original.copy()
    until[:25, 3] *= 0.5
    c = [{"type": "section", "event": "until", "target": "mug", "direction": "slower", "factor": None}]
    assert_passes(scene(MUG), original, until, c)
    c = [{"type": "section", "event": "until", "target": "mug", "direction": None, "factor": 0.7}]
    until = original.copy()
    until[:25, 3] *= 0.7
    assert_passes(scene(MUG), original, until, c)


def test_section_degenerate_reshapings_fail() -> None:
    original = line()
    c = [{"type": "section", "event": "until", "target": "mug", "direction": "slower"}]
    everything = original.copy()
    everything[:, 3] *= 0.5  # "move slowly until you have passed the mug" slowed the whole path
    assert_fails(scene(MUG), original, everything, c, "other speeds stay")
    wrong_side = original.copy()
    wrong_side[26:, 3] *= 0.5
    assert_fails(scene(MUG), original, wrong_side, c, "section")
    mild = original.copy()
    mild[:25, 3] *= 0.9  # slower, but not the default half
    assert_fails(scene(MUG), original, mild, c, "section")
    c = [{"type": "section", "event": "after", "target": "mug", "speed": 0.1}]
    off = original.copy()
    off[26:, 3] = 0.13
    assert_fails(scene(MUG), original, off, c, "the speed on the section")
    moved = original.copy()
    moved[26:, 3] = 0.1
    moved[30:40, 2] += 0.02  # a speed edit that also moved the path
    assert_fails(scene(MUG), original, moved, c, "positions unchanged")


# -- not_over ---------------------------------------------------------------------------------------
def smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def around_plane(original: np.ndarray) -> np.ndarray:
    """The least lateral detour by hand: over the footprint widened by 1 cm (x in [0.34, 0.66], |y| <= 0.15)
    the path runs at y = 0.16, blended in over 10 cm on each side."""
    x = original[:, 0]
    w = np.minimum(smoothstep((x - 0.23) / 0.1), smoothstep((0.77 - x) / 0.1))
    out = original.copy()
    out[:, 1] += 0.16 * w
    return out


def test_not_over_done_by_hand_passes() -> None:
    original = line(n=101, z=0.7)
    c = [{"type": "not_over", "target": "toy airplane"}]
    assert_passes(scene(PLANE), original, around_plane(original), c)
    beside = line(n=101, z=0.7)
    beside[:, 1] = 0.3  # never over it: nothing to change
    assert_passes(scene(PLANE), beside, beside, c)


def test_not_over_degenerate_reshapings_fail() -> None:
    original = line(n=101, z=0.7)
    c = [{"type": "not_over", "target": "toy airplane"}]
    assert_fails(scene(PLANE), original, original, c, "nothing over the footprint")
    lifted = original.copy()
    lifted[:, 2] += 0.3 * np.sin(np.pi * original[:, 0])  # higher is still over it
    assert_fails(scene(PLANE), original, lifted, c, "nothing over the footprint")
    away = original.copy()
    away[1:, 1] += 1.0 * smoothstep(original[1:, 0] / 0.1)  # a metre to the side, the start kept
    assert_fails(scene(PLANE), original, away, c, "lateral move", "far from the footprint")
    grazing = around_plane(original)
    grazing[:, 1] *= 0.15 / 0.16 * 0.95  # a few mm short of the margin
    assert_fails(scene(PLANE), original, grazing, c, "nothing over the footprint")
    beside = line(n=101, z=0.7)
    beside[:, 1] = 0.3
    pushed = beside.copy()
    pushed[1:, 1] += 0.05  # not over it in the first place: any change is too much
    assert_fails(scene(PLANE), beside, pushed, c, "nothing changes")


# -- bound ------------------------------------------------------------------------------------------
def hump(n: int = 51, top: float = 1.05) -> np.ndarray:
    p = line(n)
    p[:, 2] = 0.9 + (top - 0.9) * np.sin(np.pi * p[:, 0])
    return p


def test_bound_done_by_hand_passes() -> None:
    original = hump()
    clipped = original.copy()
    clipped[:, 2] = np.minimum(clipped[:, 2], 0.96)
    assert_passes(scene(), original, clipped, [{"type": "bound", "direction": "up", "limit": 0.96}])
    assert_passes(scene(), original, clipped, [{"type": "bound", "axis": "z", "max": 0.96}])
    floor = original.copy()
    floor[:, 2] = np.maximum(floor[:, 2], 1.0)
    floor[0, 2] = original[0, 2]
    # "never below 1 m" with the start at 0.9: the fixed start breaks it, nothing can pass
    assert_fails(scene(), original, floor, [{"type": "bound", "direction": "down", "limit": 1.0}], "inside")
    quadrant = line()
    quadrant[:, 0] += 0.1
    quadrant[:, 1] = 0.1 - 0.2 * np.sin(np.pi * np.linspace(0.0, 1.0, len(quadrant)))
    c = [{"type": "bound", "axis": "x", "min": 0.0}, {"type": "bound", "axis": "y", "min": 0.0}]
    inside = quadrant.copy()
    inside[:, 1] = np.maximum(inside[:, 1], 0.0)
    assert_passes(scene(), quadrant, inside, c)


def test_bound_degenerate_reshapings_fail() -> None:
    original = hump()
    c = [{"type": "bound", "direction": "up", "limit": 0.96}]
    assert_fails(scene(), original, original, c, "inside")
    down = original.copy()
    down[1:, 2] -= 1.0 * smoothstep(original[1:, 0] / 0.1)  # "never higher than 96 cm": a metre down
    assert_fails(scene(), original, down, c, "least change")
    low = original.copy()
    low[:, 2] = np.minimum(low[:, 2], 0.93)  # lower than it needs
    assert_fails(scene(), original, low, c, "least change")


def test_bound_direction_words_are_scene_coordinates() -> None:
    desk = IndependentScene(scene(axes={"right": [0, -1, 0], "front": [1, 0, 0], "up": [0, 0, 1]}))
    ((n, c),) = halfspaces({"type": "bound", "direction": "front", "limit": 0.6}, desk)
    assert np.allclose(n, [1, 0, 0]) and c == pytest.approx(0.6)  # x <= 0.6
    ((n, c),) = halfspaces({"type": "bound", "direction": "right", "limit": 0.3}, desk)
    assert np.allclose(n, [0, -1, 0]) and c == pytest.approx(-0.3)  # right is -y: y >= 0.3
    ((n, c),) = halfspaces({"type": "bound", "direction": "down", "limit": 0.8}, desk)
    assert np.allclose(n, [0, 0, -1]) and c == pytest.approx(-0.8)  # z >= 0.8


# -- turn_speed -------------------------------------------------------------------------------------
def test_turn_speed_done_by_hand_passes() -> None:
    original = ell()  # corner at waypoint 30, 2 cm spacing: the zone is waypoints 28-32
    slow = original.copy()
    slow[28:33, 3] *= 0.5
    slow[[26, 27, 33, 34], 3] *= 0.75  # a transition is free beyond the zone
    assert_passes(scene(), original, slow, [{"type": "turn_speed", "direction": "slower", "factor": 0.5}])
    assert_passes(scene(), original, slow, [{"type": "turn_speed", "direction": "slower", "angle_deg": 60.0}])


def test_turn_speed_degenerate_reshapings_fail() -> None:
    original = ell()
    c = [{"type": "turn_speed", "direction": "slower", "angle_deg": None, "factor": None}]
    everything = original.copy()
    everything[:, 3] *= 0.5
    assert_fails(scene(), original, everything, c, "other speeds stay")
    elsewhere = original.copy()
    elsewhere[5:15, 3] *= 0.5
    assert_fails(scene(), original, elsewhere, c, "mean speed ratio")
    straight = line()
    slowed = straight.copy()
    slowed[20:30, 3] *= 0.5
    assert_fails(scene(), straight, slowed, c, "a turn over")  # no turn: no zone, named
    bad = failures(check(scene(), straight, slowed, c))
    assert "sharpest" in next(f for f in bad if "a turn over" in f.rule).detail
    c = [{"type": "turn_speed", "direction": "slower", "angle_deg": 120.0}]
    assert_fails(scene(), original, original, c, "a turn over")  # the corner is 90 degrees


# -- smooth_corners ---------------------------------------------------------------------------------
def filleted(original: np.ndarray, radius: float = 0.1) -> np.ndarray:
    leg = original[-1, 1]
    k = np.linspace(0.0, 0.5 * np.pi, 30)
    arc_xy = np.column_stack([leg - radius + radius * np.sin(k), radius - radius * np.cos(k)])
    poly = np.vstack([[0.0, 0.0], arc_xy, [leg, leg]])
    poly = np.column_stack([poly, np.ones(len(poly))])
    return resample(poly, lambda s: np.full(len(s), original[0, 3]), len(original))


def test_smooth_corners_done_by_hand_passes() -> None:
    original = ell()
    assert_passes(scene(), original, filleted(original), [{"type": "smooth_corners", "angle_deg": None}])
    line_path = line(v=0.1)  # no corner: nothing to do
    assert_passes(scene(), line_path, line_path, [{"type": "smooth_corners"}])


def test_smooth_corners_degenerate_reshapings_fail() -> None:
    original = ell()
    c = [{"type": "smooth_corners"}]
    assert_fails(scene(), original, original, c, "no turn over")
    chord = original.copy()
    s = np.linspace(0.0, 1.0, len(chord))
    chord[:, 0], chord[:, 1] = 0.6 * s, 0.6 * s  # straight from start to goal: far from the path
    assert_fails(scene(), original, chord, c, "within 10 cm")
    bevel = original.copy()
    bevel[30, :2] = [0.57, 0.03]  # one corner cut into two 45 degree ones
    assert_fails(scene(), original, bevel, c, "no turn over")
    loose = filleted(original)
    loose[-1, 0] += 0.02
    assert_fails(scene(), original, loose, c, "ends kept")


# -- climb ------------------------------------------------------------------------------------------
def hill(v: float = 0.2) -> np.ndarray:
    """x in 2 cm steps; rises 10 cm over x 0.2-0.5 (waypoints 10-25), flat, falls over 0.7-1.0 (35-50)."""
    p = line(v=v)
    x = p[:, 0]
    p[:, 2] = 1.0 + 0.1 * np.clip((x - 0.2) / 0.3, 0.0, 1.0) - 0.1 * np.clip((x - 0.7) / 0.3, 0.0, 1.0)
    return p


def test_climb_done_by_hand_passes() -> None:
    original = hill()
    both = original.copy()
    both[10:26, 3] += 0.1
    both[35:51, 3] -= 0.1
    c = [
        {"type": "climb", "slope": "rising", "direction": "faster", "delta": 0.1},
        {"type": "climb", "slope": "falling", "direction": "slower", "delta": 0.1},
    ]
    assert_passes(scene(), original, both, c)
    double = original.copy()
    double[10:26, 3] *= 2.0
    assert_passes(
        scene(),
        original,
        double,
        [{"type": "climb", "slope": "rising", "direction": "faster", "factor": 2.0}],
    )
    assert_passes(scene(), original, double, [{"type": "climb", "slope": "rising", "direction": "faster"}])


def test_climb_degenerate_reshapings_fail() -> None:
    original = hill()
    c = [
        {"type": "climb", "slope": "rising", "direction": "faster", "delta": 0.1},
        {"type": "climb", "slope": "falling", "direction": "slower", "delta": 0.1},
    ]
    everything = original.copy()
    everything[:, 3] -= 0.1  # "faster upwards, slower downwards" slowed every waypoint
    assert_fails(scene(), original, everything, c, "delta")
    one = [{"type": "climb", "slope": "rising", "direction": "faster", "delta": 0.1}]
    all_up = original.copy()
    all_up[:, 3] += 0.1
    assert_fails(scene(), original, all_up, one, "other speeds stay")
    flat = line(v=0.2)
    sped = flat.copy()
    sped[10:20, 3] += 0.1
    assert_fails(scene(), flat, sped, one, "rises more than")


# -- profile: trapezoidal, constant acceleration ----------------------------------------------------
def trapezoid(s: np.ndarray, cruise: float) -> np.ndarray:
    start = 0.2 * cruise
    ramp_up = start + (cruise - start) * s / 0.2
    ramp_down = cruise - (cruise - start) * (s - 0.8) / 0.2
    return np.where(s <= 0.2, ramp_up, np.where(s >= 0.8, ramp_down, cruise))


def test_trapezoidal_done_by_hand_passes() -> None:
    original = line()
    s = original[:, 0] / original[-1, 0]
    good = original.copy()
    good[:, 3] = trapezoid(s, 0.2)
    assert_passes(scene(), original, good, [{"type": "profile", "kind": "trapezoidal", "speed": 0.2}])
    assert_passes(scene(), original, good, [{"type": "profile", "kind": "trapezoidal", "speed": None}])


def test_trapezoidal_degenerate_reshapings_fail() -> None:
    original = line()
    s = original[:, 0]
    c = [{"type": "profile", "kind": "trapezoidal", "speed": None}]
    constant = original.copy()
    constant[:, 3] = 0.2
    assert_fails(scene(), original, constant, c, "a fifth")
    triangle = original.copy()
    triangle[:, 3] = 0.04 + 0.32 * np.minimum(s, 1.0 - s)  # no cruise
    assert_fails(scene(), original, triangle, c, "cruise")
    bumpy = original.copy()
    bumpy[:, 3] = trapezoid(s, 0.2)
    bumpy[5, 3] = 0.03  # the ramp goes back down
    assert_fails(scene(), original, bumpy, c, "monotone")
    fast = original.copy()
    fast[:, 3] = trapezoid(s, 0.3)
    assert_fails(
        scene(), original, fast, [{"type": "profile", "kind": "trapezoidal", "speed": 0.2}], "cruise"
    )


def accelerated(original: np.ndarray, v0: float, a: float) -> np.ndarray:
    """Constant acceleration ``a`` in time from ``v0``: ``v^2 = v0^2 + 2 a s`` along the arc length."""
    out = original.copy()
    out[:, 3] = np.sqrt(np.maximum(v0**2 + 2.0 * a * arc(original[:, :3]), 0.0))
    return out


def test_constant_acceleration_done_by_hand_passes() -> None:
    original = line()
    good = accelerated(original, 0.05, 0.3)
    c = [{"type": "profile", "kind": "constant_acceleration", "direction": None, "acceleration": 0.3}]
    assert_passes(scene(), original, good, c)
    assert_passes(scene(), original, good, [{"type": "profile", "kind": "constant_acceleration"}])
    slowing = accelerated(original, 0.6, -0.15)
    c = [{"type": "profile", "kind": "constant_acceleration", "direction": "slower", "acceleration": 0.15}]
    assert_passes(scene(), original, slowing, c)


def test_constant_acceleration_degenerate_reshapings_fail() -> None:
    original = line()
    c = [{"type": "profile", "kind": "constant_acceleration", "direction": None, "acceleration": None}]
    constant = original.copy()
    constant[:, 3] = 0.2  # "keep a constant acceleration" became a constant speed
    assert_fails(scene(), original, constant, c, "not a constant speed")
    given = [{"type": "profile", "kind": "constant_acceleration", "direction": "faster", "acceleration": 0.3}]
    assert_fails(scene(), original, constant, given, "the acceleration")
    assert_fails(scene(), original, accelerated(original, 0.05, 0.6), given, "the acceleration")
    slower = [{"type": "profile", "kind": "constant_acceleration", "direction": "slower"}]
    assert_fails(scene(), original, accelerated(original, 0.05, 0.3), slower, "slope")
    jerky = original.copy()
    jerky[:, 3] = np.where(original[:, 0] < 0.5, 0.05, 0.4)  # a step, not a straight line in time
    assert_fails(scene(), original, jerky, c, "straight line")


# -- pattern ----------------------------------------------------------------------------------------
def waved(
    original: np.ndarray, amplitude: float, periods: float, kind: str = "sine", axis: int = 1
) -> np.ndarray:
    s = arc(original[:, :3]) / arc(original[:, :3])[-1]
    phase = periods * s
    wave = (
        np.sin(2 * np.pi * phase)
        if kind == "sine"
        else 4.0 * np.abs(phase + 0.25 - np.floor(phase + 0.75)) - 1.0
    )
    blend = np.minimum(smoothstep(s / 0.1), smoothstep((1.0 - s) / 0.1))
    out = original.copy()
    out[:, axis] += amplitude * wave * blend
    return out


@pytest.mark.parametrize("kind", ["sine", "zigzag"])
def test_pattern_done_by_hand_passes(kind: str) -> None:
    original = line(n=101)
    c = [{"type": "pattern", "kind": kind, "amplitude": 0.02, "periods": 3}]
    assert_passes(scene(), original, waved(original, 0.02, 3, kind), c)
    defaults = [{"type": "pattern", "kind": kind, "amplitude": None, "periods": None}]
    assert_passes(scene(), original, waved(original, 0.02, 5, kind), defaults)  # 1 m: one per 20 cm


def test_pattern_degenerate_reshapings_fail() -> None:
    original = line(n=101)
    c = [{"type": "pattern", "kind": "zigzag", "amplitude": 0.02, "periods": 3}]
    bump = original.copy()
    bump[:, 1] += 0.02 * np.sin(np.pi * original[:, 0])  # one bump: never changes sides
    assert_fails(scene(), original, bump, c, "changes sides")
    assert_fails(scene(), original, waved(original, 0.02, 1), c, "changes sides")  # too few periods
    assert_fails(scene(), original, waved(original, 0.04, 3), c, "beyond the amplitude")
    assert_fails(scene(), original, waved(original, 0.01, 3), c, "amplitude reached")
    assert_fails(scene(), original, waved(original, 0.02, 3, axis=2), c, "changes sides")  # up and down
    loose = waved(original, 0.02, 3)
    loose[:, 1] += 0.02 * original[:, 0] ** 4  # the goal not blended back in
    assert_fails(scene(), original, loose, c, "ends")


def test_pattern_default_periods_are_the_length_over_20_cm() -> None:
    """1.3 m of path: 6.5 periods by default (not rounded), 12 sign changes; 5.5 periods are too few."""
    original = line(n=131, length=1.3)
    c = [{"type": "pattern", "kind": "sine", "amplitude": None, "periods": None}]
    assert_passes(scene(), original, waved(original, 0.02, 6.5), c)
    assert_fails(scene(), original, waved(original, 0.02, 5.5), c, "changes sides")


# -- a resampling edit beside a speed edit ------------------------------------------------------------
def test_stop_and_section_are_judged_on_the_cut_path() -> None:
    original = line()
    kettle = {
        "name": "kettle",
        "shape": "cylinder",
        "position": [0.8, 0.08, 1.0],
        "radius": 0.03,
        "height": 0.1,
    }
    c = [
        {"type": "section", "event": "after", "target": "mug", "speed": 0.1},
        {"type": "stop", "target": "kettle", "within": None},
    ]
    cut = stopped(original, 0.8 - math.sqrt(0.13**2 - 0.08**2))
    good = cut.copy()
    good[int(np.argmin(np.abs(cut[:, 0] - 0.5))) + 1 :, 3] = 0.1
    assert_passes(scene(MUG, kettle), original, good, c)
    assert_fails(scene(MUG, kettle), original, cut, c, "the speed on the section")
    checker = Checker(IndependentScene(scene(MUG, kettle)), original, good, c)
    assert np.allclose(checker.o[:, :3], good[:, :3], atol=1e-9)  # the reference: the cut original


def test_two_not_over_judge_the_least_change_together() -> None:
    """With two targets, the detour around one is not a far waypoint's move for the other."""
    original = line(n=121, length=1.2, z=0.7)
    train = {"name": "toy train", "shape": "cuboid", "position": [0.95, 0.0, 0.53], "size": [0.1, 0.08, 0.06]}
    c = [{"type": "not_over", "target": "toy airplane"}, {"type": "not_over", "target": "toy train"}]
    both = around_plane(original)
    x = original[:, 0]
    both[:, 1] -= 0.065 * np.minimum(smoothstep((x - 0.8) / 0.08), smoothstep((1.1 - x) / 0.05))
    assert_passes(scene(PLANE, train), original, both, c)
    assert_fails(scene(PLANE, train), original, around_plane(original), c, "nothing over the footprint")


def test_pattern_beside_a_shift_is_judged_on_its_own_wave() -> None:
    """ "Go up 5 cm, zigzagging": the shift moves the goal; the wave is the offset across the motion."""
    original = line(n=101)
    c = [
        {"type": "cartesian", "direction": "up", "amount": 0.05},
        {"type": "pattern", "kind": "zigzag", "amplitude": 0.01, "periods": 3},
    ]
    up = waved(original, 0.01, 3, "zigzag")
    up[1:, 2] += 0.05 * smoothstep(original[1:, 0] / 0.1)
    assert_passes(scene(), original, up, c)
    flat = original.copy()
    flat[1:, 2] += 0.05 * smoothstep(original[1:, 0] / 0.1)
    assert_fails(scene(), original, flat, c, "changes sides")


def test_extend_default_scales_with_intensity() -> None:
    """docs/edits.md: without an amount an extension is 0.1 m x the intensity ("a little further": 0.7)."""
    original = line()
    c = [{"type": "extend", "direction": None, "amount": None, "intensity": 0.7}]
    assert_passes(scene(), original, extended(original, np.array([1.0, 0, 0]), 0.07), c)
    assert_fails(scene(), original, extended(original, np.array([1.0, 0, 0]), 0.1), c, "goal")


def test_a_shift_along_the_path_beside_an_extension_is_matched_by_arc_fraction() -> None:
    """A shift with a component along the path has no foot on the path it left: with "5 cm to the left"
    beside an extension of a diagonal path, the result that is the extended original moved by 5 cm (the
    goal where the extension puts it) passes — the reference is the extended path at the original's arc
    fractions — and the extended path that was not moved fails the amount."""
    s = np.linspace(0.0, 1.0, 51)
    diag = np.column_stack([0.6 * s, 0.5 * s, np.full(51, 1.0), 0.05 + 0.2 * np.sin(np.pi * s)])
    u = np.array([0.6, 0.5, 0.0]) / np.hypot(0.6, 0.5)
    c = [
        {"type": "cartesian", "direction": "left", "amount": 0.05},
        {"type": "extend", "direction": None, "amount": 0.1},
    ]
    reference = extended(diag, u, 0.1)
    along = arc(reference[:, :3])
    # the start is fixed and the extension places the goal: the shift ramps in and out over 10 cm
    ramp = np.clip(along / 0.1, 0.0, 1.0) * np.clip((along[-1] - along) / 0.1, 0.0, 1.0)
    moved = reference.copy()
    moved[:, 0] -= 0.05 * ramp
    assert_passes(scene(), diag, moved, c)
    assert_fails(scene(), diag, reference, c, "amount")
