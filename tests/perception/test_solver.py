"""The robust Levenberg-Marquardt solver of the primitive fits."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("open3d")
pytestmark = pytest.mark.perception

from gelato.perception.solver import robust_least_squares  # noqa: E402


def test_robust_solver_ignores_outliers() -> None:
    rng = np.random.default_rng(10)
    x = np.linspace(0, 1, 200)
    y = 0.3 + 2.0 * x + 0.001 * rng.normal(size=x.size)
    y[::10] += 0.5  # one point in ten is far off
    res = robust_least_squares(lambda p: p[0] + p[1] * x - y, np.zeros(2), f_scale=0.002)
    np.testing.assert_allclose(res.x, [0.3, 2.0], atol=5e-3)
    plain = np.polyfit(x, y, 1)[::-1]
    assert abs(plain[0] - 0.3) > 0.02  # least squares without the robust loss would be pulled off


def test_solver_reaches_the_least_squares_optimum_without_outliers() -> None:
    rng = np.random.default_rng(11)
    A = rng.normal(size=(100, 3))
    b = A @ [1.0, -2.0, 0.5] + 1e-4 * rng.normal(size=100)
    res = robust_least_squares(lambda p: A @ p - b, np.zeros(3), f_scale=1.0)  # scale >> residuals: ~L2
    np.testing.assert_allclose(res.x, np.linalg.lstsq(A, b, rcond=None)[0], atol=1e-6)
    assert res.evaluations <= 300


def test_solver_respects_its_budget_and_rejects_non_finite_steps() -> None:
    calls = []

    def fun(p: np.ndarray) -> np.ndarray:
        calls.append(1)
        return np.array([np.inf if p[0] > 1.0 else p[0] - 3.0])  # the optimum is out of the finite region

    res = robust_least_squares(fun, np.zeros(1), f_scale=0.1, max_evaluations=40)
    assert len(calls) <= 40 and np.isfinite(res.cost) and res.x[0] <= 1.0
