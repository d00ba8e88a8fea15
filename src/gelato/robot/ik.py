"""Inverse kinematics along a path: one configuration per waypoint, continuous, inside the joint limits.

Each waypoint is a damped least-squares (Levenberg–Marquardt) solve on pinocchio's forward kinematics
and frame Jacobian, warm-started from the previous waypoint's solution. One iteration, with ``J`` the
TCP Jacobian in the base frame (``J_v`` linear, ``J_w`` angular rows), reads

    A = [J_v; w_R · B J_w],   e = [p* − p; w_R · B r],   λ = ‖e‖² + λ_min           (Sugihara 2011)
    Δq = (AᵀA + λI)⁻¹ Aᵀ e + (I − (AᵀA + λI)⁻¹ AᵀA) · (−k (q − q_mid) / h²)

where ``r`` is the rotation vector from the TCP's orientation to the target's, ``w_R`` the orientation
weight (metres per radian), ``q_mid`` and ``h`` the middle and half-width of each joint's range and ``k``
the limit-avoidance gain: the second term moves the arm towards the middle of its ranges inside the
null space of the task, so it never pulls the tool off the path. With the gripper pointing down (no
orientation given) the task keeps only the TCP's z axis: ``r = angle · (z × z*) / ‖z × z*‖`` and ``B``
holds the TCP's own x and y axes, so the yaw about z is free — the two redundant directions (the
elbow's self-motion and that yaw) are left to the limit avoidance, which keeps joint 7 off its stops.

Limits are hard bounds: after each step, a joint that would leave the box
``[lower + margin, upper − margin] ∩ [q_prev − max_step, q_prev + max_step]`` is clamped there and the
step is solved again for the others (``q_prev`` is the previous waypoint's solution). The second box is
what keeps neighbouring waypoints on one branch of the inverse kinematics: no joint moves more than
``max_joint_step_rad`` between them, so a wrist or elbow flip cannot happen between two waypoints.

The first waypoint is solved from a few seeds (the home pose turned towards it, the home pose, an
elbow-high and an elbow-low variant); the path is followed from the best, and when a waypoint is not
reached the next seeds are tried too, keeping the path that reaches the most waypoints. When no seed
reaches the first waypoint (a path that starts out of reach), the path is anchored at the first of a
few evenly spaced waypoints that one reaches and followed from there to both ends.

Where that path still misses waypoints, :func:`_recover` re-seeds there (following on from a
stretched-out arm after a stretch out of reach left reachable waypoints missed): each missed run is
followed backwards from the reached waypoint after it, and each waypoint still missed is solved afresh
from the seeds and followed from there both ways; a waypoint reached stays reached, and the joint-step
bound holds between all neighbours. A path reached everywhere never runs it.

With ``q_seeds`` (one configuration per waypoint: the demonstrated joints of a path recorded in joint
space), each waypoint starts from its own seed and the null-space term pulls towards the seed instead
of the middle of the ranges (:func:`_follow_seeds`): where the path is where the demonstration had it,
the seed reaches it at once and is kept as it is; where the path moved, the solution is the least joint
motion from the seed that reaches it, so the arm leaves the demonstrated posture smoothly and comes back
to it. The seeded path is kept unless the path solved without seeds misses fewer waypoints, or as many
with fewer in contact — so seeding never makes a plan fail that succeeds without it.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import InputError, ValidationError
from gelato.geometry.transforms import QUATERNION_NORM_TOLERANCE
from gelato.robot._deps import require
from gelato.robot.kernels import lm_iteration
from gelato.robot.model import Robot

__all__ = ["IKConfig", "PathIK", "rotations_from_quaternions_xyzw", "solve_path"]


@dataclass(frozen=True)
class IKConfig:
    """Options of :func:`solve_path` (units in the names).

    Attributes:
        position_tolerance_m: a waypoint's iterations stop below this position error.
        orientation_tolerance_rad: ... and below this orientation error.
        reach_tolerance_m: a waypoint counts as reached within this position error (contract: 1 mm).
        reach_orientation_tolerance_rad: ... and within this orientation error.
        joint_margin_rad: distance kept from every joint position limit (a hard bound).
        max_joint_step_rad: largest change of any joint between neighbouring waypoints (a hard bound).
        max_iteration_step_rad: largest change of any joint in one iteration (a trust region).
        iterations: iterations per waypoint at most.
        first_iterations: iterations for the first waypoint, from each seed.
        orientation_weight_m_per_rad: ``w_R``: one radian of orientation error weighs like this many metres.
        damping: ``λ_min``, the smallest damping of the least-squares step.
        limit_gain: ``k``, the pull towards the middle of the joint ranges (null space only).
        restarts: further seeds tried when a path from the best one misses a waypoint.
        anchors: waypoints (evenly spaced) tried as the start when no seed reaches the first one.
        avoid_passes: with a scene (collision-aware IK), how many times the path is followed again
            with the collision avoidance where the arm came too close (0: never).
        avoid_iterations: null-space iterations of the avoidance at each such waypoint.
        avoid_activation_m: links closer than the margin plus this are pushed away.
        avoid_window: waypoints on each side of a contact that are pushed too.
    """

    position_tolerance_m: float = 1e-5
    orientation_tolerance_rad: float = 1e-4
    reach_tolerance_m: float = 1e-3
    reach_orientation_tolerance_rad: float = 0.01
    joint_margin_rad: float = 0.05
    max_joint_step_rad: float = 0.5
    max_iteration_step_rad: float = 0.3
    iterations: int = 40
    first_iterations: int = 150
    orientation_weight_m_per_rad: float = 0.5
    damping: float = 1e-6
    limit_gain: float = 0.1
    restarts: int = 3
    anchors: int = 8
    avoid_passes: int = 1
    avoid_iterations: int = 6
    avoid_activation_m: float = 0.02
    avoid_window: int = 3

    def __post_init__(self) -> None:
        for name in (
            "position_tolerance_m",
            "orientation_tolerance_rad",
            "reach_tolerance_m",
            "reach_orientation_tolerance_rad",
            "max_joint_step_rad",
            "max_iteration_step_rad",
            "orientation_weight_m_per_rad",
            "damping",
        ):
            if not getattr(self, name) > 0:
                raise ValidationError(f"IKConfig.{name} must be positive")
        if (
            min(self.joint_margin_rad, self.limit_gain, self.restarts, self.anchors) < 0
            or min(self.avoid_passes, self.avoid_iterations, self.avoid_activation_m, self.avoid_window) < 0
        ):
            raise ValidationError(
                "IKConfig.joint_margin_rad, limit_gain, restarts, anchors and the avoid_* options "
                "must not be negative"
            )
        if self.iterations < 1 or self.first_iterations < 1:
            raise ValidationError("IKConfig.iterations and first_iterations must be at least 1")


@dataclass(frozen=True)
class PathIK:
    """One configuration per waypoint and how well it does.

    Attributes:
        q_rad: ``(N, dof)`` joint positions, radians (the closest found where a waypoint is not reached).
        position_error_m: ``(N,)`` distance between the TCP and the waypoint, metres.
        orientation_error_rad: ``(N,)`` angle between the TCP's orientation and the asked one (pointing
            down: the angle between the TCP's z axis and the base's −z).
        joint_margin_rad: ``(N,)`` smallest distance of any joint to its position limit, radians.
        reached: ``(N,)`` within both reach tolerances.
        pointing_down: no orientations were given; the gripper points down, its yaw free.
        seed: which seed the path was followed from (0 = the home pose turned towards the start).
        start_waypoint: the waypoint it was followed from (0 unless no seed reaches the first one).
        iterations: iterations over the whole path (all seeds tried).
        elapsed_s: wall time.
        clearance: with a collision model, the arm's :class:`~gelato.robot.collision.ArmClearance` for
            ``q_rad`` (what the collision-aware passes last measured).
        seeds_rad: ``(N, dof)`` the per-waypoint seeds it was solved from (``q_seeds``: a demonstrated
            posture), or None; ``seed`` is then −1 where the seeded path was kept.
    """

    q_rad: NDArray[np.float64]
    position_error_m: NDArray[np.float64]
    orientation_error_rad: NDArray[np.float64]
    joint_margin_rad: NDArray[np.float64]
    reached: NDArray[np.bool_]
    pointing_down: bool
    seed: int = 0
    start_waypoint: int = 0
    iterations: int = 0
    elapsed_s: float = field(default=0.0, compare=False)
    clearance: Any = field(default=None, compare=False, repr=False)
    seeds_rad: NDArray[np.float64] | None = field(default=None, compare=False, repr=False)

    @property
    def all_reached(self) -> bool:
        return bool(self.reached.all())

    @property
    def unreachable_waypoints(self) -> list[int]:
        return [int(i) for i in np.flatnonzero(~self.reached)]

    @property
    def max_position_error_m(self) -> float:
        return float(self.position_error_m.max())

    @property
    def max_orientation_error_rad(self) -> float:
        return float(self.orientation_error_rad.max())

    @property
    def min_joint_margin_rad(self) -> float:
        return float(self.joint_margin_rad.min())

    @property
    def joint_steps_rad(self) -> NDArray[np.float64]:
        """``(N-1,)`` the largest change of any joint between neighbouring waypoints, radians."""
        return np.abs(np.diff(self.q_rad, axis=0)).max(axis=1) if len(self.q_rad) > 1 else np.zeros(0)

    @property
    def seed_deviation_rad(self) -> NDArray[np.float64] | None:
        """``(N,)`` the largest distance of any joint from its seed at each waypoint, radians (None
        without ``q_seeds``)."""
        if self.seeds_rad is None:
            return None
        return np.abs(self.q_rad - self.seeds_rad).max(axis=1)

    @property
    def max_joint_step_rad(self) -> float:
        steps = self.joint_steps_rad
        return float(steps.max()) if steps.size else 0.0


def rotations_from_quaternions_xyzw(quaternions_xyzw: ArrayLike, what: str = "orientations_xyzw") -> Any:
    """``(N, 3, 3)`` rotation matrices of unit quaternions ``(N, 4)`` ``[x, y, z, w]``.

    Raises:
        InputError: not ``(N, 4)`` finite numbers, or a quaternion whose norm is not 1 (the row is named).
    """
    try:
        q = np.asarray(quaternions_xyzw, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be a list of [x, y, z, w] quaternions") from None
    if q.ndim != 2 or q.shape[1] != 4:
        raise InputError(f"{what} must have rows [x, y, z, w] (shape (N, 4)), got shape {q.shape}")
    if not np.all(np.isfinite(q)):
        raise InputError(f"{what}: row {int(np.argmax(~np.isfinite(q).all(axis=1)))} is not finite")
    norms = np.linalg.norm(q, axis=1)
    bad = np.abs(norms - 1.0) > QUATERNION_NORM_TOLERANCE
    if bad.any():
        i = int(np.argmax(bad))
        raise InputError(f"{what}: row {i} is not a unit quaternion (norm {norms[i]:.6g})")
    x, y, z, w = (q / norms[:, None]).T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], axis=-1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], axis=-1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], axis=-1),
        ],
        axis=1,
    )


def _wrist_reach(model: Any, frame: int) -> tuple[NDArray[np.float64], float, NDArray[np.float64]]:
    """What no configuration can get past: ``(o (3,), radius m, v (3,))``.

    Every joint after the first turns the rest of the chain rigidly and the first joint's origin ``o``
    (base frame) does not move, so by the triangle inequality the origin of the TCP's own joint (the
    wrist) is never farther from ``o`` than the lengths of the joint offsets in between, added up
    (0.879 m for the Panda). The TCP at ``p`` with orientation ``R`` has that joint at ``p − R v``, ``v``
    the TCP's offset from it in the TCP's axes, so a waypoint whose wrist would lie beyond the radius
    (with room for the reach tolerances) cannot be reached from any seed.
    """
    placement = model.frames[frame].placement
    v = np.asarray(placement.rotation.T @ placement.translation, dtype=np.float64)
    radius = 0.0
    joint = int(model.frames[frame].parentJoint)
    while int(model.parents[joint]) > 0:
        radius += float(np.linalg.norm(model.jointPlacements[joint].translation))
        joint = int(model.parents[joint])
    return np.array(model.jointPlacements[joint].translation, dtype=np.float64), radius, v


class _Solver:
    """The per-waypoint loop; holds the model, a pinocchio Data and the constant arrays."""

    def __init__(self, robot: Robot, config: IKConfig) -> None:
        self.pin = require("pinocchio", "inverse kinematics")
        self.model = robot._model
        self.frame = robot._tcp_frame
        self.data = robot.new_data()
        self.cfg = config
        lim = robot.limits
        self.lower = lim.lower_rad + config.joint_margin_rad
        self.upper = lim.upper_rad - config.joint_margin_rad
        if np.any(self.lower >= self.upper):
            raise ValidationError("IKConfig.joint_margin_rad leaves no room inside the joint limits")
        self.mid = lim.middle_rad
        self.margin = lim.margin_rad
        self.inv_half_sq = 1.0 / (0.5 * (lim.upper_rad - lim.lower_rad)) ** 2
        self.eye3 = np.eye(3)
        self.no_extra = np.zeros(robot.dof)
        self.iterations = 0
        self.reach_origin, self.reach_radius_m, self.tcp_offset = _wrist_reach(self.model, self.frame)

    def solve(
        self,
        q0: NDArray[np.float64],
        p_goal: NDArray[np.float64],
        R_goal: NDArray[np.float64] | None,
        lower: NDArray[np.float64],
        upper: NDArray[np.float64],
        iterations: int,
        push: Callable[[NDArray[np.float64]], NDArray[np.float64]] | None = None,
        attractor: NDArray[np.float64] | None = None,
    ) -> tuple[NDArray[np.float64], float, float]:
        """The configuration nearest the goal inside ``[lower, upper]``, from ``q0``; and its errors.

        With ``push`` (a joint motion wanted at ``q``: the collision avoidance), the first
        ``avoid_iterations`` iterations add it in the task's null space, then the task is converged.
        ``attractor`` replaces the middle of the joint ranges as what the null-space term pulls
        towards (a demonstrated posture: ``−k (q − q_demo) / h²``).
        """
        pin, model, data, frame, cfg = self.pin, self.model, self.data, self.frame, self.cfg
        pushing = cfg.avoid_iterations if push is not None else 0
        use_R = R_goal is not None
        goal_R = R_goal if R_goal is not None else self.eye3
        q = np.clip(q0, lower, upper)
        q_next = np.empty_like(q)
        best_cost, best_q, best_p, best_r = np.inf, q, np.inf, np.inf
        stalled = 0
        for it in range(iterations + 1 + pushing):
            pin.computeJointJacobians(model, data, q)
            placement = pin.updateFramePlacement(model, data, frame)
            J = pin.getFrameJacobian(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
            err_p, err_r, cost = lm_iteration(
                J,
                placement.translation,
                placement.rotation,
                p_goal,
                goal_R,
                use_R,
                q,
                lower,
                upper,
                self.mid if attractor is None else attractor,
                self.inv_half_sq,
                cfg.orientation_weight_m_per_rad,
                cfg.damping,
                cfg.limit_gain,
                cfg.max_iteration_step_rad,
                push(q) if push is not None and it < pushing else self.no_extra,
                q_next,
            )
            if it < pushing:
                self.iterations += 1
                q, q_next = q_next, np.empty_like(q)
                continue
            if cost < best_cost:
                stalled = 0 if cost < 0.99 * best_cost else stalled + 1
                best_cost, best_q, best_p, best_r = cost, q, err_p, err_r
            else:
                stalled += 1
            if (err_p <= cfg.position_tolerance_m and err_r <= cfg.orientation_tolerance_rad) or stalled >= 6:
                break
            self.iterations += 1
            q, q_next = q_next, np.empty_like(q)
        return best_q, best_p, best_r

    def seeds(self, home: NDArray[np.float64], p_first: NDArray[np.float64]) -> list[NDArray[np.float64]]:
        yaw = float(np.arctan2(p_first[1], p_first[0]))
        turned = home.copy()
        turned[0] = yaw
        high = turned.copy()
        high[[1, 3, 5]] = [-1.2, -2.6, 1.6]
        low = turned.copy()
        low[[1, 3, 5]] = [0.4, -1.6, 2.2]
        return [np.clip(s, self.lower, self.upper) for s in (turned, home, high, low)]

    def out_of_reach(self, p_goal: NDArray[np.float64], R_goal: NDArray[np.float64] | None) -> bool:
        """No configuration reaches ``p_goal`` (base frame) within the reach tolerances (see
        :func:`_wrist_reach`); pointing down the yaw is free, so the offset across the TCP's z axis
        counts as room."""
        cfg, v = self.cfg, self.tcp_offset
        if R_goal is None:  # TCP z along the base's -z
            wrist = p_goal + np.array([0.0, 0.0, v[2]])
            room = float(np.hypot(v[0], v[1])) + abs(float(v[2])) * cfg.reach_orientation_tolerance_rad
        else:
            wrist = p_goal - R_goal @ v
            room = float(np.linalg.norm(v)) * cfg.reach_orientation_tolerance_rad
        far = float(np.linalg.norm(wrist - self.reach_origin))
        return far > self.reach_radius_m + room + cfg.reach_tolerance_m

    def hit(self, err_p: float, err_r: float) -> bool:
        return err_p <= self.cfg.reach_tolerance_m and err_r <= self.cfg.reach_orientation_tolerance_rad

    def toward(
        self,
        q_prev: NDArray[np.float64],
        i: int,
        positions: NDArray[np.float64],
        rotations: NDArray[np.float64] | None,
        lower: NDArray[np.float64] | None = None,
        upper: NDArray[np.float64] | None = None,
    ) -> tuple[NDArray[np.float64], float, float]:
        """Waypoint ``i`` solved from its neighbour's ``q_prev`` inside the joint limits' margins and the
        joint-step box (and ``[lower, upper]`` when given), as :meth:`follow` solves each waypoint."""
        step = self.cfg.max_joint_step_rad
        lo = np.maximum(self.lower, q_prev - step)
        hi = np.minimum(self.upper, q_prev + step)
        if lower is not None and upper is not None:
            lo, hi = np.maximum(lo, lower), np.minimum(hi, upper)
        R_goal = None if rotations is None else rotations[i]
        return self.solve(q_prev, positions[i], R_goal, np.minimum(lo, hi), hi, self.cfg.iterations)

    def follow(
        self,
        q_anchor: NDArray[np.float64],
        anchor: int,
        positions: NDArray[np.float64],
        rotations: NDArray[np.float64] | None,
        push: Callable[[NDArray[np.float64]], NDArray[np.float64]] | None = None,
        pushed: NDArray[np.bool_] | None = None,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Configurations, position and orientation errors along the path, followed from ``anchor``
        (whose configuration is ``q_anchor``) forwards to the end and backwards to the start; at the
        waypoints ``pushed`` the collision avoidance ``push`` joins the solve."""
        cfg = self.cfg
        n = len(positions)
        qs = np.empty((n, len(q_anchor)))
        err_p = np.empty(n)
        err_r = np.empty(n)

        def step(i: int, q_prev: NDArray[np.float64]) -> NDArray[np.float64]:
            R_goal = None if rotations is None else rotations[i]
            lo = np.maximum(self.lower, q_prev - cfg.max_joint_step_rad)
            hi = np.minimum(self.upper, q_prev + cfg.max_joint_step_rad)
            here = push if pushed is not None and pushed[i] else None
            qs[i], err_p[i], err_r[i] = self.solve(q_prev, positions[i], R_goal, lo, hi, cfg.iterations, here)
            return qs[i]

        R_anchor = None if rotations is None else rotations[anchor]
        at_anchor = push if pushed is not None and pushed[anchor] else None
        qs[anchor], err_p[anchor], err_r[anchor] = self.solve(
            q_anchor, positions[anchor], R_anchor, self.lower, self.upper, cfg.iterations, at_anchor
        )
        q_prev = qs[anchor]
        for i in range(anchor + 1, n):
            q_prev = step(i, q_prev)
        q_prev = qs[anchor]
        for i in range(anchor - 1, -1, -1):
            q_prev = step(i, q_prev)
        return qs, err_p, err_r

    def starts(
        self,
        seeds: Sequence[NDArray[np.float64]],
        positions: NDArray[np.float64],
        rotations: NDArray[np.float64] | None,
        anchor: int,
    ) -> list[tuple[bool, float, float, int, NDArray[np.float64]]]:
        """The seeds solved at waypoint ``anchor``, best first: ``(missed, error, -margin, seed, q)``."""
        cfg = self.cfg
        R_goal = None if rotations is None else rotations[anchor]
        out = []
        for k, seed in enumerate(seeds):
            q, ep, er = self.solve(
                seed, positions[anchor], R_goal, self.lower, self.upper, cfg.first_iterations
            )
            ok = ep <= cfg.reach_tolerance_m and er <= cfg.reach_orientation_tolerance_rad
            out.append((not ok, round(ep, 4), -float(self.margin(q)), k, q))
        out.sort(key=lambda item: item[:4])
        return out


