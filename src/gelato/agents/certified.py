"""The certified final stage: the smallest smooth change of an attempt that passes every check.

When no agent's attempt passes the observer, this stage solves for a change ``x`` of the attempt ``A``
(positions and speeds of every waypoint) by sequential convex programming, in the spirit of TrajOpt:
at the current path ``P_k`` each check of the observer is written as linear conditions on the step
``delta`` (:mod:`gelato.agents.linear`), and the quadratic programme

    minimise   sum_i |y_i|^2 + lambda |D2 y|^2 + mu |v change|^2 + nu |D1 v change|^2,  y = P_k + delta - A
    subject to l <= C delta <= u,  |delta| <= trust

is solved with OSQP. ``D2`` and ``D1`` are the second and first differences along the path, so the
change is the smallest *smooth* one. Signed distances and normals of the exact primitives give the
safety rows (``sd + n . delta >= margin``), which are conservative because a convex solid's signed
distance lies above its tangent planes. The new path ``P_k + delta`` is judged by the observer, which
keeps the final word; the loop stops at the first path it accepts, or after ``iterations`` steps.

Before any step the conditions whose linearisation is exact (Cartesian shifts, speeds on a path that
cannot move, the fixed start, unchanged positions or speeds) are solved alone: when OSQP finds them
infeasible, its certificate ``y`` (``A^T y = 0`` with ``u^T y_+ - l^T y_- < 0``) names the rows that
contradict each other, and so the constraints that cannot hold together — a proof, not a guess.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import osqp
import scipy.sparse as sp
from numpy.typing import NDArray

from gelato.agents.linear import LinearSystem, build_system
from gelato.agents.strategies import AgentContext, Attempt
from gelato.agents.verdict import Verdict
from gelato.errors import ValidationError
from gelato.trajectory import Trajectory

__all__ = ["CertifyConfig", "CertifyOutcome", "certify", "prove_linear_conflicts"]

logger = logging.getLogger(__name__)

Array = NDArray[np.float64]

AGENT_NAME = "certified"


@dataclass(frozen=True)
class CertifyConfig:
    """Options of the certified stage.

    Attributes:
        iterations: convex steps at most (each one QP and one verdict).
        smoothness_weight: ``lambda``, weight of the squared second differences of the position change
            (dimensionless; 1 weighs a 1 mm kink like a 1 mm displacement).
        speed_weight: ``mu``, weight of the squared speed change, per (m/s)^2 against m^2.
        speed_smoothness_weight: ``nu``, weight of the squared first differences of the speed change.
        trust_m: no coordinate of a waypoint moves more than this in one step, metres (the region where
            the linear conditions are trusted).
        buffer_m: metric bounds are aimed at from this far inside, metres.
        buffer_fraction: ratio bounds (speed change, factor) are aimed at from this far inside.
        activation_m: safety rows are written for waypoints and segment samples closer than
            ``margin + activation_m + trust_m`` to an object.
        enabled: run the stage at all.
    """

    iterations: int = 8
    smoothness_weight: float = 40.0
    speed_weight: float = 1.0
    speed_smoothness_weight: float = 4.0
    trust_m: float = 0.08
    buffer_m: float = 0.002
    buffer_fraction: float = 0.01
    activation_m: float = 0.01
    enabled: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.iterations, int) or self.iterations < 0:
            raise ValidationError(f"CertifyConfig.iterations must be a whole number >= 0, got {self.iterations!r}")
        for name in ("smoothness_weight", "speed_weight", "speed_smoothness_weight", "trust_m"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0.0):
                raise ValidationError(f"CertifyConfig.{name} must be a positive number, got {value!r}")
        for name in ("buffer_m", "buffer_fraction", "activation_m"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0.0):
                raise ValidationError(f"CertifyConfig.{name} must be a number >= 0, got {value!r}")


@dataclass(frozen=True)
class CertifyOutcome:
    """What the certified stage did.

    Attributes:
        attempt: its best path as an :class:`Attempt` of the agent ``"certified"`` (None when it did
            not run a step, e.g. because a conflict was proved).
        conflicts: the conflicts it proved, ``{"constraints": [...], "reason": ..., "with": [...]}``.
        steps: convex steps taken.
        elapsed_s: wall time, seconds.
    """

    attempt: Attempt | None
    conflicts: tuple[dict[str, Any], ...]
    steps: int
    elapsed_s: float

    @property
    def success(self) -> bool:
        return self.attempt is not None and self.attempt.success


def _objective(n: int, cfg: CertifyConfig) -> sp.csc_matrix:
    """``Q (4N, 4N)`` of the cost ``1/2 y^T Q y`` over ``y = [x0 y0 z0 v0 x1 ...]`` (see the module)."""
    eye = sp.identity(n, format="csr")
    d2 = sp.diags([1.0, -2.0, 1.0], [0, 1, 2], shape=(max(n - 2, 0), n), format="csr")
    d1 = sp.diags([-1.0, 1.0], [0, 1], shape=(max(n - 1, 0), n), format="csr")
    pos = 2.0 * (eye + cfg.smoothness_weight * (d2.T @ d2))
    spd = 2.0 * (cfg.speed_weight * eye + cfg.speed_smoothness_weight * (d1.T @ d1))
    blocks = sp.block_diag([pos, pos, pos, spd], format="csr")
    # reorder from [x.., y.., z.., v..] to interleaved [x0 y0 z0 v0 x1 ...]
    perm = np.arange(4 * n).reshape(4, n).T.reshape(-1)
    return sp.csc_matrix(blocks[perm][:, perm])


def _solve_qp(
    q_matrix: sp.csc_matrix, q: Array, system: LinearSystem, bounds: tuple[Array, Array] | None
) -> tuple[str, Array | None, Array | None]:
    """Solve the QP; returns the status, the solution (or None) and the infeasibility certificate."""
    a, lo, hi = system.matrix(), system.lower, system.upper
    if bounds is not None:
        a = sp.vstack([a, sp.identity(q_matrix.shape[0], format="csc")], format="csc")
        lo, hi = np.concatenate([lo, bounds[0]]), np.concatenate([hi, bounds[1]])
    solver = osqp.OSQP()
    solver.setup(
        q_matrix, q, sp.csc_matrix(a), lo, hi,
        verbose=False, eps_abs=1e-7, eps_rel=1e-7, max_iter=20000, polishing=True,
        eps_prim_inf=1e-6, eps_dual_inf=1e-6,
    )  # fmt: skip
    res = solver.solve(raise_error=False)
    status = str(res.info.status)
    if status in ("solved", "solved inaccurate") and res.x is not None and np.all(np.isfinite(res.x)):
        return status, np.asarray(res.x, dtype=np.float64), None
    cert = res.prim_inf_cert
    if "primal infeasible" in status and cert is not None:
        return status, None, np.asarray(cert, dtype=np.float64)[: system.n_rows]
    return status, None, None


def prove_linear_conflicts(ctx: AgentContext, path: Array) -> tuple[dict[str, Any], ...]:
    """Conflicts among the conditions whose linearisation is exact, from OSQP's certificate.

    Args:
        ctx: the original, scene, constraints and options.
        path: ``(N, 4)`` any path (the linear conditions do not depend on it where they are exact).

    Returns:
        One conflict naming the constraints (and fixed parts such as ``fixed_start``) whose rows carry
        the certificate, with the conditions in words; empty when the exact conditions can all hold.
    """
    judge = ctx.judge
    system = build_system(ctx, judge.observation(path), judge.observe(path), CertifyConfig(), exact_only=True)
    if system.n_rows == 0:
        return ()
    n = len(path)
    q_matrix = sp.identity(4 * n, format="csc") * 1e-3
    status, _, cert = _solve_qp(q_matrix, np.zeros(4 * n), system, None)
    if cert is None:
        return ()
    support = np.flatnonzero(np.abs(cert) > 1e-6 * max(float(np.abs(cert).max()), 1e-30))
    groups = sorted({system.groups[int(r)] for r in support}, key=lambda g: (g.constraint is None, g.key))
    constraints = sorted({g.constraint for g in groups if g.constraint is not None})
    others = [g.key for g in groups if g.constraint is None]
    if not constraints:
        return ()
    texts = "; ".join(g.text for g in groups)
    reason = f"these conditions cannot hold together (the solver's certificate of infeasibility): {texts}"
    out: dict[str, Any] = {"constraints": constraints, "reason": reason}
    if others:
        out["with"] = others
    return (out,)


def certify(
    ctx: AgentContext, attempt: Attempt, config: CertifyConfig | None = None, round_no: int = 0
) -> CertifyOutcome:
    """Change ``attempt`` as little and as smoothly as possible until the observer accepts it.

    Args:
        ctx: the original path, scene, constraints and options shared with the agents.
        attempt: the path to start from (the agents' best).
        config: the stage's options.
        round_no: the round number its attempt is reported under.

    Returns:
        The best path found (the first the observer accepts, else the one passing most checks) and any
        conflict proved among the exact conditions.
    """
    cfg = config or CertifyConfig()
    t0 = time.perf_counter()
    judge = ctx.judge
    conflicts = prove_linear_conflicts(ctx, attempt.trajectory.waypoints)
    if conflicts or not cfg.enabled or cfg.iterations == 0:
        return CertifyOutcome(None, conflicts, 0, time.perf_counter() - t0)
    start = attempt.trajectory.waypoints.copy()
    n = len(start)
    q_matrix = _objective(n, cfg)
    current, verdict = start.copy(), attempt.verdict
    best: tuple[int, Array, Verdict] | None = None
    steps = 0
    for _ in range(cfg.iterations):
        system = build_system(ctx, judge.observation(current), verdict, cfg)
        q = q_matrix @ (current - start).reshape(-1)
        trust = np.tile([cfg.trust_m] * 3 + [np.inf], n)
        status, delta, _ = _solve_qp(q_matrix, q, system, (-trust, trust))
        steps += 1
        if delta is None:
            logger.debug("certified stage: step %d not solvable (%s)", steps, status)
            break
        current = current + delta.reshape(n, 4)
        current[:, 3] = np.maximum(current[:, 3], 0.0)
        verdict = judge.observe(current)
        score = _passed(verdict)
        if best is None or score > best[0]:
            best = (score, current.copy(), verdict)
        if verdict.success:
            break
    elapsed = time.perf_counter() - t0
    if best is None:
        return CertifyOutcome(None, (), steps, elapsed)
    _, path, verdict = best
    result = Attempt(AGENT_NAME, Trajectory(path), verdict, (), attempt.adjustments, round_no, elapsed)
    return CertifyOutcome(result, (), steps, elapsed)


def _passed(verdict: Verdict) -> int:
    return sum(c.passed for c in verdict.checks) + sum(c.passed for c in verdict.sanity) + int(
        verdict.safety.passed
    )
