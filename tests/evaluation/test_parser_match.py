"""Field-by-field agreement of parsed with expected constraints."""

from __future__ import annotations

import itertools

from gelato.evaluation.parser_match import MATCH_FIELDS, match_constraints, pair_constraints

A = {"type": "distance", "direction": "closer", "target": "red bowl", "intensity": 1.5, "text": "x"}
B = {"type": "speed", "direction": "slower", "target": "vase", "intensity": 1.0, "factor": 0.5}
C = {"type": "above", "direction": "up", "target": "table", "intensity": 1.0}


def test_exact_match_ignores_text_order_and_importance() -> None:
    parsed = [dict(B, importance=1.5, order=0), dict(A, text="other"), {"type": "above", "target": "table"}]
    m = match_constraints(parsed, [A, B, C])
    assert m["exact"] and m["count"] and all(m[f] == 3 for f in MATCH_FIELDS)


def test_each_field_fails_alone() -> None:
    for field, value in [("direction", "farther"), ("target", "blue bowl"), ("intensity", 0.7)]:
        m = match_constraints([dict(A, **{field: value})], [A])
        assert not m["exact"] and m[field] == 0
        assert all(m[f] == 1 for f in MATCH_FIELDS if f != field)
    m = match_constraints([dict(B, factor=0.6)], [B])
    assert m["metric"] == 0 and m["type"] == 1
    m = match_constraints([{k: v for k, v in B.items() if k != "factor"}], [B])
    assert m["metric"] == 0


def test_missing_and_extra_constraints() -> None:
    m = match_constraints([A], [A, B])
    assert not m["count"] and not m["exact"] and m["type"] == 1 and m["n_expected"] == 2
    m = match_constraints([A, B], [A])
    assert not m["count"] and not m["exact"] and m["type"] == 1
    m = match_constraints([], [A])
    assert all(m[f] == 0 for f in MATCH_FIELDS)


def test_pairing_does_not_depend_on_the_order() -> None:
    expected = [A, B, C]
    wrong = dict(C, target="shelf")
    for perm in itertools.permutations([A, B, wrong]):
        m = match_constraints(list(perm), expected)
        assert m["type"] == 3 and m["target"] == 2 and not m["exact"]


def test_pair_constraints_names_each_partner() -> None:
    assert pair_constraints([C, dict(A, intensity=0.7), B], [A, B, C]) == {0: 2, 1: 0, 2: 1}
    assert pair_constraints([A, C, B], [B]) == {2: 0}  # the rest have no partner
    assert pair_constraints([], [A]) == {}
