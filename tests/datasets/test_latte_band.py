"""The elastic-band ground truth: the compiled kernel against a plain numpy transcription of its formulas."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.datasets import latte_band as band
from gelato.datasets.latte_trajectory import LatteShapeConfig, initial_trajectory


def _reference(rows, kind, obj, sw, radius, direction, c: band.BandConstants):
    """Vectorised numpy Euler steps of the module docstring's formulas (slow, obviously correct)."""
    p0 = rows[:, :3].copy()
    p = p0.copy()
    rest = np.linalg.norm(np.diff(p0, axis=0), axis=1)
    bend0 = np.zeros_like(p0)
    bend0[1:-1] = 0.5 * (p0[2:] + p0[:-2]) - p0[1:-1]
    step = band.mean_spacing(rows)
    for _ in range(c.steps):
        force = -c.k_self * (p - p0)
        e = np.diff(p, axis=0)
        length = np.linalg.norm(e, axis=1)
        spring = (-c.k_wp * (length - rest) / length)[:, None] * e
        force[1:] += spring
        force[:-1] -= spring
        bend = np.zeros_like(p)
        bend[1:-1] = 0.5 * (p[2:] + p[:-2]) - p[1:-1]
        force[1:-1] += c.k_ang * (bend[1:-1] - bend0[1:-1])
        if kind == band.FORCE_DISTANCE:
            u = p - obj
            d = np.linalg.norm(u, axis=1)
            inside = (d > c.r_min) & (d < radius)
            force[inside] += c.k_dist * sw * u[inside] / d[inside, None]
        elif kind == band.FORCE_CARTESIAN:
            force += c.k_cart * direction
        p[1:] += step * force[1:]
    out = rows.copy()
    out[:, :3] = p
    return out


@pytest.fixture(scope="module")
def trajectories():
    return [initial_trajectory(np.random.default_rng([3, i]), LatteShapeConfig()) for i in range(4)]


@pytest.mark.parametrize("kind", [band.FORCE_DISTANCE, band.FORCE_CARTESIAN])
def test_kernel_matches_numpy_reference(trajectories, kind):
    c = band.BandConstants(steps=60)
    rng = np.random.default_rng(11)
    for rows in trajectories:
        obj = rows[rng.integers(5, 35), :3] + rng.normal(0.0, 0.05, 3)
        direction = np.array([0.0, -1.0, 0.0])
        got = band.relax_band(
            rows, kind, obj=obj, sign=-1.0, weight=1.5, radius=0.5, direction=direction, constants=c
        )
        want = _reference(rows, kind, obj, -1.5, 0.5, direction, c)
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)


def test_start_is_pinned_and_speed_untouched_by_position_forces(trajectories):
    for rows in trajectories:
        out = band.relax_band(rows, band.FORCE_CARTESIAN, direction=np.array([1.0, 0.0, 0.0]))
        np.testing.assert_array_equal(out[0], rows[0])
        np.testing.assert_array_equal(out[:, 3], rows[:, 3])


def test_cartesian_command_shifts_about_seven_hundredths(trajectories):
    # equilibrium k_cart / k_self = 0.08, reached to 1 − exp(−1000 · L̄ · 0.05) ≈ 90 % after 1000 steps
    for rows in trajectories:
        out = band.relax_band(rows, band.FORCE_CARTESIAN, direction=np.array([0.0, 0.0, 1.0]))
        shift = out[1:, 2] - rows[1:, 2]
        expected = 0.08 * (1.0 - np.exp(-1000 * band.mean_spacing(rows) * 0.05))
        assert abs(shift.mean() - expected) < 0.01
        assert np.abs(out[1:, :2] - rows[1:, :2]).max() < 0.02


@pytest.mark.parametrize("sign", [-1.0, 1.0])
def test_distance_command_moves_nearby_waypoints_the_right_way(trajectories, sign):
    for rows in trajectories:
        obj = rows[20, :3] + np.array([0.1, 0.0, 0.0])
        out = band.relax_band(rows, band.FORCE_DISTANCE, obj=obj, sign=sign, weight=1.0, radius=0.3)
        before = np.linalg.norm(rows[1:, :3] - obj, axis=1)
        after = np.linalg.norm(out[1:, :3] - obj, axis=1)
        pushed = (before > 0.05) & (before < 0.25)
        assert np.all(np.sign(after[pushed] - before[pushed]) == sign)


def test_object_out_of_reach_changes_nothing(trajectories):
    for rows in trajectories:
        out = band.relax_band(rows, band.FORCE_DISTANCE, obj=np.array([5.0, 5.0, 5.0]), radius=0.9)
        np.testing.assert_array_equal(out, rows)
        np.testing.assert_array_equal(band.relax_band(rows, band.FORCE_NONE), rows)


def test_speed_change_is_the_accumulated_cone_kernel(trajectories):
    c = band.BandConstants()
    for rows in trajectories:
        obj = rows[10, :3]
        out = band.relax_band(rows, band.FORCE_SPEED, obj=obj, sign=1.0, weight=0.7, radius=0.4)
        d = np.linalg.norm(rows[1:, :3] - obj, axis=1)
        per_step = c.k_speed * band.mean_spacing(rows) * 0.7 * np.maximum(0.0, 1.0 - d / 0.4)
        accumulated = np.zeros_like(per_step)
        for _ in range(c.steps):
            accumulated += per_step
        np.testing.assert_allclose(out[1:, 3] - rows[1:, 3], accumulated, atol=1e-12)
        np.testing.assert_array_equal(out[:, :3], rows[:, :3])
        assert out[0, 3] == rows[0, 3]
        glob = band.relax_band(rows, band.FORCE_SPEED_GLOBAL, sign=-1.0, weight=1.0)
        np.testing.assert_allclose(glob[1:, 3] - rows[1:, 3], -10.0 * band.mean_spacing(rows), atol=1e-12)
