"""Robots: the Franka Emika Panda's kinematics, path IK, time parameterisation, JOINTS.json and ROS 2 bags.

Needs the ``robot`` extra (``pip install gelato[robot]``: pinocchio, example-robot-data, toppra,
rosbags); importing this package works without it, and each function that needs a missing package
says so in one sentence. The calls, cheapest first::

    robot = load_robot("panda", base=Pose(...))        # or robot_from_entry(sample.robot)
    p, R = robot.fk(q)                                 # (N, 7) -> (N, 3), (N, 3, 3), scene frame
    ik = solve_path(robot, positions, orientations)    # PathIK: q_rad, reached, errors, margins
    timing = time_parameterise(ik.q_rad, positions, speeds, robot.limits)
    plan = plan_path(robot, waypoints, orientations)   # both, and plan.report() / plan.success
    joint_trajectory_dict(plan); write_bag(folder, plan)
"""

from gelato.robot.bag import BAG_TOPICS, write_bag
from gelato.robot.checks import RobotChecks, robot_checks
from gelato.robot.export import joint_trajectory_dict
from gelato.robot.ik import IKConfig, PathIK, solve_path
from gelato.robot.limits import PANDA_LIMITS, JointLimits
from gelato.robot.model import ROBOTS, Robot, load_robot, robot_from_entry
from gelato.robot.plan import RobotPlan, plan_path
from gelato.robot.timing import Timing, TimingConfig, time_parameterise
from gelato.trajectory.io import BagPath, read_path_from_bag

__all__ = [
    "BAG_TOPICS",
    "PANDA_LIMITS",
    "ROBOTS",
    "BagPath",
    "IKConfig",
    "JointLimits",
    "PathIK",
    "Robot",
    "RobotChecks",
    "RobotPlan",
    "Timing",
    "TimingConfig",
    "joint_trajectory_dict",
    "load_robot",
    "plan_path",
    "read_path_from_bag",
    "robot_checks",
    "robot_from_entry",
    "solve_path",
    "time_parameterise",
    "write_bag",
]
