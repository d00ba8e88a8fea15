"""The eighth held-out set's families, each with paraphrases of its own (never the set's items) and the
near misses that must keep their reading: a correction's negated part (gelato.language.corrections),
a value or heading that completes the change before it (discourse_values), requirements-document English
(normalise_spec), ROS shorthand and signed axes (normalise_ros), a novice's polite wording
(normalise_polite) and the asides beside a request (discourse_asides)."""

from __future__ import annotations

import pytest

from gelato.language import parse_instruction
from gelato.language.tokens import tokenize
from gelato.scene import scene_from_dict

from .edit_records import normalised_words
from .edit_records import records as _records


def _parse(scenes, scene, text):
    return parse_instruction(text, scenes[scene])


def _only(out):
    """The records of a parse that reported nothing unsupported."""
    assert out["unsupported"] == [], out["unsupported"]
    return _records(out)


# -- corrections: the negated part gives no record, the positive part is read alone -------------------


@pytest.mark.parametrize(
    ("scene", "text", "records"),
    [("kitchen", "Not faster — slower near the kettle.",
      [{"type": "speed", "direction": "slower", "target": "kettle"}]),
     ("kitchen", "Not a sine wave: a zigzag with 2 cm amplitude.",
      [{"type": "pattern", "kind": "zigzag", "amplitude": 0.02}]),
     ("kitchen", "not slower but faster near the toaster",
      [{"type": "speed", "direction": "faster", "target": "toaster"}]),
     ("kitchen", "No, not closer to the vase — farther away from it.",
      [{"type": "distance", "direction": "farther", "target": "vase"}]),
     ("kitchen", "Not the kettle — the toaster: slow down near it.",
      [{"type": "speed", "direction": "slower", "target": "toaster"}]),
     ("kitchen", "Not the goal — the start: raise it by 3 cm.",
      [{"type": "endpoint", "end": "start", "direction": "up", "amount": 0.03}]),
     ("kitchen", "Not a shift upwards; I mean smooth the corners.", [{"type": "smooth_corners"}]),
     ("workbench", "Not faster on the way down — slower on the way down, by 30%.",
      [{"type": "climb", "slope": "falling", "direction": "slower", "factor": 0.7}]),
     ("workbench", "Not slower in the sharp corners — I want the corners rounded.",
      [{"type": "smooth_corners"}])],
)  # fmt: skip
def test_a_leading_not_is_refused_and_the_rest_read_alone(scenes, scene, text, records):
    assert _only(_parse(scenes, scene, text)) == records


@pytest.mark.parametrize(
    ("text", "records"),
    [("slower, not faster, near the kettle", [{"type": "speed", "direction": "slower", "target": "kettle"}]),
     ("stay away from the vase, not the toaster",
      [{"type": "distance", "direction": "farther", "target": "vase"}]),
     ("stop near the toaster, not the kettle", [{"type": "stop", "target": "toaster"}]),
     ("move left, not right, by 5 cm", [{"type": "cartesian", "direction": "left", "amount": 0.05}]),
     ("keep 10 cm from the vase, not 5 cm",
      [{"type": "distance", "direction": "farther", "target": "vase", "min_distance": 0.1}]),
     ("go not left but up", [{"type": "cartesian", "direction": "up"}]),
     ("slow down not near the vase but near the kettle",
      [{"type": "speed", "direction": "slower", "target": "kettle"}])],
)  # fmt: skip
def test_a_trailing_or_inner_not_is_refused(scenes, text, records):
    assert _only(_parse(scenes, "kitchen", text)) == records


@pytest.mark.parametrize(
    ("text", "records"),
    [("I didn't say stop near the kettle. I said slow down near it.",
      [{"type": "speed", "direction": "slower", "target": "kettle"}]),
     ("I don't mean a zigzag, I mean a sine wave.", [{"type": "pattern", "kind": "sine"}]),
     ("I never meant faster. Slow down in the sharp turns.", [{"type": "turn_speed", "direction": "slower"}]),
     ("That's not what I meant. Round off the corners.", [{"type": "smooth_corners"}]),
     ("What I meant was: slow down near the kettle.",
      [{"type": "speed", "direction": "slower", "target": "kettle"}]),
     ("Don't zigzag. I mean: use a sine wave.", [{"type": "pattern", "kind": "sine"}])],
)  # fmt: skip
def test_what_was_not_meant_is_refused(scenes, text, records):
    assert _only(_parse(scenes, "kitchen", text)) == records


