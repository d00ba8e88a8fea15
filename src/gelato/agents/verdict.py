"""What the observer reports: its options, one :class:`Check` per measured condition, and the verdict.

Every number here is in metres, metres per second or a plain ratio; ``docs/observer.md`` gives the
reasoning behind each default of :class:`ObserverConfig`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any

from gelato.errors import ValidationError

__all__ = ["Check", "ObserverConfig", "Safety", "Verdict"]


@dataclass(frozen=True)
class ObserverConfig:
    """Thresholds and tolerances of the observer. Thresholds of the direction checks scale with intensity.

    Attributes:
        nearest_length_m: the distance and speed checks average over the waypoints nearest a target's
            surface that stand for this length of the original path, metres (per length: the same
            stretch at any waypoint count; the paper's five waypoints at its spacing of about 4 cm).
        nearest_waypoints: and over this many of them at least (a coarse path's few nearest).
        distance_change_m: how much "closer"/"farther" must change that mean distance at intensity 1.
        distance_headroom_fraction: "closer" never asks for more than this fraction of the room left
            between the path and the safety margin (a path already 2 cm away cannot get 2 cm closer).
        cartesian_change_m: mean displacement along the direction word needed at intensity 1.
        cartesian_influence_m: a targeted Cartesian change is measured over the waypoints of the
            original path within this distance of the target's surface (at least the nearest ones).
        amount_tolerance_m: a waypoint has moved by ``amount`` when its displacement along the direction
            word is within ``max(amount_tolerance_m, amount_tolerance_fraction * amount)`` of it.
        amount_tolerance_fraction: see ``amount_tolerance_m``.
        cartesian_share: the share of the named part (by the original's arc length) that must move by
            the amount (or by the direction's threshold): a dip of a few waypoints is not a shift.
        cartesian_transition_m: a targeted Cartesian change fades out over this distance beyond
            ``cartesian_influence_m``; farther waypoints must stay (``local``).
        cartesian_local_tolerance_m: the displacement along the direction word a waypoint beyond the
            transition may keep, at least (a smooth band pulls its neighbours a little).
        cartesian_local_fraction: ... or this fraction of the amount (of the largest displacement near
            the target when no amount is given), when larger.
        speed_change_fraction: relative speed change needed at intensity 1 (0.15 = 15 % slower/faster).
        factor_tolerance_fraction: every affected waypoint's speed ratio must lie within this fraction
            of ``factor``.
        factor_transition_m: ... except within this much path of the zone's edges (an edge half way
            between a waypoint in the zone and its neighbour outside), where the speed ramps: per length,
            so a path sampled every 4 cm has every waypoint judged and one at 1,500 waypoints its
            millimetres of ramp not.
        speed_floor_mps: waypoints of the original slower than this are left out of speed ratios.
        speed_influence_m: how far from its target a speed change without ``within`` may reach (used to
            tell which waypoints belong to which speed constraint).
        within_transition_m: beyond ``within + within_transition_m`` of the target the speeds must be
            back to the original (room for a smooth transition).
        metric_tolerance_m: slack on ``min_distance``, ``max_distance`` and ``clearance``.
        above_clearance_m: default height above (below) the surface for above/below at intensity 1.
        margin_m: every waypoint and every point between waypoints at least this far from every object.
        segment_spacing_m: spacing of the points sampled between waypoints for the safety check.
        inherit_original_violations: where the original path is itself closer than ``margin_m`` to an
            object (it starts on the table, say), the result passes if it is no closer than the original.
        smoothness_ratio: the bending energy of the result may be at most this many times the original's
            plus ``smoothness_allowance_per_m``.
        smoothness_allowance_per_m: bending energy (1/m, the integral of squared curvature along the
            path) any reshaping may add: a Gaussian bump 10 cm high with a 10 cm standard deviation
            adds about 11, one 20 cm high with 5 cm about 115; a 2 cm one-waypoint spike at 1 cm
            spacing about 370.
        sharp_turn_rad: a reshaped path may turn by at most this angle at a waypoint (120 degrees: the
            tip of a spike turns more, a tent over an object less) ...
        sharp_turn_slack_rad: ... or by this much more than the original turned there, when larger.
        kink_tolerance_m: on a path denser than the course the smoothness checks measure, no waypoint's
            change may depart further from the midpoint of its neighbours' changes (``kinks``) ...
        kink_slope: ... than ``kink_tolerance_m`` plus this times half the spacing there: a corner of the
            change whose slope turns by up to this much passes at any spacing (per length), a spike not.
        position_tolerance_m: a speed-only command may move no waypoint farther than this (nor the
            first waypoint, nor the end an endpoint edit keeps).
        endpoint_change_m: how far a moved end must move along its direction word at intensity 1.
        endpoint_at_m: an end moved "at" an object is at most this far from its surface.
        endpoint_next_to_m: an end moved "next to" an object is at most this far from its surface.
        profile_fraction: the stretch of the path (by arc length) a speed profile is judged on: the
            last part for accelerate / decelerate, the first for start_slow.
        turn_transition_m: a turn_speed may blend its speeds back over this much arc beside its zone;
            beyond, speeds stay (a section or a climb changes at the edges of its part: the others'
            speeds stay; issue #21).
        section_end_fraction: a path passes an object ("after passing the bowl") when its closest
            approach lies farther than this fraction of the path's length from either end.
        delta_tolerance_mps: a climb's ``delta`` holds within ``max(delta_tolerance_mps,
            factor_tolerance_fraction * delta)``.
        trapezoid_ramp_fraction: a trapezoidal profile ramps over this fraction of the arc length at each
            end ...
        trapezoid_start_fraction: ... from (and back to) this fraction of the cruise speed.
        ramp_tolerance_mps: a trapezoid's ramps are monotone: no step against them larger than this.
        acceleration_residual_fraction: a constant acceleration's speeds lie on a straight line in time:
            the residual RMS of the fit at most this fraction of the mean speed.
        speed_tolerance_mps: a command without speed constraints may change no waypoint's speed by more
            than ``max(speed_tolerance_mps, speed_tolerance_fraction * v)``.
        speed_tolerance_fraction: see ``speed_tolerance_mps``.
        path_tolerance_m: an extended (stopped) path follows the original (up to the stop) when the
            original's course lies within this of the result's polyline and the result's course within
            this of the original followed by the extension (issue #21, agents/position_edit_checks.py).
        stop_tolerance_m: a stopped path's goal lies within this of where the original first comes
            within ``within`` of the target.
        bound_tolerance_m: a waypoint may lie this far beyond a bound's plane (rounding; the engine
            projects onto it).
        bound_change_m: a bound is met by the least change: every waypoint within this of the reference
            projected onto the bounds (the rest stay, those outside go onto the plane).
        not_over_slack_m: "not over X" moves no waypoint farther than the lateral shift that clears X's
            footprint plus ``max(not_over_slack_m, not_over_slack_fraction * shift)`` ...
        not_over_slack_fraction: see ``not_over_slack_m``.
        not_over_transition_m: ... and none farther than ``margin + max(5 cm, 1.5 shift)`` plus this
            from the footprint by more than ``position_tolerance_m`` (the blend of the detour).
        smooth_deviation_m: corner rounding keeps every waypoint within this of the original path.
        smooth_reach_m: corner rounding changes nothing farther than this along the arc from a corner ...
        smooth_local_tolerance_m: ... by more than this (a path straightened as a whole is not rounded).
        pattern_amplitude_tolerance: a pattern's half wave reaches the amplitude when its peak lies within
            this fraction of it.
        pattern_end_fraction: a pattern is blended in: over this fraction of the length at each end ...
        pattern_end_tolerance: ... its lateral offset stays within this fraction of the amplitude.
        fixed_start: the first waypoint must not move (the robot is there).
        extra_checks: further sanity checks, each a callable ``(original (N, 4), modified (N, 4)) ->
            [{"kind", "passed", "measure", "before", "after", "threshold", "rule", "detail"?}, ...]``
            (a robot's reachability and joint limits, say: ``gelato.reshape(..., robot="panda")``).
            They count like the other sanity checks: the agents' choice and the refinement react.
    """

    nearest_length_m: float = 0.2
    nearest_waypoints: int = 3
    distance_change_m: float = 0.02
    distance_headroom_fraction: float = 0.25
    cartesian_change_m: float = 0.02
    cartesian_influence_m: float = 0.15
    amount_tolerance_m: float = 0.01
    amount_tolerance_fraction: float = 0.1
    cartesian_share: float = 0.6
    cartesian_transition_m: float = 0.15
    cartesian_local_tolerance_m: float = 0.01
    cartesian_local_fraction: float = 0.2
    speed_change_fraction: float = 0.15
    factor_tolerance_fraction: float = 0.1
    factor_transition_m: float = 0.02
    speed_floor_mps: float = 1e-3
    speed_influence_m: float = 0.15
    within_transition_m: float = 0.05
    metric_tolerance_m: float = 0.005
    above_clearance_m: float = 0.02
    margin_m: float = 0.01
    segment_spacing_m: float = 0.005
    inherit_original_violations: bool = True
    smoothness_ratio: float = 3.0
    smoothness_allowance_per_m: float = 200.0
    sharp_turn_rad: float = 2.0 * math.pi / 3.0
    sharp_turn_slack_rad: float = 0.2
    kink_tolerance_m: float = 0.002
    kink_slope: float = 2.0
    position_tolerance_m: float = 0.005
    endpoint_change_m: float = 0.02
    endpoint_at_m: float = 0.04
    endpoint_next_to_m: float = 0.1
    profile_fraction: float = 1.0 / 3.0
    turn_transition_m: float = 0.03
    section_end_fraction: float = 0.05
    delta_tolerance_mps: float = 0.01
    trapezoid_ramp_fraction: float = 0.2
    trapezoid_start_fraction: float = 0.2
    ramp_tolerance_mps: float = 0.001
    acceleration_residual_fraction: float = 0.1
    speed_tolerance_mps: float = 0.005
    speed_tolerance_fraction: float = 0.05
    path_tolerance_m: float = 0.01
    stop_tolerance_m: float = 0.01
    bound_tolerance_m: float = 1e-6
    bound_change_m: float = 0.001
    not_over_slack_m: float = 0.01
    not_over_slack_fraction: float = 0.25
    not_over_transition_m: float = 0.02
    smooth_deviation_m: float = 0.1
    smooth_reach_m: float = 0.25
    smooth_local_tolerance_m: float = 0.005
    pattern_amplitude_tolerance: float = 0.25
    pattern_end_fraction: float = 0.02
    pattern_end_tolerance: float = 0.25
    fixed_start: bool = True
    extra_checks: tuple[Callable[[Any, Any], Sequence[Mapping[str, Any]]], ...] = ()

    def amount_tolerance(self, amount: float) -> float:
        """How far a displacement may be from a Cartesian ``amount`` and still count as it (m)."""
        return max(self.amount_tolerance_m, self.amount_tolerance_fraction * amount)

    def __post_init__(self) -> None:
        if isinstance(self.nearest_waypoints, bool) or int(self.nearest_waypoints) < 1:
            raise ValidationError(
                f"nearest_waypoints must be a whole number >= 1, got {self.nearest_waypoints!r}"
            )
        for f in fields(self):
            value = getattr(self, f.name)
            is_float = f.type in ("float", float)
            if is_float and (not isinstance(value, int | float) or not math.isfinite(value) or value < 0.0):
                raise ValidationError(f"ObserverConfig.{f.name} must be a finite number >= 0, got {value!r}")
        if self.segment_spacing_m <= 0.0:
            raise ValidationError("ObserverConfig.segment_spacing_m must be positive")
        if not isinstance(self.extra_checks, tuple) or not all(callable(c) for c in self.extra_checks):
            raise ValidationError("ObserverConfig.extra_checks must be a tuple of callables")


def _number(x: float) -> float | None:
    """JSON-safe float: infinities and NaN (no object in the scene, say) become null."""
    return float(x) if math.isfinite(x) else None


@dataclass(frozen=True)
class Check:
    """One measured condition and the numbers that decided it.

    Attributes:
        constraint: index of the constraint in the list given to the observer; None for the checks of
            safety and sanity that belong to no constraint.
        kind: what was checked, e.g. ``"distance"``, ``"min_distance"``, ``"factor"``, ``"smoothness"``.
        passed: the verdict.
        measure: the quantity in plain words.
        before: its value on the original trajectory.
        after: its value on the modified trajectory.
        threshold: the number ``after`` (or the change) is compared with.
        rule: how before, after and threshold decide, e.g. ``"before - after >= threshold"``.
        detail: anything else that explains the verdict (which waypoints, which object).
    """

    constraint: int | None
    kind: str
    passed: bool
    measure: str
    before: float
    after: float
    threshold: float
    rule: str
    detail: str = ""

    @property
    def violation(self) -> float:
        """How far the check is from passing, in the units of its rule (0 when it passes).

        Read off the rule: ``after >= threshold`` misses by ``threshold - after``, ``before - after >=
        threshold`` by ``threshold - (before - after)``, a ratio rule by the ratio's shortfall, an
        ``|after - threshold| <= tol`` rule by the excess over ``tol``. An unmeasurable ``after`` (NaN:
        nothing to measure, e.g. no waypoint over a footprint) counts as 1.
        """
        if self.passed:
            return 0.0
        b, a, t = self.before, self.after, self.threshold
        if not math.isfinite(a):
            return 1.0
        rule = self.rule
        if rule.startswith("|after - threshold| <= "):
            return max(abs(a - t) - float(rule.rsplit(" ", 1)[1]), 0.0)
        if rule.startswith("before - after >= "):
            return max(t - (b - a), 0.0)
        if rule.startswith("after - before >= "):
            return max(t - (a - b), 0.0)
        if rule.startswith("after / before"):
            ratio = a / b if b else a
            return max(ratio - (1.0 - t), 0.0) if "<=" in rule else max(1.0 + t - ratio, 0.0)
        if rule.startswith("after >= "):
            return max(t - a, 0.0)
        if rule.startswith("after <= "):
            return max(a - t, 0.0)
        return 1.0

    @classmethod
    def from_mapping(cls, raw: Mapping[str, Any], constraint: int | None = None) -> Check:
        """A check from the record an extra check returns (the keys of :meth:`to_dict`)."""
        return cls(
            constraint,
            str(raw["kind"]),
            bool(raw["passed"]),
            str(raw["measure"]),
            float(raw["before"]),
            float(raw["after"]),
            float(raw["threshold"]),
            str(raw["rule"]),
            str(raw.get("detail", "")),
        )

    def to_dict(self) -> dict[str, Any]:
        """The contract's check record (``shared/contracts.md``) plus ``kind``, ``rule`` and ``detail``."""
        out: dict[str, Any] = {} if self.constraint is None else {"constraint": self.constraint}
        out.update(
            passed=bool(self.passed),
            measure=self.measure,
            before=_number(self.before),
            after=_number(self.after),
            threshold=_number(self.threshold),
            kind=self.kind,
            rule=self.rule,
        )
        if self.detail:
            out["detail"] = self.detail
        return out


@dataclass(frozen=True)
class Safety:
    """Clearance of a trajectory from every object, waypoints and the segments between them.

    Attributes:
        min_clearance: smallest signed distance (m) of any waypoint or sampled segment point to any
            object; negative means inside; +inf without objects.
        penetrating_waypoints: waypoints inside some object.
        penetrating_segments: segments with a sampled point inside some object.
        nearest_object: name of the object of ``min_clearance`` ("" without objects).
        nearest_waypoint: index of the waypoint at (or starting the segment of) ``min_clearance``.
        margin: the required clearance (m).
        passed: the trajectory keeps the margin and penetrates nothing (or, with
            ``inherit_original_violations``, is no worse than the original where the original was not).
        original_min_clearance: the same measure on the original trajectory (NaN when not compared).
        detail: which object fails, in words.
    """

    min_clearance: float
    penetrating_waypoints: int
    penetrating_segments: int
    nearest_object: str
    nearest_waypoint: int
    margin: float
    passed: bool
    original_min_clearance: float = math.nan
    detail: str = ""

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "min_clearance": _number(self.min_clearance),
            "penetrating_waypoints": int(self.penetrating_waypoints),
            "penetrating_segments": int(self.penetrating_segments),
            "nearest_object": self.nearest_object,
            "nearest_waypoint": int(self.nearest_waypoint),
            "margin": float(self.margin),
            "passed": bool(self.passed),
        }
        if not math.isnan(self.original_min_clearance):
            out["original_min_clearance"] = _number(self.original_min_clearance)
        if self.detail:
            out["detail"] = self.detail
        return out


@dataclass(frozen=True)
class Verdict:
    """The observer's answer for one modified trajectory.

    Attributes:
        checks: the constraint checks, in constraint order (a constraint may have several: its
            direction and each of its metric fields).
        safety: clearance of the modified trajectory.
        sanity: smoothness, the fixed start, and "nothing changed that was not asked".
        success: every constraint check, the safety check and every sanity check passed (paper:
            for all c_k, S(xi_mod, c_k) = True).
    """

    checks: tuple[Check, ...]
    safety: Safety
    sanity: tuple[Check, ...]
    success: bool

    @classmethod
    def from_checks(cls, checks: tuple[Check, ...], safety: Safety, sanity: tuple[Check, ...]) -> Verdict:
        success = all(c.passed for c in checks) and safety.passed and all(c.passed for c in sanity)
        return cls(tuple(checks), safety, tuple(sanity), bool(success))

    @property
    def failed_constraints(self) -> tuple[int, ...]:
        """Indices of the constraints with at least one failing check, ascending."""
        return tuple(sorted({c.constraint for c in self.checks if not c.passed and c.constraint is not None}))

    @property
    def failed_sanity(self) -> tuple[str, ...]:
        """Kinds of the failing sanity checks, plus ``"safety"`` when the clearance check failed."""
        kinds = tuple(c.kind for c in self.sanity if not c.passed)
        return kinds if self.safety.passed else ("safety", *kinds)

    def constraint_passed(self, index: int) -> bool:
        """Whether every check of constraint ``index`` passed (True for a constraint with no checks)."""
        return all(c.passed for c in self.checks if c.constraint == index)

    def checks_for(self, index: int) -> tuple[Check, ...]:
        return tuple(c for c in self.checks if c.constraint == index)

    def failures(self) -> list[str]:
        """One sentence per failing check, for logs and the command line."""
        out = [
            f"constraint {c.constraint} ({c.kind}): {c.measure} {c.before:.4g} -> {c.after:.4g}, "
            f"needs {c.rule} with threshold {c.threshold:.4g}" + (f"; {c.detail}" if c.detail else "")
            for c in self.checks
            if not c.passed
        ]
        s = self.safety
        if not s.passed:
            out.append(
                f"safety: minimum clearance {s.min_clearance:.4g} m to {s.nearest_object!r} "
                f"(margin {s.margin:g} m), {s.penetrating_waypoints} waypoints inside"
                + (f"; {s.detail}" if s.detail else "")
            )
        out.extend(
            f"{c.kind}: {c.measure} {c.before:.4g} -> {c.after:.4g}, needs {c.rule} with threshold "
            f"{c.threshold:.4g}" + (f"; {c.detail}" if c.detail else "")
            for c in self.sanity
            if not c.passed
        )
        return out

    def to_dict(self) -> dict[str, Any]:
        """``checks``, ``safety``, ``sanity`` and ``success`` as in the contract's ``OUT.json``."""
        return {
            "checks": [c.to_dict() for c in self.checks],
            "safety": self.safety.to_dict(),
            "sanity": [c.to_dict() for c in self.sanity],
            "success": bool(self.success),
        }
