"""One clause's grammar: room nouns, bounds around amounts, verbs in locative phrases, direction nouns."""

from __future__ import annotations

import pytest

from gelato.language import parse_instruction
from gelato.language.clauses import analyse_segment
from gelato.language.grounding import Grounder
from gelato.language.tokens import Segment, tokenize


def _short(out):
    keep = ("type", "direction", "target", "intensity", "min_distance", "max_distance", "amount", "factor",
            "within", "clearance")  # fmt: skip
    return [{k: c[k] for k in keep if k in c} for c in out["constraints"]]


def _one(text, scene):
    (c,) = _short(parse_instruction(text, scene))
    return c


@pytest.mark.parametrize(
    ("text", "intensity"),
    [("give the vase more room", 1.0), ("Give the vase a little more room.", 0.7),
     ("please give the vase much more room", 1.5), ("give the vase a lot more room", 1.5),
     ("give the vase slightly more room", 0.7), ("give the vase some room", 1.0),
     ("give more space to the vase", 1.0), ("leave enough room around the vase", 1.0),
     ("give the vase a wider berth", 1.0), ("keep some space from the vase", 1.0)],
)  # fmt: skip
def test_room_to_keep_is_a_farther_change(kitchen, text, intensity):
    assert _one(text, kitchen) == {"type": "distance", "direction": "farther", "target": "vase",
                                   "intensity": intensity}  # fmt: skip


@pytest.mark.parametrize(
    ("text", "expected"),
    [("keep a gap of at least 20 cm between the path and the vase", {"min_distance": 0.2}),
     ("keep a margin of 10 cm from the vase", {"min_distance": 0.1}),
     ("keep a safety margin of 5 cm around the vase", {"min_distance": 0.05}),
     ("keep a 20 cm gap from the vase", {"min_distance": 0.2})],
)  # fmt: skip
def test_a_room_noun_with_an_amount_is_a_minimum_distance(kitchen, text, expected):
    c = _one(text, kitchen)
    assert (c["direction"], c["target"]) == ("farther", "vase")
    assert {k: c.get(k) for k in expected} == pytest.approx(expected)


@pytest.mark.parametrize(
    ("text", "ctype"),
    [("pass over the table with some room to spare", "above"),
     ("pass over the table with plenty of clearance", "above"),
     ("go under the table with room to spare", "below")],
)  # fmt: skip
def test_a_room_noun_next_to_another_change_only_qualifies_it(kitchen, text, ctype):
    assert _one(text, kitchen) == {"type": ctype, "target": "table", "intensity": 1.0}


@pytest.mark.parametrize(
    "mover", ["the path", "the gripper", "the end-effector", "the robot", "you", "the tool", "the arm"]
)
def test_between_the_mover_and_an_object_is_a_distance_to_it(kitchen, mover):
    c = _one(f"keep 30 cm or more between {mover} and the vase", kitchen)
    assert c == {"type": "distance", "direction": "farther", "target": "vase", "intensity": 1.0,
                 "min_distance": 0.3}  # fmt: skip


@pytest.mark.parametrize(
    ("text", "direction", "key", "value"),
    [("stay 10 cm or less from the vase", "closer", "max_distance", 0.1),
     ("stay 20 cm or further from the vase", "farther", "min_distance", 0.2),
     ("stay 10 cm max from the vase", "closer", "max_distance", 0.1),
     ("keep within 10 cm or so of the vase", "closer", "max_distance", 0.1),
     ("stay within a 10 cm radius of the vase", "closer", "max_distance", 0.1),
     ("keep at least a 20 cm gap between the path and the vase", "farther", "min_distance", 0.2),
     ("stay under 10 cm from the vase", "closer", "max_distance", 0.1),
     ("keep over 20 cm from the vase", "farther", "min_distance", 0.2),
     ("stay upwards of 20 cm from the vase", "farther", "min_distance", 0.2),
     ("keep no less than 15 cm between the path and the vase", "farther", "min_distance", 0.15)],
)  # fmt: skip
def test_bounds_before_and_after_an_amount(kitchen, text, direction, key, value):
    c = _one(text, kitchen)
    assert (c["type"], c["direction"], c["target"]) == ("distance", direction, "vase")
    assert c[key] == pytest.approx(value) and len(set(c) & {"min_distance", "max_distance"}) == 1


def test_over_and_under_stay_places_without_an_amount(kitchen):
    assert _one("pass under the table", kitchen)["type"] == "below"
    assert _one("pass over the table with over 5 cm of clearance", kitchen) == {
        "type": "above", "target": "table", "intensity": 1.0, "clearance": 0.05}  # fmt: skip
    assert _one("pass 5 cm or more above the table", kitchen)["clearance"] == pytest.approx(0.05)


def test_a_locative_phrase_that_starts_with_a_verb_is_no_bare_place(kitchen):
    grounder = Grounder.from_scene(kitchen)
    tokens = tuple(tokenize("come to within 10 cm of the vase"))
    clause = analyse_segment(Segment(tokens, "but"), grounder)
    assert clause.has_verb and not clause.locative_only
    tokens = tuple(tokenize("near the vase"))
    assert analyse_segment(Segment(tokens, ""), grounder).locative_only


@pytest.mark.parametrize("amount", ["", "a bit ", "much "])
def test_the_right_after_the_is_the_direction_not_right_next_to(kitchen, amount):
    c = _one(f"stay {amount}more to the right next to the vase", kitchen)
    assert (c["type"], c["direction"], c["target"]) == ("cartesian", "right", "vase")
    assert _one("stay right next to the vase", kitchen)["direction"] == "closer"
