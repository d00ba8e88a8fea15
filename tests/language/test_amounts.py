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


@pytest.mark.parametrize(
    ("text", "value", "bound"),
    [("30 cm or more", 0.3, "min"), ("25cm or more", 0.25, "min"), ("0.3 m or further", 0.3, "min"),
     ("20 cm minimum", 0.2, "min"), ("20 cm at least", 0.2, "min"), ("10 cm or less", 0.1, "max"),
     ("10 cm at most", 0.1, "max"), ("5 cm max", 0.05, "max"), ("0.3 or less", 0.3, "max"),
     ("10 cm or so", 0.1, None), ("10 cm", 0.1, None)],
)  # fmt: skip
def test_a_bound_after_a_length_belongs_to_it(text, value, bound):
    words = words_of(f"keep {text} from the vase")
    (a,) = find_amounts(words)
    assert (a.value, a.bound) == (pytest.approx(value), bound)
    assert words[a.end - 1] == words_of(text)[-1]  # the span covers the bound, so "or" never splits


def test_only_lengths_take_a_trailing_bound():
    (a,) = find_amounts(words_of("go twice or more"))
    assert (a.kind, a.bound, a.end) == ("factor", None, 2)


@pytest.mark.parametrize(
    ("text", "kind", "value"),
    [("0.2 m/s", "speed", 0.2), ("15 cm/s", "speed", 0.15), ("150 mm/s", "speed", 0.15),
     ("20 cm per second", "speed", 0.2), ("half a meter per second", "speed", 0.5), ("0.3 mps", "speed", 0.3),
     ("3 seconds", "duration", 3.0), ("5 s", "duration", 5.0), ("2 min", "duration", 120.0),
     ("a second", "duration", 1.0), ("250 ms", "duration", 0.25)],
)  # fmt: skip
def test_speeds_and_durations(text, kind, value):
    (a,) = find_amounts(words_of(text))
    assert (a.kind, a.value, a.end) == (kind, pytest.approx(value), len(words_of(text)))


def test_min_after_a_length_is_still_a_bound():
    (a,) = find_amounts(words_of("30 cm min"))
    assert (a.kind, a.bound, a.end) == ("length", "min", 3)


@pytest.mark.parametrize(
    ("text", "value"),
    [("one metre twenty", 1.2), ("1 m 20 cm", 1.2), ("a metre fifty", 1.5), ("2 m 50", 2.5),
     ("a metre and a quarter", 1.25), ("one metre and a half", 1.5), ("one metre twenty five", 1.25)],
)  # fmt: skip
def test_metres_and_then_centimetres(text, value):
    assert [(a.kind, pytest.approx(a.value)) for a in find_amounts(words_of(text))] == [("length", value)]


@pytest.mark.parametrize(
    ("text", "amounts"),
    [("1 m 3 times", [("length", 1.0), ("factor", 3.0)]),  # a count after the metres: no centimetres
     ("1.5 m 20", [("length", 1.5), ("bare", 20.0)]),  # only whole metres take centimetres
     ("1 m 150", [("length", 1.0), ("bare", 150.0)])],
)  # fmt: skip
def test_what_is_no_metres_and_centimetres(text, amounts):
    assert [(a.kind, pytest.approx(a.value)) for a in find_amounts(words_of(text))] == amounts


def test_a_bound_after_an_angle_belongs_to_it():
    (a,) = find_amounts(words_of("ninety degrees or more"))
    assert (a.kind, a.value, a.bound, a.end) == ("angle", 90.0, "min", 4)


@pytest.mark.parametrize(
    ("text", "kind", "value"),
    [("by a quarter", "percent", 0.25), ("by a third", "percent", 1 / 3), ("by two thirds", "percent", 2 / 3),
     ("by a quarter of a metre", "length", 0.25)],
)  # fmt: skip
def test_a_fraction_after_by_is_a_relative_change(text, kind, value):
    assert [(a.kind, pytest.approx(a.value)) for a in find_amounts(words_of(text))] == [(kind, value)]


def test_a_fraction_without_by_is_no_amount():
    assert find_amounts(words_of("a quarter of the path")) == []
