"""The observer's checks of the position edits (issue #21; ``docs/edits.md``, ``docs/observer.md``).

``extend``, ``stop``, ``smooth_corners``, ``pattern``, ``bound`` and ``not_over`` are ``"positions"`` in
:data:`~gelato.agents.CHECKS`. The engine's functions (:mod:`gelato.engine.position_edits`) say where on
the path and what the words ask — the cut, the extension's direction, the corners, the footprint, the
half-spaces — so the engine and the judge mean the same; the checks measure the result against that.

**The reference.** The shape edits (stop, extend, smooth_corners, pattern) change the path far from any
object, and stop and extend resample it: waypoint ``i`` of the result is not the original's ``i``. The
observer therefore compares every *other* check and the sanity checks (smoothness, sharp turns, kinks,
unchanged speeds, the fixed start) with the **reference** — the original after the shape edits the
words ask for (:class:`EditView`, the path the engine's iterations start from) — not with the original
itself; the shape edits' own checks compare with the original (the stage before their edit), each
through :meth:`EditView.isolated` (the result less the displacement the later shape edits made).

Checks (``tol`` and the other names are :class:`~gelato.agents.ObserverConfig`'s):

* **extend** — ``extend``: the result's goal within ``amount_tolerance(amount)`` (max(1 cm, 10 %)) of the
  original goal plus ``amount u``; ``extend_path``: the original's course within ``path_tolerance_m`` of
  the result's polyline, and the result's course within it of the original followed by the extension;
  ``extend_speed``: speeds on the extension within ``max(speed_tolerance_mps, factor_tolerance_fraction
  v)`` of the goal's (the mean speed where the goal is at rest, and the new goal at rest).
* **stop** — ``stop``: the result's goal within ``stop_tolerance_m`` of where the original first comes
  within ``within`` of the target; never that near: fails, the detail says the nearest approach;
  ``stop_path``: as ``extend_path``, with the original cut there (nothing of it beyond).
* **smooth_corners** — ``smooth_corners``: the sharpest turn of the result's course where the original
  turned by more than the angle (:func:`gelato.engine.where.turning`) at most the angle (no such turn:
  passes, nothing to round); ``smooth_deviation``: every waypoint within ``smooth_deviation_m`` of the
  original path; ``smooth_local``: farther than ``smooth_reach_m`` of arc from every such turn, within
  ``smooth_local_tolerance_m`` of it (a path straightened as a whole fails here); the goal kept.
* **pattern** — the lateral offset ``o`` from the original along the horizontal across the motion, less
  its mean over one period (another constraint's smooth change is not the pattern): ``pattern``: its
  half waves (runs between the sign changes, with a hysteresis of half the amplitude) whose peak is
  within ``pattern_amplitude_tolerance`` of the amplitude, at least as many as the asked pattern has;
  ``pattern_sign_changes``: the sign changes, within one of the asked pattern's (``2 periods - 1``,
  less the half waves the 10 % blends at the ends keep low); ``pattern_ends``: the offset over the
  first and last ``pattern_end_fraction`` of the length at most ``pattern_end_tolerance`` of the
  amplitude (blended in).
* **bound** — ``bound`` (``bound_min`` / ``bound_max`` for a slab): the largest excess of any waypoint
  beyond the plane at most ``bound_tolerance_m`` (segments are then inside too: a half-space is convex);
  ``bound_change``: the least change — every waypoint within ``bound_change_m`` of the reference
  projected onto the command's bounds (a path moved down a metre to stay under 96 cm fails here).
* **not_over** — ``not_over``: the smallest horizontal distance of any waypoint or segment sample from
  the target's footprint (:class:`~gelato.engine.position_edits.Footprint`; over it: negative) at least
  ``margin_m`` — passing *under* it is over its footprint too; ``not_over_change``: no waypoint moved
  more than the lateral shift the reference needs (the smaller side) plus ``max(not_over_slack_m,
  not_over_slack_fraction x it)``; ``not_over_local``: farther than ``margin + max(5 cm, 1.5 x the
  shift) + not_over_transition_m`` from the footprint, within ``position_tolerance_m`` of the reference.

The least-change and follow checks (``*_path``, ``bound_change``, ``not_over_change`` / ``_local``,
``smooth_deviation`` / ``_local``) are judged only when the command's other position constraints cannot
explain a change (as ``local`` of a Cartesian shift): their detail then says "not judged". A shape edit
at intensity 0 (a hold) asks nothing.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gelato.agents.verdict import Check
from gelato.engine import position_edits as pe
from gelato.engine import where
from gelato.trajectory.spacing import course_points, measured_course

__all__ = [
    "EditView",
    "check_bound",
    "check_extend",
    "check_not_over",
    "check_pattern",
    "check_smooth_corners",
    "check_stop",
    "edit_view",
    "moves_goal",
    "not_over_need",
]

Array = NDArray[np.float64]


# -- the reference --------------------------------------------------------------------------------
@dataclass(frozen=True)
class EditView:
    """What the shape edits of a command ask of one original path.

    Attributes:
        source: ``(N, 4)`` the original as given.
        stages: ``(index, record, path after it)`` for each shape edit, in the order they apply.
        reference: ``(N, 4)`` the original after all of them (``source`` when there are none).
    """

    source: Array
    stages: tuple[tuple[int, Any, Array], ...]
    reference: Array
    memo: dict[Any, Any] = field(
        default_factory=dict, compare=False, repr=False
    )  #: what depends on them only

    def _position(self, index: int) -> int:
        return next(k for k, (i, _, _) in enumerate(self.stages) if i == index)

    def before(self, index: int) -> Array:
        """``(N, 4)`` the path the shape edit of constraint ``index`` applies to."""
        k = self._position(index)
        return self.source if k == 0 else self.stages[k - 1][2]

    def after(self, index: int) -> Array:
        """``(N, 4)`` the path right after the shape edit of constraint ``index``."""
        return self.stages[self._position(index)][2]

    def isolated(self, index: int, modified: Array) -> Array:
        """``modified`` less the displacement the shape edits after ``index``'s made (``reference -
        after(index)``, waypoint by waypoint: none of them resamples, :data:`SHAPE_ORDER`); as it is when
        one does."""
        k = self._position(index)
        later = [r.type for _, r, _ in self.stages[k + 1 :]]
        if not later or any(t in pe.RESAMPLING_TYPES for t in later):
            return modified
        return modified - (self.reference - self.after(index))


def edit_view(original: ArrayLike, records: Sequence[Any], scene: Any, config: Any) -> EditView:
    """The :class:`EditView` of ``records``' shape edits on ``original (N, 4)``."""
    w = np.asarray(original, dtype=np.float64)
    stages = tuple(pe.shape_stages(w, records, scene, pe.EditDefaults.of(config)))
    return EditView(w, stages, stages[-1][2] if stages else w)


