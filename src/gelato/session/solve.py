"""Solving and judging one turn of a session (steps 2-4 of :mod:`gelato.session.session`).

:class:`TurnSolver` knows the scene, the observer's thresholds, the options of :func:`gelato.reshape`
and the session's original path, and nothing of the history's shape: the session hands it the path to
start from, the turn's own constraints and the earlier turns that still stand.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.scene import Scene
from gelato.session.adjust import CARRIED_KEY, hold_from
from gelato.session.turn import Turn

__all__ = ["HOLD_SLACK_M", "TurnSolver", "backs_off"]

Array = NDArray[np.float64]

#: how far (m) a hold lets a later turn give back of what an earlier turn achieved
HOLD_SLACK_M = 0.005


@dataclass(frozen=True)
class TurnSolver:
    """Solve a turn with the holds of the earlier ones and judge it (see the session module).

    Attributes:
        scene: the objects.
        observer: the :class:`gelato.agents.ObserverConfig` of every check.
        original: ``(N, 4)`` the session's original path (safety's reference for inherited violations).
        options: keyword arguments of :func:`gelato.reshape` (agents, rounds, engine, certified).
        hold_slack_m: see :data:`HOLD_SLACK_M`.
    """

    scene: Scene
    observer: Any
    original: Array
    options: Mapping[str, Any] = field(default_factory=dict)
    hold_slack_m: float = HOLD_SLACK_M

    def holds(self, earlier: Sequence[tuple[Turn, Array]]) -> list[dict[str, Any]]:
        """The constraints that keep what the ``earlier`` turns did (see ``adjust.hold_from``)."""
        return [
            h
            for turn, its_start in earlier
            for c in turn.own_constraints
            if (
                h := hold_from(
                    c,
                    turn.index,
                    turn.trajectory,
                    self.scene,
                    nearest=self.observer,
                    slack_m=self.hold_slack_m,
                    start=its_start,
                )
            )
        ]

    def judge(
        self,
        start: Array,
        own: list[dict[str, Any]],
        earlier: Sequence[tuple[Turn, Array]],
        too_far: Array | None = None,
        keep: float | None = None,
        replaces: int | None = None,
        *,
        left_out: Sequence[int] = (),
    ) -> tuple[Any, dict[str, Any]]:
        """The turn from ``start`` for ``own`` keeping ``earlier`` (each turn with the path it started from).

        For "less", ``too_far`` is the path of turn ``replaces`` and ``keep`` the part of its change to
        keep. ``left_out``: earlier turns whose holds are not carried (those the backed-off turn dropped:
        a dropped hold stays dropped); they are still judged in ``kept`` and listed in ``dropped``.
        Returns the :class:`~gelato.agents.ReshapeResult` and the :class:`Turn` fields it decides.
        """
        from gelato.agents import safety_report

        holds = self.holds([(t, s) for t, s in earlier if t.index not in left_out])
        result: Any = None
        dropped: tuple[int, ...] = ()
        if too_far is not None and keep is not None:
            result = self.blend(start, too_far, keep, own, holds)
        if result is None:
            result, dropped = self.solve(start, own, holds)
        dropped = tuple(sorted(set(dropped) | {t.index for t, _ in earlier if t.index in left_out}))
        trajectory = np.array(result.trajectory, dtype=float)
        verdict = result.verdict.to_dict()
        cfg = self.observer
        safety = safety_report(trajectory, self.scene, cfg.margin_m, original=self.original, config=cfg)
        sanity = list(verdict["sanity"])
        if too_far is not None and replaces is not None:
            sanity.append(backs_off(start, too_far, trajectory, replaces))
        kept, undoes = self.kept(earlier, trajectory)
        success = (
            bool(result.constraints)
            and all(c["passed"] for c in verdict["checks"])
            and all(c["passed"] for c in sanity)
            and safety.passed
        )
        return result, {
            "trajectory": trajectory,
            "constraints": tuple(dict(c) for c in result.constraints),
            "success": success,
            "checks": tuple(verdict["checks"]),
            "safety": safety.to_dict(),
            "sanity": tuple(sanity),
            "kept": kept,
            "undoes": undoes,
            "conflicts": tuple(dict(c) for c in result.conflicts),
            "agent": result.agent,
            "dropped": dropped,
        }

    def reshape(self, start: Array, constraints: list[dict[str, Any]]) -> Any:
        import gelato

        return gelato.reshape(start, self.scene, constraints, **self.options)

    def solve(
        self, start: Array, own: list[dict[str, Any]], holds: list[dict[str, Any]]
    ) -> tuple[Any, tuple[int, ...]]:
        """Solve with the holds; the newer words win over a hold they contradict.

        The holds that a conflict rule proves incompatible with ``own`` (closer after farther, say) are
        left out before solving; when the solve still fails and a hold may be to blame (a hold fails,
        a conflict names one, or a sanity check fails), the holds a conflict names (else all) are
        dropped and it is tried again. Returns the result and the turns whose holds were dropped.
        """
        contradicted = self.contradicted(start, own, holds)
        subset = [h for j, h in enumerate(holds) if j not in contradicted]
        first = self.reshape(start, own + subset)
        if first.success or not subset:
            return first, _turns_of(holds, subset)
        n = len(own)
        named = {i - n for c in first.conflicts for i in c.get("constraints", ()) if i >= n}
        failing = {i - n for i in first.verdict.failed_constraints if i >= n}
        if not named and not failing and not first.verdict.failed_sanity:
            return first, _turns_of(holds, subset)  # only the new words fail: no hold is to blame
        tries = [[h for j, h in enumerate(subset) if j not in named]] if named else []
        tries.append([])
        for fewer in tries:
            again = self.reshape(start, own + fewer)
            if again.success:
                return again, _turns_of(holds, fewer)
        return first, _turns_of(holds, subset)

    def contradicted(self, start: Array, own: list[dict[str, Any]], holds: list[dict[str, Any]]) -> set[int]:
        """Indices of the holds a conflict rule proves incompatible with ``own`` (from geometry alone)."""
        if not holds:
            return set()
        from gelato.agents import AgentContext
        from gelato.agents.conflicts import find_conflicts
        from gelato.constraints import parse_constraints
        from gelato.engine import EngineConfig
        from gelato.trajectory import Trajectory

        records = tuple(parse_constraints(own + holds, self.scene.names))
        engine = self.options.get("engine") or EngineConfig()
        ctx = AgentContext(Trajectory(start), self.scene, records, engine, self.observer)
        n = len(own)
        out: set[int] = set()
        for conflict in find_conflicts(ctx):
            named = [int(i) for i in conflict.get("constraints", ())]
            if any(i < n for i in named):  # a contradiction between a hold and the new words
                out.update(i - n for i in named if i >= n)
        return out

    def blend(
        self,
        start: Array,
        too_far: Array,
        keep: float,
        own: list[dict[str, Any]],
        holds: list[dict[str, Any]],
    ) -> Any:
        """``start + keep * (too_far - start)`` when the observer accepts it, else None."""
        from gelato.agents import ReshapeResult, observe
        from gelato.constraints import constraints_to_dicts, parse_constraints

        records: list[Any] = parse_constraints(own + holds, self.scene.names)
        candidate = start + keep * (too_far - start)
        verdict = observe(start, candidate, self.scene, records, self.observer)
        if not verdict.success:
            return None
        return ReshapeResult(
            trajectory=candidate,
            original=start,
            constraints=tuple(constraints_to_dicts(records)),
            unsupported=(),
            verdict=verdict,
        )

    def kept(
        self, earlier: Sequence[tuple[Turn, Array]], trajectory: Array
    ) -> tuple[tuple[dict[str, Any], ...], tuple[int, ...]]:
        """Each earlier turn's own constraints judged again, against the path that turn started from.

        Returns the ``kept`` records and the turns now undone (their constraints fail).
        """
        from gelato.agents.observer import constraint_checks

        kept: list[dict[str, Any]] = []
        undoes: list[int] = []
        for turn, its_start in earlier:
            checks = constraint_checks(its_start, trajectory, self.scene, turn.own_constraints, self.observer)
            passed = all(c.passed for c in checks)
            kept.append(
                {
                    "turn": turn.index,
                    "instruction": turn.instruction,
                    "passed": passed,
                    "checks": [c.to_dict() for c in checks],
                }
            )
            if not passed:
                undoes.append(turn.index)
        return tuple(kept), tuple(undoes)


def backs_off(start: Array, too_far: Array, now: Array, replaced: int) -> dict[str, Any]:
    """The ``backs_off`` check of "less": the change from ``start`` is smaller than turn ``replaced`` made.

    The change is the mean waypoint displacement (m), or the mean speed change (m/s) when turn
    ``replaced`` moved no waypoint.
    """
    moved = float(np.linalg.norm(too_far[:, :3] - start[:, :3], axis=1).mean())
    if moved > 1e-6:
        before = moved
        after = float(np.linalg.norm(now[:, :3] - start[:, :3], axis=1).mean())
        measure = f"mean displacement of the waypoints from the path before turn {replaced} (m)"
    else:
        before = float(np.abs(too_far[:, 3] - start[:, 3]).mean())
        after = float(np.abs(now[:, 3] - start[:, 3]).mean())
        measure = f"mean speed change from the path before turn {replaced} (m/s)"
    return {
        "passed": bool(after < before - 1e-9),
        "measure": measure,
        "before": before,
        "after": after,
        "threshold": before,
        "kind": "backs_off",
        "rule": "after < threshold",
        "detail": f"backs off turn {replaced}",
    }


def _turns_of(holds: list[dict[str, Any]], kept: list[dict[str, Any]]) -> tuple[int, ...]:
    """The turns whose holds are in ``holds`` but not in ``kept``."""
    return tuple(sorted({h[CARRIED_KEY] for h in holds if h not in kept}))
