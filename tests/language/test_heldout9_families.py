"""The ninth held-out set's families, each with paraphrases of its own (never the set's items) and the near
misses that must keep their reading or be reported: a message's layout — an email's framing, a list's items
and headers — (gelato.language.layout), an email's labels, a question's frame and British wording
(normalise_mail), terse keyword notes (normalise_terse), a length said alone after its change
(discourse_lengths) and an unknown verb before an object (clauses)."""

from __future__ import annotations

import pytest

from gelato.language import parse_instruction
from gelato.language.layout import lay_out

from .edit_records import assert_only as _only
from .edit_records import records as _records


def _parse(scenes, scene, text):
    return parse_instruction(text, scenes[scene])


# -- layout: an email's framing -----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "records"),
    [("Hello robotics crew,\n\nCould you slow down near the kettle?\n\nMany thanks,\nBeatriz",
      [{"type": "speed", "direction": "slower", "target": "kettle"}]),
     ("Dear Dr Okafor,\n\nPlease keep the path away from the vase.\n\nKind regards,\nThe Lab Team",
      [{"type": "distance", "direction": "farther", "target": "vase"}]),
     ("Hey folks,\nsmooth out the corners please\nCheers!\nT.", [{"type": "smooth_corners"}]),
     ("Good morning,\n\nNever go over the toaster.\n\nAll the best,\nMo",
      [{"type": "not_over", "target": "toaster"}]),
     ("Hi,\n\nstop when within 3 cm of the red bowl\n\nThank you in advance,\nLin",
      [{"type": "stop", "target": "red bowl", "within": 0.03}])],
)  # fmt: skip
def test_salutation_sign_off_and_name_are_framing(scenes, text, records):
    _only(_parse(scenes, "kitchen", text), records)


@pytest.mark.parametrize("name", ["Will", "Stop", "Max Faster", "Rob"])
def test_a_name_that_is_a_word_is_no_instruction(scenes, name):
    text = f"Hi team,\n\nSlow down near the vase.\n\nThanks,\n{name}"
    _only(_parse(scenes, "kitchen", text), [{"type": "speed", "direction": "slower", "target": "vase"}])


def test_a_request_on_the_line_after_a_sign_off_is_still_read(scenes):
    text = "Hi,\n\nSlow down near the vase.\n\nThanks,\nalso avoid the toaster please"
    assert [r["target"] for r in _records(_parse(scenes, "kitchen", text))] == ["vase", "toaster"]


def test_framing_alone_is_reported(scenes):
    out = _parse(scenes, "kitchen", "Hi team,\n\nThanks,\nAna")
    assert out["constraints"] == [] and out["unsupported"]


def test_layout_keeps_offsets():
    text = "Hi all,\n- slow down\n- avoid the vase\nCheers,\nJo"
    laid = lay_out(text, lambda words: set()).text
    assert len(laid) == len(text) and laid.index("slow") == text.index("slow")
    assert "Hi" not in laid and "Jo" not in laid and "-" not in laid


# -- layout: a list's items and headers ---------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "records"),
    [("Things to change:\n- never go higher than 1.2 m\n- slow down in the sharp turns",
      [{"type": "bound", "direction": "up", "limit": 1.2}, {"type": "turn_speed", "direction": "slower"}]),
     ("1) avoid flying over the toaster\n2) round off the corners",
      [{"type": "not_over", "target": "toaster"}, {"type": "smooth_corners"}]),
     ("* keep x positive\n* stay 4 cm away from the kettle",
      [{"type": "bound", "axis": "x", "min": 0.0},
       {"type": "distance", "direction": "farther", "target": "kettle", "min_distance": 0.04}]),
     ("- stay in the second quadrant", [{"type": "bound", "axis": "x", "max": 0.0},
                                        {"type": "bound", "axis": "y", "min": 0.0}])],
)  # fmt: skip
def test_each_list_item_is_a_clause_of_its_own(scenes, text, records):
    _only(_parse(scenes, "kitchen", text), records)


@pytest.mark.parametrize(
    ("text", "records"),
    [("Pattern:\n- zigzag\n- amplitude 2 cm\n- 6 periods",
      [{"type": "pattern", "kind": "zigzag", "amplitude": 0.02, "periods": 6}]),
     ("Corners:\n- sharper than 50 degrees\n- go at 40% of the speed",
      [{"type": "turn_speed", "direction": "slower", "angle_deg": 50.0, "factor": 0.4}]),
     ("After the goal:\n- carry on 6 cm to the left",
      [{"type": "extend", "direction": "left", "amount": 0.06}]),
     ("Near the kettle:\n- slow down\n- keep 5 cm away",
      [{"type": "speed", "direction": "slower", "target": "kettle"},
       {"type": "distance", "direction": "farther", "target": "kettle", "min_distance": 0.05}]),
     ("Toaster:\n- keep at least 6 cm from it",
      [{"type": "distance", "direction": "farther", "target": "toaster", "min_distance": 0.06}])],
)  # fmt: skip
def test_a_topic_header_is_filled_by_its_items(scenes, text, records):
    _only(_parse(scenes, "kitchen", text), records)


def test_an_unknown_item_is_reported_never_dropped(scenes):
    out = _parse(scenes, "kitchen", "To do:\n- slow down\n- polish the vase")
    assert _records(out) == [{"type": "speed", "direction": "slower"}]
    assert [u["text"] for u in out["unsupported"]] == ["polish the vase"]


def test_an_unsupported_item_keeps_its_reason(scenes):
    out = _parse(scenes, "kitchen", "Requests:\n- loop around the kettle\n- never pass over the toaster")
    assert [r["type"] for r in _records(out)] == ["not_over"]
    assert any("loop" in u["text"] for u in out["unsupported"])


