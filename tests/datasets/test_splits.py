"""Train / validation / test splits."""

from __future__ import annotations

from collections import Counter

import pytest

from gelato.datasets.splits import assign_splits, split_counts
from gelato.errors import ValidationError


def test_latte_counts_are_reproduced():
    assert split_counts(96_718) == {"train": 67_702, "val": 9_672, "test": 19_344}


@pytest.mark.parametrize("n", [0, 1, 2, 7, 10, 99, 1000, 12_345])
def test_counts_add_up_and_follow_70_20_10(n):
    counts = split_counts(n)
    assert sum(counts.values()) == n
    assert abs(counts["test"] - 0.2 * n) < 1 and abs(counts["val"] - 0.1 * n) < 1.5


@pytest.mark.parametrize("n", [1, 13, 500])
def test_assignment_matches_counts_and_is_seeded(n):
    names = assign_splits(n, 42)
    assert Counter(names) == {k: v for k, v in split_counts(n).items() if v}
    assert names == assign_splits(n, 42)
    if n > 100:
        assert names != assign_splits(n, 43)


def test_bad_arguments():
    with pytest.raises(ValidationError):
        split_counts(-1)
    with pytest.raises(ValidationError):
        assign_splits(5, -2)
