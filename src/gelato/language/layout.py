"""The layout of a message — an email's framing, a list's lines — read before its words.

An instruction may come as a short email or a list; its lines say how its words go together, which the
grammar (that reads sentences) cannot see. :func:`lay_out` rewrites the text to one of the same length
(every character keeps its offset, so a constraint's ``text`` is still what the user wrote):

- **an email's framing** is blanked: a salutation alone on the first line ("Hi team,", "Hello gelato
  folks,", "Dear Dr Okafor,"), a sign-off alone on a line near the end ("Thanks,", "Cheers,", "Best
  wishes,", "Kind regards,", "Thanks in advance,") and the name lines after it (one to four capitalised
  words: "Ana", "J.", "The Ops Team" — a name that happens to be a word, "Will", is still a name);
- **a list's markers** ("- ", "* ", "• ", "1. ", "2) ") are blanked and each item is a sentence of its own
  (the line break before it becomes a full stop), so nothing of one item carries to the next;
- **a header** (a line ending in ":") is context ("Requirements:", "Things to change:", "TODO:": blanked
  when no word of it is one the grammar reads) or, when it names a topic ("Turns:", "Pattern for this
  run:", "Stop condition:", "height:"), a time or place on the path ("After the goal:", "Near the X:") or
  an object ("Vase:"), what the items under it fill: those items are joined by commas into one sentence
  after the header, so several items fill one record ("Pattern:\\n- sine\\n- amplitude 12 mm\\n- 3
  periods"). A header's own words, when they give nothing, are dropped beside the records
  (:func:`drop_headers`); a header that asks for something no type expresses ("Do a spiral:") keeps its
  reason and is reported.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cache

from gelato.language.lexicon import phrase_table
from gelato.language.tokens import words_of

__all__ = ["Layout", "drop_headers", "lay_out"]

_Unsupported = tuple[int, int, str, str]
_ObjectWords = Callable[[Sequence[str]], set[int]]

_SALUTATION = re.compile(
    r"^\s*(?:hi|hello|hey|hiya|dear|greetings|good\s+(?:morning|afternoon|evening)|howdy)\b"
    r"[\w .'&-]{0,40}[,!:.]?\s*$",
    re.IGNORECASE,
)
_SIGN_OFF = re.compile(
    r"^\s*(?:(?:many\s+|big\s+)?thanks(?:\s+(?:again|a\s+lot|so\s+much|very\s+much|in\s+advance|a\s+bunch))?"
    r"|thank\s+you(?:\s+(?:again|so\s+much|very\s+much|in\s+advance))?|ta|cheers|best|all\s+the\s+best|"
    r"(?:best|kind|warm|warmest|many)\s+(?:regards|wishes)|regards|sincerely|yours(?:\s+sincerely|\s+truly)?|"
    r"take\s+care|speak\s+soon)\s*[,!.]*\s*$",
    re.IGNORECASE,
)
#: a name line after a sign-off: one to four capitalised words or initials ("Ana", "J.", "Dr. Lee")
_NAME = re.compile(r"^\s*(?:[A-Z][\w'.-]*\.?)(?:\s+[A-Z][\w'.-]*\.?){0,3}\s*$")
#: a list item's marker at the start of a line
_MARKER = re.compile(r"^[ \t]*(?:[-*•‣▪]|\(?\d{1,2}[.)])[ \t]+(?=\S)")
_HEADER = re.compile(r"^\s*([^\n:]{1,60}):\s*$")
#: words of a header that names the topic its items fill (not a list of separate requests)
_TOPICS = frozenset(["turn", "turns", "corner", "corners", "bend", "bends", "pattern", "wave", "zigzag",
                     "sine", "oscillation", "stop", "stopping", "height", "profile", "extension", "extend",
                     "slope", "slopes", "uphill", "downhill", "climb", "climbs", "clearance"])  # fmt: skip
#: first words of a header that is a time or place on the path its items apply to ("After the goal:")
_CONDITIONS = frozenset(["after", "before", "once", "when", "while", "whilst", "near", "around",
                         "until", "past", "beyond", "post", "during", "in", "on", "at", "close",
                         "within"])  # fmt: skip
#: reasons of a header's part that asks nothing: dropped beside the records of its message
_CONTEXT_REASONS = ("no constraint type expresses this", "says when or where", "says where")
_NO_OBJECT = "names no object of the scene; this part was not used"
#: categories of the tables' words that ask nothing by themselves ("Things *to* change:", "Please:")
_FUNCTION_CATEGORIES = frozenset(["filler", "cue", "determiner", "hedge", "emphasis", "intensity"])
#: how many lines at the end may be a sign-off and its name
_TAIL = 4


@dataclass
class Layout:
    """The text with its layout read, and where its headers are."""

    text: str
    #: character spans of header lines, and whether each is a topic its items fill
    headers: list[tuple[int, int, bool]] = field(default_factory=list)


def _lines(text: str) -> list[tuple[int, int]]:
    """(start, end) of each line, without its line break."""
    spans, start = [], 0
    for m in re.finditer(r"\n", text):
        spans.append((start, m.start()))
        start = m.end()
    spans.append((start, len(text)))
    return spans


def _blank(chars: list[str], start: int, end: int) -> None:
    for k in range(start, end):
        if chars[k] != "\n":
            chars[k] = " "


def _framing(text: str, lines: Sequence[tuple[int, int]]) -> list[tuple[int, int]]:
    """Spans of an email's salutation, sign-off and name lines."""
    filled = [(s, e) for s, e in lines if text[s:e].strip()]
    if len(filled) < 2:
        return []
    out = []
    if _SALUTATION.match(text[filled[0][0] : filled[0][1]]):
        out.append(filled[0])
    for k in range(max(1, len(filled) - _TAIL), len(filled)):
        s, e = filled[k]
        if not _SIGN_OFF.match(text[s:e]):
            continue
        after = filled[k + 1 :]
        if len(after) <= 2 and all(_NAME.match(text[a:b]) for a, b in after):
            out += [filled[k], *after]
            break
    return out