def sanity_reference(reference: Array, records: Sequence[Any], scene: Any, config: Any) -> Array:
    """What the ``kinks`` sanity check measures the change from: the reference with the command's bounds
    projected, as the engine projects them. A bound asks for exactly that clip (the waypoints outside
    onto the plane, the rest stay: the least change), so the jitter of a recording flattened on the plane
    is asked for, not a kink. The turns and the bending of the clip are still judged against the
    reference (a clip that folds a corner into a reversal is refused; ``bound_sharp_clip`` proves it), and
    a not_over's detour is not asked for in shape at all."""
    spaces = [
        h for r in records if getattr(r, "type", None) == "bound" for h in pe.bound_halfspaces(r, scene.axes)
    ]
    if not spaces:
        return reference
    from gelato.agents.whole_path import moves_start

    movable = np.ones(len(reference), dtype=bool)
    movable[0] = not (bool(config.fixed_start) and not moves_start(records))
    out = np.array(reference, dtype=np.float64)
    out[:, :3] = pe.project_halfspaces(out[:, :3], spaces, movable)
    return out


def _view(obs: Any) -> EditView:
    view = getattr(obs, "edits", None)
    return view if view is not None else edit_view(obs.original, obs.constraints, obs.scene, obs.config)


def moves_goal(constraints: Any) -> bool:
    """Whether a constraint places the goal itself (stop, extend): the certified stage may move it."""
    return any(getattr(c, "type", None) in pe.RESAMPLING_TYPES for c in constraints)


def _others(c: Any, obs: Any, allowed: Sequence[str] = ()) -> bool:
    """Whether another constraint of the command changes positions (types in ``allowed`` aside)."""
    from gelato.agents.checks import CHECKS  # the table imports this module

    return any(
        o is not c and CHECKS[o.type].changes == "positions" and o.type not in allowed
        for o in obs.constraints
    )


def _speeds_change(c: Any, obs: Any) -> bool:
    from gelato.agents.checks import CHECKS

    return any(o is not c and CHECKS[o.type].changes == "speeds" for o in obs.constraints)


def _start_held(obs: Any) -> bool:
    from gelato.agents.whole_path import moves_start

    return bool(obs.config.fixed_start) and not moves_start(obs.constraints)


def _not_judged(index: int, kind: str, measure: str, threshold: float, why: str) -> Check:
    return Check(index, kind, True, measure, 0.0, 0.0, threshold, "after <= threshold", f"not judged: {why}")


