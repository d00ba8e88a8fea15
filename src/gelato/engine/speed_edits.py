"""Speed edits of parts of the path, and the profile kinds that set the speed channel (issue #21).

Explicit, not forces: like :func:`gelato.engine.whole_path.apply_profile` they shape the speed channel
after the iterations (:func:`apply_speed_edits`, called from :func:`gelato.engine.solver.solve`), and
positions stay. Every part of the path is found with :mod:`gelato.engine.where`, on the path the solve
was given (the original), so the engine, the observer's checks
(:mod:`gelato.agents.speed_edit_checks`) and the certified stage's rows
(:mod:`gelato.agents.speed_edit_rows`) mean the same waypoints.

* **section** — the waypoints after (until) the closest approach to the target
  (:func:`gelato.engine.where.after` / :func:`~gelato.engine.where.until`), when the path passes it
  (:func:`section_passes`: the approach farther than 5 % of the length from either end);
* **turn_speed** — the waypoints within 5 cm of arc of a turn of the course sharper than ``angle_deg``
  (30 deg; :func:`gelato.engine.where.turning`);
* **climb** — the waypoints whose course rises (falls) more than 5 deg
  (:func:`gelato.engine.where.climbing`).

On its zone an edit sets ``v = v0 f`` (``f`` the factor, else the direction's default ``0.5^I`` /
``1.5^I``, ``I`` the intensity), ``v = speed`` (a section's speed) or ``v = v0 +- delta`` (a climb's
delta; slower never below a tenth of ``v0``), from the **original** speeds ``v0``; waypoints the
original holds still (below 1 mm/s) stay still. A section and a climb change at the edges of their part
(the others' speeds stay, docs/edits.md: under the segment time model the speed then changes linearly
in time over the one segment across the edge); a turn_speed blends back over
:data:`TURN_TRANSITION_M` of arc beside its zone (``1 - smoothstep(d / TURN_TRANSITION_M)``, ``d`` the
arc distance to the zone), the robot slowing into the turn; beyond, nothing changes.

The profile kinds:

* **trapezoidal** — cruise at ``V`` (the given speed, else the original's mean speed) over the middle,
  ramps over the first and last 20 % of the arc length from ``V / 5``; on a ramp ``v^2`` is linear in
  the arc length, so under the segment time model of ``docs/conventions.md`` (a segment of length ``L``
  from ``v_a`` to ``v_b`` takes ``2L / (v_a + v_b)``) the speed is exactly linear in time: a trapezoid.
* **constant_acceleration** — ``v(s) = sqrt(v_s^2 + 2 a s)``: with that time model every segment has
  acceleration ``(v_b^2 - v_a^2) / 2L = a``, the speed against time a straight line. ``a`` is the given
  acceleration (its sign from the direction; none: faster), else chosen so that the speed changes by the
  direction's default over the path (``v_end = 1.5^w v_s``, or ``0.5^w``); ``v_s`` keeps the original's
  duration where positive speeds allow it, else the slow end is a fifth of the mean speed (honestly
  solved: the duration then changes, the acceleration does not).

**Composition — the more specific words win** (as for ``speed``, docs/observer.md): the edits are
applied from the least to the most specific, each over what was there, so where zones overlap the more
specific one decides. Specificity is the rank ``profile (whole path) < section < climb < turn_speed <
speed near an object``, then, within a rank, the shorter zone (by arc length). A ``speed`` constraint
with a target is applied in the iterations (a field); no speed edit writes into its zone (the observer's
zone: ``within + 5 cm`` of the target, else 15 cm). The old profile kinds (``accelerate`` ...) multiply the
channel first; the new ones set it outside those zones; then the zone edits, least specific first.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.engine import where, whole_path
from gelato.engine.position_edits import RESAMPLING_TYPES
from gelato.trajectory.spacing import local_spacing

__all__ = [
    "DEFAULT_TURN_DEG",
    "NEW_PROFILE_KINDS",
    "RANKS",
    "TURN_TRANSITION_M",
    "ZONE_TYPES",
    "apply_speed_edits",
    "build_speed_edit",
    "constant_acceleration_speeds",
    "default_factor",
    "duration",
    "edit_key",
    "is_speed_edit",
    "mean_speed",
    "named_parts",
    "part_label",
    "section_passes",
    "segment_times",
    "time_stamps",
    "trapezoid_speeds",
    "zone",
    "zone_speeds",
]

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]

#: the constraint types that change the speeds of a part of the path
ZONE_TYPES: tuple[str, ...] = ("section", "climb", "turn_speed")
#: the profile kinds of issue #21 (set the speed channel; the others scale it, engine/whole_path.py)
NEW_PROFILE_KINDS: tuple[str, ...] = ("trapezoidal", "constant_acceleration")
#: specificity: the more specific words win where parts overlap (a targeted speed ranks 4)
RANKS: dict[str, int] = {"speed": 0, "profile": 0, "section": 1, "climb": 2, "turn_speed": 3}
#: a turn_speed without ``angle_deg``: turns sharper than this, degrees
DEFAULT_TURN_DEG = 30.0
#: a turn_speed's speeds blend back to the rest over this much arc beside its zone, metres
#: (ObserverConfig.turn_transition_m); a section and a climb change at their edges
TURN_TRANSITION_M = 0.03
#: a section needs the closest approach this fraction of the length away from either end
SECTION_END_FRACTION = 0.05
#: the trapezoid's ramps: this fraction of the length each, from this fraction of the cruise speed
TRAPEZOID_RAMP_FRACTION = 0.2
TRAPEZOID_START_FRACTION = 0.2
#: constant acceleration: the slow end never below this fraction of the mean speed
SLOW_END_FRACTION = 0.2
#: a climb slower by ``delta`` never below this fraction of the original speed
CLIMB_FLOOR_FRACTION = 0.1
#: waypoints the original holds still (m/s): an edit leaves them still
AT_REST_MPS = 1e-3
# the observer's zone of a speed constraint with a target (ObserverConfig speed_influence_m,
# within_transition_m, nearest_length_m, nearest_waypoints): no speed edit writes there
_SPEED_ZONE_M = 0.15
_WITHIN_TRANSITION_M = 0.05
_NEAREST_LENGTH_M = 0.2
_NEAREST_WAYPOINTS = 3


def is_speed_edit(rec: Any) -> bool:
    """A record of this module: a zone type or a new profile kind."""
    kind = getattr(rec, "type", None)
    return kind in ZONE_TYPES or (kind == "profile" and getattr(rec, "kind", None) in NEW_PROFILE_KINDS)


def default_factor(direction: str | None, weight: float, slower: float = 0.5, faster: float = 1.5) -> float:
    """The direction's default speed factor at weight ``w``: ``slower^w`` or ``faster^w``."""
    return float((slower if direction == "slower" else faster) ** weight)


