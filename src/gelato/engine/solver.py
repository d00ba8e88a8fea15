"""The solve: Algorithm 1 over a :class:`~gelato.engine.fields.FieldSet`, then the safety guarantee.

:func:`solve` accepts any trajectory as its initial path — ``F_self`` and the rest lengths of
``F_wp``/``F_ang`` refer to the path it is given — so sequential agents can chain solves, each from the
previous result. After the iterations, the geometry-aware mode projects the path out of every primitive
(:func:`gelato.engine.safety.repair`) and measures it again at the waypoints and along the segments;
``safe`` says whether every point keeps the margin. Point-based mode skips the projection and reports
its clearance against the real primitives, so its penetrations show.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.engine import kernels, position_edits, safety, speed_edits, whole_path
from gelato.engine.config import EngineConfig
from gelato.engine.fields import FieldSet, build_fields
from gelato.scene import Scene
from gelato.trajectory import Trajectory

__all__ = ["FORCE_TERMS", "SafetyReport", "SolveResult", "check_safety", "reshape_once", "solve"]

logger = logging.getLogger(__name__)

#: names of the per-term force norms, in the order the kernel reports them.
FORCE_TERMS: tuple[str, ...] = ("wp", "ang", "ext", "self", "speed")


@dataclass(frozen=True)
class SafetyReport:
    """Clearance of a path against the real primitives.

    Attributes:
        min_clearance: smallest signed distance of any waypoint or segment sample, metres (inf
            without objects).
        penetrating_waypoints: waypoints inside some solid.
        violations: waypoints or segment samples closer than their threshold (the margin).
        safe: no violation.
    """

    min_clearance: float
    penetrating_waypoints: int
    violations: int

    @property
    def safe(self) -> bool:
        return self.violations == 0


@dataclass(frozen=True)
class SolveResult:
    """What one solve returns.

    Attributes:
        trajectory: the reshaped path ``(N, 4)``.
        initial: the path the solve started from.
        iterations: iterations of Algorithm 1 run.
        converged: the largest step fell below ``EngineConfig.tolerance`` before ``J`` ran out.
        force_norms: Frobenius norm over the movable waypoints of each term at the last iteration,
            keys :data:`FORCE_TERMS` (metres; ``speed`` in m/s).
        min_clearance: smallest signed distance to the real primitives, metres.
        penetrating_waypoints: waypoints inside some solid.
        safe: every waypoint and segment sample keeps the margin (fixed ends that already did not are
            exempt, see ``docs/engine.md``).
        repair_passes: passes of the safety projection (0 when none ran).
        point_based: solved with objects collapsed to their centres.
        fields: the fields that were applied.
    """

    trajectory: Trajectory
    initial: Trajectory
    iterations: int
    converged: bool
    force_norms: Mapping[str, float]
    min_clearance: float
    penetrating_waypoints: int
    safe: bool
    repair_passes: int = 0
    point_based: bool = False
    fields: FieldSet | None = field(default=None, repr=False, compare=False)

    def to_dict(self) -> dict[str, Any]:
        """Diagnostics as JSON-ready values (an infinite clearance becomes None)."""
        clearance = self.min_clearance if np.isfinite(self.min_clearance) else None
        return {
            "trajectory": self.trajectory.to_list(),
            "iterations": self.iterations,
            "converged": self.converged,
            "force_norms": dict(self.force_norms),
            "safety": {"min_clearance": clearance, "penetrating_waypoints": self.penetrating_waypoints},
            "safe": self.safe,
            "repair_passes": self.repair_passes,
            "point_based": self.point_based,
        }


def _exempt(points: NDArray[np.float64], fixed: NDArray[np.bool_], fields: FieldSet, margin: float) -> Any:
    """Fixed waypoints that are already closer than the margin cannot be helped: exempt them."""
    exempt = np.zeros(len(points), dtype=np.bool_)
    for i in np.flatnonzero(fixed):
        one = np.ascontiguousarray(points[i : i + 1])
        best, _, _ = safety.clearance_scan(one, fields.safety_geometry, margin, 1.0, exempt[:1] & False)
        exempt[i] = best < margin
    return exempt


def check_safety(
    positions: ArrayLike, fields: FieldSet, config: EngineConfig, exempt: NDArray[np.bool_] | None = None
) -> SafetyReport:
    """Clearance of positions ``(N, 3)`` against the real primitives of ``fields.scene``."""
    p = np.ascontiguousarray(np.asarray(positions, dtype=np.float64)[:, :3])
    if exempt is None:
        exempt = np.zeros(len(p), dtype=np.bool_)
    best, penetrating, violations = safety.clearance_scan(
        p, fields.safety_geometry, config.margin_m, config.sample_spacing_m, exempt
    )
    return SafetyReport(float(best), int(penetrating), int(violations))


def _as_trajectory(trajectory: Trajectory | ArrayLike) -> Trajectory:
    return trajectory if isinstance(trajectory, Trajectory) else Trajectory(np.asarray(trajectory))


def solve(
    trajectory: Trajectory | ArrayLike, fields: FieldSet, config: EngineConfig | None = None
) -> SolveResult:
    """Run Algorithm 1 from ``trajectory`` under ``fields``, then make the result safe (or say it is not).

    Args:
        trajectory: the initial path ``(N, 4)`` ``[x, y, z, v]``; ``F_self`` pulls towards it.
        fields: from :func:`build_fields` in the same scene.
        config: engine options; the defaults when None. ``point_based`` is taken from ``fields``.

    Returns:
        A frozen :class:`SolveResult`. With no fields the input comes back unchanged (safety measured).
    """
    cfg = config or EngineConfig()
    initial = _as_trajectory(trajectory)
    w0 = np.ascontiguousarray(initial.waypoints, dtype=np.float64)
    # the shape edits (stop, extend, smooth_corners, pattern) edit the path before the iterations, which
    # then run from it (rest shape and F_self included): the observer's reference (engine/position_edits)
    given = w0
    w0 = position_edits.apply_shape_edits(w0, fields, cfg)
    reference = w0
    n = len(w0)
    fixed = np.zeros(n, dtype=np.bool_)
    fixed[0] = True
    # an endpoint edit places the ends itself: the iterations keep the goal where the edit left it
    hold_goal = (
        cfg.goal == "fixed"
        or any(f.kind == "endpoint" for f in fields.fields)
        or position_edits.places_goal(fields)
    )
    fixed[-1] |= hold_goal
    norms = np.zeros(len(FORCE_TERMS))
    # an endpoint edit displaces the path before the iterations, which then start from it
    for f in fields.fields:
        if f.kind == "endpoint":
            w0 = w0.copy()
            w0[:, :3] = whole_path.apply_endpoint(w0[:, :3], f, fields.scene)
    compiled = [f for f in fields.fields if f.compiled]
    if not compiled:
        w, done, converged = w0.copy(), 0, True
    elif all(f.kind == "speed" for f in compiled) and not any(f.kind == "endpoint" for f in fields.fields):
        # a speed command changes speeds only: the speed channel's fixed point on the unmoved path
        # (positions move only in the safety repair below, where the given path breaks the margin)
        w, done, converged = w0.copy(), 1, True
        _, logv = kernels.external_forces(w0, w0, fields.table(), fields.geometry, cfg.k_self, 0.0)
        w[:, 3] = np.where(logv != 0.0, w0[:, 3] * np.exp(logv), w0[:, 3])
    else:
        w = np.empty_like(w0)
        done, converged = kernels.solve_loop(
            w0, fields.table(), fields.geometry, cfg.k, cfg.k_ang, cfg.k_self, cfg.k_speed,
            cfg.k_obstacle, cfg.eta, cfg.iterations, cfg.tolerance, cfg.max_step_m, hold_goal,
            w, norms,
        )  # fmt: skip
    # speed profiles and the speed edits of parts of the path shape the speed channel after the
    # iterations (engine/speed_edits.py: the scaling profiles, then the setting ones, then the zones)
    w[:, 3] = speed_edits.apply_speed_edits(w, reference, fields, cfg, given)
    exempt = _exempt(w0[:, :3], fixed, fields, cfg.margin_m)
    passes = 0
    report = check_safety(w, fields, cfg, exempt)
    if fields.fields and not report.safe and not fields.point_based and cfg.repair:
        positions = np.ascontiguousarray(w[:, :3])
        passes, _ = safety.repair(
            positions,
            ~fixed,
            exempt,
            fields.safety_geometry,
            cfg.margin_m,
            cfg.sample_spacing_m,
            cfg.repair_rounds,
        )
        w[:, :3] = positions
        report = check_safety(w, fields, cfg, exempt)
    if position_edits.projects(fields):  # bound / not_over: exact and last, alternating with the repair
        passes += position_edits.enforce_projections(w, fields, cfg, fixed, exempt)
        report = check_safety(w, fields, cfg, exempt)
    if not report.safe:
        logger.warning(
            "reshaped path is not safe: %d points closer than %.3g m (min clearance %.4g m)",
            report.violations, cfg.margin_m, report.min_clearance,
        )  # fmt: skip
    return SolveResult(
        trajectory=Trajectory(w) if fields.fields else initial,
        initial=initial,
        iterations=int(done),
        converged=bool(converged),
        force_norms=MappingProxyType({k: float(v) for k, v in zip(FORCE_TERMS, norms, strict=True)}),
        min_clearance=report.min_clearance,
        penetrating_waypoints=report.penetrating_waypoints,
        safe=report.safe,
        repair_passes=int(passes),
        point_based=fields.point_based,
        fields=fields,
    )


def reshape_once(
    trajectory: Trajectory | ArrayLike,
    scene: Scene,
    constraints: Iterable[Any],
    config: EngineConfig | None = None,
    *,
    range_scale: Sequence[float] | None = None,
    gain_scale: Sequence[float] | None = None,
) -> SolveResult:
    """Build the fields of ``constraints`` in ``scene`` and solve once from ``trajectory``."""
    cfg = config or EngineConfig()
    fields = build_fields(scene, constraints, cfg, range_scale=range_scale, gain_scale=gain_scale)
    return solve(trajectory, fields, cfg)
