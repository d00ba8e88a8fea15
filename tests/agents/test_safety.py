"""Clearance along waypoints and segments, the inherit rule, and the bending energy."""

from __future__ import annotations

import json

import numpy as np
import pytest

from gelato.agents import ObserverConfig, bending_energy, safety_report
from gelato.agents.safety import sample_segments
from gelato.geometry import Cuboid, Pose
from gelato.scene import Scene, SceneObject

from .observer_scene import bump, dinner_scene, displaced, straight_path

SCENE = dinner_scene()
PATH = straight_path()


def test_clear_path_passes_and_reports_its_nearest_object() -> None:
    s = safety_report(PATH, SCENE)
    assert s.passed and s.penetrating_waypoints == 0 and s.penetrating_segments == 0
    # the ball (r = 0.05 at y = -0.12, same height) is 0.07 m from the line y = 0
    assert s.nearest_object == "ball"
    assert s.min_clearance == pytest.approx(0.07, abs=1e-3)
    assert PATH[s.nearest_waypoint, 0] == pytest.approx(0.35, abs=0.011)


def test_margin_is_configurable() -> None:
    near = PATH.copy()
    near[:, 1] = -0.12 + 0.05 + 0.015  # 1.5 cm from the ball
    assert safety_report(near, SCENE, margin=0.01).passed
    assert not safety_report(near, SCENE, margin=0.02).passed


def test_a_thin_wall_between_two_waypoints_is_found_by_the_segment_samples() -> None:
    wall = SceneObject("wall", Cuboid(size=(0.004, 1.0, 1.0), pose=Pose(position=np.array([0.0, 0.0, 1.0]))))
    scene = Scene((wall,))
    coarse = np.array([[-0.1, 0.0, 1.0, 0.2], [0.1, 0.0, 1.0, 0.2]])
    s = safety_report(coarse, scene)
    assert s.penetrating_waypoints == 0
    assert s.penetrating_segments == 1 and s.min_clearance < 0.0 and not s.passed


def test_inherited_violation_passes_only_if_no_worse() -> None:
    start_on_table = PATH.copy()
    start_on_table[:, 2] = np.linspace(0.745, 0.95, len(PATH))  # starts 5 mm over the table top
    s = safety_report(start_on_table, SCENE, original=start_on_table)
    assert s.passed and s.min_clearance == pytest.approx(0.005, abs=1e-9)
    assert s.original_min_clearance == pytest.approx(0.005, abs=1e-9)
    strict = safety_report(
        start_on_table,
        SCENE,
        original=start_on_table,
        config=ObserverConfig(inherit_original_violations=False),
    )
    assert not strict.passed
    lower = displaced(start_on_table, [0.0, 0.0, -0.003], bump(start_on_table, -0.45, 0.03))
    assert not safety_report(lower, SCENE, original=start_on_table).passed


def test_no_objects_is_safe_and_json_clean() -> None:
    s = safety_report(PATH, Scene())
    assert s.passed and s.min_clearance == float("inf")
    json.dumps(s.to_dict(), allow_nan=False)


@pytest.mark.parametrize("seed", [0, 1])
def test_segment_samples_are_evenly_spaced_on_the_segments(seed: int) -> None:
    rng = np.random.default_rng(seed)
    positions = np.cumsum(rng.uniform(-0.03, 0.03, (20, 3)), axis=0)
    positions[5] = positions[4]  # a zero-length segment
    samples, segment = sample_segments(positions, 0.005)
    assert np.all(np.diff(segment) >= 0)
    a, b = positions[segment], positions[segment + 1]
    # each sample lies on its segment, strictly inside
    frac = np.einsum("ij,ij->i", samples - a, b - a) / np.einsum("ij,ij->i", b - a, b - a)
    assert np.all((frac > 0.0) & (frac < 1.0))
    np.testing.assert_allclose(
        np.linalg.norm(samples - (a + frac[:, None] * (b - a)), axis=1), 0.0, atol=1e-12
    )
    # and with the waypoints, no gap along any segment exceeds the spacing
    for k in range(len(positions) - 1):
        pts = np.vstack([positions[k], samples[segment == k], positions[k + 1]])
        assert np.all(np.linalg.norm(np.diff(pts, axis=0), axis=1) <= 0.005 + 1e-12)


def test_bending_energy_of_lines_and_arcs() -> None:
    assert bending_energy(PATH[:, :3]) == pytest.approx(0.0, abs=1e-9)
    for n in (50, 200):  # a half circle of radius R: integral of 1/R^2 over pi R, minus the end segments
        a = np.linspace(0.0, np.pi, n)
        arc = 0.5 * np.column_stack([np.cos(a), np.sin(a), np.zeros(n)])
        # n - 2 turns of pi / (n - 1) over chords of 2 R sin(pi / (2 (n - 1)))
        theta, chord = np.pi / (n - 1), 2 * 0.5 * np.sin(np.pi / (2 * (n - 1)))
        assert bending_energy(arc) == pytest.approx((n - 2) * theta**2 / chord, rel=1e-9)
        assert bending_energy(arc) == pytest.approx(np.pi / 0.5, rel=0.05)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_bending_energy_is_rigid_invariant_and_scales_inversely(seed: int) -> None:
    rng = np.random.default_rng(seed)
    path = np.cumsum(rng.normal(size=(30, 3)) * 0.02, axis=0)
    q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    e = bending_energy(path)
    assert bending_energy(path @ q.T + rng.normal(size=3)) == pytest.approx(e, rel=1e-9)
    assert bending_energy(2.0 * path) == pytest.approx(e / 2.0, rel=1e-9)
    assert bending_energy(np.repeat(path, 2, axis=0)) == pytest.approx(e, rel=1e-9)  # repeated waypoints
