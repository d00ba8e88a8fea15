"""The pipeline's result: the chosen path, every check with its numbers, and how it was found."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from gelato.agents.orchestrator import Outcome
from gelato.agents.verdict import Verdict

__all__ = ["ReshapeResult"]


@dataclass(frozen=True)
class ReshapeResult:
    """What :func:`gelato.reshape` returns.

    Attributes:
        trajectory: ``(N, 4)`` the chosen result, same number of waypoints as the input (read-only).
        original: ``(N, 4)`` the input path.
        constraints: the constraint records (dicts) that were solved for.
        unsupported: the parts of the instruction no constraint type expresses (``text``, ``reason``).
        verdict: the observer's verdict on ``trajectory``.
        outcome: the multi-agent run (None when there was nothing to solve).
        elapsed_s: wall time of parsing and reshaping, seconds.
        conflicts: the constraints shown not to hold together, each ``{"constraints": [i, ...],
            "reason": "..."}`` (indices into ``constraints``; ``OUT.json``'s ``conflicts``); empty when
            none was found.
    """

    trajectory: NDArray[np.float64]
    original: NDArray[np.float64]
    constraints: tuple[dict[str, Any], ...]
    unsupported: tuple[dict[str, Any], ...]
    verdict: Verdict
    outcome: Outcome | None = field(default=None, repr=False)
    elapsed_s: float = 0.0
    conflicts: tuple[dict[str, Any], ...] = ()

    @property
    def success(self) -> bool:
        """Every constraint (and every safety and sanity check) is satisfied, and there was something to do.

        A command whose every part is unsupported does nothing and is not a success; parts that are
        unsupported beside supported ones are reported in ``unsupported`` (and make ``gelato reshape``
        exit 3) but do not make the supported part fail.
        """
        if not self.constraints and self.unsupported:
            return False
        return self.verdict.success

    @property
    def complete(self) -> bool:
        """Everything the instruction asked was done: a success with nothing ``unsupported``.

        ``gelato reshape`` exits 0 only for a complete result; a success beside unsupported parts is
        exit 3, so a clause that was left out is never passed off as done.
        """
        return self.success and not self.unsupported

    @property
    def agent(self) -> str | None:
        return self.outcome.chosen.agent if self.outcome else None

    @property
    def rounds(self) -> int:
        return self.outcome.rounds if self.outcome else 0

    @property
    def attempts(self) -> Sequence[Any]:
        return self.outcome.attempts if self.outcome else ()

    def failures(self) -> list[str]:
        """One sentence per failing check."""
        return self.verdict.failures()

    def to_dict(self) -> dict[str, Any]:
        """The ``OUT.json`` of ``gelato reshape`` (``shared/contracts.md``)."""
        verdict = self.verdict.to_dict()
        out: dict[str, Any] = {
            "trajectory": self.trajectory.tolist(),
            "original": self.original.tolist(),
            "constraints": [dict(c) for c in self.constraints],
            "checks": verdict["checks"],
            "safety": verdict["safety"],
            "sanity": verdict["sanity"],
            "unsupported": [dict(u) for u in self.unsupported],
            "success": self.success,
            "complete": self.complete,
            "agent": self.agent,
            "rounds": self.rounds,
            "agents": self.outcome.agent_summary() if self.outcome else [],
        }
        if not self.success or self.conflicts:
            out["conflicts"] = [dict(c) for c in self.conflicts]
        if self.outcome is not None:
            chosen = self.outcome.chosen
            out["refinements"] = [s.to_dict() for s in self.outcome.refinements]
            out["solves"] = [
                {
                    "iterations": s.iterations,
                    "converged": s.converged,
                    "force_norms": dict(s.force_norms),
                    "repair_passes": s.repair_passes,
                }
                for s in chosen.solves
            ]
        out["elapsed_s"] = round(self.elapsed_s, 6)
        return out