@pytest.mark.parametrize(
    ("text", "records"),
    [("rather than stopping at the toaster, slow down there",
      [{"type": "speed", "direction": "slower", "target": "toaster"}]),
     ("slow down near the kettle rather than the toaster",
      [{"type": "speed", "direction": "slower", "target": "kettle"}]),
     ("slow down rather than stopping near the vase",
      [{"type": "speed", "direction": "slower", "target": "vase"}]),
     ("instead of slowing down near the vase, stop there", [{"type": "stop", "target": "vase"}]),
     ("move left instead of right by 5 cm", [{"type": "cartesian", "direction": "left", "amount": 0.05}]),
     ("instead of a zigzag, use a sine wave of 1 cm",
      [{"type": "pattern", "kind": "sine", "amplitude": 0.01}]),
     ("go over the toaster, instead of around it, with about 5 cm of room",
      [{"type": "above", "target": "toaster", "clearance": 0.05}])],
)  # fmt: skip
def test_rather_than_and_instead_of_refuse_their_part(scenes, text, records):
    assert _only(_parse(scenes, "kitchen", text)) == records


@pytest.mark.parametrize(
    ("text", "records"),
    [("Not slower overall — only near the kettle.",
      [{"type": "speed", "direction": "slower", "target": "kettle"}]),
     ("Not faster everywhere — just uphill.", [{"type": "climb", "slope": "rising", "direction": "faster"}]),
     ("Not slower all the time — only after passing the toaster, at half the speed.",
      [{"type": "section", "event": "after", "target": "toaster", "direction": "slower", "factor": 0.5}])],
)  # fmt: skip
def test_a_refused_scope_keeps_its_change(scenes, text, records):
    assert _only(_parse(scenes, "kitchen", text)) == records


@pytest.mark.parametrize(
    "text",
    ["Not faster on the way down — slower there.",  # "there" was the refused part's: read alone, nothing
     "not slower", "Not slower near the vase.", "not faster uphill", "Not closer to the kettle.",
     "Not a zigzag.", "no zigzag", "Not slower everywhere.", "I didn't mean slower near the kettle."],
)  # fmt: skip
def test_a_negated_part_alone_is_reported_never_read_as_its_opposite(scenes, text):
    """ "not slower" is no request to go faster: nothing is made, and the part is reported."""
    out = _parse(scenes, "kitchen", text)
    assert out["constraints"] == []
    assert out["unsupported"]


@pytest.mark.parametrize(
    ("text", "records"),
    [("go around the vase instead of over it", [{"type": "not_over", "target": "vase"}]),
     ("rather than flying over the kettle, steer around it", [{"type": "not_over", "target": "kettle"}]),
     ("Not over the toaster — go around it.", [{"type": "not_over", "target": "toaster"}]),
     ("go over the kettle, not near it",
      [{"type": "above", "target": "kettle"},
       {"type": "distance", "direction": "farther", "target": "kettle"}]),
     ("not too close to the vase", [{"type": "distance", "direction": "farther", "target": "vase"}]),
     ("not closer than 10 cm to the vase",
      [{"type": "distance", "direction": "farther", "target": "vase", "min_distance": 0.1}]),
     ("not higher than 1.2 m", [{"type": "bound", "direction": "up", "limit": 1.2}]),
     ("not below 0.8 m", [{"type": "bound", "direction": "down", "limit": 0.8}]),
     ("not near the vase", [{"type": "distance", "direction": "farther", "target": "vase"}]),
     ("not only slow down near the vase but also keep away from the kettle",
      [{"type": "speed", "direction": "slower", "target": "vase"},
       {"type": "distance", "direction": "farther", "target": "kettle"}]),
     ("smooth the corners instead", [{"type": "smooth_corners"}])],
)  # fmt: skip
def test_near_misses_of_corrections_keep_their_reading(scenes, text, records):
    """A refusal of the space over an object, of a place after a request, "not too", "not ... than", "not
    only ... but also": requests of their own, never a negated part taken out."""
    assert _only(_parse(scenes, "kitchen", text)) == records


@pytest.mark.parametrize(
    ("text", "records"),
    [("I noticed the arm gets very close to the sofa. Could it keep 10 cm away from it?",
      [{"type": "distance", "direction": "farther", "target": "sofa", "min_distance": 0.1}]),
     ("I've noticed it wobbles when it's going downhill, so maybe it could go slower there?",
      [{"type": "climb", "slope": "falling", "direction": "slower"}])],
)  # fmt: skip
def test_an_observation_of_the_motion_asks_nothing(scenes, text, records):
    assert _only(_parse(scenes, "living_room", text)) == records


