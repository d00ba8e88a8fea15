"""The robot in the reshaping loop: reachability and joint-limit checks for the observer.

:class:`RobotChecks` is one of ``ObserverConfig.extra_checks`` (``gelato.reshape(..., robot="panda")``,
``gelato reshape --robot panda``). For every candidate path the agents and the refinement produce, it
plans the arm's motion (:func:`~gelato.robot.plan.plan_path`: IK, then time stamps) and answers three
sanity checks with their numbers, so that a path the arm cannot follow fails like a path that bends too
much — and the agents' choice, the refinement and the final verdict see it:

============== ======================================================================================
reachable      the largest distance between the TCP the IK reaches and a waypoint, at most the IK's
               position tolerance (1 mm); ``detail`` names the waypoints missed
joint_limits   the smallest margin of any joint to its position limit, at least 0 rad
joint_velocity the largest joint speed over its datasheet limit after time parameterisation, at most 1
               (the time is stretched where the path's own speeds would break it, and ``detail`` says
               where; it fails only when even the stretched timing breaks it)
============== ======================================================================================

The records are plain dicts (the observer turns them into its ``Check``); this module imports nothing
above :mod:`gelato.robot`.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.robot.ik import IKConfig
from gelato.robot.model import Robot
from gelato.robot.plan import RobotPlan, plan_path
from gelato.robot.timing import TimingConfig

__all__ = ["RobotChecks", "robot_checks"]

#: plans kept per checker (the original's, and the candidates a round compares)
_CACHE_SIZE = 64


@dataclass(eq=False)
class RobotChecks:
    """``(original (N, 4), modified (N, 4)) -> [check records]`` for one arm.

    Attributes:
        robot: the arm and its base.
        orientations_xyzw: ``(N, 4)`` the tool orientations of the sample (scene frame), or None for
            pointing down with the yaw free. Reshaping keeps waypoint i's orientation at waypoint i.
        ik_config, timing_config: options of the planning (defaults when None).
    """

    robot: Robot
    orientations_xyzw: NDArray[np.float64] | None = None
    ik_config: IKConfig | None = None
    timing_config: TimingConfig | None = None
    _plans: OrderedDict[bytes, RobotPlan] = field(default_factory=OrderedDict, init=False, repr=False)
    _lock: threading.Lock = field(default_factory=threading.Lock, init=False, repr=False)

    def plan(self, waypoints: ArrayLike, q_start: ArrayLike | None = None) -> RobotPlan:
        """The arm's plan for ``waypoints`` (cached: the agents judge the same path several times)."""
        w = np.ascontiguousarray(waypoints, dtype=np.float64)
        key = w.tobytes()
        with self._lock:  # one plan at a time: TOPP-RA's log guard is not thread-safe
            plan = self._plans.get(key)
            if plan is None:
                plan = plan_path(
                    self.robot,
                    w,
                    self.orientations_xyzw,
                    ik_config=self.ik_config,
                    timing_config=self.timing_config,
                    q_start=q_start,
                )
                self._plans[key] = plan
                if len(self._plans) > _CACHE_SIZE:
                    self._plans.popitem(last=False)
            else:
                self._plans.move_to_end(key)
            return plan

    def __call__(self, original: ArrayLike, modified: ArrayLike) -> list[dict[str, Any]]:
        before = self.plan(original)
        after = self.plan(modified, q_start=before.ik.q_rad[0])
        name = self.robot.name
        tolerance = (self.ik_config or IKConfig()).reach_tolerance_m
        missed = after.ik.unreachable_waypoints
        timing = after.timing
        stretched = (
            f"time stretched x{timing.max_stretch:.3g} at waypoints "
            + ", ".join(f"{a}-{b}" for a, b in timing.where[:6])
            if timing.time_scaled
            else "the path's own speeds keep the limits"
        )
        return [
            {
                "kind": "reachable",
                "passed": after.reachable,
                "measure": f"largest distance of the {name}'s TCP from a waypoint, by inverse kinematics (m)",
                "before": before.ik.max_position_error_m,
                "after": after.ik.max_position_error_m,
                "threshold": tolerance,
                "rule": "after <= threshold",
                "detail": (
                    f"{len(missed)} of {len(after.ik.reached)} waypoints out of reach: "
                    + ", ".join(str(i) for i in missed[:10])
                    + (", ..." if len(missed) > 10 else "")
                )
                if missed
                else "",
            },
            {
                "kind": "joint_limits",
                "passed": after.within_position_limits,
                "measure": f"smallest margin of a {name} joint to its position limit (rad)",
                "before": before.ik.min_joint_margin_rad,
                "after": after.ik.min_joint_margin_rad,
                "threshold": 0.0,
                "rule": "after >= threshold",
            },
            {
                "kind": "joint_velocity",
                "passed": timing.within_velocity_limits,
                "measure": f"largest {name} joint speed over its limit, after time parameterisation",
                "before": before.timing.velocity_ratio,
                "after": timing.velocity_ratio,
                "threshold": 1.0 + (self.timing_config or TimingConfig()).limit_tolerance,
                "rule": "after <= threshold",
                "detail": stretched,
            },
        ]


def robot_checks(
    robot: Any,
    orientations_xyzw: ArrayLike | None = None,
    entry: Any = None,
) -> RobotChecks:
    """The checker for ``robot``: a :class:`RobotChecks` (as is), a :class:`Robot`, a model name such as
    ``"panda"`` (its base from the sample's ``robot`` ``entry`` when given, else the scene origin), or a
    ``robot`` entry itself (``{"model", "base_position", "base_quaternion_xyzw"}``).

    Raises:
        InputError: an unknown model, a malformed entry, or a name that contradicts the entry's model.
    """
    from collections.abc import Mapping

    from gelato.errors import InputError
    from gelato.robot.ik import rotations_from_quaternions_xyzw
    from gelato.robot.model import load_robot, robot_from_entry

    if isinstance(robot, RobotChecks):
        return robot
    if isinstance(robot, Mapping):
        arm = robot_from_entry(robot)
    elif isinstance(robot, Robot):
        arm = robot
    elif isinstance(robot, str):
        if isinstance(entry, Mapping):
            named = entry.get("model")
            if named is not None and str(named).strip().lower() != robot.strip().lower():
                raise InputError(f"the sample's robot is {named!r}, not {robot!r}")
            arm = robot_from_entry(entry, default_model=robot)
        else:
            arm = load_robot(robot)
    else:
        raise InputError(f"a robot is a model name such as 'panda', a robot entry or a Robot, not {robot!r}")
    orientations = None
    if orientations_xyzw is not None:
        orientations = np.asarray(orientations_xyzw, dtype=np.float64)
        rotations_from_quaternions_xyzw(orientations)  # unit quaternions, one per waypoint, or one sentence
    return RobotChecks(arm, orientations)
