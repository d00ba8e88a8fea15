"""Inflections of the tables' verbs (gelato.language.morphology): every form of a listed verb reads like the
verb, and a form some table lists itself keeps that table's meaning."""

from __future__ import annotations

import pytest

from gelato.language import parse_instruction
from gelato.language.lexicon import phrase_table
from gelato.language.morphology import VERBS, inflections, with_inflections

from .edit_records import records as _records


@pytest.mark.parametrize(
    ("verb", "forms"),
    [("lift", {"lifts", "lifted", "lifting"}), ("stop", {"stops", "stopped", "stopping"}),
     ("rise", {"rises", "rose", "risen", "rising"}), ("smooth", {"smooths", "smoothed", "smoothing"}),
     ("carry", {"carries", "carried", "carrying"}), ("zigzag", {"zigzags", "zigzagged", "zigzagging"}),
     ("descend", {"descends", "descended", "descending"}), ("speed", {"speeds", "sped", "speeding"})],
)  # fmt: skip
def test_regular_and_irregular_forms(verb, forms):
    assert verb in VERBS
    assert inflections(verb) == forms


def test_every_form_differs_from_its_verb_and_is_one_word():
    for verb in VERBS:
        assert all(form != verb and " " not in form for form in inflections(verb)), verb


def test_a_form_a_table_lists_keeps_that_tables_meaning():
    table = phrase_table()
    assert table[("rising",)].category == "slope"  # "rise" is a move up; "rising" a slope
    assert table[("descending",)].category == "slope"
    assert table[("lifting",)].category == "action"  # made from "lift": a move up
    assert table[("slowed", "down")] == table[("slow", "down")]


def test_only_the_listed_verbs_and_phrases_led_by_them_are_inflected():
    made = with_inflections([("back",), ("lift",), ("slow", "down"), ("left",)])
    assert set(made) == {("lifts",), ("lifted",), ("lifting",), ("slows", "down"), ("slowed", "down"),
                         ("slowing", "down")}  # fmt: skip
    assert made[("slowed", "down")] == ("slow", "down")


@pytest.mark.parametrize(
    ("text", "records"),
    [("when the arm is lifting, slow down", [{"type": "climb", "direction": "slower", "slope": "rising"}]),
     ("whenever the gripper lowers, go 10 % faster",
      [{"type": "climb", "direction": "faster", "slope": "falling", "factor": 1.1}]),
     ("if the robot descends, brake", [{"type": "climb", "direction": "slower", "slope": "falling"}]),
     ("the kinks should be softened", [{"type": "smooth_corners"}]),
     ("the corners ought to be rounded off", [{"type": "smooth_corners"}]),
     ("have every corner smoothed", [{"type": "smooth_corners"}]),
     # the verbs of moving the grammar reads as fillers or places, in every form
     ("slow down when it gets near the wine glass", [{"type": "speed", "direction": "slower",
                                                      "target": "wine glass"}]),
     ("stop once the gripper nears the kettle", [{"type": "stop", "target": "kettle"}]),
     ("speed up once it has got past the vase", [{"type": "section", "direction": "faster", "target": "vase",
                                                  "event": "after"}])],
)  # fmt: skip
def test_inflected_verbs_read_like_their_verb(edit_kitchen, text, records):
    out = parse_instruction(text, edit_kitchen)
    assert _records(out) == records
    assert out["unsupported"] == []


def test_an_inflected_move_is_still_a_move_outside_a_condition(edit_kitchen):
    out = parse_instruction("the path should be lifted by 3 cm", edit_kitchen)
    assert _records(out) == [{"type": "cartesian", "direction": "up", "amount": 0.03}]