def test_an_observed_change_is_never_read_as_a_request(scenes):
    """ "it goes really fast around the corners" describes the path; it is no request to go faster."""
    out = _parse(
        scenes,
        "living_room",
        "I noticed it goes really fast around the corners, so maybe it could slow down?",
    )
    assert all(c.get("direction") != "faster" for c in out["constraints"])


# -- a value or a heading that completes the change before it -------------------------------------------


@pytest.mark.parametrize(
    ("scene", "text", "records"),
    [("kitchen", "slow down near the toaster, by 30%",
      [{"type": "speed", "direction": "slower", "target": "toaster", "factor": 0.7}]),
     ("kitchen", "go faster when climbing, by a quarter",
      [{"type": "climb", "slope": "rising", "direction": "faster", "factor": 1.25}]),
     ("kitchen", "slow down after passing the kettle, and at 40% of the speed",
      [{"type": "section", "event": "after", "target": "kettle", "direction": "slower", "factor": 0.4}]),
     ("kitchen", "in the sharp turns, slow down, 20% slower there",
      [{"type": "turn_speed", "direction": "slower", "factor": 0.8}])],
)  # fmt: skip
def test_a_value_said_alone_fills_the_speed_edit_before_it(scenes, scene, text, records):
    assert _only(_parse(scenes, scene, text)) == records


@pytest.mark.parametrize(
    ("text", "records"),
    [("slow down near the toaster, 20% faster",  # senses disagree: two changes, never a guess
      [{"type": "speed", "direction": "slower", "target": "toaster"}, {"type": "speed", "direction": "faster",
                                                                     "factor": 1.2}]),
     ("slow down after passing the kettle, and at twice the speed",
      [{"type": "section", "event": "after", "target": "kettle", "direction": "slower"},
       {"type": "speed", "direction": "faster", "factor": 2.0}]),
     ("go faster, and at 60% of the speed",  # two global changes stay two
      [{"type": "speed", "direction": "faster"}, {"type": "speed", "direction": "slower", "factor": 0.6}])],
)  # fmt: skip
def test_a_value_that_disagrees_fills_nothing(scenes, text, records):
    assert _only(_parse(scenes, "kitchen", text)) == records


@pytest.mark.parametrize(
    ("text", "records"),
    [("farther: keep at least 5 cm from the vase",
      [{"type": "distance", "direction": "farther", "target": "vase", "min_distance": 0.05}]),
     ("closer: stay within 10 cm of the kettle",
      [{"type": "distance", "direction": "closer", "target": "kettle", "max_distance": 0.1}]),
     ("slower: 20% slower near the toaster", [{"type": "speed", "direction": "slower", "target": "toaster",
                                                "factor": 0.8}])],
)  # fmt: skip
def test_a_heading_is_the_change_after_it(scenes, text, records):
    assert _only(_parse(scenes, "kitchen", text)) == records


def test_a_heading_that_disagrees_is_reported(scenes):
    out = _parse(scenes, "kitchen", "farther: stay within 10 cm of the kettle")
    assert [u["text"] for u in out["unsupported"]] == ["farther"]


# -- requirements-document English ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "records"),
    [("The speed must be reduced near the vise.",
      [{"type": "speed", "direction": "slower", "target": "vise"}]),
     ("The velocity shall be lowered by 30% in the vicinity of the drill.",
      [{"type": "speed", "direction": "slower", "target": "drill", "factor": 0.7}]),
     ("The speed of the gripper shall be reduced by a factor of 2 near the hammer.",
      [{"type": "speed", "direction": "slower", "target": "hammer", "factor": 0.5}]),
     ("After the toolbox has been passed, the speed shall be doubled.",
      [{"type": "section", "event": "after", "target": "toolbox", "direction": "faster", "factor": 2.0}]),
     ("The gripper speed must be increased by a factor of 1.25 once the drill has been passed.",
      [{"type": "section", "event": "after", "target": "drill", "direction": "faster", "factor": 1.25}]),
     ("On rising segments, the speed shall be increased by 10%.",
      [{"type": "climb", "slope": "rising", "direction": "faster", "factor": 1.1}]),
     ("Where the path turns by more than 30 degrees, the speed shall be halved.",
      [{"type": "turn_speed", "direction": "slower", "angle_deg": 30, "factor": 0.5}]),
     ("The speed shall be reduced by 10% at every corner exceeding 60°.",
      [{"type": "turn_speed", "direction": "slower", "angle_deg": 60, "factor": 0.9}]),
     ("The speed shall be increased near the drill and reduced near the vise.",
      [{"type": "speed", "direction": "faster", "target": "drill"},
       {"type": "speed", "direction": "slower", "target": "vise"}]),
     ("The speed shall not be increased near the vise.",  # as "do not increase the speed near the vise"
      [{"type": "speed", "direction": "slower", "target": "vise"}])],
)  # fmt: skip
def test_the_speed_as_the_subject_of_a_passive(scenes, text, records):
    assert _only(_parse(scenes, "workbench", text)) == records


