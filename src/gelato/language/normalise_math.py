"""Math notation, wishes and negations no type expresses, rewritten before the grammar reads them (rules
of :mod:`.normalise`, run after the reasons of :mod:`.normalise_reasons`).

- **a speed scaled in notation**: "v *= 0.5", "speed *= 1.5" -> "0.5 times the speed";
- **a signed speed change**: "Δv = +0.05 m/s", "dv = -3 cm/s" -> "0.05 m/s faster", "3 cm/s slower";
- **a constant acceleration said as "a = const = A"**: "constant acceleration of A";
- **a distance in notation**: "dist to the X ≤ N", "distance from the X <= N" -> "within N of the X";
  "... ≥ N" -> "at least N from the X";
- **a pattern's count**: "n = 3" in a sentence with a pattern -> "3 periods";
- **"over the whole path"**: "along the whole path" ("over" there is no direction);
- **wishes**: "It would be nice if it ...", "I'd love it if it ...", "Ideally it would ...", "I'd rather
  it ..." -> the request itself, a past tense read as the verb ("rounded the corners" -> "round the
  corners"); "I'd rather it didn't ..." -> "don't ...";
- **"at no point" / "at no time" / "under no circumstances"**: "never";
- **an opening "Quick,"**: an interjection, not a speed;
- **what no type expresses, kept from being read as its opposite**: a negated change of speed or a negated
  sideways move ("don't slow down near X", "don't go left") and a speed cap ("max vel 0.2 m/s": a cap is
  no constant speed) become one unknown word, reported unsupported.

No rule touches a word of a scene object.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from gelato.language.amounts import find_amounts
from gelato.language.spelling import parser_words
from gelato.language.tokens import Token

__all__ = ["MATH_RULES"]

_ObjectWords = Callable[[Sequence[str]], set[int]]

# fmt: off
_SPEED_SYMBOLS = frozenset(["v", "vel", "speed", "velocity"])
_DELTAS = frozenset(["δv", "dv", "delta"])
_DISTANCES = frozenset(["dist", "distance", "d"])
_PATTERNS = frozenset(["zigzag", "sine", "wave", "wiggle", "weave", "oscillation", "pattern"])
_WHOLE = frozenset(["whole", "entire", "full"])
_WISHES = (("it", "would", "be", "nice", "if"), ("it'd", "be", "nice", "if"),
           ("it", "would", "be", "great", "if"), ("it'd", "be", "great", "if"),
           ("it", "would", "be", "good", "if"), ("it", "would", "be", "better", "if"),
           ("i'd", "love", "it", "if"), ("i'd", "like", "it", "if"), ("i", "would", "love", "it", "if"),
           ("i'd", "prefer", "it", "if"), ("i'd", "rather"), ("i", "would", "rather"), ("ideally",),
           ("i", "wish"))
_WISH_SUBJECTS = frozenset(["it", "you", "the robot", "the arm", "the path"])
_NEVER = (("at", "no", "point"), ("at", "no", "time"), ("under", "no", "circumstances"), ("in", "no", "case"))
_NEGATIONS = frozenset(["don't", "dont", "do not", "never", "didn't", "doesn't"])
_SPEED_CHANGES = (("slow", "down"), ("speed", "up"), ("go", "faster"), ("go", "slower"), ("accelerate",),
                  ("decelerate",), ("slow",), ("go", "quicker"))
_SIDEWAYS = frozenset(["left", "right", "forward", "forwards", "backward", "backwards", "back"])
_CAPS = frozenset(["max", "maximum", "cap", "capped"])  #: not "top speed": a profile's cruise
_UNKNOWN = "unexpressed"  #: a word no table knows: its clause is reported
# fmt: on


def _word(text: str, tokens: Sequence[Token], kind: str = "word") -> Token:
    return Token(text, tokens[0].start, tokens[-1].end, kind)


def _at(words: Sequence[str], k: int, phrase: Sequence[str]) -> bool:
    return tuple(words[k : k + len(phrase)]) == tuple(phrase)


def _notation(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "v *= 0.5" -> "0.5 times the speed"; "Δv = -0.05 m/s" -> "0.05 m/s slower"; "a = const =" ->
    "constant acceleration of"; "n = 3" beside a pattern -> "3 periods"."""
    words = [t.text for t in tokens]
    if "*=" not in words and "=" not in words:
        return tokens
    pattern = bool(_PATTERNS.intersection(words))
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        w, nxt = words[k], words[k + 1 : k + 3]
        if w in _SPEED_SYMBOLS and nxt[:1] == ["*="] and k + 2 < len(tokens) and tokens[k + 2].kind == "num":
            out += [tokens[k + 2], _word("times", tokens[k : k + 2]), _word("the", tokens[k : k + 2]),
                    _word("speed", tokens[k : k + 2])]  # fmt: skip
            k += 3
            continue
        if w in _DELTAS and nxt[:1] == ["="]:
            j = k + 2 + (1 if words[k + 2 : k + 3] == ["+"] else 0)
            amount = next((a for a in find_amounts(words[j:]) if a.start == 0 and a.kind == "speed"), None)
            if amount is not None and tokens[j].kind == "num":
                number = tokens[j].text
                sign = "slower" if number.startswith("-") else "faster"
                out += [replace_text(tokens[j], number.lstrip("-")), *tokens[j + 1 : j + amount.end]]
                out.append(_word(sign, tokens[k : k + 2]))
                k = j + amount.end
                continue
        if w == "a" and words[k + 1 : k + 4] == ["=", "const", "="]:
            span = tokens[k : k + 4]
            out += [_word("constant", span), _word("acceleration", span), _word("of", span)]
            k += 4
            continue
        if w == "n" and pattern and nxt[:1] == ["="] and k + 2 < len(tokens) and tokens[k + 2].kind == "num":
            out += [tokens[k + 2], _word("periods", tokens[k : k + 2])]
            k += 3
            continue
        out.append(tokens[k])
        k += 1
    return out


