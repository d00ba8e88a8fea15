"""Running a joint trajectory on a simulated arm: MuJoCo, position-controlled joints, contacts, tracking.

:func:`simulate` takes a :class:`JointCommand` — JOINTS.json's points (positions and velocities at
their time stamps), or a :class:`gelato.robot.RobotPlan` — and runs it on the MuJoCo model of
:mod:`gelato.robot.sim_model` (the same URDF, the scene's objects as static bodies). It returns a
:class:`SimResult`: whether the arm completed the motion, how far the simulated TCP was from the
commanded one, and every link that touched an object (or another link).

**The command between the points** is the cubic Hermite curve through the points' positions and
velocities (what a ROS ``joint_trajectory_controller`` interpolates when accelerations are left
empty); for segment ``i`` of length ``h = t_{i+1} − t_i`` and ``s = (t − t_i)/h``::

    q(t) = (2s³ − 3s² + 1) q_i + (s³ − 2s² + s) h q̇_i + (−2s³ + 3s²) q_{i+1} + (s³ − s²) h q̇_{i+1}

with ``q̇(t)`` and ``q̈(t)`` its derivatives. Points without velocities get those of the clamped cubic
spline through the positions (at rest at both ends).

**The controller** (per joint, every step ``Δt``): MuJoCo position actuators exert
``τ = k_p (u − q) − k_v q̇`` (clamped at the URDF's effort limit), and the set point carries the
feed-forward::

    u = q_ref + (τ_ff + k_v q̇_ref) / k_p   ⇒   τ = k_p (q_ref − q) + k_v (q̇_ref − q̇) + τ_ff

``τ_ff`` is the model's inverse dynamics along the command, ``τ_ff = M(q_ref) q̈_ref + c(q_ref, q̇_ref)
+ g(q_ref)`` (``mj_inverse`` on a copy of the model without contacts), so on the command the PD terms
are zero and only the integration error and contacts leave it (``feedforward="inverse_dynamics"``);
``"gravity"`` keeps only ``g(q_ref)``; ``"none"`` is the PD alone. The gains default to the joint
impedance of libfranka's example controllers (``k_p = 600, 600, 600, 600, 250, 150, 50`` N·m/rad,
``k_v = 50, 50, 50, 50, 30, 25, 15`` N·m·s/rad).

**Tracking error**: ``|p(q_sim(t)) − p(q_ref(t))|`` at every step, both TCPs by gelato's forward kinematics
(:meth:`gelato.robot.Robot.fk`, not MuJoCo's). **Contacts**: every MuJoCo contact with a negative
distance (penetration) between a link and an object, or between two links the SRDF lets meet; per
link and object the first and last time and the deepest penetration.
"""

from __future__ import annotations

import copy
import logging
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import InputError, ValidationError
from gelato.robot.hermite import hermite
from gelato.robot.model import Robot
from gelato.robot.sim_model import SimModel, build_sim_model, import_mujoco

__all__ = [
    "FEEDFORWARDS",
    "JointCommand",
    "SimConfig",
    "SimContact",
    "SimResult",
    "command_from_dict",
    "simulate",
]

logger = logging.getLogger(__name__)

Array = NDArray[np.float64]

#: the feed-forward terms the controller can add to its PD (see the module).
FEEDFORWARDS = ("inverse_dynamics", "gravity", "none")

#: how far a commanded joint may lie outside its position limits before the file is refused, radians
#: (as for recordings: a little past them is an encoder's reading; far past them, degrees or another arm).
LIMIT_SLACK_RAD = 0.1


