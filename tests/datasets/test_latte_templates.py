"""LaTTe's template grammar: every drawn string parses back into what the command says it means."""

from __future__ import annotations

import re
from collections import Counter

import numpy as np
import pytest

from gelato.datasets.latte_templates import CARTESIAN_WORDS, INTENSITY, draw_command

NAMES = ["Eskimo dog", "orang", "Paralithodes camtschatica", "teapot"]
_INT = "(a bit |a little |much |a lot |very |)"
_OBJ = "(" + "|".join(re.escape(n) for n in NAMES) + ")"
PATTERNS = {
    "dist": re.compile(
        rf"^((stay |pass |walk |drive ){_INT}(closer to the |further away from the )"
        rf"|keep a (smaller|bigger) distance from the ){_OBJ}$"
    ),
    "speed": re.compile(
        rf"^((walk |drive |go ){_INT}(faster |slower )|(reduce|increase) the speed )"
        rf"(((when|while) passing (close to|next to|near|nearby) the "
        rf"|((when|while) passing )?in the (surrounding|proximity) of the ){_OBJ})?$"
    ),
    "cartesian": re.compile(
        r"^((stay on the |go to the |)(left|right|front|back|top|upper part|bottom part|bottom)"
        r"|(go|stay) down)$"
    ),
}


@pytest.fixture(scope="module")
def commands():
    rng = np.random.default_rng(5)
    return [draw_command(rng, NAMES) for _ in range(6000)]


def test_every_string_follows_the_grammar(commands):
    for c in commands:
        assert PATTERNS[c.change_type].match(c.text), c.text


def test_meaning_agrees_with_the_words(commands):
    for c in commands:
        if c.target is not None:
            assert c.text.endswith(NAMES[c.target])
        if c.change_type == "dist":
            assert c.sign == (-1.0 if ("closer" in c.text or "smaller" in c.text) else 1.0)
        elif c.change_type == "speed":
            assert c.sign == (-1.0 if ("slower" in c.text or "reduce" in c.text) else 1.0)
            assert (c.target is None) == c.text.endswith(" ")  # the trailing-space quirk
        else:
            word = re.sub(r"^(stay on the |go to the |go |stay )", "", c.text)
            assert (c.direction, c.push) == CARTESIAN_WORDS[word]
            assert c.weight == 1.0
        expected_w = INTENSITY[c.intensity_word + " "] if c.intensity_word else 1.0
        assert c.weight == expected_w


def test_types_uniform_and_strings_uniform_within_a_type(commands):
    types = Counter(c.change_type for c in commands)
    for count in types.values():
        assert abs(count - 2000) < 4 * np.sqrt(2000 * 2 / 3 * 1 / 3) + 1
    dist = [c for c in commands if c.change_type == "dist"]
    keep = sum(c.text.startswith("keep") for c in dist) / len(dist)
    assert abs(keep - 2 / 50) < 0.02  # 2·M of 50·M strings
    speed = [c for c in commands if c.change_type == "speed"]
    glob = sum(c.target is None for c in speed) / len(speed)
    assert abs(glob - 1 / (14 * len(NAMES) + 1)) < 0.012
    cart = Counter(c.text for c in commands if c.change_type == "cartesian")
    assert len(cart) == 26  # all strings occur


def test_quirks_occur(commands):
    texts = {c.text for c in commands}
    assert any("very closer" in t for t in texts)
    assert any(t.startswith(("walk very faster", "go very faster", "drive very faster")) for t in texts)
