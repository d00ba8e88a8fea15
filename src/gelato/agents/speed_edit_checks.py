"""The observer's checks of the speed edits (issue #21; docs/edits.md, docs/observer.md).

Speeds only: ``section``, ``turn_speed`` and ``climb`` are ``"speeds"`` in :data:`~gelato.agents.CHECKS`
(the observer demands that positions stay when nothing else moves them), and so are the profile kinds
``trapezoidal`` and ``constant_acceleration`` (checked here for :func:`~gelato.agents.whole_path.
check_profile`).

**The part of the path** (its *zone*) is read on the original with :mod:`gelato.engine.where`, through
:func:`gelato.engine.speed_edits.zone` — the waypoints the engine changed and the certified stage's rows
constrain. Its *cover* is the zone, for a turn_speed with ``turn_transition_m`` of arc either side
(the blend back; a section and a climb change at their edges).

**Specific beats general** (:func:`gelato.engine.speed_edits.edit_key`): a zone edit is judged on its
zone less the covers of the more specific edits and the zones of the speed constraints with a target
(those win there), and waypoints the original holds still are left out. Every judged waypoint must
carry the speed asked (an interval per waypoint, :func:`speed_bounds`):

==============  =======================================================================================
factor          ``|v / v0 - factor| <= factor_tolerance_fraction * factor``
speed           ``|v - speed| <= factor_tolerance_fraction * speed``
delta (climb)   ``|(v - v0) -+ delta| <= max(delta_tolerance_mps, factor_tolerance_fraction * delta)``
direction only  ``v / v0 <= 1 - I * speed_change_fraction`` (slower) or ``>= 1 + ...`` at every one
==============  =======================================================================================

and ``elsewhere``: every waypoint outside its cover that no other speed constraint of the command may
change keeps its speed within ``max(speed_tolerance_mps, speed_tolerance_fraction * v0)``.

**Nothing named fails**: a section whose target the path never passes (its closest approach within
``section_end_fraction`` of an end), a turn_speed with no turn over the angle, a climb with no rising
(falling) waypoint — the check fails and its detail names what is nearest (the approach, the sharpest
turn, the steepest slope). The zone is a property of the original, so that is a proved conflict too
(:func:`no_such_part`).

The profile kinds, on the modified path's arc length ``s`` in [0, 1] outside the more specific zones:

* **trapezoidal** (``V`` the given cruise speed, else the original's mean speed; ``r``
  ``trapezoid_ramp_fraction``): ``profile`` every speed with ``r <= s <= 1 - r`` within
  ``max(speed_tolerance_mps, factor_tolerance_fraction * V)`` of ``V``; ``ramp_ends`` the first and the
  last speed within ``max(speed_tolerance_mps, factor_tolerance_fraction * V / 5)`` of
  ``trapezoid_start_fraction * V``; ``ramps`` no step against the ramp (a drop on the way up, a rise on
  the way down) and no ramp speed outside ``[V / 5, V]`` (with those tolerances) by more than
  ``ramp_tolerance_mps``.
* **constant_acceleration**: times from the segment time model (``2L / (v_a + v_b)``); ``profile`` the
  time-weighted least-squares line ``v = alpha + beta t`` leaves a residual RMS of at most
  ``acceleration_residual_fraction`` of the mean speed ``L / T``; ``acceleration`` ``beta`` within
  ``factor_tolerance_fraction`` of the given acceleration (its sign from the direction), else the
  change over the path ``beta T / (L / T)`` at least ``I * speed_change_fraction`` in the direction's
  sense (either sense without one): a constant speed is never a constant acceleration.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.agents.verdict import Check
from gelato.engine import speed_edits as se
from gelato.engine import where
from gelato.engine.whole_path import arc_fraction

__all__ = [
    "check_profile_kind",
    "check_speed_edit",
    "edit_cover",
    "impossible_speed",
    "judged",
    "more_specific",
    "no_such_part",
    "others_change",
    "parts",
    "speed_bounds",
    "speed_edits_disagree",
]

Array = NDArray[np.float64]
Mask = NDArray[np.bool_]
_CACHE = "_speed_edit_parts"


@dataclass(frozen=True)
class Part:
    """The part of the path a zone edit names, on the original.

    Attributes:
        zone: ``(N,)`` its waypoints.
        cover: ``(N,)`` with the transition either side.
        key: its specificity (:func:`gelato.engine.speed_edits.edit_key`).
        empty: "" when it names waypoints; else why none, with what is nearest.
    """

    zone: Mask
    cover: Mask
    key: tuple[int, float]
    empty: str


def _empty_reason(rec: Any, obs: Any, zone: Mask) -> str:
    p = obs.original[:, :3]
    if rec.type == "section":
        d0 = obs.distance_to(rec.target, "original")
        passes, k = se.section_passes(obs.scene, rec.target, p, obs.config.section_end_fraction, d0)
        if passes and zone.any():
            return ""
        d = float(d0[k])
        s = where.arc_length(p)
        end = "start" if s[k] <= 0.5 * s[-1] else "goal"
        return (
            f"the path never passes {rec.target!r}: its closest approach ({d:.3g} m from the surface) is at "
            f"waypoint {k}, {s[k]:.3g} m along {s[-1]:.3g} m, at its {end}"
        )
    if zone.any():
        return ""
    if rec.type == "turn_speed":
        turns = np.degrees(where.course_turns(p))
        i = int(np.argmax(turns))
        angle = rec.angle_deg if rec.angle_deg is not None else se.DEFAULT_TURN_DEG
        return (
            f"no turn of the path is sharper than {angle:g} deg: the sharpest is {turns[i]:.1f} deg "
            f"at waypoint {i}"
        )
    slopes = np.degrees(where.course_slopes(p, obs.scene.axes.up))
    rising = rec.slope == "rising"
    i = int(np.argmax(slopes) if rising else np.argmin(slopes))
    return (
        f"no waypoint {'rises' if rising else 'falls'} more steeply than {where.CLIMB_ANGLE_DEG:g} deg: "
        f"the steepest {'rise' if rising else 'drop'} is {abs(slopes[i]):.1f} deg at waypoint {i}"
        + (
            ""
            if (slopes[i] > 0.0 if rising else slopes[i] < 0.0)
            else f" (it never {'rises' if rising else 'falls'})"
        )
    )


#: parts of recent originals: the parts depend on the original, the constraints and the config only,
#: and an Observer judges many candidates against one original (the entries hold them, so no id is reused)
_RECENT: list[tuple[Any, Any, Any, dict[int, Part]]] = []
_RECENT_SIZE = 8


def parts(obs: Any) -> dict[int, Part]:
    """The part of every zone edit of the command, by constraint index (computed once per original)."""
    cached = obs.__dict__.get(_CACHE)
    if cached is not None:
        return cached
    for original, constraints, config, found in _RECENT:
        if original is obs.original and constraints is obs.constraints and config is obs.config:
            obs.__dict__[_CACHE] = found
            return found
    p = obs.original[:, :3]
    view = getattr(obs, "edits", None)  # the path before the shape edits: its turns are the ones named
    turns_on = None if view is None else se.turns_read_on(p, view.source[:, :3], obs.constraints)
    out: dict[int, Part] = {}
    for i, rec in enumerate(obs.constraints):
        if rec.type not in se.ZONE_TYPES:
            continue
        d0 = obs.distance_to(rec.target, "original") if rec.type == "section" else None
        z = se.zone(rec, p, obs.scene, obs.config.section_end_fraction, d0, turns_on)
        turn = rec.type == "turn_speed" and z.any()
        cover = where.near_arc(p, z, obs.config.turn_transition_m) if turn else z
        out[i] = Part(z, cover, se.edit_key(rec, se.zone_length(p, z)), _empty_reason(rec, obs, z))
    obs.__dict__[_CACHE] = out  # the Observation is frozen; its __dict__ holds cached values
    _RECENT.insert(0, (obs.original, obs.constraints, obs.config, out))
    del _RECENT[_RECENT_SIZE:]
    return out


def _targeted(obs: Any, exclude: int | None = None) -> Mask:
    """The zones of the command's speed constraints with a target (on the modified path, as their checks)."""
    out = np.zeros(len(obs.modified), dtype=bool)
    for j, rec in enumerate(obs.constraints):
        if j != exclude and rec.type == "speed" and getattr(rec, "target", None):
            out |= obs.speed_zone(rec)
    return out


