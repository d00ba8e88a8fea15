"""More constructions rewritten before the grammar reads them (the rules of :mod:`.normalise`, continued).

These are the constructions the fifth held-out set found, each a family rather than a phrase; offsets are
kept as in :mod:`.normalise`, and no rule touches a word of a scene object:

- **a verb of refraining before "from" and an -ing form** negates that form: "keep from going over the
  X", "stop yourself from passing above the X", "prevent the gripper from flying over the X", "abstain
  from hitting the X" -> "not going over the X", ... (the tables read "refrain from" so already);
- **a verb of ceasing before an -ing form of moving and a place**: "quit flying over the X", "stop going
  over the X", "cease passing above the X", "quit going near the X" -> "not flying over the X", ...
  ("stop moving" and the other stop phrases of the tables stay stops, "stop going near the X" may halt
  there and stays as it was, "stop accelerating" stays the change that should end);
- **a manner phrase before "not" / "to"**: "be careful not to go over the X", "take care to stay away
  from the X" -> "make sure not to ...": it says how much the rest matters, never a slow-down;
- **"back" after a verb of speed**: "ramp back down", "slow back down", "speed back up", "come back down
  to 0.1 m/s", "slow back to 5 cm/s" -> "ramp down", "slow down", ...: "back" there means "again",
  never the direction back ("go back 5 cm", "move back down" stay moves);
- **a verb of reaching "up to" a speed**: "get up to 0.2 m/s", "build up to 0.3 m/s", "work up to full
  speed" -> "speed up to ...": the speed rises to it (no bound "up to 0.2 m/s", no move up);
- **"back up" opening a clause**: "back up 5 cm", "then back up slowly" -> "back 5 cm", ...: backing up is
  moving back (never back *and* up; "go back up" stays both);
- **"hold" before a speed**: "hold 8 cm/s", "holding a steady 0.1 m/s" -> "keep 8 cm/s", ...: a speed is
  kept, nothing is held in the gripper ("hold the mug" stays a manipulation);
- **a range with its axis said at each end**: "between z = 0.8 and z = 1.2", "from x = 0.1 to x = 0.4",
  "0.8 <= z <= 1.2", "z in [0.8, 1.2]" -> "z between 0.8 and 1.2" (the form the bounds read).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace
from functools import lru_cache

from gelato.language.amounts import Amount, find_amounts
from gelato.language.function_words import ING_NOUNS, MOVERS
from gelato.language.lexicon import Action, Entry, phrase_table
from gelato.language.morphology import inflections
from gelato.language.tokens import Token

__all__ = ["EDIT_RULES"]

#: indices of the words (of the list given) that belong to scene object names
_ObjectWords = Callable[[Sequence[str]], set[int]]


def _forms(*verbs: str) -> frozenset[str]:
    """Every form of the verbs ("keep": keep, keeps, keeping, kept)."""
    return frozenset(form for verb in verbs for form in {verb, *inflections(verb)})


# fmt: off
#: verbs of refraining that take "from" and an -ing form ("keep from going over the X")
_REFRAINING = _forms("keep", "stop", "refrain", "abstain", "desist", "prevent", "restrain", "hold")
#: what may stand between such a verb and "from": the robot itself ("keep *the arm* from ...")
_SELVES = tuple(
    sorted((tuple(m.split()) for m in (*MOVERS, "itself", "it", "yourselves")), key=len, reverse=True)
)
#: a particle some of those verbs take before "from" ("hold *back* from going over the X")
_REFRAINING_PARTICLES = frozenset(["back", "off"])
#: verbs of ceasing that take an -ing form ("quit flying over the X")
_CEASING = _forms("quit", "cease", "stop")
_STOPPING = _forms("stop")
#: -ing forms of moving that, after a verb of ceasing and before a place, say what not to do
#: (not "moving", "travelling": "cease moving near the X" halts there, a stop phrase of the tables)
_MOVING_FORMS = frozenset(["going", "passing", "flying", "getting", "coming", "crossing", "heading",
                           "drifting", "wandering", "sweeping", "swinging", "cutting", "hovering", "straying",
                           "veering"])
#: the first words of a place after such a form ("... flying *over* the X", "... getting *close* to it");
#: not "near" after "stop": "stop going near the X" may as well halt there ("quit" never halts)
_PLACE_STARTS = frozenset(["over", "above", "across", "atop", "close", "into", "onto", "under", "below",
                           "beneath", "underneath", "through", "right", "directly", "too", "so"])
_NEAR_STARTS = frozenset(["near", "next", "nearer", "closer"])
#: manner phrases that, before "not" or "to", say how much the rest matters ("be careful not to ...")
_CAREFUL = (("take", "care", "that", "you"), ("be", "careful", "that", "you"), ("be", "careful"),
            ("take", "care"), ("be", "mindful"), ("be", "sure"), ("be", "certain"), ("careful",),
            ("mind",))  # longest first
_CAREFUL_WORDS = frozenset(["careful", "care", "mindful", "mind", "sure", "certain"])
_CAREFUL_AFTER = frozenset(["not", "never", "to"])
#: particles after which "back", following a verb of speed, means "again" ("slow back *down*")
_BACK_PARTICLES = frozenset(["up", "down"])
#: speed nouns "to" may reach after "back up / down" ("get back up to speed")
_SPEED_NOUNS = frozenset(["speed", "pace", "velocity", "cruise", "cruising", "full", "normal", "top"])
#: words after which a verb opens its clause ("and then *back up* 5 cm")
_CLAUSE_OPENERS = frozenset(["and", "then", "but", "please", "so", "now", "first", "finally"])
#: verbs that, before "up to" and a speed, reach it ("get up to 0.2 m/s", "build up to 0.3 m/s")
_REACHING = _forms("get", "build", "work", "come", "climb", "power", "run", "wind")
#: verbs of holding that, before a speed, keep it ("hold 8 cm/s") -> the same form of "keep"
_HOLDING = {"hold": "keep", "holds": "keeps", "holding": "keeping", "held": "kept"}
#: words that may stand between "hold" and its speed ("hold *a steady* 8 cm/s", "hold *it at* 0.1 m/s")
_BEFORE_SPEED = frozenset(["at", "a", "an", "the", "steady", "constant", "even", "fixed", "it", "that",
                           "speed", "pace", "velocity", "of", "to", "your", "its"])
_AXES = frozenset(["x", "y", "z"])
#: comparisons of a chain "a < z < b" (the same sense twice)
_LESS = frozenset(["<", "<="])
_GREATER = frozenset([">", ">="])
#: words after which a bracketed interval follows its axis ("z in [0.8, 1.2]")
_IN_INTERVAL = frozenset(["in", "within"])
# fmt: on


@lru_cache(maxsize=1)
def _table() -> dict[tuple[str, ...], Entry]:
    return phrase_table()


def _synthetic(text: str, first: Token, last: Token | None = None) -> Token:
    """A word the rewrite adds, over the tokens it comes from."""
    return Token(text, first.start, (last or first).end, "word")


def _ing_form(token: Token) -> bool:
    return len(token.text) >= 5 and token.text.endswith("ing") and token.text not in ING_NOUNS


def _self_at(words: Sequence[str], k: int) -> int:
    """How many words from ``words[k]`` name the robot itself ("yourself", "the gripper"), or 0."""
    for phrase in _SELVES:
        if tuple(words[k : k + len(phrase)]) == phrase:
            return len(phrase)
    return 0


def _refraining(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "keep from going over the X", "stop yourself from passing above the X", "hold back from flying
    over it" -> "not going over the X", ...: refraining from an -ing form is its negation."""
    words = [t.text for t in tokens]
    if "from" not in words or not _REFRAINING.intersection(words):
        return tokens
    taken = object_words(words)
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        j = k + 1
        if words[k] in _REFRAINING and k not in taken:
            j += _self_at(words, j)
            j += j < len(words) and words[j] in _REFRAINING_PARTICLES
        gerund = j + 1 < len(tokens) and _ing_form(tokens[j + 1]) and j + 1 not in taken
        if words[k] in _REFRAINING and k not in taken and j < len(words) and words[j] == "from" and gerund:
            out.append(_synthetic("not", tokens[k], tokens[j]))
            k = j + 1
            continue
        out.append(tokens[k])
        k += 1
    return out


