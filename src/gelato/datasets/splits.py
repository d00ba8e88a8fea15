"""Train / validation / test splits: LaTTe's 70 / 20 / 10 rule (test 20 %, validation 10 %).

LaTTe split its filtered samples in two steps (test first, then validation out of the rest), rounding
each held-out part up. For its 96,718 samples that gives 67,702 train / 19,344 test / 9,672 validation,
and :func:`split_counts` reproduces exactly those numbers. Which sample goes where is a seeded
permutation (seed 42 by default, as in LaTTe), independent of the generation seed.
"""

from __future__ import annotations

import math

import numpy as np

from gelato.errors import ValidationError

__all__ = ["SPLITS", "TEST_FRACTION", "VALIDATION_FRACTION", "assign_splits", "split_counts"]

#: split names in the order of ``manifest.json``'s ``counts``.
SPLITS = ("train", "val", "test")
#: share of all samples held out for testing.
TEST_FRACTION = 0.2
#: share of all samples held out for validation (taken from what the test split left).
VALIDATION_FRACTION = 0.1


def split_counts(n: int) -> dict[str, int]:
    """``{"train", "val", "test"}`` sample counts for ``n`` samples.

    ``n_test = ceil(0.2 n)``, ``n_val = ceil(0.1 / 0.8 · (n − n_test))``, the rest is train.
    """
    if n < 0:
        raise ValidationError(f"a dataset cannot have {n} samples")
    n_test = math.ceil(TEST_FRACTION * n - 1e-9)
    rest = n - n_test
    n_val = math.ceil(VALIDATION_FRACTION / (1.0 - TEST_FRACTION) * rest - 1e-9)
    return {"train": rest - n_val, "val": n_val, "test": n_test}


def assign_splits(n: int, split_seed: int = 42) -> list[str]:
    """The split name of each of ``n`` samples, in sample order.

    A permutation of the sample indices (numpy's legacy ``RandomState(split_seed)``, the generator
    LaTTe's splitting used) sends its first ``n_test`` entries to test, the next ``n_val`` to
    validation, the rest to train.
    """
    if split_seed < 0:
        raise ValidationError(f"the split seed must be a non-negative integer, got {split_seed}")
    counts = split_counts(n)
    order = np.random.RandomState(split_seed).permutation(n)
    names = np.empty(n, dtype=object)
    names[order[: counts["test"]]] = "test"
    names[order[counts["test"] : counts["test"] + counts["val"]]] = "val"
    names[order[counts["test"] + counts["val"] :]] = "train"
    return [str(s) for s in names]