def _follows(index: int, kind: str, asked: Array, result: Array, tol: float, what: str) -> Check:
    """Two-sided: the asked path's course within ``tol`` of the result's polyline and the result's course
    within ``tol`` of the asked polyline (``asked (K, 3)``, ``result (N, 3)``)."""
    from gelato.agents.checks import distance_to_polyline

    k = course_points(result)
    there = distance_to_polyline(measured_course(asked), result)
    back = distance_to_polyline(measured_course(result, k), asked)
    gap = float(max(there.max(), back.max()))
    side = "the asked path strays from the result" if there.max() >= back.max() else "the result strays"
    return Check(
        index,
        kind,
        gap <= tol + 1e-12,
        f"largest distance between the result and {what} (m)",
        0.0,
        gap,
        tol,
        "after <= threshold",
        side,
    )


def _follows_unless_moved(
    c: Any, index: int, obs: Any, kind: str, asked: Array, result: Array, what: str
) -> Check:
    """:func:`_follows` with ``path_tolerance_m``, not judged when another constraint moves the path too."""
    tol = obs.config.path_tolerance_m
    if _others(c, obs, pe.SHAPE_ORDER):
        why = "another constraint moves the path too"
        return _not_judged(index, kind, f"largest distance from {what} (m)", tol, why)
    return _follows(index, kind, asked, result, tol, what)


def _largest(
    index: int, kind: str, measure: str, values: Array, limit: float, detail: Callable[[int], str]
) -> Check:
    """At most ``limit``: the largest of ``values``, at waypoint ``j`` (``detail(j)`` says where)."""
    j = int(np.argmax(values))
    return Check(
        index,
        kind,
        float(values[j]) <= limit + 1e-12,
        measure,
        0.0,
        float(values[j]),
        limit,
        "after <= threshold",
        detail(j),
    )


# -- extend -------------------------------------------------------------------------------------------
def check_extend(c: Any, index: int, obs: Any) -> list[Check]:
    """After the goal, on by ``amount`` along the direction (see the module)."""
    cfg = obs.config
    if float(c.intensity) <= 0.0:
        return [_not_judged(index, "extend", "displacement of the goal (m)", 0.0, "intensity 0 asks nothing")]
    view = _view(obs)
    before = view.before(index)
    result = view.isolated(index, obs.modified)
    amount = pe.extend_amount(c, pe.EditDefaults.of(cfg))
    u = pe.extend_direction(c, before[:, :3], obs.scene.axes)
    way = f"{c.direction!r}" if c.direction else "the direction of motion at the goal"
    tol = cfg.amount_tolerance(amount)
    measure = f"distance of the goal from the original goal plus {amount:g} m along {way} (m)"
    if u is None:
        nan = float("nan")
        return [
            Check(
                index,
                "extend",
                False,
                measure,
                nan,
                nan,
                tol,
                "after <= threshold",
                "the path has no length: no direction of motion at the goal",
            )
        ]
    asked = before[-1, :3] + amount * u
    gap = float(np.linalg.norm(result[-1, :3] - asked))
    along = float((result[-1, :3] - before[-1, :3]) @ u)
    checks = [
        Check(
            index,
            "extend",
            gap <= tol + 1e-12,
            measure,
            amount,
            gap,
            tol,
            "after <= threshold",
            f"the goal moved {along:.3g} m along it",
        )
    ]
    line = np.vstack([before[:, :3], asked])
    words = "the original followed by the extension"
    checks.append(_follows_unless_moved(c, index, obs, "extend_path", line, result[:, :3], words))
    checks.append(_extension_speed(c, index, obs, before, result, amount))
    return checks


def _extension_speed(c: Any, index: int, obs: Any, before: Array, result: Array, amount: float) -> Check:
    cfg = obs.config
    target, rest = pe.extension_speed(before[:, 3])
    tol = max(cfg.speed_tolerance_mps, cfg.factor_tolerance_fraction * target)
    measure = f"speed farthest from {target:.3g} m/s on the extension (m/s)"
    if _speeds_change(c, obs):
        return _not_judged(index, "extend_speed", measure, tol, "another constraint changes speeds")
    s = where.arc_length(result[:, :3])
    from_end = s[-1] - s
    on = from_end < amount - max(1e-3, 0.05 * amount)
    if rest:
        on[-1] = False
    v = result[:, 3]
    detail = f"{int(on.sum())} waypoints on the extension"
    after, passed = target, True
    if on.any():
        idx = np.flatnonzero(on)
        worst = int(idx[np.argmax(np.abs(v[idx] - target))])
        after, passed = float(v[worst]), bool(abs(v[worst] - target) <= tol + 1e-12)
        detail += f"; worst waypoint {worst}"
    if (
        rest and passed and v[-1] > cfg.speed_tolerance_mps
    ):  # the robot was to stop at its goal: it still does
        return Check(
            index,
            "extend_speed",
            False,
            "speed at the new goal, where the original stops (m/s)",
            0.0,
            float(v[-1]),
            0.0,
            f"|after - threshold| <= {cfg.speed_tolerance_mps:g}",
            detail,
        )
    return Check(
        index,
        "extend_speed",
        passed,
        measure,
        target,
        after,
        target,
        f"|after - threshold| <= {tol:.3g}",
        detail,
    )


