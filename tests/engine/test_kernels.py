"""Each force term of the compiled kernel against its formula on hand-computed cases."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.engine import EngineConfig, build_fields
from gelato.engine import kernels as K
from gelato.geometry import Cuboid, Pose, Sphere
from gelato.scene import Scene, SceneObject

from .conftest import TABLE_TOP_Z, table_scene

CFG = EngineConfig()


def _ext(scene: Scene, constraint: dict, points: list[list[float]], cfg: EngineConfig = CFG):
    fields = build_fields(scene, [constraint], cfg)
    p = np.ascontiguousarray(points, dtype=float)
    return K.external_forces(p, p, fields.table(), fields.geometry, cfg.k_self, cfg.k_obstacle)


def test_segment_spring_restores_the_rest_length() -> None:
    p0 = np.array([[0.0, 0, 0], [1.0, 0, 0]])
    p = np.array([[0.0, 0, 0], [1.5, 0, 0]])
    f_wp, _ = K.internal_forces(p, p0, 2.0, 0.0)
    # f_0 = k (|d| - |d0|) d/|d| = 2 * 0.5 * (1, 0, 0); F_0 = f_0, F_1 = -f_0
    np.testing.assert_allclose(f_wp, [[1.0, 0, 0], [-1.0, 0, 0]], atol=1e-15)


def test_curvature_force_pulls_the_middle_back_to_its_rest_curvature() -> None:
    p0 = np.array([[0.0, 0, 0], [1.0, 0, 0], [2.0, 0, 0]])
    p = np.array([[0.0, 0, 0], [1.0, 0.2, 0], [2.0, 0, 0]])
    _, f_ang = K.internal_forces(p, p0, 0.0, 3.0)
    # c = (w2 - w1)/2 - (w1 - w0)/2 = (0, -0.2, 0); F_1 = k_ang (|c| - 0) c/|c|
    np.testing.assert_allclose(f_ang, [[0, 0, 0], [0, -0.6, 0], [0, 0, 0]], atol=1e-15)


def test_internal_forces_vanish_at_rest_and_are_translation_invariant() -> None:
    rng = np.random.default_rng(3)
    p0 = np.cumsum(rng.normal(0.0, 0.02, (30, 3)), axis=0)
    f_wp, f_ang = K.internal_forces(p0, p0, 1.0, 4.0)
    assert not f_wp.any() and not f_ang.any()
    p = p0 + rng.normal(0.0, 0.01, p0.shape)
    shift = rng.uniform(-5.0, 5.0, 3)
    a = K.internal_forces(p, p0, 1.0, 4.0)
    b = K.internal_forces(p + shift, p0, 1.0, 4.0)
    c = K.internal_forces(p, p0 - shift, 1.0, 4.0)
    for x, y, z in zip(a, b, c, strict=True):
        np.testing.assert_allclose(x, y, atol=1e-12)
        np.testing.assert_allclose(x, z, atol=1e-12)


def test_internal_forces_are_rotation_equivariant() -> None:
    rng = np.random.default_rng(4)
    p0 = np.cumsum(rng.normal(0.0, 0.02, (20, 3)), axis=0)
    p = p0 + rng.normal(0.0, 0.01, p0.shape)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    for x, y in zip(
        K.internal_forces(p, p0, 1.0, 4.0), K.internal_forces(p @ q.T, p0, 1.0, 4.0), strict=True
    ):
        np.testing.assert_allclose(x @ q.T, y, atol=1e-12)


def test_falloff_is_one_inside_zero_outside_and_smooth_between() -> None:
    assert K.falloff(0.1, 0.3, 0.15) == 1.0
    assert K.falloff(0.45, 0.3, 0.15) == 0.0
    assert K.falloff(0.375, 0.3, 0.15) == pytest.approx(0.5)
    assert K.falloff(0.31, 0.3, 0.0) == 0.0
    d = np.linspace(0.3, 0.45, 50)
    w = np.array([K.falloff(x, 0.3, 0.15) for x in d])
    assert np.all(np.diff(w) <= 0.0)


SPHERE_SCENE = Scene((SceneObject("ball", Sphere(radius=0.1)),))


def test_closer_pulls_along_minus_the_normal_to_the_standoff() -> None:
    closer = {"type": "distance", "direction": "closer", "target": "ball"}
    g, goal = CFG.distance_gain, CFG.closer_standoff_m
    f, logv = _ext(SPHERE_SCENE, closer, [[0.3, 0, 0], [0.0, 0.0, 0.475], [0.0, 0.6, 0.0]])
    # d = 0.2 inside the range: -g (d - goal) n; d = 0.375: half weight; d = 0.5 beyond range + blend
    np.testing.assert_allclose(f[0], [-g * (0.2 - goal), 0, 0], atol=1e-12)
    np.testing.assert_allclose(f[1], [0, 0, -g * 0.5 * (0.375 - goal)], atol=1e-12)
    np.testing.assert_allclose(f[2], 0.0, atol=0)
    assert not logv.any()


def test_repulsion_acts_only_within_its_short_range() -> None:
    farther = {"type": "distance", "direction": "farther", "target": "ball", "intensity": 1e-9}
    r = CFG.repulsion_range_m
    f, _ = _ext(SPHERE_SCENE, farther, [[0.0, 0.11, 0.0], [0.0, 0.1 + r + 1e-3, 0.0]])
    np.testing.assert_allclose(f[0], [0, CFG.k_obstacle * (r - 0.01), 0], atol=1e-9)
    np.testing.assert_allclose(f[1], 0.0, atol=1e-9)


def test_farther_pushes_out_to_the_edge_of_its_range() -> None:
    farther = {"type": "distance", "direction": "farther", "target": "ball"}
    f, _ = _ext(SPHERE_SCENE, farther, [[0.3, 0, 0], [0.5, 0, 0]])
    np.testing.assert_allclose(f[0], [CFG.distance_gain * (CFG.distance_range_m - 0.2), 0, 0], atol=1e-12)
    np.testing.assert_allclose(f[1], 0.0, atol=0)


def test_speed_field_gives_the_log_factor_over_its_region() -> None:
    slower = {"type": "speed", "direction": "slower", "target": "ball", "factor": 0.5}
    _, logv = _ext(SPHERE_SCENE, slower, [[0.3, 0, 0], [0.0, 0.0, 0.1 + CFG.speed_range_m * 1.6]])
    np.testing.assert_allclose(logv, [np.log(0.5), 0.0], atol=1e-12)


def test_cartesian_force_at_the_initial_path() -> None:
    up = {"type": "cartesian", "direction": "up"}
    x = np.linspace(0.0, 1.0, 21)  # 5 cm apart; the fade-in covers the first 10 cm
    path = np.column_stack([x, np.zeros(21), np.zeros(21)])
    f, _ = _ext(Scene(()), up, path.tolist())
    a = CFG.default_amount_m
    full = CFG.k_self * a + CFG.cartesian_gain * a  # (k_self A s + k_c (A s - 0)) with s = 1
    np.testing.assert_allclose(f[2:], [[0, 0, full]] * 19, atol=1e-12)
    np.testing.assert_allclose(f[:2, 2], [0.0, 0.5 * full], atol=1e-12)  # smoothstep: s = 0, 1/2


def test_above_pushes_up_over_the_footprint_only() -> None:
    above = {"type": "above", "target": "table"}
    c, g = CFG.default_clearance_m, CFG.above_gain
    pts = [[0.0, 0.2, TABLE_TOP_Z + 0.04], [0.3, 0.0, TABLE_TOP_Z + 0.2], [0.8, 0.2, TABLE_TOP_Z + 0.01]]
    f, _ = _ext(table_scene(), above, pts)
    np.testing.assert_allclose(f[0], [0, 0, g * (c + CFG.metric_slack_m - 0.04)], atol=1e-9)
    np.testing.assert_allclose(f[1:], 0.0, atol=0)


def test_vertical_gap_matches_the_analytic_heights() -> None:
    ball = SceneObject("ball", Sphere(radius=0.1, pose=Pose(position=[0.2, 0.0, 0.0])))
    box = SceneObject(
        "box", Cuboid.from_center_size([0, 0, 0], [0.4, 0.2, 0.1], [0, 0, 0.3826834, 0.9238795])
    )
    fields = build_fields(Scene((ball, box)), [], CFG)
    geo = fields.geometry
    hit, gap = K.vertical_gap(geo, 0, 0.0, 0.26, 0.0, 0.5, 0.0, 0.0, 1.0)
    assert hit and gap == pytest.approx(0.5 - np.sqrt(0.01 - 0.0036), abs=1e-4)
    hit, gap = K.vertical_gap(geo, 1, 0.0, 0.01, 0.02, 0.3, 0.0, 0.0, 1.0)
    assert hit and gap == pytest.approx(0.25, abs=1e-4)
    hit, gap = K.vertical_gap(geo, 1, 0.0, 0.01, 0.02, -0.3, 0.0, 0.0, -1.0)  # below, looking up
    assert hit and gap == pytest.approx(0.25, abs=1e-4)
    assert not K.vertical_gap(geo, 0, 0.0, 0.35, 0.0, 0.5, 0.0, 0.0, 1.0)[0]


@pytest.mark.parametrize(
    ("constraints", "options"),
    [
        ([{"type": "distance", "direction": "closer", "target": "bowl", "intensity": 1.5}], {}),
        ([{"type": "distance", "direction": "farther", "target": "vase", "min_distance": 0.2}], {}),
        ([{"type": "speed", "direction": "slower", "target": "table"}], {}),
        ([{"type": "speed", "direction": "faster"}, {"type": "cartesian", "direction": "left"}], {}),
        ([{"type": "cartesian", "direction": "up", "target": "bowl", "amount": 0.1}], {"goal": "fixed"}),
        ([{"type": "above", "target": "table", "clearance": 0.3}], {}),
        ([{"type": "distance", "direction": "closer", "target": "table"}], {"point_based": True}),
        ([{"type": "above", "target": "table", "clearance": 0.3}], {"point_based": True}),
    ],
)
def test_kernel_matches_the_per_waypoint_reference(reference, constraints, options) -> None:
    from dataclasses import replace

    from .conftest import dinner_scene, wavy_pass

    cfg = replace(EngineConfig(tolerance=0.0, iterations=60, repair=False), **options)
    scene, traj = dinner_scene(), wavy_pass(24)
    fields = build_fields(scene, constraints, cfg)
    from gelato.engine import solve

    engine = solve(traj, fields, cfg).trajectory.waypoints
    expected = reference.reference_solve(traj, fields, cfg)
    np.testing.assert_allclose(engine, expected, atol=1e-9, rtol=0)
    assert np.abs(engine - traj.waypoints).max() > 1e-4  # the case does something