@pytest.mark.parametrize(
    ("text", "records"),
    [("At no time shall the end effector pass over the toolbox.",
      [{"type": "not_over", "target": "toolbox"}]),
     ("Under no circumstances may the gripper go near the paint can.",
      [{"type": "distance", "direction": "farther", "target": "paint can"}]),
     ("It is essential that the arm never pass over the drill.", [{"type": "not_over", "target": "drill"}]),
     ("It is required that the end effector remain below 1.1 m.",
      [{"type": "bound", "direction": "up", "limit": 1.1}]),
     ("The motion shall end when the gripper first comes within 3 cm of the hammer.",
      [{"type": "stop", "target": "hammer", "within": 0.03}]),
     ("The path shall be cut short once the end effector first gets within 5 cm of the vise.",
      [{"type": "stop", "target": "vise", "within": 0.05}]),
     ("The motion must be truncated when it gets near the drill.", [{"type": "stop", "target": "drill"}]),
     ("All corners in excess of 40 degrees shall be rounded.",
      [{"type": "smooth_corners", "angle_deg": 40}])],
)  # fmt: skip
def test_spec_modals_and_inversions(scenes, text, records):
    assert _only(_parse(scenes, "workbench", text)) == records


def test_a_bare_participle_after_the_speed_never_takes_the_other_sense(scenes):
    out = _parse(scenes, "workbench", "increase the speed near the drill and reduce it near the vise")
    assert _only(out) == [{"type": "speed", "direction": "faster", "target": "drill"},
                          {"type": "speed", "direction": "slower", "target": "vise"}]  # fmt: skip


# -- ROS shorthand and signed axes ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "records"),
    [("after goal: +y 10 cm", [{"type": "extend", "direction": "left", "amount": 0.1}]),
     ("after the goal, continue along -x for 4 cm",
      [{"type": "extend", "direction": "back", "amount": 0.04}]),
     ("shift the whole traj -z 2 cm", [{"type": "cartesian", "direction": "down", "amount": 0.02}]),
     ("move 3 cm in the -y direction (base frame)",
      [{"type": "cartesian", "direction": "right", "amount": 0.03}]),
     ("-z segments: 30% slower",
      [{"type": "climb", "slope": "falling", "direction": "slower", "factor": 0.7}]),
     ("+z parts: +2 cm/s. -z parts: -2 cm/s.",
      [{"type": "climb", "slope": "rising", "direction": "faster", "delta": 0.02},
       {"type": "climb", "slope": "falling", "direction": "slower", "delta": 0.02}])],
)  # fmt: skip
def test_signed_axes_are_the_scenes_direction_words(scenes, text, records):
    """desk.json is in REP-103 axes: +x front, +y left, +z up."""
    assert _only(_parse(scenes, "desk", text)) == records


def test_signed_axes_follow_the_scenes_axes(scenes):
    """In the default axes (right = +x, front = +y) "+y" is front; with axes no word lies along, reported."""
    assert _only(_parse(scenes, "kitchen", "move 3 cm along +y")) == [
        {"type": "cartesian", "direction": "front", "amount": 0.03}
    ]
    turned = scene_from_dict({
        "objects": [{"name": "vase", "shape": "sphere", "position": [0, 0, 0.8], "radius": 0.05}],
        "axes": {"right": [0.7071, 0.7071, 0], "front": [-0.7071, 0.7071, 0], "up": [0, 0, 1]},
    })  # fmt: skip
    out = parse_instruction("move 3 cm along +x", turned)
    assert out["constraints"] == [] and out["unsupported"]
    assert _only(parse_instruction("move 3 cm along +z", turned)) == [
        {"type": "cartesian", "direction": "up", "amount": 0.03}
    ]


