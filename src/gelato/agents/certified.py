"""The certified final stage: the smallest smooth change of an attempt that passes every check.

When no agent's attempt passes the observer, this stage solves for a change ``x`` of the attempt ``A``
(positions and speeds of every waypoint) by sequential convex programming, in the spirit of TrajOpt:
at the current path ``P_k`` each check of the observer is written as linear conditions on the step
``delta`` (:mod:`gelato.agents.linear`), and the quadratic programme

    minimise   sum_i |y_i|^2 + lambda |D2 b|^2 + mu |v change|^2 + nu |D1 v change|^2
               y = P_k + delta - A (the change of the attempt), b = P_k + delta - O (of the original)
    subject to l <= C delta <= u,  |delta| <= trust

is solved with Clarabel (an interior-point solver; the rows of each constraint carry l1-penalised
slacks, so a step always exists). ``D2`` and ``D1`` are the second and first differences along the
path, so the change is the smallest *smooth* one (and bends the agents added to the original are
smoothed away). Signed distances and normals of the exact primitives give the safety rows
(``sd + n . delta >= margin``), which are conservative because a convex solid's signed distance lies
above its tangent planes. The new path ``P_k + delta`` is judged by the observer, which
keeps the final word; the loop stops at the first path it accepts, or after ``iterations`` steps.

Before any step the conditions whose linearisation is exact (Cartesian shifts, speeds on a path that
cannot move, the fixed start, unchanged positions or speeds) are solved alone: when OSQP finds them
infeasible, its certificate ``y`` (``A^T y = 0`` with ``u^T y_+ - l^T y_- < 0``) names the rows
that contradict each other, and so the constraints that cannot hold together — a proof, not a guess.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from gelato.agents.linear import LinearSystem, build_system, subset
from gelato.agents.strategies import AgentContext, Attempt
from gelato.agents.verdict import Check, Verdict
from gelato.errors import ValidationError
from gelato.trajectory import Trajectory

if TYPE_CHECKING:
    import scipy.sparse as sp

# osqp, clarabel and scipy.sparse (about 0.4 s to import together) are imported where a solve needs them:
# most reshapes succeed in the band's rounds and never reach this stage (see benchmarks/startup.py).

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
        smoothness_spacing_m: the even spacing at which ``lambda`` and ``nu`` are weights per waypoint;
            at any other the terms are scaled so that they are integrals along the path (per length:
            the same change costs the same at 50 or 5,000 waypoints; see :func:`_objective`).
        max_bend_scale: the most the bending term's weight grows in one descent: the observer's
            smoothness bound has no row (it is not linear), so after a step that bends the path past it
            the weight doubles, up to this factor (1: fixed; a jittered original leaves the change less
            of the bound, and its first step overshot it on DS.1 samples with 1 mm of noise).
        trust_m: no coordinate of a waypoint moves more than this in the first step, metres (the region
            where the linear conditions are trusted); it doubles after a step that kept every check
            it had passed (up to ``max_trust_m``) and halves after one that lost some.
        max_trust_m: the largest trust region, metres.
        buffer_m: metric bounds are aimed at from this far inside, metres.
        buffer_fraction: ratio bounds (speed change, factor) are aimed at from this far inside.
        other_starts: how many of the agents' other attempts the stage also starts from when the best one
            and the original both fail (and no conflict is proved).
        share_margin: a share condition (the part of the path a shift must move) is put on this much more
            of the path than the observer asks for.
        activation_m: safety rows are written for waypoints and segment samples closer than
            ``margin + activation_m + trust_m`` to an object.
        penalty: cost per unit of violation of a constraint's row (the l1 penalty; metres or m/s),
            against the squared change of the objective.
        monotone: a polish of a path that is nearly right: a step that makes it worse than where the
            descent started is never taken. False: the first step is taken whatever it gives (from a
            poor start, a worse path on the way is how the descent gets anywhere).
        enabled: run the stage at all.
    """

    iterations: int = 8
    smoothness_weight: float = 40.0
    speed_weight: float = 1.0
    speed_smoothness_weight: float = 4.0
    smoothness_spacing_m: float = 0.04
    max_bend_scale: float = 256.0
    trust_m: float = 0.08
    max_trust_m: float = 0.32
    buffer_m: float = 0.002
    buffer_fraction: float = 0.01
    share_margin: float = 0.1
    other_starts: int = 2
    activation_m: float = 0.01
    penalty: float = 10000.0
    monotone: bool = False
    enabled: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.other_starts, int) or self.other_starts < 0:
            raise ValidationError(
                f"CertifyConfig.other_starts must be a whole number >= 0, got {self.other_starts!r}"
            )
        if not isinstance(self.iterations, int) or self.iterations < 0:
            raise ValidationError(
                f"CertifyConfig.iterations must be a whole number >= 0, got {self.iterations!r}"
            )
        for name in (
            "smoothness_weight",
            "speed_weight",
            "speed_smoothness_weight",
            "smoothness_spacing_m",
            "max_bend_scale",
            "trust_m",
            "max_trust_m",
            "penalty",
        ):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0.0):
                raise ValidationError(f"CertifyConfig.{name} must be a positive number, got {value!r}")
        for name in ("buffer_m", "buffer_fraction", "share_margin", "activation_m"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0.0):
                raise ValidationError(f"CertifyConfig.{name} must be a number >= 0, got {value!r}")