# -- where ------------------------------------------------------------------------------------------
def section_passes(
    scene: Any,
    target: str,
    positions: Array,
    end_fraction: float = SECTION_END_FRACTION,
    distances: Array | None = None,
) -> tuple[bool, int]:
    """Whether the path passes ``target`` (its closest approach lies farther than ``end_fraction`` of the
    length from either end: a path that starts at the bowl, or ends there, never passes it) and the
    waypoint of the closest approach (``distances``: the path's to ``target``, when known)."""
    k = where.closest_approach(scene, target, positions, distances)
    s = where.arc_length(positions)
    total = float(s[-1])
    if total <= 0.0:
        return False, k
    return bool(end_fraction * total < s[k] < (1.0 - end_fraction) * total), k


def turns_read_on(reference: Array, given: Array, records: Sequence[Any]) -> Array:
    """The path whose turns and climbs the zone edits name: the path as ``given`` when the command's
    shape edits keep every waypoint where it was along the path (smooth_corners, pattern: they move it
    across), else the ``reference`` (the path after them). "Round the corners and slow down in the
    turns" slows in the turns the user saw: the rounding makes them gentler, they are still the turns
    (read on the rounded path, a corner rounded below the angle would be no turn at all)."""
    if any(getattr(r, "type", None) in RESAMPLING_TYPES for r in records):
        return reference
    return given


