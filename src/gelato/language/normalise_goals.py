"""Constructions of goal descriptions and non-native English, rewritten before the grammar reads them.

The sixth held-out set's families (rules run after those of :mod:`.normalise_edits`; no rule touches a
word of a scene object):

- **a negative subject**: "nothing should pass over the X", "no part of the arm may go near the X", "none
  of the path must ..." -> "the arm should not ...": the refusal is the subject's ("nothing ever
  passes over the X" -> "the arm never passes ..."; "nothing over the X" -> "the arm never be over the X");
- **"ever" inside a refusal**: "I don't want it to ever be over the X" -> "... to be over the X"; "never
  must / should" (the order of other languages) -> "must never";
- **"has no business" + -ing**: "the arm has no business going past 0.7 m" -> "the arm should never be
  going ...";
- **"there should be no / shouldn't be any" + a noun**: "there shouldn't be any corner sharper than 45
  degrees" -> "avoid corner sharper than 45 degrees" (a goal said as what must not exist);
- **a refusal to go on beyond a place**: "the path shouldn't continue beyond the X", "it must not carry on
  past the X" -> "don't continue past the X" (a stop there);
- **"to" + a verb after "after / before / when"**: "after to pass the X" -> "after passing the X";
- **"to" before up / down after a verb of moving**: "going to down" -> "going down";
- **"of" for "by"**: "slower of 20 mm/s", "reduce the velocity of 40 percent" -> "... by ...": only after
  a comparative, or after a speed named as the object of a verb of change ("keep a speed of 0.2 m/s"
  stays a speed); "please" inside a clause ("reduce please the speed") is dropped;
- **"more" + a plain adjective of turning + "than"**: "more strong / more sharp / more tight than 60
  degrees" -> "sharper than ...";
- **a sign after the turns**: "turns >45°", "corners > 30 degrees" -> "turns sharper than ...";
- **"amp" after a length**: "1cm amp" -> "1 cm amplitude".
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from gelato.language.amounts import find_amounts
from gelato.language.morphology import inflections
from gelato.language.tokens import Token

__all__ = ["GOAL_RULES"]

_ObjectWords = Callable[[Sequence[str]], set[int]]

# fmt: off
_MODALS = frozenset(["should", "must", "may", "can", "shall", "will", "would", "could", "might"])
#: the robot or its path, after "no part of" / "none of" ("no part of the arm", "none of the path")
_WHOLES = frozenset(["path", "arm", "trajectory", "gripper", "robot", "motion", "route", "hand", "tool",
                     "move", "movement"])
#: words before which a clause starts (a negative subject opens its clause)
_OPENERS = frozenset([",", ";", ":", ".", "!", "?", "and", "but", "so", "also", "then", "that"])
_NEGATIVE_MODALS = {("shouldn't",): 1, ("should", "not"): 2, ("mustn't",): 1, ("must", "not"): 2,
                    ("can't",): 1, ("cannot",): 1, ("can", "not"): 2}
_GOING_ON = frozenset(["continue", "proceed", "travel", "go", "run", "keep", "carry"])
_BEYOND = frozenset(["beyond", "past"])
_COMPARATIVES = frozenset(["slower", "faster", "quicker", "higher", "lower", "closer", "farther", "further",
                           "more", "less", "nearer"])
_SPEEDS = frozenset(["speed", "velocity", "pace", "speeds"])
_CHANGE_VERBS = frozenset(form for verb in ("reduce", "increase", "lower", "raise", "cut", "decrease",
                                            "drop", "boost", "slow", "bring", "diminish")
                          for form in {verb, *inflections(verb)})
_TURN_ADJECTIVES = frozenset(["strong", "sharp", "hard", "tight", "acute", "abrupt", "steep", "big"])
_TURNS = frozenset(["turn", "turns", "corner", "corners", "bend", "bends", "curve", "curves", "angle",
                    "angles"])
_TIMES = frozenset(["after", "before", "when", "while"])
_VERTICAL = frozenset(["up", "down", "upward", "upwards", "downward", "downwards"])
#: places a verbless negative subject refuses ("nothing over the X", "nothing near the X")
_PLACE_WORDS = frozenset(["over", "above", "near", "close", "within", "under", "below", "beneath", "across"])
# fmt: on


def _new(text: str, first: Token, last: Token | None = None) -> Token:
    return Token(text, first.start, (last or first).end, "word")


def _ing(verb: str) -> str | None:
    forms = sorted(f for f in inflections(verb) if f.endswith("ing"))
    return forms[0] if forms else None


def _negative_subject_at(words: Sequence[str], k: int) -> int:
    """How many words from ``words[k]`` are a negative subject ("nothing", "no part of the arm"), or 0."""
    if k and words[k - 1] not in _OPENERS:
        return 0
    if words[k] == "nothing":
        return 1
    for head in (("no", "part", "of"), ("none", "of"), ("no", "point", "of")):
        n = len(head)
        if tuple(words[k : k + n]) == head:
            j = k + n + (k + n < len(words) and words[k + n] in ("the", "this", "its", "my", "your"))
            if j < len(words) and words[j] in _WHOLES:
                return j + 1 - k
    return 0


def _negative_subject(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    words = [t.text for t in tokens]
    if not {"nothing", "no", "none"} & set(words):
        return tokens
    taken = object_words(words)
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        n = _negative_subject_at(words, k)
        after = k + n
        if n and not taken & set(range(k, after)) and after < len(words):
            subject = [_new("the", tokens[k]), _new("arm", tokens[after - 1])]
            if words[after] in _MODALS:
                out += [*subject, tokens[after], _new("not", tokens[after])]
                k = after + 1 + (after + 1 < len(words) and words[after + 1] == "ever")
                continue
            if words[after] == "ever":
                out += [*subject, _new("never", tokens[after])]
                k = after + 1
                continue
            if words[after] in _PLACE_WORDS:  # "Nothing over the egg carton.": never over it
                out += [*subject, _new("never", tokens[k]), _new("be", tokens[k])]
                k = after
                continue
        out.append(tokens[k])
        k += 1
    return out


def _ever(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "to ever be" -> "to be"; "never must" -> "must never"."""
    words = [t.text for t in tokens]
    if "ever" not in words and "never" not in words:
        return tokens
    out = list(tokens)
    k = 0
    while k < len(out) - 1:
        if out[k].text == "to" and out[k + 1].text == "ever":
            del out[k + 1]
        elif out[k].text == "never" and out[k + 1].text in _MODALS:
            out[k], out[k + 1] = out[k + 1], out[k]
        k += 1
    return out


