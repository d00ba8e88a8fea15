"""The language layer of issue #21 (docs/edits.md): the edits beyond one constraint per object.

The development set ``data/edits_dev.json`` (written before the code) is held at its score; the rules
behind it are tested one by one: participle and "while" clauses are constraints, a change and its
condition go together in either order, nothing is dropped or made unconditional, what stays unsupported
is said so, and a bad value is refused with one sentence. The LLM backend gets the new records listed
in its prompt and its answers validated and grounded like the embedded parser's.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

import gelato
from gelato.cli.main import main
from gelato.errors import AmbiguousObjectError, ConstraintError
from gelato.language import LLMConfig, parse_instruction
from gelato.language.grounding import Grounder
from tests.benchmark_modules import load_benchmark
from tests.language.conftest import KITCHEN, Reply

from .edit_records import records as _records

DATA = Path(__file__).parent / "data"
SCENES = DATA / "edits_scenes"
#: the development set's exact rate at the end of the work is 100 %; a regression of two items fails
DEV_FLOOR = 0.99


def _keys(out: dict[str, Any]) -> list[tuple[Any, ...]]:
    """(type, kind or event or slope, direction, target) of each constraint, in order."""
    return [
        (c["type"], c.get("kind") or c.get("event") or c.get("slope"), c.get("direction"), c.get("target"))
        for c in out["constraints"]
    ]


def _fields(out: dict[str, Any], *names: str) -> list[dict[str, Any]]:
    return [{k: c.get(k) for k in names} for c in out["constraints"]]


# -- the development set ------------------------------------------------------------------------


def test_development_set_score_and_no_silent_wrong_answer():
    report = load_benchmark("open_ended").score_set(DATA / "edits_dev.json")
    assert report.items == 200
    assert not report.crashes, [o.reason for o in report.crashes]
    assert not report.silent, [o.item["instruction"] for o in report.silent]
    assert not report.wrong_complete, [o.item["instruction"] for o in report.wrong_complete]
    assert report.exact_rate >= DEV_FLOOR, [(o.item["instruction"], o.reason) for o in report.failures]


def test_the_scorer_finds_the_scenes_beside_the_set():
    bench = load_benchmark("open_ended")
    assert bench.scenes_beside(DATA / "edits_dev.json") == SCENES
    assert bench.scenes_beside(DATA / "edits_heldout.json") == SCENES
    assert bench.scenes_beside(DATA / "open_ended_heldout.json") == DATA / "open_ended_scenes"


# -- one clause: each record ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "keys", "fields"),
    [("go 15 cm to the left after reaching the goal", [("extend", None, "left", None)], {"amount": 0.15}),
     ("overshoot the goal by 30 cm", [("extend", None, None, None)], {"amount": 0.3}),
     ("stop 10 cm before the mug", [("stop", None, None, "white mug")], {"within": 0.1}),
     ("keep 0.1 m/s after passing the red bowl", [("section", "after", None, "red bowl")], {"speed": 0.1}),
     ("move slowly until you have passed the mug", [("section", "until", "slower", "white mug")], {}),
     ("before passing the kettle, move at 5 cm/s", [("section", "until", None, "kettle")], {"speed": 0.05}),
     ("do not fly over the vase", [("not_over", None, None, "vase")], {}),
     ("never go higher than 1.25 m", [("bound", None, "up", None)], {"limit": 1.25}),
     ("stay above 0.8 m height", [("bound", None, "down", None)], {"limit": 0.8}),
     ("keep y between -0.3 and 0.3", [("bound", None, None, None)], {"axis": "y", "min": -0.3, "max": 0.3}),
     ("slow down where the path turns by more than 45 degrees", [("turn_speed", None, "slower", None)],
      {"angle_deg": 45.0}),
     ("smooth corners sharper than 60 degrees", [("smooth_corners", None, None, None)], {"angle_deg": 60.0}),
     ("whenever you move upwards go 0.1 m/s faster", [("climb", "rising", "faster", None)], {"delta": 0.1}),
     ("halve the speed on descents", [("climb", "falling", "slower", None)], {"factor": 0.5}),
     ("zigzag with 3 cm amplitude over 4 periods", [("pattern", "zigzag", None, None)],
      {"amplitude": 0.03, "periods": 4.0}),
     ("use a trapezoidal velocity profile", [("profile", "trapezoidal", None, None)], {}),
     ("accelerate at a constant 0.3 m/s²", [("profile", "constant_acceleration", "faster", None)],
      {"acceleration": 0.3})],
)  # fmt: skip
def test_each_record_from_one_clause(scenes, text, keys, fields):
    out = parse_instruction(text, scenes["kitchen"])
    assert _keys(out) == keys
    assert _fields(out, *fields) == [fields]
    assert out["unsupported"] == []


def test_constant_acceleration_is_never_a_constant_speed(scenes):
    for text in ("keep a constant acceleration", "accelerate uniformly", "accelerate at a constant rate",
                 "move with a constant acceleration of 0.5 m/s^2"):  # fmt: skip
        (c,) = parse_instruction(text, scenes["kitchen"])["constraints"]
        assert (c["type"], c["kind"]) == ("profile", "constant_acceleration"), text
        assert "speed" not in c, text
    (c,) = parse_instruction("keep a constant speed", scenes["kitchen"])["constraints"]
    assert c["kind"] == "constant"  # the issue #11 kind is untouched


# -- several clauses: a change and its condition, either order -----------------------------------


@pytest.mark.parametrize(
    ("text", "keys"),
    [("stop when you get near the red bowl", [("stop", None, None, "red bowl")]),
     ("if you come within 5 cm of the vase, stop", [("stop", None, None, "vase")]),
     ("speed up while climbing", [("climb", "rising", "faster", None)]),
     ("when descending, go slowly", [("climb", "falling", "slower", None)]),
     ("after the goal, keep going 10 cm forward", [("extend", None, "front", None)]),
     ("continue 20 cm to the right, after you reach the goal", [("extend", None, "right", None)]),
     ("once past the kettle, speed up", [("section", "after", "faster", "kettle")]),
     ("reduce the speed where the path turns by more than 45 degrees", [("turn_speed", None, "slower",
      None)]),
     ("at every corner sharper than 90°, go 30 % slower", [("turn_speed", None, "slower", None)]),
     ("ramp up, cruise, ramp down", [("profile", "trapezoidal", None, None)]),
     ("accelerate at the start, hold a steady speed, then decelerate at the end",
      [("profile", "trapezoidal", None, None)])],
)  # fmt: skip
def test_a_change_and_its_condition_go_together(scenes, text, keys):
    out = parse_instruction(text, scenes["kitchen"])
    assert _keys(out) == keys
    assert out["unsupported"] == []
    words = text.split()
    record = out["constraints"][0]["text"]  # the record comes from both clauses (past the connective)
    assert record.endswith(words[-1]) and text.endswith(record) and len(record) > len(text) / 2


def test_a_condition_keeps_the_amount_said_in_it(scenes):
    out = parse_instruction("if you come within 5 cm of the vase, stop", scenes["kitchen"])
    assert _fields(out, "within") == [{"within": 0.05}]
    out = parse_instruction("increase the speed when going uphill by 50%", scenes["kitchen"])
    assert _fields(out, "slope", "factor") == [{"slope": "rising", "factor": 1.5}]


_SCENE_OF = {"drill": "workbench", "basket": "pantry", "keyboard": "desk"}


@pytest.mark.parametrize(
    ("text", "keys"),
    [("go to the front while decelerating to a stop",
      [("cartesian", None, "front", None), ("profile", "decelerate", "slower", None)]),
     ("move to the left, accelerating all the way",
      [("cartesian", None, "left", None), ("profile", "accelerate", "faster", None)]),
     ("stay away from the drill, keeping under 1.2 m",
      [("distance", None, "farther", "drill"), ("bound", None, "up", None)]),
     ("while staying below 1.3 m, go closer to the basket",
      [("bound", None, "up", None), ("distance", None, "closer", "basket")]),
     ("go higher, zigzagging with 1 cm amplitude",
      [("cartesian", None, "up", None), ("pattern", "zigzag", None, None)]),
     ("move right while keeping a constant acceleration",
      [("cartesian", None, "right", None), ("profile", "constant_acceleration", "faster", None)]),
     ("pass above the keyboard while slowing down in the sharp turns",
      [("above", None, None, "keyboard"), ("turn_speed", None, "slower", None)])],
)  # fmt: skip
def test_participle_and_while_clauses_are_constraints_never_dropped(scenes, text, keys):
    scene = next((s for w, s in _SCENE_OF.items() if w in text), "kitchen")
    out = parse_instruction(text, scenes[scene])
    assert sorted(_keys(out), key=str) == sorted(keys, key=str)
    assert out["unsupported"] == []


# -- nothing silent ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "word"),
    [("go faster while the kettle is boiling", "boiling"), ("go left while climbing", "climbing"),
     ("zigzag with 2 cm amplitude near the vase", "vase"), ("zigzag when near the vase", "zigzag"),
     ("never go higher than 1.2 m near the kettle", "kettle"),
     ("never go higher than 1.2 m when close to the vase", "higher"), ("move in a zigzag towards the end",
      "zigzag"),
     ("slow down in the turns near the vase", "turns"), ("stop", "stop"),
      ("stop accelerating near the vase", "stop"),
     ("make the trajectory smoother", "smoother")],
)  # fmt: skip
def test_a_clause_that_cannot_be_placed_is_unsupported_never_a_silent_change(scenes, text, word):
    out = parse_instruction(text, scenes["kitchen"])
    assert out["constraints"] == []  # the change is not made without its condition
    assert out["unsupported"] and word in " ".join(u["text"] for u in out["unsupported"])
    assert all(u["reason"] for u in out["unsupported"])


@pytest.mark.parametrize(
    ("text", "word"),
    [("wait 2 s at the red bowl", "wait"), ("pause for a second above the kettle", "pause"),
     ("dwell at the goal for three seconds", "dwell"), ("stop for two seconds at the kettle", "seconds"),
     ("draw a circle around the mug", "circle"), ("go in a spiral towards the vase", "spiral"),
     ("use 50 waypoints", "waypoints"), ("reduce the number of waypoints to 20", "waypoints"),
     ("mirror the path", "mirror")],
)  # fmt: skip
def test_what_stays_unsupported_is_said_so(scenes, text, word):
    out = parse_instruction(f"{text} and avoid the table", scenes["kitchen"])
    assert _keys(out) == [("distance", None, "farther", "table")]
    assert out["unsupported"] and word in out["unsupported"][0]["text"]


def test_one_move_after_the_goal(scenes):
    out = parse_instruction("after the goal, go up. Then go left", scenes["kitchen"])
    assert _keys(out) == [("extend", None, "up", None)]
    assert [u["text"] for u in out["unsupported"]] == ["go left"]
    out = parse_instruction("after the goal, go up. Avoid the vase.", scenes["kitchen"])
    assert _keys(out) == [("extend", None, "up", None), ("distance", None, "farther", "vase")]


def test_repeated_and_coordinated_records(scenes):
    out = parse_instruction("don't go past the teddy bear, stop there", scenes["living_room"])
    assert _keys(out) == [("stop", None, None, "teddy bear")]  # one stop, its text both clauses
    out = parse_instruction("do not fly over the toy airplane or the toy train", scenes["playroom"])
    assert _keys(out) == [("not_over", None, None, "toy airplane"), ("not_over", None, None, "toy train")]
    out = parse_instruction(
        "follow a sine wave with an amplitude of 1.5 cm and 3 periods", scenes["workbench"]
    )
    assert _fields(out, "kind", "amplitude", "periods") == [
        {"kind": "sine", "amplitude": 0.015, "periods": 3.0}
    ]


def test_the_older_readings_stay(scenes):
    kitchen = scenes["kitchen"]
    assert _keys(parse_instruction("move the goal 15 cm to the left", kitchen)) == [
        ("endpoint", None, "left", None)
    ]
    assert _keys(parse_instruction("pass above the cutting board", kitchen)) == [
        ("above", None, None, "cutting board")
    ]
    assert _keys(parse_instruction("go 10 cm higher", kitchen)) == [("cartesian", None, "up", None)]
    assert _keys(parse_instruction("stop at the end", kitchen)) == [("profile", "decelerate", "slower", None)]
    assert _keys(parse_instruction("slow down near the mug", kitchen)) == [
        ("speed", None, "slower", "white mug")
    ]
    assert _keys(parse_instruction("end the path 25 mm higher", kitchen)) == [("endpoint", None, "up", None)]


# -- the second development set's rules -------------------------------------------------------------


def test_second_development_set_score_and_no_silent_wrong_answer():
    report = load_benchmark("open_ended").score_set(DATA / "edits_dev2.json")
    assert not report.crashes, [o.reason for o in report.crashes]
    assert not report.silent, [o.item["instruction"] for o in report.silent]
    assert not report.wrong_complete, [o.item["instruction"] for o in report.wrong_complete]
    assert report.exact_rate >= DEV_FLOOR, [(o.item["instruction"], o.reason) for o in report.failures]


@pytest.mark.parametrize(
    ("text", "keys", "fields"),
    [("where the path turns by more than 70 degrees, cut the speed in half",
      [("turn_speed", None, "slower", None)], {"angle_deg": 70.0, "factor": 0.5}),
     ("cut your speed by half in the sharp turns", [("turn_speed", None, "slower", None)], {"factor": 0.5}),
     ("add 5 cm/s when climbing", [("climb", "rising", "faster", None)], {"delta": 0.05}),
     ("while going uphill add an extra 5 cm/s", [("climb", "rising", "faster", None)], {"delta": 0.05}),
     ("on the way down, subtract 2 cm/s", [("climb", "falling", "slower", None)], {"delta": 0.02}),
     ("while descending, cut the speed by 0.02 m/s", [("climb", "falling", "slower", None)],
      {"delta": 0.02})],
)  # fmt: skip
def test_a_speed_change_said_another_way(scenes, text, keys, fields):
    out = parse_instruction(text, scenes["kitchen"])
    assert _keys(out) == keys
    assert _fields(out, *fields) == [fields]
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    ("text", "keys"),
    [("slow down near the mug and in the sharp turns",
      [("speed", None, "slower", "white mug"), ("turn_speed", None, "slower", None)]),
     ("slow down near the mug and when going downhill",
      [("speed", None, "slower", "white mug"), ("climb", "falling", "slower", None)]),
     ("slow down in the sharp turns and near the mug",
      [("turn_speed", None, "slower", None), ("speed", None, "slower", "white mug")]),
     ("slow down after passing the kettle and near the mug",
      [("section", "after", "slower", "kettle"), ("speed", None, "slower", "white mug")])],
)  # fmt: skip
def test_a_part_after_and_shares_the_speed_change_before_it(scenes, text, keys):
    out = parse_instruction(text, scenes["kitchen"])
    assert _keys(out) == keys
    assert out["unsupported"] == []
    out = parse_instruction("go 30 % slower near the mug and in the sharp turns", scenes["kitchen"])
    assert _fields(out, "factor") == [{"factor": 0.7}, {"factor": 0.7}]


def test_a_part_without_and_still_limits_the_change(scenes):
    out = parse_instruction("slow down near the mug when going downhill", scenes["kitchen"])
    assert out["constraints"] == [] and out["unsupported"]  # both at once: no record says that
    out = parse_instruction("slow down and in the sharp turns", scenes["kitchen"])
    assert _keys(out) == [("speed", None, "slower", None)]
    assert [u["text"] for u in out["unsupported"]] == ["in the sharp turns"]


def test_a_pattern_listed_after_commas(scenes):
    out = parse_instruction("oscillate sinusoidally, 15 mm amplitude, five cycles", scenes["kitchen"])
    assert _fields(out, "kind", "amplitude", "periods") == [
        {"kind": "sine", "amplitude": 0.015, "periods": 5}
    ]
    assert out["unsupported"] == []
    out = parse_instruction("go in a zigzag pattern, amplitude one centimetre", scenes["kitchen"])
    assert _fields(out, "kind", "amplitude") == [{"kind": "zigzag", "amplitude": 0.01}]
    out = parse_instruction("zigzag, amplitude five", scenes["kitchen"])  # no unit: said so
    assert out["unsupported"] and "unit" in out["unsupported"][0]["reason"]
    out = parse_instruction("zigzag. 15 mm amplitude", scenes["kitchen"])  # another sentence
    assert [u["text"] for u in out["unsupported"]] == ["15 mm amplitude"]


@pytest.mark.parametrize("text", ["zigzag with zero amplitude", "zigzag, amplitude zero",
                                  "move in a sine wave with an amplitude of zero"])  # fmt: skip
def test_a_spelled_zero_amplitude_is_refused(scenes, text):
    with pytest.raises(ConstraintError, match="amplitude"):
        parse_instruction(text, scenes["kitchen"])


@pytest.mark.parametrize(
    ("text", "speed"),
    [("ramp the speed up to 0.1 m/s, hold it, then ramp it down", 0.1),
     ("ramp up to 0.2 m/s, keep it there, and ramp down at the end", 0.2),
     ("speed up to 0.1 m/s, hold it, then slow down at the end", 0.1),
     ("accelerate, hold it, then decelerate", None)],
)  # fmt: skip
def test_holding_the_speed_between_two_ramps_is_a_trapezoid(scenes, text, speed):
    out = parse_instruction(text, scenes["kitchen"])
    assert _keys(out) == [("profile", "trapezoidal", None, None)]
    assert _fields(out, "speed") == [{"speed": speed}]
    assert out["unsupported"] == []


def test_a_speed_changed_by_an_amount_over_the_whole_path_is_never_a_constant_speed(scenes):
    for text in ("go 5 cm/s faster", "add 5 cm/s", "move 0.1 m/s slower"):
        out = parse_instruction(text, scenes["kitchen"])
        assert out["constraints"] == [] and out["unsupported"], text
    (c,) = parse_instruction("speed up to 0.5 m/s", scenes["kitchen"])["constraints"]
    assert (c["kind"], c["speed"]) == ("constant", 0.5)


def test_a_kind_word_that_names_several_objects_is_ambiguous(scenes):
    with pytest.raises(AmbiguousObjectError):
        parse_instruction("stop when you get close to the toy", scenes["playroom"])
    out = parse_instruction("stop when you get close to the toy robot", scenes["playroom"])
    assert _keys(out) == [("stop", None, None, "toy robot")]
    # a kind word before a head says what the object is for: a dog bed is no dog
    grounder = Grounder([("dog bed", None), ("golden retriever", None)])
    assert grounder.resolve("dog") == ["golden retriever"]


# -- the rules behind the second held-out set's misses ----------------------------------------------


@pytest.mark.parametrize(
    "text",
    ["route around the kettle rather than passing over it",
     "pass beside the vase instead of going directly above it",
     "the zone right above the kettle is out of bounds",
     "keep out of the area directly over the vase",
     "the airspace over the red bowl is forbidden",
     "stay clear of the region above the kettle"],
)  # fmt: skip
def test_an_over_refused_without_a_negation_is_not_over(scenes, text):
    out = parse_instruction(text, scenes["kitchen"])
    assert [k[0] for k in _keys(out)] == ["not_over"]
    assert out["unsupported"] == []


@pytest.mark.parametrize("text", ["fly over the kettle instead of around it", "go over the vase rather than "
                                  "around it", "move into the space above the kettle"])  # fmt: skip
def test_an_over_asked_for_stays_above(scenes, text):
    assert [k[0] for k in _keys(parse_instruction(text, scenes["kitchen"]))] == ["above"]


@pytest.mark.parametrize(
    ("text", "target", "within"),
    [("when you are within 3 cm of the vase, stop right here", "vase", 0.03),
     ("once you are within 5 cm of the wine glass, halt", "wine glass", 0.05),
     ("stop once it gets within 2 cm of the kettle", "kettle", 0.02),
     ("bring the tool to a stop as soon as it reaches the red bowl", "red bowl", None),
     ("do not go any farther when you get close to the kettle", "kettle", None),
     ("after you get near the vase, don't move any further", "vase", None)],
)  # fmt: skip
def test_a_stop_said_another_way(scenes, text, target, within):
    out = parse_instruction(text, scenes["kitchen"])
    assert _keys(out) == [("stop", None, None, target)]
    assert _fields(out, "within") == [{"within": within}]
    assert out["unsupported"] == []


def test_the_robots_tool_as_subject_is_no_object(scenes):
    out = parse_instruction("halt once the tool comes within 2 cm of the vise", scenes["workbench"])
    assert _keys(out) == [("stop", None, None, "vise")]
    with pytest.raises(AmbiguousObjectError):  # as an object, "the tool" still names the scene's tools
        parse_instruction("move away from the tool", scenes["workbench"])


def test_a_passed_object_starts_a_section(scenes):
    out = parse_instruction("once you're beyond the kettle, go 20 % faster", scenes["kitchen"])
    assert _keys(out) == [("section", "after", "faster", "kettle")]
    out = parse_instruction("if you have cleared the vase, keep 0.05 m/s", scenes["kitchen"])
    assert _keys(out) == [("section", "after", None, "vase")] and _fields(out, "speed") == [{"speed": 0.05}]
    out = parse_instruction("when passing the vase, slow down", scenes["kitchen"])
    assert _keys(out) == [("speed", None, "slower", "vase")]  # passing it: near it
    out = parse_instruction("go left when you are past the vase", scenes["kitchen"])
    assert out["constraints"] == [] and out["unsupported"]  # a move after passing: no record orders it


@pytest.mark.parametrize(
    ("text", "keys", "angle"),
    [("speed up in all the bends sharper than 60 degrees", [("turn_speed", None, "faster", None)], 60.0),
     ("slow down in any corner over 80 degrees", [("turn_speed", None, "slower", None)], 80.0),
     ("round off those corners sharper than 45 degrees", [("smooth_corners", None, None, None)], 45.0),
     ("round every bend above 70 degrees", [("smooth_corners", None, None, None)], 70.0)],
)  # fmt: skip
def test_turns_named_with_any_determiner(scenes, text, keys, angle):
    out = parse_instruction(text, scenes["kitchen"])
    assert _keys(out) == keys and _fields(out, "angle_deg") == [{"angle_deg": angle}]
    assert out["unsupported"] == []


@pytest.mark.parametrize("text", ["cruise at 0.15 m/s and use a trapezoidal speed profile",
                                  "trapezoidal velocity profile, cruise speed 0.15 m/s"])  # fmt: skip
def test_a_cruise_next_to_a_trapezoid_is_its_speed(scenes, text):
    out = parse_instruction(text, scenes["kitchen"])
    assert _keys(out) == [("profile", "trapezoidal", None, None)]
    assert _fields(out, "speed") == [{"speed": 0.15}]


@pytest.mark.parametrize(
    ("text", "records"),
    [# going on after arriving: an extension, never the goal moved
     ("get to the goal, then carry on 8 cm upwards", [{"type": "extend", "direction": "up", "amount": 0.08}]),
     ("reach the end point and then keep going 12 cm to the left",
      [{"type": "extend", "direction": "left", "amount": 0.12}]),
     # ending early near an object, or at a distance from it: a stop
     ("end early once you get close to the toaster", [{"type": "stop", "target": "toaster"}]),
     ("when you come near the vase, finish the motion prematurely", [{"type": "stop", "target": "vase"}]),
     ("end the path 4 cm away from the kettle", [{"type": "stop", "target": "kettle", "within": 0.04}]),
     # "from X onwards": a section after passing X, wherever the words stand
     ("go 30 % faster from the toaster onwards",
      [{"type": "section", "direction": "faster", "target": "toaster", "event": "after", "factor": 1.3}]),
     ("from the red bowl onward, move more slowly",
      [{"type": "section", "direction": "slower", "target": "red bowl", "event": "after"}]),
     # a speed that keeps changing the whole way: a profile (a factor there is one speed)
     ("go left, slowing down all the way",
      [{"type": "cartesian", "direction": "left"},
       {"type": "profile", "direction": "slower", "kind": "decelerate"}]),
     ("gain speed the entire way", [{"type": "profile", "direction": "faster", "kind": "accelerate"}]),
     ("go 30 % slower all the way", [{"type": "speed", "direction": "slower", "factor": 0.7}]),
     # coordinates compared with number words, and several axes at once
     ("keep x less than zero", [{"type": "bound", "axis": "x", "max": 0.0}]),
     ("keep the z coordinate greater than one", [{"type": "bound", "axis": "z", "min": 1.0}]),
     ("x and y must stay negative",
      [{"type": "bound", "axis": "x", "max": 0.0}, {"type": "bound", "axis": "y", "max": 0.0}]),
     ("keep to the region where y is below 0.2", [{"type": "bound", "axis": "y", "max": 0.2}]),
     ("stay in the half of the workspace where x is positive", [{"type": "bound", "axis": "x", "min": 0.0}]),
     # corners replaced by round shapes
     ("replace every corner with a wide arc", [{"type": "smooth_corners"}]),
     ("substitute the kinks by smooth curves", [{"type": "smooth_corners"}]),
     # climbing, compared with the speed there was
     ("descend 25 % more quickly",
      [{"type": "climb", "slope": "falling", "direction": "faster", "factor": 1.25}]),
     ("ascend more slowly", [{"type": "climb", "slope": "rising", "direction": "slower"}]),
     # "give it ... profile": the motion, not an object named before
     ("give it a constant acceleration", [{"type": "profile", "direction": "faster",
                                           "kind": "constant_acceleration"}]),
     ("give it a trapezoidal velocity profile", [{"type": "profile", "kind": "trapezoidal"}])],
)  # fmt: skip
def test_the_usual_paraphrases_of_the_new_records(scenes, text, records):
    out = parse_instruction(text, scenes["kitchen"])
    assert _records(out) == records
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    ("text", "records"),
    [("set off slowly", [{"type": "profile", "direction": "slower", "kind": "start_slow"}]),
     ("get going slowly, then speed up",
      [{"type": "profile", "direction": "slower", "kind": "start_slow"},
       {"type": "speed", "direction": "faster"}]),
     ("set off towards the kettle", [{"type": "distance", "direction": "closer", "target": "kettle"}]),
     ("finish by the toaster",
      [{"type": "endpoint", "end": "goal", "target": "toaster", "relation": "next_to"}])],
)  # fmt: skip
def test_setting_off_is_the_start_and_by_is_beside(scenes, text, records):
    out = parse_instruction(text, scenes["kitchen"])
    assert _records(out) == records
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    ("text", "records"),
    [("climb 5 cm", [{"type": "cartesian", "direction": "up", "amount": 0.05}]),  # a move, no speed
     ("reach the goal", []),
     ("finish 5 cm above the vase", None),  # the goal placed there, never a stop
     ("avoid the kettle and give it a wide berth", None)],  # "it" is the kettle
)  # fmt: skip
def test_what_the_new_paraphrase_rules_leave_alone(scenes, text, records):
    out = parse_instruction(text, scenes["kitchen"])
    got = _records(out)
    if records is not None:
        assert got == records
    assert not any(c["type"] in ("stop", "extend", "climb", "profile") for c in got)


@pytest.mark.parametrize(
    ("text", "records"),
    [# the speed as the subject of rising / falling: a speed change, never a move up or down
     ("the velocity ought to grow steadily", [{"type": "profile", "direction": "faster",
                                               "kind": "constant_acceleration"}]),
     ("the pace should fall evenly over the path", [{"type": "profile", "direction": "slower",
                                                     "kind": "constant_acceleration"}]),
     ("the speed goes up", [{"type": "speed", "direction": "faster"}]),
     # a top speed or a speed "in the middle" beside a trapezoid is its cruise speed
     ("trapezoidal speed profile, peak velocity of 0.25 m/s", [{"type": "profile", "kind": "trapezoidal",
                                                               "speed": 0.25}]),
     ("use a trapezoid, top speed 12 cm/s", [{"type": "profile", "kind": "trapezoidal", "speed": 0.12}]),
     ("the speed should take a trapezoid shape, 0.1 m/s in the middle",
      [{"type": "profile", "kind": "trapezoidal", "speed": 0.1}]),
     # "N to either side" is the amplitude of the pattern before it; full periods, crest to trough
     ("sine wave, 3 cm to either side, five cycles", [{"type": "pattern", "kind": "sine", "amplitude": 0.03,
                                                       "periods": 5.0}]),
     ("wave pattern with 6 cm peak to trough", [{"type": "pattern", "kind": "sine", "amplitude": 0.03}]),
     ("zigzag with 1 cm amplitude, four complete cycles", [{"type": "pattern", "kind": "zigzag",
                                                            "amplitude": 0.01, "periods": 4.0}]),
     # going on after hitting the goal, straight on
     ("carry on once you hit the goal", [{"type": "extend"}]),
     ("after the goal, go straight on for 5 cm", [{"type": "extend", "amount": 0.05}]),
     # an object behind you is passed; a fraction of the speed is a factor, "drop to" it no move
     ("slow to two thirds of the speed once the kettle is behind you",
      [{"type": "section", "direction": "slower", "target": "kettle", "event": "after", "factor": 0.666667}]),
     ("when the toaster is behind you, speed up", [{"type": "section", "direction": "faster",
                                                    "target": "toaster", "event": "after"}]),
     ("drop to 0.05 m/s", [{"type": "profile", "kind": "constant", "speed": 0.05}]),
     # ranges, quadrants, caps, the ground, the edge of the allowed area
     ("keep y in the range -0.25 to 0.25", [{"type": "bound", "axis": "y", "min": -0.25, "max": 0.25}]),
     ("restrict the motion to the second quadrant", [{"type": "bound", "axis": "x", "max": 0.0},
                                                     {"type": "bound", "axis": "y", "min": 0.0}]),
     ("cap z at 1.3 m", [{"type": "bound", "axis": "z", "max": 1.3}]),
     ("stay at least 10 cm above ground level", [{"type": "bound", "direction": "down", "limit": 0.1}]),
     ("the right edge of the allowed area is the line y = -0.4",
      [{"type": "bound", "direction": "right", "limit": -0.4}]),
     # corners: the sharpness taken off, "them" replaced by curves after the turns are named
     ("take the edge off the corners", [{"type": "smooth_corners"}]),
     ("bends sharper than 70 degrees: swap them for smooth arcs", [{"type": "smooth_corners",
                                                                    "angle_deg": 70.0}]),
     # speed shed on slopes, a steady rate, an acceleration said after its profile
     ("shed 2 cm/s of speed on the way down", [{"type": "climb", "direction": "slower", "slope": "falling",
                                                "delta": 0.02}]),
     ("slow down uniformly at a constant rate", [{"type": "profile", "direction": "slower",
                                                  "kind": "constant_acceleration"}]),
     ("accelerate steadily the whole way, 0.15 m/s² of acceleration",
      [{"type": "profile", "direction": "faster", "kind": "constant_acceleration", "acceleration": 0.15}])],
)  # fmt: skip
def test_more_paraphrases_of_the_new_records(scenes, text, records):
    out = parse_instruction(text, scenes["kitchen"])
    assert _records(out) == records
    assert out["unsupported"] == []


def test_an_object_under_the_robot_is_the_robot_over_it(scenes):
    out = parse_instruction("the vise must never be below the gripper", scenes["workbench"])
    assert _records(out) == [{"type": "not_over", "target": "vise"}] and out["unsupported"] == []
    out = parse_instruction("drop to 5 cm above the vise", scenes["workbench"])  # a move, no speed
    assert [c["type"] for c in out["constraints"]] == ["cartesian"]


def test_the_axis_of_an_unsupported_change_stays_with_it(scenes):
    out = parse_instruction("turn the path upside down, left to right", scenes["kitchen"])
    assert out["constraints"] == [] and len(out["unsupported"]) == 1
    out = parse_instruction("go left, front to back", scenes["kitchen"])  # a change before it: moves
    assert [c["direction"] for c in out["constraints"]] == ["left", "front", "back"]


def test_spelled_hundreds_are_one_number(scenes):
    with pytest.raises(ConstraintError):
        parse_instruction("smooth the corners sharper than two hundred degrees", scenes["kitchen"])
    out = parse_instruction("slow down in turns over one hundred and twenty degrees", scenes["kitchen"])
    assert _fields(out, "angle_deg") == [{"angle_deg": 120.0}]


@pytest.mark.parametrize(
    ("text", "direction"),
    [("halve the gap between the gripper and the vase", "closer"),
     ("cut the distance to the kettle in half", "closer"),
     ("double your distance from the kettle", "farther")],
)  # fmt: skip
def test_a_scaled_distance_keeps_its_direction_and_reports_the_factor(scenes, text, direction):
    out = parse_instruction(text, scenes["kitchen"])
    assert [k[2] for k in _keys(out)] == [direction]
    assert out["unsupported"]


def test_a_place_after_and_following_a_move_is_reported(scenes):
    out = parse_instruction("move right 3 cm and near the vase", scenes["kitchen"])
    assert _keys(out) == [("cartesian", None, "right", None)]
    assert [u["text"] for u in out["unsupported"]] == ["near the vase"]
    out = parse_instruction("move right 3 cm near the vase", scenes["kitchen"])
    assert _keys(out) == [("cartesian", None, "right", "vase")]


# -- bad values ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("scene", "text", "words"),
    [("kitchen", "never go higher than 30 m", "outside the scene"),
     ("workbench", "stay below 25 metres", "outside the scene"),
     ("kitchen", "keep y below 10", "outside the scene"),
     ("pantry", "slow down where the path turns by more than 400 degrees", "between 0 and 180"),
     ("workbench", "smooth out corners sharper than 500 degrees", "between 0 and 180"),
     ("kitchen", "zigzag with an amplitude of -3 cm", "amplitude"),
     ("desk", "move in a sine wave of minus 2 cm amplitude", "amplitude"),
     ("kitchen", "go 5 cm to the left after the goal. Zigzag with 0 cm amplitude", "amplitude")],
)  # fmt: skip
def test_bad_values_are_refused_with_one_sentence(scenes, scene, text, words):
    with pytest.raises(ConstraintError) as info:
        parse_instruction(text, scenes[scene])
    message = str(info.value)
    assert words in message and "\n" not in message and message.count(". ") == 0


def test_a_bound_inside_the_margin_is_kept(scenes):
    (c,) = parse_instruction("never go higher than 2.5 m", scenes["kitchen"])["constraints"]
    assert c["limit"] == 2.5  # the kitchen's objects reach about 1.4 m; 2 m above that is still accepted


def test_the_cli_maps_a_bad_value_to_exit_2(capsys, tmp_path):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(KITCHEN))
    with pytest.raises(SystemExit) as info:
        main(["parse", str(path), "never go higher than 30 m"])
    out, err = capsys.readouterr()
    assert info.value.code == 2 and out == ""
    assert "outside the scene" in err and len(err.strip().splitlines()) == 1


# -- the LLM backend -------------------------------------------------------------------------------

EDITS_TEXT = (
    "go 15 cm to the left after reaching the goal, stop when you get near the cup, keep 0.1 m/s after "
    "passing the red bowl, do not fly over the vase, never go higher than 1.1 m, stay in the first "
    "quadrant, slow down in the sharp turns, round the corners, speed up while climbing, zigzag with 3 cm "
    "amplitude, use a trapezoidal velocity profile, then wait for a moment at the goal"
)


def _config(server: Any, tmp_path: Path) -> LLMConfig:
    return LLMConfig(model="recorded-model", base_url=server.base_url, api_key="k", timeout_s=5.0, retries=2,
                     retry_delay_s=0.0, cache_dir=str(tmp_path / "cache"))  # fmt: skip


def test_the_prompt_lists_the_new_records_from_their_schema(llm_server, kitchen, recorded, tmp_path):
    from gelato.constraints import CONSTRAINT_TYPES
    from gelato.language.templates import EDIT_EXAMPLES, PROMPT_VERSION

    llm_server.queue(Reply(recorded["edits"]))
    parse_instruction(EDITS_TEXT, kitchen, backend="llm", llm_config=_config(llm_server, tmp_path))
    system = llm_server.requests[0]["messages"][0]["content"]
    assert PROMPT_VERSION == "3" and "{edit_types}" not in system
    for name in EDIT_EXAMPLES:
        assert f'- "{name}":' in system, name
        for field in CONSTRAINT_TYPES[name].model_fields:  # every field of the record, by its name
            if field not in ("type", "intensity", "importance", "order", "direction"):
                assert f'"{field}"' in system, (name, field)
    assert (
        '"trapezoidal"' in system and '"constant_acceleration"' in system and '"rising" | "falling"' in system
    )
    schema = json.dumps(llm_server.requests[0]["response_format"]["json_schema"]["schema"])
    for record in ("ExtendConstraint", "StopConstraint", "SectionConstraint", "NotOverConstraint",
                   "BoundConstraint", "TurnSpeedConstraint", "SmoothCornersConstraint", "ClimbConstraint",
                   "PatternConstraint"):  # fmt: skip
        assert record in schema


def test_recorded_answers_with_the_new_records_round_trip(llm_server, kitchen, recorded, tmp_path):
    llm_server.queue(Reply(recorded["edits"]))
    out = parse_instruction(EDITS_TEXT, kitchen, backend="llm", llm_config=_config(llm_server, tmp_path))
    assert [c["type"] for c in out["constraints"]] == [
        "extend", "stop", "section", "not_over", "bound", "bound", "bound", "turn_speed", "smooth_corners",
        "climb", "pattern", "profile"]  # fmt: skip
    extend, stop, section, not_over, up, x, y, _, _, climb, pattern, profile = out["constraints"]
    assert (extend["direction"], extend["amount"]) == ("left", 0.15)
    assert stop["target"] == "white mug"  # "the cup", grounded like a user's phrase
    assert (section["event"], section["target"], section["speed"]) == ("after", "red bowl", 0.1)
    assert not_over["target"] == "vase"
    assert (up["direction"], up["limit"]) == ("up", 1.1)
    assert (x["axis"], x["min"], y["axis"], y["min"]) == ("x", 0.0, "y", 0.0)
    assert (climb["slope"], climb["direction"]) == ("rising", "faster")
    assert (pattern["kind"], pattern["amplitude"]) == ("zigzag", 0.03)
    assert profile["kind"] == "trapezoidal"
    assert [c["order"] for c in out["constraints"]] == list(range(12))
    assert [u["text"] for u in out["unsupported"]] == ["then wait for a moment at the goal"]
    llm_server.queue(Reply(recorded["constant_acceleration"]))
    out = parse_instruction("move right while keeping a constant acceleration of 0.3 m/s²", kitchen,
                            backend="llm", llm_config=_config(llm_server, tmp_path))  # fmt: skip
    cartesian, accel = out["constraints"]
    assert (accel["kind"], accel["direction"], accel["acceleration"]) == (
        "constant_acceleration",
        "faster",
        0.3,
    )
    assert "speed" not in accel and cartesian["direction"] == "right"


@pytest.mark.parametrize(
    ("bad", "hint"),
    [("edits_turn_angle_400", "180"), ("edits_bound_both_forms", "either"), ("edits_negative_amplitude",
     "amplitude"),
     ("edits_section_without_change", "direction, a factor or a speed"),
     ("edits_constant_speed_for_acceleration", "speed")],
)  # fmt: skip
def test_a_wrong_new_record_is_sent_back(llm_server, kitchen, recorded, tmp_path, bad, hint):
    llm_server.queue(Reply(recorded[bad]), Reply(recorded["edits"]))
    out = parse_instruction(EDITS_TEXT, kitchen, backend="llm", llm_config=_config(llm_server, tmp_path))
    assert len(out["constraints"]) == 12
    retry = llm_server.requests[1]["messages"]
    assert retry[-2] == {"role": "assistant", "content": recorded[bad]}
    assert hint in retry[-1]["content"]


def test_a_bound_outside_the_scene_from_the_model_is_refused(llm_server, kitchen, recorded, tmp_path):
    llm_server.queue(Reply(recorded["edits_bound_outside_scene"]))
    with pytest.raises(ConstraintError, match="outside the scene"):
        parse_instruction(
            "never go higher than 30 m", kitchen, backend="llm", llm_config=_config(llm_server, tmp_path)
        )


@pytest.mark.parametrize("text", ["stay under the speed limit", "keep within the speed limit"])
def test_an_instruction_read_as_nothing_is_reported_never_silent(text):
    """Nothing read and nothing reported would be a silent "success" that changed nothing."""
    out = parse_instruction(text, gelato.scene.scene_from_dict(KITCHEN))
    assert out["constraints"] == [] and len(out["unsupported"]) == 1
    assert out["unsupported"][0]["text"] == text


# -- the held-out set 4 families (paraphrases of our own) ----------------------------------------


def test_two_sides_of_an_axis_read_together_and_an_inverted_pair_is_refused(scenes):
    (c,) = parse_instruction("limit x to min 0.1 / max 0.3", scenes["kitchen"])["constraints"]
    assert (c["axis"], c["min"], c["max"]) == ("x", 0.1, 0.3)
    with pytest.raises(ConstraintError):
        parse_instruction("limit x to min 0.3 / max 0.1", scenes["kitchen"])


def test_plus_or_minus_around_zero_is_a_range(scenes):
    (c,) = parse_instruction("keep y within ±0.2 m", scenes["kitchen"])["constraints"]
    assert (c["axis"], c["min"], c["max"]) == ("y", -0.2, 0.2)


def test_ordinals_in_digits_name_quadrants(scenes):
    out = parse_instruction("stay in the 3rd quadrant", scenes["kitchen"])
    assert [(c["axis"], c.get("min"), c.get("max")) for c in out["constraints"]] == [
        ("x", None, 0.0), ("y", None, 0.0)]  # fmt: skip


def test_no_part_of_the_path_is_a_negation(scenes):
    out = parse_instruction("no portion of the trajectory should pass over the kettle", scenes["kitchen"])
    assert _keys(out) == [("not_over", None, None, "kettle")]


def test_at_a_standstill_is_a_stop_not_an_object(scenes):
    out = parse_instruction("be at a standstill 5 cm before the kettle", scenes["kitchen"])
    assert _keys(out) == [("stop", None, None, "kettle")]
    assert _fields(out, "within") == [{"within": 0.05}]


# -- families the fourth held-out set showed, each with paraphrases of its own and near misses ------------


@pytest.mark.parametrize(
    ("scene", "text", "records"),
    [# a participle of moving up or down opening its sentence is the condition of the change after it
     ("pantry", "going down, add two centimetres per second",
      [{"type": "climb", "direction": "faster", "slope": "falling", "delta": 0.02}]),
     ("pantry", "moving upwards, slow down", [{"type": "climb", "direction": "slower", "slope": "rising"}]),
     ("pantry", "Go left. Heading downwards, speed up by 20 %.",
      [{"type": "cartesian", "direction": "left"},
       {"type": "climb", "direction": "faster", "slope": "falling", "factor": 1.2}]),
     # the speed as the object of a verb of raising or lowering
     ("kitchen", "After passing the red bowl, bump the speed up by a quarter.",
      [{"type": "section", "direction": "faster", "target": "red bowl", "event": "after", "factor": 1.25}]),
     ("kitchen", "drop the speed by 0.03 m/s on the way down",
      [{"type": "climb", "direction": "slower", "slope": "falling", "delta": 0.03}]),
     ("kitchen", "dial the pace down near the kettle", [{"type": "speed", "direction": "slower",
                                                         "target": "kettle"}]),
     # a place "past the X" opening the sentence, and a verb of approach inside "when ...": places
     ("kitchen", "past the wine glass, pick up the pace",
      [{"type": "section", "direction": "faster", "target": "wine glass", "event": "after"}]),
     ("kitchen", "when approaching the toaster, slow down", [{"type": "speed", "direction": "slower",
                                                              "target": "toaster"}]),
     ("kitchen", "after leaving the kettle, speed up",
      [{"type": "section", "direction": "faster", "target": "kettle", "event": "after"}]),
     # a length added at the end, then the way it goes
     ("kitchen", "add an extra 10 cm at the end, heading right", [{"type": "extend", "direction": "right",
                                                                  "amount": 0.1}]),
     ("kitchen", "tack 12 cm onto the end of the path", [{"type": "extend", "amount": 0.12}]),
     # turns made gentler are rounded; a trapezoid's top and a level stretch between its ramps
     ("desk", "make the bends gentler", [{"type": "smooth_corners"}]),
     ("desk", "trapezoid velocity, 0.2 m/s at the top", [{"type": "profile", "kind": "trapezoidal",
                                                          "speed": 0.2}]),
     ("desk", "speed should ramp up, stay flat, then ramp down", [{"type": "profile",
                                                                   "kind": "trapezoidal"}]),
     # a pattern's amplitude "either way"; a bound with an adjective between; staying in by never leaving
     ("workbench", "make it snake, 2 cm either way, 6 periods",
      [{"type": "pattern", "kind": "sine", "amplitude": 0.02, "periods": 6.0}]),
     ("workbench", "the maximum allowed height is 1.3 m", [{"type": "bound", "direction": "up",
                                                            "limit": 1.3}]),
     ("workbench", "stay no higher than a metre and a quarter", [{"type": "bound", "direction": "up",
                                                                  "limit": 1.25}]),
     ("workbench", "never leave the first quadrant",
      [{"type": "bound", "axis": "x", "min": 0.0}, {"type": "bound", "axis": "y", "min": 0.0}])],
)  # fmt: skip
def test_families_of_fresh_wording(scenes, scene, text, records):
    out = parse_instruction(text, scenes[scene])
    assert _records(out) == records
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    ("text", "records"),
    [("go left, going down", [{"type": "cartesian", "direction": "left"},
                              {"type": "cartesian", "direction": "down"}]),  # a second move, no condition
     ("going down, go left", [{"type": "cartesian", "direction": "down"},
                              {"type": "cartesian", "direction": "left"}]),  # no speed change to take it
     ("lower the path by 2 cm", [{"type": "cartesian", "direction": "down", "amount": 0.02}]),
     ("make the turns slower", [{"type": "turn_speed", "direction": "slower"}]),
     ("approach the vase and slow down", [{"type": "distance", "direction": "closer", "target": "vase"},
                                          {"type": "speed", "direction": "slower"}])],
)  # fmt: skip
def test_near_misses_of_those_families_keep_their_reading(scenes, text, records):
    out = parse_instruction(text, scenes["kitchen"])
    assert _records(out) == records
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    ("scene", "text", "word"),
    [("playroom", "spiral outwards, starting at the building blocks", "spiral"),
     ("kitchen", "do a loop, going around the vase", "loop"),
     ("kitchen", "don't round the corners", "round"),  # a negated smoothing is no "avoid sharp corners"
     ("kitchen", "stay out of the third quadrant", "quadrant"),  # the outside of a quadrant is no bound
     ("kitchen", "no need to avoid flying over the vase", "over"),  # two refusals cancel
     ("kitchen", "smooth the path, keep the corners", "corners")],  # what to keep is no condition
)  # fmt: skip
def test_what_those_families_leave_unsupported(scenes, scene, text, word):
    out = parse_instruction(text, scenes[scene])
    assert out["constraints"] == []
    assert any(word in u["text"] for u in out["unsupported"])


@pytest.mark.parametrize(
    ("text", "records"),
    [("keep your height within 0.9 to 1.2 m", [{"type": "bound", "direction": "down", "limit": 0.9},
                                               {"type": "bound", "direction": "up", "limit": 1.2}]),
     ("keep the height from 0.9 to 1.2 m", [{"type": "bound", "direction": "down", "limit": 0.9},
                                            {"type": "bound", "direction": "up", "limit": 1.2}]),
     ("at sharp turns, take it down to half speed",  # the particle of the speed's verb: no move down
      [{"type": "turn_speed", "direction": "slower", "factor": 0.5}]),
     ("keep the speed down during turning", [{"type": "turn_speed", "direction": "slower"}]),
     ("speed up by 50% once you are clear of the vase",
      [{"type": "section", "direction": "faster", "target": "vase", "event": "after", "factor": 1.5}]),
     ("put a sine wave over the full length of the path", [{"type": "pattern", "kind": "sine"}])],
)  # fmt: skip
def test_ranges_particles_and_passing_said_another_way(scenes, text, records):
    out = parse_instruction(text, scenes["kitchen"])
    assert _records(out) == records
    assert out["unsupported"] == []


def test_a_bound_never_leaves_a_number_unread(scenes):
    out = parse_instruction("keep your height within 0.9 up to 1.2 m", scenes["kitchen"])
    assert out["constraints"] == [] and out["unsupported"]


@pytest.mark.parametrize(
    ("text", "records"),
    [("bring it down 5 cm", [{"type": "cartesian", "direction": "down", "amount": 0.05}]),  # a move, no speed
     ("stay within 0.3 of the mug", [{"type": "distance", "direction": "closer", "target": "white mug",
                                      "max_distance": 0.3}]),
     ("approach the vase while staying clear of the kettle",  # staying clear: away, not passed
      [{"type": "distance", "direction": "closer", "target": "vase"},
       {"type": "distance", "direction": "farther", "target": "kettle"}])],
)  # fmt: skip
def test_near_misses_of_ranges_particles_and_passing(scenes, text, records):
    out = parse_instruction(text, scenes["kitchen"])
    assert _records(out) == records
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    ("text", "records"),
    [("Descents at 30 % less speed please",  # "less" after a percentage: a change (0.7), not a share (0.3)
      [{"type": "climb", "direction": "slower", "slope": "falling", "factor": 0.7}]),
     ("go at 30 % less speed near the vase", [{"type": "speed", "direction": "slower", "target": "vase",
                                               "factor": 0.7}]),
     ("go at 50 % speed near the vase", [{"type": "speed", "direction": "slower", "target": "vase",
                                          "factor": 0.5}]),
     ("On the uphill bits, shave 1 cm/s off the speed.",
      [{"type": "climb", "direction": "slower", "slope": "rising", "delta": 0.01}]),
     ("Keep the trajectory in the half-space y > 0.", [{"type": "bound", "axis": "y", "min": 0.0}])],
)  # fmt: skip
def test_shares_changes_and_subtractions_of_the_speed(scenes, text, records):
    out = parse_instruction(text, scenes["kitchen"])
    assert _records(out) == records
    assert out["unsupported"] == []
