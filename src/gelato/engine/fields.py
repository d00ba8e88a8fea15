"""Constraints -> fields: the inspectable first step of a reshape (the solve is the second).

Every field is computed from the **closest points on the primitives** (in point-based mode, from each
object collapsed to its centre point), with a region of influence measured from the surface. A field is
one row of numbers (:class:`Field`); a :class:`FieldSet` holds the rows and the geometry they act on,
packed for the compiled loop of :mod:`gelato.engine.kernels`.

Weights: ``k_cos = base_gain(type) * intensity * importance * gain_scale`` (importance only with
``EngineConfig.weigh_by_importance``), times ``metric_gain`` where a metric target is given, capped at
``max_gain``. A constraint whose ``k_cos`` is 0 (zero intensity) makes no field at all.

Per type (``d`` the signed distance of a waypoint to the target's surface, ``n`` the outward normal at
its closest point, ``R`` the range, ``b`` the fall-off width, ``phi`` the fall-off weight):

=============  ===================================================================================
closer         ``k_cos phi(d) (d_goal - d) n``; ``d_goal`` = the standoff (>= margin), or
               ``min_distance``, or the middle of ``[lower, max_distance]``
farther        ``k_cos (d_goal - d) n`` for ``d < d_goal``; ``d_goal`` = ``R``, or ``min_distance`` plus
               the slack (at most the middle of ``[min_distance, max_distance]``)
cartesian      shift by ``A s_i`` along the direction word, ``s_i = phi(d_i)`` near a target (1 without);
               ``A = amount`` or ``default_amount_m * weight``
speed          speed target ``v_i^0 f^(a phi(d_i))`` over the whole region ``d <= R`` (``R = within``
               when given), global without a target; ``f = factor`` (``a = 1``) or the default
               factor with ``a`` = the weight
above / below  ``k_cos (c - h) u`` for waypoints over the footprint whose height ``h`` over (under) the
               surface along ``up`` is below ``c`` = the clearance plus the slack
endpoint       not a force: the named end is displaced before the iterations, the rest follows by a
               smoothstep in the arc length (:mod:`gelato.engine.whole_path`)
profile        not a force: the speed channel is shaped after the iterations (same module)
section,       not forces: the speeds of a part of the path (after / until passing an object, the
turn_speed,    turns, rising / falling segments) are set after the iterations
climb          (:mod:`gelato.engine.speed_edits`; also the trapezoidal / constant_acceleration profiles)
stop, extend,  not forces: the path is cut / extended / rounded / patterned before the iterations, which
smooth_corners then run from the edited path (:mod:`gelato.engine.position_edits`)
pattern
bound,         not forces: exact projections after the iterations, alternating with the safety repair
not_over       (same module); they hold at any intensity (an absolute limit)
=============  ===================================================================================
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.constraints import parse_constraints
from gelato.engine import kernels
from gelato.engine.config import EngineConfig
from gelato.engine.position_edits import ABSOLUTE_TYPES, build_position_edit
from gelato.engine.speed_edits import build_speed_edit
from gelato.errors import ValidationError
from gelato.geometry import kernels as geometry_kernels
from gelato.scene import Scene

__all__ = ["FIELD_BUILDERS", "Field", "FieldSet", "build_fields", "constraint_weight"]

_KIND_NAMES = {
    kernels.KIND_CLOSER: "closer",
    kernels.KIND_FARTHER: "farther",
    kernels.KIND_CARTESIAN: "cartesian",
    kernels.KIND_SPEED: "speed",
    kernels.KIND_ABOVE: "above",
    kernels.KIND_BELOW: "below",
}


@dataclass(frozen=True)
class Field:
    """One constraint as a field: the numbers the compiled loop reads, by name.

    Attributes:
        index: position of the constraint in the list given to :func:`build_fields`.
        constraint: the record it came from.
        kind: ``closer``, ``farther``, ``cartesian``, ``speed``, ``above`` or ``below``.
        target_index: index of the target in the scene (-1: none).
        gain: ``k_cos`` (dimensionless).
        range_m: region of influence from the target's surface, metres.
        blend_m: width of the smooth fall-off beyond ``range_m``, metres.
        goal_m: distance goal (closer/farther) or clearance (above/below), metres.
        direction: ``(3,)`` unit vector: the Cartesian direction or the ``up`` of above/below.
        amount_m: Cartesian displacement, metres.
        speed_factor: speed multiplier of a speed field (1 otherwise).
        speed_exponent: weight ``a`` of the speed factor.
        ramp_fraction: Cartesian shifts fade in over this fraction of the path's length from a fixed end.
    """

    index: int
    constraint: Any
    kind: str
    target_index: int
    gain: float
    range_m: float = 0.0
    blend_m: float = 0.0
    goal_m: float = 0.0
    direction: tuple[float, float, float] = (0.0, 0.0, 0.0)
    amount_m: float = 0.0
    speed_factor: float = 1.0
    speed_exponent: float = 0.0
    ramp_fraction: float = 0.0

    @property
    def compiled(self) -> bool:
        """Whether the compiled loop runs this field (endpoint edits and speed profiles run around it)."""
        return self.kind in _KIND_NAMES.values()

    @property
    def kind_code(self) -> int:
        return {name: code for code, name in _KIND_NAMES.items()}[self.kind]

    def row(self) -> NDArray[np.float64]:
        """The field as one row ``(N_COLUMNS,)`` of the kernel's table."""
        r = np.zeros(kernels.N_COLUMNS)
        r[kernels.COL_GAIN] = self.gain
        r[kernels.COL_RANGE] = self.range_m
        r[kernels.COL_BLEND] = self.blend_m
        r[kernels.COL_GOAL] = self.goal_m
        r[kernels.COL_UX : kernels.COL_UX + 3] = self.direction
        r[kernels.COL_AMOUNT] = self.amount_m
        r[kernels.COL_LOG_FACTOR] = np.log(self.speed_factor)
        r[kernels.COL_EXPONENT] = self.speed_exponent
        r[kernels.COL_KIND] = self.kind_code
        r[kernels.COL_TARGET] = self.target_index
        r[kernels.COL_RAMP] = self.ramp_fraction
        return r


