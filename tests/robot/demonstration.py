"""A kinesthetic demonstration of our own: a smooth joint-space motion of the Panda, sampled like a
``/joint_states`` log, with the TCP speeds it really has (for the readers' figures and tests)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from gelato.robot import Robot
from gelato.trajectory import JointPath

HOME = np.array([0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4])
START = HOME + np.array([-0.6, 0.1, 0.0, 0.1, 0.0, 0.0, 0.0])
GOAL = HOME + np.array([0.6, 0.3, 0.1, 0.35, 0.0, -0.05, 0.2])


def joints_at(t_s: NDArray[np.float64], duration_s: float) -> NDArray[np.float64]:
    """``(N, 7)`` the motion at times ``t_s``: a minimum-jerk sweep from START to GOAL (at rest at both
    ends), the shoulder and the elbow lifting the hand in the middle."""
    tau = np.clip(t_s / duration_s, 0.0, 1.0)
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    q = START + np.outer(s, GOAL - START)
    q[:, 1] += 0.15 * np.sin(np.pi * s)
    q[:, 3] += 0.25 * np.sin(np.pi * s)
    return q


def demonstration(
    rate_hz: float = 200.0, duration_s: float = 4.0, noise_rad: float = 0.0, seed: int = 0
) -> JointPath:
    """The motion sampled at ``rate_hz`` (801 samples at 200 Hz over 4 s), with Gaussian joint noise."""
    t = np.arange(round(rate_hz * duration_s) + 1) / rate_hz
    q = joints_at(t, duration_s)
    if noise_rad:
        q = q + np.random.default_rng(seed).normal(0.0, noise_rad, q.shape)
    return JointPath(tuple(f"panda_joint{j}" for j in range(1, 8)), q, t)


def true_speeds(robot: Robot, t_s: NDArray[np.float64], duration_s: float = 4.0) -> NDArray[np.float64]:
    """``(N,)`` the TCP's speed at ``t_s``, m/s: central differences of the forward kinematics of the
    noise-free motion, 10 µs apart."""
    h = 1e-5
    a, b = np.clip(t_s - h, 0.0, duration_s), np.clip(t_s + h, 0.0, duration_s)
    p_a, _ = robot.fk(joints_at(a, duration_s))
    p_b, _ = robot.fk(joints_at(b, duration_s))
    return np.linalg.norm(p_b - p_a, axis=1) / (b - a)
