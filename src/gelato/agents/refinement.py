"""The refinement planner: when no agent succeeds, change the fields and try again.

Two levels (paper, "Refinement Planner"), decided per failing constraint by solving it **alone**:

1. *conflict* — the constraint is met when solved alone but not together with the others: raise its
   weight (``gain_scale *= conflict_gain_factor``) so it wins its share of the compromise.
2. *field* — it fails even alone: its field is too weak or too short (the target lies beyond the
   default range, say): widen its region of influence (``range_scale *= range_factor``) and raise its
   magnitude (``gain_scale *= field_gain_factor``).

When every constraint passes but a sanity check fails (the path got too bent, say), all weights are
softened instead. Scales are capped at ``max_scale``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

from gelato.agents.observer import observe
from gelato.agents.strategies import Adjustments, AgentContext, Attempt
from gelato.engine import build_fields, solve
from gelato.errors import ValidationError

__all__ = ["RefinementConfig", "RefinementStep", "plan_refinement"]


@dataclass(frozen=True)
class RefinementConfig:
    """Options of the planner.

    Attributes:
        max_rounds: rounds of the agents at most, the first included (the paper's three).
        conflict_gain_factor: weight multiplier of a constraint that passes alone but not together.
        range_factor: influence-range multiplier of a constraint that fails even alone.
        field_gain_factor: weight multiplier of a constraint that fails even alone.
        soften_factor: weight multiplier of every constraint when only sanity checks fail.
        max_scale: no multiplier grows beyond this (nor shrinks below its inverse).
        coarse_waypoints: waypoints of the coarse copy on which a long path is reshaped again when its
            rounds fail (:mod:`gelato.agents.coarse`); 0 turns the coarse stage off.
        coarse_above: the stage runs for paths of more waypoints than this only.
        coarse_first: on such a path, the coarse stage runs *first* (a solve on the ~100-waypoint copy,
            lifted and judged at full resolution) and the full-resolution rounds only when no lifted
            path passes there: the same request then reshapes the same way at 50 or 5,000 waypoints, in
            about the time of the short path. False: only after the rounds failed.
        polish_steps: when no lifted path passes at full resolution, the certified stage's steps taken
            there from the lifted paths (the polish); 0: none.
        fine_rounds: after a failed polish, run the rounds and the certified stage at full resolution
            too (slow: at 1,500 waypoints 3–30 s a request). Off: the coarse solve, the lift and the
            polish are the whole solve of a long path, and a failure is reported with the conflicts
            proved on the full path (measured on DS.1, DS.2 and the LaTTe regeneration at 500 and 1,500
            waypoints: the full-resolution rounds added no success the polish does not reach).
    """

    max_rounds: int = 3
    conflict_gain_factor: float = 1.6
    range_factor: float = 2.0
    field_gain_factor: float = 1.5
    soften_factor: float = 0.7
    max_scale: float = 8.0
    coarse_waypoints: int = 100
    coarse_above: int = 250
    coarse_first: bool = True
    polish_steps: int = 8
    fine_rounds: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.max_rounds, int) or self.max_rounds < 1:
            raise ValidationError(
                f"the number of rounds must be a whole number >= 1, got {self.max_rounds!r}"
            )
        for name in ("conflict_gain_factor", "range_factor", "field_gain_factor", "max_scale"):
            if not getattr(self, name) >= 1.0:
                raise ValidationError(f"RefinementConfig.{name} must be >= 1, got {getattr(self, name)!r}")
        for name in ("coarse_waypoints", "coarse_above", "polish_steps"):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < 0:
                raise ValidationError(f"RefinementConfig.{name} must be a whole number >= 0, got {value!r}")
        if self.coarse_waypoints and not 3 <= self.coarse_waypoints < self.coarse_above:
            raise ValidationError(
                "RefinementConfig.coarse_waypoints must be 0 (off) or at least 3 and below coarse_above, "
                f"got {self.coarse_waypoints} and {self.coarse_above}"
            )
        if not 0.0 < self.soften_factor <= 1.0:
            raise ValidationError(
                f"RefinementConfig.soften_factor must be in (0, 1], got {self.soften_factor!r}"
            )


@dataclass(frozen=True)
class RefinementStep:
    """One decision of the planner, for the report.

    Attributes:
        round: the round whose failure it answers (the new multipliers apply from ``round + 1``).
        constraint: the constraint it changed (None for a change of every constraint).
        level: ``"conflict"``, ``"field"`` or ``"sanity"``.
        reason: in plain words.
        range_scale: the constraint's new range multiplier.
        gain_scale: the constraint's new weight multiplier.
    """

    round: int
    constraint: int | None
    level: Literal["conflict", "field", "sanity"]
    reason: str
    range_scale: float
    gain_scale: float

    def to_dict(self) -> dict[str, object]:
        return {
            "round": self.round,
            "constraint": self.constraint,
            "level": self.level,
            "reason": self.reason,
            "range_scale": self.range_scale,
            "gain_scale": self.gain_scale,
        }


def _passes_alone(ctx: AgentContext, index: int, adj: Adjustments) -> bool:
    record = ctx.constraints[index]
    fields = build_fields(
        ctx.scene,
        [record],
        ctx.engine,
        range_scale=[adj.range_scale[index]],
        gain_scale=[adj.gain_scale[index]],
    )
    result = solve(ctx.trajectory, fields, ctx.engine)
    verdict = observe(ctx.trajectory, result.trajectory, ctx.scene, [record], ctx.observer)
    return verdict.constraint_passed(0)


def _clip(value: float, cfg: RefinementConfig) -> float:
    return min(max(value, 1.0 / cfg.max_scale), cfg.max_scale)


def plan_refinement(
    ctx: AgentContext, attempts: Sequence[Attempt], adj: Adjustments, round_no: int, cfg: RefinementConfig
) -> tuple[Adjustments, list[RefinementStep]]:
    """New multipliers after a round in which no agent succeeded, and the reasons for them.

    The failing constraints are read off the round's best attempt (most checks passed).
    """
    best = max(attempts, key=lambda a: a.passed_checks)
    failing = best.verdict.failed_constraints
    steps: list[RefinementStep] = []
    rs, gs = list(adj.range_scale), list(adj.gain_scale)
    if not failing:
        for i in range(len(gs)):
            gs[i] = _clip(gs[i] * cfg.soften_factor, cfg)
        steps.append(
            RefinementStep(
                round_no,
                None,
                "sanity",
                f"every constraint passed but {', '.join(best.verdict.failed_sanity)} failed: "
                f"softened every weight x{cfg.soften_factor:g}",
                1.0,
                cfg.soften_factor,
            )
        )
        return Adjustments(tuple(rs), tuple(gs)), steps
    for i in failing:
        if _passes_alone(ctx, i, adj):
            gs[i] = _clip(gs[i] * cfg.conflict_gain_factor, cfg)
            steps.append(
                RefinementStep(
                    round_no,
                    i,
                    "conflict",
                    f"met alone but not with the others: weight x{cfg.conflict_gain_factor:g}",
                    rs[i],
                    gs[i],
                )
            )
        else:
            rs[i] = _clip(rs[i] * cfg.range_factor, cfg)
            gs[i] = _clip(gs[i] * cfg.field_gain_factor, cfg)
            steps.append(
                RefinementStep(
                    round_no,
                    i,
                    "field",
                    f"not met even alone: influence range x{cfg.range_factor:g}, "
                    f"weight x{cfg.field_gain_factor:g}",
                    rs[i],
                    gs[i],
                )
            )
    return Adjustments(tuple(rs), tuple(gs)), steps