def zone(
    rec: Any,
    positions: Array,
    scene: Any,
    end_fraction: float = SECTION_END_FRACTION,
    distances: Array | None = None,
    turns_on: Array | None = None,
) -> Mask:
    """``(N,)`` the waypoints a zone edit names, read on ``positions`` (the original). A section whose
    target the path never passes names none. ``distances``: a section's signed distances of
    ``positions`` to its target, when already known; ``turns_on``: the positions a turn_speed's turns
    and a climb's slopes are read on when not ``positions`` (:func:`turns_read_on`; the same
    waypoints)."""
    p = np.asarray(positions, dtype=np.float64)[:, :3]
    if turns_on is not None and rec.type in ("turn_speed", "climb"):
        p = np.asarray(turns_on, dtype=np.float64)[:, :3]
    if rec.type == "section":
        if rec.target not in scene.names:  # the scene's own error, as every look-up gives it
            scene.index(rec.target)
        d = distances if distances is not None else scene.signed_distances(p)[:, scene.index(rec.target)]
        if not section_passes(scene, rec.target, p, end_fraction, d)[0]:
            return np.zeros(len(p), dtype=bool)
        pick = where.after if rec.event == "after" else where.until
        return pick(scene, rec.target, p, d)
    if rec.type == "turn_speed":
        return where.turning(p, rec.angle_deg if rec.angle_deg is not None else DEFAULT_TURN_DEG)
    if rec.type == "climb":
        return where.climbing(p, scene.axes.up, rising=rec.slope == "rising")
    raise ValueError(f"{rec.type!r} is not a zone edit; zone edits: {', '.join(ZONE_TYPES)}")


def zone_length(positions: Array, mask: Mask) -> float:
    """The arc length a set of waypoints stands for (half of each segment beside each), metres."""
    p = np.asarray(positions, dtype=np.float64)[:, :3]
    seg = np.linalg.norm(np.diff(p, axis=0), axis=1)
    w = np.zeros(len(p))
    w[:-1] += 0.5 * seg
    w[1:] += 0.5 * seg
    return float(w[mask].sum())


def edit_key(rec: Any, length_m: float) -> tuple[int, float]:
    """Specificity, compared as a tuple: the rank of the type, then the shorter zone."""
    rank = RANKS.get(rec.type, 0)
    if rec.type == "speed" and getattr(rec, "target", None):
        rank = 4
    return rank, -length_m


def zone_speeds(rec: Any, v0: Array, factor: float) -> Array:
    """``(N,)`` the speeds a zone edit asks for at every waypoint, from the original speeds ``v0``
    (applied on its zone and blended beside it): ``v0 * factor``, a section's ``speed``, or a climb's
    ``v0 +- delta`` (slower never below ``CLIMB_FLOOR_FRACTION * v0``). Waypoints at rest stay."""
    v0 = np.asarray(v0, dtype=np.float64)
    if rec.type == "section" and rec.speed is not None:
        out = np.full_like(v0, float(rec.speed))
    elif rec.type == "climb" and rec.delta is not None:
        if rec.direction == "faster":
            out = v0 + rec.delta
        else:
            out = np.maximum(v0 - rec.delta, CLIMB_FLOOR_FRACTION * v0)
    else:
        out = v0 * factor
    return np.where(v0 < AT_REST_MPS, v0, out)


# -- time -------------------------------------------------------------------------------------------
def segment_times(positions: Array, speeds: Array) -> Array:
    """``(N-1,)`` seconds per segment: ``2L / (v_a + v_b)`` (docs/conventions.md); a segment of positive
    length with both speeds zero takes forever (inf), one of no length no time."""
    p = np.asarray(positions, dtype=np.float64)[:, :3]
    v = np.asarray(speeds, dtype=np.float64)
    length = np.linalg.norm(np.diff(p, axis=0), axis=1)
    both = v[:-1] + v[1:]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(length > 0.0, 2.0 * length / both, 0.0)
    return np.where((length > 0.0) & (both <= 0.0), np.inf, t)


def time_stamps(positions: Array, speeds: Array) -> Array:
    """``(N,)`` the time at each waypoint from the start, seconds (inf after a segment that never ends)."""
    return np.concatenate([[0.0], np.cumsum(segment_times(positions, speeds))])


def duration(positions: Array, speeds: Array) -> float:
    """Seconds the path takes (inf when some segment never ends)."""
    return float(segment_times(positions, speeds).sum())


