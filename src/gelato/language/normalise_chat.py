"""Chat wording rewritten to plain words, before every other rule of :mod:`.normalise`.

- **chat fillers**: "lol", "haha", "thx", "umm", "kinda", "sorta", "basically", "idk" carry no
  constraint and are dropped; "sooo" is "so", "gonna" / "wanna" are "going to" / "want to";
- **chat spellings of pronouns**: "u" -> "you", "em" -> "them", "ur" -> "your" before a noun and "you
  are" before anything else ("once ur really close" -> "once you are really close");
- **a hedging "like" before an amount**: "lower than *like* 85 cm", "go *like* twice as fast" ->
  "lower than 85 cm" (a "like" that is no amount's stays: "wiggle like a sine wave");
- **the robot by its abbreviations**: "EE", "eef", "tcp" -> "the gripper" ("could the EE back off").

No rule touches a word of a scene object.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence

from gelato.language.amounts import LENGTH_UNITS_M, NUMBER_WORDS
from gelato.language.tokens import Token

__all__ = ["CHAT_RULES"]

_ObjectWords = Callable[[Sequence[str]], set[int]]

# fmt: off
#: chat words that carry nothing
_DROPPED = frozenset(["lol", "lmao", "haha", "hahaha", "hehe", "thx", "thnx", "ty", "umm", "um", "uh", "uhh",
                      "ummm", "hmm", "kinda", "sorta", "basically", "idk", "tbh"])
#: chat spellings and their words
_SPELLED = {"u": ("you",), "em": ("them",), "gonna": ("going", "to"), "wanna": ("want", "to"),
            "lil": ("little",), "pls": ("please",), "plz": ("please",), "theres": ("there's",)}
#: the robot by its abbreviations
_ROBOT = frozenset(["ee", "eef", "tcp"])
_DETERMINERS = frozenset(["the", "your", "my", "its", "our", "this", "that"])
#: nouns after which "ur" is "your" ("ur path", "ur x coordinate")
_YOUR_NOUNS = frozenset(["path", "trajectory", "route", "motion", "speed", "pace", "velocity", "arm",
                         "gripper", "hand", "tool", "x", "y", "z", "height", "end", "goal", "way", "own",
                         "ee", "eef", "tcp", "movement", "corners", "turns", "whole"])
#: words that open an amount after a hedging "like" ("like 85 cm", "like a foot", "like twice as fast")
_AMOUNT_OPENERS = frozenset(["half", "twice", "double", "triple", "thrice", "~", "about"])
# fmt: on
_SO = re.compile(r"^so{3,}$")


def _word(text: str, like: Token) -> Token:
    return Token(text, like.start, like.end, "word")


def _is_amount(tokens: Sequence[Token], k: int) -> bool:
    if k >= len(tokens):
        return False
    t = tokens[k]
    if t.text in ("a", "an"):  # "like a foot", not "like a snake"
        return k + 1 < len(tokens) and tokens[k + 1].text in LENGTH_UNITS_M
    return t.kind == "num" or t.text in NUMBER_WORDS or t.text in _AMOUNT_OPENERS


def _chat(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """The chat words of the module docstring rewritten."""
    words = [t.text for t in tokens]
    if not any(w in _DROPPED or w in _SPELLED or w in _ROBOT or w in ("ur", "like") or _SO.match(w)
               for w in words):  # fmt: skip
        return tokens
    named = object_words(words)
    out: list[Token] = []
    for k, t in enumerate(tokens):
        w = t.text
        if k in named or t.kind != "word":
            out.append(t)
        elif w in _DROPPED:
            continue
        elif _SO.match(w):
            out.append(_word("so", t))
        elif w in _SPELLED:
            out.extend(_word(s, t) for s in _SPELLED[w])
        elif w == "ur":
            nxt = words[k + 1] if k + 1 < len(words) else ""
            out.extend(_word(s, t) for s in (("your",) if nxt in _YOUR_NOUNS else ("you", "are")))
        elif w in _ROBOT:
            if not (out and out[-1].text in _DETERMINERS):
                out.append(_word("the", t))
            out.append(_word("gripper", t))
        elif w == "like" and _is_amount(tokens, k + 1) and k > 0 and words[k - 1] not in ("looks", "look"):
            continue
        else:
            out.append(t)
    return out


CHAT_RULES = (_chat,)
