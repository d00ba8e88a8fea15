"""Time stamps for a joint path: the path's own speeds, slowed by TOPP-RA only where the joints can't follow.

The joint path ``q(s)`` is the shape-preserving piecewise cubic (scipy's PCHIP) through the IK
solutions, parameterised by the Cartesian arc length ``s`` of the TCP path, so the asked speed of
waypoint ``i`` is the path velocity ``ṡ_i = v_i``. Shape-preserving: between two waypoints no joint
leaves the range of its two values (a not-a-knot spline swung a joint by 0.27 rad past them on a
contorted tabletop path). A segment counts at least ``posture_reach_m`` (0.1 m) per radian of its largest
joint step, so a posture change where the TCP barely moves (the same waypoint twice, two postures) runs
the joints at the asked speed over that reach, not in no time (it was 1 µm of path: an instant).

With ``x = ṡ²`` and ``u = s̈`` (piecewise constant, ``x_{i+1} = x_i + 2 u_i Δs_i``) the joint velocities
and accelerations at waypoint ``i`` are

    q̇ = q'(s_i) ṡ_i,        q̈ = q'(s_i) u_i + q''(s_i) x_i,

and the limits ask ``|q̇_j| ≤ q̇_max,j`` and ``|q̈_j| ≤ q̈_max,j`` for every joint ``j``. When the asked
speeds keep to them, the times are the path's own (``Δt_i = 2 Δs_i / (v_i + v_{i+1})``, as
:meth:`gelato.trajectory.Trajectory.timestamps` computes them). Otherwise TOPP-RA (Pham & Pham 2018,
the ``toppra`` package) finds the fastest profile under the joint limits **and** under ``ṡ_i ≤ v_i`` at
every waypoint: it never goes faster than asked, and where the asked speeds are feasible (and far
enough from the parts that are not to brake in time) it keeps them exactly, so the path is stretched
only where the joints need it. The report says by how much (durations before and after, the largest
stretch of one segment) and where (waypoint ranges).

TOPP-RA plans for the limits times ``planning_margin`` (0.995), and the asked speeds are capped by
the velocity limits at every waypoint first (it takes the end speed as given, unchecked against the
last waypoint's own limits: an arc at 2.5 m/s ended 0.4 % over them). Its profile is then verified
against the limits themselves, with the very numbers the report gives (``q̇`` and ``q̈`` above from the
final path speeds, ``u`` their finite difference); where something still exceeds, those waypoints are
slowed and the check repeated (:func:`_verified`), and the whole timing is slowed by the worst ratio
if a few passes do not do it. So ``velocity_ratio`` and ``acceleration_ratio`` are at most 1.

Constraints are imposed at the waypoints (TOPP-RA's collocation); between waypoints the path may
exceed a limit by a discretisation error, which is small when waypoints are a few centimetres apart.
The joint trajectory this gives (positions and ``q̇`` at the time stamps) is run by a controller as cubic
Hermite segments (:mod:`gelato.robot.hermite`), and that curve is what the whole-arm check judges.
"""

from __future__ import annotations

import contextlib
import logging
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.errors import InputError, ValidationError
from gelato.robot._deps import require
from gelato.robot.limits import JointLimits

__all__ = ["Timing", "TimingConfig", "time_parameterise"]


@dataclass(frozen=True)
class TimingConfig:
    """Options of :func:`time_parameterise`.

    Attributes:
        velocity_scale: fraction of the datasheet velocity limits to plan for (1 = the limits).
        acceleration_scale: fraction of the datasheet acceleration limits to plan for.
        stretch_tolerance: a segment counts as stretched when it takes this much longer than asked.
        limit_tolerance: a velocity or acceleration within this relative excess still counts as inside.
        planning_margin: TOPP-RA plans for this fraction of the (scaled) limits, so that its solver's
            tolerances land inside them; the result is then verified against the limits themselves.
        restretch_passes: local re-stretching passes of the verification before the whole timing is
            slowed by one factor.
        posture_reach_m: a segment's length as the path parameter is at least this times its largest
            joint step (metres per radian): where the TCP barely moves while the joints do (a posture
            change in place), the joints move at the asked speed over this reach instead of in no time.
    """

    velocity_scale: float = 1.0
    acceleration_scale: float = 1.0
    stretch_tolerance: float = 1e-3
    limit_tolerance: float = 1e-3
    planning_margin: float = 0.995
    restretch_passes: int = 8
    posture_reach_m: float = 0.1

    def __post_init__(self) -> None:
        for name in ("velocity_scale", "acceleration_scale", "planning_margin"):
            if not 0.0 < getattr(self, name) <= 1.0:
                raise ValidationError(f"TimingConfig.{name} must be in (0, 1]")
        if self.stretch_tolerance < 0 or self.limit_tolerance < 0:
            raise ValidationError("TimingConfig tolerances must not be negative")
        if self.restretch_passes < 0:
            raise ValidationError("TimingConfig.restretch_passes must not be negative")
        if not (np.isfinite(self.posture_reach_m) and self.posture_reach_m >= 0.0):
            raise ValidationError("TimingConfig.posture_reach_m must be a number >= 0")


