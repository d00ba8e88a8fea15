"""The seventh set's families: chat fillers and spellings, the robot by its abbreviations, a hedging
"like" before an amount (gelato.language.normalise_chat) and a value said alone filling the constraint
before it (gelato.language.discourse_context). Paraphrases written for the purpose, and near misses that
must stay as they were."""

from __future__ import annotations

from typing import Any

import pytest

from gelato.language import parse_instruction

from .edit_records import normalised_words
from .edit_records import records as _records


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("hmm basically slow down near it lol", "slow down near it"),
        ("soooo can u go faster thx", "so can you go faster"),
        ("stop when ur right above it haha", "stop when you are right above it"),
        ("keep ur path low", "keep your path low"),
        ("smooth em out kinda", "smooth out them"),
        ("im gonna need it slower", "im going to need it slower"),
        ("move the EE 3 cm up", "move the gripper 3 cm up"),
        ("keep eef above 1 m", "keep the gripper above 1 m"),
        ("stay under like 90 cm", "stay under 90 cm"),
        ("go like twice as fast", "go twice as fast"),
        ("stop like a foot away", "stop a foot away"),
        ("wiggle like a snake", "wiggle like a snake"),  # near miss: a "like" of manner stays
        ("so slow down", "so slow down"),  # near miss: a plain "so" stays
    ],
)
def test_chat_words(text: str, words: str) -> None:
    assert normalised_words(text) == words


def test_chat_words_keep_object_names() -> None:
    assert normalised_words("go around the ee tray", objects=("ee", "tray")) == "go around the ee tray"


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("pls dont go below like 80 cm lol", [{"type": "bound", "direction": "down", "limit": 0.8}]),
        ("umm could the EE avoid flying over the vase", [{"type": "not_over", "target": "vase"}]),
        (
            "basically stop once ur close to the toaster",
            [{"type": "stop", "target": "toaster", "within": None}],
        ),
    ],
)
def test_chat_requests(edit_kitchen: Any, text: str, expected: list[dict[str, Any]]) -> None:
    out = parse_instruction(text, edit_kitchen)
    assert out["unsupported"] == []
    records = _records(out)
    for want, got in zip(expected, records, strict=True):
        assert {k: got.get(k) for k in want} == want


@pytest.mark.parametrize(
    ("text", "kinds", "field", "value"),
    [
        ("Weave in a zigzag. About 3 cm to each side.", ["zigzag"], "amplitude", 0.03),
        ("add a sine wave please; 1 cm each way", ["sine"], "amplitude", 0.01),
        ("Accelerate, cruise, decelerate. Peak speed 15 cm/s.", ["trapezoidal"], "speed", 0.15),
    ],
)
def test_value_said_alone_fills(
    edit_kitchen: Any, text: str, kinds: list[str], field: str, value: float
) -> None:
    records = _records(parse_instruction(text, edit_kitchen))
    assert [r["kind"] for r in records] == kinds
    assert records[0][field] == pytest.approx(value)


def test_value_with_its_own_kind_stays_two(edit_kitchen: Any) -> None:
    # near miss: the second clause names its own kind, so it is a second pattern
    records = _records(parse_instruction("zigzag, and then a sine wave of 2 cm", edit_kitchen))
    assert [r["kind"] for r in records] == ["zigzag", "sine"]