@dataclass(frozen=True)
class SimConfig:
    """Options of :func:`simulate` (units in the names).

    Attributes:
        timestep_s: the physics and control step (Franka's controllers run at 1 kHz).
        kp_nm_per_rad, kv_nms_per_rad: ``(dof,)`` the joints' stiffness and damping.
        feedforward: one of :data:`FEEDFORWARDS`.
        tracking_tolerance_m: the TCP must stay this close to the commanded one (SIM.json's verdict).
        contact_forces: False: contacts are found but push nothing — the arm passes through objects as
            a kinematic replay would, and every link inside one is reported (a diagnostic: with True,
            the default, a link that hits an object is stopped and what lies behind is never reached).
    """

    timestep_s: float = 0.001
    kp_nm_per_rad: tuple[float, ...] = (600.0, 600.0, 600.0, 600.0, 250.0, 150.0, 50.0)
    kv_nms_per_rad: tuple[float, ...] = (50.0, 50.0, 50.0, 50.0, 30.0, 25.0, 15.0)
    feedforward: str = "inverse_dynamics"
    tracking_tolerance_m: float = 0.005
    contact_forces: bool = True

    def __post_init__(self) -> None:
        if not 0.0 < self.timestep_s <= 0.01:
            raise ValidationError("SimConfig.timestep_s must be in (0, 0.01] s")
        if self.feedforward not in FEEDFORWARDS:
            raise ValidationError(
                f"unknown feed-forward {self.feedforward!r}; feed-forwards: {', '.join(FEEDFORWARDS)}"
            )
        if min(self.kp_nm_per_rad) <= 0.0 or min(self.kv_nms_per_rad) < 0.0:
            raise ValidationError("SimConfig gains: kp must be positive and kv not negative")
        if self.tracking_tolerance_m <= 0.0:
            raise ValidationError("SimConfig.tracking_tolerance_m must be positive")


@dataclass(frozen=True)
class JointCommand:
    """A joint trajectory to run: positions and velocities at time stamps, in the robot's joint order.

    Attributes:
        times_s: ``(N,)`` seconds from the start, non-decreasing, the last after the first.
        positions_rad: ``(N, dof)``.
        velocities_radps: ``(N, dof)``.
    """

    times_s: Array
    positions_rad: Array
    velocities_radps: Array

    def __post_init__(self) -> None:
        t = np.array(self.times_s, dtype=np.float64).reshape(-1)
        q = np.array(self.positions_rad, dtype=np.float64)
        qd = np.array(self.velocities_radps, dtype=np.float64)
        if q.ndim != 2 or len(q) != len(t) or qd.shape != q.shape or len(t) < 2:
            raise ValidationError(
                f"a joint command needs (N, dof) positions and velocities and N >= 2 stamps, got "
                f"{q.shape}, {qd.shape} and {t.shape}"
            )
        if np.any(np.diff(t) < 0.0) or t[-1] <= t[0] or not np.isfinite(t).all():
            raise ValidationError(
                "a joint command's time stamps must be finite, non-decreasing, not all equal"
            )
        for name, value in (("times_s", t - t[0]), ("positions_rad", q), ("velocities_radps", qd)):
            value.setflags(write=False)
            object.__setattr__(self, name, value)

    @property
    def duration_s(self) -> float:
        return float(self.times_s[-1])

    @classmethod
    def from_plan(cls, plan: Any) -> JointCommand:
        """The joint trajectory of a :class:`gelato.robot.RobotPlan` (what JOINTS.json holds)."""
        return cls(plan.timing.times_s, plan.ik.q_rad, plan.timing.velocities_radps)

    @classmethod
    def from_positions(cls, times_s: ArrayLike, positions_rad: ArrayLike) -> JointCommand:
        """Positions alone: the velocities of the clamped cubic spline through them (at rest at both ends;
        repeated stamps keep their first position)."""
        from scipy.interpolate import CubicSpline

        t = np.asarray(times_s, dtype=np.float64).reshape(-1)
        q = np.asarray(positions_rad, dtype=np.float64)
        keep = np.concatenate([[True], np.diff(t) > 0.0])
        if keep.sum() < 2:
            raise ValidationError("a joint command needs two distinct time stamps")
        spline = CubicSpline(t[keep], q[keep], bc_type="clamped", axis=0)
        return cls(t, q, spline(t, 1))

    def sample(self, times_s: ArrayLike) -> tuple[Array, Array, Array]:
        """``q (K, dof)``, ``q̇``, ``q̈`` of the cubic Hermite command at ``times_s (K,)`` (clamped to the
        command's span: at rest neither before nor after, but held at its ends)."""
        return hermite(self.times_s, self.positions_rad, self.velocities_radps, times_s)


def _finite_rows(rows: list[Any], width: int) -> bool:
    return all(
        isinstance(r, list) and len(r) == width and all(isinstance(v, int | float) for v in r) for r in rows
    )


