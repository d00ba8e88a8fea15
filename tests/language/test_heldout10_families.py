"""The tenth held-out set's families, each with paraphrases of its own (never the set's items) and the near
misses that must keep their reading or be reported: misspelt words of the vocabulary (spelling), reasons
and a narrative's framing (normalise_reasons), math notation, wishes and what no type expresses
(normalise_math)."""

from __future__ import annotations

import pytest

from gelato.language import parse_instruction
from gelato.language.spelling import spelling_of

from .edit_records import assert_only as _only
from .edit_records import assert_reported as _reported
from .edit_records import records as _records


def _parse(scenes, scene, text):
    return parse_instruction(text, scenes[scene])


# -- spelling -----------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("typo", "word"),
    [("amplitiude", "amplitude"), ("perriods", "periods"), ("zigzga", "zigzag"),
     ("trapezoidl", "trapezoidal"), ("velocitty", "velocity"), ("smooht", "smooth"), ("cornres", "corners"),
     ("abvoe", "above"),
     ("slowre", "slower")],
)  # fmt: skip
def test_a_misspelt_word_of_the_vocabulary_is_corrected(typo, word):
    assert spelling_of(typo) == word


@pytest.mark.parametrize("word", ["ever", "cover", "corner", "over", "since", "white", "track", "loose",
                                  "hole", "feel", "vase", "ovr", "kepp", "3", "cm"])  # fmt: skip
def test_a_known_short_or_ambiguous_word_is_never_corrected(word):
    assert spelling_of(word) is None


def test_misspelt_request_parses(scenes):
    _only(
        _parse(scenes, "kitchen", "Smooht the cornres sharper than 30 degrese."),
        [{"type": "smooth_corners", "angle_deg": 30}],
    )
    _only(_parse(scenes, "kitchen", "Dont fly ovre the vase."), [{"type": "not_over", "target": "vase"}])


def test_an_object_word_near_an_edit_word_stays_an_object_word(scenes):
    # "vaze" is a typo of the vase (the grounder's), never another word
    _only(
        _parse(scenes, "kitchen", "Slow down near the vaze."),
        [{"type": "speed", "direction": "slower", "target": "vase"}],
    )


# -- reasons and narrative framing --------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "records"),
    [("Keep away from the vase, because the cat sleeps behind it.",
      [{"type": "distance", "direction": "farther", "target": "vase"}]),
     ("Never fly over the red bowl since the soup inside it spills.",
      [{"type": "not_over", "target": "red bowl"}]),
     ("Slow down near the white mug, as the handle might catch the gripper.",
      [{"type": "speed", "direction": "slower", "target": "white mug"}]),
     ("Since the shelf left of the table is fragile, keep away from the vase.",
      [{"type": "distance", "direction": "farther", "target": "vase"}])],
)  # fmt: skip
def test_a_reason_gives_no_record_and_names_no_object(scenes, text, records):
    _only(_parse(scenes, "kitchen", text), records)


def test_a_reason_that_asks_stays(scenes):
    out = _parse(scenes, "kitchen", "Slow down near the vase, because I want it 10 cm higher.")
    assert out["unsupported"] or len(_records(out)) > 1


def test_as_with_a_motion_verb_is_a_time_not_a_reason(scenes):
    out = _parse(scenes, "kitchen", "Slow down as it passes the vase.")
    assert _records(out), out


@pytest.mark.parametrize(
    ("text", "records"),
    [("Begin by lowering the path by 2 cm; afterwards keep everything as it was.",
      [{"type": "cartesian", "direction": "down", "amount": 0.02}]),
     ("First of all smooth the corners, then leave the rest as planned.", [{"type": "smooth_corners"}]),
     ("Run it as usual, but never go over the vase.", [{"type": "not_over", "target": "vase"}]),
     ("Start off by avoiding the airspace above the red bowl, and then that's all.",
      [{"type": "not_over", "target": "red bowl"}])],
)  # fmt: skip
def test_narrative_connectives_and_unchanged_clauses(scenes, text, records):
    _only(_parse(scenes, "kitchen", text), records)


