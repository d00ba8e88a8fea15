"""Compiled hot loops of the evaluation: the two dynamic programmes over trajectory pairs.

Both take two polylines ``P (n, d)`` and ``Q (m, d)`` (any dimension ``d``: xyz, speed, or the 4-D
``[x, y, z, v]`` rows of LaTTe's metrics) and the Euclidean distance ``c(i, j) = |P_i − Q_j|``.

* **Discrete Fréchet distance** (Eiter & Mannila's coupling measure): the smallest, over all
  monotone couplings of the two sequences, of the largest coupled distance::

      F(0, 0) = c(0, 0)
      F(i, j) = max(c(i, j), min(F(i−1, j), F(i−1, j−1), F(i, j−1)))

* **Cumulative dynamic time warping**: the smallest, over all monotone warping paths from
  ``(0, 0)`` to ``(n−1, m−1)``, of the *sum* of the distances along the path (not normalised by its
  length, as LaTTe reports it)::

      D(0, 0) = c(0, 0)
      D(i, j) = c(i, j) + min(D(i−1, j), D(i−1, j−1), D(i, j−1))

Each runs in ``O(n m)`` time and ``O(m)`` memory (one row of the table at a time).
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = ["discrete_frechet", "dtw_cumulative"]


@njit(cache=True, inline="always")
def _dist(P: NDArray[np.float64], Q: NDArray[np.float64], i: int, j: int) -> float:
    s = 0.0
    for k in range(P.shape[1]):
        t = P[i, k] - Q[j, k]
        s += t * t
    return float(np.sqrt(s))


@njit(cache=True)
def discrete_frechet(P: NDArray[np.float64], Q: NDArray[np.float64]) -> float:
    """Discrete Fréchet distance between ``P (n, d)`` and ``Q (m, d)`` (same units as the points)."""
    n, m = P.shape[0], Q.shape[0]
    prev = np.empty(m)
    cur = np.empty(m)
    for i in range(n):
        for j in range(m):
            c = _dist(P, Q, i, j)
            if i == 0 and j == 0:
                best = c
            elif i == 0:
                best = max(c, cur[j - 1])
            elif j == 0:
                best = max(c, prev[0])
            else:
                best = max(c, min(prev[j], prev[j - 1], cur[j - 1]))
            cur[j] = best
        prev, cur = cur, prev
    return float(prev[m - 1])


@njit(cache=True)
def dtw_cumulative(P: NDArray[np.float64], Q: NDArray[np.float64]) -> float:
    """Sum of the distances along the cheapest monotone warping path between ``P (n, d)`` and ``Q (m, d)``."""
    n, m = P.shape[0], Q.shape[0]
    prev = np.empty(m)
    cur = np.empty(m)
    for i in range(n):
        for j in range(m):
            c = _dist(P, Q, i, j)
            if i == 0 and j == 0:
                cur[j] = c
            elif i == 0:
                cur[j] = c + cur[j - 1]
            elif j == 0:
                cur[j] = c + prev[0]
            else:
                cur[j] = c + min(prev[j], prev[j - 1], cur[j - 1])
        prev, cur = cur, prev
    return float(prev[m - 1])
