"""A part said after the edit it completes (gelato.language.discourse_tails): the distance of a stop, the
way of an extension that is the direction of motion, the other side of a range on one axis — each with
paraphrases of its own, and the near misses that stay a change of their own."""

from __future__ import annotations

import pytest

from gelato.language import parse_instruction

from .edit_records import records as _records


@pytest.mark.parametrize(
    "text",
    ["stop short of the sofa, about 15 cm away", "stop before the sofa, 15 cm from it",
     "halt near the sofa, at 15 cm", "stop short of the sofa, leaving a gap of 15 cm",
     "come to a stop near the sofa, roughly 15 cm short of it", "stop short of the sofa, with 15 cm to spare",
     "stop when you get near the sofa, approximately 15 cm away from the sofa",
     "stop near the sofa, at least 15 cm away"],
)  # fmt: skip
def test_a_distance_beside_a_stop_is_where_it_stops(scenes, text):
    out = parse_instruction(text, scenes["living_room"])
    assert _records(out) == [{"type": "stop", "target": "sofa", "within": 0.15}]
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    ("text", "records"),
    [("stay 10 cm away from the sofa", [{"type": "distance", "direction": "farther", "target": "sofa",
                                         "min_distance": 0.1}]),  # no stop: a distance
     ("stop short of the sofa, then move 10 cm away",  # a verb of its own: a change of its own
      [{"type": "stop", "target": "sofa"},
       {"type": "distance", "direction": "farther", "target": "sofa", "min_distance": 0.1}]),
     ("stop near the sofa, 10 cm away from the teddy bear",  # another object: a distance from it
      [{"type": "stop", "target": "sofa"},
       {"type": "distance", "direction": "farther", "target": "teddy bear", "min_distance": 0.1}]),
     ("stop 5 cm before the sofa", [{"type": "stop", "target": "sofa", "within": 0.05}])],
)  # fmt: skip
def test_near_misses_of_a_stops_distance(scenes, text, records):
    out = parse_instruction(text, scenes["living_room"])
    assert _records(out) == records
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    "text",
    ["overshoot the goal by 3 cm, in the same direction", "go 3 cm past the goal, keeping the same heading",
     "extend the path by 3 cm past the goal, straight ahead", "overshoot the goal by 3 cm, keep the heading",
     "continue 3 cm beyond the goal, same way as before"],
)  # fmt: skip
def test_the_same_way_adds_nothing_to_an_extension(scenes, text):
    out = parse_instruction(text, scenes["playroom"])
    assert _records(out) == [{"type": "extend", "amount": 0.03}]
    assert out["unsupported"] == []


def test_the_same_way_after_a_move_stays_unsupported(scenes):
    """After a move (no extension), "same direction" says nothing a record takes: reported."""
    out = parse_instruction("go left 5 cm, same direction", scenes["playroom"])
    assert _records(out) == [{"type": "cartesian", "direction": "left", "amount": 0.05}]
    assert [u["text"] for u in out["unsupported"]] == ["same direction"]


@pytest.mark.parametrize(
    "text",
    [
        "z >= 0.8 and z <= 1.2",
        "keep z above 0.8 and z below 1.2",
        "z must be at least 0.8, and z at most 1.2",
    ],
)
def test_two_sides_of_one_axis_are_one_range(scenes, text):
    out = parse_instruction(text, scenes["desk"])
    assert _records(out) == [{"type": "bound", "axis": "z", "min": 0.8, "max": 1.2}]
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    ("text", "records"),
    [("x >= 0.1 and y <= 0.3", [{"type": "bound", "axis": "x", "min": 0.1},
                                {"type": "bound", "axis": "y", "max": 0.3}]),  # two axes
     ("keep z below 0.8 and z above 1.2", [{"type": "bound", "axis": "z", "max": 0.8},
                                           {"type": "bound", "axis": "z", "min": 1.2}]),  # no range between
     ("z >= 0.8. Then z <= 1.2.", [{"type": "bound", "axis": "z", "min": 0.8},
                                   {"type": "bound", "axis": "z", "max": 1.2}])],  # two sentences
)  # fmt: skip
def test_near_misses_of_a_range_said_in_two_parts(scenes, text, records):
    out = parse_instruction(text, scenes["desk"])
    assert _records(out) == records
