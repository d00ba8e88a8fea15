"""The LLM answer schema in strict form, and answer validation without a server."""

from __future__ import annotations

import json

import pytest

from gelato.language import Grounder
from gelato.language.answers import AnswerError, answer_schema, strict_schema, validate_answer
from gelato.language.templates import PROMPT_VERSION, load_prompt, render


def _objects(node):
    if isinstance(node, dict):
        if node.get("type") == "object" and "properties" in node:
            yield node
        for v in node.values():
            yield from _objects(v)
    elif isinstance(node, list):
        for v in node:
            yield from _objects(v)


def _keys(node):
    if isinstance(node, dict):
        for k, v in node.items():
            yield k
            yield from _keys(v)
    elif isinstance(node, list):
        for v in node:
            yield from _keys(v)


def test_strict_schema_closes_every_object_and_requires_every_property():
    schema = strict_schema()
    objects = list(_objects(schema))
    assert len(objects) >= 6  # root, unsupported item, four constraint records
    for obj in objects:
        assert obj["additionalProperties"] is False
        assert sorted(obj["required"]) == sorted(obj["properties"])
    assert not {"oneOf", "discriminator", "default", "minLength", "minimum", "maximum"} & set(_keys(schema))
    assert "text" in schema["$defs"]["DistanceConstraint"]["properties"]
    assert set(answer_schema()["required"]) == {"constraints", "unsupported"}


def test_validation_grounds_fills_text_and_renumbers(kitchen, recorded):
    grounder = Grounder.from_scene(kitchen)
    records = [
        {"type": "speed", "direction": "slower", "target": "VASE", "order": 5, "text": None},
        {"type": "cartesian", "direction": "up", "order": 2, "target": None},
    ]
    answer = json.dumps({"constraints": records, "unsupported": []})
    constraints, _ = validate_answer(answer, grounder, kitchen.names, "the instruction")
    assert [(c["type"], c["order"]) for c in constraints] == [("cartesian", 0), ("speed", 1)]
    assert constraints[1]["target"] == "vase" and constraints[1]["text"] == "the instruction"
    for bad in (
        "",
        "null",
        '{"constraints": {}}',
        '{"constraints": [], "unsupported": [1]}',
        recorded["malformed"],
    ):
        with pytest.raises(AnswerError):
            validate_answer(bad, grounder, kitchen.names)


def test_prompts_are_package_data():
    assert f"version {PROMPT_VERSION}" in load_prompt("system")
    text = render("user", objects="o", axes="a", instructions="go left", schema_hint="")
    assert "go left" in text and "{" not in text
    with pytest.raises(KeyError):
        load_prompt("nope")
