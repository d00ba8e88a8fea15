"""The LLM backend's prompts: package data files in ``gelato/language/prompts/``, versioned.

Templates use ``{name}`` placeholders, filled by plain replacement (JSON braces elsewhere in a
template are left alone). Every rendered message enters the answer cache's key, so editing a prompt
invalidates the cached answers made with the old text.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from functools import cache
from importlib import resources
from typing import Any

__all__ = ["PROMPT_VERSION", "load_prompt", "render", "scene_summary"]

#: bumped whenever a prompt's meaning changes.
PROMPT_VERSION = "2"

_NAMES = ("system", "user", "retry", "schema_hint")


@cache
def load_prompt(name: str) -> str:
    """The text of ``prompts/<name>.md`` (one of system, user, retry, schema_hint)."""
    if name not in _NAMES:
        raise KeyError(f"no prompt {name!r}; prompts: {', '.join(_NAMES)}")
    return resources.files("gelato.language").joinpath(f"prompts/{name}.md").read_text(encoding="utf-8")


def render(name: str, **values: str) -> str:
    """The prompt with each ``{key}`` replaced by ``values[key]``."""
    text = load_prompt(name)
    for key, value in values.items():
        text = text.replace("{" + key + "}", value)
    return text.strip()


def _round(value: Any) -> Any:
    if isinstance(value, float):
        return round(value, 3)
    if isinstance(value, list | tuple):
        return [_round(v) for v in value]
    return value


def scene_summary(scene: Any) -> tuple[str, str]:
    """(one JSON line per object, the direction words) for the user prompt."""
    lines = []
    for obj in getattr(scene, "objects", scene):
        if isinstance(obj, str):
            lines.append(json.dumps({"name": obj}))
            continue
        entry: dict[str, Any] = {"name": obj.name}
        primitive = getattr(obj, "primitive", None)
        if primitive is not None:
            entry["shape"] = primitive.shape
            entry["position"] = _round(primitive.pose.position.tolist())
            entry.update({k: _round(v) for k, v in primitive.parameters().items()})
        attributes: Mapping[str, Any] = getattr(obj, "attributes", {}) or {}
        if attributes:
            entry["attributes"] = dict(attributes)
        lines.append(json.dumps(entry, sort_keys=True, default=str))
    axes = getattr(scene, "axes", None)
    if axes is not None:
        words = ", ".join(f"{w} = {_round(getattr(axes, w).tolist())}" for w in ("right", "front", "up"))
        words += " (left, back and down are the opposites)"
    else:
        words = "right = +x, front = +y, up = +z (left, back and down are the opposites)"
    return "\n".join(lines) or "(no objects)", words


def instructions_block(texts: Sequence[str]) -> str:
    """The instructions, one per line; numbered when there are several separate commands."""
    if len(texts) == 1:
        return texts[0]
    return "\n".join(f"{i + 1}. {t}" for i, t in enumerate(texts))