def command_from_dict(data: Any, robot: Robot, source: str = "joint trajectory") -> JointCommand:
    """The :class:`JointCommand` of a JOINTS.json (the JointTrajectory layout ``gelato robot`` writes).

    Joints are matched by name (every joint of the robot must be there; others, such as the fingers,
    are ignored). The points' ``velocities`` are used when every point has one per joint, else the
    clamped spline's (:meth:`JointCommand.from_positions`).

    Raises:
        InputError: not a joint trajectory, the robot's joints missing, malformed points or stamps
            (:func:`gelato.trajectory.joints.joint_path_from_dict`), or a position far outside the
            joint limits (radians expected).
    """
    from gelato.trajectory.joints import joint_path_from_dict

    path = joint_path_from_dict(data, source)
    joints = path.for_robot(robot.joint_names, source)
    q = joints.positions_rad
    lower = np.asarray(robot.limits.lower_rad) - LIMIT_SLACK_RAD
    upper = np.asarray(robot.limits.upper_rad) + LIMIT_SLACK_RAD
    outside = (q < lower) | (q > upper)
    if outside.any():
        i, j = (int(a) for a in np.argwhere(outside)[0])
        raise InputError(
            f"{source}: point {i} has {robot.joint_names[j]} at {q[i, j]:.4g} rad, outside its limits "
            f"[{robot.limits.lower_rad[j]:.4g}, {robot.limits.upper_rad[j]:.4g}] rad of the {robot.name}; "
            "joint positions are radians"
        )
    points = data["points"]
    velocities = [p.get("velocities") if isinstance(p, Mapping) else None for p in points]
    if _finite_rows(velocities, len(path.joint_names)):
        columns = [path.joint_names.index(n) for n in robot.joint_names]
        qd = np.asarray(velocities, dtype=np.float64)[:, columns]
        if np.isfinite(qd).all():
            return JointCommand(joints.times_s, q, qd)
    return JointCommand.from_positions(joints.times_s, q)


@dataclass(frozen=True)
class SimContact:
    """A link touching an object (or another link) during the simulation.

    Attributes:
        link: the robot link (``panda_hand``), as gelato's whole-arm reports name it.
        object: the scene object, or the other link of a self-collision.
        time_s: when the touch began (the first step with a penetration), seconds.
        until_s: the last step with a penetration.
        depth_m: the deepest penetration, metres (positive).
    """

    link: str
    object: str
    time_s: float
    until_s: float
    depth_m: float

    def to_dict(self) -> dict[str, Any]:
        return {
            "link": self.link,
            "object": self.object,
            "time_s": round(self.time_s, 6),
            "depth_m": round(self.depth_m, 6),
            "until_s": round(self.until_s, 6),
        }