# -- stop ---------------------------------------------------------------------------------------------
def check_stop(c: Any, index: int, obs: Any) -> list[Check]:
    """Stop where the path first comes within ``within`` of the target (see the module)."""
    cfg = obs.config
    tol = cfg.stop_tolerance_m
    if float(c.intensity) <= 0.0:
        return [
            _not_judged(
                index, "stop", "distance of the goal from the stop (m)", tol, "intensity 0 asks nothing"
            )
        ]
    view = _view(obs)
    before = view.before(index)
    result = view.isolated(index, obs.modified)
    within = pe.stop_within(c, pe.EditDefaults.of(cfg), before, obs.scene)
    default = pe.EditDefaults.of(cfg).stop_within_m
    approach = c.within is None and within > default
    where_ = (
        f"its closest approach to {c.target!r} (it never comes within {default:g} m: where it first comes "
        f"within {within:.3g} m)"
        if approach
        else f"where the path first comes within {within:g} m of {c.target!r}"
    )
    measure = f"distance of the goal from {where_} (m)"
    cut = pe.stop_cut(before, obs.scene, c.target, within)
    if cut is None:
        d = obs.scene.signed_distances(before[:, :3])[:, obs.scene.index(c.target)]
        i = int(np.argmin(d))
        if approach:
            why = f"the path is nearest to {c.target!r} at its start ({float(d[0]):.3g} m)"
        elif d[0] <= within:
            why = f"the path starts within {within:g} m of {c.target!r} and never leaves"
        else:
            why = f"the path comes no nearer than {float(d[i]):.3g} m to {c.target!r} (waypoint {i})"
        nan = float("nan")
        return [Check(index, "stop", False, measure, nan, nan, tol, "after <= threshold", why)]
    k, t, point = cut
    gap = float(np.linalg.norm(result[-1, :3] - point))
    checks = [
        Check(
            index,
            "stop",
            gap <= tol + 1e-12,
            measure,
            float(np.linalg.norm(before[-1, :3] - point)),
            gap,
            tol,
            "after <= threshold",
            f"the cut lies {t:.2f} of the way from waypoint {k - 1} to {k}",
        )
    ]
    line = np.vstack([before[:k, :3], point])
    words = "the original up to the stop"
    checks.append(_follows_unless_moved(c, index, obs, "stop_path", line, result[:, :3], words))
    return checks


# -- smooth corners -----------------------------------------------------------------------------------
def check_smooth_corners(c: Any, index: int, obs: Any) -> list[Check]:
    """No turn of the course over the angle where the original had one, the path kept (see the module)."""
    from gelato.agents.checks import distance_to_polyline

    cfg = obs.config
    angle = pe.smooth_angle(c)
    measure = f"sharpest turn of the course where the original turned by more than {angle:g} deg (deg)"
    if float(c.intensity) <= 0.0:
        return [_not_judged(index, "smooth_corners", measure, angle, "intensity 0 asks nothing")]
    view = _view(obs)
    before = view.before(index)
    result = view.isolated(index, obs.modified)
    p0, p1 = before[:, :3], result[:, :3]
    key = ("smooth_corners", index)
    if key not in view.memo:  # what depends on the original only: once per observer
        t0 = where.course_turns(p0)
        view.memo[key] = (
            t0,
            where.near_arc(p0, t0 > np.radians(angle), where.TURN_REACH_M),
            pe.course_arc(p0),
        )
    turns0, zone, s = view.memo[key]
    sharp = turns0 > np.radians(angle)
    if not sharp.any():
        top = float(np.degrees(turns0.max())) if len(turns0) else 0.0
        checks = [
            Check(
                index,
                "smooth_corners",
                True,
                measure,
                top,
                top,
                angle,
                "after <= threshold",
                f"no turn over {angle:g} deg (the sharpest: {top:.3g} deg): nothing to round",
            )
        ]
    else:
        turns1 = where.course_turns(p1)
        idx = np.flatnonzero(zone)
        i = int(idx[np.argmax(turns1[idx])])
        after = float(np.degrees(turns1[i]))
        checks = [
            Check(
                index,
                "smooth_corners",
                after <= angle + 1e-9,
                measure,
                float(np.degrees(turns0[idx].max())),
                after,
                angle,
                "after <= threshold",
                f"waypoint {i}; {len(idx)} waypoints near the corners",
            )
        ]
    # a waypoint's distance from the original path is at most its displacement: measured exactly only
    # where that bound could matter (moved at all)
    deviation = "largest distance of a waypoint from the original path (m)"
    local = f"largest distance from the original path farther than {cfg.smooth_reach_m:g} m from a corner (m)"
    if _others(c, obs, ("stop", "extend", "pattern")):
        why = "another constraint moves the path too"
        checks.append(_not_judged(index, "smooth_deviation", deviation, cfg.smooth_deviation_m, why))
        checks.append(_not_judged(index, "smooth_local", local, cfg.smooth_local_tolerance_m, why))
        return checks
    gap = np.linalg.norm(p1 - p0, axis=1)
    moved = np.flatnonzero(gap > 1e-9)
    if len(moved):
        gap[moved] = distance_to_polyline(p1[moved], p0)
    checks.append(
        _largest(index, "smooth_deviation", deviation, gap, cfg.smooth_deviation_m, lambda j: f"waypoint {j}")
    )
    # s: along the course, so that a recording's jitter does not stretch the reach
    far = np.ones(len(s), dtype=bool)
    if sharp.any():
        far = np.min(np.abs(s[:, None] - s[sharp][None, :]), axis=1) > cfg.smooth_reach_m
    far[-1] = True  # the goal is kept, however near a corner
    g = np.where(far, gap, 0.0)
    g[-1] = float(np.linalg.norm(p1[-1] - p0[-1]))
    said = f"{int(far.sum())} waypoints far from the corners (and the goal); worst waypoint"
    checks.append(
        _largest(index, "smooth_local", local, g, cfg.smooth_local_tolerance_m, lambda m: f"{said} {m}")
    )
    return checks