def more_specific(key: tuple[int, float], obs: Any, exclude: int | None = None) -> Mask:
    """``(N,)`` where more specific speed words than ``key`` decide: the covers of the zone edits with a
    larger key and the zones of the targeted speed constraints."""
    out = _targeted(obs, exclude)
    for j, part in parts(obs).items():
        if j != exclude and part.key > key:
            out |= part.cover
    return out


def others_change(index: int, obs: Any) -> Mask:
    """``(N,)`` the waypoints the command's other speed constraints may change: a zone edit's cover, a
    targeted speed's zone, everything for a global speed, a profile or any other speed type."""
    from gelato.agents.checks import CHECKS  # the table imports this module

    n = len(obs.modified)
    out = np.zeros(n, dtype=bool)
    table = parts(obs)
    for j, rec in enumerate(obs.constraints):
        if j == index:
            continue
        if j in table:
            out |= table[j].cover
        elif rec.type == "speed" and getattr(rec, "target", None):
            out |= obs.speed_zone(rec)
        elif CHECKS[rec.type].changes == "speeds":
            return np.ones(n, dtype=bool)
    return out


def edit_cover(obs: Any, *, profiles: bool = False, exclude: Any = None) -> Mask:
    """``(N,)`` the waypoints the command's speed edits may change (for the checks of ``speed`` and the
    older profiles: more specific words win there): every zone edit's cover, and with ``profiles`` all
    waypoints when a trapezoidal or constant_acceleration profile is present. ``exclude``: a record."""
    n = len(obs.modified)
    out = np.zeros(n, dtype=bool)
    if not any(se.is_speed_edit(r) and r is not exclude for r in obs.constraints):
        return out
    for j, part in parts(obs).items():
        if obs.constraints[j] is not exclude:
            out |= part.cover
    if profiles and any(
        r.type == "profile" and r.kind in se.NEW_PROFILE_KINDS and r is not exclude for r in obs.constraints
    ):
        out[:] = True
    return out