@dataclass(frozen=True)
class SimResult:
    """What the simulated arm did.

    Attributes:
        completed: the simulation ran to the command's last time stamp with a finite state and the TCP
            ended within the tracking tolerance of the last commanded one.
        duration_s: the command's duration (simulated time).
        times_s: ``(K,)`` the step times.
        q_rad: ``(K, dof)`` the simulated joints at those times.
        q_ref_rad: ``(K, dof)`` the commanded joints at those times.
        tcp_error_m: ``(K,)`` ``|p(q) − p(q_ref)|``, gelato's forward kinematics.
        contacts: per link and object, the first to touch first.
        torque_nm: ``(K, dof)`` the actuators' torques.
        torque_limit_nm: ``(dof,)``.
        config: the options used.
        wall_s: wall time of the stepping loop.
        drawn: what the model draws for the robot (``"visual meshes"`` or ``"collision meshes"``).
        diverged: the physics went unstable (MuJoCo's bad-acceleration warning or a non-finite state).
    """

    completed: bool
    duration_s: float
    times_s: Array = field(repr=False)
    q_rad: Array = field(repr=False)
    q_ref_rad: Array = field(repr=False)
    tcp_error_m: Array = field(repr=False)
    contacts: tuple[SimContact, ...]
    torque_nm: Array = field(repr=False)
    torque_limit_nm: Array = field(repr=False)
    config: SimConfig
    wall_s: float
    drawn: str = "collision meshes"
    diverged: bool = False

    @property
    def tracking_error_max_m(self) -> float:
        return float(self.tcp_error_m.max())

    @property
    def tracking_error_rms_m(self) -> float:
        return float(np.sqrt(np.mean(self.tcp_error_m**2)))

    @property
    def realtime_factor(self) -> float:
        """Simulated seconds per wall second of the stepping loop."""
        return self.duration_s / max(self.wall_s, 1e-9)

    @property
    def success(self) -> bool:
        """Exit 0 of ``gelato simulate``: completed, tracked within the tolerance, nothing touched."""
        return (
            self.completed
            and self.tracking_error_max_m <= self.config.tracking_tolerance_m
            and not self.contacts
        )

    def to_dict(self) -> dict[str, Any]:
        """SIM.json: the contract's keys first, then the details."""
        ratio = np.abs(self.torque_nm).max(axis=0) / self.torque_limit_nm if len(self.torque_nm) else [0.0]
        return {
            "completed": self.completed,
            "duration_s": round(self.duration_s, 6),
            "tracking_error_max_m": round(self.tracking_error_max_m, 7),
            "tracking_error_rms_m": round(self.tracking_error_rms_m, 7),
            "contacts": [c.to_dict() for c in self.contacts],
            "tracking_tolerance_m": self.config.tracking_tolerance_m,
            "final_error_m": round(float(self.tcp_error_m[-1]), 7),
            "joint_error_max_rad": round(float(np.abs(self.q_rad - self.q_ref_rad).max()), 7),
            "torque_ratio_max": round(float(np.max(ratio)), 4),
            "diverged": self.diverged,
            "realtime_factor": round(self.realtime_factor, 2),
            "wall_s": round(self.wall_s, 4),
            "timestep_s": self.config.timestep_s,
            "controller": f"PD position actuators + {self.config.feedforward.replace('_', ' ')} feed-forward"
            if self.config.feedforward != "none"
            else "PD position actuators",
            "kp_nm_per_rad": list(self.config.kp_nm_per_rad),
            "kv_nms_per_rad": list(self.config.kv_nms_per_rad),
            "drawn": self.drawn,
        }

    def sentence(self) -> str:
        """One line for a terminal."""
        track = (
            f"the TCP stayed within {self.tracking_error_max_m * 1e3:.3g} mm of the commanded one "
            f"(RMS {self.tracking_error_rms_m * 1e3:.3g} mm) over {self.duration_s:.3g} s"
        )
        head = track if self.completed else f"the arm did not complete the motion: {track}"
        if self.diverged:
            head = f"the simulation went unstable at {self.duration_s:.3g} s"
        if not self.contacts:
            return f"{head}; nothing touched"
        shown = "; ".join(
            f"{c.link} touched {c.object} at {c.time_s:.2f} s ({c.depth_m * 1e3:.1f} mm deep)"
            for c in self.contacts[:3]
        )
        more = f" and {len(self.contacts) - 3} more" if len(self.contacts) > 3 else ""
        return f"{head}; {shown}{more}"


def _feedforward(mj: Any, model: Any, config: SimConfig, q: Array, qd: Array, qdd: Array, adr: Any) -> Array:
    """``(K, dof)`` ``τ_ff`` along the command (see the module), on a copy of the model without contacts
    or other constraints (the command's own torques, not the scene's)."""
    out = np.zeros_like(q)
    if config.feedforward == "none":
        return out
    free = copy.deepcopy(model)
    free.opt.disableflags |= int(mj.mjtDisableBit.mjDSBL_CONTACT) | int(mj.mjtDisableBit.mjDSBL_CONSTRAINT)
    data = mj.MjData(free)
    gravity_only = config.feedforward == "gravity"
    for k in range(len(q)):
        data.qpos[adr] = q[k]
        data.qvel[adr] = 0.0 if gravity_only else qd[k]
        data.qacc[adr] = 0.0 if gravity_only else qdd[k]
        mj.mj_inverse(free, data)
        out[k] = data.qfrc_inverse[adr]
    return out


def _record(sm: SimModel, data: Any, time_s: float, events: dict[tuple[str, str], list[float]]) -> None:
    """Add the penetrating contacts of ``data`` to ``events`` (``(link, object) -> [first s, last s,
    deepest m]``)."""
    dist = data.contact.dist
    for c in np.flatnonzero(dist < 0.0):
        g1, g2 = data.contact.geom[c]
        names = sm.contact_names(int(g1), int(g2))
        if names is None:
            continue
        depth = -float(dist[c])
        seen = events.get(names)
        if seen is None:
            events[names] = [time_s, time_s, depth]
        else:
            seen[1], seen[2] = time_s, max(seen[2], depth)


def _contacts(events: dict[tuple[str, str], list[float]]) -> tuple[SimContact, ...]:
    found = [SimContact(link, obj, t0, t1, depth) for (link, obj), (t0, t1, depth) in events.items()]
    return tuple(sorted(found, key=lambda c: (c.time_s, -c.depth_m)))