# -- profiles that set the speed channel ------------------------------------------------------------
def trapezoid_speeds(
    positions: Array,
    cruise: float,
    ramp: float = TRAPEZOID_RAMP_FRACTION,
    start: float = TRAPEZOID_START_FRACTION,
) -> Array:
    """``(N,)`` the trapezoid: ``start * cruise`` at both ends, ``cruise`` over the middle, ramps over
    ``ramp`` of the arc length with ``v^2`` linear in it (constant acceleration in time)."""
    s = whole_path.arc_fraction(np.asarray(positions, dtype=np.float64)[:, :3])
    low = start * cruise
    up = np.clip(s / ramp, 0.0, 1.0)
    down = np.clip((1.0 - s) / ramp, 0.0, 1.0)
    x = np.minimum(up, down)
    return np.sqrt(low**2 + (cruise**2 - low**2) * x)


def mean_speed(positions: Array, speeds: Array) -> float:
    """Length over duration (m/s); the mean of the speeds where the duration is not finite or zero."""
    p = np.asarray(positions, dtype=np.float64)[:, :3]
    total = float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())
    t = duration(p, speeds)
    if np.isfinite(t) and t > 0.0:
        return total / t
    return float(np.mean(speeds))


def constant_acceleration_speeds(
    positions: Array,
    mean: float,
    direction: str | None,
    acceleration: float | None,
    change: float,
    slow_end: float = SLOW_END_FRACTION,
) -> tuple[Array, float]:
    """``((N,), a)``: speeds whose plot against time is a straight line of slope ``a`` (m/s^2).

    ``mean`` is the mean speed to keep (length over the original's duration); ``acceleration`` the size of
    ``a`` (the sign from ``direction``, none: faster), else ``a`` such that ``v_end = change * v_start``
    at that mean. The slow end never goes below ``slow_end * mean``: the duration then changes (a large
    acceleration over a short path cannot keep it) and the speeds stay positive.
    """
    p = np.asarray(positions, dtype=np.float64)[:, :3]
    s = where.arc_length(p)
    total = float(s[-1])
    if total <= 0.0 or mean <= 0.0:
        return np.full(len(p), max(mean, 0.0)), 0.0
    t_mean = total / mean
    floor = slow_end * mean
    slower = direction == "slower"
    if acceleration is None:
        r = change
        v_s = 2.0 * mean / (1.0 + r)
        v_e = r * v_s
        a = (v_e**2 - v_s**2) / (2.0 * total)
    else:
        a = -acceleration if slower else acceleration
        if not slower:
            v_s = mean - 0.5 * acceleration * t_mean
            if v_s < floor:
                v_s = floor
        else:
            v_e = mean - 0.5 * acceleration * t_mean
            if v_e < floor:
                v_e = floor
            v_s = float(np.sqrt(v_e**2 + 2.0 * acceleration * total))
    v2 = np.maximum(v_s**2 + 2.0 * a * s, 0.0)
    return np.sqrt(v2), float(a)


# -- the application after the iterations ------------------------------------------------------------
@dataclass(frozen=True)
class _Edit:
    field: Any
    zone: Mask
    key: tuple[int, float]


def _held(fields: Sequence[Any], scene: Any, positions: Array) -> Mask:
    """The zones of the speed constraints with a target (the observer's): no speed edit writes there."""
    held = np.zeros(len(positions), dtype=bool)
    for f in fields:
        rec = f.constraint
        if f.kind != "speed" or not getattr(rec, "target", None):
            continue
        d = scene.signed_distances(positions)[:, scene.index(rec.target)]
        reach = rec.within + _WITHIN_TRANSITION_M if rec.within is not None else _SPEED_ZONE_M
        held |= d <= reach
        if rec.within is None:  # and the nearest stretch of path, as the observer's zone
            order = np.argsort(d, kind="stable")
            covered = np.cumsum(local_spacing(positions)[order])
            k = int(np.searchsorted(covered, _NEAREST_LENGTH_M - 1e-12)) + 1
            held[order[: min(max(k, _NEAREST_WAYPOINTS), len(d))]] = True
    return held


def _set_profile(f: Any, v: Array, v0: Array, p0: Array, positions: Array, cfg: Any) -> Array:
    rec = f.constraint
    if rec.kind == "trapezoidal":
        cruise = float(rec.speed) if rec.speed is not None else float(np.mean(v0))
        return trapezoid_speeds(positions, cruise)
    change = default_factor(
        "slower" if rec.direction == "slower" else "faster",
        float(rec.intensity),
        cfg.default_slower_factor,
        cfg.default_faster_factor,
    )
    out, _ = constant_acceleration_speeds(
        positions, mean_speed(p0, v0), rec.direction, rec.acceleration, change
    )
    return out


