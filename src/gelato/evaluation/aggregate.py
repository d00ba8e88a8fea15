"""Turning result rows into the report's numbers: rates, means and medians per method, agent and group.

Rows are the flat dicts of :mod:`gelato.evaluation.cases` (or read back from ``results.csv``, where
every value is a string: :func:`as_number` reads both). Empty cells (a metric that does not apply)
are left out of every mean.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any

import numpy as np

__all__ = [
    "AGENT_METHOD",
    "Summary",
    "as_number",
    "best_agent",
    "false_alarm_rate",
    "feasible_rows",
    "group_by",
    "infeasible_rows",
    "mean_of",
    "median_of",
    "method_rows",
    "rate",
    "round_curve",
]

Row = Mapping[str, Any]
AGENT_METHOD = "agent"  #: the ``method`` of the per-agent rows


def as_number(value: Any) -> float | None:
    """A cell as a float (booleans as 0/1, "True"/"False" too); None for an empty cell."""
    if value is None or value == "":
        return None
    if isinstance(value, bool):
        return float(value)
    if isinstance(value, str):
        if value in ("True", "true"):
            return 1.0
        if value in ("False", "false"):
            return 0.0
    try:
        out = float(value)
    except (TypeError, ValueError):
        return None
    return out if np.isfinite(out) else None


def _values(rows: Iterable[Row], key: str) -> list[float]:
    return [v for r in rows for v in [as_number(r.get(key))] if v is not None]


def rate(rows: Sequence[Row], key: str = "success") -> float | None:
    """Share of rows where ``key`` is true (rows without the key left out); None without any."""
    values = _values(rows, key)
    return float(np.mean(values)) if values else None


def mean_of(rows: Sequence[Row], key: str) -> float | None:
    values = _values(rows, key)
    return float(np.mean(values)) if values else None


def median_of(rows: Sequence[Row], key: str) -> float | None:
    values = _values(rows, key)
    return float(np.median(values)) if values else None


def method_rows(rows: Iterable[Row], method: str, agent: str | None = None) -> list[Row]:
    """The rows of one method (and one agent, for the per-agent rows)."""
    return [r for r in rows if r.get("method") == method and (agent is None or r.get("agent") == agent)]


def group_by(rows: Iterable[Row], key: str | Callable[[Row], str]) -> dict[str, list[Row]]:
    """Rows grouped by a column (or a function of the row), groups in first-seen order."""
    out: dict[str, list[Row]] = {}
    for r in rows:
        k = key(r) if callable(key) else str(r.get(key, ""))
        out.setdefault(k, []).append(r)
    return out


def feasible_rows(rows: Iterable[Row]) -> list[Row]:
    """Rows of samples whose constraints can all hold (``feasible`` true; unknown is left out)."""
    return [r for r in rows if as_number(r.get("feasible")) == 1.0]


def infeasible_rows(rows: Iterable[Row]) -> list[Row]:
    """Rows of samples built so that their constraints cannot all hold (``feasible`` false)."""
    return [r for r in rows if as_number(r.get("feasible")) == 0.0]


def false_alarm_rate(rows: Sequence[Row]) -> float | None:
    """Share of rows (of feasible samples) where the method reported a conflict; None when it cannot."""
    counts = _values(rows, "n_conflicts")
    return float(np.mean([c > 0 for c in counts])) if counts else None


def round_curve(rows: Sequence[Row], rounds: int = 3) -> list[float | None]:
    """Success when at most ``k`` rounds are allowed, ``k = 1 .. rounds`` (columns ``success_rk``)."""
    return [rate(rows, f"success_r{k}") for k in range(1, rounds + 1)]


class Summary:
    """The usual numbers of a set of rows (one method, or one method on one group of samples)."""

    def __init__(self, rows: Sequence[Row]) -> None:
        self.rows = rows

    @property
    def n(self) -> int:
        return len(self.rows)

    def __getitem__(self, key: str) -> float | None:
        return mean_of(self.rows, key)

    def median(self, key: str) -> float | None:
        return median_of(self.rows, key)

    def errors(self) -> int:
        return sum(1 for r in self.rows if as_number(r.get("ok")) == 0.0)

    def error_messages(self, top: int = 3) -> list[tuple[str, int]]:
        counts: dict[str, int] = {}
        for r in self.rows:
            msg = str(r.get("error") or "")
            if msg:
                short = msg.split(";")[0][:90]
                counts[short] = counts.get(short, 0) + 1
        return sorted(counts.items(), key=lambda kv: -kv[1])[:top]


def best_agent(rows: Sequence[Row], rounds: int = 3) -> str | None:
    """The agent with the highest success after ``rounds`` rounds alone (ties: the first)."""
    agents = group_by(method_rows(rows, AGENT_METHOD), "agent")
    scored = [(rate(v, f"success_r{rounds}") or 0.0, -i, k) for i, (k, v) in enumerate(agents.items())]
    return max(scored)[2] if scored else None