@pytest.mark.parametrize(
    "text", ["+x segments: faster", "move -x 3 cm (tool frame)", "move 5 cm left in the camera frame"]
)
def test_what_no_record_of_the_scene_frame_says_is_reported(scenes, text):
    out = _parse(scenes, "desk", text)
    assert out["constraints"] == [] and out["unsupported"]


@pytest.mark.parametrize(
    ("scene", "text", "records"),
    [("desk", "scale vel 0.5 near the laptop", [{"type": "speed", "direction": "slower", "target": "laptop",
                                                "factor": 0.5}]),
     ("desk", "multiply the velocity by 1.5 after passing the stapler",
      [{"type": "section", "event": "after", "target": "stapler", "direction": "faster", "factor": 1.5}]),
     ("desk", "corners > 45 deg: vel x 0.8", [{"type": "turn_speed", "direction": "slower", "angle_deg": 45,
                                               "factor": 0.8}]),
     ("desk", "zigzag, amp 1 cm, 4 periods", [{"type": "pattern", "kind": "zigzag", "amplitude": 0.01,
                                              "periods": 4}]),
     ("workbench", "cut the traj once ee_link within 3 cm of drill", [{"type": "stop", "target": "drill",
                                                                      "within": 0.03}]),
     ("workbench", "keep ee_link z <= 1.1", [{"type": "bound", "axis": "z", "max": 1.1}]),
     ("kitchen", "descents: -10%",
      [{"type": "climb", "slope": "falling", "direction": "slower", "factor": 0.9}])],
)  # fmt: skip
def test_ros_shorthand(scenes, scene, text, records):
    assert _only(_parse(scenes, scene, text)) == records


def test_a_negative_speed_asked_for_is_no_change(scenes):
    """ "v = -0.05 m/s" asks for a speed below zero: never read as 0.05 m/s slower."""
    out = _parse(scenes, "desk", "v = -0.05 m/s")
    assert all(c.get("direction") != "slower" for c in out["constraints"])
    assert out["unsupported"]


# -- a novice's polite wording --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "records"),
    [("Sorry if this is a dumb question, but could the arm slow down near the sofa?",
      [{"type": "speed", "direction": "slower", "target": "sofa"}]),
     ("I'm not very good with robots, but could it keep away from the sock?",
      [{"type": "distance", "direction": "farther", "target": "sock"}]),
     ("This may sound strange, but could it stop near the lampshade?",
      [{"type": "stop", "target": "lampshade"}]),
     ("If it's no trouble, could it stop near the sofa?", [{"type": "stop", "target": "sofa"}]),
     ("If you don't mind, please stop near the sofa.", [{"type": "stop", "target": "sofa"}]),
     ("I was wondering whether it could go over the coffee table.",
      [{"type": "above", "target": "coffee table"}]),
     ("I wonder if the arm could slow down when it goes uphill.",
      [{"type": "climb", "slope": "rising", "direction": "slower"}]),
     ("It would be great if the arm stayed below one metre.",
      [{"type": "bound", "direction": "up", "limit": 1.0}]),
     ("I think it'd be best if the robot never went over the sock.",
      [{"type": "not_over", "target": "sock"}]),
     ("Could it use one of those constant speed profiles, at 0.2 m/s?",
      [{"type": "profile", "kind": "constant", "speed": 0.2}]),
     ("Once it gets to where it normally stops, could it carry on 5 cm to the left?",
      [{"type": "extend", "direction": "left", "amount": 0.05}]),
     ("After the goal, could it keep going 5 cm in the direction it was moving?",
      [{"type": "extend", "amount": 0.05}]),
     ("When it goes downhill, could it slow down on those bits?",
      [{"type": "climb", "slope": "falling", "direction": "slower"}]),
     ("Could it stay below about 1.1 m?", [{"type": "bound", "direction": "up", "limit": 1.1}]),
     ("please never go lower than roughly 80 cm", [{"type": "bound", "direction": "down", "limit": 0.8}])],
)  # fmt: skip
def test_polite_wording_is_read_as_the_request(scenes, text, records):
    assert _only(_parse(scenes, "living_room", text)) == records


def test_a_courtesy_condition_is_a_hedge(scenes):
    hedged = _parse(scenes, "living_room", "If it isn't too much bother, slow down near the sofa.")
    plain = _parse(scenes, "living_room", "slow down near the sofa")
    assert _only(hedged) == _only(plain)
    assert hedged["constraints"][0]["importance"] < plain["constraints"][0]["importance"]