def solve_path(
    robot: Robot,
    positions: ArrayLike,
    orientations_xyzw: ArrayLike | None = None,
    config: IKConfig | None = None,
    q_start: ArrayLike | None = None,
    collision: Any = None,
    start_only: bool = False,
    q_seeds: ArrayLike | None = None,
) -> PathIK:
    """Inverse kinematics for every waypoint of a path, in order.

    Args:
        robot: the arm and its base (:func:`gelato.robot.load_robot`).
        positions: ``(N, 3)`` TCP positions, metres, scene frame.
        orientations_xyzw: ``(N, 4)`` TCP orientations ``[x, y, z, w]`` in the scene frame, or None for the
            gripper pointing down (TCP z along the base's −z, yaw free).
        config: solver options.
        q_start: ``(dof,)`` a configuration to try first for the first waypoint (e.g. the previous
            solution of a nearby path), radians.
        start_only: with ``q_start``: when it reaches the first waypoint, follow from it without trying
            the other seeds (``q_start`` is then the solution a nearby path found at the same first
            waypoint, which is what the seeds would choose again).
        collision: an :class:`gelato.robot.collision.ArmCollision` of the arm in its scene: the IK is
            then collision-aware — where the arm comes closer to an object than the margin, the path
            is followed again with the links pushed away in the task's null space (the elbow, and the
            gripper's free yaw when pointing down), and the result with fewer contacts is kept.
        q_seeds: ``(N, dof)`` one configuration per waypoint to start from (a demonstrated posture,
            radians): see :func:`_follow_seeds`. The path is solved as without them too wherever the
            seeded one misses a waypoint or the arm comes too close to an object, and the one with
            fewer waypoints missed, then fewer in contact, is kept (the seeded one on a tie).
            ``q_start`` and ``start_only`` are then not used.

    Returns:
        A :class:`PathIK`; waypoints that cannot be reached keep the closest configuration found.
    """
    t0 = time.perf_counter()
    cfg = config or IKConfig()
    p_scene = np.asarray(positions, dtype=np.float64)
    if p_scene.ndim != 2 or p_scene.shape[1] != 3 or len(p_scene) == 0:
        raise InputError(f"positions must have shape (N, 3) with N >= 1, got {p_scene.shape}")
    if not np.all(np.isfinite(p_scene)):
        raise InputError("positions must be finite numbers")
    p_base = robot.scene_to_base(p_scene)
    rotations: NDArray[np.float64] | None = None
    if orientations_xyzw is not None:
        R_scene = rotations_from_quaternions_xyzw(orientations_xyzw)
        if len(R_scene) != len(p_scene):
            raise InputError(
                f"orientations_xyzw has {len(R_scene)} rows for {len(p_scene)} waypoints; one per waypoint"
            )
        rotations = np.einsum("ji,njk->nik", robot.base.R_world_local, R_scene)
    solver = _Solver(robot, cfg)
    if q_seeds is not None:
        seeded = np.asarray(q_seeds, dtype=np.float64)
        if seeded.shape != (len(p_base), robot.dof) or not np.all(np.isfinite(seeded)):
            raise InputError(
                f"q_seeds must be {len(p_base)} rows of {robot.dof} finite joint positions (one per "
                f"waypoint), got shape {seeded.shape}"
            )
        return _solve_seeded(
            robot, solver, seeded, p_scene, p_base, rotations, orientations_xyzw, collision, t0
        )
    seeds: Sequence[NDArray[np.float64]] = solver.seeds(np.asarray(robot.home_rad), p_base[0])
    if q_start is not None:
        start = np.asarray(q_start, dtype=np.float64)
        if start.shape != (robot.dof,) or not np.all(np.isfinite(start)):
            raise InputError(f"q_start must be {robot.dof} finite joint positions")
        seeds = [np.clip(start, solver.lower, solver.upper), *seeds]
    # the anchor: the first waypoint, or, when no seed reaches it, the first of a few evenly spaced
    # waypoints that one reaches (the path is then followed backwards to its start as well)
    anchor, firsts = 0, []
    if start_only and q_start is not None:
        firsts = solver.starts(seeds[:1], p_base, rotations, 0)
        if firsts[0][0]:  # it does not reach the first waypoint: every seed after all
            firsts = []
    if not firsts:
        firsts = solver.starts(seeds, p_base, rotations, 0)
    if firsts[0][0]:
        for i in np.unique(np.linspace(0, len(p_base) - 1, cfg.anchors + 1).round().astype(int))[1:]:
            tried = solver.starts(seeds, p_base, rotations, int(i))
            if not tried[0][0]:
                anchor, firsts = int(i), tried
                break
    best: tuple[tuple[int, float, float], int, Any] | None = None
    distinct: list[NDArray[np.float64]] = []
    for *_, k, q_first in firsts:
        if any(np.abs(q_first - d).max() < 0.2 for d in distinct):
            continue  # the same first configuration as a seed already followed
        distinct.append(q_first)
        qs, errors_p, errors_r = solver.follow(q_first, anchor, p_base, rotations)
        hit = (errors_p <= cfg.reach_tolerance_m) & (errors_r <= cfg.reach_orientation_tolerance_rad)
        key = (int((~hit).sum()), float(errors_p.max()), -float(robot.limits.margin_rad(qs).min()))
        if best is None or key < best[0]:
            best = (key, k, (qs, errors_p, errors_r, hit))
        if key[0] == 0 or len(distinct) > cfg.restarts:
            break
    assert best is not None
    _, seed_index, (qs, ep, er, reached) = best
    home = np.asarray(robot.home_rad, dtype=np.float64)
    if not reached.all():  # only then: a path reached everywhere costs what it did
        qs, ep, er, reached = _recover(solver, home, p_base, rotations, (qs, ep, er, reached))
    if collision is not None and cfg.avoid_passes:
        qs, ep, er, reached, clearance = _avoid(
            solver, collision, anchor, p_base, rotations, (qs, ep, er, reached), home
        )
    else:
        clearance = None
    return _path_ik(
        robot, solver, (qs, ep, er, reached), rotations is None, seed_index, anchor, clearance, t0
    )


