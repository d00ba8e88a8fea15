"""What an instruction says besides its requests, settled after it was read.

- **a sentence that only describes the situation** ("This is for the demo video.", "Our dog is easily
  startled.", "The arm jerks whenever the path turns sharply.") asks for nothing: when the instruction has
  a request elsewhere and such a sentence yields nothing, it is context, not an unsupported part. A
  sentence is a request when it has an imperative (a first word that is no subject), a modal or a wish
  ("should", "must", "need", "want", "could", "please", "I'd like"), a complaint ("too close", "too
  fast") or a comparative ("slower", "closer"); an instruction made only of context is still reported;
- **discourse markers** ("Two things.", "First,", "Second,", "Finally,") are no parts at all;
- **the same constraint on an object said twice** in one instruction ("don't pass over the vase; go around
  it") is one (a global change said twice, "go faster but hurry up", stays two, as the generator's
  compound instructions ask);
- **a change limited by a later "but only ..." clause it cannot honour** ("a zigzag, but only near the
  toolbox") is reported unsupported together with its limit, never made everywhere.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from itertools import pairwise

from gelato.language.discourse_asides import settle_asides
from gelato.language.discourse_lengths import settle_lengths
from gelato.language.discourse_values import settle_values
from gelato.language.drafts import _NO_CHANGE_AT_END, _NO_CHANGE_THERE, Draft
from gelato.language.tokens import tokenize

__all__ = ["REQUEST_WORDS", "settle_context"]

_Unsupported = tuple[int, int, str, str]

# fmt: off
#: words that open a declarative sentence (its subject), so that it is no imperative
_SUBJECTS = frozenset(["the", "this", "that", "these", "those", "there", "there's", "our", "my", "we",
                       "we're", "we've", "i", "i'm", "i've", "it", "it's", "its", "a", "an", "his", "her",
                       "their", "they", "they're", "he", "she", "at", "in", "on", "for", "today", "currently",
                       "right", "unfortunately", "sadly", "basically", "so", "some", "one", "two", "three"])
#: words that make a sentence a request whatever its form
REQUEST_WORDS = frozenset([
    "should", "shouldn't", "must", "mustn't", "need", "needs", "needed", "want", "wants", "wanted",
    "could", "can", "can't", "cannot", "would", "please", "don't", "never", "too", "let",
    "avoid", "make", "i'd", "we'd", "prefer", "rather", "ought", "shall", "will", "won't", "wish",
    "hope", "instead", "keep", "stay", "stop", "slower", "faster", "quicker", "closer", "farther",
    "further", "higher", "lower", "smoother", "tighter", "wider", "nearer", "more", "less", "not",
])
#: sentences or clauses that only order what follows
_MARKERS = frozenset(["first", "firstly", "second", "secondly", "third", "thirdly", "finally", "lastly",
                      "also", "next", "then", "additionally", "plus", "ok", "okay", "so", "right", "now"])
_COUNTS = frozenset(["two", "three", "four", "a", "couple", "few", "of", "several", "some"])
_THINGS = frozenset(["things", "requests", "changes", "points", "edits", "tweaks"])
# fmt: on

#: a sentence ends at ".", "!", "?" or ";" followed by a space or the end (never "0.7")
_SENTENCE_END = re.compile(r"[.!?;]+(?=\s|$)")
_ONLY = re.compile(r"^(?:but\s+)?only\b", re.IGNORECASE)
_LIMIT = (
    "a change limited to a part of the path by 'only ...' is not expressed by any constraint type; "
    "the change was not made everywhere"
)


def _sentences(text: str) -> list[tuple[int, int]]:
    spans, start = [], 0
    for m in _SENTENCE_END.finditer(text):
        spans.append((start, m.end()))
        start = m.end()
    if text[start:].strip():
        spans.append((start, len(text)))
    return spans


def _marker(words: Sequence[str]) -> bool:
    """ "Two things", "Second", "A couple of things", "Finally"."""
    if not words:
        return False
    if all(w in _MARKERS for w in words):
        return True
    return words[-1] in _THINGS and all(w in _COUNTS for w in words[:-1])


def _request(words: Sequence[str]) -> bool:
    """Does the sentence ask for something (an imperative, a modal, a wish, a complaint)?"""
    if not words:
        return False
    k = 0
    while k < len(words) and words[k] in _MARKERS:
        k += 1
    if k < len(words) and words[k] not in _SUBJECTS:
        return True  # an imperative ("Slow down", "Keep ...") or an opening no subject explains
    if any(a in ("has", "have", "had") and b == "to" for a, b in pairwise(words)):
        return True  # "the arm has to ..."
    return any(w in REQUEST_WORDS or w.endswith("n't") for w in words)


def _words(text: str) -> list[str]:
    return [t.text for t in tokenize(text) if t.kind != "punct"]


#: types whose second statement on the same object asks nothing more ("don't pass over the vase; go
#: around it"): a speed or distance said twice stays two constraints (LaTTe's compound commands)
_IDEMPOTENT = frozenset(["not_over", "stop"])


def _deduplicate(drafts: list[Draft], first: int) -> None:
    """The same idempotent constraint on the same object said twice is one (:data:`_IDEMPOTENT`)."""
    seen: list[Draft] = []
    kept = drafts[:first]
    for d in drafts[first:]:
        twin = next(
            (
                s
                for s in seen
                if d.target is not None
                and d.type in _IDEMPOTENT
                and (s.type, s.direction, s.target, s.intensity, s.fields, s.manner)
                == (d.type, d.direction, d.target, d.intensity, d.fields, d.manner)
            ),
            None,
        )
        if twin is None:
            seen.append(d)
            kept.append(d)
        else:
            twin.emphasis |= d.emphasis
    drafts[:] = kept


def _limits(text: str, drafts: list[Draft], first: int, unsupported: list[_Unsupported], base: int) -> None:
    """ "a zigzag, but only near the toolbox": the change before the limit goes with it."""
    for n in range(base, len(unsupported)):
        start, end, part, _ = unsupported[n]
        if not _ONLY.match(part):
            continue
        sentence = next(((s, e) for s, e in _sentences(text) if s <= start < e), (0, len(text)))
        before = [d for d in drafts[first:] if sentence[0] <= d.start and d.end <= start]
        if not before:
            continue
        begin = min(d.start for d in before)
        for d in before:
            drafts.remove(d)
        unsupported[n] = (begin, end, text[begin:end].strip(), _LIMIT)


#: a value said alone in its own clause ("Zigzag along the path. 2 cm each side.", "Ramp up, hold steady,
#: ramp down. Top speed 20 cm/s."): the type, the kind it falls back to, and the words that name that kind
_FALLBACK_KINDS: dict[str, tuple[str, tuple[str, ...]]] = {
    "pattern": ("sine", ("sin", "wav", "wiggl", "undulat", "oscillat", "snak", "serpent", "weav")),
    "profile": ("constant", ("constant", "steady", "uniform", "fixed", "even", "same", "cruise", "flat")),
}


def _fill_values(drafts: list[Draft], first: int) -> None:
    """A value said alone after a constraint of its type that lacks it fills that constraint: the second
    constraint took its kind by default, not from the words."""
    kept = drafts[:first]
    for d in drafts[first:]:
        fallback = _FALLBACK_KINDS.get(d.type)
        named = fallback is not None and any(stem in d.text.lower() for stem in fallback[1])
        values = {k: v for k, v in d.fields.items() if k != "kind"}
        kind = d.fields.get("kind")
        defaulted = fallback is not None and kind == fallback[0] and not named
        host = next(
            (
                s
                for s in reversed(kept[first:])
                if fallback is not None
                and s.type == d.type
                and values
                and all(k not in s.fields for k in values)
                and (defaulted or kind == s.fields.get("kind"))
            ),
            None,
        )
        if host is None:
            kept.append(d)
        else:
            host.fields.update(values)
            host.end = max(host.end, d.end)
            host.emphasis |= d.emphasis
    drafts[:] = kept


def settle_context(
    text: str, drafts: list[Draft], first: int, unsupported: list[_Unsupported], base: int
) -> None:
    """Settle, in place, the constraints ``drafts[first:]`` and the parts ``unsupported[base:]`` read from
    ``text`` (see the module docstring)."""
    _deduplicate(drafts, first)
    _fill_values(drafts, first)
    settle_values(text, drafts, first, unsupported, base)
    settle_lengths(text, drafts, first, unsupported, base)
    settle_asides(text, drafts, first, unsupported, base)
    _limits(text, drafts, first, unsupported, base)
    new = unsupported[base:]
    if not new:
        return
    dropped: set[int] = set()
    for n, (_, _, part, _) in enumerate(new):
        if _marker(_words(part)):
            dropped.add(n)
    if len(drafts) > first:
        for s, e in _sentences(text):
            inside = [n for n, u in enumerate(new) if s <= u[0] < e]
            if not inside or any(s <= d.start < e for d in drafts[first:]):
                continue
            words = _words(text[s:e])
            if _marker(words) or not _request(words):
                # a place waiting for its change ("... . At the end") is a request left unfinished
                dropped.update(n for n in inside if new[n][3] not in (_NO_CHANGE_THERE, _NO_CHANGE_AT_END))
    unsupported[base:] = [u for n, u in enumerate(new) if n not in dropped]
