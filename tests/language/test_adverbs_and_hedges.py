"""Adverbs where an object could stand, hedged fractions, and the action "avoid" negates."""

from __future__ import annotations

import pytest

import gelato
from gelato.scene import scene_from_dict

SCENE = scene_from_dict(
    {
        "objects": [
            {"name": "sofa", "shape": "cuboid", "position": [0.5, 0.0, 0.4], "size": [0.8, 0.4, 0.4]},
            {"name": "sock", "shape": "sphere", "position": [0.0, 0.3, 0.1], "radius": 0.05},
        ]
    }
)


def records(text: str) -> list[tuple]:
    out = gelato.parse_instruction(text, SCENE)
    assert not out["unsupported"], out["unsupported"]
    return [(c["type"], c.get("direction"), c.get("target"), c.get("factor")) for c in out["constraints"]]


@pytest.mark.parametrize(
    ("text", "factor"),
    [
        ("speed up by about a third", 4 / 3),
        ("go faster by roughly a quarter", 1.25),
        ("slow down by nearly a fifth", 0.8),
        ("slow down by a third", 2 / 3),
    ],
)
def test_a_hedged_fraction_is_the_fraction(text: str, factor: float) -> None:
    ((kind, _, _, got),) = records(text)
    assert kind == "speed" and got == pytest.approx(factor, abs=1e-5)


def test_a_length_fraction_stays_a_length() -> None:
    out = gelato.parse_instruction("move up by about a quarter of a metre", SCENE)
    assert [(c["type"], c.get("amount")) for c in out["constraints"]] == [("cartesian", 0.25)]


@pytest.mark.parametrize("adverb", ["roughly", "slightly", "gently", "carefully"])
def test_an_adverb_is_no_object(adverb: str) -> None:
    got = records(f"slow down {adverb} near the sofa")
    assert [(k, d, t) for k, d, t, _ in got] == [("speed", "slower", "sofa")]


def test_what_avoid_negates_is_between_it_and_its_object() -> None:
    """ "avoid the sofa carefully" is farther from it, slowly; never "not carefully" (faster)."""
    assert [r[:3] for r in records("avoid the sofa carefully")] == [
        ("distance", "farther", "sofa"),
        ("speed", "slower", "sofa"),
    ]
    assert [r[:3] for r in records("avoid coming close to the sofa")] == [("distance", "farther", "sofa")]
    assert [r[:3] for r in records("approach the sofa avoiding the sock")] == [
        ("distance", "closer", "sofa"),
        ("distance", "farther", "sock"),
    ]
