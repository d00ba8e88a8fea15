"""The constructions of gelato.language.normalise_edits: each rule on the words, then end to end with
paraphrases of its family, and the near misses each rule must leave as they were."""

from __future__ import annotations

import pytest

from gelato.language import parse_instruction
from gelato.language.tokens import tokenize

from .edit_records import normalised_words as _words
from .edit_records import records as _records


@pytest.mark.parametrize(
    ("text", "words"),
    [("keep from going over the vase", "not going over the vase"),
     ("stop the gripper from flying above the vase", "not flying above the vase"),
     ("hold back from passing over it", "not passing over it"),
     ("quit flying over the vase", "not flying over the vase"),
     ("be careful not to touch the vase", "make sure not to touch the vase"),
     ("slow back down near the vase", "slow down near the vase"),
     ("come back down to 0.1 m/s", "come down to 0.1 m s"),
     ("get up to 0.2 m/s", "speed up to 0.2 m s"),
     ("hold a steady 8 cm/s", "keep a steady 8 cm s"),
     ("stay between z = 0.8 and z = 1.2", "stay z between 0.8 and 1.2"),
     ("from x=0.1 to x=0.4", "x between 0.1 and 0.4"),
     ("0.8 <= z <= 1.2", "z between 0.8 and 1.2"),
     ("keep y ∈ [-0.2, 0.3]", "keep y between -0.2 and 0.3"),
     ("back up 5 cm", "back 5 cm"), ("then back up slowly", "then back slowly")],
)  # fmt: skip
def test_each_construction_becomes_the_canonical_words(text, words):
    assert _words(text, objects=("vase",)) == words


@pytest.mark.parametrize(
    "text",
    ["keep going over the vase", "stop moving near the vase", "stop accelerating near the vase",
     "be careful near the vase", "go back 5 cm", "move back down", "hold the vase", "go up to the shelf",
     "stay up to 10 cm from the vase", "between x = 0.1 and y = 0.3", "stop going near the vase"],
)  # fmt: skip
def test_what_no_construction_of_the_module_rewrites(text):
    """A verb of going on ("keep going"), a stop phrase ("stop moving"), a change that ends ("stop
    accelerating"), a manner before a place, "back" after a verb of moving, a manipulation, a move or a
    bound "up to", two axes, and a cessation whose place may be where it halts."""
    assert _words(text, objects=("vase", "shelf")) == " ".join(
        t.text for t in tokenize(text) if t.kind != "punct"
    )


@pytest.mark.parametrize(
    ("scene", "text", "records"),
    [# refraining from an -ing form negates it; "going over X" negated is never over X
     ("playroom", "keep yourself from flying over the xylophone",
      [{"type": "not_over", "target": "xylophone"}]),
     ("playroom", "prevent the arm from passing above the doll house",
      [{"type": "not_over", "target": "doll house"}]),
     ("playroom", "abstain from going over the beach ball", [{"type": "not_over", "target": "beach ball"}]),
     ("playroom", "stop going over the rubber duck", [{"type": "not_over", "target": "rubber duck"}]),
     ("playroom", "take care not to fly over the building blocks",
      [{"type": "not_over", "target": "building blocks"}]),
     ("playroom", "keep from bumping into the xylophone", [{"type": "distance", "direction": "farther",
                                                            "target": "xylophone"}]),
     ("playroom", "quit going near the doll house", [{"type": "distance", "direction": "farther",
                                                      "target": "doll house"}]),
     # "back up" as the verb of its clause is moving back
     ("kitchen", "back up 4 cm", [{"type": "cartesian", "direction": "back", "amount": 0.04}]),
     # "back" after a verb of speed is "again"
     ("workbench", "speed back up once past the drill",
      [{"type": "section", "direction": "faster", "target": "drill", "event": "after"}]),
     ("workbench", "slow back down near the vise", [{"type": "speed", "direction": "slower",
                                                     "target": "vise"}]),
     # "hold" before a speed keeps it; "until the robot has passed X" is until passing X
     ("living_room", "hold 6 cm/s until the gripper is past the lampshade",
      [{"type": "section", "target": "lampshade", "event": "until", "speed": 0.06}]),
     ("living_room", "holding a steady 0.1 m/s, go on until the arm gets past the sock",
      [{"type": "section", "target": "sock", "event": "until", "speed": 0.1}]),
     ("living_room", "keep 5 cm/s until the sofa is behind the robot",
      [{"type": "section", "target": "sofa", "event": "until", "speed": 0.05}]),
     # a range with its axis said at each end
     ("desk", "keep the tool between x = 0.1 and x = 0.45", [{"type": "bound", "axis": "x", "min": 0.1,
                                                              "max": 0.45}]),
     ("desk", "y must go from y=-0.2 to y=0.25", [{"type": "bound", "axis": "y", "min": -0.2, "max": 0.25}]),
     ("desk", "keep 0.85 < z < 1.15", [{"type": "bound", "axis": "z", "min": 0.85, "max": 1.15}]),
     ("desk", "z in [0.9, 1.1] at all times", [{"type": "bound", "axis": "z", "min": 0.9, "max": 1.1}])],
)  # fmt: skip
def test_paraphrases_of_each_family(scenes, scene, text, records):
    out = parse_instruction(text, scenes[scene])
    assert _records(out) == records
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    ("scene", "text", "records"),
    [("kitchen", "keep going over the red bowl", [{"type": "above", "target": "red bowl"}]),
     ("kitchen", "keep passing over the table", [{"type": "above", "target": "table"}]),
     ("kitchen", "go back 5 cm", [{"type": "cartesian", "direction": "back", "amount": 0.05}]),
     ("kitchen", "go back up",
      [{"type": "cartesian", "direction": "back"}, {"type": "cartesian", "direction": "up"}]),
     ("kitchen", "stop going near the kettle", [{"type": "stop", "target": "kettle"}]),  # may halt there
     ("kitchen", "move back and slow down", [{"type": "cartesian", "direction": "back"},
                                             {"type": "speed", "direction": "slower"}]),
     ("kitchen", "be careful near the vase", [{"type": "speed", "direction": "slower", "target": "vase"}]),
     ("kitchen", "stop moving when near the kettle", [{"type": "stop", "target": "kettle"}]),
     ("kitchen", "cease moving near the kettle", [{"type": "stop", "target": "kettle"}]),
     ("kitchen", "stay up to 10 cm from the vase",
      [{"type": "distance", "direction": "closer", "target": "vase", "max_distance": 0.1}])],
)  # fmt: skip
def test_near_misses_keep_their_reading(scenes, scene, text, records):
    out = parse_instruction(text, scenes[scene])
    assert _records(out) == records
    assert out["unsupported"] == []


@pytest.mark.parametrize(
    "text", ["hold the vase", "stop accelerating near the vase", "stay between x = 0.1 and y = 0.3"]
)
def test_what_stays_unsupported(scenes, text):
    out = parse_instruction(text, scenes["kitchen"])
    assert out["constraints"] == [] and out["unsupported"]