@dataclass(frozen=True)
class FieldSet:
    """The fields of a constraint list and the geometry they act on, packed for the compiled loop.

    Attributes:
        fields: one :class:`Field` per constraint with a non-zero weight, in input order.
        scene: the scene the fields were built in.
        point_based: whether every object was collapsed to its centre point.
        geometry: the object table ``(M, GEO_COLUMNS)`` the optimiser sees (point objects in
            point-based mode), with each object's repulsion range (see :mod:`gelato.engine.kernels`).
        safety_geometry: the same for the real primitives (what the safety check measures).
    """

    fields: tuple[Field, ...]
    scene: Scene
    point_based: bool
    geometry: NDArray[np.float64] = field(repr=False)
    safety_geometry: NDArray[np.float64] = field(repr=False)

    def __len__(self) -> int:
        return len(self.fields)

    @property
    def repulsion_range_m(self) -> NDArray[np.float64]:
        """``(M,)`` range of the obstacle repulsion per object, metres."""
        return self.geometry[:, kernels.G_REPULSION]

    def table(self) -> NDArray[np.float64]:
        """The field table ``(F, N_COLUMNS)`` for :func:`kernels.solve_loop`."""
        rows = [f.row() for f in self.fields if f.compiled]
        return np.array(rows, dtype=np.float64).reshape(-1, kernels.N_COLUMNS)

    def describe(self) -> list[dict[str, Any]]:
        """One JSON-ready dict per field (kind, target, gain, range, goal ...)."""
        out = []
        for f in self.fields:
            target = self.scene.objects[f.target_index].name if f.target_index >= 0 else None
            out.append(
                {
                    "constraint": f.index, "kind": f.kind, "target": target, "gain": f.gain,
                    "range_m": f.range_m, "blend_m": f.blend_m, "goal_m": f.goal_m,
                    "direction": list(f.direction), "amount_m": f.amount_m,
                    "speed_factor": f.speed_factor, "speed_exponent": f.speed_exponent,
                }
            )  # fmt: skip
        return out


def constraint_weight(record: Any, config: EngineConfig, gain_scale: float = 1.0) -> float:
    """``k_cos`` before the metric factor: ``base_gain * intensity * importance * gain_scale``."""
    importance = float(record.importance) if config.weigh_by_importance else 1.0
    return config.base_gain(record.type) * float(record.intensity) * importance * float(gain_scale)


def _capped(value: float, config: EngineConfig) -> float:
    return min(value, config.max_gain)


