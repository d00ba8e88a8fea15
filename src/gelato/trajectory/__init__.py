"""Trajectory data model and file formats: paths as ``[x, y, z, v]`` rows, and the recordings they are
read from (CSV, JSON, JointTrajectory JSON, ROS 2 bags)."""

from gelato.trajectory.io import (
    CSV_HEADER,
    Recording,
    load_trajectory,
    read_recording,
    save_trajectory_csv,
    trajectory_from_data,
)
from gelato.trajectory.joints import JointPath, joint_path_from_dict, tcp_path_from_joints
from gelato.trajectory.model import MIN_WAYPOINTS, Trajectory, validate_waypoints

__all__ = [
    "CSV_HEADER",
    "MIN_WAYPOINTS",
    "JointPath",
    "Recording",
    "Trajectory",
    "joint_path_from_dict",
    "load_trajectory",
    "read_recording",
    "save_trajectory_csv",
    "tcp_path_from_joints",
    "trajectory_from_data",
    "validate_waypoints",
]
