"""A correction's negated part: what the user says they do *not* mean, taken out before the grammar reads.

A correction names what is not wanted and then what is ("Not X — Y", "not X but Y", "I didn't mean X.
I meant Y.", "Y rather than X", "instead of X, Y", "Y, not X"). The negated part is no request: it
yields no record (reading it as a refusal turned "not slower" into *faster*), and the positive part is
read as if it stood alone. The words of the negated part are taken out of the tokens; its objects are
still named (a pronoun in the positive part may refer to them: "not above the laptop — around it").

- **a leading "not"**: a clause opening with "not" whose part runs to a dash, a colon, a semicolon, a
  comma or "but", and is followed by the positive part in the same sentence ("Not a sine wave — a
  zigzag", "Not the start: the goal", "not slower but faster"); words that only mark the positive part
  go with it ("— I mean ...", "— just ...", "— only ...", "but rather ...");
- **"not X but Y" inside a clause**: "go not left but up", "slow down not near the X but near the Y";
- **a trailing "not"**: ", not X" after a request of the same sentence ("go slower, not faster", "stay
  away from the vase, not the mug"); a trailing place refused ("go over the laptop, not near it") is a
  refusal of being there, read as before;
- **a scope refused, not the change** ("Not slower everywhere — only after passing the X"): when the
  negated part is a change and a word of the whole path ("everywhere", "overall", "all the time"), the
  change is kept and only the scope goes: "slower after passing the X";
- **"I didn't mean X"** ("I don't mean X", "I never meant X", "I didn't say / ask for X"), to the end of
  its sentence or its correction boundary; "I mean", "I meant", "what I mean is" opening a part only
  mark it and go; "that's not what I meant" asks nothing;
- **"rather than X" / "instead of X"**, to the next punctuation mark or connective ("go over the table
  rather than around it", "instead of slowing down, stop near the X");
- **"no" + a pattern** in a correction ("no zigzag — a sine");
- **an observation of the motion as it is**: "I noticed it goes really fast around the corners, so ...",
  "I can see the arm dips near the X, ..." says what the path does now, never what to do: the statement
  goes, up to a condition it has ("I noticed the arm struggles | when it's going uphill, so maybe it
  could slow down there": the condition stays for the request after it).

Left alone: "not too / so / only / just / even / at all / to ..." (a request of its own), a refusal of
the space over an object ("not over the X", "instead of flying over it": that *is* a ``not_over``), and
a "not" after a verb or an auxiliary ("do not go near", "must not exceed"). A negated part with no
positive part in its sentence ("Not slower near the vase.") is reported with :data:`NEGATED_ONLY` when it
is a change word (no record, never its opposite); a refused place ("not near the X") keeps its reading.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import NamedTuple

from gelato.language.edit_words import NOT_OVER
from gelato.language.lexicon import CONNECTIVES
from gelato.language.tokens import Token

__all__ = ["NEGATED_ONLY", "Refused", "take_corrections"]

_ObjectWords = Callable[[Sequence[str]], set[int]]

NEGATED_ONLY = (
    "this only says what is not wanted; no change was made for it (say what to do instead, e.g. "
    "'go faster' rather than 'not slower')"
)

# fmt: off
#: marks that end a sentence (a correction's parts are in one sentence)
_SENTENCE_END = frozenset([".", "!", "?"])
#: marks after which a correction's positive part begins
_BOUNDARIES = frozenset(["—", ":", ";", ","])
#: words after "not" that make it a request of its own ("not too fast", "not only ... but also")
_NOT_A_CORRECTION = frozenset(["too", "so", "only", "just", "merely", "simply", "even", "at", "to", "ever",
                               "yet", "until", "till", "much", "very", "quite", "that", "any", "exceed",
                               "exceeding", "below", "under", "beneath", "beyond", "past", "within"])
#: words that only mark a correction's positive part ("— I mean ...", "— just ...", "but rather ...")
_POSITIVE_MARKS = (("what", "i", "meant", "was"), ("what", "i", "mean", "is"), ("what", "i", "want", "is"),
                   ("i", "meant"), ("i", "mean"), ("i'd", "meant"), ("but", "rather"), ("but", "instead"),
                   ("but",), ("rather",), ("instead",), ("just",), ("only",), ("simply",))
#: words opening a correction, with a comma after them, that ask nothing ("No, not closer — farther")
_INTERJECTIONS = frozenset(["no", "nope", "oops", "whoops", "sorry", "wait", "actually", "correction", "oh"])
#: words that only mark what was meant, opening a part ("I meant: ...", "What I said was ...")
_MARKS = (("what", "i", "meant", "was"), ("what", "i", "mean", "is"), ("what", "i", "said", "was"),
          ("i", "meant"), ("i", "mean"), ("i", "said"))
#: words after which "not" negates a verb, never a part of a correction ("do not go", "must not exceed")
_AUXILIARIES = frozenset(["do", "does", "did", "must", "should", "can", "could", "will", "would", "may",
                          "might", "shall", "need", "needs", "have", "has", "had", "to", "please", "and",
                          "or", "if", "whether", "why", "ought", "better"])
#: "I noticed (that) <the motion> ...": what the path does now
_NOTICING = (("i", "noticed"), ("i've", "noticed"), ("i", "have", "noticed"), ("i", "notice"), ("i", "see"),
             ("i", "can", "see"), ("i", "saw"), ("i've", "seen"), ("i", "have", "seen"), ("we", "noticed"),
             ("we've", "noticed"), ("i", "observed"), ("i've", "observed"))
_MOTIONS = (("it",), ("it's",), ("the", "arm"), ("the", "robot"), ("the", "path"), ("the", "gripper"),
            ("the", "motion"), ("the", "trajectory"), ("the", "tool"), ("the", "hand"), ("your", "arm"),
            ("the", "robot", "arm"), ("the", "movement"))
_ENDS_OBSERVATION = frozenset(["when", "whenever", "while", "where", "wherever", "if", "once", "as", "so",
                               "but", "and", "because", "since"])
#: "I didn't mean X" and its kin: what the user says was not meant
_NOT_MEANT = (("i", "didn't", "mean"), ("i", "did", "not", "mean"), ("i", "don't", "mean"),
              ("i", "do", "not", "mean"), ("i", "never", "meant"), ("i", "didn't", "say"),
              ("i", "did", "not", "say"), ("i", "never", "said"), ("i", "didn't", "ask", "for"),
              ("i", "did", "not", "ask", "for"), ("i", "never", "asked", "for"), ("i", "wasn't", "asking",
                                                                                 "for"))
#: sentences that only say a reading was wrong ("that's not what I meant")
_NOT_WHAT = (("that's", "not", "what", "i"), ("that", "is", "not", "what", "i"),
             ("that", "isn't", "what", "i"), ("not", "what", "i"))
#: "rather than X", "instead of X": X is refused
_CONTRASTS = (("rather", "than"), ("instead", "of"))
#: words of the whole path: a change refused "everywhere" is refused only there
_SCOPES = (("everywhere",), ("overall",), ("globally",), ("throughout",), ("in", "general"),
           ("all", "the", "time"), ("all", "the", "way"), ("the", "whole", "way"), ("the", "whole", "time"),
           ("along", "the", "whole", "path"), ("on", "the", "whole", "path"), ("over", "the", "whole",
                                                                              "path"),
           ("everywhere", "else"), ("across", "the", "board"), ("in", "all", "places"))
#: change words that may be kept when only their scope is refused
_CHANGES = frozenset(["slower", "faster", "quicker", "more", "slowly", "quickly", "fast", "slow"])
#: words of a speed change: a place refused after one is its exception ("go faster, but not near X")
_SPEED_CHANGES = frozenset(["slower", "faster", "quicker", "slowly", "quickly", "speed", "accelerate",
                            "decelerate", "slow", "hurry"])
_MOVING = frozenset(["go", "fly", "pass", "move", "travel", "cross", "be", "get", "come"])
_OVER = frozenset(["over", "above", "across", "overhead"])
_CONNECTIVE_WORDS = frozenset(c for c in CONNECTIVES if " " not in c)
#: the first words of a refusal of the space over an object ("not over", "instead of going over")
_OVER_REFUSALS = frozenset(tuple(p.split()) for p in NOT_OVER)
_PATTERN_WORDS = frozenset(["zigzag", "zigzags", "zig", "sine", "sinusoid", "sinusoidal", "wave", "waves",
                            "wiggle", "wiggles", "wobble", "wobbles", "weave", "weaving", "oscillation",
                            "oscillations", "undulation", "undulations", "serpentine", "slalom", "pattern"])
#: words of a place: "go over the laptop, not near it" refuses being near it (a change of its own)
_PLACES = frozenset(["near", "nearby", "close", "next", "beside", "by", "around", "over", "above", "under",
                     "below", "beneath", "underneath", "inside", "into", "through", "across", "onto", "along",
                     "behind", "within", "anywhere", "in", "on"])
#: change words a negated part alone may be: reported, never read as their opposite
_CHANGE_WORDS = frozenset(["slower", "faster", "quicker", "closer", "farther", "further", "nearer",
                           "higher", "lower", "left", "right", "up", "down", "forward", "forwards",
                           "backward", "backwards", "a", "an", "the"])
# fmt: on


@dataclass(frozen=True)
class Refused:
    """A negated part taken out: its tokens (their objects are still named) and whether it is reported."""

    tokens: tuple[Token, ...]
    reported: bool = False

    @property
    def start(self) -> int:
        return self.tokens[0].start

    @property
    def end(self) -> int:
        return self.tokens[-1].end


def _words(tokens: Sequence[Token]) -> list[str]:
    return [t.text for t in tokens]


def _opens(tokens: Sequence[Token], k: int) -> bool:
    """Does a clause open at ``tokens[k]`` (the start, or after a punctuation mark or a connective)?"""
    if k == 0:
        return True
    before = tokens[k - 1]
    return (before.kind == "punct" and before.text != "%") or before.text in ("but", "and")


def _starts_with(words: Sequence[str], k: int, phrases: Sequence[tuple[str, ...]]) -> int:
    """The length of the first of ``phrases`` at ``words[k]``, or 0."""
    return next((len(p) for p in phrases if tuple(words[k : k + len(p)]) == p), 0)


def _part_end(tokens: Sequence[Token], k: int) -> int:
    """Where the part from ``tokens[k]`` ends: the next punctuation mark or "but" (index)."""
    j = k
    while j < len(tokens):
        t = tokens[j]
        if (t.kind == "punct" and t.text != "%") or t.text == "but":
            return j
        j += 1
    return j


def _sentence_end(tokens: Sequence[Token], k: int) -> int:
    j = k
    while j < len(tokens) and not (tokens[j].kind == "punct" and tokens[j].text in _SENTENCE_END):
        j += 1
    return j


def _positive_start(tokens: Sequence[Token], j: int) -> int:
    """The first word of the positive part after a boundary at ``tokens[j]`` (its marks skipped)."""
    words = _words(tokens)
    k = j
    while k < len(tokens):
        if tokens[k].kind == "punct" and tokens[k].text in _BOUNDARIES:
            k += 1
            continue
        n = _starts_with(words, k, _POSITIVE_MARKS)
        if not n:
            return k
        k += n
    return k


def _refuses_over(words: Sequence[str], k: int) -> bool:
    """Is ``words[k:]`` a refusal of the space over an object ("not over it", "instead of flying over")?"""
    if any(tuple(words[k : k + len(p)]) == p for p in _OVER_REFUSALS):
        return True
    j = k + (2 if _starts_with(words, k, _CONTRASTS) else 1)
    if j < len(words) and (words[j].endswith("ing") or words[j] in _MOVING):  # "instead of flying over"
        j += 1
    if j < len(words) and words[j] in ("directly", "right", "straight"):
        j += 1
    return j < len(words) and words[j] in _OVER


def _scope_kept(tokens: Sequence[Token], k: int, j: int) -> tuple[Token, ...]:
    """The change of a negated part that only refuses its scope ("not slower everywhere": "slower")."""
    words = _words(tokens[k + 1 : j])
    for i in range(1, len(words)):
        n = _starts_with(words, i, _SCOPES)
        if n and i + n == len(words) and all(w in _CHANGES for w in words[:i]):
            return tuple(tokens[k + 1 : k + 1 + i])
    return ()


class _Cut(NamedTuple):
    """A negated part found at a word: where it ends, where the kept words resume, the words kept in its
    place (a change whose scope only was refused), whether it is reported, and whether the commas around
    it go with it."""

    end: int
    resume: int
    kept: tuple[Token, ...] = ()
    reported: bool = False
    parenthetical: bool = False


def _leading_not(tokens: list[Token], k: int, words: list[str]) -> _Cut | None:
    """A negated part "not X" (or "no" + a pattern) opening a clause at ``tokens[k]``."""
    opener = words[k] == "not" or (words[k] == "no" and k + 1 < len(words) and words[k + 1] in _PATTERN_WORDS)
    if not opener or not _opens(tokens, k) or k + 1 >= len(words):
        return None
    if words[k + 1] in _NOT_A_CORRECTION or _refuses_over(words, k):
        return None
    j = _part_end(tokens, k + 1)
    if j == k + 1 or "than" in words[k:j]:  # "not closer than 10 cm": a bound
        return None
    end = _sentence_end(tokens, k)
    after = _positive_start(tokens, j)
    before = k > 0 and not (tokens[k - 1].kind == "punct" and tokens[k - 1].text in _SENTENCE_END)
    trailing = before and tokens[k - 1].text in (",", "—", ";", "but", "and")
    refuses_place = words[k + 1] in _PLACES  # "go over the laptop, not near it": a refusal of its own
    if trailing and not refuses_place:  # "go slower, not faster"
        return _Cut(j, j, parenthetical=True)
    scoped = _speed_change_before(tokens, words, k) if trailing else None
    if scoped is not None:  # a place refused after a speed change scopes the change, it is no distance:
        # "slow down near the X, not near the Y" only contrasts; "go faster, but not near the X" is an
        # exception no record can hold, so it is reported
        return _Cut(j, j, reported=not scoped, parenthetical=scoped)
    coordinated = after < len(words) and words[after] in _CONNECTIVE_WORDS and words[after] != "but"
    if after < end and not coordinated and not trailing:  # "Not X — Y": the positive part follows
        return _Cut(j, after, _scope_kept(tokens, k, j), parenthetical=True)
    alone = words[k + 1] in _CHANGE_WORDS or words[k] == "no"
    return _Cut(j, j, reported=True) if alone and j == end else None


def _speed_change_before(tokens: list[Token], words: list[str], k: int) -> bool | None:
    """Whether the sentence before ``tokens[k]`` holds a speed change (None: it does not), and whether
    that change names a place of its own."""
    start = k
    while start > 0 and not (tokens[start - 1].kind == "punct" and tokens[start - 1].text in _SENTENCE_END):
        start -= 1
    before = words[start:k]
    if not any(w in _SPEED_CHANGES for w in before):
        return None
    return any(w in _PLACES for w in before)


def _not_meant(tokens: list[Token], k: int, words: list[str]) -> _Cut | None:
    """ "I didn't mean X" (or "that's not what I meant") opening a clause at ``tokens[k]``."""
    if not _opens(tokens, k):
        return None
    if _starts_with(words, k, _NOT_WHAT):
        end = _sentence_end(tokens, k)
        return _Cut(end, end)
    n = _starts_with(words, k, _NOT_MEANT)
    if not n:
        return None
    j = _part_end(tokens, k + n)
    return _Cut(j, _positive_start(tokens, j))


def _not_but(tokens: list[Token], k: int, words: list[str]) -> _Cut | None:
    """ "go not left but up", "slow down not near the X but near the Y": "not X but" inside a clause."""
    if words[k] != "not" or _opens(tokens, k) or words[k - 1] in _AUXILIARIES or k + 1 >= len(words):
        return None
    if words[k + 1] in _NOT_A_CORRECTION or _refuses_over(words, k):
        return None
    j = k + 1
    while j < len(tokens) and words[j] != "but":
        if tokens[j].kind == "punct" and tokens[j].text not in (",", "%"):
            return None
        j += 1
    if j + 1 >= len(tokens) or words[j + 1] in ("also", "too", "as"):
        return None
    return _Cut(j - (tokens[j - 1].text == ","), j + 1)


def _observation(tokens: list[Token], k: int, words: list[str]) -> _Cut | None:
    """ "I noticed it goes really fast around the corners": the statement, up to a condition it has,
    "so", "but" or a punctuation mark."""
    if not _opens(tokens, k) or not (n := _starts_with(words, k, _NOTICING)):
        return None
    s = k + n + (k + n < len(words) and words[k + n] == "that")
    subject = _starts_with(words, s, _MOTIONS)
    if not subject:
        return None
    j = s + subject
    while j < len(tokens) and not (tokens[j].kind == "punct" and tokens[j].text != "%"):
        if words[j] in _ENDS_OBSERVATION:
            break
        j += 1
    return _Cut(j, j)


def _contrast(tokens: list[Token], k: int, words: list[str]) -> _Cut | None:
    """ "rather than X" / "instead of X" at ``tokens[k]``, X to the next punctuation mark or connective
    (after a request, a verb or a change refused stops before a place or an amount: "slow down rather
    than stopping | near the X")."""
    if not _starts_with(words, k, _CONTRASTS) or _refuses_over(words, k):
        return None
    j = k + 2
    doing = not _opens(tokens, k) and (
        words[j] in _CHANGE_WORDS - {"a", "an", "the"} or (len(words[j]) > 4 and words[j].endswith("ing"))
    )
    while j < len(tokens) and not (tokens[j].kind == "punct" and tokens[j].text != "%"):
        if words[j] in _CONNECTIVE_WORDS and j > k + 2:
            break
        if doing and j > k + 2 and (words[j] in _PLACES or words[j] == "by" or tokens[j].kind == "num"):
            break
        j += 1
    return _Cut(j, j, parenthetical=True) if j > k + 2 else None


#: the readers of negated parts, tried in this order at each word
_READERS = (_leading_not, _not_meant, _not_but, _observation, _contrast)
#: the words a negated part may start with (any other word is passed at once)
_OPENERS = frozenset(["not", "no", "i", "that's", "that", "we", "we've", "i've", "rather", "instead"])


def _not_only(tokens: list[Token], k: int, words: list[str]) -> int:
    """ "not only X but (also) Y": both are asked; how many words of "not only" go (0 if none)."""
    if words[k] != "not" or k + 1 >= len(words) or words[k + 1] not in ("only", "just", "merely", "simply"):
        return 0
    end = _sentence_end(tokens, k)
    return 2 if "but" in words[k + 2 : end] else 0


def _marks(tokens: list[Token], k: int, words: list[str]) -> int:
    """ "I mean", "I meant", "what I mean is", "No," opening a part: how many words only mark it (0 if
    none)."""
    if not _opens(tokens, k):
        return 0
    if words[k] in _INTERJECTIONS and k + 1 < len(tokens) and tokens[k + 1].text in (",", "—", "!"):
        return 2  # "No, not closer — farther", "Sorry, I meant ..."
    n = _starts_with(words, k, _MARKS)
    if n and k + n < len(words) and words[k + n] == "that":
        n += 1
    return n if n and k + n < len(words) else 0


def _parenthetical(out: list[Token], tokens: Sequence[Token], k: int) -> int:
    """Where to go on after a negated part that ends at ``tokens[k]``: a part between two commas ("go over
    the table, rather than around it, with 5 cm of room") takes both with it, so the words around it are
    one clause again."""
    if out and out[-1].text == "," and k < len(tokens) and tokens[k].text == ",":
        out.pop()
        return k + 1
    return k


def take_corrections(
    tokens: Sequence[Token], object_words: _ObjectWords
) -> tuple[list[Token], list[Refused]]:
    """The tokens without the negated parts of corrections, and those parts (see the module docstring)."""
    out: list[Token] = []
    refused: list[Refused] = []
    toks = list(tokens)
    words = _words(toks)
    taken = object_words(words)
    k = 0
    while k < len(toks):
        candidate = k not in taken and words[k] in _OPENERS
        cut = next((c for read in _READERS if (c := read(toks, k, words))), None) if candidate else None
        if cut is not None:
            refused.append(Refused(tuple(toks[k : cut.end]), cut.reported))
            out += cut.kept
            k = _parenthetical(out, toks, cut.resume) if cut.parenthetical else cut.resume
            continue
        n = 0 if k in taken else _marks(toks, k, words) or _not_only(toks, k, words)
        if n:
            k += n
            continue
        out.append(toks[k])
        k += 1
    return out, refused
