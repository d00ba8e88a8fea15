"""Grounding: from what people call an object to the scene's exact object name.

A phrase matches an object when every word of it is a word of the object: a word of its name (in the
singular), its ``color`` or ``category`` attribute, or a synonym of its head noun ("cup" for "white
mug"). Written-together and apart forms agree ("wineglass" / "wine glass"), and a word that is no
object's word is corrected to the nearest one within a small edit distance (typos: "vaze" -> "vase").
Among several matches, those whose head noun is named win; a tie left is an
:class:`~gelato.errors.AmbiguousObjectError` (unless the phrase is plural, "the bowls", which means
all of them), and no match is an :class:`~gelato.errors.UnknownObjectError`. Nothing is guessed: an
unknown word may be dropped only when it is an adjective that is not a colour ("the big vase").
"""

from __future__ import annotations

import json
import logging
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from rapidfuzz.distance import OSA

from gelato.errors import AmbiguousObjectError, UnknownObjectError
from gelato.language.tokens import words_of
from gelato.language.vocabulary import COLORS, GENERIC_HEADS, NOT_TYPOS, hypernyms, singular, synonyms

__all__ = ["Grounder", "ObjectTerms", "max_typo_distance"]

log = logging.getLogger(__name__)


def max_typo_distance(word: str) -> int:
    """Edits (insert, delete, substitute, swap) tolerated in a word: none up to 3 letters, 1 up to 7,
    2 up to 11, then 3 — few enough that another real word is not taken for a typo ("doctor" is not
    "door")."""
    n = len(word)
    return 0 if n <= 3 else 1 if n <= 7 else 2 if n <= 11 else 3


@dataclass(frozen=True)
class ObjectTerms:
    """The words that can refer to one scene object.

    Attributes:
        name: the exact scene name.
        words: singular name words, attribute words and head-noun synonyms (single words).
        heads: the head noun and its synonyms (single and multi-word forms).
        joined: the singular name written together ("wineglass").
    """

    name: str
    words: frozenset[str]
    heads: frozenset[str]
    joined: str
    name_words: tuple[str, ...]

    @classmethod
    def from_object(cls, name: str, attributes: Mapping[str, Any] | None = None) -> ObjectTerms:
        name_words = tuple(singular(w) for w in words_of(name))
        attributes = attributes or {}
        words = set(name_words)
        heads: set[str] = set()
        if name_words:
            heads |= synonyms(name_words[-1]) | synonyms(" ".join(name_words))
            heads |= hypernyms(name_words)
        for key in ("color", "category", "type", "label"):
            value = attributes.get(key)
            if isinstance(value, str) and value.strip():
                value_words = tuple(singular(w) for w in words_of(value))
                words.update(value_words)
                if key != "color" and value_words:
                    heads |= synonyms(value_words[-1]) | {value_words[-1]}
        for head in heads:
            words.update(head.split())
        return cls(name, frozenset(words), frozenset(heads), "".join(name_words), name_words)


@lru_cache(maxsize=4096)
def _terms(name: str, attributes_json: str) -> ObjectTerms:
    return ObjectTerms.from_object(name, json.loads(attributes_json))