def _topic(header: str, object_words: _ObjectWords) -> bool:
    """Does the header name what its items fill: an edit's topic, a time or place on the path, or an
    object ("Vase:", read as "the vase: keep 5 cm away from it")?"""
    words = words_of(header)
    return bool(words) and (words[0] in _TOPICS or words[0] in _CONDITIONS or bool(object_words(words)))


@cache
def _table_categories() -> dict[tuple[str, ...], str]:
    return {phrase: entry.category for phrase, entry in phrase_table().items()}


def _asks_nothing(header: str) -> bool:
    """Has the header no word the grammar reads ("Requirements:", "Things to change:", "TODO:")?"""
    words = words_of(header)
    table = _table_categories()
    for k in range(len(words)):
        for n in (3, 2, 1):
            category = table.get(tuple(words[k : k + n]))
            if category is not None and category not in _FUNCTION_CATEGORIES:
                return False
    return True


def lay_out(text: str, object_words: _ObjectWords) -> Layout:
    """The text with the layout of the module docstring read (the same length, offsets kept); a header
    that is not a topic and has no word the grammar reads is blanked (``object_words``: the indices of
    the words, of those given, that belong to scene object names)."""
    if "\n" not in text and not _MARKER.match(text):
        return Layout(text)
    lines = _lines(text)
    chars = list(text)
    for s, e in _framing(text, lines):
        _blank(chars, s, e)
    layout = Layout("")
    topic = False  # the items under the last header fill one record
    previous: tuple[int, int] | None = None  # the last line with words
    for s, e in lines:
        line = "".join(chars[s:e])
        if not line.strip():
            continue
        marker = _MARKER.match(line)
        if marker:
            _blank(chars, s, s + marker.end())
            if previous is not None and s > 0:
                chars[s - 1] = "," if topic else "."
        else:
            header = _HEADER.match(line)
            topic = bool(header) and _topic(header.group(1), object_words) if header else False
            if header and not topic and _asks_nothing(header.group(1)):
                _blank(chars, s, e)
            elif header:
                layout.headers.append((s, e, topic))
        previous = (s, e)
    layout.text = "".join(chars)
    return layout


def drop_headers(layout: Layout, unsupported: list[_Unsupported], base: int, read: bool) -> None:
    """Drop, in place, the parts ``unsupported[base:]`` that lie in a header and ask nothing (a part not
    read at all, or a noun that names no object), when a record was ``read`` from the message: the
    header is its context. A topic's place ("Turns:", "After the goal:") was read with its items."""
    if not (read and layout.headers):
        return

    def context(part: _Unsupported) -> bool:
        for s, e, topic in layout.headers:
            if s <= part[0] and part[1] <= e:
                reasons = _CONTEXT_REASONS if topic else _CONTEXT_REASONS[:1]
                return part[3].startswith(reasons) or part[3].endswith(_NO_OBJECT)
        return False

    unsupported[base:] = [u for u in unsupported[base:] if not context(u)]