# -- pattern ------------------------------------------------------------------------------------------
def _moving_mean(values: Array, s: Array, width: float) -> Array:
    """``(N,)`` the mean of ``values`` over ``width`` of arc centred on each waypoint (clipped at the
    ends), on a uniform resampling so that the sampling does not weigh it."""
    length = float(s[-1])
    if length <= 0.0 or width <= 0.0:
        return np.zeros_like(values)
    m = max(400, 4 * len(s))
    grid = np.linspace(0.0, length, m)
    g = np.interp(grid, s, values)
    csum = np.concatenate([[0.0], np.cumsum(g)])
    half = max(1, round(0.5 * width / (length / (m - 1))))
    lo = np.clip(np.arange(m) - half, 0, m)
    hi = np.clip(np.arange(m) + half + 1, 0, m)
    mean = (csum[hi] - csum[lo]) / (hi - lo)
    return np.interp(s, grid, mean)


def _half_waves(o: Array, amplitude: float, tol: float) -> tuple[int, int]:
    """``(sign changes, good half waves)`` of an offset: the sign with a hysteresis of half the amplitude;
    a half wave is good when its peak is within ``tol`` (a fraction) of the amplitude."""
    level = 0.5 * amplitude
    state, peak, changes, good = 0, 0.0, 0, 0
    for x in o:
        now = 1 if x >= level else -1 if x <= -level else 0
        if now and now != state:
            if state:
                changes += 1
                good += abs(peak - amplitude) <= tol * amplitude
            state, peak = now, 0.0
        if state:
            peak = max(peak, state * x)
    if state:
        good += abs(peak - amplitude) <= tol * amplitude
    return changes, int(good)


def check_pattern(c: Any, index: int, obs: Any) -> list[Check]:
    """A zigzag / sine across the motion, its amplitude, its sign changes, its blended ends (see the
    module)."""
    cfg = obs.config
    d = pe.EditDefaults.of(cfg)
    a = pe.pattern_amplitude(c, d)
    said = f"{a:g} m" + (" (the default: 0.02 m x intensity; none was given)" if c.amplitude is None else "")
    band = f"{cfg.pattern_amplitude_tolerance:.0%}"
    measure = f"half waves of the lateral offset reaching the amplitude {said} +-{band}"
    if float(c.intensity) <= 0.0 and c.amplitude is None:
        return [_not_judged(index, "pattern", measure, 0.0, "intensity 0 asks nothing")]
    view = _view(obs)
    before = view.before(index)
    result = view.isolated(index, obs.modified)
    ideal, across = pe.pattern_offsets(before[:, :3], c, obs.scene.axes, d)
    s = where.arc_length(before[:, :3])
    length = float(s[-1])
    periods = pe.pattern_periods(c, before[:, :3], d)
    o = np.einsum("ij,ij->i", result[:, :3] - before[:, :3], across)
    width = length / periods if periods > 0 else 0.0
    detrended = o - _moving_mean(o, s, width)
    tol = cfg.pattern_amplitude_tolerance
    changes, good = _half_waves(detrended, a, tol)
    want_changes, want_good = _half_waves(ideal - _moving_mean(ideal, s, width), a, tol)
    checks = [
        Check(
            index,
            "pattern",
            good >= want_good,
            measure,
            0.0,
            float(good),
            float(want_good),
            "after >= threshold",
            f"{periods:.3g} periods over {length:.3g} m; {c.kind}",
        ),
        Check(
            index,
            "pattern_sign_changes",
            abs(changes - want_changes) <= 1,
            "sign changes of the lateral offset (hysteresis of half the amplitude)",
            0.0,
            float(changes),
            float(want_changes),
            "|after - threshold| <= 1",
            f"{2 * periods - 1:.3g} for {periods:.3g} periods "
            "less the half waves the blends at the ends keep low",
        ),
    ]
    checks += _pattern_amplitude(index, o, detrended, s, a, periods, tol, _moves_too(obs, index), d)
    ends = (s <= cfg.pattern_end_fraction * length) | (s >= (1.0 - cfg.pattern_end_fraction) * length)
    top = float(np.abs(o[ends]).max()) if ends.any() else 0.0
    allowed = cfg.pattern_end_tolerance * a
    checks.append(
        Check(
            index,
            "pattern_ends",
            top <= allowed + 1e-12,
            f"largest lateral offset over the first and last {cfg.pattern_end_fraction:.0%} of the path (m)",
            0.0,
            top,
            allowed,
            "after <= threshold",
            "blended in over 10 % of the length at each end",
        )
    )
    return checks