def judged(index: int, obs: Any) -> NDArray[np.int64]:
    """The waypoints zone edit ``index`` is judged on: its zone, less where more specific words decide
    and where the original is at rest."""
    part = parts(obs)[index]
    keep = part.zone & ~more_specific(part.key, obs, index)
    keep &= obs.original[:, 3] >= obs.config.speed_floor_mps
    return np.flatnonzero(keep).astype(np.int64)


def _mode(rec: Any) -> str:
    if getattr(rec, "factor", None) is not None:
        return "factor"
    if rec.type == "section" and rec.speed is not None:
        return "speed"
    if rec.type == "climb" and rec.delta is not None:
        return "delta"
    return "direction"


def _tolerance(rec: Any, cfg: Any) -> float:
    mode = _mode(rec)
    if mode == "factor":
        return float(cfg.factor_tolerance_fraction * rec.factor)
    if mode == "speed":
        return float(cfg.factor_tolerance_fraction * rec.speed)
    if mode == "delta":
        return float(max(cfg.delta_tolerance_mps, cfg.factor_tolerance_fraction * rec.delta))
    return float(rec.intensity * cfg.speed_change_fraction)


def speed_bounds(rec: Any, cfg: Any, v0: Array) -> tuple[Array, Array]:
    """``(lo, hi)``: the speeds (m/s) zone edit ``rec`` allows at waypoints of original speed ``v0``."""
    v0 = np.asarray(v0, dtype=np.float64)
    mode, tol = _mode(rec), _tolerance(rec, cfg)
    if mode == "factor":
        return v0 * (rec.factor - tol), v0 * (rec.factor + tol)
    if mode == "speed":
        return np.full_like(v0, rec.speed - tol), np.full_like(v0, rec.speed + tol)
    if mode == "delta":
        sign = 1.0 if rec.direction == "faster" else -1.0
        centre = v0 + sign * rec.delta
        return np.maximum(centre - tol, 0.0), centre + tol
    if rec.direction == "slower":
        return np.zeros_like(v0), (1.0 - tol) * v0
    return (1.0 + tol) * v0, np.full_like(v0, np.inf)


