"""Orchestration: the agents attack each round, the observer judges, the planner refines, <= 3 rounds.

The agents of a round are independent; they run one after another where the interpreter has a global
lock (CPython's default build: the compiled loops hold it, and threads measured 1.0-1.8x slower, never
faster) and in a thread pool where it has none (a free-threaded build), unless ``concurrent`` says
otherwise. Either way the result is the same.

``orchestrate`` returns as soon as a round has a successful agent, choosing among the successful ones
the path that deviates least (:func:`~gelato.agents.strategies.deviation_score`). When no round
succeeds it returns the best attempt (most checks passed, then least deviation) with ``success`` false.
"""

from __future__ import annotations

import logging
import sys
import time
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace

from gelato.agents.certified import CertifyConfig, certify, prove_linear_conflicts
from gelato.agents.coarse import lift, resample
from gelato.agents.conflicts import find_conflicts
from gelato.agents.position_edit_checks import lift_edited
from gelato.agents.refinement import RefinementConfig, RefinementStep, plan_refinement
from gelato.agents.strategies import (
    AGENTS,
    Adjustments,
    AgentContext,
    Attempt,
    Strategy,
    deviation_score,
    run_agent,
)
from gelato.errors import ValidationError

__all__ = ["Outcome", "orchestrate", "resolve_agents", "threads_help"]


def threads_help() -> bool:
    """Whether threads can run the agents at once: the interpreter has no global lock (Python >= 3.13t)."""
    gil_enabled = getattr(sys, "_is_gil_enabled", None)
    return gil_enabled is not None and not gil_enabled()


logger = logging.getLogger(__name__)

_COARSE = "coarse-"  #: the name prefix of a lifted coarse attempt
_FAILED_COPY = "coarse-failed"  #: the lifted best of a coarse copy on which nothing passed


@dataclass(frozen=True)
class Outcome:
    """Everything the multi-agent system did.

    Attributes:
        chosen: the attempt returned to the user.
        attempts: every attempt of every round, in round order.
        rounds: rounds run.
        refinements: the planner's decisions between rounds.
        conflicts: the constraints proved not to hold together (``OUT.json``'s ``conflicts``).
        certified_s: wall time of the certified stage, seconds (0 when it did not run).
        coarse_s: wall time of the coarse stage, seconds (0 when it did not run); its attempts are
            the ``coarse-<agent>`` ones, counted in the last round.
    """

    chosen: Attempt
    attempts: tuple[Attempt, ...]
    rounds: int
    refinements: tuple[RefinementStep, ...]
    conflicts: tuple[dict[str, object], ...] = ()
    certified_s: float = 0.0
    coarse_s: float = 0.0

    @property
    def success(self) -> bool:
        return self.chosen.success

    def agent_summary(self) -> list[dict[str, object]]:
        """Per agent: whether it succeeded and in how many rounds it ran (``agents`` of ``OUT.json``)."""
        names = list(dict.fromkeys(a.agent for a in self.attempts))
        out: list[dict[str, object]] = []
        for name in names:
            mine = [a for a in self.attempts if a.agent == name]
            first = next((a.round for a in mine if a.success), None)
            out.append(
                {
                    "name": name,
                    "success": first is not None,
                    "rounds": first if first is not None else max(a.round for a in mine),
                    "passed_checks": max(a.passed_checks for a in mine),
                }
            )
        return out


def resolve_agents(names: Sequence[str] | None) -> dict[str, Strategy]:
    """The strategies for ``names`` (all of :data:`AGENTS` when None); unknown names list the valid ones."""
    if names is None:
        return dict(AGENTS)
    chosen: dict[str, Strategy] = {}
    for name in names:
        key = name.strip().lower().replace("_", "-")
        if key not in AGENTS:
            raise ValidationError(f"unknown agent {name!r}; agents: {', '.join(AGENTS)}")
        chosen[key] = AGENTS[key]
    if not chosen:
        raise ValidationError(f"no agent selected; agents: {', '.join(AGENTS)}")
    return chosen


def _choose(ctx: AgentContext, attempts: Sequence[Attempt]) -> Attempt:
    winners = [a for a in attempts if a.success]
    pool = winners or list(attempts)
    if winners:
        return min(pool, key=lambda a: deviation_score(ctx.trajectory, a.trajectory))
    top = max(a.passed_checks for a in pool)
    return min(
        (a for a in pool if a.passed_checks == top),
        key=lambda a: deviation_score(ctx.trajectory, a.trajectory),
    )


