"""The embedded parser's discourse rules: ellipsis, anaphora, places, negation, metrics, order, spans."""

from __future__ import annotations

import pytest

from gelato.constraints import parse_constraints
from gelato.errors import AmbiguousObjectError, InputError, UnknownObjectError
from gelato.language import parse_instruction, parse_instructions


def _short(out):
    keep = ("type", "direction", "target", "intensity", "min_distance", "max_distance", "amount", "factor",
            "within", "clearance")  # fmt: skip
    return [{k: c[k] for k in keep if k in c} for c in out["constraints"]]


def test_a_shared_verb_and_an_anaphor(kitchen):
    text = "stay away from the vase and the mug, then approach the table and slow down there"
    out = parse_instruction(text, kitchen)
    assert [(c["type"], c["direction"], c["target"]) for c in out["constraints"]] == [
        ("distance", "farther", "vase"), ("distance", "farther", "white mug"),
        ("distance", "closer", "table"), ("speed", "slower", "table")]  # fmt: skip


def test_a_when_clause_says_where_the_previous_change_applies(kitchen):
    out = parse_instruction("go a bit faster when passing near the red bowl", kitchen)
    assert _short(out) == [{"type": "speed", "direction": "faster", "target": "red bowl", "intensity": 0.7}]
    out = parse_instruction("Near the vase, slow down.", kitchen)
    assert _short(out) == [{"type": "speed", "direction": "slower", "target": "vase", "intensity": 1.0}]


@pytest.mark.parametrize(
    ("text", "direction"),
    [("don't go near the vase", "farther"), ("you are too close to the vase", "farther"),
     ("don't go too close to the vase", "farther"), ("avoid getting close to the vase", "farther"),
     ("never avoid the vase", "closer")],
)  # fmt: skip
def test_negation_and_too_invert(kitchen, text, direction):
    (c,) = parse_instruction(text, kitchen)["constraints"]
    assert (c["type"], c["direction"], c["target"]) == ("distance", direction, "vase")


@pytest.mark.parametrize(
    ("text", "expected"),
    [("keep at least 20 cm from the vase", {"direction": "farther", "min_distance": 0.2}),
     ("stay within 0.3 of the vase", {"direction": "closer", "max_distance": 0.3}),
     ("never come within 5 cm of the vase", {"direction": "farther", "min_distance": 0.05}),
     ("go 10 cm higher", {"type": "cartesian", "direction": "up", "amount": 0.1}),
     ("slow down to half speed near the vase", {"type": "speed", "factor": 0.5}),
     ("go twice as fast", {"type": "speed", "direction": "faster", "factor": 2.0}),
     ("reduce the speed by 25% within 0.2 m of the vase", {"factor": 0.75, "within": 0.2}),
     ("pass 5 cm above the table", {"type": "above", "clearance": 0.05})],
)  # fmt: skip
def test_metric_amounts(kitchen, text, expected):
    (c,) = parse_instruction(text, kitchen)["constraints"]
    assert {k: c.get(k) for k in expected} == pytest.approx(expected)


def test_unsupported_parts_are_reported_and_the_rest_kept(kitchen):
    out = parse_instruction("go left, then do a spiral, and add more waypoints; slow down", kitchen)
    assert [c["type"] for c in out["constraints"]] == ["cartesian", "speed"]
    assert [u["text"] for u in out["unsupported"]] == ["do a spiral", "add more waypoints"]
    assert all(u["reason"] for u in out["unsupported"])
    assert parse_instruction("there", kitchen)["unsupported"]  # a pronoun with nothing before it


def test_order_and_text_spans(kitchen):
    text = "Go LEFT, and avoid the Vase. Then slow down!"
    out = parse_instruction(text, kitchen)
    assert [c["order"] for c in out["constraints"]] == [0, 1, 2]
    assert [c["text"] for c in out["constraints"]] == ["Go LEFT", "avoid the Vase", "slow down"]
    parse_constraints(out["constraints"], target_names=kitchen.names)
    both = parse_instructions(["avoid the vase", "go faster near it"], kitchen)
    assert [(c["order"], c.get("target")) for c in both["constraints"]] == [(0, "vase"), (1, "vase")]


def test_importance_from_fragility_and_emphasis(kitchen):
    out = parse_instruction(
        "avoid the table, avoid the vase, above all avoid the mug, ideally go left", kitchen
    )
    assert [c["importance"] for c in out["constraints"]] == [1.0, 1.5, 2.0, 0.5]