def _words(rec: Any) -> str:
    mode = _mode(rec)
    if mode == "factor":
        what = f"x{rec.factor:g} speed"
    elif mode == "speed":
        what = f"{rec.speed:g} m/s"
    elif mode == "delta":
        what = f"{rec.delta:g} m/s {rec.direction}"
    else:
        what = rec.direction
    if rec.type == "section":
        return f"{what} {'after' if rec.event == 'after' else 'until'} passing {rec.target!r}"
    if rec.type == "turn_speed":
        angle = rec.angle_deg if rec.angle_deg is not None else se.DEFAULT_TURN_DEG
        return f"{what} in turns over {angle:g} deg"
    return f"{what} on {rec.slope} segments"


def check_speed_edit(c: Any, index: int, obs: Any) -> list[Check]:
    """A section, turn_speed or climb: the speed asked on its part, the rest unchanged (see the module)."""
    cfg = obs.config
    part = parts(obs)[index]
    mode, tol = _mode(c), _tolerance(c, cfg)
    words = _words(c)
    nan = float("nan")
    checks: list[Check] = []
    if part.empty:
        checks.append(
            Check(index, c.type, False, f"speeds of the part of the path named ({words})", nan, nan,
                  nan, "a waypoint in the part", part.empty)
        )  # fmt: skip
    else:
        idx = judged(index, obs)
        checks.append(_main(c, index, obs, idx, mode, tol, words))
    checks.append(_elsewhere(c, index, obs, part))
    return checks


def _main(c: Any, index: int, obs: Any, idx: NDArray[np.int64], mode: str, tol: float, words: str) -> Check:
    v0, v1 = obs.original[:, 3], obs.modified[:, 3]
    n_zone = int(parts(obs)[index].zone.sum())
    which = f"the {len(idx)} waypoints of the part ({n_zone} named, less those more specific words decide)"
    if mode == "speed":
        values, target, before = v1[idx], float(c.speed), v0[idx]
        measure = f"speed farthest from {c.speed:g} m/s over {which} (m/s)"
    elif mode == "delta":
        values = v1[idx] - v0[idx]
        target = float(c.delta if c.direction == "faster" else -c.delta)
        before = np.zeros(len(idx))
        measure = f"speed change farthest from {target:+g} m/s over {which} (m/s)"
    else:
        values = v1[idx] / v0[idx]
        target = float(c.factor) if mode == "factor" else 1.0
        before = np.ones(len(idx))
        measure = (
            f"speed ratio {'farthest from the factor' if mode == 'factor' else 'nearest 1'} over {which}"
        )
    if len(idx) == 0:
        return Check(
            index, c.type, True, measure, 0.0, 0.0, target, "after <= threshold",
            "not judged: more specific words decide the whole part, or the original is at rest there",
        )  # fmt: skip
    if mode == "direction":
        slower = c.direction == "slower"
        worst = int(np.argmax(values) if slower else np.argmin(values))
        threshold = 1.0 - tol if slower else 1.0 + tol
        value = float(values[worst])
        passed = value <= threshold + 1e-12 if slower else value >= threshold - 1e-12
        rule = "after <= threshold" if slower else "after >= threshold"
    else:
        worst = int(np.argmax(np.abs(values - target)))
        value = float(values[worst])
        threshold = target
        passed = abs(value - target) <= tol + 1e-12
        rule = f"|after - threshold| <= {tol:.3g}"
    return Check(
        index, c.type, bool(passed), measure, float(before[worst]), value, threshold, rule,
        f"{words}; worst waypoint {int(idx[worst])}",
    )  # fmt: skip


def _elsewhere(c: Any, index: int, obs: Any, part: Part) -> Check:
    cfg = obs.config
    v0, v1 = obs.original[:, 3], obs.modified[:, 3]
    rest = ~part.cover & ~others_change(index, obs)
    allowed = np.maximum(cfg.speed_tolerance_mps, cfg.speed_tolerance_fraction * v0)
    reach = "off the part"
    if c.type == "turn_speed":
        reach = f"beyond {cfg.turn_transition_m:g} m of arc from the part"
    measure = f"largest speed change {reach} (m/s), where no other speed constraint acts"
    if not rest.any():
        return Check(index, "elsewhere", True, measure, 0.0, 0.0, float(allowed.max(initial=0.0)),
                     "after <= threshold", "not judged: no waypoint is left outside")  # fmt: skip
    excess = np.where(rest, np.abs(v1 - v0) - allowed, -np.inf)
    worst = int(np.argmax(excess))
    return Check(
        index, "elsewhere", bool(excess[worst] <= 1e-12), measure, 0.0, float(abs(v1[worst] - v0[worst])),
        float(allowed[worst]), "after <= threshold",
        f"{int(rest.sum())} waypoints outside; worst waypoint {worst}",
    )  # fmt: skip