@pytest.mark.parametrize(
    ("text", "records"),
    [("Could it slow down until it has gone past the sofa, and then carry on as normal?",
      [{"type": "section", "event": "until", "target": "sofa", "direction": "slower"}]),
     ("Slow down after the teddy bear; after that it can go back to its normal pace.",
      [{"type": "section", "event": "after", "target": "teddy bear", "direction": "slower"}]),
     ("slow down near the sofa, then resume the usual speed", [{"type": "speed", "direction": "slower",
                                                               "target": "sofa"}]),
     ("Could it stop near the sofa? It doesn't have to go all the way to the goal.",
      [{"type": "stop", "target": "sofa"}]),
     ("smooth corners > 40 deg, keep the endpoints fixed", [{"type": "smooth_corners", "angle_deg": 40}]),
     ("round the corners; the start and goal must remain unchanged", [{"type": "smooth_corners"}]),
     ("soften the corners so it looks less robotic", [{"type": "smooth_corners"}]),
     ("slow down near the sofa to avoid bumping into it",
      [{"type": "speed", "direction": "slower", "target": "sofa"},
       {"type": "distance", "direction": "farther", "target": "sofa"}])],
)  # fmt: skip
def test_asides_beside_a_request_ask_nothing(scenes, text, records):
    assert _only(_parse(scenes, "living_room", text)) == records


@pytest.mark.parametrize(
    "text",
    ["then resume normal speed",  # no change of a part beside it: nothing is read
     "extend the path 10 cm past the goal, endpoints fixed",  # an extension moves an end: reported
     "It doesn't need to go all the way to the end.",  # no stop beside it
     "keep the endpoints fixed",  # nothing else asked
     "I'm sorry, I don't know how to say this, but could it spiral around the sofa?"],  # the spiral stays
)  # fmt: skip
def test_near_misses_of_asides_stay_reported(scenes, text):
    assert _parse(scenes, "living_room", text)["unsupported"]


def test_a_purpose_with_an_amount_or_a_record_stays(scenes):
    out = _parse(scenes, "living_room", "slow down near the sofa so that it doesn't hit it")
    assert _only(out) == [{"type": "speed", "direction": "slower", "target": "sofa"},
                          {"type": "distance", "direction": "farther", "target": "sofa"}]  # fmt: skip
    out = _parse(
        scenes, "living_room", "lengthen the path so that it ends 10 cm beyond where it finishes now"
    )
    assert _only(out) == [{"type": "extend", "amount": 0.1}]


def test_a_profile_restated_as_its_purpose_is_one(scenes):
    out = _parse(scenes, "living_room", "use a constant acceleration, so that it keeps speeding up steadily")
    assert _only(out) == [{"type": "profile", "kind": "constant_acceleration", "direction": "faster"}]


# -- the words themselves -------------------------------------------------------------------------------


def test_dashes_and_signed_axes_are_tokens_of_their_own():
    words = [(t.text, t.kind) for t in tokenize("Not x — y – z - w -- v: +z, -y, e-x, -0.3, x > -0.3")]
    assert words == [("not", "word"), ("x", "word"), ("—", "punct"), ("y", "word"), ("—", "punct"),
                     ("z", "word"), ("—", "punct"), ("w", "word"), ("—", "punct"), ("v", "word"),
                     (":", "punct"), ("+z", "word"), (",", "punct"), ("-y", "word"), (",", "punct"),
                     ("e", "word"), ("x", "word"), (",", "punct"), ("-0.3", "num"), (",", "punct"),
                     ("x", "word"), (">", "word"), ("-0.3", "num")]  # fmt: skip


@pytest.mark.parametrize(
    ("text", "words"),
    [("the speed shall be lowered near the X", "lower the speed near the x"),
     ("At no point must the path go near the X", "the path must never go near the x"),
     ("It is required that the arm be slowed down", "the arm must be slowed down"),
     ("increased by a factor of 3", "increased 3 times"),
     ("scale vel 0.7", "0.7 times the velocity"),
     ("traj amp 2 cm", "trajectory amplitude 2 cm"),
     ("keep the end effector link low", "keep the gripper low"),
     ("I was wondering if you could stop", "could you stop"),
     ("If it isn't too much trouble, stop", "if possible stop"),
     ("lower than roughly 80 cm", "lower than 80 cm"),
     ("in the same direction it was heading", "in the same direction"),
     ("slow down on those bits", "slow down there"),
     ("then go back to the usual pace", "then resume normal speed")],
)  # fmt: skip
def test_the_rewrites_in_words(text, words):
    assert normalised_words(text, objects=("x",)) == words
