"""Whole-path edits (issue #11): ends of the path moved, speed profiles, and what no type can say."""

from __future__ import annotations

import pytest

from gelato.errors import UnknownObjectError
from gelato.language import parse_instruction
from gelato.language.clauses import analyse_segment
from gelato.language.grounding import Grounder
from gelato.language.path_edits import NeedsChange, NotAPathEdit, edits_at_ends, read_path_edits
from gelato.language.tokens import Segment, tokenize

_FIELDS = ("type", "direction", "target", "end", "amount", "relation", "kind", "speed", "stop", "intensity")


def _short(out):
    return [{k: c[k] for k in _FIELDS if k in c and c[k] is not False} for c in out["constraints"]]


def _clause(text, scene):
    return analyse_segment(Segment(tuple(tokenize(text))), Grounder.from_scene(scene))


@pytest.mark.parametrize(
    ("text", "expected"),
    [("move the goal 10 cm to the left", {"end": "goal", "direction": "left", "amount": 0.1}),
     ("end higher", {"end": "goal", "direction": "up"}),
     ("start further right", {"end": "start", "direction": "right"}),
     ("begin 10 cm higher", {"end": "start", "direction": "up", "amount": 0.1}),
     ("Shift starting position to left", {"end": "start", "direction": "left"}),
     ("raise the end point by 3 centimetres", {"end": "goal", "direction": "up", "amount": 0.03}),
     ("the final position should be 5 cm further forward",
      {"end": "goal", "direction": "front", "amount": 0.05}),
     ("make the trajectory end 5 cm above where it currently ends",
      {"end": "goal", "direction": "up", "amount": 0.05}),
     ("start a little lower", {"end": "start", "direction": "down", "intensity": 0.7})],
)  # fmt: skip
def test_an_end_moves_along_a_direction_word(kitchen, text, expected):
    (c,) = _short(parse_instruction(text, kitchen))
    assert c == {"type": "endpoint", "intensity": 1.0, **expected}


@pytest.mark.parametrize(
    ("text", "end", "target", "relation"),
    [("end at the mug", "goal", "white mug", "at"), ("finish at the vase", "goal", "vase", "at"),
     ("finish next to the vase", "goal", "vase", "next_to"),
     ("start from the red bowl", "start", "red bowl", "at"),
     ("put the goal on the table", "goal", "table", "at"),
     ("terminate beside the vase", "goal", "vase", "next_to"),
     ("have the path begin near the blue bowl", "start", "blue bowl", "next_to"),
     ("end up at the mug", "goal", "white mug", "at")],
)  # fmt: skip
def test_an_end_moves_onto_or_next_to_an_object(kitchen, text, end, target, relation):
    (c,) = _short(parse_instruction(text, kitchen))
    assert c == {"type": "endpoint", "end": end, "target": target, "relation": relation, "intensity": 1.0}


def test_an_unknown_object_for_an_end_is_still_an_error(kitchen):
    with pytest.raises(UnknownObjectError):
        parse_instruction("end at the piano", kitchen)


@pytest.mark.parametrize(
    ("text", "expected"),
    [("at a constant 0.2 m/s", {"kind": "constant", "speed": 0.2}),
     ("keep the speed constant", {"kind": "constant"}),
     ("keep a constant velocity of 0.2", {"kind": "constant", "speed": 0.2}),  # bare number: m/s here
     ("15 cm/s", {"kind": "constant", "speed": 0.15}),
     ("the speed should be 0.3", {"kind": "constant", "speed": 0.3}),
     ("don't change speed along the path", {"kind": "constant"}),
     ("accelerate towards the end", {"kind": "accelerate", "direction": "faster"}),
     ("speed up towards the end", {"kind": "accelerate", "direction": "faster"}),
     ("gradually increase the speed", {"kind": "accelerate", "direction": "faster"}),
     ("decelerate to a stop at the end", {"kind": "decelerate", "direction": "slower", "stop": True}),
     ("slow down to a stop at the end", {"kind": "decelerate", "direction": "slower", "stop": True}),
     ("come to a smooth stop at the goal", {"kind": "decelerate", "direction": "slower", "stop": True}),
     ("stop at the end", {"kind": "decelerate", "direction": "slower", "stop": True}),
     ("slow down as you approach the end", {"kind": "decelerate", "direction": "slower"}),
     ("start slowly", {"kind": "start_slow", "direction": "slower"}),
     ("take it slow at the beginning", {"kind": "start_slow", "direction": "slower"})],
)  # fmt: skip
def test_speed_profiles(kitchen, text, expected):
    (c,) = _short(parse_instruction(text, kitchen))
    assert c == pytest.approx({"type": "profile", "intensity": 1.0, **expected})


@pytest.mark.parametrize(
    ("text", "words"),
    [("speed up at the beginning", "beginning"), ("keep a constant speed near the vase", "vase"),
     ("don't accelerate towards the end", "accelerate"), ("move the goal closer to the mug", "closer"),
     ("keep a constant speed until the vase", "vase"), ("slow down by 0.1 m/s", "0.1")],
)  # fmt: skip
def test_what_no_whole_path_type_says_is_reported(kitchen, text, words):
    out = parse_instruction(text, kitchen)
    assert out["constraints"] == []
    assert len(out["unsupported"]) == 1 and words in out["unsupported"][0]["text"]