# -- the profile kinds ------------------------------------------------------------------------------
def profile_judged(obs: Any, exclude: int | None = None) -> Mask:
    """``(N,)`` the waypoints a profile is judged on: all but where more specific speed words decide."""
    return ~more_specific((0, -np.inf), obs, exclude)


def trapezoid_target(c: Any, obs: Any) -> tuple[float, float, float, float]:
    """``(V, low, tol, tol_low)``: the cruise speed, the ramps' end speed and their tolerances (m/s)."""
    cfg = obs.config
    cruise = float(c.speed) if c.speed is not None else float(np.mean(obs.original[:, 3]))
    low = cfg.trapezoid_start_fraction * cruise
    tol = max(cfg.speed_tolerance_mps, cfg.factor_tolerance_fraction * cruise)
    return cruise, low, tol, max(cfg.speed_tolerance_mps, cfg.factor_tolerance_fraction * low)


def check_profile_kind(c: Any, index: int, obs: Any) -> list[Check]:
    """A trapezoidal or constant_acceleration profile (see the module)."""
    if c.kind == "trapezoidal":
        return _check_trapezoidal(c, index, obs)
    return _check_constant_acceleration(c, index, obs)


def _check_trapezoidal(c: Any, index: int, obs: Any) -> list[Check]:
    cfg = obs.config
    v0, v1 = obs.original[:, 3], obs.modified[:, 3]
    n = len(v1)
    cruise, low, tol, tol_low = trapezoid_target(c, obs)
    r = cfg.trapezoid_ramp_fraction
    s = arc_fraction(obs.modified[:, :3])
    ok = profile_judged(obs, index)
    middle = np.flatnonzero(ok & (s >= r) & (s <= 1.0 - r))
    nan = float("nan")
    rule = f"|after - threshold| <= {tol:.3g}"
    if len(middle):
        worst = int(middle[np.argmax(np.abs(v1[middle] - cruise))])
        checks = [
            Check(
                index, "profile", bool(abs(v1[worst] - cruise) <= tol + 1e-12),
                f"speed farthest from the cruise speed {cruise:.3g} m/s over the middle "
                f"{1 - 2 * r:.0%} of the path (m/s)", float(v0[worst]), float(v1[worst]), cruise, rule,
                f"waypoint {worst}",
            )
        ]  # fmt: skip
    else:
        checks = [Check(index, "profile", False, "speed over the middle of the path (m/s)", nan, nan, cruise,
                        rule, "no waypoint in the middle of the path to cruise on")]  # fmt: skip
    ends = [i for i in (0, n - 1) if ok[i]]
    if ends:
        e = max(ends, key=lambda i: abs(v1[i] - low))
        checks.append(
            Check(
                index, "ramp_ends", bool(abs(v1[e] - low) <= tol_low + 1e-12),
                f"speed at the ends farthest from a fifth of the cruise speed, {low:.3g} m/s (m/s)",
                float(v0[e]), float(v1[e]), low, f"|after - threshold| <= {tol_low:.3g}", f"waypoint {e}",
            )
        )  # fmt: skip
    up = ok & (s <= r)
    down = ok & (s >= 1.0 - r)
    wrong, where_ = 0.0, -1
    for mask, sign in ((up, 1.0), (down, -1.0)):
        pair = mask[:-1] & mask[1:]
        if pair.any():
            against = -sign * np.diff(v1)  # a drop on the way up, a rise on the way down
            j = int(np.argmax(np.where(pair, against, -np.inf)))
            if against[j] > wrong:
                wrong, where_ = float(against[j]), j + 1
        ramp = np.flatnonzero(mask)
        if len(ramp):
            beyond = np.maximum(v1[ramp] - (cruise + tol), (low - tol_low) - v1[ramp])
            j = int(np.argmax(beyond))
            if beyond[j] > wrong:
                wrong, where_ = float(beyond[j]), int(ramp[j])
    checks.append(
        Check(
            index, "ramps", bool(wrong <= cfg.ramp_tolerance_mps + 1e-12),
            f"largest step against the ramps (or beyond {low:.3g}..{cruise:.3g} m/s) over the first and "
            f"last {r:.0%} of the path (m/s)", 0.0, wrong, cfg.ramp_tolerance_mps, "after <= threshold",
            f"waypoint {where_}" if where_ >= 0 else "monotone ramps",
        )
    )  # fmt: skip
    return checks


