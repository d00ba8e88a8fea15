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
