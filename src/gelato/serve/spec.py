"""What the OpenAPI page (``/docs``) says of each endpoint: request bodies, answers, errors.

The bodies are read by the server itself (so that their size is bounded while they arrive and a
``NaN`` is malformed, as in files), so their schemas are declared here rather than derived from
models. They describe; the sample reader and the constraint records validate.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel

__all__ = ["PARSE_BODY", "RESHAPE_BODY", "ErrorBody", "error_responses"]


class ErrorBody(BaseModel):
    """Every refusal and failure: one sentence saying what was wrong and what would be valid."""

    error: str


_WAYPOINT = {
    "type": "array",
    "items": {"type": "number"},
    "minItems": 4,
    "maxItems": 4,
    "description": "[x, y, z, v]: metres and m/s in the scene frame",
}
_OBJECT = {
    "type": "object",
    "required": ["name"],
    "description": "a primitive: shape sphere | cuboid | cylinder | cone | capsule | plane with its "
    "parameters (radius, height, size), position, quaternion_xyzw; or an OVITA point {name, x, y, z}",
    "properties": {
        "name": {"type": "string"},
        "shape": {"type": "string", "enum": ["sphere", "cuboid", "cylinder", "cone", "capsule", "plane"]},
        "position": {"type": "array", "items": {"type": "number"}, "minItems": 3, "maxItems": 3},
        "quaternion_xyzw": {"type": "array", "items": {"type": "number"}, "minItems": 4, "maxItems": 4},
        "radius": {"type": "number"},
        "height": {"type": "number"},
        "size": {"type": "array", "items": {"type": "number"}},
        "attributes": {"type": "object"},
    },
}
_SCENE_PROPERTIES: dict[str, Any] = {
    "objects": {"type": "array", "items": _OBJECT},
    "axes": {
        "type": ["object", "null"],
        "description": 'direction words, e.g. {"right": [1, 0, 0], ...}; null: the default axes',
    },
    "instruction": {"type": "string"},
    "instructions": {"type": "array", "items": {"type": "string"}, "description": "separate commands"},
}
_EXAMPLE = {
    "objects": [
        {"name": "red bowl", "shape": "cylinder", "position": [0.1, 0.25, 0.78], "radius": 0.08,
         "height": 0.06},
        {"name": "table", "shape": "cuboid", "position": [0.0, 0.2, 0.72], "size": [1.2, 0.8, 0.04]},
    ],
    "trajectory": [[-0.5, 0.0, 0.95, 0.2], [-0.25, 0.1, 0.95, 0.2], [0.0, 0.2, 0.95, 0.2],
                   [0.25, 0.3, 0.95, 0.2], [0.5, 0.4, 0.95, 0.2]],
    "instruction": "move closer to the red bowl but stay above the table",
}  # fmt: skip


def _body(schema: dict[str, Any], example: dict[str, Any]) -> dict[str, Any]:
    return {
        "requestBody": {
            "required": True,
            "content": {"application/json": {"schema": schema, "example": example}},
        }
    }


PARSE_BODY = _body(
    {
        "type": "object",
        "required": ["objects"],
        "description": "a scene or a whole sample, with 'instruction' or 'instructions'",
        "properties": _SCENE_PROPERTIES,
    },
    {"objects": _EXAMPLE["objects"], "instruction": "approach the red bowl and slow down there"},
)

RESHAPE_BODY = _body(
    {
        "type": "object",
        "required": ["objects", "trajectory"],
        "description": "a sample as gelato reshape reads it; what to do is 'instruction', "
        "'instructions' or a 'constraints' list (solved without parsing; see GET /schema)",
        "properties": {
            **_SCENE_PROPERTIES,
            "trajectory": {"type": "array", "items": _WAYPOINT, "minItems": 2},
            "constraints": {
                "type": "array",
                "items": {"type": "object"},
                "description": "constraint records (GET /schema); instead of an instruction",
            },
            "orientations_xyzw": {"type": "array", "items": {"type": "array", "items": {"type": "number"}}},
            "robot": {"type": "object"},
        },
    },
    _EXAMPLE,
)


def error_responses(*statuses: int) -> dict[int | str, dict[str, Any]]:
    """The ``responses`` entry of an endpoint for these error statuses."""
    meaning = {
        400: "malformed JSON (a NaN or Infinity literal included), not UTF-8, or empty",
        408: "the body did not arrive within the time limit",
        413: "the body is larger than the server takes",
        422: "bad input: more waypoints, objects, constraints or instruction characters than the server "
        "takes, too few waypoints, an unknown or ambiguous object, malformed constraints, a bad option",
        500: "a bug of the server's (logged); the next request works",
        502: "the LLM backend (a start-up option) failed or cannot be reached",
        503: "busy (every worker and queue place taken) or still warming up; see Retry-After",
        504: "over the time limit; the work was abandoned",
    }
    return {s: {"model": ErrorBody, "description": meaning[s]} for s in statuses}
