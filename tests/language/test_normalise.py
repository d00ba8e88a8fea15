"""Constructions rewritten before the grammar reads them (gelato.language.normalise): each rule on the
words, then end to end with paraphrases of its family, and the wording it must leave alone."""

from __future__ import annotations

import pytest

from gelato.language import parse_instruction
from gelato.language.tokens import tokenize

from .edit_records import normalised_words as _words
from .edit_records import records as _records


@pytest.mark.parametrize(
    ("text", "words"),
    [("speed it up", "speed up it"), ("bump the speed up by 10 %", "bump up the speed by 10"),
     ("carry it on 5 cm", "carry on it 5 cm"), ("smooth the corners out", "smooth out the corners"),
     ("no overflying the vase", "no flying over the vase"), ("three more inches", "three inches"),
     ("stay at or below 1.2 m", "stay below 1.2 m"), ("on reaching the goal", "after reaching the goal"),
     ("on approaching the mug", "when approaching the mug"),
     ("the moment the gripper gets close", "when the gripper gets close"),
     ("up to the vase, go slowly", "until the vase go slowly"), ("finish right at the vase",
                                                                 "finish at the vase"),
     ("keep out of the vase's airspace", "keep out of the airspace above the vase"),
     ("the vase's vicinity", "the vicinity of the vase"), ("as you near the vase", "when you near the vase")],
)  # fmt: skip
def test_each_construction_becomes_the_canonical_words(text, words):
    assert _words(text, objects=("vase", "mug")) == words


@pytest.mark.parametrize(
    "text",
    ["pick it up", "go up to the shelf", "move right at the end", "as you go along", "as well as the vase",
     "5 more of them", "on the table", "up to 10 cm", "the second quadrant"],
)  # fmt: skip
def test_what_no_construction_rewrites(text):
    """A manipulation stays one ("pick it up"), a move "up to" X stays a move, "right" after a verb of
    moving is a direction, the tables' own phrases and a "more" before no unit stay."""
    assert _words(text, objects=("vase", "shelf", "table")) == " ".join(
        t.text for t in tokenize(text) if t.kind != "punct"
    )


def test_more_units_read_like_the_units_then_more(scenes):
    """ "5 more centimetres" is read as "5 centimetres more" always was (the grammar's "more" is a filler)."""
    for text in ("go 5 more centimetres to the left", "go 5 centimetres more to the left"):
        out = parse_instruction(text, scenes["kitchen"])
        assert _records(out) == [{"type": "cartesian", "direction": "left", "amount": 0.05}]


def test_no_word_of_a_scene_object_is_rewritten():
    assert _words("stay away from the overfly", objects=("overfly",)) == "stay away from the overfly"


def test_the_words_keep_the_offsets_of_what_was_written(scenes):
    text = "speed it up near the kettle"
    (c,) = parse_instruction(text, scenes["kitchen"])["constraints"]
    assert c["text"] == text


@pytest.mark.parametrize(
    ("scene", "text", "records"),
    [# a particle verb split by its object
     ("kitchen", "slow it down near the kettle", [{"type": "speed", "direction": "slower",
                                                   "target": "kettle"}]),
     ("kitchen", "speed things up after passing the toaster",
      [{"type": "section", "direction": "faster", "target": "toaster", "event": "after"}]),
     ("kitchen", "turn the speed down on descents", [{"type": "climb", "direction": "slower",
                                                      "slope": "falling"}]),
     ("kitchen", "crank the pace up by 20 %", [{"type": "speed", "direction": "faster", "factor": 1.2}]),
     ("kitchen", "round the bends off", [{"type": "smooth_corners"}]),
     # "over-" + a verb of moving
     ("playroom", "no overflying the rubber duck", [{"type": "not_over", "target": "rubber duck"}]),
     ("playroom", "never overfly the xylophone", [{"type": "not_over", "target": "xylophone"}]),
     # more units, "at or below"
     ("kitchen", "go 5 more centimetres past the goal", [{"type": "extend", "amount": 0.05}]),
     ("workbench", "keep the height at or above 0.9 m", [{"type": "bound", "direction": "down",
                                                          "limit": 0.9}]),
     # a space named by its owner
     ("kitchen", "keep out of the kettle's airspace", [{"type": "not_over", "target": "kettle"}]),
     ("kitchen", "stay clear of the cutting board's airspace", [{"type": "not_over",
                                                                 "target": "cutting board"}]),
     # times and subordinators
     ("kitchen", "upon arriving at the goal, continue 10 cm up", [{"type": "extend", "direction": "up",
                                                                  "amount": 0.1}]),
     ("kitchen", "on approaching the toaster, slow down", [{"type": "speed", "direction": "slower",
                                                            "target": "toaster"}]),
     ("kitchen", "the instant you come within 5 cm of the vase, stop", [{"type": "stop", "target": "vase",
                                                                         "within": 0.05}]),
     ("pantry", "finish early as you approach the shelf", [{"type": "stop", "target": "shelf"}]),
     ("kitchen", "up to the toaster, keep it slow", [{"type": "section", "direction": "slower",
                                                      "target": "toaster", "event": "until"}]),
     # a precise place
     ("living_room", "finish right at the teddy bear", [{"type": "endpoint", "end": "goal",
                                                         "target": "teddy bear",
                                                         "relation": "at"}])],
)  # fmt: skip
def test_paraphrases_of_each_construction(scenes, scene, text, records):
    out = parse_instruction(text, scenes[scene])
    assert _records(out) == records
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    ("text", "records"),
    [("stay away from the red bowl as well as the vase",  # "as well as" is no "when"
      [{"type": "distance", "direction": "farther", "target": "red bowl"},
       {"type": "distance", "direction": "farther", "target": "vase"}]),
     ("accelerate gradually as you near the end", [{"type": "profile", "direction": "faster",
                                                   "kind": "accelerate"}]),
     ("move right at the end", [{"type": "endpoint", "direction": "right", "end": "goal"}])],
)  # fmt: skip
def test_near_misses_keep_their_reading(scenes, text, records):
    out = parse_instruction(text, scenes["kitchen"])
    assert _records(out) == records
    assert out["unsupported"] == []


def test_a_manipulation_split_by_its_object_stays_unsupported(scenes):
    out = parse_instruction("pick it up", scenes["kitchen"])
    assert out["constraints"] == [] and len(out["unsupported"]) == 1
