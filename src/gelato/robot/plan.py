"""A path as the robot would run it: inverse kinematics, then time stamps, then one report.

:func:`plan_path` is the function the rest of gelato calls (``gelato robot``, and the observer's
reachability checks): it takes the ``(N, 4)`` ``[x, y, z, v]`` path of a sample or a result and
returns a :class:`RobotPlan` whose :meth:`~RobotPlan.report` is JOINTS.json's ``report``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from gelato.errors import InputError
from gelato.robot.collision import ArmClearance, ArmCollision
from gelato.robot.ik import IKConfig, PathIK, solve_path
from gelato.robot.model import Robot
from gelato.robot.timing import Timing, TimingConfig, time_parameterise

__all__ = ["RobotPlan", "plan_path"]


@dataclass(frozen=True)
class RobotPlan:
    """The joint trajectory for one path and how it meets the robot's limits.

    Attributes:
        robot: the arm and its base.
        ik: one configuration per waypoint, with errors and margins.
        timing: the time stamps and joint velocities.
        collision: the whole arm's clearance to the scene over the motion (None: planned without a
            scene, the TCP alone).
        elapsed_s: wall time of IK and timing together.
    """

    robot: Robot
    ik: PathIK
    timing: Timing
    collision: ArmClearance | None = None
    elapsed_s: float = field(default=0.0, compare=False)

    @property
    def reachable(self) -> bool:
        """Every waypoint is reached within the IK's reach tolerances (1 mm, 0.01 rad by default)."""
        return self.ik.all_reached

    @property
    def within_position_limits(self) -> bool:
        return bool(self.ik.min_joint_margin_rad >= 0.0)

    @property
    def within_joint_limits(self) -> bool:
        """Inside the position and velocity limits (JOINTS.json's ``within_joint_limits``)."""
        return self.within_position_limits and self.timing.within_velocity_limits

    @property
    def collision_free(self) -> bool:
        """No link comes closer to an object than the margin over the motion (True without a scene)."""
        return self.collision is None or self.collision.collision_free

    @property
    def success(self) -> bool:
        """Exit 0 of ``gelato robot``: every waypoint reached, inside the position and velocity limits,
        and (with a scene) the whole arm clear of every object over the motion."""
        return self.reachable and self.within_joint_limits and self.collision_free

    def report(self) -> dict[str, Any]:
        """JOINTS.json's ``report``: the contract's keys first, then the details."""
        ik, timing = self.ik, self.timing
        out: dict[str, Any] = {
            "reachable": self.reachable,
            "unreachable_waypoints": ik.unreachable_waypoints,
            "max_position_error_m": ik.max_position_error_m,
            "within_joint_limits": self.within_joint_limits,
            "time_scaled": timing.time_scaled,
            "duration_s": timing.duration_s,
        }
        if self.collision is not None:
            out.update(self.collision.report())
        out |= {
            "robot": self.robot.name,
            "base_position": self.robot.base.position.tolist(),
            "base_quaternion_xyzw": self.robot.base.quaternion_xyzw.tolist(),
            "orientation": "pointing down, yaw free" if ik.pointing_down else "orientations_xyzw",
            "max_orientation_error_rad": ik.max_orientation_error_rad,
            "min_joint_margin_rad": ik.min_joint_margin_rad,
            "max_joint_step_rad": ik.max_joint_step_rad,
            "within_position_limits": self.within_position_limits,
        }
        deviation = ik.seed_deviation_rad
        if deviation is not None:  # seeded from demonstrated joints: how far the posture moved from them
            out["seeded_from_joints"] = True
            out["max_seed_deviation_rad"] = float(deviation.max())
        out.update(timing.to_dict())
        out["limits_source"] = self.robot.limits.source
        out["elapsed_s"] = round(self.elapsed_s, 6)
        return out

    def sentence(self) -> str:
        """One line for a terminal: reachable or not, and whether and where time was stretched."""
        ik, timing = self.ik, self.timing
        n = len(ik.reached)
        if self.reachable:
            head = f"all {n} waypoints reached (max error {ik.max_position_error_m * 1e3:.3f} mm)"
        else:
            missed = ik.unreachable_waypoints
            shown = ", ".join(str(i) for i in missed[:8]) + (", ..." if len(missed) > 8 else "")
            head = (
                f"{len(missed)} of {n} waypoints not reached (max error "
                f"{ik.max_position_error_m * 1e3:.1f} mm; waypoints {shown})"
            )
        if timing.time_scaled:
            where = ", ".join(f"{a}-{b}" for a, b in timing.where[:6]) + (
                "..." if len(timing.where) > 6 else ""
            )
            tail = (
                f"time stretched from {timing.asked_duration_s:.3g} s to {timing.duration_s:.3g} s "
                f"(at most x{timing.max_stretch:.3g}, waypoints {where}) to keep the joint limits"
            )
        else:
            tail = f"the path's own speeds keep the joint limits ({timing.duration_s:.3g} s)"
        text = f"{head}; smallest joint margin {ik.min_joint_margin_rad:.3f} rad; {tail}"
        return text if self.collision is None else f"{text}; {self.collision.sentence()}"


def plan_path(
    robot: Robot,
    waypoints: ArrayLike,
    orientations_xyzw: ArrayLike | None = None,
    *,
    ik_config: IKConfig | None = None,
    timing_config: TimingConfig | None = None,
    q_start: ArrayLike | None = None,
    scene: Any = None,
    collision: ArmCollision | None = None,
    start_only: bool = False,
    q_seeds: ArrayLike | None = None,
) -> RobotPlan:
    """IK and time stamps for a path.

    Args:
        robot: the arm (:func:`gelato.robot.load_robot`).
        waypoints: ``(N, 4)`` ``[x, y, z, v]`` (a :class:`gelato.trajectory.Trajectory` works), metres and
            m/s, scene frame.
        orientations_xyzw: ``(N, 4)`` TCP orientations in the scene frame, or None for pointing down.
        ik_config, timing_config: options.
        q_start: a configuration to try first for the first waypoint (radians).
        scene: the objects the whole arm must keep clear of (:class:`gelato.scene.Scene`): the IK is
            then collision-aware and the plan carries the arm's clearance (``collision``).
        collision: an :class:`ArmCollision` already built for this robot and scene (instead of
            ``scene``; the checks reuse one across many paths).
        start_only: see :func:`~gelato.robot.ik.solve_path`.
        q_seeds: ``(N, dof)`` a configuration per waypoint to start the IK from — the demonstrated
            joints of a path recorded in joint space (``original_joints``), so that where the path
            did not move the arm keeps the demonstrated posture (see :func:`~gelato.robot.ik.solve_path`).
    """
    t0 = time.perf_counter()
    w = np.asarray(waypoints, dtype=np.float64)
    if w.ndim != 2 or w.shape[1] != 4 or len(w) < 2:
        raise InputError(f"a path must have at least 2 rows [x, y, z, v], got shape {w.shape}")
    if collision is None and scene is not None:
        collision = ArmCollision(robot, scene)
        collision.validate_base()
    ik = solve_path(robot, w[:, :3], orientations_xyzw, ik_config, q_start, collision, start_only, q_seeds)
    timing = time_parameterise(ik.q_rad, w[:, :3], w[:, 3], robot.limits, timing_config)
    clearance = None
    if collision is not None:
        # the verdict is on the motion the controller runs: the Hermite curve through the points
        # at their time stamps (the IK steered by the straight lines between them)
        clearance = collision.check_motion(timing.times_s, ik.q_rad, timing.velocities_radps)
    return RobotPlan(robot, ik, timing, clearance, time.perf_counter() - t0)
