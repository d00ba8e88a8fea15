"""The embedded parser's discourse rules: ellipsis, anaphora, places, negation, metrics, order, spans."""

from __future__ import annotations

import pytest

from gelato.constraints import parse_constraints
from gelato.errors import AmbiguousObjectError, InputError, UnknownObjectError
from gelato.language import parse_instruction, parse_instructions


def _short(out):
    keep = ("type", "direction", "target", "intensity", "min_distance", "max_distance", "amount", "factor",
            "within", "clearance")  # fmt: skip
    return [{k: c[k] for k in keep if k in c} for c in out["constraints"]]


def test_a_shared_verb_and_an_anaphor(kitchen):
    text = "stay away from the vase and the mug, then approach the table and slow down there"
    out = parse_instruction(text, kitchen)
    assert [(c["type"], c["direction"], c["target"]) for c in out["constraints"]] == [
        ("distance", "farther", "vase"), ("distance", "farther", "white mug"),
        ("distance", "closer", "table"), ("speed", "slower", "table")]  # fmt: skip


def test_a_when_clause_says_where_the_previous_change_applies(kitchen):
    out = parse_instruction("go a bit faster when passing near the red bowl", kitchen)
    assert _short(out) == [{"type": "speed", "direction": "faster", "target": "red bowl", "intensity": 0.7}]
    out = parse_instruction("Near the vase, slow down.", kitchen)
    assert _short(out) == [{"type": "speed", "direction": "slower", "target": "vase", "intensity": 1.0}]


@pytest.mark.parametrize(
    ("text", "direction"),
    [("don't go near the vase", "farther"), ("you are too close to the vase", "farther"),
     ("don't go too close to the vase", "farther"), ("avoid getting close to the vase", "farther"),
     ("never avoid the vase", "closer")],
)  # fmt: skip
def test_negation_and_too_invert(kitchen, text, direction):
    (c,) = parse_instruction(text, kitchen)["constraints"]
    assert (c["type"], c["direction"], c["target"]) == ("distance", direction, "vase")


@pytest.mark.parametrize(
    ("text", "expected"),
    [("keep at least 20 cm from the vase", {"direction": "farther", "min_distance": 0.2}),
     ("stay within 0.3 of the vase", {"direction": "closer", "max_distance": 0.3}),
     ("never come within 5 cm of the vase", {"direction": "farther", "min_distance": 0.05}),
     ("go 10 cm higher", {"type": "cartesian", "direction": "up", "amount": 0.1}),
     ("slow down to half speed near the vase", {"type": "speed", "factor": 0.5}),
     ("go twice as fast", {"type": "speed", "direction": "faster", "factor": 2.0}),
     ("reduce the speed by 25% within 0.2 m of the vase", {"factor": 0.75, "within": 0.2}),
     ("pass 5 cm above the table", {"type": "above", "clearance": 0.05})],
)  # fmt: skip
def test_metric_amounts(kitchen, text, expected):
    (c,) = parse_instruction(text, kitchen)["constraints"]
    assert {k: c.get(k) for k in expected} == pytest.approx(expected)


def test_unsupported_parts_are_reported_and_the_rest_kept(kitchen):
    out = parse_instruction("go left, then do a zig-zag, and add more waypoints; slow down", kitchen)
    assert [c["type"] for c in out["constraints"]] == ["cartesian", "speed"]
    assert [u["text"] for u in out["unsupported"]] == ["do a zig-zag", "add more waypoints"]
    assert all(u["reason"] for u in out["unsupported"])
    assert parse_instruction("there", kitchen)["unsupported"]  # a pronoun with nothing before it


def test_order_and_text_spans(kitchen):
    text = "Go LEFT, and avoid the Vase. Then slow down!"
    out = parse_instruction(text, kitchen)
    assert [c["order"] for c in out["constraints"]] == [0, 1, 2]
    assert [c["text"] for c in out["constraints"]] == ["Go LEFT", "avoid the Vase", "slow down"]
    parse_constraints(out["constraints"], target_names=kitchen.names)
    both = parse_instructions(["avoid the vase", "go faster near it"], kitchen)
    assert [(c["order"], c.get("target")) for c in both["constraints"]] == [(0, "vase"), (1, "vase")]


def test_importance_from_fragility_and_emphasis(kitchen):
    out = parse_instruction(
        "avoid the table, avoid the vase, above all avoid the mug, ideally go left", kitchen
    )
    assert [c["importance"] for c in out["constraints"]] == [1.0, 1.5, 2.0, 0.5]


def test_errors_name_the_objects(kitchen):
    with pytest.raises(UnknownObjectError, match="objects: red bowl, blue bowl, vase, white mug, table"):
        parse_instruction("approach the piano", kitchen)
    with pytest.raises(AmbiguousObjectError, match="red bowl, blue bowl"):
        parse_instruction("slow down near the bowl", kitchen)
    for empty in ("", "   ", "?!", "..."):
        with pytest.raises(InputError, match="empty"):
            parse_instruction(empty, kitchen)
    with pytest.raises(InputError, match="backends"):
        parse_instruction("go left", kitchen, backend="magic")
    with pytest.raises(InputError):
        parse_instructions([], kitchen)


def test_the_latte_quirks(kitchen):
    assert _short(parse_instruction("walk very faster ", kitchen)) == [
        {"type": "speed", "direction": "faster", "intensity": 1.5}]  # fmt: skip
    assert _short(parse_instruction("stay very closer to the vase", kitchen))[0]["intensity"] == 1.5
    for text in ("upper part", "godown", "staydown", "bottom part"):
        assert parse_instruction(text, kitchen)["constraints"][0]["type"] == "cartesian"


@pytest.mark.parametrize(
    ("text", "ctype", "field", "value"),
    [
        ("go over the vase with 15 cm of clearance", "above", "clearance", 0.15),
        ("pass above the table with 5 cm to spare", "above", "clearance", 0.05),
        ("keep 10 cm of space from the vase", "distance", "min_distance", 0.1),
    ],
)
def test_measure_nouns_after_an_amount_are_not_objects(kitchen, text, ctype, field, value):
    (constraint,) = parse_instruction(text, kitchen)["constraints"]
    assert constraint["type"] == ctype and constraint[field] == pytest.approx(value)
