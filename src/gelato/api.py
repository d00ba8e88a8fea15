"""The top-level pipeline functions re-exported as ``gelato.reshape`` and ``gelato.parse_instruction``."""

from __future__ import annotations

from typing import Any


def parse_instruction(text: str, scene: Any, **options: Any) -> dict[str, Any]:
    """Instruction text -> ``{"constraints": [...], "unsupported": [...]}`` (the ``gelato parse`` output)."""
    from gelato.language import parse_instruction as _parse

    return _parse(text, scene, **options)


def reshape(trajectory: Any, scene: Any, instruction: Any, **options: Any) -> Any:
    """Reshape ``trajectory`` in ``scene`` from text, a list of texts, or a list of constraint dicts."""
    raise NotImplementedError("the reshaping pipeline is being built (issues 3 and 5)")
