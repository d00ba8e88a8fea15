"""Regression check on the hand-written paraphrase sets (the benchmark prints the per-field scores)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tests.benchmark_modules import load_benchmark

DATA = Path(__file__).parent / "data"


def _benchmark() -> Any:
    return load_benchmark("parser_accuracy")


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


@pytest.mark.parametrize(
    "name",
    ["paraphrases.json", "paraphrases_heldout.json", "paraphrases_blind.json", "paraphrases_blind2.json"],
)
def test_paraphrase_sets_match_exactly(name):
    """Each set was fixed to 100 % after its first run; a new rule must not lose any of them."""
    report = _benchmark().score_cases(json.loads((DATA / name).read_text(encoding="utf-8")))
    assert report.exact_rate == 1.0, report.failures[:10]


# -- the DS.1-3 generators' phrasing families (gelato.datasets.phrasing), read back ------------------

_METRIC_VALUES = {"max_distance": (0.02, 0.08, 0.1), "min_distance": (0.15, 0.25, 0.5),
                  "amount": (0.03, 0.15), "within": (0.05, 0.2), "clearance": (0.03, 0.1)}  # fmt: skip
_FACTORS = {"slower": (0.5, 0.25, 0.7), "faster": (2.0, 3.0, 1.3)}
_GLOBAL = {("cartesian", "plain"), ("cartesian", "amount"), ("speed", "global"), ("speed", "global_factor")}


def _records(target):
    """One record per (type, direction, variant) of the phrasing table and per intensity it can say."""
    from gelato.datasets.phrasing import TEMPLATES

    out = []
    for (kind, direction, variant), templates in TEMPLATES.items():
        graded = any("{cmp}" in t or "{adv}" in t for t in templates)
        for intensity in (0.7, 1.0, 1.5) if graded and variant in ("plain", "targeted", "global") else (1.0,):
            r = {"type": kind, "intensity": intensity}
            if kind not in ("above", "below"):
                r["direction"] = direction
            if (kind, variant) not in _GLOBAL:
                r["target"] = target
            for key, values in _METRIC_VALUES.items():
                if variant == key:
                    r[key] = values[len(out) % len(values)]
            if variant in ("factor", "global_factor"):
                r["factor"] = _FACTORS[direction][len(out) % 3]
            out.append(r)
    return out


def test_every_generator_phrasing_reads_back(kitchen):
    from gelato.datasets.phrasing import dress, render
    from gelato.evaluation.parser_match import match_constraints
    from gelato.language import parse_instruction

    rng = np.random.default_rng(2024)
    misses = []
    for record in _records("vase"):
        for _ in range(12):
            text = dress(rng, render(rng, record, None))
            if not match_constraints(parse_instruction(text, kitchen)["constraints"], [record])["exact"]:
                misses.append(text)
    assert not misses, misses[:10]


def test_generator_phrasings_joined_into_one_sentence_read_back(kitchen):
    from gelato.datasets.household_dataset import CONNECTIVES
    from gelato.datasets.phrasing import render
    from gelato.evaluation.parser_match import match_constraints
    from gelato.language import parse_instruction

    rng = np.random.default_rng(7)
    first, second = _records("vase"), _records("red bowl")
    misses = []
    for _ in range(600):
        a, b = first[int(rng.integers(len(first)))], second[int(rng.integers(len(second)))]
        connective = CONNECTIVES[int(rng.integers(len(CONNECTIVES)))][0]
        text = render(rng, a, None) + connective + render(rng, b, None)
        if not match_constraints(parse_instruction(text, kitchen)["constraints"], [a, b])["exact"]:
            misses.append(text)
    assert not misses, misses[:10]
