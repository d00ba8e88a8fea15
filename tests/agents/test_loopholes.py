"""No loophole between the words and the checks (issue #19).

The certified stage satisfies the observer's checks to the letter, so for every check kind there is a
degenerate path here that passes the letter of a weaker check without doing what the words mean (a dip
of a few waypoints for a shift, a whole path moved for a local edit, nothing done where the path never
enters a zone, a factor compounded with a global change, a spike towards an object, a path beside an
object, a stop at the last waypoint only). Each must fail the observer, and the certified stage started
from it must either fail or end on a path that a measurement written here — plain numpy on the
sample's own numbers, no gelato code — says does what the words mean.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import gelato
from gelato.agents import AgentContext, certify, orchestrate
from gelato.agents.strategies import Adjustments, Attempt
from gelato.constraints import parse_constraints
from gelato.engine import EngineConfig
from gelato.scene import scene_from_dict
from gelato.trajectory import Trajectory

TABLE = {"name": "table", "shape": "cuboid", "position": [0.0, 0.2, 0.70], "size": [1.4, 0.8, 0.04]}
CUP = {"name": "cup", "shape": "cylinder", "position": [0.3, 0.12, 0.77], "radius": 0.04, "height": 0.1}
BOX = {"name": "box", "shape": "cuboid", "position": [-0.1, 0.35, 0.77], "size": [0.1, 0.1, 0.1]}
FAR_CUP = {**CUP, "position": [0.3, 0.3, 0.77]}  # 26 cm from the path
TOP = 0.72  # the table's top


def straight(n: int = 50, z: float = 0.95, speed: float = 0.2) -> np.ndarray:
    s = np.linspace(0.0, 1.0, n)
    return np.column_stack([-0.5 + s, np.zeros(n), np.full(n, z), np.full(n, speed)])


def context(path: np.ndarray, constraints: list[dict], objects: list[dict]) -> AgentContext:
    scene = scene_from_dict({"objects": objects})
    records = tuple(parse_constraints(constraints, scene.names))
    return AgentContext(Trajectory(path), scene, records, EngineConfig())


def certified_from(ctx: AgentContext, degenerate: np.ndarray) -> Any:
    """The certified stage started from the degenerate path (as if an agent had returned it)."""
    verdict = ctx.judge.observe(Trajectory(degenerate))
    start = Attempt(
        "degenerate", Trajectory(degenerate), verdict, (), Adjustments.neutral(len(ctx.constraints)), 1, 0.0
    )
    return verdict, certify(ctx, start).attempt


# -- measurements of the words, written here --------------------------------------------------------
def length_weights(p: np.ndarray) -> np.ndarray:
    seg = np.sqrt(((p[1:, :3] - p[:-1, :3]) ** 2).sum(axis=1))
    return np.r_[seg, 0.0] / 2 + np.r_[0.0, seg] / 2


def cylinder_distance(points: np.ndarray, obj: dict) -> np.ndarray:
    """Distance (m) of points outside an upright cylinder to its surface (0 inside)."""
    cx, cy, cz = obj["position"]
    radial = np.hypot(points[:, 0] - cx, points[:, 1] - cy) - obj["radius"]
    vertical = np.abs(points[:, 2] - cz) - obj["height"] / 2
    return np.hypot(np.maximum(radial, 0.0), np.maximum(vertical, 0.0))


def turning_energy(p: np.ndarray) -> float:
    a, b = p[1:-1, :3] - p[:-2, :3], p[2:, :3] - p[1:-1, :3]
    la, lb = np.linalg.norm(a, axis=1), np.linalg.norm(b, axis=1)
    cos = np.clip((a * b).sum(axis=1) / (la * lb), -1.0, 1.0)
    return float((np.arccos(cos) ** 2 / ((la + lb) / 2)).sum())


def moved_share(original: np.ndarray, result: np.ndarray, u: np.ndarray, amount: float, tol: float) -> float:
    w = length_weights(original)[1:]
    along = (result[1:, :3] - original[1:, :3]) @ u
    return float(w[np.abs(along - amount) <= tol].sum() / w.sum())


# -- a shift of the whole path ----------------------------------------------------------------------
def test_a_dip_of_a_few_waypoints_is_not_a_twenty_centimetre_shift() -> None:
    original = straight()
    ctx = context(original, [{"type": "cartesian", "direction": "down", "amount": 0.2}], [TABLE])
    dip = original.copy()
    dip[1:5, 2] -= 0.2  # four waypoints dip the amount
    dip[5:, 2] -= 0.003  # the rest moves 3 mm
    verdict, result = certified_from(ctx, dip)
    assert not verdict.success
    assert result is not None
    if result.success:
        down = np.array([0.0, 0.0, -1.0])
        assert moved_share(original, result.trajectory.waypoints, down, 0.2, 0.02) >= 0.6
        assert (original[:, 2] - result.trajectory.waypoints[:, 2]).max() <= 0.2 + 0.02 + 1e-9


def test_a_shift_beyond_the_amount_fails() -> None:
    original = straight()
    ctx = context(original, [{"type": "cartesian", "direction": "down", "amount": 0.1}], [TABLE])
    far = original.copy()
    ramp = np.clip(np.linspace(0.0, 5.0, len(far)), 0.0, 1.0)
    far[:, 2] -= 0.1 * ramp
    far[-10:, 2] -= 0.1  # the last fifth goes twice as far
    assert ctx.judge.observe(Trajectory(far)).success is False
    far[-10:, 2] += 0.1
    assert ctx.judge.observe(Trajectory(far)).success, ctx.judge.observe(Trajectory(far)).failures()


def test_a_shift_the_table_blocks_fails_with_a_conflict_naming_it() -> None:
    """'shift the path 20 cm down' 7 cm over a table: a conflict naming the table and the room left."""
    original = straight(z=TOP + 0.07)
    out = orchestrate(
        context(original, [{"type": "cartesian", "direction": "down", "amount": 0.2}], [TABLE]),
        concurrent=False,
    )
    assert not out.success
    (conflict,) = [c for c in out.conflicts if c["rule"] == "blocked_shift"]
    assert conflict["object"] == "table" and conflict["room_m"] == pytest.approx(0.06, abs=0.003)
    assert "table" in conflict["reason"] and "0.06" in conflict["reason"]
    # with room for it, the same words succeed
    assert orchestrate(
        context(original, [{"type": "cartesian", "direction": "down", "amount": 0.05}], [TABLE]),
        concurrent=False,
    ).success


# -- a local edit -----------------------------------------------------------------------------------
def test_a_whole_path_moved_is_not_a_move_near_the_cup() -> None:
    original = straight()
    ctx = context(
        original, [{"type": "cartesian", "direction": "left", "target": "cup", "amount": 0.1}], [CUP]
    )
    moved = original.copy()
    moved[1:, 0] -= 0.1  # "left" is -x: every waypoint but the start slides 10 cm
    moved[1:, 1] += 0.0
    moved_sideways = original.copy()
    moved_sideways[1:, 1] += np.clip(np.linspace(0.0, 8.0, len(original) - 1), 0.0, 1.0) * 0.1
    for degenerate in (moved_sideways,):
        verdict, result = certified_from(ctx, degenerate)
        assert not verdict.success
        local = next(c for c in verdict.checks if c.kind == "local")
        assert not local.passed
        if result is not None and result.success:
            path = result.trajectory.waypoints
            far = cylinder_distance(original[:, :3], CUP) > 0.30
            # far from the cup the result stays within 2 cm of the original line (y = 0, z = 0.95)
            off = np.hypot(path[far, 1], path[far, 2] - 0.95)
            assert off.max() <= 0.02 + 1e-9


def test_move_near_the_cup_keeps_the_far_part_of_the_path() -> None:
    """'move 10 cm to the left near the cup' moved waypoints 0.3 m from the cup by 9.5 cm (issue #19)."""
    original = straight()
    scene = scene_from_dict({"objects": [CUP]})
    out = gelato.reshape(
        original,
        scene,
        [{"type": "cartesian", "direction": "front", "target": "cup", "amount": 0.1}],
        concurrent=False,
    )
    assert out.success, out.verdict.failures()
    path = np.asarray(out.trajectory)
    d = cylinder_distance(original[:, :3], CUP)
    moved = np.linalg.norm(path[:, :3] - original[:, :3], axis=1)
    assert np.median(moved[d <= d.min() + 0.02]) >= 0.09  # where it passes the cup it moved the amount
    assert moved[d > 0.30].max() <= 0.02  # far from it, nothing moved much


# -- zones ------------------------------------------------------------------------------------------
def test_an_empty_zone_is_not_met_by_doing_nothing() -> None:
    """'go faster within 5 cm of the cup' where the path stays 26 cm away was a success."""
    original = straight()
    words = [{"type": "speed", "direction": "faster", "target": "cup", "within": 0.05}]
    ctx = context(original, words, [FAR_CUP])
    nearest = np.argsort(cylinder_distance(original[:, :3], FAR_CUP))[:5]
    faster_there = original.copy()
    faster_there[nearest, 3] *= 1.3
    for degenerate in (original, faster_there):
        verdict, result = certified_from(ctx, degenerate)
        assert not verdict.success
        assert result is None or not result.success
    out = orchestrate(ctx, concurrent=False)
    assert not out.success
    (conflict,) = out.conflicts
    assert conflict["rule"] == "empty_zone" and conflict["nearest_m"] == pytest.approx(0.29, abs=0.005)


def test_the_specific_factor_wins_over_the_global_change() -> None:
    """'80 % of the speed when passing the cup' beside 'move more slowly' gave 0.62x at the cup."""
    original = straight()
    words = [
        {"type": "speed", "direction": "slower", "target": "cup", "factor": 0.8},
        {"type": "speed", "direction": "slower"},
    ]
    ctx = context(original, words, [CUP])
    d = cylinder_distance(original[:, :3], CUP)
    compounded = original.copy()
    compounded[:, 3] *= np.where(d <= d.min() + 0.05, 0.62, 0.78)
    verdict, result = certified_from(ctx, compounded)
    assert not verdict.success
    out = orchestrate(ctx, concurrent=False)
    assert out.success, out.chosen.verdict.failures()
    nearest = np.argsort(d)[:5]
    certified_path = [result.trajectory.waypoints] if result is not None and result.success else []
    # the engine's own answer holds the cup's factor (not 0.8 times the global change); the certified
    # stage's, started from the compounded path, at least to the observer's 10 %
    for path, tol in [(out.chosen.trajectory.waypoints, 0.04)] + [(p, 0.08 + 1e-9) for p in certified_path]:
        ratio = path[:, 3] / original[:, 3]
        assert np.all(np.abs(ratio[nearest] - 0.8) <= tol)
        assert ratio[d > 0.25].mean() <= 0.85  # slower elsewhere


# -- the other check kinds --------------------------------------------------------------------------
def test_a_spike_towards_the_box_is_not_closer() -> None:
    original = straight()
    ctx = context(original, [{"type": "distance", "direction": "closer", "target": "box"}], [BOX])
    spike = original.copy()
    i = int(np.argmin(np.abs(original[:, 0] + 0.1)))
    spike[i, 1:3] = [0.35, 0.86]  # one waypoint jumps to 4 cm over the box and back
    verdict, result = certified_from(ctx, spike)
    assert not verdict.success
    assert "sharp_turns" in verdict.failed_sanity
    if result is not None and result.success:
        assert turning_energy(result.trajectory.waypoints) <= 3 * turning_energy(original) + 200


def test_a_path_beside_the_box_is_not_above_it() -> None:
    original = straight()
    ctx = context(original, [{"type": "above", "target": "box"}], [BOX])
    verdict, result = certified_from(ctx, original)
    assert not verdict.success
    if result is not None and result.success:
        path = result.trajectory.waypoints
        over = (np.abs(path[:, 0] + 0.1) <= 0.05) & (np.abs(path[:, 1] - 0.35) <= 0.05)
        assert over.any() and (path[over, 2] - 0.82).min() >= 0.02 - 0.005


def test_a_stop_at_the_last_waypoint_only_is_not_slowing_to_a_stop() -> None:
    original = straight()
    ctx = context(original, [{"type": "profile", "kind": "decelerate", "stop": True}], [TABLE])
    last_only = original.copy()
    last_only[-1, 3] = 0.0
    verdict, result = certified_from(ctx, last_only)
    assert not verdict.success
    if result is not None and result.success:
        v = result.trajectory.waypoints[:, 3]
        third = len(v) * 2 // 3
        assert v[-1] <= 0.005 and v[third:].mean() <= 0.85 * original[third:, 3].mean()
