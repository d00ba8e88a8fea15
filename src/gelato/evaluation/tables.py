"""The pieces every report section is built from: number formats, markdown tables, method keys.

A section is a list of markdown lines; its tables run over the methods found in the result rows
(:func:`_method_keys`) or over the baselines compared side by side (:data:`_BASELINES`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from gelato.evaluation.aggregate import AGENT_METHOD, rate

__all__ = ["NOT_APPLICABLE", "Row", "fmt_diagnosis", "fmt_num", "fmt_pct", "table"]

Row = dict[str, Any]

_BASELINES = ("gelato", "point-based", "once", "extract", "copy")


def fmt_pct(value: float | None) -> str:
    return "–" if value is None else f"{100.0 * value:.1f} %"


NOT_APPLICABLE = "—"  #: a method that cannot report conflicts has no diagnosis rate


def fmt_diagnosis(rows: Sequence[Mapping[str, Any]]) -> str:
    """The diagnosis rate of rows of infeasible samples; :data:`NOT_APPLICABLE` when none has one."""
    value = rate(rows, "diagnosed")
    return NOT_APPLICABLE if value is None and rows else fmt_pct(value)


def fmt_num(value: float | None, *, digits: int = 3, scale: float = 1.0) -> str:
    return "–" if value is None else f"{value * scale:.{digits}g}"


def table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    """A markdown table, followed by an empty line."""
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return [*out, ""]


def _method_keys(rows: Sequence[Row]) -> list[tuple[str, str | None]]:
    keys: list[tuple[str, str | None]] = []
    for r in rows:
        m = str(r.get("method"))
        key = (m, str(r.get("agent"))) if m == AGENT_METHOD else (m, None)
        if m != "parser" and key not in keys:
            keys.append(key)
    return keys
