"""Parts said beside a request that ask nothing of their own, settled after an instruction was read.

Each is a part the grammar reported unsupported, and is dropped only beside the record it goes with:

- **the rest unchanged** ("..., and after that it can carry on as it was", "then resume normal speed"; see
  :mod:`.normalise_polite`) beside a change limited to a part of the path (a section, a turn or slope
  speed, a speed near an object): the rest keeps its speed anyway;
- **a stop restated** ("It doesn't need to go all the way to the end.", "no need to finish the path")
  beside a stop;
- **the ends kept** ("endpoints fixed", "keep the start and goal where they are") beside edits that keep
  them (no extension, stop or endpoint edit);
- **a purpose** ("... so it flows more nicely", "..., so that they keep speeding up evenly") after a
  request of the same sentence, when it gave nothing the tables know;
- **an observation opening a sentence** ("I noticed the arm seems to struggle a bit when ...", "I've read
  that robots can ...") that asks nothing, beside a request of the same sentence;
- **a refusal the next sentence clarifies** ("Don't move the goal itself. I mean: after the goal, carry on
  3 inches") when the refusal gave nothing: it is what the clarification replaces.

A part with a reason of its own (a spiral, a duration, an object nothing can be limited to) is never
dropped: only the grammar's "no constraint type expresses this".
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from gelato.language.drafts import Draft
from gelato.language.lexicon import UNSUPPORTED
from gelato.language.tokens import tokenize

__all__ = ["settle_asides"]

_Unsupported = tuple[int, int, str, str]

#: the grammar's reason for a part it could not read at all (the only reason an aside may have)
_UNREAD = "no constraint type expresses this"
_RESUMED = UNSUPPORTED["resume normal speed"]
_ENDS_KEPT_REASON = UNSUPPORTED["endpoints fixed"]
#: changes limited to a part of the path, beside which "the rest as it was" says nothing more
_PART_EDITS = frozenset(["section", "turn_speed", "climb"])
_RESTATED_STOP = re.compile(
    r"\b(?:doesn't|does not|don't|do not|needn't|need not|no need to|not necessary to|won't need to)\b"
    r"(?:\s+(?:need|have|to|really|necessarily|go|get|travel|continue|move|run|make it|reach|finish|complete|"
    r"follow|do))*\s+(?:all the way|the whole (?:way|path)|(?:to|until) the (?:end|goal)|the (?:end|goal)|"
    r"the rest)",
    re.IGNORECASE,
)
_ENDS_KEPT = re.compile(
    r"^(?:(?:keep|leave|hold)\s+)?(?:the\s+|both\s+)?(?:endpoints?|end points?|ends|start and (?:goal|end)"
    r"(?: points?)?|start and finish|first and last (?:points?|waypoints?))\s+(?:fixed|unchanged|in place|"
    r"where they are|as they are|pinned|locked|untouched|stay (?:fixed|put|the same)|the same|"
    r"(?:are|stay|remain)\s+(?:fixed|unchanged|in place|the same))$",
    re.IGNORECASE,
)
_END_EDITS = frozenset(["extend", "stop", "endpoint"])
_PURPOSE = re.compile(r"^(?:so that|so|in order that|such that)\s+(?:it|the|they|you|we|this|that)\b", re.I)
_OBSERVATION = re.compile(
    r"^(?:i|we)(?:'ve| have)?\s+(?:noticed|notice|saw|see|read|heard|think|feel|found|find|guess|believe|"
    r"suppose|observed|realised|realized|learned|learnt)\b",
    re.IGNORECASE,
)
_CLARIFYING = re.compile(r"^\s*(?:i mean|i meant|what i mean is|what i meant was|that is|i\.e\.)\b", re.I)
_NEGATIVE = re.compile(r"^\s*(?:don't|do not|never|no|not)\b", re.IGNORECASE)
_SENTENCE_END = re.compile(r"[.!?;]+(?=\s|$)")
#: words of a purpose or observation that make it a request after all
# fmt: off
_ASKING = frozenset(["please", "should", "must", "need", "needs", "want", "could", "can", "would", "let",
                     "avoid", "never", "don't", "too"])
# fmt: on


def _sentence_of(text: str, position: int) -> tuple[int, int]:
    start = 0
    for m in _SENTENCE_END.finditer(text):
        if m.end() > position:
            return start, m.end()
        start = m.end()
    return start, len(text)


def _in_sentence(drafts: Sequence[Draft], sentence: tuple[int, int]) -> bool:
    return any(sentence[0] <= d.start < sentence[1] for d in drafts)


def _words(text: str) -> list[str]:
    return [t.text for t in tokenize(text) if t.kind != "punct"]


def _aside(text: str, part: _Unsupported, drafts: Sequence[Draft]) -> bool:
    """Is this unsupported part an aside beside the records ``drafts`` (module docstring)?"""
    start, _, said, reason = part
    said = said.strip()
    types = {d.type for d in drafts}
    if reason == _RESUMED:
        return bool(types & _PART_EDITS) or any(d.type == "speed" and d.target for d in drafts)
    if reason == _ENDS_KEPT_REASON:
        return bool(types) and not types & _END_EDITS
    if not reason.startswith(_UNREAD):
        return False
    if _RESTATED_STOP.search(said) and "stop" in types:
        return True
    if _ENDS_KEPT.match(said):
        return bool(types) and not types & _END_EDITS
    sentence = _sentence_of(text, start)
    if not _in_sentence(drafts, sentence) or _ASKING.intersection(_words(said)):
        return False
    if _PURPOSE.match(said):
        return start > sentence[0]
    return bool(_OBSERVATION.match(said)) and not text[sentence[0] : start].strip()


def _clarified(text: str, drafts: Sequence[Draft], unsupported: list[_Unsupported], base: int) -> set[int]:
    """Indices of parts of a refusal that gave nothing, followed by "I mean ..." that gave a record."""
    out = set()
    for n in range(base, len(unsupported)):
        start = unsupported[n][0]
        sentence = _sentence_of(text, start)
        following = _sentence_of(text, sentence[1])
        if following == sentence or _in_sentence(drafts, sentence):
            continue
        negative = _NEGATIVE.match(text[sentence[0] : sentence[1]])
        if (
            negative
            and _CLARIFYING.match(text[following[0] :])
            and _in_sentence(drafts, (following[0], len(text)))
        ):
            out.add(n)
    return out


def settle_asides(
    text: str, drafts: list[Draft], first: int, unsupported: list[_Unsupported], base: int
) -> None:
    """Drop, in place, the parts ``unsupported[base:]`` that are asides beside ``drafts[first:]``."""
    new = drafts[first:]
    if not new:
        return
    dropped = {n for n in range(base, len(unsupported)) if _aside(text, unsupported[n], new)}
    dropped |= _clarified(text, new, unsupported, base)
    unsupported[base:] = [u for n, u in enumerate(unsupported[base:], base) if n not in dropped]