#: the types that change speeds only: beside a pattern they leave its offset as it is
_SPEED_TYPES = frozenset({"speed", "section", "turn_speed", "climb", "profile"})


def _moves_too(obs: Any, index: int) -> bool:
    """Whether another constraint of the command moves positions (a pattern's offset then carries it)."""
    return any(k != index and r.type not in _SPEED_TYPES for k, r in enumerate(obs.constraints))


def _range_max(values: Array, starts: NDArray[np.int64], ends: NDArray[np.int64]) -> Array:
    """``max(values[a:b])`` for each pair of ``starts`` and ``ends`` (``b > a``), by a sparse table: the
    maxima over runs of ``2^k`` built once, each range the larger of two overlapping runs."""
    table = [values]
    while (1 << len(table)) <= len(values):
        prev, width = table[-1], 1 << (len(table) - 1)
        table.append(np.maximum(prev[:-width], prev[width:]))
    size = ends - starts
    level = np.floor(np.log2(size)).astype(np.int64)
    out = np.empty(len(starts))
    for k in np.unique(level):
        sel = level == k
        row = table[int(k)]
        out[sel] = np.maximum(row[starts[sel]], row[ends[sel] - (1 << int(k))])
    return out


def _pattern_amplitude(
    index: int,
    o: Array,
    detrended: Array,
    s: Array,
    a: float,
    periods: float,
    tol: float,
    others: bool,
    d: Any,
) -> list[Check]:
    """The amplitude as docs/edits.md states it: the peak of ``|offset|`` in every window of half a period
    (plus two spacings) between the blends at the ends at least ``(1 - tol) a``, and no offset beyond
    ``(1 + tol) a`` — counting good half waves passed a zigzag flattened over one stretch and doubled over
    another. ``o`` the lateral offset, ``detrended`` less its mean over a period (judged instead when
    another constraint moves the path too)."""
    e = detrended if others else o
    length = float(s[-1])
    n = len(s)
    step = length / max(n - 1, 1)
    h = length / (2.0 * periods) + 2.0 * step if periods > 0 else length
    lo, hi = d.pattern_blend_fraction * length, (1.0 - d.pattern_blend_fraction) * length
    starts = np.flatnonzero((s >= lo) & (s + h <= hi))
    out = []
    if len(starts):
        ends = np.searchsorted(s, s[starts] + h, side="right")
        peaks = _range_max(np.abs(e), starts, ends)
        w = int(np.argmin(peaks))
        out.append(
            Check(
                index, "pattern_every_half", bool(peaks[w] >= (1.0 - tol) * a - 1e-12),
                f"smallest peak of the lateral offset over a window of half a period ({h:.3g} m) (m)",
                0.0, float(peaks[w]), (1.0 - tol) * a, "after >= threshold",
                f"window from {s[starts[w]]:.3g} m of the path",
            )
        )  # fmt: skip
    j = int(np.argmax(np.abs(e)))
    out.append(
        Check(
            index, "pattern_peak", bool(abs(e[j]) <= (1.0 + tol) * a + 1e-12),
            "largest lateral offset (m)", 0.0, float(abs(e[j])), (1.0 + tol) * a, "after <= threshold",
            f"waypoint {j}",
        )
    )  # fmt: skip
    return out


# -- bound ----------------------------------------------------------------------------------------------
def _bound_spaces(obs: Any) -> list[pe.HalfSpace]:
    return [h for o in obs.constraints if o.type == "bound" for h in pe.bound_halfspaces(o, obs.scene.axes)]


