"""Open-ended instructions (issue #11): never a crash, and the target score of the development set.

The sets (``data/open_ended.json``, ``data/open_ended_heldout.json``) were written before the code that
reads them; ``benchmarks/open_ended.py`` scores them and prints the misses.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import gelato
from gelato.errors import GelatoError
from tests.benchmark_modules import load_benchmark

DATA = Path(__file__).parent / "data"
SCENES = DATA / "open_ended_scenes"
SETS = ("open_ended.json", "open_ended_heldout.json")
TYPES = set(gelato.constraints.CONSTRAINT_TYPES)  # issue #21 turned some unsupported items into its records
#: the whole-path words and units of issue #11, mixed in whether or not the lexicon has them yet.
NEW_WORDS = (
    "start", "goal", "end", "beginning", "finish", "begin", "starting position", "end point", "constant",
    "steady", "uniform", "accelerate", "decelerate", "to a stop", "towards the end", "at the end", "m/s",
    "cm/s", "mm/s", "per second", "seconds", "a few seconds", "vicinity", "close vicinity", "hover",
    "dwell", "after reaching the goal", "before the start", "onto", "waypoints", "reflect", "rotate",
    ",", ".", ";", "and", "the", "by", "of", "not", "don't",
)  # fmt: skip


def _benchmark() -> Any:
    return load_benchmark("open_ended")


def _items(name: str) -> list[dict[str, Any]]:
    return json.loads((DATA / name).read_text(encoding="utf-8"))["items"]


@pytest.fixture(scope="module")
def scenes() -> dict[str, Any]:
    return {p.name: gelato.load_scene(p) for p in sorted(SCENES.glob("*.json"))}


def _outcome(text: str, scene: Any) -> str:
    """Parse; the result must be constraints and unsupported parts, or a GelatoError. Anything else fails."""
    try:
        out = gelato.parse_instruction(text, scene)
    except GelatoError as exc:
        return type(exc).__name__
    assert set(out) == {"constraints", "unsupported"}, out
    for c in out["constraints"]:
        assert isinstance(c.get("type"), str) and c["type"], c
        if c.get("target") is not None:
            assert c["target"] in scene.names, c
    for u in out["unsupported"]:
        assert isinstance(u.get("text"), str) and u.get("reason"), u
    return "parsed"


# -- the sets themselves -------------------------------------------------------------------------


@pytest.mark.parametrize(("name", "size"), [("open_ended.json", 150), ("open_ended_heldout.json", 60)])
def test_sets_are_well_formed(name, size, scenes):
    items = _items(name)
    assert len(items) >= size
    assert len({i["instruction"] for i in items}) == len(items)
    tags = set()
    for item in items:
        assert item["scene"] in scenes, item
        expect = item["expect"]
        tags.update(item["tags"])
        if "error" in expect:
            assert hasattr(gelato.errors, expect["error"]), item
            continue
        for option in expect.get("alternatives") or [expect["constraints"]]:
            for c in option:
                assert c["type"] in TYPES, item
                assert c.get("target") is None or c["target"] in scenes[item["scene"]].names, item
    assert {"endpoint", "profile", "units", "synonym", "noun", "negation", "coord", "unsupported"} <= tags


def test_the_sets_do_not_share_instructions():
    main, held = ({i["instruction"].lower() for i in _items(n)} for n in SETS)
    assert not main & held


# -- (a) every instruction of both sets: constraints, unsupported, or a GelatoError ---------------


@pytest.mark.parametrize("name", SETS)
def test_every_instruction_ends_in_a_result_or_a_gelato_error(name, scenes):
    for item in _items(name):
        _outcome(item["instruction"], scenes[item["scene"]])


# -- (b) fuzz: random mixes of the lexicon's words, numbers and units ---------------------------


def _word_pool(scenes: dict[str, Any]) -> list[str]:
    from gelato.language import lexicon, vocabulary
    from gelato.language.amounts import LENGTH_UNITS_M, NUMBER_WORDS

    words = {" ".join(p) for p in lexicon.phrase_table()}
    for group in vocabulary.SYNONYM_GROUPS:
        words |= set(group)
    for kind, members in vocabulary.HYPERNYMS.items():
        words |= {kind, *members}
    words |= set(vocabulary.COLORS) | set(vocabulary.GENERIC_HEADS)
    words |= set(LENGTH_UNITS_M) | set(NUMBER_WORDS)
    words |= set(NEW_WORDS)
    for scene in scenes.values():
        words |= set(scene.names)
    return sorted(words)


def test_fuzz_random_mixes_of_lexicon_words(scenes):
    rng = np.random.default_rng(11)
    pool = _word_pool(scenes)
    numbers = ["0", "0.2", "10", "15", "-3", "1e3", "0.0", "1,5", "2.5", "100", "½"]
    units = ["cm", "m", "mm", "m/s", "cm/s", "mm/s", "%", "s", "seconds", "inches", "degrees"]
    scene_list = [scenes[k] for k in sorted(scenes)]
    outcomes: dict[str, int] = {}
    for _ in range(2000):
        n = int(rng.integers(1, 16))
        parts: list[str] = []
        for _ in range(n):
            r = rng.random()
            if r < 0.15:
                parts.append(str(rng.choice(numbers)))
            elif r < 0.25:
                parts.append(f"{rng.choice(numbers)} {rng.choice(units)}")
            else:
                parts.append(str(rng.choice(pool)))
        text = " ".join(parts)
        scene = scene_list[int(rng.integers(len(scene_list)))]
        try:
            kind = _outcome(text, scene)
        except AssertionError:
            raise
        except Exception as exc:  # report the string that broke the parser
            raise AssertionError(f"{type(exc).__name__}: {exc} on {text!r}") from exc
        outcomes[kind] = outcomes.get(kind, 0) + 1
    assert sum(outcomes.values()) == 2000
    assert outcomes.get("parsed", 0) > 0  # the mixes are not all rejected up front


# -- (c) the target of issue #11 ------------------------------------------------------------------


def test_development_set_reaches_ninety_percent():
    # the target (40.9 % at 0506d1f, before the work; the held-out set is scored by hand, once)
    report = _benchmark().score_set(DATA / "open_ended.json")
    assert not report.crashes
    assert not report.silent, [o.item["instruction"] for o in report.silent]
    assert not report.wrong_complete, [o.item["instruction"] for o in report.wrong_complete]
    assert report.exact_rate >= 0.9, [(o.item["instruction"], o.reason) for o in report.failures[:15]]