def _path_ik(
    robot: Robot,
    solver: _Solver,
    found: tuple[Any, Any, Any, Any],
    pointing_down: bool,
    seed_index: int,
    anchor: int,
    clearance: Any,
    t0: float,
    seeds_rad: NDArray[np.float64] | None = None,
) -> PathIK:
    qs, ep, er, reached = found
    for a in (qs, ep, er, reached):
        a.setflags(write=False)
    margins = robot.limits.margin_rad(qs)
    margins.setflags(write=False)
    return PathIK(
        q_rad=qs,
        position_error_m=ep,
        orientation_error_rad=er,
        joint_margin_rad=margins,
        reached=reached,
        pointing_down=pointing_down,
        seed=seed_index,
        start_waypoint=anchor,
        iterations=solver.iterations,
        elapsed_s=time.perf_counter() - t0,
        clearance=clearance,
        seeds_rad=seeds_rad,
    )


def _follow_seeds(
    solver: _Solver,
    seeds: NDArray[np.float64],
    positions: NDArray[np.float64],
    rotations: NDArray[np.float64] | None,
) -> tuple[Any, Any, Any, Any]:
    """The path solved waypoint by waypoint from its own seed (a demonstrated posture).

    Waypoint ``i`` starts from ``seeds[i]`` (inside the margins and the joint-step box around the
    previous solution) and the null-space term pulls towards it instead of the middle of the ranges:
    where the waypoint is where the demonstration had it, the seed already reaches it and is kept as it
    is; where the path moved, the solution is the seed moved by the damped least-squares steps — the
    least joint motion that reaches the new waypoint, which changes smoothly with it — with the
    redundancy (the elbow) held at the demonstrated one. A waypoint the seed does not lead to is
    solved again from the previous solution (the ordinary warm start), and the better kept.
    """
    cfg = solver.cfg
    n = len(positions)
    qs = np.empty_like(seeds)
    ep, er = np.empty(n), np.empty(n)
    for i in range(n):
        R_goal = None if rotations is None else rotations[i]
        lo, hi = solver.lower, solver.upper
        if i > 0:
            lo = np.maximum(lo, qs[i - 1] - cfg.max_joint_step_rad)
            hi = np.minimum(hi, qs[i - 1] + cfg.max_joint_step_rad)
            lo = np.minimum(lo, hi)
        iterations = cfg.first_iterations if i == 0 else cfg.iterations
        seed = np.clip(seeds[i], lo, hi)
        q, a, b = solver.solve(seed, positions[i], R_goal, lo, hi, iterations, attractor=seed)
        if i > 0 and not solver.hit(a, b):
            q2, a2, b2 = solver.solve(qs[i - 1], positions[i], R_goal, lo, hi, iterations, attractor=seed)
            if solver.hit(a2, b2) or a2 < a:
                q, a, b = q2, a2, b2
        qs[i], ep[i], er[i] = q, a, b
    hit = (ep <= cfg.reach_tolerance_m) & (er <= cfg.reach_orientation_tolerance_rad)
    return qs, ep, er, hit