class Grounder:
    """Resolves noun phrases against one scene's objects (see the module docstring for the rules)."""

    def __init__(self, objects: Iterable[tuple[str, Mapping[str, Any] | None]]) -> None:
        self.terms = [
            _terms(name, json.dumps(attrs or {}, sort_keys=True, default=str)) for name, attrs in objects
        ]
        self.names = [t.name for t in self.terms]
        self.vocabulary = frozenset().union(*(t.words for t in self.terms), {t.joined for t in self.terms})
        # exact name word sequences (singular) -> name, for masking full mentions before parsing
        self.name_sequences = {t.name_words: t.name for t in self.terms if t.name_words}

    @classmethod
    def from_scene(cls, scene: Any) -> Grounder:
        """From a :class:`~gelato.scene.Scene` (or any sequence of objects with ``name``/``attributes``,
        or of plain names)."""
        objects = getattr(scene, "objects", scene)
        pairs = []
        for obj in objects:
            if isinstance(obj, str):
                pairs.append((obj, None))
            else:
                pairs.append((obj.name, getattr(obj, "attributes", None)))
        return cls(pairs)

    # -- matching ----------------------------------------------------------------------------------
    def correct(self, word: str) -> str:
        """``word`` itself when it is an object word (or a word of instructions, ``NOT_TYPOS``), else the
        one nearest object word within :func:`max_typo_distance` edits (none when two are equally near)."""
        if word in self.vocabulary or word in GENERIC_HEADS or word in NOT_TYPOS:
            return word
        limit = max_typo_distance(word)
        if limit == 0:
            return word
        best: list[str] = []
        best_d = limit + 1
        for candidate in self.vocabulary:
            if abs(len(candidate) - len(word)) > limit:
                continue
            d = OSA.distance(word, candidate, score_cutoff=limit)
            if d < best_d:
                best, best_d = [candidate], d
            elif d == best_d:
                best.append(candidate)
        if len(best) == 1:
            log.info("grounding: read %r as %r (a typo?)", word, best[0])
            return best[0]
        return word

    def _covering(self, words: Sequence[str]) -> list[ObjectTerms]:
        return [t for t in self.terms if all(w in t.words for w in words)]

    def resolve(self, phrase: Sequence[str] | str, *, plural: bool = False) -> list[str]:
        """Scene names the phrase refers to (one, or several for a plural phrase).

        Args:
            phrase: the noun phrase's words without determiners ("red bowl"), or a string.
            plural: the phrase is plural ("the bowls", "both bowls"): every match is meant.

        Raises:
            UnknownObjectError: nothing in the scene matches (the message lists every object).
            AmbiguousObjectError: a singular phrase matches several objects equally well.
        """
        raw = words_of(phrase) if isinstance(phrase, str) else tuple(phrase)
        shown = " ".join(raw)
        words = [singular(w) for w in raw]
        plural = plural or any(singular(w) != w for w in raw[-1:])
        if not words:
            raise UnknownObjectError(shown, self.names)
        joined = "".join(words)
        for t in self.terms:  # the name itself, however it is spaced or spelt plural
            if joined == t.joined:
                return [t.name]
        words = [self.correct(w) for w in words]
        joined = "".join(words)
        for t in self.terms:
            if joined == t.joined or self.correct(joined) == t.joined:
                return [t.name]
        content = [w for w in words if w not in GENERIC_HEADS]
        if not content:
            raise UnknownObjectError(shown, self.names)
        matches = self._covering(content)
        if not matches:
            # drop modifiers nobody has ("the big vase"); never a colour, never the head noun
            kept = [
                w
                for i, w in enumerate(content)
                if w in self.vocabulary or w in COLORS or i == len(content) - 1
            ]
            if kept != content:
                matches = self._covering(kept)
        if not matches:
            raise UnknownObjectError(shown, self.names)
        if len(matches) == 1:
            return [matches[0].name]
        if plural:
            return [m.name for m in matches]
        head = content[-1]
        ranked = sorted(matches, key=lambda t: self._score(t, content, head), reverse=True)
        top = self._score(ranked[0], content, head)
        best = [t.name for t in ranked if self._score(t, content, head) == top]
        if len(best) == 1:
            return best
        raise AmbiguousObjectError(shown, best)

    @staticmethod
    def _score(t: ObjectTerms, words: Sequence[str], head: str) -> tuple[bool, bool, float]:
        """Prefer the object whose head noun is named, then whose own name (not a synonym) is used,
        then the one whose name the phrase covers most."""
        named = sum(1 for w in t.name_words if w in words) / max(len(t.name_words), 1)
        return head in t.heads, head in t.name_words, named