@dataclass(frozen=True)
class CertifyOutcome:
    """What the certified stage did.

    Attributes:
        attempt: its best path as an :class:`Attempt` of the agent ``"certified"`` (None when it did
            not take a step).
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


def _objective(original: Array, cfg: CertifyConfig) -> tuple[sp.csc_matrix, sp.csc_matrix]:
    """``(Q_change, Q_bend)``, each ``(4N, 4N)`` over ``[x0 y0 z0 v0 x1 ...]``: the cost is
    ``1/2 y^T Q_change y + 1/2 b^T Q_bend b`` with ``y`` the change of the attempt and ``b`` the change of
    the original (so the bending the agents added is smoothed away too; see the module).

    Per length (issue #20): with ``h_i`` the original's spacing at waypoint ``i``
    (:func:`gelato.trajectory.spacing.local_spacing`, its mean ``h̄``) the terms are the discrete

        ∫|y|² ds / h̄ = Σ (h_i / h̄) |y_i|²,
        λ h_ref⁴ ∫|b''|² ds / h̄ = Σ λ (h_ref / h_i)⁴ (h_i / h̄) |D2 b|_i²,
        ν h_ref² ∫|v'|² ds / h̄ = Σ ν (h_ref / h_i)² (h_i / h̄) |D1 v|_i²,

    ``h_ref = cfg.smoothness_spacing_m``: at that even spacing the weights are ``λ`` and ``ν`` per
    waypoint as before, and the same change of the same path costs the same at any waypoint count.
    """
    import scipy.sparse as sp

    from gelato.trajectory.spacing import local_spacing

    n = len(original)
    h = local_spacing(original[:, :3])
    if n < 3 or not np.all(h > 0.0):  # a path of no length: per waypoint, as at h_ref
        h = np.full(n, cfg.smoothness_spacing_m)
    mean = float(np.mean(h))
    ref = cfg.smoothness_spacing_m
    w = h / mean
    eye = sp.diags(w, format="csr")
    d2 = sp.diags([1.0, -2.0, 1.0], [0, 1, 2], shape=(max(n - 2, 0), n), format="csr")
    d1 = sp.diags([-1.0, 1.0], [0, 1], shape=(max(n - 1, 0), n), format="csr")
    centre = h[1:-1]
    bend_rows = sp.diags(ref**4 / (centre**3 * mean), format="csr")
    step = 0.5 * (h[:-1] + h[1:])
    speed_rows = sp.diags(ref**2 / (step * mean), format="csr")
    zero = sp.csr_matrix((n, n))
    perm = np.arange(4 * n).reshape(4, n).T.reshape(-1)  # [x.., y.., z.., v..] -> interleaved

    def interleaved(blocks: list[sp.spmatrix]) -> sp.csc_matrix:
        return sp.csc_matrix(sp.block_diag(blocks, format="csr")[perm][:, perm])

    pos = 2.0 * eye
    spd = 2.0 * (cfg.speed_weight * eye + cfg.speed_smoothness_weight * (d1.T @ speed_rows @ d1))
    bend = 2.0 * cfg.smoothness_weight * (d2.T @ bend_rows @ d2)
    return interleaved([pos, pos, pos, spd]), interleaved([bend, bend, bend, zero])


def _osqp(p_matrix: sp.spmatrix, q: Array, a: sp.spmatrix, lo: Array, hi: Array) -> Any:
    import osqp
    import scipy.sparse as sp

    solver = osqp.OSQP()
    solver.setup(
        sp.csc_matrix(p_matrix), q, sp.csc_matrix(a), lo, hi,
        verbose=False, eps_abs=1e-5, eps_rel=1e-5, max_iter=4000, polishing=False,
        eps_prim_inf=1e-6, eps_dual_inf=1e-6,
    )  # fmt: skip
    return solver.solve(raise_error=False)


def _solved(res: Any) -> bool:
    return (
        str(res.info.status) in ("solved", "solved inaccurate")
        and res.x is not None
        and bool(np.all(np.isfinite(res.x)))
    )


def _feasibility(system: LinearSystem) -> Array | None:
    """OSQP's certificate of infeasibility ``(rows,)`` of ``system`` alone, None when it is feasible."""
    import scipy.sparse as sp

    n = 4 * system.n_waypoints
    res = _osqp(sp.identity(n) * 1e-3, np.zeros(n), system.matrix(), system.lower, system.upper)
    if _solved(res) or "primal infeasible" not in str(res.info.status) or res.prim_inf_cert is None:
        return None
    return np.asarray(res.prim_inf_cert, dtype=np.float64)


#: Clarabel statuses whose point the descent may try (the observer judges every step taken)
_USABLE = frozenset({"Solved", "AlmostSolved", "InsufficientProgress", "MaxIterations", "MaxTime"})


def _elastic_step(
    q_matrix: sp.csc_matrix, q: Array, system: LinearSystem, trust: Array, penalty: float
) -> Array | None:
    """One step: the constraints' rows get slacks ``s >= 0`` costing ``penalty * s`` (the l1 penalty of
    TrajOpt), so a step always exists and goes as far as the trust region allows; safety, the fixed
    start and the unchanged channels stay hard. Returns the step ``(4N,)`` or None (hard rows infeasible).

    Solved with Clarabel's interior-point method (ADMM stalls on the ill-conditioned penalised
    problem), in its form ``A z + s_c = b``, ``s_c`` in a zero cone (equalities) then a nonnegative
    cone (``a . z <= b``); the matrix is assembled directly from the system's triplets.
    """
    import clarabel
    import scipy.sparse as sp

    n = q_matrix.shape[0]
    r, c, v = system.triplets()
    lo, hi = system.lower, system.upper
    soft = np.array([g.constraint is not None or g.soft for g in system.groups], dtype=bool)
    m = len(lo)
    slack_of = np.full(m, -1, dtype=np.int64)
    slack_of[soft] = n + np.arange(int(soft.sum()))
    k = int(soft.sum())
    eq = ~soft & np.isfinite(lo) & (hi - lo <= 1e-12)
    up = np.isfinite(hi) & ~eq  # a.z (- s) <= hi
    down = np.isfinite(lo) & ~eq  # -(a.z (+ s)) <= -lo
    # every kind of derived row: (mask over system rows, sign of a, sign of its slack, right-hand side)
    kinds = ((eq, 1.0, 0.0, lo), (up, 1.0, -1.0, hi), (down, -1.0, -1.0, -lo))
    rows_out, cols_out, vals_out, rhs = [], [], [], []
    base = 0
    for mask, sign, slack_sign, bound in kinds:
        index = np.full(m, -1, dtype=np.int64)
        index[mask] = base + np.arange(int(mask.sum()))
        keep = index[r] >= 0
        rows_out.append(index[r[keep]])
        cols_out.append(c[keep])
        vals_out.append(sign * v[keep])
        with_slack = mask & soft
        if slack_sign and with_slack.any():
            rows_out.append(index[with_slack])
            cols_out.append(slack_of[with_slack])
            vals_out.append(np.full(int(with_slack.sum()), slack_sign))
        rhs.append(bound[mask])
        base += int(mask.sum())
    n_eq = int(eq.sum())
    # s >= 0 and the trust region |delta_j| <= trust_j (where finite)
    rows_out.append(base + np.arange(k))
    cols_out.append(n + np.arange(k))
    vals_out.append(-np.ones(k))
    rhs.append(np.zeros(k))
    base += k
    bounded = np.flatnonzero(np.isfinite(trust))
    t = len(bounded)
    rows_out += [base + np.arange(t), base + t + np.arange(t)]
    cols_out += [bounded, bounded]
    vals_out += [np.ones(t), -np.ones(t)]
    rhs += [trust[bounded], trust[bounded]]
    base += 2 * t
    a_matrix = sp.csc_matrix(
        (np.concatenate(vals_out), (np.concatenate(rows_out), np.concatenate(cols_out))), shape=(base, n + k)
    )
    upper = sp.triu(q_matrix, format="coo")  # Clarabel reads the upper triangle
    p_matrix = sp.csc_matrix((upper.data, (upper.row, upper.col)), shape=(n + k, n + k))
    cost = np.concatenate([q, np.full(k, penalty)])
    cones = [clarabel.ZeroConeT(n_eq)] if n_eq else []
    cones.append(clarabel.NonnegativeConeT(base - n_eq))
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    solver = clarabel.DefaultSolver(p_matrix, cost, a_matrix, np.concatenate(rhs), cones, settings)
    sol = solver.solve()
    x = np.asarray(sol.x, dtype=np.float64)
    # an interior point that stopped short (InsufficientProgress, MaxIterations: at 5,000 waypoints the
    # 46,000-row problem does) is still a step: every step is judged by the observer before it is kept
    if str(sol.status) not in _USABLE or not np.all(np.isfinite(x)):
        return None
    return x[:n]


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
    keys = list(dict.fromkeys(g.key for g in system.groups))
    alive = set(keys)
    found: list[dict[str, Any]] = []
    for _ in range(len(keys)):
        cert = _feasibility(_rows_of(system, alive))
        if cert is None:
            break
        sub = _rows_of(system, alive)
        support = np.flatnonzero(np.abs(cert) > 1e-6 * max(float(np.abs(cert).max()), 1e-30))
        core = {sub.groups[int(r)].key for r in support}
        for key in sorted(core):  # deletion filter: keep only the groups the infeasibility needs
            if key.startswith("constraint") and _feasibility(_rows_of(system, core - {key})) is not None:
                core.discard(key)
        groups = sorted(
            {g for g in system.groups if g.key in core},
            key=lambda g: (g.constraint is None, g.constraint or 0),
        )
        constraints = sorted({g.constraint for g in groups if g.constraint is not None})
        if not constraints:
            break
        texts = "; ".join(g.text for g in groups)
        out: dict[str, Any] = {
            "constraints": constraints,
            "rule": "linear_infeasibility",
            "reason": "these conditions cannot hold together (the solver's certificate of infeasibility): "
            + texts,
        }
        others = [g.key for g in groups if g.constraint is None]
        if others:
            out["with"] = others
        found.append(out)
        alive -= {g.key for g in groups if g.constraint is not None}
    return tuple(found)


def _rows_of(system: LinearSystem, keys: set[str]) -> LinearSystem:
    return subset(system, [r for r, g in enumerate(system.groups) if g.key in keys])


def certify(
    ctx: AgentContext,
    attempt: Attempt,
    config: CertifyConfig | None = None,
    round_no: int = 0,
    others: Sequence[Attempt] = (),
    *,
    prove: bool = True,
) -> CertifyOutcome:
    """Change ``attempt`` as little and as smoothly as possible until the observer accepts it.

    Args:
        ctx: the original path, scene, constraints and options shared with the agents.
        attempt: the path to start from (the agents' best).
        config: the stage's options.
        round_no: the round number its attempt is reported under.
        others: further starts, tried (best first, ``config.other_starts`` at most) when neither the
            attempt nor the original leads to an accepted path and no conflict is proved: the descent
            is local, and the agents' best by checks passed is not always the best place to start.
        prove: look for a conflict among the exact conditions when no path passes (and descend from
            the original too); False: only the attempt and ``others`` are descended from (a polish).

    Returns:
        The best path found (the first the observer accepts, else the one passing most checks) and,
        when none passes, any conflict proved among the exact conditions (looked for only then: an
        accepted path proves there is none).
    """
    cfg = config or CertifyConfig()
    t0 = time.perf_counter()
    judge = ctx.judge
    if not cfg.enabled or cfg.iterations == 0:
        proof = prove_linear_conflicts(ctx, attempt.trajectory.waypoints) if prove else ()
        return CertifyOutcome(None, proof, 0, 0.0)
    original = judge.original
    q_change, q_bend = _objective(original, cfg)
    found = _descend(ctx, attempt.trajectory.waypoints, attempt.verdict, cfg, q_change, q_bend)
    steps = found[3]
    conflicts: tuple[dict[str, Any], ...] = ()
    if not found[2].success and prove:
        # a path the observer accepts proves there is no conflict; without one, look for a proof first
        conflicts = prove_linear_conflicts(ctx, attempt.trajectory.waypoints)
        if not conflicts:
            # the exact rows mean the same from any path, but the solver's infeasibility test is numerical:
            # from an attempt far from the original (speeds tripled by two factors multiplied) it can miss
            # the certificate it finds from the original
            conflicts = prove_linear_conflicts(ctx, original)
    if not found[2].success and not conflicts:
        # the attempt may be a poor start (kinked, or pushed the wrong way): descend from the original
        if prove:
            again = _descend(ctx, original, judge.observe(original), cfg, q_change, q_bend)
            steps += again[3]
            if _better(again, found):
                found = again
        ranked = sorted(
            (o for o in others if o is not attempt), key=lambda o: _merit(o.verdict), reverse=True
        )
        for other in ranked[: cfg.other_starts]:
            if found[2].success:
                break
            more = _descend(ctx, other.trajectory.waypoints, other.verdict, cfg, q_change, q_bend)
            steps += more[3]
            if _better(more, found):
                found = more
    elapsed = time.perf_counter() - t0
    _, path, verdict, _ = found
    if path is None:
        return CertifyOutcome(None, conflicts, steps, elapsed)
    result = Attempt(AGENT_NAME, Trajectory(path), verdict, (), attempt.adjustments, round_no, elapsed)
    return CertifyOutcome(result, conflicts, steps, elapsed)


def _better(a: tuple[Any, ...], b: tuple[Any, ...]) -> bool:
    """Is descent ``a`` (``(merit, path, verdict, ...)``) better than ``b``: accepted first, then by merit.
    The merit leaves out the checks the descent does not steer by (sharp turns), so an accepted path and
    one failing only a sharp turn tie on it: a later start that passed was dropped for the earlier one."""
    if a[2].success != b[2].success:
        return bool(a[2].success)
    return bool(a[0] > b[0])


def _descend(
    ctx: AgentContext,
    start: Array,
    verdict: Verdict,
    cfg: CertifyConfig,
    q_change: sp.csc_matrix,
    q_bend: sp.csc_matrix,
) -> tuple[tuple[int, float], Array | None, Verdict, int]:
    """Convex steps from ``start`` until the observer accepts; ``(merit, best path, its verdict, steps)``.

    A step that makes the path no worse by :func:`_merit` is taken and the trust region doubles; one
    that makes it worse is undone and the region halves.
    """
    import scipy.sparse as sp

    judge = ctx.judge
    original = judge.original
    n = len(start)
    bend_scale = 1.0
    q_matrix = sp.csc_matrix(q_change + q_bend)
    radius = cfg.trust_m
    current = start.copy()
    best: tuple[tuple[int, float], Array | None, Verdict] = ((-1, 0.0), None, verdict)
    if cfg.monotone:  # a polish never gets worse than where it started
        best = (_merit(verdict), start.copy(), verdict)
    memory: dict[Any, Any] = {}
    steps = 0
    for _ in range(cfg.iterations):
        system = build_system(ctx, judge.observation(current), verdict, cfg, memory=memory, radius_m=radius)
        q = q_change @ (current - start).reshape(-1) + bend_scale * (
            q_bend @ (current - original).reshape(-1)
        )
        trust = np.tile([radius] * 3 + [np.inf], n)
        delta = _elastic_step(q_matrix, q, system, trust, cfg.penalty)
        steps += 1
        if delta is None:
            logger.debug("certified stage: step %d has no safe step", steps)
            break
        current = current + delta.reshape(n, 4)
        current[:, 3] = np.maximum(current[:, 3], 0.0)
        if ctx.observer.fixed_start:  # exactly where the robot is, not to the solver's 1e-20
            current[0, :3] = original[0, :3]
        verdict = judge.observe(current)
        score = _merit(verdict)
        if verdict.success:
            best = (score, current.copy(), verdict)
            break
        if score >= best[0]:  # no worse: take it, and trust the model further
            best = (score, current.copy(), verdict)
            radius = min(2.0 * radius, cfg.max_trust_m)
        elif best[1] is not None:  # lost some: back to the best path, with a smaller region
            current, verdict = best[1].copy(), best[2]
            radius = max(0.5 * radius, 0.01)
        if _bends_too_much(verdict) and bend_scale < cfg.max_bend_scale:
            # smoothness has no row: the model only sees it through the objective's bending term, so
            # a step that bends past the observer's bound weighs bending more from then on
            bend_scale *= 2.0
            q_matrix = sp.csc_matrix(q_change + bend_scale * q_bend)
    return (*best, steps)


def _bends_too_much(verdict: Verdict) -> bool:
    return any(c.kind == "smoothness" and not c.passed for c in verdict.sanity)


#: sanity checks the descent does not steer by: it has no rows for them, and a path on its way (a
#: detour growing towards a ball) may turn sharply for a few steps and end smooth; they still decide
#: success
_NOT_STEERED = frozenset({"sharp_turns"})


def _merit(verdict: Verdict) -> tuple[int, float]:
    """Steps are compared by checks passed, then by the smaller total violation of the rest."""
    checks = (*verdict.checks, *(c for c in verdict.sanity if c.kind not in _NOT_STEERED))
    safety = 0.0 if verdict.safety.passed else max(verdict.safety.margin - verdict.safety.min_clearance, 0.0)
    return _passed(verdict), -(sum(_violation(c) for c in checks) + 10.0 * safety)


def _violation(check: Check) -> float:
    """A check's violation for the merit: in its rule's units (metres, m/s, ratios: of one size), but the
    bending energy's (1/m, hundreds) relative to its bound — raw, 56 over a bound of 213 outweighed a
    constraint missed outright (1), and the descent stepped back from a path over a cone to one beside
    it."""
    if check.kind == "smoothness" and check.threshold > 0.0:
        return check.violation / check.threshold
    return check.violation


def _passed(verdict: Verdict) -> int:
    return (
        sum(c.passed for c in verdict.checks)
        + sum(c.passed for c in verdict.sanity if c.kind not in _NOT_STEERED)
        + int(verdict.safety.passed)
    )
