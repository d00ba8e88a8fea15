"""Options of the reshaping engine: one frozen dataclass whose defaults carry their units.

Forces are measured in metres (a spring stretched by 1 cm pulls with ``k * 0.01``), so the stiffness
coefficients and the step ``eta`` are dimensionless and ``eta * F`` is a displacement in metres. How
each default was chosen (by measurement on the paper's scenes) is written down in ``docs/engine.md``.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Literal

from gelato.errors import ValidationError

__all__ = ["GOAL_MODES", "EngineConfig"]

#: How the last waypoint is treated: ``free`` moves with the forces (LaTTe), ``fixed`` never moves.
GOAL_MODES: tuple[str, ...] = ("free", "fixed")

_NON_NEGATIVE = (
    "k",
    "k_ang",
    "k_self",
    "k_obstacle",
    "tolerance",
    "blend_fraction",
    "closer_standoff_m",
    "default_clearance_m",
    "cartesian_ramp_fraction",
    "metric_slack_m",
)
_POSITIVE = (
    "eta",
    "k_speed",
    "max_step_m",
    "margin_m",
    "repulsion_range_m",
    "distance_range_m",
    "cartesian_range_m",
    "speed_range_m",
    "above_range_m",
    "distance_gain",
    "cartesian_gain",
    "speed_gain",
    "above_gain",
    "metric_gain",
    "max_gain",
    "default_amount_m",
    "default_slower_factor",
    "default_faster_factor",
    "sample_spacing_m",
    "default_endpoint_amount_m",
    "endpoint_at_m",
    "endpoint_next_to_m",
    "profile_fraction",
)


@dataclass(frozen=True)
class EngineConfig:
    """Coefficients of Algorithm 1, the fields' defaults and the safety rules.

    Attributes:
        k: segment-spring stiffness of ``F_wp`` (dimensionless: force in metres per metre of stretch).
        k_ang: curvature stiffness of ``F_ang`` (dimensionless).
        k_self: adherence stiffness of ``F_self`` towards the path given to :func:`solve`
            (dimensionless).
        eta: step size of the update ``xi <- xi + eta * F_total`` (dimensionless).
        iterations: the number of iterations ``J`` at most.
        tolerance: early stop when the largest step of an iteration is below this many metres (and
            m/s on the speed channel); 0 disables the early stop.
        max_step_m: no waypoint moves more than this many metres in one iteration (a guard against
            overshoot when gains are raised by the refinement planner).
        k_speed: relaxation rate of the speed channel towards its target (dimensionless; the speed
            gap shrinks by ``eta * k_speed`` per iteration).
        k_obstacle: stiffness of the always-on obstacle repulsion (dimensionless).
        margin_m: safety margin, metres: every returned waypoint and segment sample keeps at least
            this clearance from every primitive, or the result says it could not.
        repulsion_range_m: the obstacle repulsion acts within this distance of a surface, metres.
        distance_range_m: region of influence of ``closer`` / ``farther``, metres from the surface.
        cartesian_range_m: locality of a Cartesian shift with a target, metres from its surface.
        speed_range_m: region of a speed change with a target, metres from its surface.
        above_range_m: footprint radius of ``above`` / ``below`` in point-based mode, metres (a point
            has no footprint of its own).
        blend_fraction: width of each field's smooth fall-off beyond its range, as a fraction of it.
        distance_gain, cartesian_gain, speed_gain, above_gain: base weight of each constraint type;
            ``k_cos = gain * intensity * importance * gain_scale`` (dimensionless).
        metric_gain: extra factor on ``k_cos`` where a metric target (``min_distance``,
            ``max_distance``, ``amount``, ``clearance``) is given, so the target is reached.
        metric_slack_m: one-sided fields (``farther`` with ``min_distance``, ``above``/``below``) aim
            this many metres past their bound, because such a push settles a little short of its goal.
        max_gain: ``k_cos`` is capped here so that ``eta * k_cos`` stays in the stable range.
        closer_standoff_m: ``closer`` without metric fields pulls towards this distance from the
            surface, metres (never below ``margin_m``).
        default_amount_m: Cartesian shift per unit of weight without ``amount``, metres.
        cartesian_ramp_fraction: a Cartesian shift fades in (smoothstep) over this fraction of the
            path's length from the fixed start (and from the goal when it is fixed); 0: no ramp.
        default_slower_factor, default_faster_factor: speed multiplier per unit of weight without
            ``factor`` (raised to the weight).
        default_clearance_m: ``above`` / ``below`` clearance without ``clearance``, metres.
        default_endpoint_amount_m: how far a named end moves per unit of weight without ``amount``
            ("end higher"), metres.
        endpoint_at_m, endpoint_next_to_m: an end moved "at" / "next to" an object stops this far
            outside its surface, metres.
        profile_fraction: the stretch of the path (by arc length) a speed profile reshapes.
        goal: ``"free"`` (the last waypoint moves, as in LaTTe) or ``"fixed"``.
        point_based: collapse every object to its centre point (the paper's baseline); only this
            mode may penetrate, and it skips the safety repair.
        weigh_by_importance: multiply ``k_cos`` by each constraint's ``importance``.
        repair: run the final safety projection (geometry-aware mode only).
        repair_rounds: passes of the safety projection at most.
        sample_spacing_m: segments are checked at points at most this far apart, metres.
    """

    k: float = 1.0
    k_ang: float = 4.0
    k_self: float = 0.2
    eta: float = 0.1
    iterations: int = 300
    tolerance: float = 1e-5
    max_step_m: float = 0.01
    k_speed: float = 1.0
    k_obstacle: float = 5.0
    margin_m: float = 0.01
    repulsion_range_m: float = 0.03
    distance_range_m: float = 0.3
    cartesian_range_m: float = 0.15
    speed_range_m: float = 0.3
    above_range_m: float = 0.3
    blend_fraction: float = 0.5
    distance_gain: float = 0.4
    cartesian_gain: float = 1.0
    speed_gain: float = 1.0
    above_gain: float = 2.0
    metric_gain: float = 4.0
    metric_slack_m: float = 0.04
    max_gain: float = 8.0
    closer_standoff_m: float = 0.03
    default_amount_m: float = 0.1
    cartesian_ramp_fraction: float = 0.1
    default_slower_factor: float = 0.5
    default_faster_factor: float = 1.5
    default_clearance_m: float = 0.05
    default_endpoint_amount_m: float = 0.05
    endpoint_at_m: float = 0.02
    endpoint_next_to_m: float = 0.06
    profile_fraction: float = 1.0 / 3.0
    goal: Literal["free", "fixed"] = "free"
    point_based: bool = False
    weigh_by_importance: bool = True
    repair: bool = True
    repair_rounds: int = 50
    sample_spacing_m: float = 0.005

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name in _POSITIVE and not (_finite(value) and value > 0.0):
                raise ValidationError(f"EngineConfig.{f.name} must be a positive number, got {value!r}")
            if f.name in _NON_NEGATIVE and not (_finite(value) and value >= 0.0):
                raise ValidationError(f"EngineConfig.{f.name} must be a number >= 0, got {value!r}")
        for name in ("iterations", "repair_rounds"):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < 0:
                raise ValidationError(f"EngineConfig.{name} must be an integer >= 0, got {value!r}")
        if self.goal not in GOAL_MODES:
            raise ValidationError(
                f"EngineConfig.goal must be one of {', '.join(GOAL_MODES)}, got {self.goal!r}"
            )
        if self.default_slower_factor >= 1.0 or self.default_faster_factor <= 1.0:
            raise ValidationError(
                "EngineConfig.default_slower_factor must be below 1 and default_faster_factor above 1"
            )

    def influence_range(self, constraint_type: str) -> float:
        """Default region of influence of a constraint type, metres (from the target's surface)."""
        table = {
            "distance": self.distance_range_m,
            "cartesian": self.cartesian_range_m,
            "speed": self.speed_range_m,
            "above": self.above_range_m,
            "below": self.above_range_m,
            "endpoint": self.cartesian_range_m,
            "profile": self.speed_range_m,
            "section": self.speed_range_m,
            "turn_speed": self.speed_range_m,
            "climb": self.speed_range_m,
            # position edits (issue #21; engine/position_edits.py): explicit, their reach is their own
            "extend": self.cartesian_range_m,
            "stop": self.distance_range_m,
            "not_over": self.above_range_m,
            "bound": self.cartesian_range_m,
            "smooth_corners": self.cartesian_range_m,
            "pattern": self.cartesian_range_m,
        }
        if constraint_type not in table:
            raise ValidationError(f"unknown constraint type {constraint_type!r}; types: {', '.join(table)}")
        return table[constraint_type]

    def base_gain(self, constraint_type: str) -> float:
        """Base weight of a constraint type (before intensity, importance and scaling)."""
        table = {
            "distance": self.distance_gain,
            "cartesian": self.cartesian_gain,
            "speed": self.speed_gain,
            "above": self.above_gain,
            "below": self.above_gain,
            "endpoint": 1.0,
            "profile": 1.0,
            "section": 1.0,
            "turn_speed": 1.0,
            "climb": 1.0,
            "extend": 1.0,
            "stop": 1.0,
            "not_over": 1.0,
            "bound": 1.0,
            "smooth_corners": 1.0,
            "pattern": 1.0,
        }
        if constraint_type not in table:
            raise ValidationError(f"unknown constraint type {constraint_type!r}; types: {', '.join(table)}")
        return table[constraint_type]


def _finite(value: object) -> bool:
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return False
    return v == v and v not in (float("inf"), float("-inf"))