@dataclass(frozen=True)
class Timing:
    """When each waypoint is reached, and what the joints do there.

    Attributes:
        times_s: ``(N,)`` seconds from the start, first 0.
        asked_times_s: ``(N,)`` the times of the path's own speeds.
        path_speed_mps: ``(N,)`` the TCP path speed ``ṡ`` at each waypoint (≤ the asked speed).
        velocities_radps: ``(N, dof)`` joint velocities at the waypoints.
        accelerations_radps2: ``(N, dof)`` joint accelerations at the waypoints (of the segment that starts
            there; the last row is the last segment's).
        time_scaled: some segment takes longer than asked.
        where: ``[first, last]`` waypoint index ranges of the stretched segments (a segment ``i`` joins
            waypoints ``i`` and ``i + 1``; a range covers the waypoints of its segments).
        max_stretch: largest ratio of a segment's duration to its asked duration (1 when not scaled).
        velocity_ratio: largest ``|q̇_j| / q̇_max,j`` over waypoints and joints.
        acceleration_ratio: largest ``|q̈_j| / q̈_max,j``.
        within_velocity_limits, within_acceleration_limits: those ratios are at most 1 (within the
            tolerance).
        method: ``"asked"`` (no rescaling needed), ``"toppra"`` or ``"uniform"`` (TOPP-RA failed; every
            time stamp stretched by one factor).
        restretch_passes: slowing passes the verification needed after TOPP-RA (0: its profile kept
            every limit as it was).
    """

    times_s: NDArray[np.float64]
    asked_times_s: NDArray[np.float64]
    path_speed_mps: NDArray[np.float64]
    velocities_radps: NDArray[np.float64]
    accelerations_radps2: NDArray[np.float64]
    time_scaled: bool
    where: tuple[tuple[int, int], ...]
    max_stretch: float
    velocity_ratio: float
    acceleration_ratio: float
    within_velocity_limits: bool
    within_acceleration_limits: bool
    method: str
    restretch_passes: int = 0

    @property
    def duration_s(self) -> float:
        return float(self.times_s[-1])

    @property
    def asked_duration_s(self) -> float:
        return float(self.asked_times_s[-1])

    def to_dict(self) -> dict[str, Any]:
        return {
            "time_scaled": self.time_scaled,
            "duration_s": self.duration_s,
            "asked_duration_s": self.asked_duration_s,
            "max_stretch": self.max_stretch,
            "scaled_waypoints": [list(r) for r in self.where],
            "max_velocity_ratio": self.velocity_ratio,
            "max_acceleration_ratio": self.acceleration_ratio,
            "within_velocity_limits": self.within_velocity_limits,
            "within_acceleration_limits": self.within_acceleration_limits,
            "timing_method": self.method,
        }


@contextlib.contextmanager
def _quiet(logger_name: str) -> Iterator[None]:
    """TOPP-RA logs its numerical retries as warnings; they are not the user's business."""
    logger = logging.getLogger(logger_name)
    level = logger.level
    logger.setLevel(logging.ERROR)
    try:
        yield
    finally:
        logger.setLevel(level)


