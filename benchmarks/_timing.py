"""Timing shared by the benchmark scripts (run as ``python benchmarks/<name>.py``, which puts this folder
on the import path)."""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np


def median_time(fn: Callable[[], object], repeats: int, *, warm: bool = True) -> float:
    """Median wall seconds of ``repeats`` calls of ``fn``; with ``warm``, one untimed call first (compile,
    warm caches)."""
    if warm:
        fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))