def simulate(
    robot: Robot,
    scene: Any,
    command: JointCommand,
    config: SimConfig | None = None,
    *,
    sim_model: SimModel | None = None,
) -> SimResult:
    """Run ``command`` on the simulated arm among the objects of ``scene``.

    Args:
        robot: the arm, its base placed (:func:`gelato.robot.robot_from_entry`).
        scene: a :class:`gelato.scene.Scene` with at least one object.
        command: the joint trajectory (:meth:`JointCommand.from_plan`, :func:`command_from_dict`).
        config: options.
        sim_model: a model already built for this robot, scene and gains (:func:`build_sim_model`).

    Returns:
        :class:`SimResult`; ``result.to_dict()`` is SIM.json.
    """
    config = config or SimConfig()
    mj = import_mujoco()
    if command.positions_rad.shape[1] != robot.dof:
        raise InputError(
            f"the joint command has {command.positions_rad.shape[1]} joints; the {robot.name} has {robot.dof}"
        )
    sm = sim_model or build_sim_model(
        robot, scene, config.kp_nm_per_rad, config.kv_nms_per_rad, config.timestep_s
    )
    model, adr = sm.model, sm.qpos_adr
    dt = float(model.opt.timestep)
    n_steps = int(np.ceil(command.duration_s / dt - 1e-9))
    times = np.minimum(np.arange(n_steps + 1) * dt, command.duration_s)
    q_ref, qd_ref, qdd_ref = command.sample(times)
    tau_ff = _feedforward(mj, model, config, q_ref, qd_ref, qdd_ref, adr)
    setpoint = q_ref + (tau_ff + sm.kv_nms_per_rad * qd_ref) / sm.kp_nm_per_rad
    data = mj.MjData(model)
    data.qpos[adr], data.qvel[adr] = q_ref[0], qd_ref[0]
    mj.mj_forward(model, data)
    q_log = np.empty_like(q_ref)
    q_log[0] = data.qpos[adr]
    torque = np.zeros((n_steps, robot.dof))
    events: dict[tuple[str, str], list[float]] = {}
    diverged = False
    bad_acc = int(mj.mjtWarning.mjWARN_BADQACC)
    no_contact = int(mj.mjtDisableBit.mjDSBL_CONTACT)
    flags = int(model.opt.disableflags)
    steps_run = 0
    t0 = time.perf_counter()
    try:
        if not config.contact_forces:
            model.opt.disableflags = flags | no_contact
        for k in range(n_steps):
            data.ctrl[:] = setpoint[k]
            mj.mj_step(model, data)
            at = times[k]  # mj_step found the contacts of the state it started from
            if not config.contact_forces:  # stepped without contacts: find those of the new state
                model.opt.disableflags = flags
                mj.mj_kinematics(model, data)
                mj.mj_collision(model, data)
                model.opt.disableflags = flags | no_contact
                at = times[k + 1]
            if data.ncon:
                _record(sm, data, float(at), events)
            q_log[k + 1] = data.qpos[adr]
            torque[k] = data.actuator_force
            steps_run = k + 1
            if data.warning[bad_acc].number > 0 or not np.isfinite(q_log[k + 1]).all():
                diverged = True
                break
    finally:
        model.opt.disableflags = flags
    wall = time.perf_counter() - t0
    q_sim, q_cmd = q_log[: steps_run + 1], q_ref[: steps_run + 1]
    p_sim, _ = robot.fk(q_sim)
    p_cmd, _ = robot.fk(q_cmd)
    error = np.linalg.norm(p_sim - p_cmd, axis=1)
    if diverged:
        logger.warning("the simulation went unstable at %.3f s", times[steps_run])
        error = np.where(np.isfinite(error), error, np.inf)
    completed = (not diverged) and steps_run == n_steps and float(error[-1]) <= config.tracking_tolerance_m
    return SimResult(
        completed=completed,
        duration_s=float(times[steps_run]),
        times_s=times[: steps_run + 1],
        q_rad=q_sim,
        q_ref_rad=q_cmd,
        tcp_error_m=error,
        contacts=_contacts(events),
        torque_nm=torque[:steps_run],
        torque_limit_nm=sm.torque_limit_nm,
        config=config,
        wall_s=wall,
        drawn=sm.drawn,
        diverged=diverged,
    )
