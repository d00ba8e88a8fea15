"""The sixth set's families: glued units, negative subjects, goal descriptions, non-native forms
(gelato.language.normalise_goals, tokens) and context sentences, twins and "but only" limits
(gelato.language.discourse_context). Paraphrases written for the purpose, and near misses that must stay
as they were."""

from __future__ import annotations

from typing import Any

import pytest

from gelato.language import parse_instruction
from gelato.language.tokens import tokenize

from .edit_records import records as _records


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("stop 4in before it", "stop 4 inches before it"),
        ("go 2 in, then stop", "go 2 inches , then stop"),
        ("keep 5 in away", "keep 5 inches away"),
        ("stop 3 in front of it", "stop 3 in front of it"),  # near miss: "in front of"
        ("slow down in 3 in the turns", "slow down in 3 in the turns"),
        ("constant 0.2 m/s + avoid it", "constant 0.2 m s and avoid it"),
        ("speed +2 cm/s", "speed + 2 cm s"),  # near miss: a sign before a number
    ],
)
def test_glued_units_and_plus(text: str, words: str) -> None:
    assert " ".join(t.text for t in tokenize(text)) == words


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("stop 4in before the toaster", [{"type": "stop", "target": "toaster", "within": 0.1016}]),
        ("keep 5 in from the vase", [{"type": "distance", "direction": "farther", "target": "vase",
                                      "min_distance": 0.127}]),
        ("no part of the arm should fly over the toaster", [{"type": "not_over", "target": "toaster"}]),
        ("nothing ever passes over the vase", [{"type": "not_over", "target": "vase"}]),
        ("nothing may go near the kettle",
         [{"type": "distance", "direction": "farther", "target": "kettle"}]),
        ("trapezoidal 0.2 m/s", [{"type": "profile", "kind": "trapezoidal", "speed": 0.2}]),
        ("constant speed 0.2 m/s + avoid the vase", [{"type": "profile", "kind": "constant", "speed": 0.2},
                                                      {"type": "distance", "direction": "farther",
                                                       "target": "vase"}]),
        ("don't go over the vase; don't go over it", [{"type": "not_over", "target": "vase"}]),
        ("we don't want the arm to ever be above the toaster", [{"type": "not_over", "target": "toaster"}]),
        ("the height of the arm never should exceed 1.1 m", [{"type": "bound", "direction": "up",
                                                             "limit": 1.1}]),
        ("the gripper has no business going higher than 1.2 m", [{"type": "bound", "direction": "up",
                                                                 "limit": 1.2}]),
        ("there should be no corners sharper than 30 degrees", [{"type": "smooth_corners",
                                                                 "angle_deg": 30.0}]),
        ("the arm must not carry on past the kettle", [{"type": "stop", "target": "kettle"}]),
        ("Before to reach the kettle, the velocity should be halved.",
         [{"type": "section", "target": "kettle", "factor": 0.5}]),
        ("In the corners more sharp than 50 degrees, cut please the speed of 30 percent.",
         [{"type": "turn_speed", "direction": "slower", "angle_deg": 50.0, "factor": 0.7}]),
        ("corners >30°: slow down", [{"type": "turn_speed", "direction": "slower", "angle_deg": 30.0}]),
        ("zigzag, 2cm amp, 4 cycles", [{"type": "pattern", "kind": "zigzag", "amplitude": 0.02,
                                        "periods": 4.0}]),
    ],
)  # fmt: skip
def test_sixth_set_families(edit_kitchen: Any, text: str, expected: list[dict[str, Any]]) -> None:
    out = parse_instruction(text, edit_kitchen)
    assert out["unsupported"] == []
    records = _records(out)
    assert len(records) == len(expected), records
    for want in expected:
        assert any(all(r.get(k) == pytest.approx(v) for k, v in want.items()) for r in records), records


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        # a sign before a number stays a speed added; "keep a speed of" stays a speed
        ("keep a speed of 0.2 m/s", [{"type": "profile", "kind": "constant", "speed": 0.2}]),
        # a refusal by a subject that is no negative word stays a refusal
        ("the arm should never pass over the vase", [{"type": "not_over", "target": "vase"}]),
        # a global change said twice stays two (the generator's compound instructions)
        ("go faster but hurry up", [{"type": "speed", "direction": "faster"}] * 2),
        # a "but only" limit the grammar reads keeps its change
        ("slow down, but only near the vase", [{"type": "speed", "direction": "slower", "target": "vase"}]),
    ],
)
def test_near_misses_stay(edit_kitchen: Any, text: str, expected: list[dict[str, Any]]) -> None:
    out = parse_instruction(text, edit_kitchen)
    assert out["unsupported"] == []
    records = _records(out)
    assert len(records) == len(expected), records
    for want in expected:
        assert any(all(r.get(k) == v for k, v in want.items()) for r in records), records


def test_the_speed_is_double_is_no_request_to_double(edit_kitchen: Any) -> None:
    out = parse_instruction("the speed is double what I want", edit_kitchen)
    assert all(c.get("factor") != 2.0 for c in out["constraints"])


def test_a_change_limited_by_but_only_is_reported_with_its_limit(edit_kitchen: Any) -> None:
    out = parse_instruction("a sine wave please, but only in the part close to the kettle", edit_kitchen)
    assert out["constraints"] == []
    assert any("sine" in u["text"] for u in out["unsupported"])


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("The kettle was just filled. Keep away from the kettle.", [("distance", "kettle")]),
        ("We are filming this one. Stay below 1 m.", [("bound", None)]),
        (
            "Two things. First, avoid the kettle. Second, stay below 1 m.",
            [("distance", "kettle"), ("bound", None)],
        ),
        ("Three things. Slow down near the vase", [("speed", "vase")]),
    ],
)
def test_context_sentences_ask_for_nothing(edit_kitchen: Any, text: str, expected: list[Any]) -> None:
    out = parse_instruction(text, edit_kitchen)
    assert out["unsupported"] == []
    assert [(c["type"], c.get("target")) for c in out["constraints"]] == expected


@pytest.mark.parametrize(
    ("text", "count"),
    [
        ("The path is too close to the vase. Also, stay below 1 m.", 2),  # a complaint is a request
        ("I want it slower. This is for a demo.", 1),  # a wish is a request
        ("The arm shouldn't go over the kettle. Keep below 1 m.", 2),
    ],
)
def test_complaints_and_wishes_stay_requests(edit_kitchen: Any, text: str, count: int) -> None:
    out = parse_instruction(text, edit_kitchen)
    assert len(out["constraints"]) == count
    assert out["unsupported"] == []


def test_only_context_is_still_reported(edit_kitchen: Any) -> None:
    out = parse_instruction("The kettle was just filled. The vase is new.", edit_kitchen)
    assert out["constraints"] == []
    assert out["unsupported"]


def test_a_wish_in_its_own_sentence_is_read(edit_kitchen: Any) -> None:
    out = parse_instruction("We need it calmer. Stay below 1 m.", edit_kitchen)
    assert [c["type"] for c in out["constraints"]] == ["speed", "bound"]
    assert out["unsupported"] == []


def test_a_place_without_its_change_is_no_context(edit_kitchen: Any) -> None:
    out = parse_instruction("keep away from the vase. Near the kettle.", edit_kitchen)
    assert out["unsupported"] or len(out["constraints"]) == 2
