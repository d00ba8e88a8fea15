"""The motion a trajectory controller runs between JOINTS.json's points, and the whole-arm verdict on it.

Oracles: scipy's ``CubicHermiteSpline`` for the curve, dense sampling of it with coal's exact distances
for the clearance, and pybullet's own Panda (``benchmarks/_arm_replay.py``) replaying the curve.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import CubicHermiteSpline

from gelato.robot import PANDA_LIMITS, load_robot, time_parameterise
from gelato.robot.collision import ArmCollision
from gelato.robot.hermite import densify, hermite
from gelato.scene import scene_from_dict

coal = pytest.importorskip("coal")
pin = pytest.importorskip("pinocchio")

HOME = np.array([0.0, -0.3, 0.0, -2.2, 0.0, 1.9, 0.8])
UP, SIDE = np.array([0.0, 0.0, 0.04]), np.array([0.0, 0.02, 0.0])


def _random_motion(rng: np.random.Generator, n: int = 6) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    t = np.concatenate([[0.0], np.cumsum(rng.uniform(0.05, 0.6, n - 1))])
    q = HOME + rng.uniform(-0.4, 0.4, (n, 7))
    qd = rng.uniform(-1.5, 1.5, (n, 7))
    return t, q, qd


def test_the_curve_is_scipys_cubic_hermite() -> None:
    rng = np.random.default_rng(0)
    t, q, qd = _random_motion(rng)
    at = np.linspace(t[0], t[-1], 997)
    theirs = CubicHermiteSpline(t, q, qd, axis=0)
    ours = hermite(t, q, qd, at)
    for order in range(3):
        np.testing.assert_allclose(ours[order], theirs(at, order), rtol=1e-9, atol=1e-9)


def test_every_chord_stays_within_its_stated_deviation() -> None:
    rng = np.random.default_rng(1)
    t, q, qd = _random_motion(rng, 8)
    reach = np.full(7, 0.8)
    dense = densify(t, q, qd, reach, tolerance_m=0.002)
    np.testing.assert_array_equal(dense.q_rad[dense.knots], q)  # the points are among the samples
    assert dense.added > 0
    curve = CubicHermiteSpline(t, q, qd, axis=0)
    # the times of the samples, recovered per segment from the curve's own parameter
    times = np.concatenate(
        [t[s] + np.arange(k) / k * (t[s + 1] - t[s]) for s, k in enumerate(np.bincount(dense.segment))]
        + [t[-1:]]
    )
    np.testing.assert_allclose(curve(times), dense.q_rad, atol=1e-12)
    for c in range(len(dense.q_rad) - 1):
        u = np.linspace(0.0, 1.0, 101)[:, None]
        inside = curve(times[c] + u[:, 0] * (times[c + 1] - times[c]))
        chord = dense.q_rad[c] + u * (dense.q_rad[c + 1] - dense.q_rad[c])
        assert (np.abs(inside - chord) <= dense.deviation_rad[c] + 1e-12).all()
    # and the bound the samples were chosen for holds for a point at the stated reach
    assert (dense.deviation_rad @ reach <= 0.002 + 1e-12).all()
    coarse = densify(t, q, qd, reach, 0.002, fine=np.zeros(len(t) - 1, dtype=bool))
    assert coarse.added == 0 and len(coarse.q_rad) == len(q)


def _swing() -> tuple[object, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The arm at rest at one posture twice, but commanded to leave with +1.2 rad/s on joint 1 and come
    back with -1.2 rad/s: a controller swings the arm out by h a / 4 = 0.3 rad and back."""
    panda = load_robot("panda")
    t = np.array([0.0, 1.0])
    q = np.stack([HOME, HOME])
    qd = np.zeros((2, 7))
    qd[0, 0], qd[1, 0] = 1.2, -1.2
    out = HOME.copy()
    out[0] = 0.3
    return panda, t, q, qd, out


def test_a_contact_on_the_curve_between_two_identical_points_is_found() -> None:
    """Adversarial: the straight line between the two points is no motion at all (and clear); the
    curve the controller runs swings the hand through a post."""
    panda, t, q, qd, out = _swing()
    tcp = panda.fk(out)[0]
    post = {"name": "post", "shape": "sphere", "position": (tcp + UP).tolist(), "radius": 0.02}
    collision = ArmCollision(panda, scene_from_dict({"objects": [post]}))
    assert collision.check(q).collision_free  # the straight line: nothing moves
    result = collision.check_motion(t, q, qd)
    assert not result.collision_free
    assert {c.object for c in result.contacts} == {"post"}
    assert all(c.waypoints == (0, 1) for c in result.contacts)
    assert result.waypoint_clearance_m.shape[0] == 2  # reported at the points, not the samples


