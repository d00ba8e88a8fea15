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

__all__ = ["EDIT_EXAMPLES", "PROMPT_VERSION", "edit_types", "load_prompt", "render", "scene_summary"]

#: bumped whenever a prompt's meaning changes (3: the edits of issue #21).
PROMPT_VERSION = "3"

#: the records of issue #21 (docs/edits.md) the system prompt lists, each with how users say it; their
#: fields, allowed values and units come from the records' JSON Schema (:func:`edit_types`).
EDIT_EXAMPLES: dict[str, str] = {
    "extend": '"go 15 cm to the left after reaching the goal" -> direction "left", amount 0.15; "continue 20 '
    'cm further", "overshoot the goal by 30 cm" -> direction null, amount 0.2 / 0.3',
    "stop": '"stop when you get near the red bowl" -> target; "stop 10 cm before the mug" -> within 0.1 '
    '("stop at the end" is a decelerate profile with "stop": true instead)',
    "section": '"keep 0.1 m/s after passing the bowl" -> event "after", speed 0.1; "move slowly until you '
    'have passed the mug" -> event "until", direction "slower"; "before passing X" is "until"',
    "not_over": '"do not fly over the toy airplane", "stay out of the space above the X"',
    "bound": '"never go higher than 96 cm" -> direction "up", limit 0.96; "stay above 0.8 m" -> "down", '
    '0.8; "x positive" -> axis "x", min 0; "keep y between -0.3 and 0.3" -> axis "y", min -0.3, max 0.3; '
    '"stay in the first quadrant" -> two records (x min 0, y min 0)',
    "turn_speed": '"slow down in the sharp turns" -> "slower"; "reduce the speed where the path turns by '
    'more than 45 degrees" -> angle_deg 45; "take the bends at half speed" -> factor 0.5',
    "smooth_corners": '"smooth out the sharp corners", "round the corners"; "smooth corners sharper than 60 '
    'degrees" -> angle_deg 60',
    "climb": '"speed up while climbing" -> slope "rising", "faster"; "whenever you move down go 0.1 m/s '
    'slower" -> "falling", "slower", delta 0.1; "halve the speed on descents" -> factor 0.5',
    "pattern": '"zigzag with 3 cm amplitude" -> kind "zigzag", amplitude 0.03; "move in a sine wave with 2 '
    'cm amplitude over 4 periods" -> kind "sine", amplitude 0.02, periods 4',
}
#: how users say the profile kinds of issue #21
PROFILE_EXAMPLES: dict[str, str] = {
    "trapezoidal": '"use a trapezoidal velocity profile", "ramp up, cruise, ramp down" (optional "speed": '
    "the cruise speed)",
    "constant_acceleration": '"keep a constant acceleration", "accelerate at a constant 0.3 m/s²" -> '
    'acceleration 0.3, direction "faster" ("slower" for a constant deceleration); an acceleration, never a '
    "constant speed",
}
_COMMON = ("type", "intensity", "importance", "order")

_NAMES = ("system", "user", "retry", "schema_hint")


@cache
def load_prompt(name: str) -> str:
    """The text of ``prompts/<name>.md`` (one of system, user, retry, schema_hint)."""
    if name not in _NAMES:
        raise KeyError(f"no prompt {name!r}; prompts: {', '.join(_NAMES)}")
    return resources.files("gelato.language").joinpath(f"prompts/{name}.md").read_text(encoding="utf-8")


def _field(name: str, prop: dict[str, Any], required: bool) -> str:
    options = prop.get("anyOf", [prop])
    kinds = []
    for option in options:
        if "enum" in option:
            kinds.append(" | ".join(json.dumps(v) for v in option["enum"]))
        elif option.get("type") == "null":
            continue
        elif "const" in option:
            kinds.append(json.dumps(option["const"]))
        elif option.get("type"):
            kinds.append(str(option["type"]))
    text = f'"{name}" ({", ".join(kinds) or "any"}'
    text += ", required)" if required else ", or null)"
    if prop.get("description"):
        text += f": {prop['description']}"
    return text


@cache
def edit_types() -> str:
    """The system prompt's lines for the records of issue #21, built from their JSON Schema (field names,
    allowed values, descriptions) and :data:`EDIT_EXAMPLES`."""
    from gelato.constraints import CONSTRAINT_TYPES

    lines = []
    for name, example in EDIT_EXAMPLES.items():
        record = CONSTRAINT_TYPES[name]
        schema = record.model_json_schema()
        required = set(schema.get("required", ()))
        fields = [
            _field(key, prop, key in required)
            for key, prop in schema["properties"].items()
            if key not in _COMMON and not (key == "direction" and prop.get("type") == "null")
        ]
        doc = " ".join((record.__doc__ or "").strip().split("\n\n")[0].split()).replace("``", "")
        listed = "; ".join(fields) or "none besides target"
        lines.append(f'- "{name}": {doc} Fields: {listed}. E.g. {example}.')
    kinds = CONSTRAINT_TYPES["profile"].model_json_schema()["properties"]["kind"]["enum"]
    for kind, example in PROFILE_EXAMPLES.items():
        if kind in kinds:
            lines.append(f'- "profile" with "kind" "{kind}": {example}.')
    return "\n".join(lines)


def render(name: str, **values: str) -> str:
    """The prompt with each ``{key}`` replaced by ``values[key]`` (``{edit_types}``: :func:`edit_types`)."""
    text = load_prompt(name)
    if "{edit_types}" in text and "edit_types" not in values:
        values = {**values, "edit_types": edit_types()}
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