def _no_business(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    words = [t.text for t in tokens]
    if "business" not in words:
        return tokens
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        if (
            words[k] in ("has", "have")
            and words[k + 1 : k + 3] == ["no", "business"]
            and k + 3 < len(words)
            and words[k + 3].endswith("ing")
        ):
            out += [_new("should", tokens[k]), _new("never", tokens[k + 1]), _new("be", tokens[k + 2])]
            k += 3
            continue
        out.append(tokens[k])
        k += 1
    return out


def _there_should_be_none(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "there shouldn't be any corner ..." / "there should be no corners ..." -> "avoid corner ..."."""
    words = [t.text for t in tokens]
    if "there" not in words:
        return tokens
    taken = object_words(words)
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        found = 0
        if words[k] == "there" and k + 1 < len(words):
            j = k + 1
            negative = next((n for p, n in _NEGATIVE_MODALS.items() if tuple(words[j : j + n]) == p), 0)
            if negative and words[j + negative : j + negative + 1] == ["be"]:
                j += negative + 1
                j += j < len(words) and words[j] in ("any", "a", "an")
                found = j
            elif words[j : j + 3] in (["should", "be", "no"], ["must", "be", "no"]):
                found = j + 3
        if found and found < len(words) and words[found] in _TURNS and not taken & set(range(k, found + 1)):
            out.append(_new("avoid", tokens[k], tokens[found - 1]))
            k = found
            continue
        out.append(tokens[k])
        k += 1
    return out


def _not_beyond(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "shouldn't continue beyond the X", "must not carry on past the X" -> "don't continue past the X"."""
    words = [t.text for t in tokens]
    if not _BEYOND & set(words):
        return tokens
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        n = next((n for p, n in _NEGATIVE_MODALS.items() if tuple(words[k : k + n]) == p), 0)
        j = k + n
        verb = n and j < len(words) and words[j] in _GOING_ON
        j += 1 + (verb and j + 1 < len(words) and words[j + 1] == "on")
        if verb and j < len(words) and words[j] in _BEYOND:
            out += [_new("don't", tokens[k]), _new("continue", tokens[k + n]), _new("past", tokens[j])]
            k = j + 1
            continue
        out.append(tokens[k])
        k += 1
    return out


def _non_native(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "after to pass" -> "after passing"; "going to down" -> "going down"; "more strong than" ->
    "sharper than"; "turns >45" -> "turns sharper than 45"; "1cm amp" -> "1 cm amplitude"."""
    words = [t.text for t in tokens]
    taken = object_words(words)
    amounts = find_amounts(words)
    amount_ends = {a.end for a in amounts}
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        w = words[k]
        nxt = words[k + 1] if k + 1 < len(words) else ""
        if k in taken:
            out.append(tokens[k])
        elif w in _TIMES and nxt == "to" and k + 2 < len(words) and (ing := _ing(words[k + 2])):
            out += [tokens[k], _new(ing, tokens[k + 2])]
            k += 3
            continue
        elif w == "to" and nxt in _VERTICAL and k and words[k - 1].endswith("ing"):
            pass  # "going to down": "going down"
        elif w == "more" and nxt in _TURN_ADJECTIVES and words[k + 2 : k + 3] == ["than"]:
            out.append(_new("sharper", tokens[k], tokens[k + 1]))
            k += 2
            continue
        elif w in (">", ">=") and k and words[k - 1] in _TURNS:
            out += [_new("sharper", tokens[k]), _new("than", tokens[k])]
        elif w in ("amp", "amps", "ampl") and k in amount_ends:
            out.append(_new("amplitude", tokens[k]))
        else:
            out.append(tokens[k])
        k += 1
    return out


def _of_as_by(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "slower of 20 mm/s", "reduce (please) the velocity of 40 percent" -> "... by ..."."""
    words = [t.text for t in tokens]
    if "of" not in words:
        return tokens
    starts = {a.start for a in find_amounts(words)}
    changing = False
    out: list[Token] = []
    for k, t in enumerate(tokens):
        w = t.text
        if w in _CHANGE_VERBS:
            changing = True
        elif w in (",", ";", ".", ":"):
            changing = False
        if w == "please" and changing and k and words[k - 1] in _CHANGE_VERBS:
            continue  # "reduce please the velocity"
        before = words[k - 1] if k else ""
        if w == "of" and k + 1 in starts and (before in _COMPARATIVES or (before in _SPEEDS and changing)):
            out.append(_new("by", t))
            continue
        out.append(t)
    return out


# fmt: off
_MULTIPLES = {"double": "double", "doubled": "double", "doubles": "double", "triple": "triple",
              "tripled": "triple", "halved": "halve", "halve": "halve", "halves": "halve"}
# fmt: on


def _speed_becomes(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "the speed must become the double", "the velocity should be doubled", "the speed must double" ->
    "double the speed": a multiple of the speed said of the speed as its subject."""
    words = [t.text for t in tokens]
    if not _MULTIPLES.keys() & set(words):
        return tokens
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        j = k + (words[k] in ("the", "its", "your"))
        if j < len(words) and words[j] in _SPEEDS:
            speed = j
            j += 1
            j += j < len(words) and words[j] in _MODALS
            j += j + 1 < len(words) and words[j] in ("has", "needs", "have", "need") and words[j + 1] == "to"
            j += j < len(words) and words[j - 1] in ("has", "needs", "have", "need") and words[j] == "to"
            j += j < len(words) and words[j] in ("become", "be", "becomes", "get", "gets")
            j += j < len(words) and words[j] in ("the", "a")
            if j < len(words) and words[j] in _MULTIPLES and j > speed + 1:
                out += [_new(_MULTIPLES[words[j]], tokens[j]), _new("the", tokens[k]), tokens[speed]]
                k = j + 1
                continue
        out.append(tokens[k])
        k += 1
    return out


_Rule = Callable[[list[Token], _ObjectWords], list[Token]]
#: the rules in the order they run, after those of :mod:`.normalise_edits`
GOAL_RULES: tuple[_Rule, ...] = (_negative_subject, _ever, _no_business, _there_should_be_none, _not_beyond,
                                 _non_native, _of_as_by, _speed_becomes)  # fmt: skip
