"""The arm in the web viewer, without the page: the shown path planned as ``gelato robot`` plans it, the
arm's configuration at a time along it, the contacts at that time, and what the panel says.

:class:`ArmPlanner` plans a path of the session's scene with :func:`gelato.robot.plan_path` and the
arguments ``gelato robot`` gives it for a sample or an OUT.json: the arm of ``--robot`` placed by the
sample's ``robot`` entry (else at the scene origin), the sample's ``orientations_xyzw`` (else the gripper
pointing down, yaw free), its ``original_joints`` as per-waypoint seeds, and the scene's objects for the
whole arm's clearance. Nothing here solves IK itself.

:class:`ArmMotion` is one plan seen over time. Between two time stamps the joints move along the straight
line in joint space, the motion the arm's collision check judges between waypoints
(:mod:`gelato.robot.arm_geometry`), so the arm drawn between waypoints is the arm that was checked. A
contact (``link``, ``object``, ``waypoints``, ``clearance_m``, as JOINTS.json reports it) is shown while
the waypoint nearest in time is one of its waypoints.

:mod:`gelato.viz.viewer_arm` puts all this on the page.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import InputError
from gelato.viz.viewer_panel import escape_markdown

if TYPE_CHECKING:
    from gelato.robot.collision import Contact
    from gelato.robot.model import Robot
    from gelato.robot.plan import RobotPlan

__all__ = [
    "ArmMotion",
    "ArmPlanner",
    "arm_now_markdown",
    "arm_summary_markdown",
    "contact_label",
    "waypoint_ranges",
]

Array = NDArray[np.float64]

#: plans kept by a planner (undo / redo / a click in the history show a path planned before)
_CACHE_SIZE = 32


@dataclass(frozen=True)
class ArmMotion:
    """The arm along one path: a configuration per waypoint at its time stamp, and its contacts.

    Attributes:
        waypoints: ``(N, 4)`` the path planned, ``[x, y, z, v]``, scene frame (metres, m/s).
        times_s: ``(N,)`` the JointTrajectory's time stamps, seconds from the start (first 0, increasing).
        q_rad: ``(N, dof)`` joint positions, radians (the closest found where a waypoint is not reached).
        qd_radps: ``(N, dof)`` joint velocities at the time stamps (JOINTS.json's).
        reached: ``(N,)`` the waypoint is reached within the IK's tolerances (1 mm, 0.01 rad).
        position_error_m: ``(N,)`` distance between the TCP and the waypoint, metres.
        contacts: the link–object pairs closer than the margin, deepest first (JOINTS.json's
            ``contacts``); a self-collision names the other link as its ``object``.
        plan: the plan it was made from (its report, sentence and timing).
    """

    waypoints: Array
    times_s: Array
    q_rad: Array
    qd_radps: Array
    reached: NDArray[np.bool_]
    position_error_m: Array
    contacts: tuple[Contact, ...]
    plan: RobotPlan = field(repr=False, compare=False)

    @classmethod
    def from_plan(cls, plan: RobotPlan, waypoints: ArrayLike) -> ArmMotion:
        """The motion of ``plan`` (:func:`gelato.robot.plan_path`) of the path ``waypoints (N, 4)``."""
        contacts = () if plan.collision is None else plan.collision.measured_contacts()

        def frozen(values: ArrayLike, dtype: Any = np.float64) -> Any:
            out = np.array(values, dtype=dtype)
            out.setflags(write=False)
            return out

        return cls(
            waypoints=frozen(waypoints),
            times_s=frozen(plan.timing.times_s),
            q_rad=frozen(plan.ik.q_rad),
            qd_radps=frozen(plan.timing.velocities_radps),
            reached=frozen(plan.ik.reached, bool),
            position_error_m=frozen(plan.ik.position_error_m),
            contacts=tuple(contacts),
            plan=plan,
        )

    @property
    def duration_s(self) -> float:
        return float(self.times_s[-1])

    @property
    def unreachable_waypoints(self) -> list[int]:
        return [int(i) for i in np.flatnonzero(~self.reached)]

    def _segment(self, t_s: float) -> tuple[int, float]:
        """The segment ``i`` (waypoints ``i``, ``i + 1``) that holds time ``t_s`` (clipped to the motion),
        and the fraction of it done, in ``[0, 1]``."""
        t = float(np.clip(t_s, 0.0, self.duration_s))
        i = int(np.clip(np.searchsorted(self.times_s, t, side="right") - 1, 0, len(self.times_s) - 2))
        span = float(self.times_s[i + 1] - self.times_s[i])
        done = float(np.clip((t - self.times_s[i]) / span, 0.0, 1.0)) if span > 0 else 1.0
        return i, done

    def configuration_at(self, t_s: float) -> Array:
        """``(dof,)`` the joints at ``t_s`` seconds: the cubic Hermite curve through the time stamps'
        positions and velocities (what a trajectory controller runs, and what the collision check
        judges), the waypoint's own configuration at its time stamp."""
        from gelato.robot.hermite import hermite

        t = float(np.clip(t_s, 0.0, self.duration_s))
        return np.asarray(hermite(self.times_s, self.q_rad, self.qd_radps, [t])[0][0], dtype=np.float64)

    def waypoint_at(self, t_s: float) -> int:
        """The waypoint nearest in time to ``t_s``."""
        i, f = self._segment(t_s)
        return i if f < 0.5 else i + 1

    def contacts_at(self, t_s: float) -> tuple[Contact, ...]:
        """The contacts whose waypoints hold the waypoint nearest in time to ``t_s``, deepest first."""
        k = self.waypoint_at(t_s)
        return tuple(c for c in self.contacts if k in c.waypoints)


class ArmPlanner:
    """Plans paths in one scene for one arm, as ``gelato robot`` plans a sample or an OUT.json.

    Args:
        robot: the arm, its base placed (:func:`gelato.robot.load_robot`, :func:`gelato.sample.robot_for`).
        scene: the objects the whole arm is judged against (:class:`gelato.scene.Scene`).
        orientations_xyzw: ``(N, 4)`` the tool's orientations (scene frame), or None: pointing down.
        seeds_rad: ``(N, dof)`` the demonstrated joints to start the IK from (a path recorded in joint
            space), or None.

    Raises:
        InputError: the robot's base lies inside an object (:meth:`ArmCollision.validate_base`).
    """

    def __init__(
        self,
        robot: Robot,
        scene: Any,
        orientations_xyzw: ArrayLike | None = None,
        seeds_rad: ArrayLike | None = None,
    ) -> None:
        from gelato.robot.collision import ArmCollision

        self.robot = robot
        self.scene = scene
        self.orientations_xyzw = None if orientations_xyzw is None else np.asarray(orientations_xyzw, float)
        self.seeds_rad = None if seeds_rad is None else np.asarray(seeds_rad, dtype=np.float64)
        # `gelato robot` judges the arm against the file's objects when it has some
        self.collision = ArmCollision(robot, scene) if scene is not None and len(scene) else None
        if self.collision is not None:
            self.collision.validate_base()
        self._plans: OrderedDict[bytes, ArmMotion] = OrderedDict()
        self._lock = threading.Lock()

    @classmethod
    def from_sample(
        cls, robot_name: str, data: Mapping[str, Any], scene: Any, source: str = "the sample"
    ) -> ArmPlanner:
        """The planner of ``--robot robot_name`` for a sample's JSON ``data`` (its ``robot`` entry,
        ``orientations_xyzw`` and ``original_joints``, read as ``gelato robot`` reads them).

        Raises:
            InputError: an unknown robot name, a robot entry of another model, a malformed entry.
        """
        from gelato.sample import orientations_from_data, original_joints_from_data, robot_for
        from gelato.scene.io import robot_entry_from_dict

        arm = robot_for(robot_name, robot_entry_from_dict(data, source), source)
        if arm is None:  # robot_for returns None only without a name and without an entry
            raise InputError(f"{source}: name the arm to draw, e.g. --robot panda")
        rows = data.get("trajectory")
        n = len(rows) if isinstance(rows, list) else 0
        orientations = orientations_from_data(data, n, source)
        joints = original_joints_from_data(data, n, source)
        seeds = None
        if joints is not None:
            seeds = joints.for_robot(arm.joint_names, f"{source}: original_joints").positions_rad
        return cls(arm, scene, orientations, seeds)

    @classmethod
    def from_session(cls, robot_name: str, session: Any) -> ArmPlanner:
        """The planner for a :class:`gelato.session.Session`'s sample and scene."""
        return cls.from_sample(robot_name, session.sample, session.scene, "the session's sample")

    def plan(self, waypoints: ArrayLike) -> ArmMotion:
        """The arm's motion along ``waypoints (N, 4)`` (cached per path).

        Raises:
            InputError: the path is not ``(N, 4)`` with N >= 2, or the sample's orientations or seeds
                are not one per waypoint of it.
        """
        from gelato.robot.plan import plan_path

        w = np.ascontiguousarray(waypoints, dtype=np.float64)
        key = w.tobytes() + str(w.shape).encode()
        with self._lock:
            motion = self._plans.get(key)
            if motion is not None:
                self._plans.move_to_end(key)
                return motion
            seeds = self.seeds_rad if self.seeds_rad is not None and len(self.seeds_rad) == len(w) else None
            plan = plan_path(self.robot, w, self.orientations_xyzw, collision=self.collision, q_seeds=seeds)
            motion = ArmMotion.from_plan(plan, w)
            self._plans[key] = motion
            if len(self._plans) > _CACHE_SIZE:
                self._plans.popitem(last=False)
            return motion


# -- what the panel says --------------------------------------------------------------------------
def waypoint_ranges(indices: Any, most: int = 6) -> str:
    """``[3, 4, 5, 9]`` as ``3–5, 9`` (at most ``most`` runs, then ``…``)."""
    runs: list[list[int]] = []
    for i in sorted(int(k) for k in indices):
        if runs and i == runs[-1][1] + 1:
            runs[-1][1] = i
        else:
            runs.append([i, i])
    text = ", ".join(f"{a}" if a == b else f"{a}–{b}" for a, b in runs[:most])
    return text + (", …" if len(runs) > most else "")


def _mm(value_m: float) -> str:
    return f"{value_m * 1e3:.1f} mm".replace("-", "−")


def contact_label(contact: Contact) -> str:
    """``panda_hand ↔ red bottle, −55.2 mm``: the link, the object and the clearance (negative: inside)."""
    return f"{contact.link} ↔ {contact.object}, {_mm(contact.clearance_m)}"


def arm_summary_markdown(motion: ArmMotion) -> str:
    """What the panel says about the arm on the shown path: reach, joint limits, time, every contact."""
    plan, n = motion.plan, len(motion.times_s)
    lines = [f"**Arm: {escape_markdown(plan.robot.name)}** · {n} waypoints in {motion.duration_s:.2f} s"]
    missed = motion.unreachable_waypoints
    if missed:
        off = _mm(float(motion.position_error_m.max()))
        lines.append(
            f"- ✗ the arm cannot reach {len(missed)} of {n} waypoints ({waypoint_ranges(missed)}; off by up "
            f"to {off}): it is drawn at the closest configurations found"
        )
    else:
        error_mm = 1e3 * float(motion.position_error_m.max())
        lines.append(f"- ✓ every waypoint reached (max error {error_mm:.3f} mm)")
    ik, timing = plan.ik, plan.timing
    mark = "✓" if plan.within_joint_limits else "✗"
    lines.append(f"- {mark} smallest joint margin {ik.min_joint_margin_rad:.3f} rad")
    if timing.time_scaled:
        lines.append(
            f"- time stretched from {timing.asked_duration_s:.3g} s to {timing.duration_s:.3g} s to keep "
            "the joint limits"
        )
    if plan.collision is None:
        lines.append("- no objects: the arm is not checked for contacts")
    elif not motion.contacts:
        lines.append(f"- ✓ {escape_markdown(plan.collision.sentence())}")
    else:
        count = len(motion.contacts)
        plural = "s" if count != 1 else ""
        lines.append(f"- ✗ {count} contact{plural} (at their waypoints the link red, the object amber):")
        for c in motion.contacts:
            t = motion.times_s[list(c.waypoints)]
            lines.append(
                f"  - {escape_markdown(contact_label(c))} at waypoints {waypoint_ranges(c.waypoints)} "
                f"({t.min():.2f}–{t.max():.2f} s)"
            )
    return "\n".join(lines)


def arm_now_markdown(motion: ArmMotion, t_s: float) -> str:
    """The line under the slider: the time, the waypoint nearest to it, and the contacts there."""
    t = float(np.clip(t_s, 0.0, motion.duration_s))
    k = motion.waypoint_at(t)
    head = f"**t = {t:.2f} s** of {motion.duration_s:.2f} s · waypoint {k} of {len(motion.times_s) - 1}"
    if not motion.reached[k]:
        head += f" · ✗ not reached (off by {_mm(float(motion.position_error_m[k]))})"
    contacts = motion.contacts_at(t)
    if not contacts:
        return head + (" · no contact" if motion.plan.collision is not None else "")
    return head + "\n\n" + "\n".join(f"- ⚠ **{escape_markdown(contact_label(c))}**" for c in contacts)