# -- math notation ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "records"),
    [("speed *= 0.4 uphill", [{"type": "climb", "slope": "rising", "direction": "slower", "factor": 0.4}]),
     ("dv = +0.02 m/s downhill",
      [{"type": "climb", "slope": "falling", "direction": "faster", "delta": 0.02}]),
     ("dv = -0.02 m/s uphill", [{"type": "climb", "slope": "rising", "direction": "slower", "delta": 0.02}]),
     ("stop as soon as distance to the vase <= 4 cm", [{"type": "stop", "target": "vase", "within": 0.04}]),
     ("sine wave, A = 2 cm, n = 4", [{"type": "pattern", "kind": "sine", "amplitude": 0.02, "periods": 4}]),
     ("a = const = 0.2 m/s² over the entire path",
      [{"type": "profile", "kind": "constant_acceleration", "acceleration": 0.2}])],
)  # fmt: skip
def test_math_notation(scenes, text, records):
    _only(_parse(scenes, "kitchen", text), records)


def test_over_the_whole_path_is_no_direction(scenes):
    out = _parse(scenes, "kitchen", "a constant acceleration of 0.1 m/s² over the whole path")
    assert all(r["type"] != "cartesian" for r in _records(out)), _records(out)


# -- wishes -------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "records"),
    [("I'd rather it didn't go over the white mug.", [{"type": "not_over", "target": "white mug"}]),
     ("It would be great if it smoothed the corners.", [{"type": "smooth_corners"}]),
     ("Ideally it would stay in the first quadrant.",
      [{"type": "bound", "axis": "x", "min": 0.0}, {"type": "bound", "axis": "y", "min": 0.0}]),
     ("At no time fly over the vase.", [{"type": "not_over", "target": "vase"}])],
)  # fmt: skip
def test_wishes(scenes, text, records):
    _only(_parse(scenes, "kitchen", text), records)


# -- priority 1: never a wrong answer reported complete -----------------------------------------------


def test_quick_opening_is_no_speed(scenes):
    _only(
        _parse(scenes, "kitchen", "Quick, slow down near the vase."),
        [{"type": "speed", "direction": "slower", "target": "vase"}],
    )


@pytest.mark.parametrize("text", ["don't slow down near the vase", "do not speed up near the red bowl",
                                  "don't go left", "never move right"])  # fmt: skip
def test_a_negated_change_is_reported_never_its_opposite(scenes, text):
    _reported(_parse(scenes, "kitchen", text))


@pytest.mark.parametrize("text", ["max vel 0.2 m/s", "maximum speed 15 cm/s"])
def test_a_speed_cap_is_no_constant_speed(scenes, text):
    _reported(_parse(scenes, "kitchen", text))


def test_a_reason_word_in_a_place_is_kept(scenes):
    _only(
        _parse(scenes, "kitchen", "Top speed 20 cm/s with a trapezoidal profile."),
        [{"type": "profile", "kind": "trapezoidal", "speed": 0.2}],
    )


# -- a speed value beside a section or a place; two speeds; a complaint by a verb of dislike ----------


@pytest.mark.parametrize(
    "text",
    ["Plese go sloower after pasing the red bowl, about 80 mm/s",
     "go slower after passing the red bowl, at 80 mm/s"],
)  # fmt: skip
def test_a_speed_said_alone_after_a_section_is_its_speed(scenes, text):
    _only(
        _parse(scenes, "kitchen", text),
        [{"type": "section", "event": "after", "target": "red bowl", "direction": "slower", "speed": 0.08}],
    )


def test_a_speed_said_alone_after_a_speed_near_an_object_is_reported(scenes):
    _reported(_parse(scenes, "kitchen", "go slower near the red bowl, 80 mm/s"), allowed=("speed",))


@pytest.mark.parametrize(
    "text",
    ["speed near the red bowl: 0.05 m/s", "near the red bowl, go at 0.05 m/s",
     "close to the red bowl: 50 mm/s"],
)  # fmt: skip
def test_a_speed_in_metres_per_second_at_a_bare_place_is_reported(scenes, text):
    _reported(_parse(scenes, "kitchen", text))


