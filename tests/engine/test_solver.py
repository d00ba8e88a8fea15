"""The solve: invariants of Algorithm 1, metric targets, and the safety guarantee."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from gelato.engine import FORCE_TERMS, EngineConfig, build_fields, reshape_once, solve
from gelato.geometry import Capsule, Cuboid, Cylinder, Pose, Sphere
from gelato.scene import Scene, SceneObject, scene_from_dict
from gelato.trajectory import Trajectory

from .conftest import TABLE_TOP_Z, dinner_scene, straight_pass, wavy_pass

CFG = EngineConfig()


def _over_table(traj: Trajectory) -> np.ndarray:
    p = traj.positions
    return (np.abs(p[:, 0]) <= 0.6) & (np.abs(p[:, 1] - 0.2) <= 0.4)


def test_no_constraints_return_the_input_unchanged() -> None:
    traj = wavy_pass()
    result = reshape_once(traj, dinner_scene(), [])
    assert np.array_equal(result.trajectory.waypoints, traj.waypoints)
    assert result.iterations == 0 and result.converged


def test_zero_intensity_changes_nothing() -> None:
    traj = wavy_pass()
    cs = [
        {"type": "distance", "direction": "closer", "target": "bowl", "intensity": 0.0},
        {"type": "speed", "direction": "slower", "intensity": 0.0},
    ]
    assert np.array_equal(reshape_once(traj, dinner_scene(), cs).trajectory.waypoints, traj.waypoints)


CASES = [
    {"type": "distance", "direction": "closer", "target": "bowl", "intensity": 1.5},
    {"type": "distance", "direction": "farther", "target": "vase"},
    {"type": "cartesian", "direction": "right", "amount": 0.1},
    {"type": "speed", "direction": "faster", "target": "bowl"},
    {"type": "above", "target": "table", "clearance": 0.25},
]


@pytest.mark.parametrize("constraint", CASES, ids=lambda c: c["type"] + "-" + c.get("direction", ""))
@pytest.mark.parametrize("goal", ["free", "fixed"])
def test_the_start_never_moves_and_a_fixed_goal_stays(constraint, goal) -> None:
    traj = wavy_pass()
    result = reshape_once(traj, dinner_scene(), [constraint], EngineConfig(goal=goal))
    out = result.trajectory.positions
    np.testing.assert_array_equal(out[0], traj.positions[0])
    if goal == "fixed":
        np.testing.assert_array_equal(out[-1], traj.positions[-1])
    assert len(result.trajectory) == len(traj)


def test_a_free_goal_moves_with_a_global_shift() -> None:
    traj = wavy_pass()
    result = reshape_once(traj, dinner_scene(), [{"type": "cartesian", "direction": "up", "amount": 0.05}])
    assert result.trajectory.positions[-1, 2] - traj.positions[-1, 2] == pytest.approx(0.05, abs=2e-3)


def test_result_is_frozen_and_carries_diagnostics() -> None:
    result = reshape_once(wavy_pass(), dinner_scene(), CASES[:1])
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.iterations = 3  # type: ignore[misc]
    assert tuple(result.force_norms) == FORCE_TERMS
    assert result.force_norms["ext"] > 0.0 and result.converged and 0 < result.iterations <= CFG.iterations
    assert result.initial.waypoints is wavy_pass().waypoints or np.array_equal(result.initial, wavy_pass())
    assert set(result.to_dict()) >= {"trajectory", "iterations", "converged", "force_norms", "safety", "safe"}


def test_solve_starts_from_the_path_it_is_given() -> None:
    """Sequential agents chain solves: F_self and the rest shape refer to the given path."""
    scene = dinner_scene()
    up = build_fields(scene, [{"type": "cartesian", "direction": "up", "amount": 0.05}], CFG)
    first = solve(wavy_pass(), up, CFG)
    second = solve(first.trajectory, up, CFG)
    assert second.initial == first.trajectory
    lift = second.trajectory.positions[40:, 2] - wavy_pass().positions[40:, 2]
    np.testing.assert_allclose(lift, 0.10, atol=3e-3)


def test_speed_factor_is_honoured_over_the_whole_table() -> None:
    traj = straight_pass()
    c = {"type": "speed", "direction": "slower", "target": "table", "factor": 0.5}
    result = reshape_once(traj, dinner_scene(), [c])
    over = _over_table(traj)
    np.testing.assert_allclose(result.trajectory.speeds_mps[over], 0.5 * traj.speeds_mps[over], rtol=1e-5)
    np.testing.assert_array_equal(result.trajectory.positions, traj.positions)  # speed only


def test_global_speed_change_scales_every_waypoint() -> None:
    traj = wavy_pass()
    result = reshape_once(traj, dinner_scene(), [{"type": "speed", "direction": "faster", "factor": 1.5}])
    np.testing.assert_allclose(result.trajectory.speeds_mps, 1.5 * traj.speeds_mps, rtol=1e-5)


def test_within_limits_the_speed_change_to_that_distance() -> None:
    traj = straight_pass(height=0.95)
    c = {"type": "speed", "direction": "slower", "target": "bowl", "factor": 0.5, "within": 0.2}
    scene = dinner_scene()
    result = reshape_once(traj, scene, [c])
    d = scene.signed_distances(traj.positions)[:, scene.index("bowl")]
    ratio = result.trajectory.speeds_mps / traj.speeds_mps
    np.testing.assert_allclose(ratio[d <= 0.2], 0.5, rtol=1e-5)
    np.testing.assert_allclose(ratio[d >= 0.2 * (1 + CFG.blend_fraction)], 1.0, rtol=1e-9)


def test_cartesian_amount_is_honoured_in_metres_along_the_scene_axes() -> None:
    traj = wavy_pass()
    result = reshape_once(traj, dinner_scene(), [{"type": "cartesian", "direction": "left", "amount": 0.12}])
    shift = result.trajectory.positions - traj.positions
    beyond_ramp = traj.arc_length() > CFG.cartesian_ramp_fraction * traj.length_m + 0.05
    np.testing.assert_allclose(shift[beyond_ramp, 0], -0.12, atol=2e-3)
    np.testing.assert_allclose(shift[beyond_ramp, 1:], 0.0, atol=2e-3)


def test_localised_cartesian_moves_only_near_the_target() -> None:
    traj = straight_pass()
    scene = dinner_scene()
    c = {"type": "cartesian", "direction": "up", "target": "vase", "amount": 0.1}
    result = reshape_once(traj, scene, [c])
    d = scene.signed_distances(traj.positions)[:, scene.index("vase")]
    dz = result.trajectory.positions[:, 2] - traj.positions[:, 2]
    assert dz[np.argmin(d)] == pytest.approx(0.1, abs=0.01)
    assert np.abs(dz[d > 0.8]).max() < 2e-3


def test_closer_with_max_distance_gets_within_it_without_touching() -> None:
    traj = straight_pass(height=1.0)
    scene = dinner_scene()
    c = {"type": "distance", "direction": "closer", "target": "bowl", "max_distance": 0.08}
    result = reshape_once(traj, scene, [c])
    d = scene.signed_distances(result.trajectory.positions)[:, scene.index("bowl")]
    assert np.sort(d)[:5].mean() <= 0.08 and d.min() >= CFG.margin_m and result.safe


def test_farther_with_min_distance_keeps_at_least_that() -> None:
    traj = straight_pass(height=0.9)
    scene = dinner_scene()
    c = {"type": "distance", "direction": "farther", "target": "vase", "min_distance": 0.2}
    result = reshape_once(traj, scene, [c])
    before = scene.signed_distances(traj.positions)[:, scene.index("vase")]
    after = scene.signed_distances(result.trajectory.positions)[:, scene.index("vase")]
    assert before.min() < 0.1 and after.min() >= 0.2


@pytest.mark.parametrize("clearance", [0.1, 0.3])
def test_above_keeps_the_clearance_over_the_footprint(clearance) -> None:
    traj = straight_pass(height=0.9)
    result = reshape_once(
        traj, dinner_scene(), [{"type": "above", "target": "table", "clearance": clearance}]
    )
    z = result.trajectory.positions[:, 2]
    over = _over_table(result.trajectory)
    assert over.sum() > 20 and z[over].min() >= TABLE_TOP_Z + clearance


def test_below_keeps_the_clearance_under_a_shelf() -> None:
    shelf = SceneObject("shelf", Cuboid.from_center_size([0.0, 0.2, 1.1], [0.6, 0.4, 0.02]))
    traj = straight_pass(height=1.0)
    result = reshape_once(traj, Scene((shelf,)), [{"type": "below", "target": "shelf", "clearance": 0.2}])
    p = result.trajectory.positions
    under = np.abs(p[:, 0]) <= 0.3
    assert p[under, 2].max() <= 1.09 - 0.2


def _random_scene(rng: np.random.Generator) -> Scene:
    objects = []
    for k in range(6):
        centre = rng.uniform([-0.8, -0.15, 0.8], [0.8, 0.35, 1.05])
        kind = k % 4
        q = rng.normal(size=4)
        pose = Pose(position=centre, quaternion_xyzw=q / np.linalg.norm(q))
        prim = [
            Sphere(radius=rng.uniform(0.03, 0.1), pose=pose),
            Cuboid(size=tuple(rng.uniform(0.05, 0.25, 3)), pose=pose),
            Cylinder(radius=rng.uniform(0.03, 0.08), height=rng.uniform(0.05, 0.3), pose=pose),
            Capsule(radius=rng.uniform(0.03, 0.06), height=rng.uniform(0.05, 0.2), pose=pose),
        ][kind]
        objects.append(SceneObject(f"o{k}", prim))
    return Scene(tuple(objects))


@pytest.mark.parametrize("seed", range(6))
def test_the_returned_path_never_comes_closer_than_the_margin(seed) -> None:
    """Strong pulls towards random objects, straight through others: the result keeps the margin
    at every waypoint and along every segment (checked independently, on a 10x finer resampling)."""
    rng = np.random.default_rng(seed)
    scene = _random_scene(rng)
    traj = wavy_pass(60)
    cs = [
        {
            "type": "distance",
            "direction": "closer",
            "target": scene.names[k],
            "intensity": 1.5,
            "max_distance": 0.0,
        }
        for k in rng.choice(len(scene), 2, replace=False)
    ]
    assert scene.signed_distances(traj.positions[:1]).min() >= CFG.margin_m  # but its start is clear
    result = reshape_once(traj, scene, cs)
    fine = result.trajectory.resample(10 * len(traj)).positions
    clearance = scene.signed_distances(np.vstack([fine, result.trajectory.positions])).min()
    assert result.safe
    assert clearance >= CFG.margin_m - 1e-6
    assert result.min_clearance >= CFG.margin_m - 1e-9 and result.penetrating_waypoints == 0


def test_a_start_inside_an_object_is_reported_unsafe() -> None:
    traj = wavy_pass()
    start = traj.positions[0]
    blocker = SceneObject("blocker", Sphere(radius=0.05, pose=Pose(position=start)))
    scene = Scene((*dinner_scene().objects, blocker))
    result = reshape_once(traj, scene, [{"type": "speed", "direction": "slower"}])
    assert not result.safe and result.penetrating_waypoints >= 1


def test_an_input_grazing_an_object_is_repaired() -> None:
    box = SceneObject(
        "box", Cuboid.from_center_size([0.0, 0.32, 0.95], [0.3, 0.28, 0.3])
    )  # 2 cm into the path
    traj = straight_pass(height=0.95)
    assert Scene((box,)).signed_distances(traj.positions).min() < -0.01
    result = reshape_once(traj, Scene((box,)), [{"type": "speed", "direction": "slower"}])
    assert result.safe and result.min_clearance >= CFG.margin_m - 1e-9
    fine = result.trajectory.resample(2000).positions
    assert Scene((box,)).signed_distances(fine).min() >= CFG.margin_m - 1e-6


def test_an_input_straight_through_an_object_is_reported_not_hidden() -> None:
    """Projection cannot route a path around a box it crosses end to end: the result must say so."""
    box = SceneObject("box", Cuboid.from_center_size([0.0, 0.2, 0.95], [0.1, 0.3, 0.3]))
    result = reshape_once(
        straight_pass(height=0.95), Scene((box,)), [{"type": "speed", "direction": "slower"}]
    )
    fine = result.trajectory.resample(2000).positions
    really_safe = Scene((box,)).signed_distances(fine).min() >= CFG.margin_m - 1e-6
    assert result.safe == really_safe
    assert result.safe or result.min_clearance < CFG.margin_m


def test_point_based_mode_reports_its_penetrations_against_the_real_primitives() -> None:
    box = SceneObject("box", Cuboid.from_center_size([0.0, 0.2, 0.8], [0.6, 0.6, 0.3]))
    traj = straight_pass(height=1.0)
    c = [{"type": "distance", "direction": "closer", "target": "box", "intensity": 1.5, "max_distance": 0.0}]
    point = reshape_once(traj, Scene((box,)), c, EngineConfig(point_based=True))
    geometric = reshape_once(traj, Scene((box,)), c)
    assert point.penetrating_waypoints > 0 and not point.safe and point.repair_passes == 0
    assert geometric.safe and geometric.penetrating_waypoints == 0


def test_speed_only_commands_leave_positions_even_beside_an_object() -> None:
    # the path runs 2 cm from a box, inside the 3 cm repulsion range: a speed command still moves
    # no waypoint (the contract: speed constraints change speeds only)
    scene = scene_from_dict(
        {
            "objects": [
                {"name": "box", "shape": "cuboid", "position": [0.0, 0.07, 0.9], "size": [0.1, 0.1, 0.1]}
            ]
        }
    )
    s = np.linspace(0.0, 1.0, 40)
    traj = Trajectory(np.column_stack([-0.5 + s, np.zeros(40), np.full(40, 0.9), np.full(40, 0.2)]))
    for c in (
        {"type": "speed", "direction": "slower", "target": "box"},
        {"type": "speed", "direction": "faster", "factor": 1.5},
    ):
        result = reshape_once(traj, scene, [c])
        np.testing.assert_array_equal(result.trajectory.positions, traj.positions)
        assert not np.array_equal(result.trajectory.speeds_mps, traj.speeds_mps)