def test_an_end_alone_is_a_place_for_the_next_change(kitchen):
    assert _short(parse_instruction("At the end, go up 10 cm", kitchen)) == [
        {"type": "endpoint", "end": "goal", "direction": "up", "amount": 0.1, "intensity": 1.0}
    ]
    assert _short(parse_instruction("go faster, especially towards the end", kitchen)) == [
        {"type": "profile", "kind": "accelerate", "direction": "faster", "intensity": 1.0}
    ]
    out = parse_instruction("avoid the vase. At the end", kitchen)
    assert [u["reason"] for u in out["unsupported"]] == [
        "says where on the path, but not what to change there"
    ]


def test_coordinated_ends_share_the_edit(kitchen):
    assert _short(parse_instruction("lower the start by 3 cm and the goal by 6 cm", kitchen)) == [
        {"type": "endpoint", "end": "start", "direction": "down", "amount": 0.03, "intensity": 1.0},
        {"type": "endpoint", "end": "goal", "direction": "down", "amount": 0.06, "intensity": 1.0},
    ]
    both = _short(parse_instruction("move the start and the goal 10 cm higher", kitchen))
    assert [(c["end"], c["amount"]) for c in both] == [("start", 0.1), ("goal", 0.1)]
    both = _short(parse_instruction("raise both ends by 2 cm", kitchen))
    assert [(c["end"], c["amount"]) for c in both] == [("start", 0.02), ("goal", 0.02)]
    kinds = _short(parse_instruction("slow down at the start and at the end", kitchen))
    assert [c["kind"] for c in kinds] == ["start_slow", "decelerate"]


def test_one_profile_per_kind(kitchen):
    (c,) = _short(parse_instruction("ease off towards the end and stop at the goal", kitchen))
    assert (c["kind"], c["stop"]) == ("decelerate", True)


def test_a_start_verb_before_another_verb_is_not_the_start(kitchen):
    assert _short(parse_instruction("start moving left", kitchen)) == [
        {"type": "cartesian", "direction": "left", "intensity": 1.0}
    ]


def test_an_end_word_that_names_an_object_is_the_object():
    scene = ["soccer goal", "ball"]
    (c,) = parse_instruction("go closer to the goal", scene)["constraints"]
    assert (c["type"], c["target"]) == ("distance", "soccer goal")


def test_read_path_edits_directly(kitchen):
    assert read_path_edits(_clause("avoid the vase", kitchen)) == []
    (edit,) = read_path_edits(_clause("end at the vase", kitchen))
    assert (edit.type, edit.fields, edit.mention.cue) == ("endpoint", {"end": "goal", "relation": "at"}, "at")
    with pytest.raises(NeedsChange):
        read_path_edits(_clause("towards the end", kitchen))
    with pytest.raises(NotAPathEdit, match="negated"):
        read_path_edits(_clause("never end higher", kitchen))


def test_edits_at_ends():
    (edit,) = edits_at_ends("cartesian", "left", 0.1, ["goal"])
    assert (edit.type, edit.direction, edit.fields) == ("endpoint", "left", {"end": "goal", "amount": 0.1})
    kinds = [e.fields["kind"] for e in edits_at_ends("speed", "slower", None, ["both"])]
    assert kinds == ["start_slow", "decelerate"]
    with pytest.raises(NotAPathEdit):
        edits_at_ends("distance", "closer", None, ["goal"])


@pytest.mark.parametrize(
    ("text", "said"),
    [("speed up by 20% towards the end", "20 %"), ("make the motion twice as fast at the end", "2 has"),
     ("finish 5 cm above the mug", "0.05 m")],
)  # fmt: skip
def test_an_amount_no_whole_path_field_takes_is_reported(kitchen, text, said):
    out = parse_instruction(text, kitchen)
    assert len(out["constraints"]) == 1 and out["constraints"][0]["type"] in ("profile", "endpoint")
    assert len(out["unsupported"]) == 1 and said in out["unsupported"][0]["reason"]


def test_an_end_beside_an_object_along_a_direction_is_reported(kitchen):
    out = parse_instruction("move the goal to the left of the mug", kitchen)
    assert out["constraints"] == [] and "side" in out["unsupported"][0]["reason"]
    (c,) = _short(parse_instruction("the path should end at a point 10 cm left of where it is", kitchen))
    assert (c["end"], c["direction"], c["amount"]) == ("goal", "left", 0.1)  # "a point": no object


def test_a_possessive_path_is_no_object(kitchen):
    (c,) = _short(parse_instruction("Make the path's end 15 cm lower.", kitchen))
    assert (c["end"], c["direction"], c["amount"]) == ("goal", "down", 0.15)


@pytest.mark.parametrize("text", ["end the motion in the basket", "put the end point inside the basket"])
def test_in_and_inside_an_object_is_at_it(text):
    scene = ["basket", "shelf"]
    (c,) = parse_instruction(text, scene)["constraints"]
    assert (c["type"], c["end"], c["target"], c["relation"]) == ("endpoint", "goal", "basket", "at")
