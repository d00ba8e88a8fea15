"""The methods ``gelato eval`` compares, one function each, and the one table that names them.

Each method takes a :class:`~gelato.evaluation.cases.SampleCase` and returns its result rows (one, or
one per agent). Methods that need the instruction use the **embedded parser** (no LLM); a parse that
fails gives a row with ``ok = false`` and the input path as the result (the robot keeps its path).
The methods of :data:`REPORTS_CONFLICTS` return a :class:`~gelato.agents.ReshapeResult`, whose
``conflicts`` give their rows the diagnosis columns (:mod:`.diagnosis`); the others have none.

=====================  ============================================================================
method                 what runs
=====================  ============================================================================
``parser``             the embedded parser alone: field-by-field match with the expected constraints
``gelato``             the whole system: 4 agents, observer, refinement (<= 3 rounds), certified stage
``agents``             each agent alone: its round 1 (shared with ``gelato``), then its own refinement
``point-based``        agents, observer, refinement with every object collapsed to its centre (the
                       paper's baseline; no certified stage, which needs the exact primitives)
``once``               one optimiser pass with every field at once (no agents, no observer)
``extract``            the ExTraCT-style template match + fixed deformation (:mod:`.extract`)
``copy``               the input path unchanged
``latte``, ``latte-*``  one engine pass with the LaTTe preset and its ablations (:mod:`.latte_preset`)
``latte-agents``       the whole system with the LaTTe preset's engine options
=====================  ============================================================================
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np

from gelato.agents import (
    AGENTS,
    Adjustments,
    AgentContext,
    Attempt,
    CertifyConfig,
    RefinementConfig,
    plan_refinement,
    run_agent,
)
from gelato.api import reshape
from gelato.constraints import parse_constraints
from gelato.engine import reshape_once
from gelato.evaluation.cases import EvalSettings, SampleCase
from gelato.evaluation.extract import extract_baseline
from gelato.evaluation.latte_preset import (
    LATTE_VARIANTS,
    latte_engine_config,
    reshape_latte,
    to_engine_speeds,
)
from gelato.evaluation.parser_match import field_agreement, match_constraints
from gelato.trajectory import Trajectory

__all__ = ["DEFAULT_METHODS", "METHODS", "REPORTS_CONFLICTS", "Method", "default_methods"]

Row = dict[str, Any]
Method = Callable[[SampleCase, EvalSettings], list[Row]]


_SELF_JUDGED = ("gelato", "agent", "point-based", "latte-agents")  #: methods with their own observer
#: methods whose result reports the constraints it found to conflict (``ReshapeResult.conflicts``)
REPORTS_CONFLICTS = ("gelato", "point-based", "latte-agents")


def _parsed_or_error(case: SampleCase, method: str) -> tuple[list[dict[str, Any]], Row | None]:
    """The parsed constraints, or the error row of a method that cannot run without them."""
    p = case.parsed
    if p.error is None and p.constraints:
        return [dict(c) for c in p.constraints], None
    why = p.error or "the parser found no constraint in the instruction"
    row = case.row(method, case.original, p.elapsed_s, error=why)
    if method in _SELF_JUDGED:
        row.update(self_success=False, **{f"success_r{k}": False for k in range(1, case.settings.rounds + 1)})
    if method in REPORTS_CONFLICTS:  # a parse that failed names no conflict
        row.update(case.diagnosis(False))
    return [], row


def _rounds_columns(success: bool, rounds: int, max_rounds: int = 3) -> Row:
    """``success_r1 .. success_rK``: success when only ``k`` rounds were allowed."""
    return {f"success_r{k}": bool(success and rounds <= k) for k in range(1, max_rounds + 1)}


def parser_method(case: SampleCase, s: EvalSettings) -> list[Row]:
    p = case.parsed
    row = case.base_row("parser")
    row.update(
        ok=p.error is None, error=p.error or "", elapsed_s=p.elapsed_s, n_unsupported=len(p.unsupported)
    )
    if case.expected:
        match = match_constraints(p.constraints, case.expected)
        row.update({f"parse_{k}": v for k, v in match.items()})
    return [row]


def _whole_system(case: SampleCase, s: EvalSettings, method: str, point_based: bool) -> tuple[Any, list[Row]]:
    """The whole system (agents, observer, refinement) on one sample, as the row of ``method``."""
    constraints, failed = _parsed_or_error(case, method)
    if failed is not None:
        return None, [failed]
    result = reshape(
        case.original,
        case.sample.scene,
        constraints,
        rounds=s.rounds,
        engine=replace(s.engine, point_based=True) if point_based else s.engine,
        observer=s.observer,
        concurrent=False,
        # the point-based baseline is the paper's: its agents and refinement on centre points, without
        # the certified stage, which works on the exact primitives
        certified=CertifyConfig(enabled=False) if point_based else None,
    )
    verdict = case.verdict(result.trajectory, result.verdict, result.constraints)
    success = verdict is not None and verdict.success
    extra: dict[str, Any] = {} if point_based else {"n_unsupported": len(case.parsed.unsupported)}
    row = case.row(
        method,
        result.trajectory,
        case.parsed.elapsed_s + result.elapsed_s,
        agent=result.agent or "",
        verdict=verdict,
        self_success=bool(result.success),
        rounds=result.rounds,
        **extra,
        **_rounds_columns(success, result.rounds, s.rounds),
        **_diagnosis(case, result),
    )
    return result, [row]


def _diagnosis(case: SampleCase, result: Any) -> Row:
    """The diagnosis columns of a :class:`~gelato.agents.ReshapeResult` (its ``conflicts``)."""
    return case.diagnosis(bool(result.success), getattr(result, "conflicts", ()), result.constraints)


def gelato_method(case: SampleCase, s: EvalSettings) -> list[Row]:
    result, rows = _whole_system(case, s, "gelato", point_based=False)
    if result is not None:
        case.cache["gelato"] = result
    return rows


def _continue_alone(ctx: AgentContext, name: str, first: Attempt, max_rounds: int) -> list[Attempt]:
    """The agent's own refinement loop after its round 1, as ``orchestrate(ctx, [name])`` runs it."""
    cfg = RefinementConfig(max_rounds=max_rounds)
    attempts = [first]
    adj = first.adjustments
    while not attempts[-1].success and len(attempts) < max_rounds:
        adj, _ = plan_refinement(ctx, [attempts[-1]], adj, attempts[-1].round, cfg)
        attempts.append(run_agent(name, AGENTS[name], ctx, adj, attempts[-1].round + 1))
    return attempts