def _grid(
    positions: NDArray[np.float64], q: NDArray[np.float64] | None = None, reach_m: float = 0.0
) -> NDArray[np.float64]:
    """Arc length ``(N,)`` of the TCP path, strictly increasing (a repeated waypoint counts 1 µm); with
    ``q``, each segment at least ``reach_m`` times its largest joint step."""
    lengths = np.maximum(np.linalg.norm(np.diff(positions, axis=0), axis=1), 1e-6)
    if q is not None:
        lengths = np.maximum(lengths, reach_m * np.abs(np.diff(q, axis=0)).max(axis=1))
    return np.concatenate([[0.0], np.cumsum(lengths)])


def _joint_path(toppra: Any, s: NDArray[np.float64], q: NDArray[np.float64]) -> Any:
    """``q(s)`` for TOPP-RA: the shape-preserving piecewise cubic (PCHIP) through the IK solutions."""
    from scipy.interpolate import PchipInterpolator

    curve = PchipInterpolator(s, q, axis=0)
    orders = (curve, curve.derivative(), curve.derivative(2))

    class Path(toppra.interpolator.AbstractGeometricPath):
        def __call__(self, at: Any, order: int = 0) -> Any:
            return orders[order](at)

        @property
        def dof(self) -> int:
            return int(q.shape[1])

        @property
        def path_interval(self) -> NDArray[np.float64]:
            return np.array([s[0], s[-1]])

        @property
        def waypoints(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
            return s, q

    return Path()


def _segment_times(s: NDArray[np.float64], sd: NDArray[np.float64]) -> NDArray[np.float64]:
    mean = sd[:-1] + sd[1:]
    with np.errstate(divide="ignore"):
        return np.where(mean > 0, 2.0 * np.diff(s) / np.maximum(mean, 1e-300), np.inf)


def _joint_rates(
    d1: NDArray[np.float64], d2: NDArray[np.float64], s: NDArray[np.float64], sd: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Joint velocities and accelerations ``(N, dof)`` at the waypoints for path speeds ``sd (N,)``."""
    x = sd**2
    u = np.diff(x) / (2.0 * np.diff(s))
    u = np.concatenate([u, u[-1:]])
    return d1 * sd[:, None], d1 * u[:, None] + d2 * x[:, None]


def _ranges(mask: NDArray[np.bool_]) -> tuple[tuple[int, int], ...]:
    """Waypoint ranges ``[first, last]`` covered by the segments flagged in ``mask (N-1,)``."""
    out: list[tuple[int, int]] = []
    for i in np.flatnonzero(mask):
        if out and out[-1][1] >= i:
            out[-1] = (out[-1][0], int(i) + 1)
        else:
            out.append((int(i), int(i) + 1))
    return tuple(out)


def _toppra_speeds(
    toppra: Any,
    path: Any,
    s: NDArray[np.float64],
    x_cap: NDArray[np.float64],
    vmax: NDArray[np.float64],
    amax: NDArray[np.float64],
) -> NDArray[np.float64] | None:
    """TOPP-RA's path speeds ``(N,)`` under the joint limits and ``ṡ² ≤ x_cap``; None if it fails."""
    from toppra.constraint import LinearConstraint

    class SpeedCap(LinearConstraint):
        """``0 ≤ ṡ_i² ≤ x_cap_i``: never faster than the path asks."""

        def __init__(self) -> None:
            super().__init__()
            self.dof = len(vmax)

        def compute_constraint_params(self, path: Any, gridpoints: Any, *args: Any, **kwargs: Any) -> Any:
            xbound = np.column_stack([np.zeros(len(gridpoints)), x_cap])
            return None, None, None, None, None, None, xbound

    constraints = [
        toppra.constraint.JointVelocityConstraint(vmax),
        toppra.constraint.JointAccelerationConstraint(amax),
        SpeedCap(),
    ]
    instance = toppra.algorithm.TOPPRA(constraints, path, gridpoints=s, solver_wrapper="seidel")
    v_start, v_end = float(np.sqrt(x_cap[0])), float(np.sqrt(x_cap[-1]))
    with _quiet("toppra"):
        # the fastest start from which the path can still be followed to some end speed in [0, v_end]
        K = instance.compute_controllable_sets(0.0, v_end)
        if np.all(np.isfinite(K[0])) and K[0, 1] >= 0.0:
            v_start = min(v_start, float(np.sqrt(K[0, 1])))
        _, sd, _ = instance.compute_parameterization(v_start, v_end)
        if sd is None or not np.all(np.isfinite(sd)):
            # the asked end speed cannot be reached: the fastest end reachable from that start (from the
            # very edge of the controllable set the reachable sets can collapse numerically: back off)
            sd = None
            for factor in (1.0 - 1e-4, 0.99, 0.9):
                L = instance.compute_reachable_sets(v_start * factor, v_start * factor)
                if np.all(np.isfinite(L[-1])) and L[-1, 1] > 0.0:
                    end = min(v_end, float(np.sqrt(L[-1, 1])) * (1.0 - 1e-4))
                    _, sd, _ = instance.compute_parameterization(v_start * factor, end)
                    break
            if sd is None or not np.all(np.isfinite(sd)):
                _, sd, _ = instance.compute_parameterization(0.0, 0.0)
        if sd is not None and np.all(np.isfinite(sd)):
            return np.minimum(np.maximum(np.asarray(sd, dtype=np.float64), 0.0), np.sqrt(x_cap))
    return None


def _worst(rates: NDArray[np.float64], limit: NDArray[np.float64]) -> float:
    """The largest ``|rate_j| / limit_j`` of ``rates (N, dof)``."""
    return float(np.max(np.abs(rates) / limit))


def _velocity_caps(d1: NDArray[np.float64], vmax: NDArray[np.float64]) -> NDArray[np.float64]:
    """``(N,)`` the largest ``ṡ²`` the joint velocity limits allow at each waypoint (inf: none binds)."""
    speed = np.abs(d1)
    with np.errstate(divide="ignore"):
        caps = np.where(speed > 0, vmax / np.maximum(speed, 1e-300), np.inf)
    return np.min(caps, axis=1) ** 2


def _verified(
    sd: NDArray[np.float64],
    d1: NDArray[np.float64],
    d2: NDArray[np.float64],
    s: NDArray[np.float64],
    vmax: NDArray[np.float64],
    amax: NDArray[np.float64],
    passes: int,
) -> tuple[NDArray[np.float64], int]:
    """Path speeds ``(N,)`` no faster than ``sd`` whose joint rates — the very numbers the report gives,
    from :func:`_joint_rates` — keep ``vmax`` and ``amax``; and how many slowing passes that took.

    Where a waypoint's velocity exceeds by ``r_v`` its speed is divided by ``r_v`` (``q̇`` is linear in
    ``ṡ``); where a segment's acceleration exceeds by ``r_a`` both its ends are divided by ``√r_a`` (``q̈``
    is linear in ``ṡ²`` when both ends scale alike). Slowing one waypoint changes its neighbours'
    accelerations, so this is repeated; after ``passes`` passes every speed is divided by the worst
    remaining ratio, which keeps every limit by that same homogeneity.
    """
    slack = 1.0 + 1e-9  # rounding: land strictly inside
    for k in range(passes + 2):
        qd, qdd = _joint_rates(d1, d2, s, sd)
        r_v = np.max(np.abs(qd) / vmax, axis=1)
        r_a = np.max(np.abs(qdd) / amax, axis=1)
        if r_v.max() <= 1.0 and r_a.max() <= 1.0:
            return sd, k
        if k < passes:
            # acceleration row i is segment i's (the last row repeats the last segment's)
            seg = np.sqrt(r_a[:-1])
            seg[-1] = max(seg[-1], float(np.sqrt(r_a[-1])))
            f = np.maximum(r_v, 1.0)
            f[:-1] = np.maximum(f[:-1], seg)
            f[1:] = np.maximum(f[1:], seg)
            sd = np.where(f > 1.0, sd / (f * slack), sd)
        else:
            sd = sd / (max(float(r_v.max()), float(np.sqrt(r_a.max()))) * slack)
    return sd, passes + 2


def time_parameterise(
    q_rad: ArrayLike,
    positions: ArrayLike,
    speeds_mps: ArrayLike,
    limits: JointLimits,
    config: TimingConfig | None = None,
) -> Timing:
    """Time stamps for the joint path ``q_rad`` that follows the TCP path ``positions`` at ``speeds_mps``.

    Args:
        q_rad: ``(N, dof)`` joint positions at the waypoints, radians.
        positions: ``(N, 3)`` the TCP path, metres (its arc length parameterises ``q``).
        speeds_mps: ``(N,)`` the asked TCP speed at each waypoint, m/s.
        limits: the joint limits (velocity and acceleration are used).
        config: options.

    Raises:
        InputError: shapes that do not match, or a segment of positive length whose two speeds are 0
            (it would never be traversed).
    """
    cfg = config or TimingConfig()
    q = np.asarray(q_rad, dtype=np.float64)
    p = np.asarray(positions, dtype=np.float64)
    v = np.asarray(speeds_mps, dtype=np.float64)
    n = len(q)
    if q.ndim != 2 or q.shape[1] != limits.dof or p.shape != (n, 3) or v.shape != (n,) or n < 2:
        raise InputError(
            f"timing needs q (N, {limits.dof}), positions (N, 3) and speeds (N,) with N >= 2; "
            f"got {q.shape}, {p.shape}, {v.shape}"
        )
    if np.any(v < 0) or not np.all(np.isfinite(v)):
        raise InputError("speeds must be finite and not negative")
    s = _grid(p, q, cfg.posture_reach_m)
    stopped = (v[:-1] <= 0) & (v[1:] <= 0)
    if stopped.any():
        i = int(np.argmax(stopped))
        raise InputError(
            f"waypoints {i} and {i + 1} both have speed 0, so the path never gets past them; "
            "give one of them a positive speed"
        )
    toppra = require("toppra", "time parameterisation")
    vmax = limits.velocity_radps * cfg.velocity_scale
    amax = limits.acceleration_radps2 * cfg.acceleration_scale
    path = _joint_path(toppra, s, q)
    d1, d2 = path(s, 1), path(s, 2)
    asked_dt = _segment_times(_grid(p), v)  # the path's own times: along the TCP's arc length
    asked_t = np.concatenate([[0.0], np.cumsum(asked_dt)])

    tol = 1.0 + cfg.limit_tolerance
    qd, qdd = _joint_rates(d1, d2, s, v)
    method, sd = "asked", v.copy()
    if _worst(qd, vmax) > 1.0 or _worst(qdd, amax) > 1.0:
        # plan inside the limits by the margin: TOPP-RA's solver keeps them only to its tolerances
        v_plan, a_plan = vmax * cfg.planning_margin, amax * cfg.planning_margin
        # TOPP-RA takes the end speed as given, unchecked against the last waypoint's own velocity
        # limits: cap the asked speeds by them (inside, its velocity constraint already does)
        x_cap = np.minimum(v**2, _velocity_caps(d1, v_plan))
        found = _toppra_speeds(toppra, path, s, x_cap, v_plan, a_plan)
        if found is not None:
            sd, method = found, "toppra"
        else:  # one factor for the whole path: velocities scale with it, accelerations with its square
            qd, qdd = _joint_rates(d1, d2, s, v)
            sd, method = v / max(_worst(qd, v_plan), np.sqrt(_worst(qdd, a_plan)), 1.0), "uniform"
    sd, passes = _verified(sd, d1, d2, s, vmax, amax, cfg.restretch_passes)
    qd, qdd = _joint_rates(d1, d2, s, sd)
    dt = _segment_times(s, sd)
    times = np.concatenate([[0.0], np.cumsum(dt)])
    with np.errstate(divide="ignore", invalid="ignore"):
        stretch = np.where(asked_dt > 0, dt / asked_dt, 1.0)
    stretched = stretch > 1.0 + cfg.stretch_tolerance
    # velocities/accelerations are reported in the unscaled limits' units
    vr_limit = float(np.max(np.abs(qd) / limits.velocity_radps))
    ar_limit = float(np.max(np.abs(qdd) / limits.acceleration_radps2))
    for a in (times, asked_t, sd, qd, qdd):
        a.setflags(write=False)
    return Timing(
        times_s=times,
        asked_times_s=asked_t,
        path_speed_mps=sd,
        velocities_radps=qd,
        accelerations_radps2=qdd,
        time_scaled=bool(stretched.any()),
        where=_ranges(stretched),
        max_stretch=float(stretch.max()) if stretch.size else 1.0,
        velocity_ratio=vr_limit,
        acceleration_ratio=ar_limit,
        within_velocity_limits=vr_limit <= tol,
        within_acceleration_limits=ar_limit <= tol,
        method=method,
        restretch_passes=passes,
    )
