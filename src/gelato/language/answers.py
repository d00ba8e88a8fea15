"""What the LLM backend asks for (a JSON Schema) and how it checks what comes back.

The answer schema is :func:`gelato.constraints.constraint_json_schema` plus an ``unsupported`` list,
rewritten for OpenAI's strict structured outputs: every object closed
(``additionalProperties: false``) with all its properties required, optional ones made nullable,
``oneOf`` -> ``anyOf``, no ``discriminator`` / ``default`` / bounds (pydantic checks those after).

An answer is *data*: it is parsed with :func:`json.loads` and validated, never evaluated. Checking
it means: JSON object with a ``constraints`` list, each target grounded to an exact scene name
(case, synonyms and typos tolerated; unknown or ambiguous names rejected), every record valid for
:func:`gelato.constraints.parse_constraints`, ``order`` made 0..K-1, and an ``unsupported`` list of
``{"text", "reason"}``. Each failure is an :class:`AnswerError` whose message is sent back to the
model on a retry.
"""

from __future__ import annotations

import copy
import json
import re
from collections.abc import Sequence
from typing import Any

from gelato.constraints import constraint_json_schema, parse_constraints
from gelato.errors import GelatoError
from gelato.language.grounding import Grounder

__all__ = ["AnswerError", "answer_schema", "strict_schema", "validate_answer"]

_DROP_KEYS = ("default", "discriminator", "minLength", "maxLength", "minimum", "maximum",
              "exclusiveMinimum", "exclusiveMaximum")  # fmt: skip
_FENCE = re.compile(r"^\s*```(?:json)?\s*(.*?)\s*```\s*$", re.DOTALL)


class AnswerError(GelatoError):
    """An LLM answer that cannot be used (the message says why, for the retry prompt)."""


def answer_schema() -> dict[str, Any]:
    """``{"constraints": [...], "unsupported": [...]}`` with a ``text`` field on each constraint."""
    schema = constraint_json_schema()
    for definition in schema.get("$defs", {}).values():
        definition.setdefault("properties", {})["text"] = {
            "type": "string",
            "description": "the words of the instruction this constraint comes from",
        }
        # the discriminator is never optional (strict mode would otherwise let a model answer null)
        required = definition.setdefault("required", [])
        if "type" in definition["properties"] and "type" not in required:
            required.append("type")
    schema["properties"]["unsupported"] = {
        "type": "array",
        "items": {
            "type": "object",
            "properties": {"text": {"type": "string"}, "reason": {"type": "string"}},
            "required": ["text", "reason"],
        },
    }
    schema["required"] = ["constraints", "unsupported"]
    return schema


def _nullable(prop: dict[str, Any]) -> dict[str, Any]:
    options = prop.get("anyOf")
    if isinstance(options, list) and any(o.get("type") == "null" for o in options):
        return prop
    core = {k: v for k, v in prop.items() if k not in ("title", "description")}
    out: dict[str, Any] = {k: prop[k] for k in ("title", "description") if k in prop}
    out["anyOf"] = [core, {"type": "null"}]
    return out


def _strict(node: Any) -> Any:
    if isinstance(node, list):
        return [_strict(n) for n in node]
    if not isinstance(node, dict):
        return node
    node = {k: _strict(v) for k, v in node.items() if k not in _DROP_KEYS}
    if "oneOf" in node:
        node["anyOf"] = node.pop("oneOf")
    if "const" in node:
        node["enum"] = [node.pop("const")]
    if node.get("type") == "object" and "properties" in node:
        required = set(node.get("required", ()))
        props = node["properties"]
        node["properties"] = {k: (v if k in required else _nullable(v)) for k, v in props.items()}
        node["required"] = list(props)
        node["additionalProperties"] = False
    return node


def strict_schema(schema: dict[str, Any] | None = None) -> dict[str, Any]:
    """``schema`` (default :func:`answer_schema`) rewritten for strict structured outputs."""
    result: dict[str, Any] = _strict(copy.deepcopy(schema if schema is not None else answer_schema()))
    return result


def _loads(content: str) -> Any:
    text = content.strip()
    fenced = _FENCE.match(text)
    if fenced:
        text = fenced.group(1)
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise AnswerError(
            f"the answer is not valid JSON ({exc.msg} at line {exc.lineno}, column {exc.colno})"
        ) from None


def _ground_target(raw: dict[str, Any], index: int, grounder: Grounder, names: Sequence[str]) -> None:
    target = raw.get("target")
    if target is None or target in names:
        return
    if not isinstance(target, str):
        raise AnswerError(f"constraint {index}: 'target' must be an object name, got {target!r}")
    try:
        resolved = grounder.resolve(target)
    except GelatoError as exc:
        raise AnswerError(f"constraint {index}: {exc}") from None
    if len(resolved) != 1:
        raise AnswerError(f"constraint {index}: {target!r} could be any of {', '.join(resolved)}; name one")
    raw["target"] = resolved[0]


def validate_answer(
    content: str | None, grounder: Grounder, names: Sequence[str], default_text: str = ""
) -> tuple[list[dict[str, Any]], list[dict[str, str]]]:
    """Check one answer (see the module docstring) -> (constraint dicts, unsupported dicts).

    Raises:
        AnswerError: the answer is unusable; the message says what to fix.
    """
    if not content or not content.strip():
        raise AnswerError("the answer is empty")
    data = _loads(content)
    if not isinstance(data, dict) or not isinstance(data.get("constraints"), list):
        raise AnswerError('the answer must be a JSON object with a "constraints" list')
    constraints: list[dict[str, Any]] = []
    for i, raw in enumerate(data["constraints"]):
        if not isinstance(raw, dict):
            raise AnswerError(f"constraint {i} must be a JSON object, got {type(raw).__name__}")
        item = {k: v for k, v in raw.items() if v is not None}
        _ground_target(item, i, grounder, names)
        if not isinstance(item.get("text"), str) or not item["text"].strip():
            item["text"] = default_text
        constraints.append(item)
    try:
        records = parse_constraints(constraints, target_names=names)
    except GelatoError as exc:
        raise AnswerError(str(exc)) from None
    # keep the model's sequence but renumber it 0..K-1 (stable for ties and missing orders)
    orders = [getattr(r, "order", None) for r in records]
    ranked = sorted(range(len(constraints)), key=lambda i: (orders[i] is None, orders[i] or 0, i))
    constraints = [dict(constraints[i], order=rank) for rank, i in enumerate(ranked)]
    unsupported = data.get("unsupported") or []
    if not isinstance(unsupported, list) or not all(
        isinstance(u, dict) and isinstance(u.get("text"), str) and isinstance(u.get("reason"), str)
        for u in unsupported
    ):
        raise AnswerError('"unsupported" must be a list of {"text": ..., "reason": ...} objects')
    return constraints, [{"text": u["text"], "reason": u["reason"]} for u in unsupported]
