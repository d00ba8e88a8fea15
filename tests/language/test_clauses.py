"""One clause's grammar: room nouns, bounds around amounts, verbs in locative phrases, direction nouns."""

from __future__ import annotations

import pytest

from gelato.errors import UnknownObjectError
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


# -- issue #11: a noun is an object only where an object is expected --------------------------------


@pytest.mark.parametrize(
    "text",
    ["walk faster in close vicinity of the vase", "go faster in the immediate vicinity of the vase",
     "move faster in the region around the vase", "speed up in close proximity to the vase",
     "go faster in the area around the vase"],
)  # fmt: skip
def test_a_region_noun_before_its_object_is_no_object(kitchen, text):
    assert _one(text, kitchen) == {"type": "speed", "direction": "faster", "target": "vase", "intensity": 1.0}


def test_an_object_slot_still_raises_for_an_unknown_noun(kitchen):
    with pytest.raises(UnknownObjectError):
        parse_instruction("go closer to the piano", kitchen)
    with pytest.raises(UnknownObjectError):
        parse_instruction("slow down in the vicinity of the piano", kitchen)


def test_a_noun_after_with_or_for_that_names_nothing_is_reported(kitchen):
    out = parse_instruction("pass over the vase with the gripper open, and go left", kitchen)
    assert [(c["type"], c.get("target")) for c in out["constraints"]] == [
        ("above", "vase"),
        ("cartesian", None),
    ]
    assert out["unsupported"][0]["text"] == "with the gripper open"
    assert "no object" in out["unsupported"][0]["reason"]


@pytest.mark.parametrize(
    ("text", "direction"),
    [("move at a safe speed", "slower"), ("walk at a brisk pace", "faster"),
     ("go at a leisurely pace", "slower")],
)  # fmt: skip
def test_a_word_before_a_speed_noun_is_no_object(kitchen, text, direction):
    assert _one(text, kitchen) == {"type": "speed", "direction": direction, "intensity": 1.0}
    out = parse_instruction("move at a moderate velocity", kitchen)  # unknown adjective: reported
    assert out["constraints"] == [] and len(out["unsupported"]) == 1


def test_whole_path_words_are_noted_apart(kitchen):
    grounder = Grounder.from_scene(kitchen)
    clause = analyse_segment(Segment(tuple(tokenize("decelerate to a stop at the end")), ""), grounder)
    assert (clause.ends, clause.halt, clause.mentions) == (["goal"], True, [])
    clause = analyse_segment(Segment(tuple(tokenize("keep a constant velocity of 0.2")), ""), grounder)
    assert clause.profile == ["constant"] and clause.speed_word and clause.mentions == []
    clause = analyse_segment(Segment(tuple(tokenize("hover above the vase for a few seconds")), ""), grounder)
    assert clause.duration
    clause = analyse_segment(Segment(tuple(tokenize("start to slow down")), ""), grounder)
    assert clause.ends == []  # "start to": only says the change begins


def test_above_with_an_amount_and_no_object_is_a_direction(kitchen):
    assert _short(parse_instruction("go left by 0.2 and above by 0.2", kitchen)) == [
        {"type": "cartesian", "direction": "left", "intensity": 1.0, "amount": 0.2},
        {"type": "cartesian", "direction": "up", "intensity": 1.0, "amount": 0.2},
    ]
    assert parse_instruction("it might fall over", kitchen)["constraints"] == []  # no amount: nothing


def test_avoid_after_another_change_is_a_change_of_its_own(kitchen):
    out = parse_instruction("approach the mug avoiding the vase", kitchen)
    assert _short(out) == [
        {"type": "distance", "direction": "closer", "target": "white mug", "intensity": 1.0},
        {"type": "distance", "direction": "farther", "target": "vase", "intensity": 1.0},
    ]
    assert _one("avoid getting close to the vase", kitchen)["direction"] == "farther"


def test_the_path_itself_in_an_object_slot_is_no_object(kitchen):
    assert _one("increase the height of the trajectory by 10 cm", kitchen) == {
        "type": "cartesian", "direction": "up", "intensity": 1.0, "amount": 0.1}  # fmt: skip
    with pytest.raises(UnknownObjectError):  # the robot may be an object: still an object slot
        parse_instruction("go near the robot", kitchen)


@pytest.mark.parametrize(
    ("text", "expected"),
    [("keep the vase at arm's length", ("distance", "farther", "vase")),
     ("keep your speed under control near the vase", ("speed", "slower", "vase")),
     ("slow down before the vase", ("speed", "slower", "vase")),
     ("get to the vase", ("distance", "closer", "vase"))],
)  # fmt: skip
def test_idioms_whose_nouns_are_no_objects(kitchen, text, expected):
    c = _one(text, kitchen)
    assert (c["type"], c["direction"], c["target"]) == expected