def _solve_seeded(
    robot: Robot,
    solver: _Solver,
    seeds: NDArray[np.float64],
    p_scene: NDArray[np.float64],
    p_base: NDArray[np.float64],
    rotations: NDArray[np.float64] | None,
    orientations_xyzw: ArrayLike | None,
    collision: Any,
    t0: float,
) -> PathIK:
    """:func:`solve_path` with ``q_seeds``: the seeded path, unless the path solved without seeds
    misses fewer waypoints or, as many, has fewer in contact."""
    found = _follow_seeds(solver, seeds, p_base, rotations)
    clearance = collision.check(found[0]) if collision is not None else None
    contacts = len(clearance.waypoints_in_contact()) if clearance is not None else 0
    if found[3].all() and contacts == 0:
        return _path_ik(robot, solver, found, rotations is None, -1, 0, clearance, t0, seeds)
    plain = solve_path(robot, p_scene, orientations_xyzw, solver.cfg, seeds[0], collision)
    plain_contacts = len(plain.clearance.waypoints_in_contact()) if plain.clearance is not None else 0
    if (int((~plain.reached).sum()), plain_contacts) < (int((~found[3]).sum()), contacts):
        return replace(plain, seeds_rad=seeds, elapsed_s=time.perf_counter() - t0)
    return _path_ik(robot, solver, found, rotations is None, -1, 0, clearance, t0, seeds)