def test_errors_name_the_objects(kitchen):
    with pytest.raises(UnknownObjectError, match="objects: red bowl, blue bowl, vase, white mug, table"):
        parse_instruction("approach the piano", kitchen)
    with pytest.raises(AmbiguousObjectError, match="red bowl, blue bowl"):
        parse_instruction("slow down near the bowl", kitchen)
    for empty in ("", "   ", "?!", "..."):
        with pytest.raises(InputError, match="empty"):
            parse_instruction(empty, kitchen)
    with pytest.raises(InputError, match="backends"):
        parse_instruction("go left", kitchen, backend="magic")
    with pytest.raises(InputError):
        parse_instructions([], kitchen)


def test_the_latte_quirks(kitchen):
    assert _short(parse_instruction("walk very faster ", kitchen)) == [
        {"type": "speed", "direction": "faster", "intensity": 1.5}]  # fmt: skip
    assert _short(parse_instruction("stay very closer to the vase", kitchen))[0]["intensity"] == 1.5
    for text in ("upper part", "godown", "staydown", "bottom part"):
        assert parse_instruction(text, kitchen)["constraints"][0]["type"] == "cartesian"


@pytest.mark.parametrize(
    ("text", "ctype", "field", "value"),
    [
        ("go over the vase with 15 cm of clearance", "above", "clearance", 0.15),
        ("pass above the table with 5 cm to spare", "above", "clearance", 0.05),
        ("keep 10 cm of space from the vase", "distance", "min_distance", 0.1),
    ],
)
def test_measure_nouns_after_an_amount_are_not_objects(kitchen, text, ctype, field, value):
    (constraint,) = parse_instruction(text, kitchen)["constraints"]
    assert constraint["type"] == ctype and constraint[field] == pytest.approx(value)


@pytest.mark.parametrize(
    "first",
    [
        "slow down a bit",
        "go much faster when passing the red bowl",
        "stay at least 25 cm from the red bowl",
        "get within 8 cm of the red bowl",
        "shift the path a lot down",
    ],
)
@pytest.mark.parametrize("connective", [" but ", " and ", ", then ", "; ", ", and also "])
def test_come_to_within_after_another_change_is_a_change_of_its_own(kitchen, first, connective):
    out = _short(parse_instruction(first + connective + "come to within 10 cm of the vase", kitchen))
    assert len(out) == 2
    assert out[1] == {"type": "distance", "direction": "closer", "target": "vase", "intensity": 1.0,
                      "max_distance": 0.1}  # fmt: skip
    assert out[0].get("target") in (None, "red bowl")


def test_or_inside_an_amount_does_not_split_the_clause(kitchen):
    out = parse_instruction("keep 30 cm or more between the path and the vase, and go left", kitchen)
    assert _short(out) == [
        {"type": "distance", "direction": "farther", "target": "vase", "intensity": 1.0, "min_distance": 0.3},
        {"type": "cartesian", "direction": "left", "intensity": 1.0}]  # fmt: skip
    assert out["constraints"][0]["text"] == "keep 30 cm or more between the path and the vase"
    assert not out["unsupported"]


@pytest.mark.parametrize(
    "text",
    [
        "be careful and slow down by the vase",
        "Please be careful and slow down near the vase.",
        "slow down near the vase and be careful",
        "be gentle and go slower past the vase",
        "could you be careful and slow down by the vase?",
    ],
)
def test_a_manner_next_to_a_change_of_its_kind_is_that_change(kitchen, text):
    out = parse_instruction(text, kitchen)
    assert _short(out) == [{"type": "speed", "direction": "slower", "target": "vase", "intensity": 1.0}]
    assert "careful" in out["constraints"][0]["text"] or "gentle" in out["constraints"][0]["text"]


def test_a_manner_alone_or_next_to_another_change_stays(kitchen):
    assert _short(parse_instruction("be careful", kitchen)) == [
        {"type": "speed", "direction": "slower", "intensity": 1.0}]  # fmt: skip
    out = _short(parse_instruction("be careful and avoid the vase", kitchen))
    assert [(c["type"], c["direction"]) for c in out] == [("speed", "slower"), ("distance", "farther")]
    # a change, not a manner: "hurry up" and "speed up near the vase" are two requests
    assert len(parse_instruction("speed up near the vase, then hurry up", kitchen)["constraints"]) == 2
    # separate commands (DS.2 style) are never merged
    assert len(parse_instructions(["be careful", "slow down near the vase"], kitchen)["constraints"]) == 2


