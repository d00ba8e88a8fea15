"""The observer's checks of the edits of the path as a whole: a moved end, a speed profile.

``endpoint`` — the named end ``e`` (waypoint 0 or N-1) moved, the other end stayed:

* with a direction word ``u``: ``(p1_e - p0_e) . u >= I * endpoint_change_m`` (capped at half the
  amount), and with an ``amount``: ``|(p1_e - p0_e) . u - amount| <= max(tol, f * amount)``;
* with a target: the end's distance to the target's surface at most ``endpoint_at_m`` (``at``) or
  ``endpoint_next_to_m`` (``next_to``) — and, as for every point, outside it by the margin (safety);
* the other end moved at most ``position_tolerance_m``.

``profile`` — speeds over the whole path, judged on the modified path's arc length ``s`` in ``[0, 1]``:

* ``constant``: every speed within ``max(speed_tolerance_mps, factor_tolerance_fraction * v)`` of
  ``v`` = the given speed, else the original's mean speed;
* ``accelerate`` / ``decelerate``: the mean speed over the last ``profile_fraction`` of the path
  rises to at least ``1 + I * speed_change_fraction`` (falls to at most ``1 - ...``) of the original's
  there; ``stop``: the last speed at most ``speed_tolerance_mps`` and no speed over that stretch rising;
* ``start_slow``: the mean speed over the first ``profile_fraction`` falls as for ``decelerate``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.agents.speed_edit_checks import check_profile_kind, edit_cover
from gelato.agents.verdict import Check
from gelato.engine.speed_edits import NEW_PROFILE_KINDS
from gelato.engine.whole_path import arc_fraction

__all__ = ["check_endpoint", "check_profile", "end_index", "ends_moved", "moves_start"]

Array = NDArray[np.float64]


def end_index(c: Any, n: int) -> tuple[int, int]:
    """``(moved, kept)``: the waypoint index of the named end and of the other end."""
    return (0, n - 1) if c.end == "start" else (n - 1, 0)


def ends_moved(constraints: Any) -> set[str]:
    """Which ends (``"start"``, ``"goal"``) some endpoint edit moves."""
    return {c.end for c in constraints if getattr(c, "type", None) == "endpoint"}


def moves_start(constraints: Any) -> bool:
    """Whether some constraint moves the start (the observer then does not hold it fixed)."""
    return any(getattr(c, "type", None) == "endpoint" and c.end == "start" for c in constraints)


def check_endpoint(c: Any, index: int, obs: Any) -> list[Check]:
    """The named end moved as asked, and the other end stayed (see the module)."""
    cfg = obs.config
    n = len(obs.original)
    e, other = end_index(c, n)
    p0, p1 = obs.original[:, :3], obs.modified[:, :3]
    checks: list[Check] = []
    if c.target is None:
        u = obs.scene.axes.direction(c.direction)
        shift = float((p1[e] - p0[e]) @ u)
        threshold = c.intensity * cfg.endpoint_change_m
        if c.amount is not None:
            threshold = min(threshold, 0.5 * c.amount)
        checks.append(
            Check(
                index, "endpoint", shift >= threshold - 1e-12,
                f"displacement of the {c.end} along {c.direction!r} (m)", 0.0, shift, threshold,
                "after - before >= threshold", f"waypoint {e}",
            )
        )  # fmt: skip
        if c.amount is not None:
            tol = cfg.amount_tolerance(c.amount)
            checks.append(
                Check(
                    index, "amount", abs(shift - c.amount) <= tol,
                    f"displacement of the {c.end} along {c.direction!r} (m)", 0.0, shift, c.amount,
                    f"|after - threshold| <= {tol:g}", f"waypoint {e}",
                )
            )  # fmt: skip
    else:
        m = obs.scene.index(c.target)
        d0, d1 = float(obs.sd_original[e, m]), float(obs.sd_modified[e, m])
        bound = cfg.endpoint_next_to_m if c.relation == "next_to" else cfg.endpoint_at_m
        word = "next to" if c.relation == "next_to" else "at"
        checks.append(
            Check(
                index, "endpoint", d1 <= bound,
                f"distance of the {c.end} from the surface of {c.target!r} ({word}; m)", d0, d1, bound,
                "after <= threshold", f"waypoint {e}",
            )
        )  # fmt: skip
    if ("goal" if other else "start") in ends_moved(obs.constraints):
        return checks  # the other end is another edit's to move
    kept = float(np.linalg.norm(p1[other] - p0[other]))
    checks.append(
        Check(
            index, "other_end", kept <= cfg.position_tolerance_m,
            f"displacement of the {'goal' if other else 'start'}, which stays (m)", 0.0, kept,
            cfg.position_tolerance_m, "after <= threshold", f"waypoint {other}",
        )
    )  # fmt: skip
    return checks


def _stretch(c: Any, obs: Any) -> tuple[NDArray[np.int64], str]:
    """Waypoints a profile is judged on, and their description: outside the parts of the path a speed
    edit names (issue #21: the more specific words win there), unless that leaves none."""
    idx, which = _profile_stretch(c, obs)
    inside = edit_cover(obs, exclude=c)[idx]
    if inside.any() and not inside.all():
        return idx[~inside], which + " outside the parts the speed edits name"
    return idx, which


def _profile_stretch(c: Any, obs: Any) -> tuple[NDArray[np.int64], str]:
    s = arc_fraction(obs.modified[:, :3])
    f = obs.config.profile_fraction
    if c.kind == "start_slow":
        return np.flatnonzero(s <= f).astype(np.int64), f"the first {f:.0%} of the path"
    if c.kind == "constant":
        return np.arange(len(s), dtype=np.int64), "the whole path"
    return np.flatnonzero(s >= 1.0 - f).astype(np.int64), f"the last {f:.0%} of the path"


def check_profile(c: Any, index: int, obs: Any) -> list[Check]:
    """The speed profile over the whole path (see the module)."""
    cfg = obs.config
    v0, v1 = obs.original[:, 3], obs.modified[:, 3]
    if c.kind in NEW_PROFILE_KINDS:  # trapezoidal, constant_acceleration (agents/speed_edit_checks.py)
        return check_profile_kind(c, index, obs)
    idx, which = _stretch(c, obs)
    if c.kind == "constant":
        target = c.speed if c.speed is not None else float(np.mean(v0))
        tol = max(cfg.speed_tolerance_mps, cfg.factor_tolerance_fraction * target)
        worst = int(idx[np.argmax(np.abs(v1[idx] - target))])
        return [
            Check(
                index, "profile", bool(abs(v1[worst] - target) <= tol),
                f"speed farthest from the constant {target:.3g} m/s over {which} (m/s)",
                float(v0[worst]), float(v1[worst]), target, f"|after - threshold| <= {tol:.3g}",
                f"waypoint {worst}",
            )
        ]  # fmt: skip
    before = float(np.mean(v0[idx])) if len(idx) else float("nan")
    after = float(np.mean(v1[idx])) if len(idx) else float("nan")
    ratio = after / max(before, cfg.speed_floor_mps)
    threshold = c.intensity * cfg.speed_change_fraction
    faster = c.kind == "accelerate"
    passed = ratio >= 1.0 + threshold - 1e-12 if faster else ratio <= 1.0 - threshold + 1e-12
    rule = "after / before >= 1 + threshold" if faster else "after / before <= 1 - threshold"
    checks = [
        Check(
            index, "profile", bool(passed), f"mean speed over {which} (m/s)", before, after, threshold,
            rule, f"ratio {ratio:.3f}",
        )
    ]  # fmt: skip
    if c.kind == "decelerate" and c.stop:
        rises = np.diff(v1[idx])
        rise = float(rises.max()) if len(rises) else 0.0
        last = float(v1[-1])
        passed = last <= cfg.speed_tolerance_mps and rise <= cfg.speed_tolerance_mps
        checks.append(
            Check(
                index, "stop", bool(passed), "speed at the goal (m/s)", float(v0[-1]), last,
                cfg.speed_tolerance_mps, "after <= threshold",
                f"largest rise over {which}: {rise:.3g} m/s",
            )
        )  # fmt: skip
    return checks