def check_bound(c: Any, index: int, obs: Any) -> list[Check]:
    """Inside the half-space(s), by the least change (see the module)."""
    cfg = obs.config
    spaces = pe.bound_halfspaces(c, obs.scene.axes)
    p0, p1 = obs.original[:, :3], obs.modified[:, :3]
    checks = []
    for k, h in enumerate(spaces):
        kind = "bound" if len(spaces) == 1 else ("bound_min", "bound_max")[k]  # a slab: min, then max
        e1 = h.excess(p1)
        i = int(np.argmax(e1))
        checks.append(
            Check(
                index,
                kind,
                float(e1[i]) <= cfg.bound_tolerance_m,
                f"largest excess of a waypoint beyond {h.words} (m; segments are inside when waypoints are)",
                float(h.excess(p0).max()),
                float(e1[i]),
                cfg.bound_tolerance_m,
                "after <= threshold",
                f"waypoint {i}" + (" (the fixed start)" if i == 0 and e1[0] > cfg.bound_tolerance_m else ""),
            )
        )
    measure = "largest distance of a waypoint from the original projected onto the bounds (m)"
    if _others(c, obs, ("bound",)):
        checks.append(
            _not_judged(
                index, "bound_change", measure, cfg.bound_change_m, "another constraint moves the path too"
            )
        )
        return checks
    movable = np.ones(len(p0), dtype=bool)
    movable[0] = not _start_held(obs)  # a start the bound cannot move is the fixed start's (a conflict)
    projected = pe.project_halfspaces(p0, _bound_spaces(obs), movable)
    gap = np.linalg.norm(p1 - projected, axis=1)
    why = "the least change projects only the waypoints outside, onto the plane"
    checks.append(
        _largest(index, "bound_change", measure, gap, cfg.bound_change_m, lambda j: f"waypoint {j}; {why}")
    )
    return checks


# -- not over -------------------------------------------------------------------------------------------
def not_over_need(positions: Array, fp: pe.Footprint, widen: float, spacing: float) -> float:
    """The lateral shift (m) the path ``positions (N, 3)`` needs to clear the footprint widened by
    ``widen``: for each stretch over it the smaller side's largest shift; the largest over the
    stretches (0 when it is clear; inf over an infinite floor)."""
    if fp.everywhere:
        return float("inf")
    bad = pe.over_footprint(positions, fp, widen, spacing)
    need = 0.0
    for run in pe._index_runs(bad):
        _, plus, minus = pe.lateral_need(positions, run, fp, widen, spacing)
        need = max(need, min(float(plus.max()), float(minus.max())))
    return need


def not_over_scope(c: Any, obs: Any) -> tuple[float, float, NDArray[np.bool_], float]:
    """``(need, allowed, far, reach)`` of the least-change checks of ``not_over``: the lateral shift the
    reference needs (the largest over the command's not_over), the largest displacement allowed, the
    waypoints farther than ``reach`` from every footprint (they stay), and ``reach``. A property of the
    reference: computed once per observer."""
    memo = _view(obs).memo
    if "not_over_scope" not in memo:
        memo["not_over_scope"] = _not_over_scope(obs)
    out: tuple[float, float, NDArray[np.bool_], float] = memo["not_over_scope"]
    return out


def _footprint_of(obs: Any, target: str) -> pe.Footprint:
    memo = _view(obs).memo
    key = ("footprint", target)
    if key not in memo:
        memo[key] = pe.footprint(obs.scene.object(target).primitive, obs.scene.axes.up)
    out: pe.Footprint = memo[key]
    return out


def _not_over_scope(obs: Any) -> tuple[float, float, NDArray[np.bool_], float]:
    cfg = obs.config
    p0 = obs.original[:, :3]
    prints = [_footprint_of(obs, o.target) for o in obs.constraints if o.type == "not_over"]
    need = max(not_over_need(p0, fp, cfg.margin_m, cfg.segment_spacing_m) for fp in prints)
    allowed = need + max(cfg.not_over_slack_m, cfg.not_over_slack_fraction * need)
    reach = cfg.margin_m + max(0.05, 1.5 * need) + cfg.not_over_transition_m
    far = np.ones(len(p0), dtype=bool)
    for fp in prints:
        far &= fp.gap(p0, reach) > reach
    far[0] = False  # the fixed start is the sanity checks'
    return need, allowed, far, reach


