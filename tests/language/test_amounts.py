"""Metric amounts: units to metres, percentages, factors."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.language.amounts import LENGTH_UNITS_M, find_amounts
from gelato.language.tokens import words_of


@pytest.mark.parametrize("unit", sorted(LENGTH_UNITS_M))
def test_every_unit_converts_to_metres(unit):
    rng = np.random.default_rng(len(unit))
    for value in rng.uniform(0.1, 100, 5).round(3):
        (a,) = find_amounts(words_of(f"by {value} {unit} please"))
        assert a.kind == "length" and a.value == pytest.approx(value * LENGTH_UNITS_M[unit])


@pytest.mark.parametrize(
    ("text", "kind", "value"),
    [("half a meter", "length", 0.5), ("a metre", "length", 1.0), ("twenty five centimetres", "length", 0.25),
     ("10cm", "length", 0.1), ("30%", "percent", 0.3), ("50 per cent", "percent", 0.5),
     ("twice", "factor", 2.0), ("3 times", "factor", 3.0), ("2x", "factor", 2.0), ("by half", "half", 0.5),
     ("0.3", "bare", 0.3), ("90 degrees", "angle", 90.0)],
)  # fmt: skip
def test_amount_forms(text, kind, value):
    amounts = find_amounts(words_of(text))
    assert [(a.kind, pytest.approx(a.value)) for a in amounts] == [(kind, value)]


def test_number_words_alone_are_not_amounts():
    assert find_amounts(words_of("the two bowls and the red one")) == []
