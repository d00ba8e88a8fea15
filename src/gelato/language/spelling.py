"""Misspelt words of the parser's own vocabulary, corrected before anything else reads them.

"Smoth out the corenrs", "a trapezodial velocty profile", "go 40% slowr untill you've pased the X":
a word no table knows is read as the one word of the parser's *own* vocabulary (the words of its phrase
tables, units and function words, :func:`parser_words`) that is a small edit away (Damerau–Levenshtein,
optimal string alignment: 1 edit for words of 4 to 7 letters, 2 for longer ones; words of 3 letters or
fewer are never corrected). Only a unique best candidate is taken; among candidates equally near, one
that keeps the word's last letter, then its length, is nearer ("fastr" is "faster", not "fast"; "kepp"
"keep", not "kept").

A word is never changed when it is known: a word of the tables, a common English word
(:data:`ENGLISH_WORDS`: "ever" is not "over", "hole" not "hold"), a number or unit, or a word of a scene
object's name — nor when it is (or may be) a misspelt object word (the grounder's own correction,
:meth:`~gelato.language.grounding.Grounder.correct`, reads "vaze" as the vase). Corrected tokens keep
their offsets, so a constraint's ``text`` is still what the user wrote.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from dataclasses import replace
from functools import lru_cache
from typing import Any

from rapidfuzz.distance import OSA

from gelato.language import action_words, amounts, edit_words, function_words, lexicon, path_words
from gelato.language.spelling_words import ENGLISH_WORDS
from gelato.language.tokens import Token

__all__ = ["correct_spelling", "parser_words", "spelling_of"]

log = logging.getLogger(__name__)

_ObjectWords = Callable[[Sequence[str]], set[int]]
_MODULES = (lexicon, function_words, action_words, edit_words, path_words, amounts)


def _strings(value: Any) -> list[str]:
    """The strings of a module constant (a string, or the keys/items of a collection of them)."""
    if isinstance(value, str):
        return [value]
    if isinstance(value, dict):
        return [k for k in value if isinstance(k, str)]
    if isinstance(value, (frozenset, set, tuple, list)):
        return [v for v in value if isinstance(v, str)]
    return []


@lru_cache(maxsize=1)
def parser_words() -> frozenset[str]:
    """Every single word the parser's tables know: the phrase table's words and those of the constants
    (tables of words) of its word modules."""
    words = {w for phrase in lexicon.phrase_table() for w in phrase}
    for module in _MODULES:
        for name, value in vars(module).items():
            if name.isupper() or name.lstrip("_").isupper():
                words.update(w for s in _strings(value) for w in s.split())
    return frozenset(w for w in words if w.isalpha())


@lru_cache(maxsize=1)
def _candidates() -> dict[str, tuple[str, ...]]:
    """The vocabulary's words of 4 letters or more, by first letter (a typo keeps its first letter)."""
    by_letter: dict[str, list[str]] = {}
    for w in sorted(parser_words()):
        if len(w) >= 4:
            by_letter.setdefault(w[0], []).append(w)
    return {k: tuple(v) for k, v in by_letter.items()}


#: endings of inflected and derived forms: a word whose stem is known is known ("joints", "drivers")
_ENDINGS = ("s", "es", "ed", "d", "ing", "er", "ers", "est", "ly", "y")


def _known(word: str) -> bool:
    words = parser_words()
    if word in words or word in ENGLISH_WORDS:
        return True
    for ending in _ENDINGS:
        stem = word[: -len(ending)]
        if word.endswith(ending) and len(stem) >= 3:
            if stem in words or stem in ENGLISH_WORDS or stem + "e" in words or stem + "e" in ENGLISH_WORDS:
                return True
            if len(stem) > 3 and stem[-1] == stem[-2] and stem[:-1] in words | ENGLISH_WORDS:
                return True  # "stopped", "planning"
    return False


def _substitution(word: str, candidate: str) -> bool:
    return len(word) == len(candidate) and sorted(word) != sorted(candidate)


def _limit(word: str) -> int:
    n = len(word)
    return 0 if n <= 3 else 1 if n <= 7 else 2


def _rank(word: str, candidate: str, distance: int) -> tuple[int, int, int]:
    return (distance, candidate[-1] != word[-1], len(candidate) != len(word))


@lru_cache(maxsize=8192)
def spelling_of(word: str) -> str | None:
    """The word of the parser's vocabulary ``word`` is a misspelling of, or None (known, or no unique
    nearest word)."""
    limit = _limit(word)
    if limit == 0 or not word.isalpha() or _known(word):
        return None
    best: list[tuple[tuple[int, int, int], str]] = []
    for candidate in _candidates().get(word[0], ()):
        if abs(len(candidate) - len(word)) > limit:
            continue
        d = OSA.distance(word, candidate, score_cutoff=limit)
        if d <= limit and len(word) == 4 and _substitution(word, candidate):
            return None  # "feel" / "feet", "neer" / "near": a short word one letter off may be meant
        if d <= limit:
            best.append((_rank(word, candidate, d), candidate))
    if not best:
        return None
    best.sort()
    if len(best) > 1 and best[0][0] == best[1][0]:
        return None  # two words equally near: no guess
    return best[0][1]


def correct_spelling(
    tokens: Sequence[Token], object_words: _ObjectWords, grounder: Any = None
) -> list[Token]:
    """The tokens with each misspelt word of the vocabulary corrected (see the module docstring).

    Args:
        tokens: an instruction's tokens.
        object_words: indices of the words that belong to scene object names (never corrected).
        grounder: the scene's :class:`~gelato.language.grounding.Grounder`; a word it reads as an object
            word stays as it is.
    """
    words = [t.text for t in tokens]
    fixes = {k: spelling_of(w) for k, w in enumerate(words) if tokens[k].kind == "word"}
    found = {k: f for k, f in fixes.items() if f is not None}
    if not found:
        return list(tokens)
    taken = object_words(words)
    out = list(tokens)
    for k, fix in found.items():
        if k in taken or (grounder is not None and grounder.correct(words[k]) != words[k]):
            continue
        log.info("spelling: read %r as %r", words[k], fix)
        out[k] = replace(tokens[k], text=fix)
    return out