def check_not_over(c: Any, index: int, obs: Any) -> list[Check]:
    """Nothing over the widened footprint, by the least lateral change (see the module)."""
    cfg = obs.config
    fp = _footprint_of(obs, c.target)
    p0, p1 = obs.original[:, :3], obs.modified[:, :3]
    margin = cfg.margin_m
    samples, _, _ = pe._segment_samples(p1, cfg.segment_spacing_m)
    points = np.vstack([p1, samples])
    g1 = fp.gap(points, margin)
    i = int(np.argmin(g1))
    where_ = f"waypoint {i}" if i < len(p1) else "a segment sample"
    over = int((g1[: len(p1)] < margin).sum())
    g0 = fp.gap(p0, margin)
    checks = [
        Check(
            index,
            "not_over",
            float(g1[i]) >= margin - 1e-12,
            f"smallest horizontal distance of the path from the footprint of {c.target!r} (m; over it: < 0)",
            float(g0.min()),
            float(g1[i]),
            margin,
            "after >= threshold",
            f"{over} waypoints over it (widened by the margin); nearest at {where_}"
            + (" (the fixed start)" if i == 0 and g1[0] < margin else ""),
        )
    ]
    change = "largest displacement of a waypoint (m)"
    if _others(c, obs, ("not_over",)):
        checks.append(
            _not_judged(index, "not_over_change", change, 0.0, "another constraint moves the path too")
        )
        return checks
    need, allowed, far, reach = not_over_scope(c, obs)
    moved = np.linalg.norm(p1 - p0, axis=1)
    why = f"the least lateral shift that clears the footprint is {need:.3g} m; worst waypoint"
    checks.append(_largest(index, "not_over_change", change, moved, allowed, lambda j: f"{why} {j}"))
    local = f"largest displacement of a waypoint farther than {reach:.3g} m from the footprint (m)"
    g = np.where(far, moved, 0.0)
    said = f"{int(far.sum())} waypoints that far; worst waypoint"
    checks.append(
        _largest(index, "not_over_local", local, g, cfg.position_tolerance_m, lambda m: f"{said} {m}")
    )
    return checks


#: constraint type -> its check (registered in :data:`gelato.agents.checks.CHECKS` as "positions").
POSITION_CHECKS = {
    "extend": check_extend,
    "stop": check_stop,
    "smooth_corners": check_smooth_corners,
    "pattern": check_pattern,
    "bound": check_bound,
    "not_over": check_not_over,
}


# -- the coarse stage ---------------------------------------------------------------------------------
def lift_edited(ctx: Any, coarse: Any, result: Any, u_fine: Array, u_coarse: Array, lift: Any = None) -> Any:
    """A coarse result lifted to the full path (:func:`gelato.agents.coarse.lift`) with the position edits
    exact at full resolution: the change is taken from the coarse *base* — the coarse copy after the shape
    edits and the projections — and added to the full path's base (so a stop, an extension, a pattern, a
    rounded corner, a clipped stretch, a detour are the full path's own, not an interpolation of the
    copy's), and the projections (bound, not_over) are enforced again on the lifted path, as the engine
    enforces them. Without position edits: :func:`~gelato.agents.coarse.lift`."""
    from gelato.agents.coarse import arc_parameter
    from gelato.agents.coarse import lift as coarse_lift
    from gelato.trajectory import Trajectory

    lift = lift or coarse_lift  # the orchestrator's (a test may replace it)

    records = ctx.constraints
    if not any(getattr(r, "type", None) in pe.POSITION_EDIT_TYPES for r in records):
        return lift(ctx.trajectory, coarse, result, u_fine, u_coarse)
    memo = ctx.judge.edits.memo
    if "lift_base" not in memo:  # the full reference after the projections: what the engine would start
        memo["lift_base"] = _enforce(ctx, ctx.judge.original)
    fine_base = memo["lift_base"]
    coarse_base = _enforce(ctx, edit_view(coarse.waypoints, records, ctx.scene, ctx.observer).reference)
    path = lift(Trajectory(fine_base), Trajectory(coarse_base), result, arc_parameter(fine_base),
                arc_parameter(coarse_base))  # fmt: skip
    return Trajectory(_enforce(ctx, path.waypoints))


def _enforce(ctx: Any, waypoints: Array) -> Array:
    """``waypoints`` with the command's projections enforced (the engine's, after its safety repair)."""
    from gelato.engine import build_fields
    from gelato.engine import safety as engine_safety

    records = [r for r in ctx.constraints if r.type in pe.PROJECTION_TYPES]
    if not records:
        return waypoints
    cfg = ctx.engine
    fields = build_fields(ctx.scene, records, cfg)
    w = np.array(waypoints, dtype=np.float64)
    fixed = np.zeros(len(w), dtype=bool)
    fixed[0] = True
    fixed[-1] = cfg.goal == "fixed"
    exempt = np.zeros(len(w), dtype=bool)
    for i in np.flatnonzero(fixed):  # a fixed end already closer than the margin cannot be helped
        one = np.ascontiguousarray(w[i : i + 1, :3])
        best, _, _ = engine_safety.clearance_scan(
            one, fields.safety_geometry, cfg.margin_m, 1.0, exempt[:1] & False
        )
        exempt[i] = best < cfg.margin_m
    pe.enforce_projections(w, fields, cfg, fixed, exempt)
    return w