# -- builders: (record, index, scene, config, weight, range_scale) -> Field --------------------------
def _build_distance(rec: Any, index: int, scene: Scene, cfg: EngineConfig, w: float, rs: float) -> Field:
    target = scene.index(rec.target)
    rng = cfg.distance_range_m * rs
    metric = rec.min_distance is not None or rec.max_distance is not None
    gain = _capped(w * (cfg.metric_gain if metric else 1.0), cfg)
    lower = max(cfg.margin_m, rec.min_distance or 0.0)
    if rec.direction == "closer":
        goal = max(lower, cfg.closer_standoff_m) if rec.min_distance is None else lower
        if rec.max_distance is not None:
            goal = max(lower, 0.5 * (lower + rec.max_distance))
        kind = "closer"
    else:
        # a one-sided push settles a little short of its goal: aim past a metric bound by the slack
        goal = rec.min_distance + cfg.metric_slack_m if rec.min_distance is not None else rng
        if rec.max_distance is not None:
            lower = rec.min_distance or 0.0
            goal = (
                min(goal, 0.5 * (lower + rec.max_distance))
                if rec.min_distance is not None
                else min(goal, rec.max_distance)
            )
        kind = "farther"
    return Field(index, rec, kind, target, gain, rng, cfg.blend_fraction * rng, goal)


def _build_cartesian(rec: Any, index: int, scene: Scene, cfg: EngineConfig, w: float, rs: float) -> Field:
    target = scene.index(rec.target) if rec.target else -1
    rng = cfg.cartesian_range_m * rs
    u = scene.axes.direction(rec.direction)
    amount = rec.amount if rec.amount is not None else cfg.default_amount_m * w / cfg.cartesian_gain
    gain = _capped(w * (cfg.metric_gain if rec.amount is not None else 1.0), cfg)
    return Field(
        index, rec, "cartesian", target, gain, rng, cfg.blend_fraction * rng,
        direction=tuple(float(c) for c in u), amount_m=float(amount),  # type: ignore[arg-type]
        ramp_fraction=cfg.cartesian_ramp_fraction,
    )  # fmt: skip


def _build_speed(rec: Any, index: int, scene: Scene, cfg: EngineConfig, w: float, rs: float) -> Field:
    target = scene.index(rec.target) if rec.target else -1
    base = rec.within if rec.within is not None else cfg.speed_range_m
    rng = base * rs
    if rec.factor is not None:
        factor, exponent = float(rec.factor), 1.0
    else:
        factor = cfg.default_slower_factor if rec.direction == "slower" else cfg.default_faster_factor
        exponent = w
    return Field(
        index, rec, "speed", target, w, rng, cfg.blend_fraction * rng,
        speed_factor=factor, speed_exponent=exponent,
    )  # fmt: skip


def _build_above_below(rec: Any, index: int, scene: Scene, cfg: EngineConfig, w: float, rs: float) -> Field:
    target = scene.index(rec.target)
    up = scene.axes.direction("up") * (1.0 if rec.type == "above" else -1.0)
    clearance = rec.clearance if rec.clearance is not None else cfg.default_clearance_m
    gain = _capped(w * (cfg.metric_gain if rec.clearance is not None else 1.0), cfg)
    rng = cfg.above_range_m * rs
    goal = max(float(clearance), cfg.margin_m) + cfg.metric_slack_m  # aim past the clearance (one-sided)
    return Field(
        index, rec, rec.type, target, gain, rng, 0.0, goal,
        direction=tuple(float(c) for c in up),  # type: ignore[arg-type]
    )  # fmt: skip


def _build_endpoint(rec: Any, index: int, scene: Scene, cfg: EngineConfig, w: float, rs: float) -> Field:
    """An end moved along a direction word (``amount`` or ``default_endpoint_amount_m * weight``), or
    next to / at a target (``goal_m``: how far outside its surface)."""
    if rec.target:
        standoff = cfg.endpoint_next_to_m if rec.relation == "next_to" else cfg.endpoint_at_m
        return Field(index, rec, "endpoint", scene.index(rec.target), w, goal_m=max(standoff, cfg.margin_m))
    u = scene.axes.direction(rec.direction)
    amount = rec.amount if rec.amount is not None else cfg.default_endpoint_amount_m * w
    return Field(
        index, rec, "endpoint", -1, w,
        direction=tuple(float(c) for c in u), amount_m=float(amount),  # type: ignore[arg-type]
    )  # fmt: skip


def _build_profile(rec: Any, index: int, scene: Scene, cfg: EngineConfig, w: float, rs: float) -> Field:
    """A speed profile: ``speed_factor`` is its end factor (faster ``F^w``, slower ``S^w``)."""
    faster = rec.kind == "accelerate"
    base = cfg.default_faster_factor if faster else cfg.default_slower_factor
    return Field(index, rec, "profile", -1, w, speed_factor=float(base**w), speed_exponent=w)


