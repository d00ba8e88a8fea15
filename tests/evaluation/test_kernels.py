"""The two dynamic programmes against brute force over every coupling, on hand cases and properties."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from gelato.evaluation.kernels import discrete_frechet, dtw_cumulative


def _couplings(n: int, m: int) -> list[list[tuple[int, int]]]:
    """Every monotone path from (0, 0) to (n-1, m-1) with steps (1,0), (0,1), (1,1)."""
    paths: list[list[tuple[int, int]]] = []

    def walk(path: list[tuple[int, int]]) -> None:
        i, j = path[-1]
        if (i, j) == (n - 1, m - 1):
            paths.append(list(path))
            return
        for di, dj in ((1, 0), (0, 1), (1, 1)):
            if i + di < n and j + dj < m:
                walk([*path, (i + di, j + dj)])

    walk([(0, 0)])
    return paths


def _brute(P: np.ndarray, Q: np.ndarray) -> tuple[float, float]:
    c = np.linalg.norm(P[:, None, :] - Q[None, :, :], axis=2)
    costs = [[c[i, j] for i, j in path] for path in _couplings(len(P), len(Q))]
    return min(max(k) for k in costs), min(sum(k) for k in costs)


def test_hand_cases() -> None:
    P = np.array([[0.0], [1.0], [2.0]])
    assert discrete_frechet(P, P) == 0.0 and dtw_cumulative(P, P) == 0.0
    Q = P + 0.5  # every coupling pairs points at least 0.5 apart; the diagonal does exactly that
    assert discrete_frechet(P, Q) == pytest.approx(0.5)
    assert dtw_cumulative(P, Q) == pytest.approx(1.5)
    # a repeated point costs DTW nothing extra when warped onto its twin
    R = np.array([[0.0], [0.0], [1.0], [2.0]])
    assert dtw_cumulative(P, R) == pytest.approx(0.0) and discrete_frechet(P, R) == pytest.approx(0.0)
    # one point against a polyline: Fréchet is the farthest point, DTW the sum of distances
    one = np.array([[0.0, 0.0]])
    line = np.array([[3.0, 4.0], [0.0, 1.0]])
    assert discrete_frechet(one, line) == pytest.approx(5.0)
    assert dtw_cumulative(one, line) == pytest.approx(6.0)


@pytest.mark.parametrize(("n", "m", "d"), [(1, 4, 2), (3, 3, 1), (4, 5, 3), (5, 4, 4), (6, 6, 2)])
def test_matches_brute_force_over_every_coupling(n: int, m: int, d: int) -> None:
    rng = np.random.default_rng(n * 100 + m * 10 + d)
    for _ in range(5):
        P, Q = rng.normal(size=(n, d)), rng.normal(size=(m, d))
        frechet, dtw = _brute(P, Q)
        assert discrete_frechet(P, Q) == pytest.approx(frechet, rel=1e-12)
        assert dtw_cumulative(P, Q) == pytest.approx(dtw, rel=1e-12)


def test_properties_on_random_curves() -> None:
    rng = np.random.default_rng(7)
    for n, m in itertools.product((2, 7, 40), (3, 40)):
        P, Q = rng.normal(size=(n, 4)), rng.normal(size=(m, 4))
        f, w = discrete_frechet(P, Q), dtw_cumulative(P, Q)
        assert f == pytest.approx(discrete_frechet(Q, P)) and w == pytest.approx(dtw_cumulative(Q, P))
        ends = max(np.linalg.norm(P[0] - Q[0]), np.linalg.norm(P[-1] - Q[-1]))
        assert f >= ends - 1e-12  # every coupling pairs the first and the last points
        assert w >= f - 1e-12  # a sum of non-negative terms is at least its largest term
        if n == m:  # the diagonal is one coupling
            diag = np.linalg.norm(P - Q, axis=1)
            assert f <= diag.max() + 1e-12 and w <= diag.sum() + 1e-12
