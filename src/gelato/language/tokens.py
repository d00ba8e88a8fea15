"""Words of an instruction with their place in the original text, and the split into clauses.

Tokens keep character offsets into the text the user wrote, so every constraint can carry the exact
span it came from. Words are lower-cased and NFKC-normalised ("Ｖase" -> "vase", curly apostrophes
-> "'"); hyphens and quotes separate words ("cutting-board" -> "cutting", "board").
"""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from gelato.language.lexicon import CONNECTIVES

__all__ = [
    "MAX_INSTRUCTION_CHARS",
    "SPLIT_PUNCTUATION",
    "Segment",
    "Token",
    "normalise_word",
    "split_clauses",
    "tokenize",
    "words_of",
]

#: Longest instruction accepted (characters); longer input is refused with an InputError.
MAX_INSTRUCTION_CHARS = 20_000

#: punctuation at which clauses end. A dash ("—", "–", a spaced "-" or "--": the token "—") is punctuation
#: too, but ends no clause: it is the boundary of a correction ("Not X — Y", :mod:`.corrections`).
SPLIT_PUNCTUATION = frozenset(".,;:!?")

# a number ("0.3", "10", "-0.3" after a space: "between -0.3 and 0.3"), a word (letters with inner
# apostrophes: "don't"), a sign that is a word ("90°", "x > 0", "x = 0.6", "+2 cm/s"), a signed axis ("+z",
# "-y": ROS shorthand for a direction), a dash ("—", "–", a spaced "-"), an arrow ("->", "=>", "→": a
# colon), or one punctuation mark
_TOKEN = re.compile(
    r"(?P<ord>(?<![\w.])[1-4](?:st|nd|rd|th)\b)|(?P<num>(?<![\w.])-(?=\d)\d+(?:\.\d+)?|\d+(?:\.\d+)?)"
    r"|(?P<word>[^\W\d_]+(?:'[^\W\d_]+)*)"
    r"|(?P<axis>(?<![\w.+-])[+-][xyz](?![\w.]))|(?P<dash>[\u2012-\u2015]|(?<=\s)--?(?=\s)|(?<=\s)--?$)"
    r"|(?P<arrow>->|=>|→)|(?P<sign><=|>=|\*=|[°<>=≤≥±∈]|\+(?=\s*\d))|(?P<plus>(?<=\s)\+(?=\s+[^\W\d_]))|(?P<punct>[.,;:!?%])"
)
#: signs read as words: "≤" is "<=", "≥" is ">=", "∈" is "in" ("z ∈ [0.8, 1.2]")
_SIGNS = {"≤": "<=", "≥": ">=", "∈": "in"}
#: ordinals in digits read as words ("the 2nd quadrant" is "the second quadrant")
_ORDINALS = {"1st": "first", "2nd": "second", "3rd": "third", "4th": "fourth"}
_APOSTROPHES = str.maketrans({"\u2019": "'", "\u2018": "'", "\u02bc": "'", "`": "'", "\u00b4": "'"})


@dataclass(frozen=True)
class Token:
    """One word, number or punctuation mark.

    Attributes:
        text: the normalised form (lower case) used for matching.
        start, end: character offsets of the token in the original instruction.
        kind: ``word``, ``num`` or ``punct``.
    """

    text: str
    start: int
    end: int
    kind: str = "word"


def normalise_word(word: str) -> str:
    """Lower-case NFKC form of one word with plain apostrophes."""
    return unicodedata.normalize("NFKC", word).translate(_APOSTROPHES).lower()


#: what may follow "N in" for the "in" to be inches although it is not glued to its number: nothing, a
#: punctuation mark, or a word that cannot open a noun phrase ("stop 3 in short of it"; "3 in front of")
_AFTER_INCHES = re.compile(r"\s*(?:$|[.,;:!?)]|(?:short|away|from|more|further|farther|beyond|past|less)\b)")


def _inches(flat: str, number_end: int, start: int, end: int) -> bool:
    """Is the "in" ending at ``end`` after a number a unit: glued to it ("3in"), or followed by no noun
    phrase ("3 in, then stop"; never "3 in front of", "5 in the corner")?"""
    return number_end == start or bool(_AFTER_INCHES.match(flat, end))


