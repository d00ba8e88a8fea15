"""Tagging one clause's words: object names, amounts and lexicon phrases, each as an :class:`Item`.

Tagging goes left to right: a full object name first (so "black and gold garden spider" stays one
object), then an amount ("10 cm"), then the longest phrase of the lexicon ("slow down" before
"down"); any other word stays a plain word. :mod:`gelato.language.clauses` reads the tags this
module produces.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

from gelato.language.amounts import Amount, find_amounts
from gelato.language.grounding import Grounder
from gelato.language.lexicon import Action, Entry, phrase_table
from gelato.language.vocabulary import singular

__all__ = ["Item", "axis_spans", "find_names", "range_spans", "tag"]

_MAX_PHRASE = 6
_DETS = frozenset(["the", "a", "an", "this", "that", "these", "those", "both", "each", "every", "its"])


@lru_cache(maxsize=1)
def _table() -> dict[tuple[str, ...], Entry]:
    return phrase_table()


@dataclass(frozen=True)
class Item:
    """A tagged run of words ``[start, end)`` of a clause."""

    category: str  #: a lexicon category, or ``object``, ``amount``, ``word``
    start: int
    end: int
    text: str
    value: object = None


def find_names(words: Sequence[str], grounder: Grounder) -> list[tuple[int, int, str]]:
    """Full object names in ``words`` (singular or plural), longest first: ``(start, end, name)``."""
    singular_words = [singular(w) for w in words]
    lengths = sorted({len(seq) for seq in grounder.name_sequences} | {1, 2, 3}, reverse=True)
    joined = {"".join(seq): name for seq, name in grounder.name_sequences.items()}
    table = _table()
    found = []
    i = 0
    while i < len(words):
        for length in lengths:
            seq = tuple(singular_words[i : i + length])
            if len(seq) != length:
                continue
            name = grounder.name_sequences.get(seq) or (joined.get("".join(seq)) if length <= 3 else None)
            if name is not None and length == 1 and seq in table and (i == 0 or words[i - 1] not in _DETS):
                name = None  # a name that is also a grammar word ("fly", "top") needs "the" before it
            if name is not None:  # the name as written, or written together / apart ("stop watch")
                found.append((i, i + length, name))
                i += length
                break
        else:
            i += 1
    return found


#: nouns that measure the amount before them ("15 cm of clearance", "5 cm to spare"), never objects
_MEASURE_NOUNS = frozenset(
    ["clearance", "room", "space", "margin", "gap", "headroom", "distance", "leeway", "buffer", "spare",
     "radius", "safety margin"]
)  # fmt: skip


def _measure_tail(words: Sequence[str], i: int) -> int:
    """End of a measure phrase after an amount ending at ``i`` ("of clearance", "to spare"), or ``i``."""
    if i + 1 < len(words) and words[i] in ("of", "to") and words[i + 1] in _MEASURE_NOUNS:
        return i + 2
    if i < len(words) and words[i] in _MEASURE_NOUNS:
        return i + 1
    return i


def _object_noun(words: Sequence[str], i: int, j: int, grounder: Grounder) -> bool:
    """Is ``words[i:j]``, after a determiner, a word of a scene object ("the goal" of a "soccer goal")?"""
    return i > 0 and words[i - 1] in _DETS and all(singular(w) in grounder.vocabulary for w in words[i:j])


def _direction_noun(words: Sequence[str], i: int, entry: Entry) -> bool:
    """Is ``words[i]`` "right" after "the", where a longer phrase would read it as an intensifier?"""
    if words[i] != "right" or i == 0 or words[i - 1] != "the":
        return False
    return not (isinstance(entry.value, Action) and entry.value.type == "cartesian")


def tag(words: Sequence[str], grounder: Grounder) -> list[Item]:
    """Tag a clause's words (see the module docstring for the order)."""
    names = {start: (end, name) for start, end, name in find_names(words, grounder)}
    amounts = {a.start: a for a in find_amounts(words)}
    table = _table()
    items: list[Item] = []
    i = 0
    n = len(words)
    while i < n:
        if i in names:
            end, name = names[i]
            items.append(Item("object", i, end, " ".join(words[i:end]), name))
            i = end
            continue
        between = _range_at(words, i, amounts)
        if between is not None:  # "between 1.0 and 1.3 m", "between -0.3 and 0.3"
            end, low, high = between
            items.append(Item("range", i, end, " ".join(words[i:end]), (low, high)))
            i = end
            continue
        if i in amounts:
            a = amounts[i]
            end = _measure_tail(words, a.end)
            items.append(Item("amount", i, end, " ".join(words[i:end]), a))
            i = end
            continue
        limit = min(n, i + _MAX_PHRASE)
        for j in range(i + 1, limit + 1):  # a phrase never runs into a name or an amount
            if j - 1 > i and (j - 1 in names or j - 1 in amounts):
                limit = j - 1
                break
        for j in range(limit, i, -1):
            entry = table.get(tuple(words[i:j]))
            if entry is not None and j - i > 1 and _direction_noun(words, i, entry):
                continue  # "to the right next to the cup": "right" is the direction, not "right next to"
            if entry is not None and entry.category == "end" and _object_noun(words, i, j, grounder):
                entry = None  # "closer to the goal" in a scene with a "soccer goal"
            if entry is not None:
                items.append(Item(entry.category, i, j, " ".join(words[i:j]), entry.value))
                i = j
                break
        else:
            items.append(Item("word", i, i + 1, words[i]))
            i += 1
    followed = [k + 1 < len(items) and items[k + 1].category == "amount" for k in range(len(items))]
    items = [_as_bound(item, before_amount) for item, before_amount in zip(items, followed, strict=True)]
    return [_speed_verb(items, k) for k in range(len(items))]


