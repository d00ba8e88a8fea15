"""gelato.robot.timing: the path's own times when they fit, TOPP-RA only where they don't, limits kept."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.errors import InputError, ValidationError
from gelato.robot import PANDA_LIMITS, Robot, TimingConfig, solve_path, time_parameterise
from gelato.trajectory import Trajectory
from tests.robot.conftest import arc


def joints(panda: Robot, w: np.ndarray) -> np.ndarray:
    ik = solve_path(panda, w[:, :3])
    assert ik.all_reached
    return ik.q_rad


def test_a_slow_path_keeps_its_own_times(panda: Robot) -> None:
    w = arc(80, speed=0.05)
    w[:, 3] += 0.05 * np.sin(np.linspace(0, 3, 80))  # speeds that vary
    timing = time_parameterise(joints(panda, w), w[:, :3], w[:, 3], PANDA_LIMITS)
    assert not timing.time_scaled and timing.method == "asked" and timing.where == ()
    assert timing.max_stretch == pytest.approx(1.0)
    np.testing.assert_allclose(timing.times_s, Trajectory(w).timestamps(), rtol=1e-9, atol=1e-9)
    assert timing.times_s[0] == 0.0
    assert timing.within_velocity_limits and timing.within_acceleration_limits


def test_a_fast_path_is_slowed_to_the_limits(panda: Robot) -> None:
    w = arc(100, speed=3.0)
    timing = time_parameterise(joints(panda, w), w[:, :3], w[:, 3], PANDA_LIMITS)
    assert timing.time_scaled and timing.method == "toppra"
    assert timing.duration_s > timing.asked_duration_s and timing.max_stretch > 1.5
    tol = 1.0 + 1e-3
    assert np.all(np.abs(timing.velocities_radps) <= PANDA_LIMITS.velocity_radps * tol)
    assert np.all(np.abs(timing.accelerations_radps2) <= PANDA_LIMITS.acceleration_radps2 * tol)
    assert np.all(timing.path_speed_mps <= w[:, 3] + 1e-12)  # never faster than asked
    assert np.all(np.diff(timing.times_s) > 0)
    assert timing.within_velocity_limits and timing.within_acceleration_limits
    assert timing.velocity_ratio == pytest.approx(1.0, abs=1e-2)  # time-optimal: some joint at its limit
    # the ends run as fast as the joints allow there, not from and to a standstill
    assert timing.path_speed_mps[0] > 0.1 and timing.path_speed_mps[-1] > 0.1


def test_only_the_part_that_needs_it_is_stretched(panda: Robot) -> None:
    w = arc(150, speed=0.05)
    w[60:90, 3] = 5.0  # far too fast in the middle only
    timing = time_parameterise(joints(panda, w), w[:, :3], w[:, 3], PANDA_LIMITS)
    assert timing.time_scaled
    first, last = timing.where[0][0], timing.where[-1][1]
    assert 45 <= first <= 60 and 90 <= last <= 100  # braking starts a little before the fast part
    asked = Trajectory(w).timestamps()
    # before the slowed part every time stamp is the asked one
    # (TOPP-RA's solver stays within 1e-5 of the cap where the cap binds)
    np.testing.assert_allclose(timing.times_s[: first + 1], asked[: first + 1], rtol=1e-4)
    np.testing.assert_allclose(timing.path_speed_mps[:first], w[:first, 3], rtol=1e-4)
    # after it the path runs at its own speeds again
    np.testing.assert_allclose(np.diff(timing.times_s[last:]), np.diff(asked[last:]), rtol=1e-4)


def test_lower_planning_limits_stretch_more(panda: Robot) -> None:
    w = arc(60, speed=2.0)
    q = joints(panda, w)
    full = time_parameterise(q, w[:, :3], w[:, 3], PANDA_LIMITS)
    half = time_parameterise(q, w[:, :3], w[:, 3], PANDA_LIMITS, TimingConfig(velocity_scale=0.5))
    assert half.duration_s > full.duration_s
    assert half.velocity_ratio <= 0.5 * (1 + 1e-3)


def test_a_stop_at_one_waypoint_is_fine_but_a_stopped_segment_is_not(panda: Robot) -> None:
    w = arc(30, speed=0.1)
    w[15, 3] = 0.0
    q = joints(panda, w)
    timing = time_parameterise(q, w[:, :3], w[:, 3], PANDA_LIMITS)
    assert np.isfinite(timing.duration_s)
    assert timing.velocities_radps[15] == pytest.approx(np.zeros(7))
    w[16, 3] = 0.0
    with pytest.raises(InputError, match="waypoints 15 and 16 both have speed 0"):
        time_parameterise(q, w[:, :3], w[:, 3], PANDA_LIMITS)


def test_bad_shapes_and_options() -> None:
    with pytest.raises(InputError, match="timing needs"):
        time_parameterise(np.zeros((3, 6)), np.zeros((3, 3)), np.ones(3), PANDA_LIMITS)
    with pytest.raises(InputError, match="not negative"):
        time_parameterise(np.zeros((3, 7)), np.zeros((3, 3)), -np.ones(3), PANDA_LIMITS)
    with pytest.raises(ValidationError):
        TimingConfig(velocity_scale=0.0)