def test_objects_coordinated_before_a_shared_change_share_it(kitchen):
    out = parse_instruction("give the vase and the white mug more room", kitchen)
    assert [(c["type"], c["direction"], c["target"]) for c in out["constraints"]] == [
        ("distance", "farther", "vase"), ("distance", "farther", "white mug")]  # fmt: skip
    out = parse_instruction("give both the vase and the table some space", kitchen)
    assert [c["target"] for c in out["constraints"]] == ["vase", "table"]


def test_a_place_with_no_change_of_its_own_is_reported_not_dropped(kitchen):
    out = parse_instruction("Near the vase, slow down near the table", kitchen)
    assert _short(out) == [{"type": "speed", "direction": "slower", "target": "table", "intensity": 1.0}]
    assert [u["text"] for u in out["unsupported"]] == ["Near the vase"]


@pytest.mark.parametrize(
    ("text", "within"),
    [("slow down when within 10 cm of the vase", 0.1),
     ("go faster while you are within 0.2 m of the vase", 0.2),
     ("slow down when you are no more than 5 cm from the vase", 0.05)],
)  # fmt: skip
def test_a_when_place_with_a_radius_is_the_speed_change_within(kitchen, text, within):
    out = parse_instruction(text, kitchen)
    (c,) = _short(out)
    assert (c["type"], c["target"], c["within"]) == ("speed", "vase", pytest.approx(within))
    assert not out["unsupported"]


def test_a_when_place_beyond_a_radius_or_for_another_change_is_reported(kitchen):
    out = parse_instruction("slow down when you are more than 10 cm from the vase", kitchen)
    assert _short(out) == [{"type": "speed", "direction": "slower", "target": "vase", "intensity": 1.0}]
    assert len(out["unsupported"]) == 1
    out = parse_instruction("go up when within 10 cm of the vase", kitchen)
    assert _short(out) == [{"type": "cartesian", "direction": "up", "target": "vase", "intensity": 1.0}]
    assert "speed" in out["unsupported"][0]["reason"]


# -- issue #11: nothing done silently, coordination distributes -------------------------------------


@pytest.mark.parametrize(
    ("text", "direction", "amount"),
    [("after reaching the goal, continue 20 cm to the right", "right", 0.2),
     ("continue 20 cm to the right after reaching the goal", "right", 0.2),
     ("continue 20 cm to the right, after you reach the goal", "right", 0.2),
     ("once at the goal, move left by 10 cm", "left", 0.1), ("when you reach the end, go 10 cm up", "up",
      0.1),
     ("overshoot the goal by 5 cm", None, 0.05), ("continue past the end by 20 cm", None, 0.2)],
)  # fmt: skip
def test_what_happens_after_the_goal_is_an_extension(kitchen, text, direction, amount):
    # issue #21: "extend" (these were unsupported before it)
    out = parse_instruction(text, kitchen)
    assert [(c["type"], c.get("direction"), c.get("amount")) for c in out["constraints"]] == [
        ("extend", direction, amount)]  # fmt: skip
    assert out["unsupported"] == []


@pytest.mark.parametrize("text", ["before starting, go down 5 cm", "before the start, move left"])
def test_what_happens_before_the_start_is_unsupported_and_changes_nothing(kitchen, text):
    out = parse_instruction(text, kitchen)
    assert out["constraints"] == []
    assert out["unsupported"] and all("beyond" in u["reason"] for u in out["unsupported"])


def test_a_second_move_after_the_goal_is_reported(kitchen):
    out = parse_instruction("after the goal, go up. Then go left", kitchen)
    assert [(c["type"], c.get("direction")) for c in out["constraints"]] == [("extend", "up")]
    assert [u["text"] for u in out["unsupported"]] == ["go left"]


def test_the_beyond_reading_ends_where_the_path_takes_over(kitchen):
    out = parse_instruction(
        "before the start, move 5 cm to the left and then slow down near the vase", kitchen
    )
    assert _short(out) == [{"type": "speed", "direction": "slower", "target": "vase", "intensity": 1.0}]
    out = parse_instruction("after reaching the goal, go up. Avoid the vase.", kitchen)
    assert [(c["type"], c.get("direction"), c.get("target")) for c in out["constraints"]] == [
        ("extend", "up", None), ("distance", "farther", "vase")]  # fmt: skip


def test_a_change_after_passing_an_object_is_a_sequence_no_type_orders(kitchen):
    out = parse_instruction("after you reach the mug, walk 1 m to the right", kitchen)
    assert out["constraints"] == [] and len(out["unsupported"]) == 2
    assert all("in time" in u["reason"] for u in out["unsupported"])