def apply_speed_edits(
    waypoints: Array, original: Array, fields: Any, cfg: Any, given: Array | None = None
) -> Array:
    """``(N,)`` the speed channel of ``waypoints`` after every profile and speed edit of ``fields``.

    ``original`` is the path the solve was given after its shape edits (its positions name the zones,
    its speeds are ``v0``); ``given`` the path before them (turns and climbs are read on it when the
    shape edits keep the waypoints along the path: :func:`turns_read_on`).
    Order (see the module): the scaling profiles, the setting ones (outside targeted speed zones), then
    the zone edits from the least to the most specific.
    """
    w = np.asarray(waypoints, dtype=np.float64)
    p, v = w[:, :3], w[:, 3].copy()
    p0, v0 = np.asarray(original, dtype=np.float64)[:, :3], np.asarray(original, dtype=np.float64)[:, 3]
    flist = list(fields.fields)
    for f in flist:  # the profiles that scale the channel (engine/whole_path.py)
        if f.kind == "profile" and f.constraint.kind not in NEW_PROFILE_KINDS:
            v = whole_path.apply_profile(v, p, f, cfg.profile_fraction)
    setting = [f for f in flist if f.kind == "profile" and f.constraint.kind in NEW_PROFILE_KINDS]
    edits = [f for f in flist if f.kind in ZONE_TYPES]
    if not setting and not edits:
        return v
    held = _held(flist, fields.scene, p0)
    for f in setting:
        v = np.where(held, v, _set_profile(f, v, v0, p0, p, cfg))
    records = [f.constraint for f in flist]
    turns_on = None if given is None else turns_read_on(p0, np.asarray(given, dtype=np.float64), records)
    ordered = []
    for f in edits:
        z = zone(f.constraint, p0, fields.scene, turns_on=turns_on)
        ordered.append(_Edit(f, z, edit_key(f.constraint, zone_length(p0, z))))
    ordered.sort(key=lambda e: e.key)  # stable: equals keep their order
    for e in ordered:
        if not e.zone.any():
            continue  # nothing named (no such turn, never passed): nothing to change
        if e.field.constraint.type == "turn_speed":
            d = where.arc_distance(p0, e.zone)
            weight = 1.0 - whole_path.smoothstep(d / TURN_TRANSITION_M)
        else:
            weight = e.zone.astype(np.float64)
        weight[held] = 0.0
        target = zone_speeds(e.field.constraint, v0, e.field.speed_factor)
        v = v + weight * (target - v)
    return v


# -- the field (engine/fields.py FIELD_BUILDERS) ------------------------------------------------------
def build_speed_edit(rec: Any, index: int, scene: Any, cfg: Any, w: float, rs: float) -> Any:
    """A zone edit's :class:`~gelato.engine.fields.Field` (not compiled: applied after the iterations):
    ``speed_factor`` is the factor given, else the direction's default at the record's intensity (its
    meaning: importance and the refinement's gain scale weigh a field, not what "slower" means)."""
    from gelato.engine.fields import Field

    target = scene.index(rec.target) if getattr(rec, "target", None) else -1
    factor = getattr(rec, "factor", None)
    if factor is None:
        factor = default_factor(
            rec.direction, float(rec.intensity), cfg.default_slower_factor, cfg.default_faster_factor
        )
    return Field(index, rec, rec.type, target, w, speed_factor=float(factor), speed_exponent=w)


# -- what a figure shades (gelato.viz) ----------------------------------------------------------------
def part_label(rec: Any) -> str:
    """A zone edit's part in a few words, for a figure's legend."""
    if rec.type == "section":
        return f"{rec.event} passing {rec.target!r}"
    if rec.type == "turn_speed":
        return f"turns over {rec.angle_deg if rec.angle_deg is not None else DEFAULT_TURN_DEG:g} deg"
    return f"{rec.slope} segments"


def named_parts(records: Sequence[Any], scene: Any, positions: Array) -> list[tuple[Any, Mask]]:
    """``(record, (N,) mask)`` for every zone edit of ``records``: the part it names on ``positions``."""
    return [(r, zone(r, positions, scene)) for r in records if getattr(r, "type", None) in ZONE_TYPES]