def orchestrate(
    ctx: AgentContext,
    agents: Sequence[str] | None = None,
    refinement: RefinementConfig | None = None,
    *,
    concurrent: bool | None = None,
    certified: CertifyConfig | None = None,
) -> Outcome:
    """Run the agents, refine up to ``refinement.max_rounds`` rounds, and choose the result.

    ``concurrent``: the agents of a round in a thread pool (True), one after another (False), or in
    threads only where that can be faster (None: :func:`threads_help`).

    When no round succeeds, the certified stage (:func:`~gelato.agents.certified.certify`) changes the
    best attempt as little as possible until the observer accepts it, or proves a conflict.
    """
    strategies = resolve_agents(agents)
    cfg = refinement or RefinementConfig()
    adj = Adjustments.neutral(len(ctx.constraints))
    attempts: list[Attempt] = []
    steps: list[RefinementStep] = []
    _ = ctx.judge  # build the shared observer before any thread needs it
    threads = threads_help() if concurrent is None else concurrent
    stage = certified or CertifyConfig()
    coarse_s, coarse_done = 0.0, False
    if (
        cfg.coarse_first
        and ctx.constraints
        and cfg.coarse_waypoints
        and len(ctx.trajectory) > cfg.coarse_above
    ):
        # a long path: solved on its coarse copy first, lifted, judged at full resolution
        lifted, coarse_s = _coarse_stage(ctx, agents, cfg, concurrent, stage, 1)
        coarse_done = True
        attempts.extend(lifted)
        if any(a.success for a in lifted):
            return Outcome(_choose(ctx, lifted), tuple(attempts), 1, (), coarse_s=coarse_s)
        # a polish mends what the copy could not see; a copy that failed itself has nothing to mend
        polished = _polish(ctx, [a for a in lifted if a.agent != _FAILED_COPY], stage, cfg)
        if polished is not None:
            attempts.append(polished)
            coarse_s += polished.elapsed_s
            if polished.success:
                return Outcome(polished, tuple(attempts), 1, (), coarse_s=coarse_s)
        if attempts and not cfg.fine_rounds:
            # the multi-resolution solve ends here: what no lifted and polished path passes is reported
            # with the conflicts proved on the full path (the rules, then the exact rows' certificate)
            proved = find_conflicts(ctx) or prove_linear_conflicts(ctx, ctx.trajectory.waypoints)
            return Outcome(_choose(ctx, attempts), tuple(attempts), 1, (), proved, coarse_s=coarse_s)
    pool = ThreadPoolExecutor(max_workers=len(strategies)) if threads and len(strategies) > 1 else None
    try:
        for round_no in range(1, cfg.max_rounds + 1):
            if pool is not None:
                futures = [pool.submit(run_agent, n, s, ctx, adj, round_no) for n, s in strategies.items()]
                this_round = [f.result() for f in futures]
            else:
                this_round = [run_agent(n, s, ctx, adj, round_no) for n, s in strategies.items()]
            attempts.extend(this_round)
            if any(a.success for a in this_round) or not ctx.constraints or round_no == cfg.max_rounds:
                break
            adj, new_steps = plan_refinement(ctx, this_round, adj, round_no, cfg)
            steps.extend(new_steps)
            for s in new_steps:
                logger.info("round %d: %s", round_no, s.reason)
    finally:
        if pool is not None:
            pool.shutdown(wait=True)
    last_round = attempts[-1].round
    # the lifted coarse attempts that failed (coarse first) are recorded, not chosen from: the certified
    # stage starts where it would without them (one DS.1 sample at 1,000 waypoints was lost when it
    # started from a lifted attempt), and from them only as further starts
    rounds = [a for a in attempts if not a.agent.startswith(_COARSE)]
    chosen = _choose(
        ctx, [a for a in rounds if a.round == last_round] if any(a.success for a in rounds) else rounds
    )
    if chosen.success or not ctx.constraints:
        return Outcome(chosen, tuple(attempts), last_round, tuple(steps), coarse_s=coarse_s)
    proved = find_conflicts(ctx)
    if proved:  # no path can pass: the later stages have nothing to find
        return Outcome(chosen, tuple(attempts), last_round, tuple(steps), proved, coarse_s=coarse_s)
    if not coarse_done:
        lifted, coarse_s = _coarse_stage(ctx, agents, cfg, concurrent, stage, last_round)
        attempts.extend(lifted)
        if any(a.success for a in lifted):
            return Outcome(_choose(ctx, lifted), tuple(attempts), last_round, tuple(steps), coarse_s=coarse_s)
    # a lifted path that failed is recorded, not certified from: the certified stage starts where it
    # would without the coarse stage, so the stage can only add successes (one DS.1 sample at 1,000
    # waypoints was lost when it started from a lifted attempt)
    if not stage.enabled:
        return Outcome(chosen, tuple(attempts), last_round, tuple(steps), coarse_s=coarse_s)
    # the last level of the last round's refinement; the agents' other attempts are further starts
    others = [a for a in attempts if a is not chosen]  # lifted ones too: only as further starts
    done = certify(ctx, chosen, stage, last_round, others)
    if done.attempt is not None:
        attempts.append(done.attempt)
        if done.attempt.success or done.attempt.passed_checks > chosen.passed_checks:
            chosen = done.attempt
    return Outcome(
        chosen, tuple(attempts), last_round, tuple(steps), done.conflicts, done.elapsed_s, coarse_s
    )


