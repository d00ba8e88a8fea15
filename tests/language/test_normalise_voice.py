"""The seventh set's families, continued: a signed speed change, cutting the path where it first comes
near an object, the teacher's "you" + a verb as a request, a "there's ..." sentence as context
(gelato.language.normalise_voice), a condition after "and" belonging to the change after it, and "don't
stop yet; go on" (gelato.language.discourse_edits). Paraphrases written for the purpose, and near misses
that must stay as they were."""

from __future__ import annotations

from typing import Any

import pytest

from gelato.language import parse_instruction

from .edit_records import normalised_words
from .edit_records import records as _records


def _check(out: dict[str, Any], expected: list[dict[str, Any]]) -> None:
    assert out["unsupported"] == []
    records = _records(out)
    assert len(records) == len(expected)
    for want, got in zip(expected, records, strict=True):
        for k, v in want.items():
            assert got.get(k) == (pytest.approx(v) if isinstance(v, float) else v), (k, got)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("uphill: plus 3 cm/s", "uphill 3 cm s faster"),
        ("on descents, minus 2 cm/s", "on descents 2 cm s slower"),
        ("plus 20 % when climbing", "20 faster when climbing"),
        ("zigzag with minus 2 cm amplitude", "zigzag with minus 2 cm amplitude"),  # near miss: a length
        ("cut off the path when it first gets within 4 cm of x", "stop when it gets within 4 cm of x"),
        ("you reach the goal", "you reach the goal"),  # near miss: an arrival, no request
        ("you slow down near it", "slow down near it"),
        ("when you go near it, stop", "when you go near it stop"),  # near miss: a condition's subject
        ("can you go faster", "can you go faster"),  # near miss: a question keeps its subject
        ("you are too close to it", "you are too close to it"),  # near miss: a state
    ],
)
def test_voice_words(text: str, words: str) -> None:
    assert normalised_words(text) == words


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (
            "When climbing: plus 4 cm/s.",
            [{"type": "climb", "slope": "rising", "direction": "faster", "delta": 0.04, "factor": None}],
        ),
        (
            "Downhill parts, minus 3 cm/s.",
            [{"type": "climb", "slope": "falling", "direction": "slower", "delta": 0.03}],
        ),
        (
            "please cut the motion short where it first gets within 6 cm of the kettle",
            [{"type": "stop", "target": "kettle", "within": 0.06}],
        ),
        (
            "could you end the path when it first comes within 10 cm of the vase?",
            [{"type": "stop", "target": "vase", "within": 0.1}],
        ),
        ("In the sharp bends you slow down.", [{"type": "turn_speed", "direction": "slower"}]),
        ("The vase breaks easily; you never pass over it.", [{"type": "not_over", "target": "vase"}]),
        (
            "Shift the path 5 cm to the left, and once you get to the goal, you go on 10 cm forward.",
            [
                {"type": "cartesian", "direction": "left", "amount": 0.05},
                {"type": "extend", "direction": "front", "amount": 0.1},
            ],
        ),
        (
            "Once you are at the goal, you don't stop there yet; you keep going 12 cm left.",
            [{"type": "extend", "direction": "left", "amount": 0.12}],
        ),
        (
            "never go below 90 cm. there are bowls and things down there",
            [{"type": "bound", "direction": "down", "limit": 0.9}],
        ),
    ],
)
def test_voice_requests(edit_kitchen: Any, text: str, expected: list[dict[str, Any]]) -> None:
    _check(parse_instruction(text, edit_kitchen), expected)


def test_plain_speed_is_still_a_constant_speed(edit_kitchen: Any) -> None:
    # near miss: a speed without a sign stays a constant speed, not a change
    records = _records(parse_instruction("move at 5 cm/s", edit_kitchen))
    assert [(r["type"], r.get("kind")) for r in records] == [("profile", "constant")]


def test_cut_without_a_place_stays(edit_kitchen: Any) -> None:
    # near miss: cutting the path with no "where it gets ..." is no stop at an object
    out = parse_instruction("end the path a bit earlier", edit_kitchen)
    assert all(r["type"] != "stop" for r in _records(out))


def test_condition_before_and_still_pairs_backwards(edit_kitchen: Any) -> None:
    # near miss: "and when ..." with no change after it stays the condition of the change before it
    records = _records(parse_instruction("slow down, and when going downhill, go even slower", edit_kitchen))
    assert [r["type"] for r in records] == ["speed", "climb"]


def test_there_sentence_opening_the_instruction_stays(edit_kitchen: Any) -> None:
    # near miss: an existential sentence that opens the instruction is not dropped as context
    words = "there's a vase down there go around it"
    assert normalised_words("there's a vase down there. go around it") == words