def test_a_speed_beside_a_move_of_its_own_stays_two(scenes):
    # adversarial: "get close to" is a change of its own, not the place of the speed
    _only(
        _parse(scenes, "kitchen", "go at 0.05 m/s and get close to the red bowl"),
        [{"type": "profile", "kind": "constant", "speed": 0.05}, {"type": "distance", "direction": "closer"}],
    )


@pytest.mark.parametrize(
    "text",
    ["use a constant speed of 0.2 m/s and a constant speed of 0.3 m/s", "go at 0.2 m/s, then at 0.3 m/s",
     "keep a steady 0.2 m/s. Keep a steady 0.3 m/s."],
)  # fmt: skip
def test_two_different_constant_speeds_are_reported(scenes, text):
    _reported(_parse(scenes, "kitchen", text))


def test_the_same_constant_speed_twice_is_one(scenes):
    _only(
        _parse(scenes, "kitchen", "keep a constant 0.2 m/s and a constant 0.2 m/s"),
        [{"type": "profile", "kind": "constant", "speed": 0.2}],
    )


@pytest.mark.parametrize(
    ("text", "expected"),
    [("I don't like how fast it takes the turns, half that", {"direction": "slower", "factor": 0.5}),
     ("I dislike how fast it takes the turns", {"direction": "slower"}),
     ("it bugs me how fast it takes the turns", {"direction": "slower"}),
     ("I hate how slowly it takes the turns", {"direction": "faster"})],
)  # fmt: skip
def test_a_complaint_by_a_verb_of_dislike_asks_the_other_way(scenes, text, expected):
    _only(_parse(scenes, "kitchen", text), [{"type": "turn_speed", **expected}])


def test_a_dislike_near_an_object_asks_the_other_way(scenes):
    _only(
        _parse(scenes, "kitchen", "I hate that it goes so fast near the red bowl"),
        [{"type": "speed", "direction": "slower", "target": "red bowl"}],
    )


def test_the_complaint_of_the_brief_is_never_faster(scenes):
    got = _records(_parse(scenes, "kitchen", "I hate how fast it takes the turns — half that, please."))
    assert [r["direction"] for r in got] == ["slower"], got


def test_halving_after_a_faster_change_is_no_factor(scenes):
    # adversarial: "half that" after "faster" has no faster reading, so no factor is made up
    got = _records(_parse(scenes, "kitchen", "go faster in the turns, half that"))
    assert all("factor" not in r or r["factor"] is None for r in got), got


@pytest.mark.parametrize(
    "text",
    ["go faster, but not near the red bowl", "slow down, but not close to the kettle",
     "move quicker, and not around the red bowl"],
)  # fmt: skip
def test_a_place_refused_after_a_speed_change_is_its_exception_reported_not_a_distance(scenes, text):
    out = _parse(scenes, "kitchen", text)
    _reported(out, allowed=("speed",))
    assert [r.get("target") for r in _records(out)] == [None]  # the change itself, no distance record


def test_a_place_refused_after_a_placed_speed_change_only_contrasts(scenes):
    out = _parse(scenes, "kitchen", "slow down near the red bowl, not near the kettle")
    _only(out, [{"type": "speed", "direction": "slower", "target": "red bowl"}])
    # a place refused after a move is still a wish of its own (unchanged)
    out = _parse(scenes, "kitchen", "go over the cutting board, not near it")
    assert [r["type"] for r in _records(out)] == ["above", "distance"]


def test_the_moment_after_a_coordinator_is_a_time_not_an_object(scenes):
    text = "Keep going, and the moment it gets within 4 cm of the beach ball, stop."
    out = _parse(scenes, "playroom", text)
    got = [r for r in _records(out) if r["type"] == "stop"]
    assert len(got) == 1 and got[0]["target"] == "beach ball" and got[0]["within"] == pytest.approx(0.04)