def _ceasing(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "quit flying over the X", "stop going over the X" -> "not flying over the X", ...: ceasing a way of
    moving somewhere is not doing it (a stop phrase of the tables, "stop moving", stays a stop)."""
    if not _CEASING.intersection(t.text for t in tokens):
        return tokens
    table = _table()
    taken = object_words([t.text for t in tokens])
    out = list(tokens)
    for k in range(len(out) - 2):
        verb, form, place = out[k].text, out[k + 1].text, out[k + 2].text
        near = place in _NEAR_STARTS and verb not in _STOPPING
        if verb not in _CEASING or form not in _MOVING_FORMS or not (place in _PLACE_STARTS or near):
            continue
        if taken & {k, k + 1} or (verb, form) in table:
            continue
        out[k] = replace(out[k], text="not")
    return out


def _careful_not(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "be careful not to go over the X", "take care to stay away from the X" -> "make sure not to ...":
    the manner phrase only says the rest matters (emphasis), never a speed change of its own."""
    words = [t.text for t in tokens]
    if not _CAREFUL_WORDS.intersection(words):
        return tokens
    taken = object_words(words)
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        found = next((p for p in _CAREFUL if tuple(words[k : k + len(p)]) == p), None)
        after = k + len(found) if found else k
        if (
            found
            and after < len(words)
            and words[after] in _CAREFUL_AFTER
            and not taken & set(range(k, after))
        ):
            out += [_synthetic("make", tokens[k]), _synthetic("sure", tokens[after - 1])]
            k = after
            continue
        out.append(tokens[k])
        k += 1
    return out


def _speed_phrase(words: Sequence[str]) -> bool:
    """Is ``words`` a phrase of the tables that changes the speed ("slow down", "ramp up", "speed up")?"""
    entry = _table().get(tuple(words))
    if entry is None:
        return False
    if entry.category == "profile":
        return entry.value in ("accelerate", "decelerate")
    return entry.category == "action" and isinstance(entry.value, Action) and entry.value.type == "speed"


def _speed_ahead(tokens: Sequence[Token], k: int, speeds: dict[int, Amount]) -> bool:
    """Does "to" and a speed follow ``tokens[k]`` ("to 0.1 m/s", "to full speed", "to speed")?"""
    if k >= len(tokens) or tokens[k].text != "to":
        return False
    nxt = k + 1 + (k + 1 < len(tokens) and tokens[k + 1].text in ("a", "the", "your", "its"))
    return nxt in speeds or (nxt < len(tokens) and tokens[nxt].text in _SPEED_NOUNS)


def _back_again(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "ramp back down", "speed back up", "come back down to 0.1 m/s", "slow back to 5 cm/s" -> "ramp down",
    "speed up", ...: after a verb of speed, "back" is "again" (never the direction back)."""
    words = [t.text for t in tokens]
    if "back" not in words:
        return tokens
    taken = object_words(words)
    speeds = {a.start: a for a in find_amounts(words) if a.kind == "speed"}
    drop = set()
    for k in range(1, len(tokens) - 1):
        if words[k] != "back" or k in taken:
            continue
        verb, nxt = words[k - 1], words[k + 1]
        particle = nxt in _BACK_PARTICLES
        if (particle and _speed_phrase([verb, nxt])) or (nxt == "to" and _speed_phrase([verb])):
            drop.add(k)  # "slow back down", "ramp back up", "slow back to 5 cm/s"
        elif particle and _speed_ahead(tokens, k + 2, speeds):
            drop.add(k)  # "come back down to 0.1 m/s", "get back up to speed"
    return [t for k, t in enumerate(tokens) if k not in drop]


def _backing_up(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "back up 5 cm", "and then back up slowly" -> "back 5 cm", ...: "back up" as the verb of its clause
    is moving back ("go back up" keeps its verb, and both ways)."""
    words = [t.text for t in tokens]
    drop = set()
    for k in range(len(tokens) - 1):
        opens = k == 0 or tokens[k - 1].kind == "punct" or words[k - 1] in _CLAUSE_OPENERS
        if opens and words[k] == "back" and words[k + 1] == "up" and not object_words(words) & {k, k + 1}:
            drop.add(k + 1)
    return [t for k, t in enumerate(tokens) if k not in drop]


def _up_to_a_speed(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "get up to 0.2 m/s", "build up to 0.3 m/s", "work up to full speed" -> "speed up to ...": reaching a
    speed is speeding up to it (neither a bound "up to 0.2 m/s" nor a move up)."""
    words = [t.text for t in tokens]
    if "up" not in words:
        return tokens
    taken = object_words(words)
    speeds = {a.start: a for a in find_amounts(words) if a.kind == "speed"}
    out = list(tokens)
    for k in range(len(out) - 2):
        if (
            words[k] in _REACHING
            and words[k + 1] == "up"
            and k not in taken
            and _speed_ahead(out, k + 2, speeds)
        ):
            out[k] = replace(out[k], text="speed")
    return out


def _holding_a_speed(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "hold 8 cm/s", "holding a steady 0.1 m/s", "hold it at 5 cm/s" -> "keep 8 cm/s", ...: a speed held
    is a speed kept (the tables read "hold" alone as a manipulation: "hold the mug")."""
    words = [t.text for t in tokens]
    if not _HOLDING.keys() & set(words):
        return tokens
    speeds = {a.start for a in find_amounts(words) if a.kind == "speed"}
    out = list(tokens)
    for k, word in enumerate(words):
        if word not in _HOLDING:
            continue
        j = k + 1
        while j < len(words) and j - k <= 3 and words[j] in _BEFORE_SPEED:
            j += 1
        if j in speeds:
            out[k] = replace(out[k], text=_HOLDING[word])
    return out


def _amount_of(amounts: dict[int, Amount], k: int) -> Amount | None:
    """A length or bare number starting at word ``k``, or None."""
    a = amounts.get(k)
    return a if a is not None and a.kind in ("length", "bare") else None


def _axis_value(words: Sequence[str], amounts: dict[int, Amount], k: int, axis: str) -> Amount | None:
    """The number of "z = 0.8" (or "z 0.8") at ``words[k]`` for ``axis``, or None."""
    if k >= len(words) or words[k] != axis:
        return None
    k += 1 + (k + 1 < len(words) and words[k + 1] in ("=", "is"))
    return _amount_of(amounts, k)


def _range_tokens(
    tokens: Sequence[Token], axis: Token, opener: Token, low: Amount, join: Token, high: Amount
) -> list[Token]:
    """ "z between 0.8 and 1.2" from the tokens it is said with."""
    return [
        axis,
        _synthetic("between", opener),
        *tokens[low.start : low.end],
        _synthetic("and", join),
        *tokens[high.start : high.end],
    ]


def _axis_range_at(
    tokens: Sequence[Token], words: Sequence[str], amounts: dict[int, Amount], k: int
) -> tuple[list[Token], int] | None:
    """The rewritten range starting at ``words[k]`` and the index after it, or None."""
    word = words[k]
    if word in ("between", "from") and k + 1 < len(words) and words[k + 1] in _AXES:
        axis = words[k + 1]
        low = _axis_value(words, amounts, k + 1, axis)
        joins = ("and",) if word == "between" else ("to", "until", "through")
        if low is not None and low.end < len(words) and words[low.end] in joins:
            high = _axis_value(words, amounts, low.end + 1, axis)
            if high is not None:  # "between z = 0.8 and z = 1.2", "from x = 0.1 to x = 0.4"
                return _range_tokens(tokens, tokens[k + 1], tokens[k], low, tokens[low.end], high), high.end
    low = _amount_of(amounts, k)
    if low is not None and low.end + 3 < len(words) and words[low.end + 1] in _AXES:
        first, axis, second = words[low.end], words[low.end + 1], words[low.end + 2]
        same = {first, second} <= _LESS or {first, second} <= _GREATER
        high = _amount_of(amounts, low.end + 3)
        if same and high is not None:  # "0.8 <= z <= 1.2", "1.2 > z > 0.8"
            return _range_tokens(
                tokens, tokens[low.end + 1], tokens[low.end], low, tokens[low.end + 2], high
            ), high.end
    if word in _AXES and k + 2 < len(words) and words[k + 1] in _IN_INTERVAL:
        low = _amount_of(amounts, k + 2)
        if low is not None and low.end + 1 < len(words) and words[low.end] == ",":
            high = _amount_of(amounts, low.end + 1)
            if high is not None:  # "z in [0.8, 1.2]" (the brackets are no tokens)
                return _range_tokens(tokens, tokens[k], tokens[k + 1], low, tokens[low.end], high), high.end
    return None


def _axis_ranges(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "between z = 0.8 and z = 1.2", "from x = 0.1 to x = 0.4", "0.8 <= z <= 1.2", "z in [0.8, 1.2]" ->
    "z between 0.8 and 1.2": a range on one axis, with the axis said once before it."""
    words = [t.text for t in tokens]
    if not _AXES.intersection(words):
        return tokens
    amounts = {a.start: a for a in find_amounts(words)}
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        found = _axis_range_at(tokens, words, amounts, k)
        if found is None:
            out.append(tokens[k])
            k += 1
            continue
        rewritten, k = found
        out += rewritten
    return out


_Rule = Callable[[list[Token], _ObjectWords], list[Token]]
#: the rules in the order they run, after those of :mod:`.normalise`
EDIT_RULES: tuple[_Rule, ...] = (_refraining, _ceasing, _careful_not, _back_again, _backing_up,
                                 _up_to_a_speed, _holding_a_speed, _axis_ranges)  # fmt: skip
