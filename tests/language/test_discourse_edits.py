"""The discourse's rules for the edits of issue #21 (gelato.language.discourse_edits) that the fifth held-out
set and the probes after it found: a trapezoid said with "back", a hold or a stay as its cruise and a speed
in its first ramp; a condition asked as a question; a place before a stop; an ending early next to a
place; pronouns that are the turns or slopes a condition named. Each with paraphrases of its own and the
near misses that keep their reading."""

from __future__ import annotations

import pytest

from gelato.language import parse_instruction

from .edit_records import records as _records

TRAPEZOID = {"type": "profile", "kind": "trapezoidal", "speed": 0.25}


@pytest.mark.parametrize(
    "text",
    ["ramp up to 25 cm/s, hold, then ramp back down", "speed up to 0.25 m/s, stay there, slow back down",
     "ramp up to 0.25 m/s, coast, then ramp down again",
     "get up to 0.25 m/s, level off, and slow down at the end",
     "build up to 0.25 m/s then hold it there and wind down",
     "ramp up, cruise at 0.25 m/s, then down", "speed up to 0.25 m/s, then slow down at the end",
     "start slow, accelerate to 0.25 m/s, then slow back down at the end",
     "ramp up and down, cruising at 0.25 m/s in between", "a 0.25 m/s cruise with ramps at both ends",
     "trapezoid profile peaking at 0.25 m/s"],
)  # fmt: skip
def test_ramp_up_cruise_ramp_down_said_another_way(scenes, text):
    out = parse_instruction(text, scenes["workbench"])
    assert _records(out) == [TRAPEZOID]
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    ("text", "records"),
    [("accelerate and decelerate", [{"type": "speed", "direction": "faster"},
                                    {"type": "speed", "direction": "slower"}]),  # two plain changes
     ("speed up, then slow down near the drill",
      [{"type": "speed", "direction": "faster"},
       {"type": "speed", "direction": "slower", "target": "drill"}]),
     ("speed up going uphill and slow down going downhill",  # the parts of the path, no ramps
      [{"type": "climb", "direction": "faster", "slope": "rising"},
       {"type": "climb", "direction": "slower", "slope": "falling"}]),
     ("speed up to 0.25 m/s", [{"type": "profile", "kind": "constant", "speed": 0.25}]),
     ("go back down 5 cm", [{"type": "cartesian", "direction": "back", "amount": 0.05},
                            {"type": "cartesian", "direction": "down", "amount": 0.05}])],  # a move
)  # fmt: skip
def test_near_misses_of_a_trapezoid(scenes, text, records):
    out = parse_instruction(text, scenes["workbench"])
    assert _records(out) == records
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    ("text", "records"),
    [# a condition asked as a question opening its sentence, then the change
     ("going down? faster", [{"type": "climb", "direction": "faster", "slope": "falling"}]),
     ("tight bends? take them at half speed", [{"type": "turn_speed", "direction": "slower", "factor": 0.5}]),
     # a pronoun after a condition of turns or slopes is those parts of the path
     ("the sharp corners, please go through them more slowly", [{"type": "turn_speed",
                                                                 "direction": "slower"}]),
     ("on the way up, go faster there", [{"type": "climb", "direction": "faster", "slope": "rising"}]),
     ("once past the drill, slow down there",
      [{"type": "section", "direction": "slower", "target": "drill", "event": "after"}]),
     # a speed added by a sign or a verb of gaining
     ("uphill, +3 cm/s", [{"type": "climb", "direction": "faster", "slope": "rising", "delta": 0.03}]),
     ("gain 2 cm/s on the descents", [{"type": "climb", "direction": "faster", "slope": "falling",
                                       "delta": 0.02}])],
)  # fmt: skip
def test_conditions_said_another_way(scenes, text, records):
    out = parse_instruction(text, scenes["workbench"])
    assert _records(out) == records
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    ("text", "records"),
    [("go left? slow down", [{"type": "cartesian", "direction": "left"},
                             {"type": "speed", "direction": "slower"}]),  # no condition asked
     ("near the drill, slow down", [{"type": "speed", "direction": "slower", "target": "drill"}]),
     ("finish near the vise",
      [{"type": "endpoint", "end": "goal", "target": "vise", "relation": "next_to"}])],
)  # fmt: skip
def test_near_misses_of_those_conditions(scenes, text, records):
    out = parse_instruction(text, scenes["workbench"])
    assert _records(out) == records
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    "text",
    ["near the vise, stop", "close to the vise, halt", "by the vise, come to a stop",
     "end the motion early, near the vise", "finish early close to the vise", "finish early at the vise",
     "don't continue past the vise",
     "never travel beyond the vise", "quit moving when near the vise"],
)  # fmt: skip
def test_stops_said_another_way(scenes, text):
    out = parse_instruction(text, scenes["workbench"])
    assert _records(out) == [{"type": "stop", "target": "vise"}]
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    "text",
    ["where x is between 0.1 and 0.3, slow down", "slow down when z is above 1.1 m",
     "if the height exceeds 1.2 m, go left", "whenever y is negative, speed up"],
)  # fmt: skip
def test_a_part_of_the_workspace_as_a_place_is_reported_with_its_change(scenes, text):
    """No record limits a change to a part of the workspace: neither a bound nor the change alone."""
    out = parse_instruction(text, scenes["workbench"])
    assert out["constraints"] == [] and len(out["unsupported"]) == 1


def test_a_bound_kept_while_changing_stays_a_bound(scenes):
    out = parse_instruction("while staying below 1.3 m, go closer to the drill", scenes["workbench"])
    assert _records(out) == [{"type": "bound", "direction": "up", "limit": 1.3},
                             {"type": "distance", "direction": "closer", "target": "drill"}]  # fmt: skip


@pytest.mark.parametrize(
    "text",
    ["in the turns, zigzag", "the sharp corners? zigzag there", "when climbing, weave left and right",
     "zigzag on the way up", "in the sharp turns, stay below 1 m",
     "when descending, never go lower than 0.9 m"],
)  # fmt: skip
def test_a_pattern_or_a_bound_limited_to_turns_or_slopes_is_reported(scenes, text):
    """Both run along the whole path: never made everywhere, nor with the condition dropped."""
    out = parse_instruction(text, scenes["workbench"])
    assert out["constraints"] == [] and len(out["unsupported"]) == 1


def test_a_smoothing_next_to_a_bound_is_no_condition_of_it(scenes):
    out = parse_instruction("stay in the first quadrant, smooth the sharp corners", scenes["workbench"])
    expected = [{"type": "bound", "axis": "x", "min": 0.0}, {"type": "bound", "axis": "y", "min": 0.0}]
    assert _records(out) == [*expected, {"type": "smooth_corners"}]
