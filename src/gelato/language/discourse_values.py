"""Parts that only complete the change before them, settled after an instruction was read.

- **a speed value said alone** after a speed edit that has none ("faster uphill, | by 50%", "only after
  passing the X, | and at 60% of the speed", "in the sharp turns, slower, | 30% slower there"): the value
  is that edit's factor, never a second, global change nor an unsupported part. The value's sense must
  agree with the edit's ("slow down near the X, | 20% faster" stays two); a value with words of its own
  ("and at half speed elsewhere", "near the mug at 60%") is left as it was; a speed in m/s said alone
  after a section that has no value ("go slower after passing the X, | about 80 mm/s") is that section's
  ``speed``, never a constant profile beside it;
- **a speed in m/s at a bare place** ("speed near the X: 0.05 m/s", "near the X, go at 0.05 m/s"): a
  speed near an object has no speed in m/s, so the place and the speed are reported together, never a
  constant profile beside a move closer to the object;
- **a profile said twice** ("move with a constant acceleration, so that it keeps speeding up evenly"): a
  whole-path profile of one kind and sense restated (the second with no value the first lacks, or the
  other way round) is one;
- **a heading**: a bare change before ":" that the part after it states in full ("farther: keep at least
  5 cm from the X", "slower: 20% slower near the X") is that change, said once.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from gelato.language.amounts import RELATIVE_AFTER, Amount, find_amounts
from gelato.language.drafts import Draft
from gelato.language.tokens import tokenize

__all__ = ["settle_values"]

_Unsupported = tuple[int, int, str, str]

# fmt: off
#: speed edits whose factor a value said alone may give
_SPEED_EDITS = frozenset(["section", "turn_speed", "climb", "speed"])
#: the fields that already give such an edit its value
_VALUES = ("factor", "speed", "delta")
#: words a value said alone may have besides its amount
_VALUE_WORDS = frozenset(["and", "at", "by", "of", "the", "speed", "pace", "velocity", "there", "then",
                          "with", "a", "an", "its", "it", "that", "in", "those", "these", "places", "parts",
                          "spots", "sections", "segments", "bits", "stretches", "normal", "usual", "original",
                          "current", "slower", "faster", "quicker", "less", "more", "please", "about",
                          "roughly", "say", "around", "approximately", "maybe", "go", "move", "travel", "so"])
#: words of a factor said without a number ("at half the speed", "at double speed")
_FACTOR_WORDS = frozenset(["half", "twice", "double", "triple", "quarter", "third", "thirds", "halved"])
#: what "half" / "halve" may have after it as a value alone ("half that, please", "halve it")
_HALVED = frozenset(["that", "it", "this", "please", "the", "speed", "pace"])
_SENSES = {"slower": "slower", "less": "slower", "faster": "faster", "quicker": "faster", "more": "faster"}
# fmt: on
_SENTENCE_MARK = re.compile(r"[.!?;](?=\s|$)")


def _same_sentence(text: str, end: int, start: int) -> bool:
    return end <= start and not _SENTENCE_MARK.search(text[end:start])


def _words(text: str) -> list[str]:
    return [t.text for t in tokenize(text) if t.kind != "punct" or t.text == "%"]


def _alone_value(words: Sequence[str]) -> tuple[Amount, str | None] | None:
    """The one speed amount of a part that says nothing else, with the sense its words give (or None)."""
    if words[:1] in (["half"], ["halve"]) and set(words[1:]) <= _HALVED:  # "half that", "halve it"
        return Amount(0, 1, "half", 0.5), None
    amounts = [a for a in find_amounts(words) if a.kind in ("percent", "factor", "half")]
    if len(amounts) != 1 or any(a.kind not in ("percent", "factor", "half") for a in find_amounts(words)):
        return None
    amount = amounts[0]
    rest = [w for k, w in enumerate(words) if not amount.start <= k < amount.end]
    if not all(w in _VALUE_WORDS for w in rest):
        return None
    senses = {_SENSES[w] for w in rest if w in _SENSES}
    if len(senses) > 1:
        return None
    return amount, (senses.pop() if senses else None)


def _factor(words: Sequence[str], amount: Amount, sense: str) -> float | None:
    """The multiplier a value gives a change of ``sense`` ("by 50%" faster: 1.5; "at 60% of the speed":
    0.6)."""
    before = words[amount.start - 1] if amount.start else ""
    after = words[amount.end] if amount.end < len(words) else ""
    value = amount.value
    if amount.kind == "half":
        return 0.5 if sense == "slower" else 1.5
    if amount.kind == "factor":  # "at twice the speed" is 2 whatever the sense; "3 times slower" is a third
        factor = 1.0 / value if after in ("slower", "less") and value > 1 else value
    elif after not in RELATIVE_AFTER and (before in ("to", "at") or after in ("speed", "pace", "of")):
        factor = value
    else:
        factor = 1 - value if sense == "slower" else 1 + value
    if factor <= 0 or factor == 1.0:
        return None
    if (factor > 1) != (sense == "faster"):
        return None  # "slow down ..., at 150% of the speed": no sense agrees
    return round(factor, 6)


def _host(drafts: Sequence[Draft], first: int, text: str, start: int) -> Draft | None:
    """The speed edit without a value right before ``start`` in the same sentence, or None."""
    before = [d for d in drafts[first:] if d.end <= start]
    if not before:
        return None
    host = max(before, key=lambda d: d.end)
    if host.type not in _SPEED_EDITS or any(k in host.fields for k in _VALUES):
        return None
    if host.type == "speed" and host.target is None:
        return None  # two global changes stay two ("go faster, and at twice the speed")
    return host if _same_sentence(text, host.end, start) else None


def _fill(host: Draft, words: Sequence[str], value: tuple[Amount, str | None], end: int) -> bool:
    amount, sense = value
    if sense is not None and host.direction is not None and sense != host.direction:
        return False
    sense = sense or host.direction
    if sense is None or (words[:1] in (["half"], ["halve"]) and sense != "slower"):
        return False  # "go faster in the turns, half that": no faster reading of halving
    factor = _factor(words, amount, sense)
    if factor is None:
        return False
    host.fields["factor"] = factor
    host.direction = sense
    host.end = max(host.end, end)
    return True


def _values_as_drafts(text: str, drafts: list[Draft], first: int) -> None:
    """A global speed change made of a value alone fills the speed edit before it."""
    for d in list(drafts[first:]):
        if d.type != "speed" or d.target is not None or "factor" not in d.fields or d.manner:
            continue
        words = _words(text[d.start : d.end])
        value = _alone_value(words)
        host = _host(drafts, first, text, d.start)
        if host is None or host is d:
            continue
        if value is not None and _fill(host, words, value, d.end):
            drafts.remove(d)
        elif (
            value is None
            and set(words) <= _VALUE_WORDS | _FACTOR_WORDS
            and host.direction in (None, d.direction)
        ):
            host.fields["factor"], host.direction = (
                d.fields["factor"],
                d.direction,
            )  # "..., at half the speed"
            host.end = max(host.end, d.end)
            drafts.remove(d)


def _alone_speed(words: Sequence[str]) -> bool:
    """Is a part one speed in m/s with nothing else but the words a value may have ("about 80 mm/s")?"""
    amounts = find_amounts(words)
    if len(amounts) != 1 or amounts[0].kind != "speed":
        return False
    rest = [w for k, w in enumerate(words) if not amounts[0].start <= k < amounts[0].end]
    return all(w in _VALUE_WORDS for w in rest)


_NO_SPEED_NEAR = "a speed change near an object takes no speed in m/s (say 'by 30%')"


def _speeds_as_drafts(text: str, drafts: list[Draft], first: int, unsupported: list[_Unsupported]) -> None:
    """A constant profile made of a speed alone gives the section before it its speed; after a speed
    change near an object, whose record has no speed in m/s, it is reported."""
    for d in list(drafts[first:]):
        if d.type != "profile" or d.fields.get("kind") != "constant" or "speed" not in d.fields:
            continue
        host = _host(drafts, first, text, d.start)
        if host is None or host.type not in ("section", "speed"):
            continue
        if not _alone_speed(_words(text[d.start : d.end])):
            continue
        if host.type == "speed":
            unsupported.append((d.start, d.end, text[d.start : d.end], _NO_SPEED_NEAR))
            drafts.remove(d)
            continue
        host.fields["speed"] = d.fields["speed"]
        host.end = max(host.end, d.end)
        drafts.remove(d)


#: the words of a place said alone besides its object ("speed near the X", "close to the X")
_PLACE_WORDS = frozenset(["speed", "pace", "velocity", "near", "nearby", "close", "closer", "to", "by",
                          "next", "the", "around", "and", "at", "so"])  # fmt: skip
_NO_SPEED_AT_PLACE = "a speed near an object takes no speed in m/s (say 'slow down near the X')"


def _bare_place(text: str, d: Draft) -> bool:
    if d.type != "distance" or d.direction != "closer" or d.fields or d.target is None:
        return False
    names = set(d.target.split())
    return all(w in _PLACE_WORDS or w in names for w in _words(text[d.start : d.end]))


def _speeds_at_places(text: str, drafts: list[Draft], first: int, unsupported: list[_Unsupported]) -> None:
    """A constant speed in m/s beside a bare place in its sentence: reported with the place."""
    for d in list(drafts[first:]):
        if d not in drafts or d.type != "profile" or d.fields.get("kind") != "constant":
            continue
        if "speed" not in d.fields:
            continue
        for p in drafts[first:]:
            a, b = (p, d) if p.end <= d.start else (d, p)
            if _bare_place(text, p) and _same_sentence(text, a.end, b.start):
                start, end = min(d.start, p.start), max(d.end, p.end)
                unsupported.append((start, end, text[start:end], _NO_SPEED_AT_PLACE))
                drafts.remove(d)
                drafts.remove(p)
                break


def _values_unsupported(text: str, drafts: list[Draft], first: int, unsupported: list[_Unsupported],
                        base: int) -> None:  # fmt: skip
    """A value alone reported unsupported ("..., by 50%") fills the speed edit before it."""
    kept = unsupported[:base]
    for part in unsupported[base:]:
        start, end, said, _ = part
        words = _words(said)
        value = _alone_value(words)
        host = _host(drafts, first, text, start) if value is not None else None
        if value is None or host is None or not _fill(host, words, value, end):
            kept.append(part)
    unsupported[:] = kept


def _headings(text: str, drafts: list[Draft], first: int) -> None:
    """ "farther: keep at least 5 cm from the X": the bare change before the colon is the one after it."""
    for d, nxt in zip(list(drafts[first:]), list(drafts[first + 1 :]), strict=False):
        gap = text[d.end : nxt.start]
        if ":" not in gap or gap.strip(" :—-–") or d.fields:
            continue
        if (d.type, d.direction) != (nxt.type, nxt.direction) or d.target not in (None, nxt.target):
            continue
        if d in drafts:
            nxt.start = min(nxt.start, d.start)
            drafts.remove(d)


#: bare change words a heading may be, and the change each is
_HEADING_WORDS = {
    "slower": ("speed", "slower"),
    "faster": ("speed", "faster"),
    "quicker": ("speed", "faster"),
    "closer": ("distance", "closer"),
    "nearer": ("distance", "closer"),
    "farther": ("distance", "farther"),
    "further": ("distance", "farther"),
}


def _unsupported_headings(text: str, drafts: list[Draft], first: int, unsupported: list[_Unsupported],
                          base: int) -> None:  # fmt: skip
    """ "closer: stay within 10 cm of the X" with the bare "closer" reported: it is the change after it."""
    kept = unsupported[:base]
    for part in unsupported[base:]:
        start, end, said, _ = part
        words = _words(said)
        change = _HEADING_WORDS.get(words[0]) if len(words) == 1 else None
        nxt = min((d for d in drafts[first:] if d.start >= end), key=lambda d: d.start, default=None)
        gap = text[end : nxt.start] if nxt is not None else ""
        if (
            change is None
            or nxt is None
            or ":" not in gap
            or gap.strip(" :—-–")
            or (nxt.type, nxt.direction) != change
        ):
            kept.append(part)
        else:
            nxt.start = min(nxt.start, start)
    unsupported[:] = kept


def _profiles_twice(drafts: list[Draft], first: int) -> None:
    """The same whole-path profile said twice is one (the one with more values kept)."""
    seen: list[Draft] = []
    for d in list(drafts[first:]):
        if d.type != "profile" or d.target is not None:
            continue
        kind = (d.direction, d.fields.get("kind"))
        twin = next(
            (
                s
                for s in seen
                if (s.direction, s.fields.get("kind")) == kind and _compatible(s.fields, d.fields)
            ),
            None,
        )
        if twin is None:
            seen.append(d)
            continue
        twin.fields.update(d.fields)
        twin.start, twin.end = min(twin.start, d.start), max(twin.end, d.end)
        twin.emphasis |= d.emphasis
        drafts.remove(d)


def _compatible(a: dict[str, object], b: dict[str, object]) -> bool:
    return all(a[k] == b[k] for k in a.keys() & b.keys())


def settle_values(
    text: str, drafts: list[Draft], first: int, unsupported: list[_Unsupported], base: int
) -> None:
    """Settle, in place, the parts of ``text`` that only complete the change before them (see the module
    docstring)."""
    _profiles_twice(drafts, first)
    _headings(text, drafts, first)
    _unsupported_headings(text, drafts, first, unsupported, base)
    _values_as_drafts(text, drafts, first)
    _speeds_as_drafts(text, drafts, first, unsupported)
    _speeds_at_places(text, drafts, first, unsupported)
    _values_unsupported(text, drafts, first, unsupported, base)