def agents_method(case: SampleCase, s: EvalSettings) -> list[Row]:
    constraints, failed = _parsed_or_error(case, "agent")
    if failed is not None:
        return [dict(failed, agent=name) for name in AGENTS]
    scene = case.sample.scene
    records = tuple(parse_constraints(constraints, scene.names))
    ctx = AgentContext(Trajectory(case.original), scene, records, s.engine, s.observer)
    shared = case.cache.get("gelato")
    first_round = {a.agent: a for a in (shared.attempts if shared is not None else ()) if a.round == 1}
    rows = []
    for name, strategy in AGENTS.items():
        t0 = time.perf_counter()
        first = first_round.get(name)
        reused = first is not None
        if first is None:
            first = run_agent(name, strategy, ctx, Adjustments.neutral(len(records)), 1)
        attempts = _continue_alone(ctx, name, first, s.rounds)
        elapsed = case.parsed.elapsed_s + (time.perf_counter() - t0) + (first.elapsed_s if reused else 0.0)
        judged = [case.verdict(a.trajectory.waypoints, a.verdict, constraints) for a in attempts]
        ok = [v is not None and v.success for v in judged]
        last = attempts[-1]
        row = case.row(
            "agent",
            last.trajectory.waypoints,
            elapsed,
            agent=name,
            verdict=judged[-1],
            self_success=bool(last.success),
            rounds=last.round,
        )
        # after k rounds the agent holds the attempt of round min(k, rounds it ran)
        row.update({f"success_r{k}": ok[min(k, len(ok)) - 1] for k in range(1, s.rounds + 1)})
        rows.append(row)
    return rows


def point_based_method(case: SampleCase, s: EvalSettings) -> list[Row]:
    return _whole_system(case, s, "point-based", point_based=True)[1]


