"""Noun phrases (gelato.language.noun_phrases): only a noun heads one, the robot's own tool is no object, a
quantity of the motion and the ground name no object — and a real object, in an object slot, still is one
(or an error)."""

from __future__ import annotations

import pytest

from gelato.errors import AmbiguousObjectError, UnknownObjectError
from gelato.language import parse_instruction
from gelato.language.noun_phrases import cannot_head

from .edit_records import records as _records


@pytest.mark.parametrize(
    ("word", "cannot"),
    [("five", True), ("3", True), ("0.5", True), ("reaching", True), ("lifting", True), ("against", True),
     ("out", True), ("no", True), ("ceiling", False), ("building", False), ("timing", False), ("vase", False),
     ("ring", False)],
)  # fmt: skip
def test_what_cannot_head_a_noun_phrase(word, cannot):
    assert cannot_head(word) is cannot


@pytest.mark.parametrize(
    ("scene", "text", "records"),
    [# a number word, a gerund, a preposition where an object would stand
     ("workbench", "zigzag 1 cm wide, spread across four cycles",
      [{"type": "pattern", "kind": "zigzag", "amplitude": 0.005, "periods": 4.0}]),
     ("workbench", "zigzag with 2 cm amplitude over three periods",  # over no object: no "up" either
      [{"type": "pattern", "kind": "zigzag", "amplitude": 0.02, "periods": 3.0}]),
     ("living_room", "don't bump against the sofa", [{"type": "distance", "direction": "farther",
                                                      "target": "sofa"}]),
     ("kitchen", "on getting to the end, keep going 4 cm forward",
      [{"type": "extend", "direction": "front", "amount": 0.04}]),
     # the robot's own tool as the subject, or kept somewhere
     ("workbench", "the hand must never go above 1.1 m", [{"type": "bound", "direction": "up",
                                                           "limit": 1.1}]),
     ("workbench", "the tool should remain below 1.3 m", [{"type": "bound", "direction": "up",
                                                           "limit": 1.3}]),
     ("workbench", "keep the tool above 0.9 m at all times", [{"type": "bound", "direction": "down",
                                                              "limit": 0.9}]),
     # a quantity of the motion
     ("kitchen", "the acceleration must be constant", [{"type": "profile", "direction": "faster",
                                                        "kind": "constant_acceleration"}]),
     ("kitchen", "the deceleration should be a steady 0.2 m/s²",
      [{"type": "profile", "direction": "slower", "kind": "constant_acceleration", "acceleration": 0.2}]),
     # the ground: the plane z = 0
     ("living_room", "keep 15 cm clear of the ground", [{"type": "bound", "direction": "down",
                                                         "limit": 0.15}]),
     ("living_room", "stay 30 cm away from the floor", [{"type": "bound", "direction": "down",
                                                         "limit": 0.3}]),
     ("living_room", "keep within 40 cm of the floor", [{"type": "bound", "direction": "up", "limit": 0.4}])],
)  # fmt: skip
def test_words_that_name_no_object(scenes, scene, text, records):
    out = parse_instruction(text, scenes[scene])
    assert _records(out) == records
    assert out["unsupported"] == []


def test_a_real_object_is_still_one(scenes):
    out = parse_instruction("stay away from the building blocks", scenes["playroom"])
    assert _records(out) == [{"type": "distance", "direction": "farther", "target": "building blocks"}]
    out = parse_instruction("keep 25 cm clear of the sofa", scenes["living_room"])
    assert _records(out) == [
        {"type": "distance", "direction": "farther", "target": "sofa", "min_distance": 0.25}
    ]


def test_an_unknown_noun_in_an_object_slot_is_still_an_error(scenes):
    with pytest.raises(UnknownObjectError):
        parse_instruction("go closer to the piano", scenes["kitchen"])
    with pytest.raises(AmbiguousObjectError):  # "the tool" as an object, not the robot's
        parse_instruction("stay away from the tool", scenes["workbench"])


def test_a_constant_speed_is_not_an_acceleration(scenes):
    out = parse_instruction("the speed must be constant", scenes["kitchen"])
    assert _records(out) == [{"type": "profile", "kind": "constant"}]