def test_a_header_alone_makes_no_record(scenes):
    out = _parse(scenes, "kitchen", "Requirements:")
    assert out["constraints"] == [] and out["unsupported"]


def test_a_header_that_asks_for_the_unsupported_is_reported(scenes):
    out = _parse(scenes, "kitchen", "Do a spiral:\n- three turns")
    assert out["constraints"] == [] and any("spiral" in u["text"] for u in out["unsupported"])


def test_a_list_marker_is_never_reported(scenes):
    out = _parse(scenes, "kitchen", "1. Do not fly over the vase.\n2. Frobnicate wildly.")
    assert all(u["text"].strip() not in ("1", "2") for u in out["unsupported"])
    assert [r["type"] for r in _records(out)] == ["not_over"] and out["unsupported"]


# -- an email's labels, a question's frame, British wording --------------------------------------------


@pytest.mark.parametrize(
    ("text", "records"),
    [("Small request: once it is past the toaster, can it go 20% slower?",
      [{"type": "section", "direction": "slower", "target": "toaster", "event": "after", "factor": 0.8}]),
     ("One more thing: after passing the kettle, go 10% faster",
      [{"type": "section", "direction": "faster", "target": "kettle", "event": "after"}]),
     ("What if it slowed down near the vase?", [{"type": "speed", "direction": "slower", "target": "vase"}]),
     ("Is there any way to make it avoid flying over the toaster?",
      [{"type": "not_over", "target": "toaster"}]),
     ("Would it be possible to round off the corners?", [{"type": "smooth_corners"}]),
     ("What if it zig-zagged along the path?", [{"type": "pattern", "kind": "zigzag"}]),
     ("Whilst passing the kettle, slow down.",
      [{"type": "speed", "direction": "slower", "target": "kettle"}]),
     ("Smooth the corners, would you?", [{"type": "smooth_corners"}]),
     ("Slow down near the kettle, there's a love.",
      [{"type": "speed", "direction": "slower", "target": "kettle"}]),
     ("Go easy on the speed near the vase.", [{"type": "speed", "direction": "slower", "target": "vase"}]),
     ("Keep well clear of the kettle, no closer than 12 cm.",
      [{"type": "distance", "direction": "farther", "target": "kettle", "min_distance": 0.12}]),
     ("Give the vase a wide berth, a minimum of 20 cm.",
      [{"type": "distance", "direction": "farther", "target": "vase", "min_distance": 0.2}]),
     ("After the goal, keep going a touch further in the same direction, roughly 3 cm.",
      [{"type": "extend", "amount": 0.03}])],
)  # fmt: skip
def test_labels_questions_and_british_wording(scenes, text, records):
    _only(_parse(scenes, "kitchen", text), records)


def test_quick_is_still_a_speed_outside_a_label(scenes):
    out = _parse(scenes, "kitchen", "Be quick near the toaster.")
    assert _records(out)[0]["direction"] == "faster"


def test_a_length_with_the_wrong_bound_stays_reported(scenes):
    out = _parse(scenes, "kitchen", "Keep away from the vase, at most 30 cm.")
    assert "min_distance" not in _records(out)[0] and out["unsupported"]


def test_a_length_after_a_speed_change_stays_reported(scenes):
    out = _parse(scenes, "kitchen", "Slow down near the vase, at least 30 cm.")
    assert out["unsupported"]


# -- terse keyword notes ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "records"),
    [("altitude: max 1.25 m", [{"type": "bound", "direction": "up", "limit": 1.25}]),
     ("z: min 0.85", [{"type": "bound", "axis": "z", "min": 0.85}]),
     ("uphill -> x1.2", [{"type": "climb", "slope": "rising", "direction": "faster", "factor": 1.2}]),
     ("descents → x0.8", [{"type": "climb", "slope": "falling", "direction": "slower", "factor": 0.8}]),
     ("zigzag, A = 15 mm, 4 cycles",
      [{"type": "pattern", "kind": "zigzag", "amplitude": 0.015, "periods": 4}]),
     ("post-goal: 5 cm more to the right", [{"type": "extend", "direction": "right", "amount": 0.05}]),
     ("stop: 4 cm short of toaster", [{"type": "stop", "target": "toaster", "within": 0.04}]),
     ("no passing over: kettle", [{"type": "not_over", "target": "kettle"}]),
     ("continue 4 cm up once the gripper gets to the goal",
      [{"type": "extend", "direction": "up", "amount": 0.04}])],
)  # fmt: skip
def test_terse_keyword_notes(scenes, text, records):
    _only(_parse(scenes, "kitchen", text), records)


def test_a_comparison_with_an_axis_is_no_product(scenes):
    _only(_parse(scenes, "kitchen", "x > 0.2"), [{"type": "bound", "axis": "x", "min": 0.2}])


# -- an unknown verb before an object -----------------------------------------------------------------


@pytest.mark.parametrize("text", ["Slow down. Wibble the vase.", "slow down, polish the kettle"])
def test_an_unknown_verb_before_an_object_is_reported(scenes, text):
    out = _parse(scenes, "kitchen", text)
    assert _records(out) == [{"type": "speed", "direction": "slower"}] and out["unsupported"]


def test_a_bare_object_still_shares_the_change(scenes):
    _only(_parse(scenes, "kitchen", "slow down near the vase and the kettle"),
          [{"type": "speed", "direction": "slower", "target": "vase"},
           {"type": "speed", "direction": "slower", "target": "kettle"}])  # fmt: skip
