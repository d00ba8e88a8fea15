"""Regression check on the hand-written paraphrase sets (the benchmark prints the per-field scores)."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

DATA = Path(__file__).parent / "data"
_BENCHMARK = Path(__file__).resolve().parents[2] / "benchmarks" / "parser_accuracy.py"


def _benchmark():
    spec = importlib.util.spec_from_file_location("parser_accuracy", _BENCHMARK)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("parser_accuracy", module)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize(
    ("name", "size", "floor"),
    [
        ("paraphrases.json", 150, 0.95),
        ("paraphrases_heldout.json", 150, 0.9),
        ("paraphrases_blind.json", 80, 0.9),
    ],
)
def test_paraphrase_sets_stay_above_their_floor(name, size, floor):
    data = json.loads((DATA / name).read_text(encoding="utf-8"))
    report = _benchmark().score_cases(data)
    assert report.instructions >= size
    assert report.exact_rate >= floor, report.failures[:10]
    assert min(report.field_rates.values()) >= floor
