"""Agents: the four strategies, the observer, the refinement planner and their orchestration."""

from gelato.agents.certified import CertifyConfig, CertifyOutcome, certify, prove_linear_conflicts
from gelato.agents.checks import CHECKS, CheckKind, Observation
from gelato.agents.footprint import LineInterval, line_interval
from gelato.agents.observer import Observer, observe
from gelato.agents.orchestrator import Outcome, orchestrate, resolve_agents
from gelato.agents.refinement import RefinementConfig, RefinementStep, plan_refinement
from gelato.agents.result import ReshapeResult
from gelato.agents.safety import bending_energy, safety_report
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
from gelato.agents.verdict import Check, ObserverConfig, Safety, Verdict

__all__ = [
    "AGENTS",
    "CHECKS",
    "Adjustments",
    "AgentContext",
    "Attempt",
    "CertifyConfig",
    "CertifyOutcome",
    "Check",
    "CheckKind",
    "LineInterval",
    "Observation",
    "Observer",
    "ObserverConfig",
    "Outcome",
    "RefinementConfig",
    "RefinementStep",
    "ReshapeResult",
    "Safety",
    "Strategy",
    "Verdict",
    "bending_energy",
    "certify",
    "deviation_score",
    "line_interval",
    "observe",
    "orchestrate",
    "plan_refinement",
    "priority_order",
    "prove_linear_conflicts",
    "resolve_agents",
    "run_agent",
    "safety_report",
    "user_order",
]
