"""Agents: strategies, the observer and the refinement planner."""

from gelato.agents.checks import CHECKS, CheckKind, Observation
from gelato.agents.footprint import LineInterval, line_interval
from gelato.agents.observer import Observer, observe
from gelato.agents.safety import bending_energy, safety_report
from gelato.agents.verdict import Check, ObserverConfig, Safety, Verdict

__all__ = [
    "CHECKS",
    "Check",
    "CheckKind",
    "LineInterval",
    "Observation",
    "Observer",
    "ObserverConfig",
    "Safety",
    "Verdict",
    "bending_energy",
    "line_interval",
    "observe",
    "safety_report",
]

# Orchestration (strategies, refinement, the multi-agent loop) and the pipeline's result.
from gelato.agents.orchestrator import Outcome, orchestrate, resolve_agents
from gelato.agents.refinement import RefinementConfig, RefinementStep, plan_refinement
from gelato.agents.result import ReshapeResult
from gelato.agents.strategies import (
    AGENTS,
    Adjustments,
    AgentContext,
    Attempt,
    Strategy,
    deviation_score,
    priority_order,
    run_agent,
    user_order,
)

__all__ += [
    "AGENTS",
    "Adjustments",
    "AgentContext",
    "Attempt",
    "Outcome",
    "RefinementConfig",
    "RefinementStep",
    "ReshapeResult",
    "Strategy",
    "deviation_score",
    "orchestrate",
    "plan_refinement",
    "priority_order",
    "resolve_agents",
    "run_agent",
    "user_order",
]