#: one waypoint of a chain: (index, configuration, position error, orientation error)
_Entry = tuple[int, NDArray[np.float64], float, float]


def _recover(
    solver: _Solver,
    home: NDArray[np.float64],
    positions: NDArray[np.float64],
    rotations: NDArray[np.float64] | None,
    found: tuple[Any, Any, Any, Any],
) -> tuple[Any, Any, Any, Any]:
    """Reach again what a path followed from one start missed: ``(q, position errors, orientation
    errors, reached)`` with every waypoint that is reached kept reached and the joint-step bound kept
    between every pair of neighbours.

    Following from the previous waypoint carries a bad configuration on: after a stretch out of reach
    the arm comes back stretched out, or on a branch from which the next waypoints cannot be reached
    within the joint-step box. So, for each run of missed waypoints,

    1. it is followed backwards from the reached waypoint after it (cheap: one solve per waypoint);
    2. every waypoint still missed (unless :meth:`_Solver.out_of_reach` rules it out) is solved
       afresh — from the reached neighbours' configurations, the home pose turned towards it and the
       other seeds of the first waypoint — and, where that reaches it, followed from there both ways:
       over the missed waypoints while they are reached, and on into a reached run while the step to
       it is too large (a run on another branch is replaced where the new one reaches it too, never
       where it does not);
    3. a new chain is kept only where the missed waypoints between it and the next reached one can
       bridge the two within the joint-step bound (``|q_b − q_a| ≤ (b − a) · max_joint_step_rad``),
       shortened until they can; the missed waypoints next to a change are then solved again inside
       the band that keeps both bridges (the closest configurations, continuous everywhere).

    Each missed waypoint is solved afresh at most once (4-6 seeds), so the cost grows with the missed
    waypoints only; a path that reaches every waypoint never gets here.
    """
    cfg = solver.cfg
    qs, ep, er, hit = (np.array(a, copy=True) for a in found)
    n = len(positions)
    step = cfg.max_joint_step_rad
    changed = np.zeros(n, dtype=bool)

    def inside(j: int) -> bool:
        return 0 <= j < n

    def bridges(q_a: NDArray[np.float64], a: int, b: int) -> bool:
        """The missed waypoints between ``a`` and the reached ``b`` can join ``q_a`` to ``qs[b]``."""
        return not inside(b) or float(np.abs(qs[b] - q_a).max()) <= abs(b - a) * step + 1e-12

    def grow(k: int, q_k: NDArray[np.float64], d: int) -> list[_Entry] | None:
        """The chain from ``k`` (at ``q_k``, itself excluded) in direction ``d``; None when not even
        ``k`` alone bridges to the next reached waypoint (a reached waypoint is never given up)."""
        out: list[_Entry] = []
        q_end, j = q_k, k + d
        while inside(j) and not hit[j]:  # over the missed waypoints
            q, a, b = solver.toward(q_end, j, positions, rotations)
            if not solver.hit(a, b):
                break
            out.append((j, q, a, b))
            q_end, j = q, j + d
        if inside(j) and hit[j]:  # up against a reached run: into it while the step is too large
            over: list[_Entry] | None = []
            while inside(j) and hit[j] and float(np.abs(qs[j] - q_end).max()) > step + 1e-12:
                q, a, b = solver.toward(q_end, j, positions, rotations)
                if not solver.hit(a, b):
                    over = None  # the old run reaches where the new one does not: keep it
                    break
                assert over is not None
                over.append((j, q, a, b))
                q_end, j = q, j + d
            if over is not None:
                out += over
                if not inside(j) or hit[j]:
                    return out  # joined within one step, or replaced to the path's end
        # shorten the chain until the missed waypoints between its end and the next reached waypoint
        # can bridge the two (a chain end replaced into a reached run leaves that run's waypoint next)
        while True:
            end, q_end = (out[-1][0], out[-1][1]) if out else (k, q_k)
            r = end + d
            while inside(r) and not hit[r]:
                r += d
            if bridges(q_end, end, r):
                return out
            if not out:
                return None
            out.pop()

    def keep(entries: list[_Entry]) -> None:
        for j, q, a, b in entries:
            qs[j], ep[j], er[j], hit[j], changed[j] = q, a, b, True, True

    # 1. backwards from the reached waypoint after each missed run
    j = n - 2
    while j >= 0:
        if not hit[j] and hit[j + 1]:
            keep(grow(j + 1, qs[j + 1], -1) or [])
        j -= 1
    # 2. fresh solves where still missed
    for k in range(n):
        R_k = None if rotations is None else rotations[k]
        if hit[k] or solver.out_of_reach(positions[k], R_k):
            continue
        near = [qs[j] for j in (k - 1, k + 1) if inside(j) and hit[j]]
        fresh = []
        for seed in (*near, *solver.seeds(home, positions[k])):
            q, a, b = solver.solve(seed, positions[k], R_k, solver.lower, solver.upper, cfg.first_iterations)
            if solver.hit(a, b):
                # within one step of a reached neighbour first (nothing to replace), then the most margin
                joins = any(float(np.abs(q - q_n).max()) <= step for q_n in near)
                fresh.append(((not joins, -float(solver.margin(q))), q, a, b))
        fresh.sort(key=lambda item: item[0])
        for _, q_k, a, b in fresh:
            after, before = grow(k, q_k, 1), grow(k, q_k, -1)
            if after is not None and before is not None:
                keep([(k, q_k, a, b), *after, *before])
                break
    # 3. the missed waypoints next to a change: the closest configurations that bridge their neighbours
    j = 0
    while j < n:
        if hit[j]:
            j += 1
            continue
        a = j
        while j < n and not hit[j]:
            j += 1
        b = j - 1  # missed run [a, b]
        if not ((a > 0 and changed[a - 1]) or (b + 1 < n and changed[b + 1]) or changed[a : b + 1].any()):
            continue
        if a == 0 and b + 1 < n:  # no left neighbour: from the right, backwards
            order, link = range(b, a - 1, -1), 1
        else:
            order, link = range(a, b + 1), -1
        for i in order:
            lower = upper = None
            if link == -1 and b + 1 < n:  # keep the way open to the right neighbour
                room = (b + 1 - i) * step
                lower, upper = qs[b + 1] - room, qs[b + 1] + room
            if inside(i + link):
                qs[i], ep[i], er[i] = solver.toward(qs[i + link], i, positions, rotations, lower, upper)
                hit[i] = solver.hit(ep[i], er[i])
    return qs, ep, er, hit


