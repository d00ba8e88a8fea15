"""Check.violation: how far a failing check is from passing, read off its rule."""

from __future__ import annotations

import math

import pytest

from gelato.agents.verdict import Check


def check(rule: str, before: float, after: float, threshold: float, passed: bool = False) -> Check:
    return Check(0, "x", passed, "m", before, after, threshold, rule)


@pytest.mark.parametrize(
    ("rule", "before", "after", "threshold", "expected"),
    [
        ("after >= threshold", 0.0, 0.01, 0.03, 0.02),
        ("after >= threshold - 0.005", 0.0, 0.01, 0.03, 0.02),
        ("after <= threshold + 0.005", 0.0, 0.3, 0.05, 0.25),
        ("before - after >= threshold", 0.3, 0.29, 0.02, 0.01),
        ("after - before >= threshold", 0.1, 0.105, 0.02, 0.015),
        ("after / before <= 1 - threshold", 0.2, 0.19, 0.15, 0.1),
        ("after / before >= 1 + threshold", 0.2, 0.2, 0.15, 0.15),
        ("|after - threshold| <= 0.01", 0.0, 0.13, 0.1, 0.02),
    ],
)
def test_violation_follows_the_rule(
    rule: str, before: float, after: float, threshold: float, expected: float
) -> None:
    assert check(rule, before, after, threshold).violation == pytest.approx(expected)


def test_a_passing_check_has_no_violation_and_nothing_measured_counts_one() -> None:
    assert check("after >= threshold", 0.0, 0.0, 1.0, passed=True).violation == 0.0
    assert check("after >= threshold", math.nan, math.nan, 0.02).violation == 1.0
