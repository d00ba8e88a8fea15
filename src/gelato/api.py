"""The top-level pipeline functions re-exported as ``gelato.reshape`` and ``gelato.parse_instruction``.

Until the agents land (issue 5), :func:`reshape` runs one pass of the engine (:mod:`gelato.engine`):
the fields of every constraint at once, one solve, the safety guarantee. Its result already has the
contract's shape (``.trajectory``, ``.success``, ``.to_dict()``); ``checks`` stays empty because no
observer judges the constraints yet, so ``success`` only means "ran, and the path is safe".
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from typing import Any

import numpy as np

from gelato.errors import InputError, ValidationError


def parse_instruction(text: str, scene: Any, **options: Any) -> dict[str, Any]:
    """Instruction text -> ``{"constraints": [...], "unsupported": [...]}`` (the ``gelato parse`` output)."""
    from gelato.language import parse_instruction as _parse

    return _parse(text, scene, **options)


@dataclass(frozen=True)
class SinglePassResult:
    """Result of :func:`reshape` while it runs one optimiser pass.

    Attributes:
        trajectory: the reshaped path (same number of waypoints as the input).
        original: the input path.
        constraints: the constraint dicts that were applied.
        unsupported: parts of the instruction no constraint covers (from the parser).
        solve: the engine's full diagnostics.
    """

    trajectory: Any
    original: Any
    constraints: list[dict[str, Any]]
    unsupported: list[dict[str, Any]] = field(default_factory=list)
    solve: Any = None

    @property
    def success(self) -> bool:
        return bool(self.solve is not None and self.solve.safe and not self.unsupported)

    def to_dict(self) -> dict[str, Any]:
        """The ``OUT.json`` of ``shared/contracts.md``."""
        clearance = self.solve.min_clearance
        diagnostics = self.solve.to_dict()
        del diagnostics["trajectory"]
        return {
            "trajectory": self.trajectory.to_list(),
            "original": self.original.to_list(),
            "constraints": self.constraints,
            "checks": [],
            "safety": {
                "min_clearance": float(clearance) if np.isfinite(clearance) else None,
                "penetrating_waypoints": int(self.solve.penetrating_waypoints),
            },
            "unsupported": self.unsupported,
            "success": self.success,
            "agent": "single-pass",
            "rounds": 1,
            "agents": [{"name": "single-pass", "success": self.success, "rounds": 1}],
            "diagnostics": diagnostics,
        }


def _constraints_from(instruction: Any, scene: Any) -> tuple[list[Any], list[dict[str, Any]]]:
    """Constraint records and unsupported parts from text, a list of texts, or constraint dicts."""
    items = [instruction] if isinstance(instruction, (str, Mapping)) else list(instruction)
    texts = [i for i in items if isinstance(i, str)]
    if texts and len(texts) != len(items):
        raise InputError("give either instruction texts or constraint dicts, not a mix of both")
    if not texts:
        return items, []
    try:
        from gelato.language import parse_instruction as _parse
    except ImportError:
        raise InputError(
            "text instructions need the language layer (gelato.language), which is not installed yet; "
            "pass constraint dicts instead"
        ) from None
    constraints: list[Any] = []
    unsupported: list[dict[str, Any]] = []
    for text in texts:
        parsed = _parse(text, scene)
        constraints += parsed.get("constraints", [])
        unsupported += parsed.get("unsupported", [])
    return constraints, unsupported


def reshape(trajectory: Any, scene: Any, instruction: Any, **options: Any) -> Any:
    """Reshape ``trajectory`` in ``scene`` from text, a list of texts, or a list of constraint dicts.

    Args:
        trajectory: a :class:`~gelato.trajectory.Trajectory` or an ``(N, 4)`` array ``[x, y, z, v]``.
        scene: a :class:`~gelato.scene.Scene`.
        instruction: constraint dicts/records (no parsing), or text (needs :mod:`gelato.language`).
        **options: ``config=EngineConfig(...)`` and/or any :class:`~gelato.engine.EngineConfig` field.

    Raises:
        ConstraintError: a malformed constraint or an unknown target.
        ValidationError: an unknown option or a bad trajectory.
    """
    from gelato.constraints import constraints_to_dicts, parse_constraints
    from gelato.engine import EngineConfig, reshape_once
    from gelato.trajectory import Trajectory

    config = options.pop("config", None) or EngineConfig()
    valid = {f.name for f in fields(EngineConfig)}
    unknown = sorted(set(options) - valid)
    if unknown:
        raise ValidationError(
            f"unknown option(s) {', '.join(unknown)}; options: config, {', '.join(sorted(valid))}"
        )
    config = replace(config, **options) if options else config
    traj = trajectory if isinstance(trajectory, Trajectory) else Trajectory(np.asarray(trajectory))
    raw, unsupported = _constraints_from(instruction, scene)
    records = parse_constraints(raw, scene.names)
    result = reshape_once(traj, scene, records, config)
    return SinglePassResult(result.trajectory, traj, constraints_to_dicts(records), unsupported, result)


__all__ = ["SinglePassResult", "parse_instruction", "reshape"]
