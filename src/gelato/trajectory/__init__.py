"""Trajectory data model and file formats."""

from gelato.trajectory.io import CSV_HEADER, load_trajectory, save_trajectory_csv, trajectory_from_data
from gelato.trajectory.model import MIN_WAYPOINTS, Trajectory, validate_waypoints

__all__ = [
    "CSV_HEADER",
    "MIN_WAYPOINTS",
    "Trajectory",
    "load_trajectory",
    "save_trajectory_csv",
    "trajectory_from_data",
    "validate_waypoints",
]