def test_the_curves_clearance_bound_holds_against_dense_samples() -> None:
    """A clear motion near the post: the certified lower bound is below every densely sampled exact
    distance along the curve (scipy's), and the reported smallest distance is near theirs."""
    panda, t, q, qd, out = _swing()
    beyond = out.copy()
    beyond[0] = 0.6  # past the swing's 0.3 rad: the hand passes within about 2 cm
    tcp = panda.fk(beyond)[0]
    post = {"name": "post", "shape": "sphere", "position": (tcp + UP).tolist(), "radius": 0.02}
    collision = ArmCollision(panda, scene_from_dict({"objects": [post]}))
    result = collision.check_motion(t, q, qd)
    samples = CubicHermiteSpline(t, q, qd, axis=0)(np.linspace(0.0, 1.0, 801))
    frames = collision.frames(samples)
    objects = np.flatnonzero(~collision.pair_self)
    truth = np.full(len(collision.pair_a), np.inf)
    for p in objects:
        truth[p] = collision.exact_many(frames, np.full(len(frames), p))[0].min()
    assert np.isfinite(truth[objects]).all() and 0.01 < truth[objects].min() < 0.03
    assert result.collision_free
    assert result.lower_bound_m <= truth[objects].min() + 1e-9
    assert abs(result.min_link_clearance_m - truth[objects].min()) <= 0.003


def test_pybullets_replay_of_the_curve_agrees() -> None:
    pytest.importorskip("pybullet")
    from tests.benchmark_modules import load_benchmark

    arm_replay = load_benchmark("_arm_replay")
    panda, t, q, qd, out = _swing()
    tcp = panda.fk(out)[0]
    post = {"name": "post", "shape": "sphere", "position": (tcp + UP).tolist(), "radius": 0.02}
    straight = arm_replay.replay([post], [0, 0, 0], [0, 0, 0, 1], q, model="example-robot-data")
    curve = arm_replay.replay(
        [post], [0, 0, 0], [0, 0, 0, 1], q, model="example-robot-data", times_s=t, velocities_radps=qd
    )
    assert straight.clear and not curve.clear
    ours = ArmCollision(panda, scene_from_dict({"objects": [post]})).check_motion(t, q, qd)
    theirs = {(pr.link, pr.object) for pr in curve.below(0.0) if pr.link != "panda_link0"}
    inside = {(c.link, c.object) for c in ours.measured_contacts() if c.clearance_m < 0.0}
    assert inside == theirs


def test_a_posture_change_in_place_takes_time_and_keeps_the_limits() -> None:
    """The TCP stays while the joints move (one waypoint twice, two postures): the segment was 1 µm of
    path, timed as an instant, and the curve between the points ran at thousands of rad/s."""
    panda = load_robot("panda")
    p0 = panda.fk(HOME)[0]
    flipped = HOME.copy()
    flipped[6] -= 0.5  # the flange turns about the TCP's axis: the TCP stays
    positions = np.stack([p0 - SIDE, p0, panda.fk(flipped)[0], p0 + SIDE])
    q = np.stack([HOME, HOME, flipped, flipped])
    timing = time_parameterise(q, positions, np.full(4, 0.1), PANDA_LIMITS)
    curve = CubicHermiteSpline(timing.times_s, q, timing.velocities_radps, axis=0)
    at = np.linspace(0.0, timing.times_s[-1], 4001)
    speed = np.abs(curve(at, 1)) / PANDA_LIMITS.velocity_radps
    assert timing.times_s[2] - timing.times_s[1] >= 0.5 / PANDA_LIMITS.velocity_radps[6]
    assert speed.max() <= 1.05
    # the curve keeps within each segment's ends (no overshoot of the shape-preserving path)
    for i in range(3):
        inside = curve(np.linspace(timing.times_s[i], timing.times_s[i + 1], 200))
        lo, hi = np.minimum(q[i], q[i + 1]), np.maximum(q[i], q[i + 1])
        assert (inside >= lo - 1e-6).all() and (inside <= hi + 1e-6).all()