def line_fit(t: Array, v: Array, weights: Array) -> tuple[float, float, float]:
    """``(alpha, beta, rms)``: the weighted least-squares line ``v = alpha + beta t`` and its residual RMS."""
    wsum = float(weights.sum())
    if wsum <= 0.0:
        weights = np.ones_like(t)
        wsum = float(len(t))
    tm = float(weights @ t) / wsum
    vm = float(weights @ v) / wsum
    var = float(weights @ (t - tm) ** 2)
    beta = float(weights @ ((t - tm) * (v - vm))) / var if var > 0.0 else 0.0
    alpha = vm - beta * tm
    rms = float(np.sqrt(weights @ (v - alpha - beta * t) ** 2 / wsum))
    return alpha, beta, rms


def _check_constant_acceleration(c: Any, index: int, obs: Any) -> list[Check]:
    cfg = obs.config
    p, v1 = obs.modified[:, :3], obs.modified[:, 3]
    dt = se.segment_times(p, v1)
    nan = float("nan")
    accel_words = "the acceleration asked" if c.acceleration is not None else "a speed change over the path"
    if not np.all(np.isfinite(dt)):
        i = int(np.argmax(~np.isfinite(dt)))
        why = f"the speed is zero at both ends of segment {i}: the path never gets past it"
        return [
            Check(index, "profile", False, "residual RMS of speed against time (m/s)", nan, nan, nan,
                  "after <= threshold", why),
            Check(index, "acceleration", False, accel_words, nan, nan, nan, "after >= threshold", why),
        ]  # fmt: skip
    t = np.concatenate([[0.0], np.cumsum(dt)])
    total_t = float(t[-1])
    length = float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())
    mean = length / total_t if total_t > 0.0 else float(np.mean(v1))
    share = np.zeros(len(t))
    share[:-1] += 0.5 * dt
    share[1:] += 0.5 * dt
    idx = np.flatnonzero(profile_judged(obs, index))
    if len(idx) < 3 or total_t <= 0.0:
        why = "fewer than 3 waypoints to fit a line to" if len(idx) < 3 else "the path takes no time"
        return [
            Check(index, "profile", False, "residual RMS of speed against time (m/s)", nan, nan, nan,
                  "after <= threshold", why),
            Check(index, "acceleration", False, accel_words, nan, nan, nan, "after >= threshold", why),
        ]  # fmt: skip
    alpha, beta, rms = line_fit(t[idx], v1[idx], share[idx])
    limit = cfg.acceleration_residual_fraction * mean
    checks = [
        Check(
            index, "profile", bool(rms <= limit + 1e-12),
            "residual RMS of the speed about its straight line in time (m/s)", nan, rms, limit,
            "after <= threshold", f"line v = {alpha:.3g} + {beta:.3g} t over {total_t:.3g} s",
        )
    ]  # fmt: skip
    sign = {"faster": 1.0, "slower": -1.0}.get(c.direction or "", 0.0)
    if c.acceleration is not None:
        target = float(c.acceleration) * (sign if sign else 1.0)
        value = beta if sign else abs(beta)
        tol = cfg.factor_tolerance_fraction * float(c.acceleration)
        checks.append(
            Check(
                index, "acceleration", bool(abs(value - target) <= tol + 1e-12),
                "slope of the speed against time (m/s^2)", nan, value, target,
                f"|after - threshold| <= {tol:.3g}", f"{'either sign' if not sign else c.direction}",
            )
        )  # fmt: skip
    else:
        change = beta * total_t / max(mean, cfg.speed_floor_mps)
        value = sign * change if sign else abs(change)
        threshold = c.intensity * cfg.speed_change_fraction
        checks.append(
            Check(
                index, "acceleration", bool(value >= threshold - 1e-12),
                "speed change over the path along the fitted line, over the mean speed", 0.0, value,
                threshold, "after >= threshold",
                f"slope {beta:.3g} m/s^2 ({c.direction or 'either sense'})",
            )
        )  # fmt: skip
    return checks


