"""gelato.robot.ik: round trips, continuity along a path, margins kept, the unreachable reported."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from gelato.errors import InputError, ValidationError
from gelato.geometry import Pose
from gelato.robot import IKConfig, Robot, load_robot, solve_path
from gelato.robot.kernels import rotation_log
from tests.robot.conftest import arc


def random_reachable(panda: Robot, n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """TCP poses of random configurations inside the limits (with room for the margin), above the floor."""
    rng = np.random.default_rng(seed)
    lo, hi = panda.limits.lower_rad + 0.1, panda.limits.upper_rad - 0.1
    positions, quats = [], []
    while len(positions) < n:
        p, R = panda.fk(rng.uniform(lo, hi))
        if p[2] > 0.1:
            positions.append(p)
            quats.append(Rotation.from_matrix(R).as_quat())
    return np.array(positions), np.array(quats)


def test_fk_ik_round_trip_of_random_poses(panda: Robot) -> None:
    positions, quats = random_reachable(panda, 60, seed=0)
    solved = 0
    for p, q in zip(positions, quats, strict=True):
        ik = solve_path(panda, p[None], q[None])
        if ik.all_reached:
            solved += 1
            p_fk, R_fk = panda.fk(ik.q_rad)
            assert np.linalg.norm(p_fk[0] - p) <= 1e-4  # 0.1 mm
            angle = np.linalg.norm(rotation_log(Rotation.from_quat(q).as_matrix() @ R_fk[0].T))
            assert angle <= 1e-3
            assert ik.min_joint_margin_rad >= IKConfig().joint_margin_rad - 1e-12
    assert solved >= 55  # a few poses need a seed far from the home pose


def test_pointing_down_reaches_a_path_exactly(panda: Robot) -> None:
    w = arc(100)
    ik = solve_path(panda, w[:, :3])
    assert ik.all_reached and ik.pointing_down
    p, R = panda.fk(ik.q_rad)
    assert np.abs(p - w[:, :3]).max() <= 1e-4
    assert np.arccos(np.clip(-R[:, 2, 2], -1, 1)).max() <= 1e-3  # TCP z along the base's -z
    assert ik.max_position_error_m == pytest.approx(np.linalg.norm(p - w[:, :3], axis=1).max(), abs=1e-9)


def test_the_yaw_is_free_when_pointing_down(panda: Robot) -> None:
    # most of a circle about the base: the hand may turn with the arm instead of joint 7 unwinding it
    s = np.linspace(-0.8 * np.pi, 0.8 * np.pi, 120)
    positions = np.column_stack([0.5 * np.cos(s), 0.5 * np.sin(s), np.full_like(s, 0.3)])
    ik = solve_path(panda, positions)
    assert ik.all_reached
    _, R = panda.fk(ik.q_rad)
    yaw = np.unwrap(np.arctan2(R[:, 1, 0], R[:, 0, 0]))
    assert np.ptp(yaw) > 1.0  # the hand turned with the arm, its yaw left free


def test_neighbours_stay_on_one_branch(panda: Robot) -> None:
    rng = np.random.default_rng(4)
    for _ in range(5):
        control = rng.uniform([0.3, -0.4, 0.1], [0.65, 0.4, 0.55], (4, 3))
        t = np.linspace(0, 1, 150)
        # a smooth path through the control points (quadratic Bezier pieces)
        positions = np.array([np.interp(t, np.linspace(0, 1, 4), control[:, k]) for k in range(3)]).T
        cfg = IKConfig()
        ik = solve_path(panda, positions, config=cfg)
        steps = ik.joint_steps_rad
        assert steps.max() <= cfg.max_joint_step_rad + 1e-12
        seg = np.linalg.norm(np.diff(positions, axis=0), axis=1)
        if ik.all_reached:
            # no flip: the joints move a bounded amount per metre of path
            assert np.all(steps <= 25.0 * seg + 1e-3)


def test_joint_step_bound_holds_even_when_the_path_jumps(panda: Robot) -> None:
    positions = np.array([[0.5, -0.3, 0.3], [0.5, 0.3, 0.3], [0.5, 0.3, 0.3]])
    cfg = IKConfig(max_joint_step_rad=0.2)
    ik = solve_path(panda, positions, config=cfg)
    assert ik.max_joint_step_rad <= 0.2 + 1e-12
    assert not ik.reached[1]  # 0.6 m in one step cannot be done with 0.2 rad per joint
    assert ik.reached[0]


def test_margins_are_kept_as_hard_bounds(panda: Robot) -> None:
    # right above the base, close in: joint 4 wants to fold past its margin
    positions = np.column_stack([np.linspace(0.12, 0.6, 40), np.zeros(40), np.full(40, 0.05)])
    for margin in (0.05, 0.2):
        ik = solve_path(panda, positions, config=IKConfig(joint_margin_rad=margin))
        assert ik.min_joint_margin_rad >= margin - 1e-12
        assert np.all(ik.q_rad >= panda.limits.lower_rad + margin - 1e-12)
        assert np.all(ik.q_rad <= panda.limits.upper_rad - margin + 1e-12)


def test_unreachable_waypoints_get_the_closest_configuration(panda: Robot) -> None:
    positions = np.column_stack([np.linspace(0.4, 1.4, 30), np.zeros(30), np.full(30, 0.4)])
    ik = solve_path(panda, positions)
    assert ik.reached[0] and not ik.reached[-1]
    assert ik.unreachable_waypoints == [int(i) for i in np.flatnonzero(~ik.reached)]
    assert ik.position_error_m[-1] > 0.4  # 1.4 m away is some 0.5 m past the reach
    p, _ = panda.fk(ik.q_rad)
    # the closest found: the TCP stretches out towards the far waypoints
    assert p[-1, 0] > 0.7
    assert ik.min_joint_margin_rad >= IKConfig().joint_margin_rad - 1e-12


def test_positions_are_taken_in_the_scene_frame(panda: Robot) -> None:
    base = Pose(position=[1.0, 2.0, 0.5], quaternion_xyzw=Rotation.from_euler("z", np.pi / 2).as_quat())
    moved = load_robot("panda", base)
    w = arc(40)
    scene = base.world_from_local(w[:, :3])
    ik = solve_path(moved, scene)
    assert ik.all_reached
    p, R = moved.fk(ik.q_rad)
    np.testing.assert_allclose(p, scene, atol=1e-4)
    np.testing.assert_allclose(R[:, :, 2], np.tile([0, 0, -1.0], (40, 1)), atol=1e-3)


def test_orientations_are_followed(panda: Robot) -> None:
    w = arc(50)
    tilt = Rotation.from_euler("x", np.linspace(0, 0.4, 50)[:, None]) * Rotation.from_euler("x", np.pi)
    ik = solve_path(panda, w[:, :3], tilt.as_quat())
    assert ik.all_reached and not ik.pointing_down
    _, R = panda.fk(ik.q_rad)
    err = (Rotation.from_matrix(R).inv() * tilt).magnitude()
    assert err.max() <= 1e-3


def test_q_start_is_tried_first(panda: Robot) -> None:
    w = arc(20)
    first = solve_path(panda, w[:, :3])
    again = solve_path(panda, w[:, :3], q_start=first.q_rad[0])
    assert again.seed == 0 and again.all_reached
    np.testing.assert_allclose(again.q_rad[0], first.q_rad[0], atol=1e-3)


def test_bad_inputs_are_one_sentence(panda: Robot) -> None:
    w = arc(5)
    with pytest.raises(InputError, match="shape"):
        solve_path(panda, w)
    with pytest.raises(InputError, match="row 1 is not a unit quaternion"):
        solve_path(panda, w[:, :3], [[0, 0, 0, 1], [0, 0, 0, 3], [0, 0, 0, 1], [0, 0, 0, 1], [0, 0, 0, 1]])
    with pytest.raises(InputError, match="4 rows for 5 waypoints"):
        solve_path(panda, w[:, :3], [[0, 0, 0, 1]] * 4)
    with pytest.raises(InputError, match=r"shape \(N, 4\)"):
        solve_path(panda, w[:, :3], [[0, 0, 1]] * 5)
    with pytest.raises(InputError, match="q_start"):
        solve_path(panda, w[:, :3], q_start=[0.0])
    with pytest.raises(ValidationError):
        IKConfig(joint_margin_rad=-1)
    with pytest.raises(ValidationError, match="no room"):
        solve_path(panda, w[:, :3], config=IKConfig(joint_margin_rad=2.0))


def test_rotation_log_inverts_the_exponential() -> None:
    rng = np.random.default_rng(2)
    for angle in (0.0, 1e-9, 0.3, 2.0, np.pi - 1e-6, np.pi):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        r = rotation_log(Rotation.from_rotvec(axis * angle).as_matrix())
        if angle < np.pi - 1e-3:
            np.testing.assert_allclose(r, axis * angle, atol=1e-7)
        else:  # a half turn: either axis sign is the same rotation
            np.testing.assert_allclose(np.abs(r), np.abs(axis * angle), atol=1e-5)