#: constraint ``type`` -> field builder: the one table of that dispatch.
FIELD_BUILDERS: dict[str, Callable[[Any, int, Scene, EngineConfig, float, float], Field]] = {
    "distance": _build_distance,
    "cartesian": _build_cartesian,
    "speed": _build_speed,
    "above": _build_above_below,
    "below": _build_above_below,
    "endpoint": _build_endpoint,
    "profile": _build_profile,
    # speed edits of parts of the path (issue #21; not compiled: engine/speed_edits.py)
    "section": build_speed_edit,
    "turn_speed": build_speed_edit,
    "climb": build_speed_edit,
    # position edits (issue #21; not compiled: engine/position_edits.py, before / after the iterations)
    "extend": build_position_edit,
    "stop": build_position_edit,
    "smooth_corners": build_position_edit,
    "pattern": build_position_edit,
    "bound": build_position_edit,
    "not_over": build_position_edit,
}


def _geometry(scene: Scene, repulsion_m: float, *, points: bool = False) -> NDArray[np.float64]:
    """The object table ``(M, GEO_COLUMNS)`` of :mod:`gelato.engine.kernels`.

    With ``points`` every object is a sphere of radius 0 at its centre: its closest point is the centre.
    """
    codes, params, Rs, ts = scene.kernel_arrays()
    m = len(scene)
    geo = np.zeros((m, kernels.GEO_COLUMNS))
    geo[:, kernels.G_POS : kernels.G_POS + 3] = ts.reshape(-1, 3)
    geo[:, kernels.G_REPULSION] = repulsion_m
    if points:
        geo[:, kernels.G_CODE] = geometry_kernels.CODE_SPHERE
        geo[:, kernels.G_ROT : kernels.G_ROT + 9] = np.eye(3).reshape(9)
        return geo
    geo[:, kernels.G_CODE] = codes
    geo[:, kernels.G_PARAMS : kernels.G_PARAMS + 3] = params.reshape(-1, 3)
    geo[:, kernels.G_ROT : kernels.G_ROT + 9] = Rs.reshape(-1, 9)
    geo[:, kernels.G_RADIUS] = [o.primitive.bounding_radius() for o in scene.objects]
    return geo


def _per_constraint(values: Sequence[float] | None, n: int, what: str) -> list[float]:
    if values is None:
        return [1.0] * n
    out = [float(v) for v in values]
    if len(out) != n:
        raise ValidationError(f"{what} needs one value per constraint ({n}), got {len(out)}")
    if not all(np.isfinite(v) and v > 0.0 for v in out):
        raise ValidationError(f"{what} values must be positive numbers, got {out}")
    return out


def build_fields(
    scene: Scene,
    constraints: Iterable[Any],
    config: EngineConfig | None = None,
    *,
    range_scale: Sequence[float] | None = None,
    gain_scale: Sequence[float] | None = None,
) -> FieldSet:
    """Turn constraint records (or dicts) into the fields of one solve.

    Args:
        scene: the objects the constraints name and the path must avoid.
        constraints: records or dicts as in ``shared/contracts.md``; dicts are validated.
        config: engine options; the defaults when None.
        range_scale: one multiplier per constraint on its region of influence (refinement planner).
        gain_scale: one multiplier per constraint on its weight ``k_cos``.

    Raises:
        ConstraintError: a malformed record; UnknownObjectError: a target that is not in the scene.
        ValidationError: a scale list of the wrong length or with a non-positive value.
    """
    cfg = config or EngineConfig()
    records: list[Any] = parse_constraints(list(constraints), scene.names)
    ranges = _per_constraint(range_scale, len(records), "range_scale")
    gains = _per_constraint(gain_scale, len(records), "gain_scale")
    built = []
    for i, (rec, rs, gs) in enumerate(zip(records, ranges, gains, strict=True)):
        weight = constraint_weight(rec, cfg, gs)
        if weight <= 0.0 and rec.type not in ABSOLUTE_TYPES:  # a bound holds at any intensity
            continue
        built.append(FIELD_BUILDERS[str(rec.type)](rec, i, scene, cfg, weight, rs))
    geometry = _geometry(scene, cfg.repulsion_range_m, points=cfg.point_based)
    for f in built:  # a closer goal inside the repulsion range must not be fought by it
        if f.kind == "closer":
            row = geometry[f.target_index]
            row[kernels.G_REPULSION] = min(row[kernels.G_REPULSION], max(f.goal_m, cfg.margin_m))
    geometry.setflags(write=False)
    safety_geometry = _geometry(scene, cfg.repulsion_range_m)
    safety_geometry.setflags(write=False)
    return FieldSet(tuple(built), scene, cfg.point_based, geometry, safety_geometry)