def _avoid(
    solver: _Solver,
    collision: Any,
    anchor: int,
    positions: NDArray[np.float64],
    rotations: NDArray[np.float64] | None,
    found: tuple[Any, Any, Any, Any],
    home: NDArray[np.float64],
) -> tuple[Any, Any, Any, Any, Any]:
    """The collision-aware passes of :func:`solve_path`: follow the path again from its anchor with
    the avoidance at the waypoints near a contact, keep what has fewer contacts (never fewer reached;
    none for a path the arm does not reach everywhere, which fails on that already);
    returns the path's ``(q, position errors, orientation errors, reached, its clearance)``."""
    cfg = solver.cfg

    pin, model, data, frame = solver.pin, solver.model, solver.data, solver.frame
    target = collision.config.margin_m + cfg.avoid_activation_m

    def push(q: NDArray[np.float64]) -> NDArray[np.float64]:
        """For each link nearer than ``target``, the null-space step ``N g (d* − d) / |N g|²`` that
        would bring it to ``d*`` (``N = I − A⁺A`` of the task rows), summed and capped."""
        J = pin.computeFrameJacobian(
            model, data, q, frame, pin.LOCAL_WORLD_ALIGNED
        )  # also the joints' frames
        joints = collision.T_scene_base @ np.array([data.oMi[j].homogeneous for j in range(len(q) + 1)])
        d, grads, _ = collision.distance_gradients(q, target, joints)
        if not len(d):
            return solver.no_extra
        if rotations is None:  # position and the TCP's z axis; the yaw about it is free
            R = data.oMf[frame].rotation
            A = np.vstack([J[:3], R[:, :2].T @ J[3:]])
        else:
            A = J
        N = np.eye(len(q)) - np.linalg.pinv(A) @ A
        out = np.zeros(len(q))
        for di, gi in zip(d, grads, strict=True):
            ng = N @ gi
            norm2 = float(ng @ ng)
            if norm2 > 1e-8:
                out += ng * (target - di) / norm2
        step = float(np.abs(out).max())
        return out * (0.25 / step) if step > 0.25 else out

    qs, ep, er, hit = found
    clearance = kept = collision.check(qs)
    current = (int((~hit).sum()), len(clearance.waypoints_in_contact()), -clearance.verdict_lower_bound_m)
    pushed = np.zeros(len(positions), dtype=bool)
    for _ in range(cfg.avoid_passes):
        if clearance.collision_free or not hit.all():  # a path out of reach fails on that already
            break
        for i in clearance.waypoints_in_contact():
            pushed[max(0, i - cfg.avoid_window) : i + cfg.avoid_window + 1] = True
        new_qs, new_ep, new_er = solver.follow(qs[anchor], anchor, positions, rotations, push, pushed)
        new_hit = (new_ep <= cfg.reach_tolerance_m) & (new_er <= cfg.reach_orientation_tolerance_rad)
        if not new_hit.all():
            new_qs, new_ep, new_er, new_hit = _recover(
                solver, home, positions, rotations, (new_qs, new_ep, new_er, new_hit)
            )
        clearance = collision.check(new_qs)
        key = (int((~new_hit).sum()), len(clearance.waypoints_in_contact()), -clearance.verdict_lower_bound_m)
        if key >= current:
            break
        current, kept, (qs, ep, er, hit) = key, clearance, (new_qs, new_ep, new_er, new_hit)
    return qs, ep, er, hit, kept
