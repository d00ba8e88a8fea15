"""A small robust Levenberg-Marquardt solver for the primitive fits (a handful of parameters).

It minimises the soft-L1 cost of residuals ``r(x)`` (metres) with scale ``f``,

    C(x) = sum_i f^2 rho(r_i^2 / f^2),   rho(z) = 2 (sqrt(1 + z) - 1),

by iteratively reweighted Gauss-Newton steps with Levenberg-Marquardt damping:

    (J^T W J + lambda diag(J^T W J)) delta = -J^T W r,
    W = diag(rho'(r_i^2 / f^2)) = diag(1 / sqrt(1 + r_i^2 / f^2)),

``J`` by forward differences. It replaces ``scipy.optimize.least_squares`` here because that solver
runs an SVD every iteration, and multi-threaded LAPACK on a busy two-core machine makes each such SVD
a hundred times slower than the few microseconds the 9 x 9 normal equations below need.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["SolverResult", "robust_least_squares"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SolverResult:
    """Solution ``x``, its cost ``C(x)``, and the residual evaluations used."""

    x: FloatArray
    cost: float
    evaluations: int


def _cost(r: FloatArray, f: float) -> float:
    return float(np.sum(2.0 * f * f * (np.sqrt(1.0 + (r / f) ** 2) - 1.0)))


def robust_least_squares(
    fun: Callable[[FloatArray], FloatArray],
    x0: FloatArray,
    *,
    f_scale: float,
    steps: FloatArray | float = 1e-6,
    max_evaluations: int = 300,
    tolerance: float = 1e-7,
) -> SolverResult:
    """Minimise the soft-L1 cost of ``fun(x)`` (see the module docstring) from ``x0``.

    Args:
        fun: residuals ``(M,)`` of parameters ``(P,)``.
        x0: ``(P,)`` start.
        f_scale: residual scale of the soft-L1 loss (same unit as the residuals).
        steps: forward-difference step per parameter (scalar or ``(P,)``).
        max_evaluations: budget of calls to ``fun``.
        tolerance: stop when a step changes the cost by less than this fraction.
    """
    x = np.asarray(x0, dtype=np.float64).copy()
    h = np.broadcast_to(np.asarray(steps, dtype=np.float64), x.shape)
    r = fun(x)
    cost = _cost(r, f_scale)
    evaluations = 1
    lam = 1e-3
    eye = np.eye(x.size)
    while evaluations + x.size + 1 <= max_evaluations:
        J = np.empty((r.size, x.size))
        for j in range(x.size):
            xj = x.copy()
            xj[j] += h[j]
            J[:, j] = (fun(xj) - r) / h[j]
        evaluations += x.size
        w = 1.0 / np.sqrt(1.0 + (r / f_scale) ** 2)
        A = J.T @ (J * w[:, None])
        g = J.T @ (w * r)
        improved = converged = False
        while evaluations < max_evaluations:
            try:
                delta = np.linalg.solve(A + lam * (np.diag(np.diag(A)) + 1e-12 * eye), -g)
            except np.linalg.LinAlgError:
                lam *= 10.0
                continue
            r_new = fun(x + delta)
            evaluations += 1
            cost_new = _cost(r_new, f_scale) if np.all(np.isfinite(r_new)) else np.inf
            if cost_new < cost:
                converged = cost - cost_new <= tolerance * max(cost, 1e-30)
                x, r, cost = x + delta, r_new, cost_new
                lam = max(lam / 3.0, 1e-9)
                improved = True
                break
            lam *= 4.0
            if lam > 1e8:
                break
        if not improved or converged:
            break
    return SolverResult(x, cost, evaluations)
