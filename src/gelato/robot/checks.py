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
arm_clearance  with a scene: the smallest distance of any link, the hand or the open fingers to any
               object over the motion (the certified lower bound the verdict rests on; JOINTS.json
               reports the measured value), at least the margin (0.01 m); ``detail`` names the link,
               the object and the waypoints of each contact
============== ======================================================================================

With the demonstrated joints of a path recorded in joint space (``seeds_rad``: the sample's
``original_joints`` in the robot's joint order), every path of as many waypoints — the original, each
candidate (reshaping keeps N) — is planned from them as ``gelato robot OUT.json`` plans it
(:func:`~gelato.robot.plan.plan_path` with ``q_seeds``: seeded, falling back to the unseeded plan
where that reaches more or collides less), so that the verdict judges the posture the arm will take;
a path of another length is planned without them.

With a scene, :meth:`RobotChecks.linear_rows` also gives the certified stage one row per waypoint
where a link comes near an object: the clearance's gradient mapped to the TCP's step,
``g · Δp_i ≥ margin − d_i`` with ``g = (∂d/∂q) J⁺[:, :3]`` (``J`` the TCP Jacobian: the IK follows the
TCP with the least joint motion), so the path is lifted or moved where the hand would hit — on the
same (seeded) plan as the checks.

The records are plain dicts (the observer turns them into its ``Check``); this module imports nothing
above :mod:`gelato.robot`.
"""

from __future__ import annotations

import threading
import time
from collections import OrderedDict
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import InputError
from gelato.robot._deps import require
from gelato.robot.collision import ArmCollision, CollisionConfig
from gelato.robot.ik import IKConfig
from gelato.robot.model import Robot
from gelato.robot.plan import RobotPlan, plan_path
from gelato.robot.timing import TimingConfig, time_parameterise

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
        scene: the objects the whole arm must keep clear of (None: the TCP alone, as before).
        collision_config: margins of the arm's clearance (defaults when None).
        seeds_rad: ``(N, dof)`` the demonstrated joints of a path recorded in joint space, one
            configuration per waypoint of the original in the robot's joint order
            (``JointPath.for_robot(robot.joint_names, ...).positions_rad``), or None. Every path of N
            waypoints is then planned from them (:func:`~gelato.robot.plan.plan_path`'s ``q_seeds``,
            the seeded plan with its fallback that ``gelato robot`` uses on an OUT.json carrying
            ``original_joints``): the original's plan and each candidate's, whatever path it was
            reshaped from — waypoint ``i`` of a reshaped path (and of a later turn of a session, which
            keeps N too) is the demonstration's waypoint ``i`` moved, so the arm starts from the
            demonstrated posture there and keeps it where the path did not move. A path of another
            length is planned without them.

    Raises:
        InputError: ``seeds_rad`` is not ``(N, dof)`` finite joint positions with N >= 2, or not one
            row per orientation.
    """

    robot: Robot
    orientations_xyzw: NDArray[np.float64] | None = None
    ik_config: IKConfig | None = None
    timing_config: TimingConfig | None = None
    scene: Any = None
    collision_config: CollisionConfig | None = None
    seeds_rad: NDArray[np.float64] | None = None
    collision: ArmCollision | None = field(default=None, init=False, repr=False)
    _plans: OrderedDict[bytes, RobotPlan] = field(default_factory=OrderedDict, init=False, repr=False)
    _joints: OrderedDict[bytes, RobotPlan] = field(default_factory=OrderedDict, init=False, repr=False)
    _lock: threading.Lock = field(default_factory=threading.Lock, init=False, repr=False)

    def __post_init__(self) -> None:
        if self.seeds_rad is not None:
            seeds = np.array(self.seeds_rad, dtype=np.float64)
            if seeds.ndim != 2 or seeds.shape[1] != self.robot.dof or len(seeds) < 2:
                raise InputError(
                    f"the demonstrated joints must be one row of {self.robot.dof} joint positions per "
                    f"waypoint (the {self.robot.name}'s joint order), got shape {seeds.shape}"
                )
            if not np.all(np.isfinite(seeds)):
                raise InputError("the demonstrated joints must be finite numbers")
            if self.orientations_xyzw is not None and len(self.orientations_xyzw) != len(seeds):
                raise InputError(
                    f"the demonstrated joints have {len(seeds)} rows for {len(self.orientations_xyzw)} "
                    "orientations; one per waypoint"
                )
            seeds.setflags(write=False)
            self.seeds_rad = seeds
        if self.scene is not None and len(self.scene):
            self.collision = ArmCollision(self.robot, self.scene, self.collision_config)
            self.collision.validate_base()

    def seeds_for(self, waypoints: ArrayLike) -> NDArray[np.float64] | None:
        """The per-waypoint seeds of a path: ``seeds_rad`` when it has their N waypoints, else None."""
        if self.seeds_rad is None or len(np.asarray(waypoints)) != len(self.seeds_rad):
            return None
        return self.seeds_rad

    def plan(
        self,
        waypoints: ArrayLike,
        q_start: ArrayLike | None = None,
        start_only: bool = False,
        *,
        seeded: bool = True,
    ) -> RobotPlan:
        """The arm's plan for ``waypoints`` (cached: the agents judge the same path several times; a
        path whose positions an earlier one had — a speed-only change — reuses its joints and clearance,
        which depend on the positions alone, and is only timed anew).

        A path of the seeds' N waypoints is planned from them (``q_start`` and ``start_only`` then
        play no part, as in :func:`~gelato.robot.ik.solve_path`) unless ``seeded`` is False (what
        the IK alone would choose)."""
        w = np.ascontiguousarray(waypoints, dtype=np.float64)
        q_seeds = self.seeds_for(w) if seeded else None
        seed = b"" if q_start is None else np.ascontiguousarray(q_start, dtype=np.float64).tobytes()
        seed += b"1" if start_only else b""
        seed += b"" if q_seeds is None else b"seeded"  # the checker's seeds: one set per checker
        key = w.tobytes() + seed  # the first waypoint's seed can choose another posture
        where = np.ascontiguousarray(w[:, :3]).tobytes() + seed
        with self._lock:  # one plan at a time: TOPP-RA's log guard is not thread-safe
            plan = self._plans.get(key)
            if plan is not None:
                self._plans.move_to_end(key)
                return plan
            known = self._joints.get(where)
            if known is not None:
                t0 = time.perf_counter()
                timing = time_parameterise(
                    known.ik.q_rad, w[:, :3], w[:, 3], self.robot.limits, self.timing_config
                )
                arm = known.collision
                if self.collision is not None and arm is not None:  # the new times shape the curve
                    arm = replace(
                        self.collision.check_motion(timing.times_s, known.ik.q_rad, timing.velocities_radps),
                        refine=None,
                    )
                plan = RobotPlan(self.robot, known.ik, timing, arm, time.perf_counter() - t0)
            else:
                plan = plan_path(
                    self.robot,
                    w,
                    self.orientations_xyzw,
                    ik_config=self.ik_config,
                    timing_config=self.timing_config,
                    q_start=q_start,
                    collision=self.collision,
                    start_only=start_only,
                    q_seeds=q_seeds,
                )
                if plan.collision is not None:  # no reported number is asked of a candidate: keep no
                    # arrays for refining one (they are tens of MB on a dense path)
                    plan = replace(plan, collision=replace(plan.collision, refine=None))
                self._joints[where] = plan
                if len(self._joints) > _CACHE_SIZE:
                    self._joints.popitem(last=False)
            self._plans[key] = plan
            if len(self._plans) > _CACHE_SIZE:
                self._plans.popitem(last=False)
            return plan

    def __call__(self, original: ArrayLike, modified: ArrayLike) -> list[dict[str, Any]]:
        # both planned exactly as `gelato robot OUT.json` plans the result (no seed from another path;
        # the demonstrated joints where the sample has them, as OUT.json's original_joints), so that
        # the verdict here is the one the user gets there
        before = self.plan(original)
        after = self.plan(modified)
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
        records = [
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
        if after.collision is not None and before.collision is not None:
            arm = after.collision
            records.append(
                {
                    "kind": "arm_clearance",
                    "passed": arm.collision_free,
                    "measure": f"smallest distance of a {name} link, the hand or a finger to any object "
                    "over the motion, a certified lower bound (m)",
                    "before": before.collision.verdict_lower_bound_m,
                    "after": arm.verdict_lower_bound_m,
                    "threshold": arm.margin_m,
                    "rule": "after >= threshold",
                    "detail": "; ".join(c.sentence() for c in arm.contacts[:4])
                    + (f"; and {len(arm.contacts) - 4} more" if len(arm.contacts) > 4 else "")
                    + _at_the_start(arm),
                }
            )
        return records

    def linear_rows(
        self, modified: ArrayLike, activation_m: float = 0.02, aim_m: float = 0.01
    ) -> list[tuple[int, NDArray[np.float64], float]]:
        """Rows ``g · Δp_i >= lower`` for the certified stage where a link comes within the margin plus
        ``activation_m`` of an object on the arm's plan of ``modified (N, 4)``: ``(i, g (3,), lower)``
        with ``g`` the clearance's gradient in the TCP position (scene frame) and ``lower`` the
        clearance still missing, aimed ``aim_m`` beyond the margin (the linearisation through the IK
        is rough; see the module). The plan is the checks' own: seeded from the demonstrated joints
        where the checker has them for a path of this length."""
        if self.collision is None:
            return []
        plan = self.plan(modified)
        arm = plan.collision
        if arm is None:
            return []
        pin = require("pinocchio", "the arm's clearance rows")
        model, frame = self.robot._model, self.robot._tcp_frame
        data = self.robot.new_data()
        R_sb = self.robot.base.R_world_local
        margin = arm.margin_m
        rows: list[tuple[int, NDArray[np.float64], float]] = []
        near = {i for (i, _, _), (_, _, d) in arm.nearest.items() if d < margin + activation_m}
        for i in sorted(near | set(arm.waypoints_in_contact())):
            q = plan.ik.q_rad[i]
            J = pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
            to_q = np.linalg.pinv(J)[:, :3] @ R_sb.T  # TCP step (scene) -> joint step
            d_all, grads, _ = self.collision.distance_gradients(q, margin + activation_m)
            for d, grad in zip(d_all, grads, strict=True):
                g = grad @ to_q
                if float(g @ g) > 1e-12:
                    rows.append((i, g, margin + aim_m - d))
        return rows


def _at_the_start(arm: Any) -> str:
    """A note when a contact is at the first waypoint, where the robot is (a reshaping cannot move it:
    only the posture could have cleared it)."""
    first = sorted({c.object for c in arm.contacts if 0 in c.waypoints})
    if not first:
        return ""
    return f"; at the start (waypoint 0, where the robot is) the arm already meets {', '.join(first)}"


def robot_checks(
    robot: Any,
    orientations_xyzw: ArrayLike | None = None,
    entry: Any = None,
    scene: Any = None,
    original_joints: Any = None,
) -> RobotChecks:
    """The checker for ``robot``: a :class:`RobotChecks` (as is), a :class:`Robot`, a model name such as
    ``"panda"`` (its base from the sample's ``robot`` ``entry`` when given, else the scene origin), or a
    ``robot`` entry itself (``{"model", "base_position", "base_quaternion_xyzw"}``). With ``scene``
    the whole arm is judged against its objects (``arm_clearance``).

    ``original_joints`` are the demonstrated joints of a path recorded in joint space (the sample's
    :attr:`~gelato.sample.Sample.original_joints`, a :class:`~gelato.trajectory.JointPath` put in the
    robot's joint order by its names; or an ``(N, dof)`` array already in that order): every path of
    their N waypoints is planned from them, as ``gelato robot`` plans an OUT.json that carries them
    (:attr:`RobotChecks.seeds_rad`). A given :class:`RobotChecks` keeps its own seeds unless
    ``original_joints`` is given.

    Raises:
        InputError: an unknown model, a malformed entry, a name that contradicts the entry's model, or
            demonstrated joints whose names miss a joint of the robot or whose shape does not fit.
    """
    from collections.abc import Mapping

    from gelato.errors import InputError
    from gelato.robot.ik import rotations_from_quaternions_xyzw
    from gelato.robot.model import load_robot, robot_from_entry

    if isinstance(robot, RobotChecks):
        changes: dict[str, Any] = {}
        if scene is not None and robot.scene is not scene:
            changes["scene"] = scene
        if original_joints is not None:
            changes["seeds_rad"] = _seeds(original_joints, robot.robot)
        return replace(robot, **changes) if changes else robot  # a new one builds its collision anew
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
    seeds = None if original_joints is None else _seeds(original_joints, arm)
    return RobotChecks(arm, orientations, scene=scene, seeds_rad=seeds)


def _seeds(original_joints: Any, arm: Robot) -> NDArray[np.float64]:
    """``(N, dof)`` the demonstrated joints in ``arm``'s joint order: a JointPath's columns by their
    names (:meth:`~gelato.trajectory.JointPath.for_robot`), an array as it is."""
    reorder = getattr(original_joints, "for_robot", None)
    if callable(reorder):
        return np.asarray(reorder(arm.joint_names, "original_joints").positions_rad, dtype=np.float64)
    return np.asarray(original_joints, dtype=np.float64)