def once_method(case: SampleCase, s: EvalSettings) -> list[Row]:
    constraints, failed = _parsed_or_error(case, "once")
    if failed is not None:
        return [failed]
    t0 = time.perf_counter()
    out = reshape_once(case.original, case.sample.scene, constraints, s.engine).trajectory.waypoints
    return [case.row("once", out, case.parsed.elapsed_s + time.perf_counter() - t0)]


def extract_method(case: SampleCase, s: EvalSettings) -> list[Row]:
    t0 = time.perf_counter()
    result = extract_baseline(case.original, case.sample.scene, case.instruction_text, s.extract)
    elapsed = time.perf_counter() - t0
    chosen = result.constraint()
    agree = field_agreement(case.expected[0], chosen) if len(case.expected) == 1 else None
    match = bool(agree and agree["type"] and agree["direction"] and agree["target"])
    return [case.row("extract", result.trajectory, elapsed, feature=result.feature, feature_match=match)]


def copy_method(case: SampleCase, s: EvalSettings) -> list[Row]:
    return [case.row("copy", case.original, 0.0)]


def _latte_variant(name: str) -> Method:
    preset = LATTE_VARIANTS[name]

    def run(case: SampleCase, s: EvalSettings) -> list[Row]:
        constraints, failed = _parsed_or_error(case, name)
        if failed is not None:
            return [failed]
        if case.radius is None:
            return [case.row(name, case.original, 0.0, error="not a LaTTe sample: it has no locality_radius")]
        t0 = time.perf_counter()
        out, _, _ = reshape_latte(
            case.original,
            case.sample.scene,
            constraints,
            case.radius,
            speed_shift=s.speed_shift,
            preset=preset,
        )
        return [case.row(name, out, case.parsed.elapsed_s + time.perf_counter() - t0)]

    run.__doc__ = f"One engine pass with the LaTTe preset {name!r}."
    return run


def latte_agents_method(case: SampleCase, s: EvalSettings) -> list[Row]:
    """The whole system (agents, observer, refinement) with the LaTTe preset's engine options."""
    constraints, failed = _parsed_or_error(case, "latte-agents")
    if failed is not None:
        return [failed]
    if case.radius is None:
        return [
            case.row(
                "latte-agents", case.original, 0.0, error="not a LaTTe sample: it has no locality_radius"
            )
        ]
    preset = LATTE_VARIANTS["latte"]
    spacing = float(np.linalg.norm(np.diff(case.original[:, :3], axis=0), axis=1).mean())
    cfg = latte_engine_config(case.radius, spacing, [str(c.get("type")) for c in constraints], preset)
    lifted = to_engine_speeds(case.original, s.speed_shift, preset.speed_offset)
    result = reshape(lifted, case.sample.scene, constraints, rounds=s.rounds, engine=cfg, concurrent=False)
    out = to_engine_speeds(np.asarray(result.trajectory), preset.speed_offset, s.speed_shift)
    return [
        case.row(
            "latte-agents",
            out,
            case.parsed.elapsed_s + result.elapsed_s,
            agent=result.agent or "",
            self_success=bool(result.success),
            rounds=result.rounds,
            **_diagnosis(case, result),
        )
    ]


#: method name -> function: the one table of ``--methods``.
METHODS: dict[str, Method] = {
    "parser": parser_method,
    "gelato": gelato_method,
    "agents": agents_method,
    "point-based": point_based_method,
    "once": once_method,
    "extract": extract_method,
    "copy": copy_method,
    **{name: _latte_variant(name) for name in LATTE_VARIANTS},
    "latte-agents": latte_agents_method,
}

#: the methods run when ``--methods`` is not given, by dataset kind (``*``: every other kind).
DEFAULT_METHODS: dict[str, tuple[str, ...]] = {
    "latte": ("parser", *LATTE_VARIANTS, "latte-agents", "gelato", "point-based", "extract", "copy"),
    "*": ("parser", "gelato", "agents", "point-based", "once", "extract", "copy"),
}


def default_methods(kind: str) -> tuple[str, ...]:
    """The methods evaluated on a dataset of ``kind`` by default."""
    return DEFAULT_METHODS.get(kind, DEFAULT_METHODS["*"])
