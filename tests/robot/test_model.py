"""gelato.robot.model: the Panda's chain, its TCP, its base, and the names it knows."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from gelato.errors import InputError
from gelato.geometry import Pose
from gelato.robot import ROBOTS, Robot, load_robot, robot_from_entry


def test_unknown_robot_lists_the_known_ones() -> None:
    with pytest.raises(InputError, match=r"unknown robot 'ur5'; robots: panda"):
        load_robot("ur5")


def test_home_pose_points_the_gripper_down(panda: Robot) -> None:
    p, R = panda.fk(panda.home_rad)
    # Franka's ready pose: TCP 0.307 m in front of the base, 0.487 m up, z axis straight down, x along +x
    np.testing.assert_allclose(p, [0.30689, 0.0, 0.48688], atol=1e-5)
    np.testing.assert_allclose(R[:, 2], [0.0, 0.0, -1.0], atol=1e-9)
    np.testing.assert_allclose(R[:, 0], [1.0, 0.0, 0.0], atol=1e-9)


def test_tcp_is_the_flange_plus_the_franka_hand(panda: Robot) -> None:
    import pinocchio as pin

    model, data = panda._model, panda.new_data()
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = rng.uniform(panda.limits.lower_rad, panda.limits.upper_rad)
        pin.framesForwardKinematics(model, data, q)
        flange = data.oMf[model.getFrameId("panda_link8")]
        p, R = panda.fk_base(q)
        # 0.1034 m along the flange's z axis, the hand turned -45 degrees about it
        np.testing.assert_allclose(p, flange.translation + 0.1034 * flange.rotation[:, 2], atol=1e-12)
        turned = flange.rotation @ Rotation.from_euler("z", -np.pi / 4).as_matrix()
        np.testing.assert_allclose(R, turned, atol=1e-12)
        if model.existFrame("panda_hand_tcp"):  # the URDF's own TCP frame, where this version has it
            np.testing.assert_allclose(
                p, data.oMf[model.getFrameId("panda_hand_tcp")].translation, atol=1e-12
            )


def test_base_pose_moves_every_tcp_pose(panda: Robot) -> None:
    base = Pose(position=[0.2, -0.5, 0.7], quaternion_xyzw=Rotation.from_euler("z", 0.8).as_quat())
    moved = load_robot("panda", base)
    q = np.random.default_rng(1).uniform(panda.limits.lower_rad, panda.limits.upper_rad, (5, 7))
    p0, R0 = panda.fk(q)
    p1, R1 = moved.fk(q)
    np.testing.assert_allclose(p1, base.world_from_local(p0), atol=1e-12)
    np.testing.assert_allclose(R1, base.R_world_local @ R0, atol=1e-12)
    np.testing.assert_allclose(moved.scene_to_base(p1), p0, atol=1e-12)


def test_fk_keeps_the_batch_shape(panda: Robot) -> None:
    q = np.tile(panda.home_rad, (2, 3, 1))
    p, R = panda.fk(q)
    assert p.shape == (2, 3, 3) and R.shape == (2, 3, 3, 3)


def test_robot_entry_gives_model_and_base() -> None:
    robot = robot_from_entry(
        {"model": "Panda", "base_position": [1, 2, 3], "base_quaternion_xyzw": [0, 0, 1, 0]}
    )
    assert robot.name == "panda" and "panda" in ROBOTS
    np.testing.assert_allclose(robot.base.position, [1, 2, 3])
    with pytest.raises(InputError, match="unit quaternion"):
        robot_from_entry({"model": "panda", "base_quaternion_xyzw": [0, 0, 0, 2]})
    with pytest.raises(InputError, match="unknown robot"):
        robot_from_entry({"model": "kuka"})
    with pytest.raises(InputError, match="no model"):
        robot_from_entry({})