def tokenize(text: str) -> list[Token]:
    """Split ``text`` into :class:`Token` s (quotes, brackets and symbols other than ``%``, ``°`` and the
    comparison signs dropped)."""
    # NFKC can change lengths, so match on a per-character normalisation that keeps offsets: each
    # character is replaced by its normal form only when that form is one character long.
    if text.isascii():
        flat = text.replace("`", "'")
    else:
        chars = []
        for ch in text:
            norm = unicodedata.normalize("NFKC", ch).translate(_APOSTROPHES)
            chars.append(norm if len(norm) == 1 else ch)
        flat = "".join(chars)
    tokens: list[Token] = []
    for m in _TOKEN.finditer(flat):
        kind = m.lastgroup or "word"
        word = m.group().lower() if flat.isascii() else normalise_word(m.group())
        if kind == "ord":
            kind, word = "word", _ORDINALS.get(word, word)
        if kind == "sign":
            kind, word = "word", _SIGNS.get(word, word)
        if kind == "word" and word.endswith("'"):
            word = word.rstrip("'")
        if kind == "axis":  # "+z", "-y": a word of its own (a direction in the scene's axes)
            kind = "word"
        if kind == "arrow":  # "downhill -> x0.5": a key and its value, as with ":"
            kind, word = "punct", ":"
        if kind == "dash":
            kind, word = "punct", "—"
        if kind == "plus":  # "trapezoidal 0.3 m/s + slow in sharp turns": a '+' between words is "and"
            kind, word = "word", "and"
        if (
            word == "in"
            and tokens
            and tokens[-1].kind == "num"
            and _inches(flat, tokens[-1].end, m.start(), m.end())
        ):
            word = "inches"
        tokens.append(Token(word, m.start(), m.end(), kind))
    return tokens


def words_of(text: str) -> tuple[str, ...]:
    """The normalised words of a name or phrase (punctuation other than ``%`` dropped)."""
    return tuple(t.text for t in tokenize(text) if t.kind != "punct" or t.text == "%")


@dataclass(frozen=True)
class Segment:
    """One clause: its tokens and the connective that introduced it ("" at the start or after "." ).

    ``participle`` marks a clause split off the one before it at a participle ("go to the front |
    decelerating to 0 speed"; :func:`gelato.language.clauses.split_participles`).
    """

    tokens: tuple[Token, ...]
    connective: str = ""
    participle: bool = False

    @property
    def start(self) -> int:
        # the first character of any token: a normalised clause may hold its words in another order
        # ("speed it up" is read as "speed up it"; :mod:`gelato.language.normalise`)
        return min(t.start for t in self.tokens)

    @property
    def end(self) -> int:
        return max(t.end for t in self.tokens)


_MAX_CONNECTIVE = max(len(c.split()) for c in CONNECTIVES)
_CONNECTIVE_WORDS = {tuple(c.split()) for c in CONNECTIVES}


def split_clauses(tokens: Sequence[Token], protected: Iterable[tuple[int, int]] = ()) -> list[Segment]:
    """Split at punctuation and connectives ("and", "but", "then", "while", ...).

    Args:
        tokens: the instruction's tokens.
        protected: ``(first, last)`` token index ranges never split (object names such as "black and
            gold garden spider").

    Returns:
        Non-empty segments in order. Consecutive connectives merge (", and then" is one boundary,
        remembered by its last word group, e.g. "then").
    """
    blocked: set[int] = set()
    for first, last in protected:
        blocked.update(range(first, last + 1))
    segments: list[Segment] = []
    current: list[Token] = []
    connective = ""
    pending = ""
    i = 0
    n = len(tokens)
    while i < n:
        tok = tokens[i]
        if i not in blocked and tok.kind == "punct" and tok.text in SPLIT_PUNCTUATION:
            if current:
                segments.append(Segment(tuple(current), connective))
                current = []
                connective = ""
            pending = "" if tok.text in ".!?" else pending
            i += 1
            continue
        matched = 0
        if i not in blocked and tok.kind == "word":
            for length in range(min(_MAX_CONNECTIVE, n - i), 0, -1):
                words = tuple(t.text for t in tokens[i : i + length])
                if words in _CONNECTIVE_WORDS and not blocked.intersection(range(i, i + length)):
                    matched = length
                    break
        if matched:
            if current:
                segments.append(Segment(tuple(current), connective))
                current = []
                connective = ""
            pending = " ".join(t.text for t in tokens[i : i + matched])
            i += matched
            continue
        if not current:
            connective = pending
            pending = ""
        current.append(tok)
        i += 1
    if current:
        segments.append(Segment(tuple(current), connective))
    return segments
