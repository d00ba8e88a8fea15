"""Every string of LaTTe's grammar parses exactly (type, direction, target, intensity)."""

from __future__ import annotations

import pytest

from gelato.language import parse_instruction
from gelato.language.latte import latte_commands

# ImageNet-style names, including ones that contain grammar words ("and", "go", "walk", "little")
SCENES = [
    ["Eskimo dog", "black and gold garden spider", "go-kart", "orang"],
    ["Paralithodes camtschatica", "walking stick", "little blue heron", "fly"],
]


@pytest.mark.parametrize("names", SCENES, ids=["scene0", "scene1"])
def test_every_grammar_string_parses_exactly(names):
    wrong = []
    count = 0
    for cmd in latte_commands(names):
        count += 1
        out = parse_instruction(cmd.text, names)
        got = out["constraints"]
        ok = len(got) == 1 and not out["unsupported"]
        if ok:
            ok = all(got[0].get(k) == v for k, v in cmd.expected.items()) and (
                ("target" in cmd.expected) == ("target" in got[0])
            )
        if not ok:
            wrong.append((cmd.text, cmd.expected, out))
    assert count > 2000
    assert wrong == []


def test_grammar_covers_the_documented_quirks():
    texts = {c.text for c in latte_commands(["vase"])}
    assert {"walk very faster ", "stay very closer to the vase", "upper part", "godown", "go down",
            "reduce the speed ", "increase the speed in the proximity of the vase"} <= texts  # fmt: skip
    kinds = {c.kind for c in latte_commands(["vase"])}
    assert kinds == {"dist", "speed", "cartesian"}