# -- conflicts proved by construction (agents/conflicts.py RULES) -------------------------------------
def _label(rec: Any) -> str:
    return f"'{rec.text}'" if getattr(rec, "text", None) else f'"{_words(rec)}"'


def no_such_part(ctx: Any) -> list[dict[str, Any]]:
    """A zone edit whose part the original does not have: no turn over the angle, no rising (falling)
    waypoint, a target the path never passes. The part is read on the original, so no path changes it."""
    obs = ctx.judge.observation(ctx.trajectory.waypoints)
    out = []
    for i, part in parts(obs).items():
        if part.empty:
            out.append(
                {"constraints": [i], "rule": "no_such_part",
                 "reason": f"{_label(obs.constraints[i])} names no part of the path: {part.empty}"}
            )  # fmt: skip
    return out


def _common(ctx: Any) -> tuple[Any, bool] | None:
    """The observation of the original and whether targeted speed zones must be left out (they move
    with the path by the position tolerance); None when a targeted speed and a position change meet."""
    from gelato.agents.checks import CHECKS  # the table imports this module

    obs = ctx.judge.observation(ctx.trajectory.waypoints)
    recs = obs.constraints
    targeted = any(r.type == "speed" and getattr(r, "target", None) for r in recs)
    if targeted and any(CHECKS[r.type].changes == "positions" for r in recs):
        return None
    return obs, targeted


def _sure(index: int, obs: Any, targeted: bool) -> NDArray[np.int64]:
    idx = judged(index, obs)
    return idx[~_targeted(obs)[idx]] if targeted else idx


def impossible_speed(ctx: Any) -> list[dict[str, Any]]:
    """A zone edit that asks a judged waypoint for a speed below zero ("0.1 m/s slower" where the path
    goes 0.05 m/s): no path can carry it."""
    found = _common(ctx)
    if found is None:
        return []
    obs, targeted = found
    v0 = obs.original[:, 3]
    out = []
    for i, part in parts(obs).items():
        if part.empty:
            continue
        idx = _sure(i, obs, targeted)
        lo, hi = speed_bounds(obs.constraints[i], obs.config, v0[idx])
        bad = np.flatnonzero((hi < 0.0) | (hi < lo))
        if not len(bad):
            continue
        k = int(bad[np.argmin(hi[bad])])
        w = int(idx[k])
        out.append(
            {
                "constraints": [i],
                "rule": "impossible_speed",
                "reason": f"{_label(obs.constraints[i])} asks waypoint {w} (original speed {v0[w]:.3g} m/s) "
                f"for at most {hi[k]:.3g} m/s, below zero ({len(bad)} waypoints of its part)",
            }
        )
    return out


def speed_edits_disagree(ctx: Any) -> list[dict[str, Any]]:
    """Two zone edits judged on a common waypoint whose allowed speeds there do not meet ("slow down after
    the bowl" and "keep 0.3 m/s after the bowl" on a path at 0.2 m/s; two climbs asking opposite changes
    on the same segments). Both are judged on the original's parts; speed constraints with a target may
    move their zones with the path, so with them the rule speaks only when positions stay."""
    found = _common(ctx)
    if found is None:
        return []
    obs, targeted = found
    cfg = obs.config
    recs = obs.constraints
    table = parts(obs)
    v0 = obs.original[:, 3]
    out = []
    for i, j in combinations(sorted(table), 2):
        if table[i].empty or table[j].empty:
            continue
        both = np.intersect1d(_sure(i, obs, targeted), _sure(j, obs, targeted))
        if not len(both):
            continue
        lo_i, hi_i = speed_bounds(recs[i], cfg, v0[both])
        lo_j, hi_j = speed_bounds(recs[j], cfg, v0[both])
        gap = np.maximum(lo_i, lo_j) - np.minimum(hi_i, hi_j)
        k = int(np.argmax(gap))
        if gap[k] <= 1e-9:
            continue
        w = int(both[k])
        out.append(
            {
                "constraints": [i, j],
                "rule": "speed_edits_disagree",
                "reason": f"{_label(recs[i])} and {_label(recs[j])} are both judged at waypoint {w} "
                f"(original speed {v0[w]:.3g} m/s), where one allows {lo_i[k]:.3g}–{hi_i[k]:.3g} m/s and "
                f"the other {lo_j[k]:.3g}–{hi_j[k]:.3g} m/s",
            }
        )
    return out
