"""gelato.robot.timing: the time stamps never break the limits they report, checked from the output alone."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import PchipInterpolator

from gelato.robot import PANDA_LIMITS, Robot, TimingConfig, plan_path, solve_path, time_parameterise
from gelato.robot.timing import Timing
from tests.robot.conftest import arc


def bezier_path(rng: np.random.Generator, n: int) -> np.ndarray:
    """A random cubic Bezier curve in front of the base, well inside the Panda's reach: ``(n, 3)`` m."""
    centre = np.array([0.45, 0.0, 0.35]) + rng.uniform(-0.1, 0.1, 3)
    control = centre + rng.uniform(-0.2, 0.2, (4, 3))
    s = np.linspace(0.0, 1.0, n)[:, None]
    weights = [(1 - s) ** 3, 3 * s * (1 - s) ** 2, 3 * s**2 * (1 - s), s**3]
    return sum(w * c for w, c in zip(weights, control, strict=True))


def rates_from_output(q: np.ndarray, positions: np.ndarray, timing: Timing) -> tuple[np.ndarray, np.ndarray]:
    """Joint velocities and accelerations ``(N, 7)`` recomputed from the output alone: scipy's PCHIP
    ``q(s)`` over the TCP arc length (each segment at least the posture reach times its largest joint
    step, docs/robot.md), the path speeds, and the finite difference of ``ṡ²`` that the report uses for
    ``s̈``; the time stamps are checked to be those speeds' own."""
    lengths = np.maximum(np.linalg.norm(np.diff(positions, axis=0), axis=1), 1e-6)
    lengths = np.maximum(lengths, TimingConfig().posture_reach_m * np.abs(np.diff(q, axis=0)).max(axis=1))
    s = np.concatenate([[0.0], np.cumsum(lengths)])
    sd = np.asarray(timing.path_speed_mps)
    np.testing.assert_allclose(np.diff(timing.times_s), 2 * lengths / (sd[:-1] + sd[1:]), rtol=1e-9)
    spline = PchipInterpolator(s, q, axis=0)
    d1, d2 = spline(s, 1), spline(s, 2)
    x = sd**2
    u = np.diff(x) / (2 * lengths)
    u = np.concatenate([u, u[-1:]])
    return d1 * sd[:, None], d1 * u[:, None] + d2 * x[:, None]


def assert_inside(q: np.ndarray, positions: np.ndarray, speeds: np.ndarray, timing: Timing) -> None:
    qd, qdd = rates_from_output(q, positions, timing)
    np.testing.assert_allclose(qd, timing.velocities_radps, rtol=1e-6, atol=1e-9)
    np.testing.assert_allclose(qdd, timing.accelerations_radps2, rtol=1e-6, atol=1e-6)
    velocity = np.abs(qd / PANDA_LIMITS.velocity_radps).max()
    acceleration = np.abs(qdd / PANDA_LIMITS.acceleration_radps2).max()
    assert velocity <= 1.0 + 1e-9 and acceleration <= 1.0 + 1e-9  # no tolerance: the limits themselves
    assert timing.velocity_ratio <= 1.0 and timing.acceleration_ratio <= 1.0
    assert timing.velocity_ratio == pytest.approx(velocity, rel=1e-6)  # the reported figures are these
    assert timing.acceleration_ratio == pytest.approx(acceleration, rel=1e-6)
    assert timing.within_velocity_limits and timing.within_acceleration_limits
    assert np.all(timing.path_speed_mps <= speeds + 1e-12)  # never faster than asked
    assert np.all(np.diff(timing.times_s) > 0)


@pytest.mark.parametrize(("n", "speed"), [(40, 2.5), (60, 2.6)])
def test_a_fast_arc_ends_inside_the_velocity_limit(panda: Robot, n: int, speed: float) -> None:
    # TOPP-RA takes the end speed as given, unchecked against the last waypoint's velocity limits: this
    # arc's last waypoint was 0.4 % (n = 40) and 3.7 % (n = 60) over them, and `gelato robot` exited 3
    w = arc(n, speed=speed)
    plan = plan_path(panda, w)
    assert plan.success and plan.report()["within_joint_limits"]
    assert plan.report()["max_velocity_ratio"] <= 1.0
    assert plan.timing.method == "toppra" and plan.timing.time_scaled
    assert_inside(plan.ik.q_rad, w[:, :3], w[:, 3], plan.timing)


def fast_paths(panda: Robot, count: int = 16, seed: int = 0):  # type: ignore[no-untyped-def]
    """Random reachable paths with fast, varying requested speeds: ``(q, positions, speeds)``."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        n = int(rng.integers(20, 120))
        positions = bezier_path(rng, n)
        s = np.linspace(0.0, 1.0, n)
        speeds = rng.uniform(0.5, 4.0) * (1 + 0.5 * np.sin(rng.uniform(0, 6) + 5 * s))
        ik = solve_path(panda, positions)
        if ik.all_reached:
            yield ik.q_rad, positions, speeds


def test_random_fast_paths_keep_every_limit(panda: Robot) -> None:
    checked = 0
    for q, positions, speeds in fast_paths(panda):
        timing = time_parameterise(q, positions, speeds, PANDA_LIMITS)
        assert_inside(q, positions, speeds, timing)
        checked += 1
    assert checked >= 12


def test_the_verification_slows_what_the_solver_leaves_over(panda: Robot) -> None:
    # without the planning margin TOPP-RA's output breaks the limits by its solver's tolerance here and
    # there; the verification finds it and slows those waypoints (locally: most of the path is unchanged)
    config = TimingConfig(planning_margin=1.0)
    passes = []
    for q, positions, speeds in fast_paths(panda):
        timing = time_parameterise(q, positions, speeds, PANDA_LIMITS, config)
        assert_inside(q, positions, speeds, timing)
        passes.append(timing.restretch_passes)
    assert max(passes) > 0  # the verification had something to do


def test_even_a_velocity_scale_is_kept_exactly(panda: Robot) -> None:
    w = arc(60, speed=2.0)
    q = solve_path(panda, w[:, :3]).q_rad
    for config in (TimingConfig(velocity_scale=0.5), TimingConfig(velocity_scale=0.5, planning_margin=1.0)):
        timing = time_parameterise(q, w[:, :3], w[:, 3], PANDA_LIMITS, config)
        assert timing.velocity_ratio <= 0.5
        assert np.all(np.abs(timing.velocities_radps) <= 0.5 * PANDA_LIMITS.velocity_radps)


def test_the_planning_margin_is_validated() -> None:
    from gelato.errors import ValidationError

    for bad in ({"planning_margin": 0.0}, {"planning_margin": 1.5}, {"restretch_passes": -1}):
        with pytest.raises(ValidationError):
            TimingConfig(**bad)
