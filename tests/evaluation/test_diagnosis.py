"""Diagnosis of infeasible samples: conflicts read in the expected constraints' indices, and the rows."""

from __future__ import annotations

from pathlib import Path

from gelato.agents import ReshapeResult, observe
from gelato.datasets import load_dataset
from gelato.evaluation import EvalSettings, SampleCase
from gelato.evaluation.diagnosis import conflict_string, diagnosis_columns, expected_groups, map_conflicts
from gelato.evaluation.methods import METHODS, REPORTS_CONFLICTS, _diagnosis

LEFT = {"type": "cartesian", "direction": "left", "intensity": 1.0}
RIGHT = {"type": "cartesian", "direction": "right", "intensity": 0.7}
SLOW = {"type": "speed", "direction": "slower", "target": "vase", "intensity": 1.0}
EXPECTED = [LEFT, SLOW, RIGHT]
GROUPS = expected_groups({"feasible": False, "conflicts": [{"constraints": [2, 0], "reason": "r"}]})


def test_groups_and_strings() -> None:
    assert GROUPS == [(0, 2)]
    assert expected_groups({"constraints": [LEFT], "feasible": True}) == []
    assert conflict_string([(0, 2), (1,)]) == "0+2;1" and conflict_string([(None, 1)]) == "?+1"
    assert conflict_string([]) == ""


def test_conflicts_are_read_through_the_parser_pairing() -> None:
    parsed = [dict(SLOW, text="slow"), dict(RIGHT), dict(LEFT, order=2)]  # the parser's own order
    assert map_conflicts([{"constraints": [2, 1], "reason": "x"}], parsed, EXPECTED) == [(0, 2)]
    extra = [*parsed, {"type": "above", "direction": "up", "target": "vase", "intensity": 1.0}]
    assert map_conflicts([{"constraints": [3, 1]}], extra, EXPECTED) == [(2, None)]


def test_diagnosed_needs_failure_and_one_whole_group() -> None:
    parsed = [dict(SLOW), dict(RIGHT), dict(LEFT)]

    def cols(success, reported, feasible=False):
        return diagnosis_columns(feasible, GROUPS, success, reported, parsed, EXPECTED)

    assert cols(False, [{"constraints": [2, 1]}]) == {"conflicts": "0+2", "n_conflicts": 1, "diagnosed": True}
    assert cols(False, [{"constraints": [0, 1]}, {"constraints": [1, 2]}])["diagnosed"] is True
    assert cols(True, [{"constraints": [2, 1]}])["diagnosed"] is False  # said it succeeded
    assert cols(False, [{"constraints": [2]}])["diagnosed"] is False  # part of the group only
    assert cols(False, [{"constraints": [0, 1, 2]}])["diagnosed"] is False  # more than the group
    assert cols(False, [])["diagnosed"] is False  # fell short without naming anything
    feasible = cols(False, [{"constraints": [2, 1]}], feasible=True)
    assert feasible["diagnosed"] == "" and feasible["n_conflicts"] == 1  # a false alarm, counted


def _case(folder: Path, index: int) -> SampleCase:
    _, samples = load_dataset(folder)
    return SampleCase(list(samples)[index], EvalSettings(methods=("copy",), kind="ds2"))


def _result(case: SampleCase, constraints, conflicts) -> ReshapeResult:
    verdict = observe(case.original, case.original, case.sample.scene, constraints)
    w = case.original
    return ReshapeResult(w, w, tuple(constraints), (), verdict, conflicts=tuple(conflicts))


def test_rows_of_a_hand_made_result(ds2_mixed_dir: Path) -> None:
    case = _case(ds2_mixed_dir, 3)
    assert case.feasible is False and case.conflict_groups == [(0, 1)]
    base = case.base_row("gelato")
    assert base["feasible"] is False and base["expected_conflicts"] == "0+1"
    parsed = [dict(c, text="") for c in reversed(case.expected)]  # a parser that swapped the clauses
    result = _result(case, parsed, [{"constraints": [1, 0], "reason": "cannot be above and below"}])
    assert not result.success  # provably: the original cannot pass both either
    assert _diagnosis(case, result) == {"conflicts": "0+1", "n_conflicts": 1, "diagnosed": True}
    assert _diagnosis(case, _result(case, parsed, []))["diagnosed"] is False
    feasible = _case(ds2_mixed_dir, 0)
    assert feasible.feasible is True and feasible.base_row("copy")["expected_conflicts"] == ""
    assert _diagnosis(feasible, _result(feasible, feasible.expected, []))["diagnosed"] == ""


def test_methods_that_cannot_report_conflicts_have_no_diagnosis(ds2_mixed_dir: Path) -> None:
    case = _case(ds2_mixed_dir, 3)
    settings = EvalSettings(methods=("extract", "copy"), kind="ds2")
    for name in ("extract", "copy", "once"):
        assert name not in REPORTS_CONFLICTS
        (row,) = METHODS[name](case, settings)
        assert "diagnosed" not in row and row["feasible"] is False and not row["success"]
