"""Participle and subordinate clauses are constraints, never dropped (issue #19).

OVITA's "Go to the front decelerating to 0 speed" lost its deceleration without a word. A participle
("... decelerating to a stop", "... accelerating all the way") or a "while ..." clause states a
change of its own: the parser gives the constraint it means, or an ``unsupported`` entry with a
reason, never a silent change.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from gelato.cli.main import main
from gelato.errors import GelatoError
from gelato.language import parse_instruction
from gelato.language.clauses import tag
from gelato.language.grounding import Grounder
from gelato.language.tokens import split_clauses, tokenize
from tests.language.conftest import DATA, KITCHEN

DECELERATE_STOP = ("profile", "decelerate", None, True)


def _key(c: dict[str, Any]) -> tuple[Any, ...]:
    """(type, direction or profile kind, target, stop) of one constraint."""
    return (c["type"], c.get("kind") or c.get("direction"), c.get("target"), c.get("stop", False) or None)


def _keys(result: dict[str, Any]) -> list[tuple[Any, ...]]:
    return [_key(c) for c in result["constraints"]]


# -- the OVITA instruction --------------------------------------------------------------------
def test_ovita_front_decelerating_to_zero_speed(kitchen):
    result = parse_instruction("Go to the front decelerating to 0 speed", kitchen)
    assert _keys(result) == [("cartesian", "front", None, None), DECELERATE_STOP]
    assert result["unsupported"] == []
    front, profile = result["constraints"]
    assert front["text"] == "Go to the front"
    assert profile["text"] == "decelerating to 0 speed"
    assert "speed" not in profile  # 0 is the stop, not a constant speed of 0


def test_gelato_parse_keeps_the_deceleration(capsys, tmp_path: Path):
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps(KITCHEN))
    with pytest.raises(SystemExit) as info:
        main(["parse", str(scene), "Go to the front decelerating to 0 speed", "--explain"])
    out, err = capsys.readouterr()
    assert int(info.value.code or 0) == 0
    assert _keys(json.loads(out)) == [("cartesian", "front", None, None), DECELERATE_STOP]
    assert "front" in err and "stop" in err


# -- paraphrases --------------------------------------------------------------------------------
FRONT = ("cartesian", "front", None, None)
LEFT = ("cartesian", "left", None, None)
RIGHT = ("cartesian", "right", None, None)
ACCELERATE = ("profile", "accelerate", None, None)
CLOSER_VASE = ("distance", "closer", "vase", None)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("go to the front, decelerating to a stop", [FRONT, DECELERATE_STOP]),
        ("move forward decelerating to zero speed", [FRONT, DECELERATE_STOP]),
        ("head to the front while decelerating to 0 m/s", [FRONT, DECELERATE_STOP]),
        ("go forward slowing down to a stop", [FRONT, DECELERATE_STOP]),
        ("go to the front and decelerate to 0 speed", [FRONT, DECELERATE_STOP]),
        ("go to the front slowly decelerating to a standstill", [FRONT, DECELERATE_STOP]),
        ("go left decelerating to a stop", [LEFT, DECELERATE_STOP]),
        ("go higher coming to a complete stop", [("cartesian", "up", None, None), DECELERATE_STOP]),
        ("go right accelerating all the way", [RIGHT, ACCELERATE]),
        ("go left, gradually accelerating", [LEFT, ACCELERATE]),
        ("go left gaining speed", [LEFT, ACCELERATE]),
        ("go left starting slowly", [LEFT, ("profile", "start_slow", None, None)]),
        ("go left while slowing down", [LEFT, ("speed", "slower", None, None)]),
        ("go left at a constant speed", [LEFT, ("profile", "constant", None, None)]),
        ("go to the front at 0.2 m/s", [FRONT, ("profile", "constant", None, None)]),
        ("go left slowing down near the vase", [LEFT, ("speed", "slower", "vase", None)]),
        ("approach the mug avoiding the vase", [("distance", "closer", "white mug", None),
                                                ("distance", "farther", "vase", None)]),
        ("walk closer to the vase keeping a greater distance from the mug",
         [CLOSER_VASE, ("distance", "farther", "white mug", None)]),
        ("stay away from the vase keeping a greater distance from the mug",
         [("distance", "farther", "vase", None), ("distance", "farther", "white mug", None)]),
        # a participle of moving past an object says where the change applies, like "when ..."
        ("slow down approaching the vase", [("speed", "slower", "vase", None)]),
        ("go faster leaving the vase", [("speed", "faster", "vase", None)]),
        ("go left decelerating near the vase", [LEFT, ("speed", "slower", "vase", None)]),
    ],
)  # fmt: skip
def test_participle_paraphrases(kitchen, text, expected):
    result = parse_instruction(text, kitchen)
    assert _keys(result) == expected
    assert result["unsupported"] == []


def test_a_halt_near_an_object_is_a_stop_and_the_rest_kept(kitchen):
    # issue #21: stopping early near an object is the "stop" record (it was unsupported before)
    result = parse_instruction("go up slowing to a halt near the mug", kitchen)
    assert _keys(result) == [("cartesian", "up", None, None), ("stop", None, "white mug", None)]
    assert result["unsupported"] == []


# -- nonsense ---------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "kept", "reported"),
    [
        ("go left frobnicating the zibble", [LEFT], "frobnicating the zibble"),
        ("Go to the front blorping wildly", [FRONT], "blorping wildly"),
        ("go left frobnicating", [LEFT], "frobnicating"),
        # "slowly" is the unknown verb's adverb: no slow-down of its own
        ("go left slowly frobnicating", [LEFT], "slowly frobnicating"),
        ("approach the vase standing on the table", [CLOSER_VASE], "standing on the table"),
        ("move left spinning", [LEFT], "spinning"),
    ],
)  # fmt: skip
def test_a_participle_nobody_understands_is_unsupported(kitchen, text, kept, reported):
    result = parse_instruction(text, kitchen)
    assert _keys(result) == kept
    assert [u["text"] for u in result["unsupported"]] == [reported]
    assert result["unsupported"][0]["reason"]


# -- properties -------------------------------------------------------------------------------
MAINS = ["go to the front", "move left", "approach the vase", "go up", "stay above the table"]
PARTICIPLES = [
    "decelerating to 0 speed",
    "decelerating to a stop",
    "accelerating all the way",
    "slowing to a halt near the mug",
    "gaining speed",
    "avoiding the red bowl",
    "keeping a greater distance from the blue bowl",
    "frobnicating the zibble",
    "spinning",
    "coming to rest",
]


def _entries(result: dict[str, Any]) -> list[tuple[str, Any]]:
    return [("c", _key(c)) for c in result["constraints"]] + [("u", None) for _ in result["unsupported"]]


@pytest.mark.parametrize("main", MAINS)
@pytest.mark.parametrize("participle", PARTICIPLES)
def test_a_participle_clause_is_a_clause_of_its_own(kitchen, main, participle):
    """Each part gives what it gives alone: nothing of either is dropped or merged into the other."""
    text = f"{main} {participle}"
    result = parse_instruction(text, kitchen)
    split = len(main)
    pieces = [*result["constraints"], *result["unsupported"]]
    spans = [(text.find(p["text"]), text.find(p["text"]) + len(p["text"])) for p in pieces]
    assert all(start >= 0 for start, _ in spans)
    assert not [p["text"] for p, (s, e) in zip(pieces, spans, strict=True) if s < split < e]  # no straddling
    head = [kind for kind, (s, _) in zip(_entries(result), spans, strict=True) if s < split]
    tail = [kind for kind, (s, _) in zip(_entries(result), spans, strict=True) if s > split]
    assert head == _entries(parse_instruction(main, kitchen))
    alone = parse_instruction(participle, kitchen)
    if alone["unsupported"] and not alone["constraints"]:
        assert tail and all(kind == "u" for kind, _ in tail)
    else:
        assert tail == _entries(alone)


def _instructions() -> list[str]:
    cases = json.loads((DATA / "paraphrases.json").read_text(encoding="utf-8"))["cases"]
    texts = [c["text"] for c in cases if c["scene"] == "kitchen" and "error" not in c]
    texts += [f"{m} {p}" for m in MAINS for p in PARTICIPLES]
    texts += [
        "Go to the front decelerating to 0 speed",
        "go left, then slow down near the vase decelerating to a stop",
        "move the goal 10 cm to the left keeping the speed constant",
        "At the end, go up 10 cm",
        "near the end, slow down",
        "move the start and the goal 10 cm higher",
        "slow down near the mug, then do a spiral",
        "go left quit decelerating",
    ]
    return texts


#: categories of tagged words that carry content (a clause with none is only modifiers or fillers)
_CONTENT = frozenset(["action", "object", "amount", "unsupported", "profile", "halt", "end", "word"])


def test_every_clause_with_content_is_accounted_for(kitchen):
    """Every clause the parser reads (split at punctuation, connectives and participles) that holds a
    content word overlaps a constraint's or an unsupported entry's text."""
    from gelato.language.clauses import split_participles

    grounder = Grounder.from_scene(kitchen)
    missed = []
    for text in _instructions():
        try:
            result = parse_instruction(text, kitchen)
        except GelatoError:  # unknown or ambiguous objects are reported by raising: accounted for
            continue
        spans = []
        for piece in [*result["constraints"], *result["unsupported"]]:
            start = text.find(piece["text"])
            assert start >= 0, (text, piece["text"])
            spans.append((start, start + len(piece["text"])))
        for segment in split_clauses(tokenize(text)):
            for part in split_participles(segment, grounder):
                words = [t.text for t in part.tokens if t.kind != "punct" or t.text == "%"]
                if not any(item.category in _CONTENT for item in tag(words, grounder)):
                    continue
                if not any(s < part.end and part.start < e for s, e in spans):
                    missed.append((text, text[part.start : part.end]))
    assert missed == []