@pytest.mark.parametrize(
    ("text", "reason"),
    [("hover above the red bowl for a few seconds", "duration"), ("pause for 2 s near the mug", "duration"),
     ("hover for some time", "duration"), ("linger around the vase", "dwelling"),
     ("make a circle around the vase", "circle"), ("move back and forth", "oscillation"), ("do a spiral",
      "spiral"),
     ("use 100 waypoints", "waypoints"), ("mirror the trajectory", "mirrors"),
     ("rotate the path by 90 degrees", "rotates"), ("reflect the path", "mirrors"),
     ("in the middle of the path, go higher", "region")],
)  # fmt: skip
def test_dwells_shapes_waypoints_and_reflections_are_unsupported(kitchen, text, reason):
    out = parse_instruction(f"{text}, and avoid the table", kitchen)
    assert _short(out) == [{"type": "distance", "direction": "farther", "target": "table", "intensity": 1.0}]
    assert out["unsupported"] and reason in out["unsupported"][0]["reason"]


@pytest.mark.parametrize(
    ("text", "expected"),
    [("keep at least 0.2 from the red bowl and the mug",
      [("distance", "red bowl", "min_distance", 0.2), ("distance", "white mug", "min_distance", 0.2)]),
     ("move left and up by 10 cm", [("cartesian", None, "amount", 0.1), ("cartesian", None, "amount", 0.1)]),
     ("go 10 cm left and up", [("cartesian", None, "amount", 0.1), ("cartesian", None, "amount", 0.1)]),
     ("move 10 cm to the left and to the front",
      [("cartesian", None, "amount", 0.1), ("cartesian", None, "amount", 0.1)]),
     ("move away from the vase and the mug by at least 20 cm",
      [("distance", "vase", "min_distance", 0.2), ("distance", "white mug", "min_distance", 0.2)])],
)  # fmt: skip
def test_coordination_shares_metrics(kitchen, text, expected):
    got = parse_instruction(text, kitchen)["constraints"]
    assert len(got) == len(expected)
    for c, (ctype, target, key, value) in zip(got, expected, strict=True):
        assert (c["type"], c.get("target"), c.get(key)) == (ctype, target, pytest.approx(value))


def test_an_elliptical_part_only_shares_what_it_leaves_out(kitchen):
    out = parse_instruction("move 10 cm left and go up", kitchen)  # "go up" states its own change
    assert [c.get("amount") for c in out["constraints"]] == [0.1, None]
    out = parse_instruction("go closer to the vase and away from the mug by at least 20 cm", kitchen)
    assert [c.get("min_distance") for c in out["constraints"]] == [None, 0.2]  # other direction: not shared
    out = parse_instruction("move 30% faster and slow down a lot near the vase", kitchen)
    assert [c.get("factor") for c in out["constraints"]] == [1.3, None]


def test_two_changes_in_one_clause_keep_their_own_objects(kitchen):
    out = parse_instruction("walk closer to the red bowl keeping a greater distance from the vase", kitchen)
    assert [(c["direction"], c["target"]) for c in out["constraints"]] == [("closer", "red bowl"),
                                                                          ("farther", "vase")]  # fmt: skip
    assert out["unsupported"] == []


def test_a_speed_in_metres_per_second_near_an_object_is_reported(kitchen):
    out = parse_instruction("slow down to 0.1 m/s near the vase", kitchen)
    assert _short(out) == [{"type": "speed", "direction": "slower", "target": "vase", "intensity": 1.0}]
    assert "0.1 m/s" in out["unsupported"][0]["reason"]


@pytest.mark.parametrize(
    ("text", "types"),
    [("keep a constant velocity of 0.2", ["profile"]),
     ("walk faster in close vicinity of the vase", ["speed"]),
     ("hover above the red bowl for a few seconds", []), ("speed up towards the end", ["profile"]),
     ("move the goal 10 cm to the left", ["endpoint"])],
)  # fmt: skip
def test_the_issue_examples_no_longer_throw_the_instruction_away(kitchen, text, types):
    assert [c["type"] for c in parse_instruction(text, kitchen)["constraints"]] == types


@pytest.mark.parametrize("text", ["go up 5 cm at the halfway point", "move up 10 cm midway"])
def test_a_change_at_a_part_of_the_path_no_type_names_is_unsupported(kitchen, text):
    out = parse_instruction(text, kitchen)
    assert out["constraints"] == [] and "region" in out["unsupported"][0]["reason"]
