"""Did a method diagnose a sample that cannot be done? Its verdict, its conflicts, the expected proofs.

A DS.2/3 sample built so that its constraints cannot all hold has ``expected.feasible = false`` and
``expected.conflicts`` — groups of indices into ``expected.constraints`` that provably cannot hold
together. A method that reports conflicts (the whole system: ``result.conflicts``, each
``{"constraints": [indices into result.constraints], "reason"}``) **diagnoses** the sample when

* it says it failed (``success`` false), and
* one of its conflicts, read in the expected constraints' indices, is exactly one expected group.

The method's constraints are its parser's output, so its indices are translated with the parser
match's pairing (:func:`gelato.evaluation.parser_match.pair_constraints`); a parsed constraint with no
expected partner makes that conflict name nothing expected.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from gelato.evaluation.parser_match import pair_constraints

__all__ = ["conflict_string", "diagnosis_columns", "expected_groups", "map_conflicts"]

Group = tuple[int, ...]  #: sorted constraint indices
Row = dict[str, Any]


def expected_groups(expected: Mapping[str, Any]) -> list[Group]:
    """The sorted index groups of ``expected.conflicts`` (empty for a feasible sample)."""
    return [tuple(sorted(int(i) for i in c.get("constraints", []))) for c in expected.get("conflicts") or []]


def map_conflicts(
    reported: Sequence[Mapping[str, Any]],
    result_constraints: Sequence[Mapping[str, Any]],
    expected_constraints: Sequence[Mapping[str, Any]],
) -> list[tuple[int | None, ...]]:
    """Each reported conflict's constraints as expected indices (None: no expected partner), sorted."""
    pairing = pair_constraints(result_constraints, expected_constraints)
    out = []
    for c in reported:
        mapped = {pairing.get(int(i)) for i in c.get("constraints", [])}
        out.append(tuple(sorted(mapped, key=lambda i: (i is None, i if i is not None else 0))))
    return out


def conflict_string(groups: Sequence[Sequence[int | str | None]]) -> str:
    """Groups as one compact cell, ``"0+2;1"`` (an index with no expected partner is ``?``)."""
    return ";".join("+".join("?" if i is None else str(i) for i in g) for g in groups)


def diagnosis_columns(
    feasible: bool | None,
    groups: Sequence[Group],
    success: bool,
    reported: Sequence[Mapping[str, Any]],
    result_constraints: Sequence[Mapping[str, Any]],
    expected_constraints: Sequence[Mapping[str, Any]],
) -> Row:
    """The result-row columns of a method that can report conflicts.

    Returns:
        ``conflicts`` (the reported ones in expected indices, :func:`conflict_string`), ``n_conflicts``,
        and ``diagnosed`` — a bool on an infeasible sample, ``""`` otherwise (not applicable).
    """
    mapped = map_conflicts(reported, result_constraints, expected_constraints)
    row: Row = {"conflicts": conflict_string(mapped), "n_conflicts": len(mapped), "diagnosed": ""}
    if feasible is False:
        wanted = {tuple(g) for g in groups}
        row["diagnosed"] = bool(not success and any(m in wanted for m in mapped))
    return row