def replace_text(token: Token, text: str) -> Token:
    return Token(text, token.start, token.end, token.kind)


def _distances(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "dist to the monitor ≤ 6 cm" -> "within 6 cm of the monitor"."""
    words = [t.text for t in tokens]
    if not {"<=", ">="}.intersection(words) or not _DISTANCES.intersection(words):
        return tokens
    for k, w in enumerate(words):
        if w not in _DISTANCES or words[k + 1 : k + 2] not in (["to"], ["from"]):
            continue
        sign = next((j for j in range(k + 2, min(k + 8, len(words))) if words[j] in ("<=", ">=")), None)
        if sign is None:
            continue
        amount = next(
            (a for a in find_amounts(words[sign + 1 :]) if a.start == 0 and a.kind == "length"), None
        )
        if amount is None:
            continue
        place, end = tokens[k + 2 : sign], sign + 1 + amount.end
        said = tokens[sign + 1 : end]
        if words[sign] == "<=":
            made = [_word("within", tokens[k : k + 2]), *said, _word("of", tokens[sign : sign + 1]), *place]
        else:
            made = [_word("at", tokens[k : k + 2]), _word("least", tokens[k : k + 2]), *said,
                    _word("from", tokens[sign : sign + 1]), *place]  # fmt: skip
        return [*tokens[:k], *made, *_distances(tokens[end:], object_words)]
    return tokens


def _past_as_verb(word: str) -> str:
    """ "rounded" -> "round", "smoothed" -> "smooth", "slowed" stays (the tables know it)."""
    known = parser_words()
    if word in known or not word.endswith("ed"):
        return word
    for stem in (word[:-2], word[:-1], word[:-3]):
        if stem in known:
            return stem
    return word


def _wishes(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "It would be nice if it rounded the corners" -> "round the corners"; "I'd rather it didn't fly
    over the X" -> "don't fly over the X"."""
    words = [t.text for t in tokens]
    for k in range(len(words)):
        if k and words[k - 1] not in (".", "!", "?", ";", ",", "—"):
            continue
        wish = next((w for w in _WISHES if _at(words, k, w)), None)
        if wish is None:
            continue
        j = k + len(wish) + (1 if words[k + len(wish) : k + len(wish) + 1] == [","] else 0)
        subject = next((s.split() for s in _WISH_SUBJECTS if _at(words, j, s.split())), None)
        if subject is None:
            continue
        j += len(subject)
        if words[j : j + 1] in (["would"], ["could"], ["should"]):
            j += 1
        rest = tokens[j:]
        if words[j : j + 1] in (["didn't"], ["wouldn't"]):
            rest = [replace_text(tokens[j], "don't"), *tokens[j + 1 :]]
        elif rest:
            rest = [replace_text(rest[0], _past_as_verb(rest[0].text)), *rest[1:]]
        return [*tokens[:k], *rest]
    return tokens


def _phrases(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "at no point" -> "never"; "over the whole path" -> "along the whole path"; "Quick," opening -> ""."""
    words = [t.text for t in tokens]
    taken = object_words(words)
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        never = next((n for n in _NEVER if _at(words, k, n)), None)
        inverted = never is not None and words[k + len(never) : k + len(never) + 1][0:1] in (
            ["must"],
            ["should"],
            ["shall"],
            ["may"],
            ["can"],
            ["will"],
            ["is"],
            ["does"],
            ["do"],
        )
        if (
            never and k not in taken and not inverted
        ):  # "at no point must it ...": the rules of normalise_spec
            out.append(_word("never", tokens[k : k + len(never)]))
            k += len(never)
            continue
        if (
            words[k] == "over"
            and words[k + 1 : k + 2] == ["the"]
            and words[k + 2 : k + 3]
            and (words[k + 2] in _WHOLE)
        ):
            out.append(replace_text(tokens[k], "along"))
            k += 1
            continue
        if words[k] == "quick" and words[k + 1 : k + 2] == [","] and (k == 0 or words[k - 1] in ".!?;"):
            k += 2
            continue
        out.append(tokens[k])
        k += 1
    return out


def _unexpressed(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "don't slow down near X", "don't go left", "max vel 0.2 m/s" -> one unknown word each."""
    words = [t.text for t in tokens]
    for k, w in enumerate(words):
        n = 0
        if w in _NEGATIONS or (w == "do" and words[k + 1 : k + 2] == ["not"]):
            j = k + (2 if w == "do" else 1)
            change = next((c for c in _SPEED_CHANGES if _at(words, j, c)), None)
            if change and words[j + len(change) : j + len(change) + 1] != ["than"]:
                n = j - k + len(change)
            elif (
                words[j : j + 1] in (["go"], ["move"]) and words[j + 1 : j + 2] and words[j + 1] in _SIDEWAYS
            ):
                n = j - k + 2
        elif w in _CAPS and words[k + 1 : k + 2] and words[k + 1] in _SPEED_SYMBOLS:
            amount = next(
                (a for a in find_amounts(words[k + 2 :]) if a.start == 0 and a.kind == "speed"), None
            )
            n = 2 + amount.end if amount is not None else 0
        if n:  # the rest of its clause goes with it ("near X" is not a distance of its own)
            n = next((j for j in range(k + n, len(tokens)) if tokens[j].kind == "punct"), len(tokens)) - k
            return [
                *tokens[:k],
                _word(_UNKNOWN, tokens[k : k + n]),
                *_unexpressed(tokens[k + n :], object_words),
            ]
    return tokens


_Rule = Callable[[list[Token], _ObjectWords], list[Token]]
#: the rules in the order they run
MATH_RULES: tuple[_Rule, ...] = (_notation, _distances, _wishes, _phrases, _unexpressed)