#: verbs of going up or down that, before "to" and a speed, change the speed ("drop to 0.1 m/s", "fall to
#: half the speed", "rise to 0.3 m/s"): no move
_SPEED_VERBS = frozenset(["drop", "drops", "fall", "falls", "sink", "sinks", "rise", "rises", "climb",
                          "climbs", "drop down", "come down", "go down", "go up",
                          # the particle of a verb whose object is the speed ("take it *down* to half speed")
                          "down", "up"])  # fmt: skip


def _speed_verb(items: Sequence[Item], k: int) -> Item:
    item = items[k]
    if item.category != "action" or item.text not in _SPEED_VERBS or k + 2 >= len(items):
        return item
    if items[k + 1].text != "to":
        return item
    target = items[k + 2]
    speed = (
        target.category == "amount" and isinstance(target.value, Amount) and target.value.kind == "speed"
    ) or (
        target.category == "action"
        and isinstance(target.value, Action)
        and target.value.type == "speed"
        and target.value.factor is not None
    )
    if not speed:
        return item
    direction = "faster" if item.text in ("rise", "rises", "climb", "climbs", "go up", "up") else "slower"
    return Item("action", item.start, item.end, item.text, Action("speed", direction))


def range_spans(words: Sequence[str]) -> list[tuple[int, int]]:
    """Word ranges ``(first, last)`` of "between A and B" with two amounts (never split at its "and")."""
    amounts = {a.start: a for a in find_amounts(words)}
    spans = []
    for i in range(len(words)):
        found = _range_at(words, i, amounts)
        if found is not None:
            spans.append((i, found[0] - 1))
    return spans


_AXIS_LETTERS = frozenset(["x", "y", "z"])


def axis_spans(words: Sequence[str]) -> list[tuple[int, int]]:
    """Word ranges ``(first, last)`` of axes named together ("x and y", "x, y and z"): one clause, so a
    sign or a number after them holds for each ("keep x and y positive")."""
    spans = []
    i = 0
    while i < len(words):
        j = i
        while (
            j + 2 < len(words)
            and words[j] in _AXIS_LETTERS
            and words[j + 1] in ("and", ",")
            and words[j + 2] in _AXIS_LETTERS
        ):
            j += 2
        if j > i:
            spans.append((i, j))
        i = j + 1
    return spans


#: words before the first number of a range "A to B" ("keep the height *within* 0.9 to 1.2 m")
_RANGE_OPENERS = frozenset(["within", "from"])
#: nouns of an interval of values ("in the range -0.4 to 0.3", "within the interval from 1 to 1.2")
_RANGE_NOUNS = frozenset(["range", "interval", "band"])


def _range_start(words: Sequence[str], i: int) -> int | None:
    """Where the first number of a range starting at ``words[i]`` is ("between A and B", "range (from) A to
    B"), or None."""
    if words[i] == "between":
        return i + 1
    if words[i] in _RANGE_OPENERS and i + 1 < len(words):  # "within 0.9 to 1.2 m", "from 0.9 to 1.2 m"
        return i + 1
    if words[i] not in _RANGE_NOUNS:
        return None
    return i + 2 if i + 1 < len(words) and words[i + 1] in ("from", "of", "between") else i + 1


def _range_at(words: Sequence[str], i: int, amounts: dict[int, Amount]) -> tuple[int, float, float] | None:
    """(end, low, high) of "between A and B" at ``words[i]``; a bare A takes B's unit (between 90 and
    120 cm: 0.9 to 1.2 m)."""
    start = _range_start(words, i)
    if start is None or start not in amounts:
        return None
    first = amounts[start]
    joins: tuple[str, ...] = ("to", "and", "through")
    if words[i] == "between":
        joins = ("and",)
    elif words[i] in _RANGE_OPENERS:
        joins = ("to",)
    if first.end >= len(words) or words[first.end] not in joins or first.end + 1 not in amounts:
        return None
    second = amounts[first.end + 1]
    kinds = {first.kind, second.kind}
    if not kinds <= {"length", "bare"}:
        return None
    low = first.value
    if first.kind == "bare" and second.kind == "length":
        try:
            low *= second.value / float(words[second.start])
        except (ValueError, ZeroDivisionError):
            return None
    low, high = sorted((low, second.value))
    return second.end, low, high


#: locatives that bound the amount right after them: "stay under 10 cm from the vase"
_BOUND_LOCATIVES = {"over": "min", "under": "max"}


def _as_bound(item: Item, before_amount: bool) -> Item:
    if before_amount and item.category == "action" and item.text in _BOUND_LOCATIVES:
        return Item("bound", item.start, item.end, item.text, _BOUND_LOCATIVES[item.text])
    return item
