"""The reshaping engine: constraints -> geometry-aware fields -> Algorithm 1 -> a safe path.

Two steps, each usable on its own (``docs/engine.md``)::

    from gelato.engine import EngineConfig, build_fields, solve, reshape_once
    fields = build_fields(scene, constraints, EngineConfig())   # inspectable: fields.describe()
    result = solve(trajectory, fields)                          # frozen SolveResult with diagnostics
    result = reshape_once(trajectory, scene, constraints)       # both at once

The hot loop lives in :mod:`gelato.engine.kernels` (numba); everything else is plain Python.
"""

from gelato.engine.config import GOAL_MODES, EngineConfig
from gelato.engine.fields import FIELD_BUILDERS, Field, FieldSet, build_fields, constraint_weight
from gelato.engine.solver import FORCE_TERMS, SafetyReport, SolveResult, check_safety, reshape_once, solve

__all__ = [
    "FIELD_BUILDERS",
    "FORCE_TERMS",
    "GOAL_MODES",
    "EngineConfig",
    "Field",
    "FieldSet",
    "SafetyReport",
    "SolveResult",
    "build_fields",
    "check_safety",
    "constraint_weight",
    "reshape_once",
    "solve",
]