def _polish(
    ctx: AgentContext, lifted: Sequence[Attempt], stage: CertifyConfig, cfg: RefinementConfig
) -> Attempt | None:
    """The lifted coarse paths that fail at full resolution, polished there: the certified stage's descent
    from the best of them (the others as further starts), ``cfg.polish_steps`` steps, no proof sought (the
    full-resolution stages still look for one). A path the coarse copy shaped right usually misses at
    full resolution by what the copy could not see — a millimetre kink, a thin object's margin — which a
    few steps mend; the full-resolution rounds then need not run. None when there is nothing to polish or
    the stage is off."""
    if not lifted or not stage.enabled or cfg.polish_steps == 0:
        return None
    start = _choose(ctx, lifted)
    done = certify(
        ctx,
        start,
        replace(stage, iterations=cfg.polish_steps, monotone=True),
        start.round,
        [a for a in lifted if a is not start],
        prove=False,
    )
    if done.attempt is None:
        return None
    return replace(done.attempt, agent=f"{_COARSE}polished", elapsed_s=done.elapsed_s)


def _coarse_stage(
    ctx: AgentContext,
    agents: Sequence[str] | None,
    cfg: RefinementConfig,
    concurrent: bool | None,
    certified: CertifyConfig,
    last_round: int,
) -> tuple[list[Attempt], float]:
    """A long path whose rounds failed, reshaped on a coarse copy: the coarse orchestration's successful
    attempts, each lifted to the full path and judged there (:mod:`gelato.agents.coarse`), named
    ``coarse-<agent>``, and the stage's wall time; nothing for a short path or when the stage is off."""
    n = len(ctx.trajectory)
    if not cfg.coarse_waypoints or n <= cfg.coarse_above:
        return [], 0.0
    t0 = time.perf_counter()
    coarse, u_fine, u_coarse = resample(ctx.trajectory, cfg.coarse_waypoints)
    # the extra checks (the arm's, say) may be sized per waypoint of the full path: they judge the
    # lifted paths below, at full resolution, not the coarse copy
    observer = replace(ctx.observer, extra_checks=())
    try:
        inner = orchestrate(
            replace(ctx, trajectory=coarse, observer=observer),
            agents,
            replace(cfg, coarse_waypoints=0),
            concurrent=concurrent,
            certified=certified,
        )
    except Exception:  # the stage may only add attempts: a failure of its own leaves the result as it was
        logger.warning("the coarse stage failed; going on without it", exc_info=True)
        return [], time.perf_counter() - t0
    winners = [a for a in inner.attempts if a.success]
    failed_copy = not winners
    if failed_copy:  # nothing passed on the copy either: its best, lifted, is the stage's answer
        winners = [inner.chosen]
    out = []
    for a in winners:
        # (the position edits of issue #21 lifted exactly: agents/position_edit_checks.lift_edited)
        path = lift_edited(ctx, coarse, a.trajectory, u_fine, u_coarse, lift)
        verdict = ctx.judge.observe(path)
        name = _FAILED_COPY if failed_copy else f"{_COARSE}{a.agent}"
        out.append(replace(a, agent=name, trajectory=path, verdict=verdict, round=last_round))
    logger.info(
        "coarse stage (%d -> %d waypoints): %d of %d coarse successes pass at full resolution, %.0f ms",
        n,
        cfg.coarse_waypoints,
        sum(a.success for a in out),
        len(out),
        1e3 * (time.perf_counter() - t0),
    )
    return out, time.perf_counter() - t0
