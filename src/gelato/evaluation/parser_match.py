"""How well the parser recovered a sample's intended constraints, field by field.

Each expected constraint is paired with one parsed constraint (greedily, the pair that agrees on the
most fields first; a parsed constraint serves at most one expected one). A field matches when the
pair agrees on it exactly:

========== ==========================================================================
type       the constraint type
direction  the direction word (``above``/``below`` without one mean ``up``/``down``)
target     the exact scene object name (both None for a global constraint)
intensity  equal within 1e-6
metric     every metric field (``min_distance`` ... ``clearance``) absent on both or equal
========== ==========================================================================

An expected constraint with no partner fails every field. ``count`` says whether the parser found as
many constraints as expected; ``exact`` whether the sample matched on every field of every constraint
and the count. :func:`pair_constraints` gives the pairing itself (which parsed constraint stands for
which expected one), e.g. to read a method's conflicts in the expected constraints' indices.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

__all__ = ["MATCH_FIELDS", "METRIC_FIELDS", "field_agreement", "match_constraints", "pair_constraints"]

MATCH_FIELDS: tuple[str, ...] = ("type", "direction", "target", "intensity", "metric")
METRIC_FIELDS: tuple[str, ...] = ("min_distance", "max_distance", "amount", "factor", "within", "clearance")
_DEFAULT_DIRECTION = {"above": "up", "below": "down"}


def _same_number(a: Any, b: Any) -> bool:
    if a is None or b is None:
        return a is None and b is None
    return abs(float(a) - float(b)) <= 1e-6 * max(1.0, abs(float(a)))


def _direction(record: Mapping[str, Any]) -> Any:
    return record.get("direction") or _DEFAULT_DIRECTION.get(str(record.get("type")))


def field_agreement(expected: Mapping[str, Any], parsed: Mapping[str, Any]) -> dict[str, bool]:
    """Per field of :data:`MATCH_FIELDS`, whether ``parsed`` agrees with ``expected``."""
    return {
        "type": expected.get("type") == parsed.get("type"),
        "direction": _direction(expected) == _direction(parsed),
        "target": (expected.get("target") or None) == (parsed.get("target") or None),
        "intensity": _same_number(expected.get("intensity", 1.0), parsed.get("intensity", 1.0)),
        "metric": all(_same_number(expected.get(k), parsed.get(k)) for k in METRIC_FIELDS),
    }


def _pairs(
    parsed: Sequence[Mapping[str, Any]], expected: Sequence[Mapping[str, Any]]
) -> list[tuple[int, int, dict[str, bool]]]:
    """``(expected index, parsed index, field agreement)`` of the greedy pairing, best pairs first."""
    scores = [
        (sum(agree.values()) + 4 * agree["type"], i, j, agree)
        for i, e in enumerate(expected)
        for j, p in enumerate(parsed)
        for agree in [field_agreement(e, p)]
    ]
    scores.sort(key=lambda s: (-s[0], s[1], s[2]))
    used_e: set[int] = set()
    used_p: set[int] = set()
    out = []
    for _, i, j, agree in scores:
        if i in used_e or j in used_p:
            continue
        used_e.add(i)
        used_p.add(j)
        out.append((i, j, agree))
    return out


def pair_constraints(
    parsed: Sequence[Mapping[str, Any]], expected: Sequence[Mapping[str, Any]]
) -> dict[int, int]:
    """The expected constraint each parsed one is paired with: ``{parsed index: expected index}``.

    The pairing of :func:`match_constraints` (greedy, most agreeing fields first, the type weighing
    most); a parsed constraint without a partner is absent.
    """
    return {j: i for i, j, _ in _pairs(parsed, expected)}


def match_constraints(
    parsed: Sequence[Mapping[str, Any]], expected: Sequence[Mapping[str, Any]]
) -> dict[str, Any]:
    """Field-by-field agreement of ``parsed`` with ``expected`` constraints.

    Returns:
        ``{"n_expected", "n_parsed", "count": bool, "exact": bool}`` and, for each field of
        :data:`MATCH_FIELDS`, ``"<field>": k`` — the number of expected constraints whose partner
        agrees on that field (``0 .. n_expected``).
    """
    hits = dict.fromkeys(MATCH_FIELDS, 0)
    for _, _, agree in _pairs(parsed, expected):
        for name, ok in agree.items():
            hits[name] += int(ok)
    n_e, n_p = len(expected), len(parsed)
    count = n_e == n_p
    exact = count and all(hits[name] == n_e for name in MATCH_FIELDS)
    return {"n_expected": n_e, "n_parsed": n_p, "count": count, "exact": exact, **hits}
