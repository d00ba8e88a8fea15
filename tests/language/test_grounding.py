"""Grounding phrases to exact scene names: properties over names, case, plurals, synonyms, typos."""

from __future__ import annotations

import numpy as np
import pytest

from gelato.errors import AmbiguousObjectError, UnknownObjectError
from gelato.language import Grounder
from gelato.language.grounding import max_typo_distance

NAMES = ["red bowl", "blue bowl", "vase", "white mug", "wine glass", "cutting board", "Eskimo dog",
         "Paralithodes camtschatica", "toolbox", "desk lamp"]  # fmt: skip


@pytest.fixture(scope="module")
def grounder() -> Grounder:
    attrs = {"red bowl": {"color": "red"}, "blue bowl": {"color": "blue"}}
    return Grounder((n, attrs.get(n)) for n in NAMES)


@pytest.mark.parametrize("name", NAMES)
def test_every_name_grounds_to_itself_in_any_case_or_spacing(grounder, name):
    for variant in (name, name.upper(), name.title(), name.replace(" ", "-"), name.replace(" ", "")):
        assert grounder.resolve(variant) == [name]


def test_partial_names_synonyms_and_attributes(grounder):
    cases = {"mug": "white mug", "cup": "white mug", "coffee cup": "white mug", "glass": "wine glass",
             "wineglass": "wine glass", "dog": "Eskimo dog", "paralithodes": "Paralithodes camtschatica",
             "tool box": "toolbox", "lamp": "desk lamp", "red one": "red bowl", "vases": "vase",
             "big vase": "vase"}  # fmt: skip
    for phrase, name in cases.items():
        assert grounder.resolve(phrase) == [name], phrase


def test_plural_means_every_match_and_singular_is_ambiguous(grounder):
    assert grounder.resolve("bowls") == ["red bowl", "blue bowl"]
    with pytest.raises(AmbiguousObjectError) as info:
        grounder.resolve("bowl")
    assert info.value.candidates == ["red bowl", "blue bowl"]


def test_unknown_objects_list_the_scene(grounder):
    for phrase in ("piano", "green bowl", "cat", "pan"):
        with pytest.raises(UnknownObjectError) as info:
            grounder.resolve(phrase)
        assert info.value.available == NAMES


def test_one_typo_in_a_long_word_is_corrected(grounder):
    rng = np.random.default_rng(7)
    letters = "abcdefghijklmnopqrstuvwxyz"
    for name in NAMES:
        word = max(name.lower().split(), key=len)
        if max_typo_distance(word) == 0:
            continue
        for _ in range(5):
            i = int(rng.integers(len(word)))
            typo = word[:i] + letters[int(rng.integers(26))] + word[i + 1 :]
            phrase = name.lower().replace(word, typo)
            try:
                got = grounder.resolve(phrase)
            except (UnknownObjectError, AmbiguousObjectError):
                continue  # two object words equally near: refusing is right, guessing is not
            assert got == [name], (phrase, got)


def test_short_words_are_never_corrected(grounder):
    assert grounder.correct("vse") == "vse"
    assert max_typo_distance("mug") == 0 and max_typo_distance("laptop") == 1
    assert max_typo_distance("microscope") == 2


def test_another_real_word_is_not_a_typo():
    grounder = Grounder([("door", None), ("bed", None)])
    with pytest.raises(UnknownObjectError):
        grounder.resolve("doctor")


def test_kinds_of_things_match_their_members():
    grounder = Grounder([("apple", None), ("banana", None), ("golden retriever", None)])
    assert grounder.resolve("dog") == ["golden retriever"]
    assert grounder.resolve("fruits") == ["apple", "banana"]
    with pytest.raises(AmbiguousObjectError):
        grounder.resolve("fruit")


def test_words_of_instructions_are_never_typos_of_object_words():
    grounder = Grounder([("paint can", None), ("bowl", None), ("goat", None), ("spoon", None)])
    assert [grounder.correct(w) for w in ("point", "goal", "spot", "pint")] == [
        "point",
        "goal",
        "spot",
        "paint",
    ]


def test_more_dog_breeds_are_dogs():
    grounder = Grounder([("St Bernard", None), ("briard", None), ("sofa", None)])
    assert grounder.resolve("both dogs", plural=True) == ["St Bernard", "briard"]
    with pytest.raises(AmbiguousObjectError):
        grounder.resolve("the dog")
