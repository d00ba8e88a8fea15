"""A novice's polite, hedged requests, rewritten before the grammar reads them (rules of :mod:`.normalise`).

A hesitant user wraps the request in words that ask nothing; each rule takes one such construction away
(or turns it into the hedge the tables know), so the request is read as if it stood alone:

- **a preface before "but"**: "I'm sorry if this is a silly question, but ...", "This might sound odd,
  but ...", "I'm not sure of the right word for it, but ...", "I don't know much about robots, but ..."
  -> "...": an apology, a doubt about one's words or a warning that one's wish is odd;
- **a courtesy condition**: "if it isn't too much trouble", "if it's not too much bother", "if you don't
  mind", "if that's possible", "if that's OK" -> "if possible" (a hedge: the request's importance is
  lowered, as for "if possible");
- **a wish said as wondering**: "I was wondering if you could ...", "I wonder whether it could ..." ->
  "could you ...", "could it ...";
- **an opinion framing the request**: "I think it would be safest if the arm never dipped below ...", "it
  would be nice if ..." -> "the arm never dipped below ...";
- **"one of those" before a kind**: "use one of those trapezoidal profiles" -> "use trapezoidal profiles";
- **the end of the path said as a place**: "where it's supposed to end", "where it normally stops", "the
  place it should finish" -> "the goal";
- **the direction it already had**: "in the same direction it was already heading", "along its direction
  of motion (there)", "in the direction of travel" -> "in the same direction" (an extension's default);
- **the parts a condition named**: "on those parts", "in these bits", "over those sections" -> "there"
  (the turns or slopes just named, never an object);
- **a purpose after a request** ("soften them a bit so it flows more nicely", "slow down near the X to
  avoid hitting it") is a clause of its own (a comma before its "so" or "to avoid"), which the discourse
  drops when it gives nothing (:mod:`.discourse_asides`); one with an amount says more than why
  ("lengthen the path so that it runs 25 cm beyond ...") and stays;
- **an approximation before an amount**: "lower than about 90 cm", "below roughly 1.2 m", "at least
  approximately 10 cm" -> "lower than 90 cm", ...: the value is the same (it was read as a move of 0.9 m,
  or not at all);
- **the rest unchanged, said after a change of a part**: "(and after that) it can carry on as it was",
  "then resume normal speed", "go back to the usual pace" -> "resume normal speed", which the discourse
  drops beside a change limited to a part of the path (:mod:`.discourse_context`) and reports otherwise
  ("normal" was taken for an object).

No rule touches a word of a scene object.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import cache

from gelato.language.amounts import LENGTH_UNITS_M, NUMBER_WORDS
from gelato.language.discourse_context import REQUEST_WORDS
from gelato.language.tokens import Token

__all__ = ["POLITE_RULES"]

_ObjectWords = Callable[[Sequence[str]], set[int]]

# fmt: off
#: first words of a preface that asks nothing ("I'm sorry if ...", "This might sound odd ...")
_PREFACES = (("i'm", "sorry"), ("i", "am", "sorry"), ("sorry",), ("apologies",), ("forgive", "me"),
             ("excuse", "me"), ("i'm", "not", "sure"), ("i", "am", "not", "sure"), ("i'm", "no", "expert"),
             ("i", "don't", "know"), ("i", "do", "not", "know"), ("i'm", "new"), ("i", "am", "new"),
             ("this", "might", "sound"), ("this", "may", "sound"), ("this", "will", "sound"),
             ("this", "could", "sound"), ("this", "probably", "sounds"), ("this", "sounds"),
             ("this", "is", "probably", "a"), ("this", "is", "a"), ("this", "may", "be", "a"),
             ("this", "might", "be", "a"), ("it", "might", "sound"), ("it", "may", "sound"),
             ("i", "hope", "this", "makes", "sense"), ("i'm", "not", "an", "expert"), ("bear", "with", "me"),
             ("i", "know", "nothing"), ("i'm", "a", "beginner"), ("i", "am", "a", "beginner"))
#: the first words of any other statement about oneself or one's question ("I'm not very good with robots,
#: but ..."): a preface too when it asks nothing, names no object and gives no amount
_SELF = frozenset(["i", "i'm", "i've", "i'll", "this", "it's", "sorry", "apologies", "pardon", "honestly"])
#: words that, inside a preface, show it is no request of its own (a request in it ends the rule)
_REQUESTS_IN_PREFACE = (REQUEST_WORDS - {"not", "don't", "can't", "cannot", "won't"}) | frozenset(
    ["stop", "slow", "avoid", "go", "move", "make", "faster", "slower", "near", "over", "above", "below"]
)
#: courtesy conditions: "if" + one of these word runs (read as the hedge "if possible")
_COURTESIES = (("it", "isn't", "too", "much"), ("it's", "not", "too", "much"),
               ("it", "is", "not", "too", "much"),
               ("it's", "too", "much"), ("that's", "not", "too", "much"), ("it", "isn't", "a"),
               ("it's", "not", "a"), ("you", "don't", "mind"), ("you", "do", "not", "mind"),
               ("that's", "possible"), ("that", "is", "possible"), ("that's", "ok"), ("that's", "okay"),
               ("that's", "alright"), ("that's", "all", "right"), ("that's", "fine"), ("it's", "possible"),
               ("it", "is", "possible"), ("it's", "no"), ("it", "is", "no"), ("it's", "ok"),
               ("it's", "okay"), ("it's", "alright"),
               ("that", "works"), ("that's", "doable"), ("it's", "doable"), ("you", "can"),
               ("at", "all", "possible"), ("that's", "not", "a", "problem"), ("possible", "at", "all"))
#: what may follow the words of a courtesy ("... too much *trouble*", "... a *problem*")
_TROUBLE = frozenset(["trouble", "bother", "hassle", "work", "effort", "problem", "issue", "to", "ask", "of",
                      "an", "a", "big", "deal", "for", "you"])
#: "I was wondering if <subject> <modal>": the modal asks
_WONDERING = (("i", "was", "wondering", "if"), ("i", "was", "wondering", "whether"), ("i", "wonder", "if"),
              ("i", "wonder", "whether"), ("i'm", "wondering", "if"), ("i", "am", "wondering", "if"),
              ("i", "was", "hoping"), ("i'm", "hoping"))
_MODALS = frozenset(["could", "would", "can", "might", "will"])
_SUBJECTS = frozenset(["you", "it", "we", "the", "your", "its", "robot", "arm", "gripper", "path", "motion",
                       "trajectory", "tool", "hand"])
#: an opinion before the request it frames ("I think it would be safest if ...")
_OPINIONS = (("i", "think"), ("i", "feel"), ("i", "guess"), ("i", "believe"), ("i", "suppose"), ())
_WOULD_BE = (("it", "would", "be"), ("it'd", "be"), ("it", "might", "be"), ("it", "could", "be"))
_GOOD = frozenset(["safest", "safer", "best", "better", "good", "great", "nice", "nicer", "ideal", "wise",
                   "wiser", "lovely", "helpful", "perfect", "wonderful", "awesome", "cool", "smart",
                   "sensible", "preferable", "fine", "really", "much", "a", "lot", "bit", "little", "the"])
#: the path's end as a place ("where it's supposed to end")
_END_VERBS = frozenset(["end", "ends", "ended", "finish", "finishes", "stop", "stops", "terminate",
                        "terminates", "arrive", "arrives", "land", "lands"])
_END_MODALS = frozenset(["supposed", "meant", "going", "should", "would", "will", "normally", "usually",
                         "currently", "now", "to", "is", "'s", "it's", "does", "would", "originally",
                         "planned", "set", "was"])
_ENDING_SUBJECTS = frozenset(["it", "it's", "the", "robot", "arm", "path", "trajectory", "motion", "gripper",
                              "you", "you're"])
#: the direction of motion the path already has
_SAME_WAY = (("in", "the", "same", "direction"), ("the", "same", "direction"), ("in", "the", "same", "way"))
_HEADING = frozenset(["heading", "going", "moving", "travelling", "traveling", "headed", "pointing", "facing",
                      "was", "it", "it's", "already", "is", "were", "you", "you're", "had", "been"])
_OWN_DIRECTION = (("along", "its", "direction", "of", "motion"),
                  ("along", "the", "direction", "of", "motion"),
                  ("in", "its", "direction", "of", "motion"), ("in", "the", "direction", "of", "motion"),
                  ("in", "its", "direction", "of", "travel"), ("in", "the", "direction", "of", "travel"),
                  ("along", "its", "direction", "of", "travel"),
                  ("along", "the", "direction", "of", "travel"),
                  ("along", "its", "current", "direction"), ("in", "its", "current", "direction"),
                  ("along", "its", "heading"), ("along", "the", "current", "heading"))
#: "on those parts": the parts of the path a condition just named
_PART_PREPOSITIONS = frozenset(["on", "in", "over", "during", "through", "along", "for", "across"])
_DEMONSTRATIVES = frozenset(["those", "these", "the", "such"])
_PARTS = frozenset(["parts", "bits", "sections", "segments", "stretches", "portions", "places", "spots",
                    "bits", "stages", "phases", "moments"])
#: "resume normal speed" and its kin
_RESUMING = (("resume",), ("return", "to"), ("go", "back", "to"), ("get", "back", "to"), ("back", "to"),
             ("revert", "to"), ("come", "back", "to"), ("switch", "back", "to"))
_NORMAL = frozenset(["normal", "usual", "original", "previous", "regular", "old", "initial", "default",
                     "nominal"])
_CARRYING_ON = (("carry", "on"), ("continue",), ("go", "on"), ("keep", "going"), ("proceed",), ("move", "on"))
_AS_BEFORE = (("as", "it", "was"), ("as", "it", "is"), ("as", "it", "did"), ("as", "before"),
              ("as", "normal"),
              ("as", "usual"), ("normally",), ("like", "before"), ("like", "normal"), ("as", "it", "were"),
              ("the", "way", "it", "was"), ("as", "it", "normally", "does"), ("as", "it", "would"))
# fmt: on


def _new(text: str, first: Token, last: Token | None = None) -> Token:
    return Token(text, first.start, (last or first).end, "word")


@cache
def _by_first_word(phrases: tuple[tuple[str, ...], ...]) -> dict[str, tuple[tuple[str, ...], ...]]:
    table: dict[str, list[tuple[str, ...]]] = {}
    for p in phrases:
        if p:
            table.setdefault(p[0], []).append(p)
    return {w: tuple(ps) for w, ps in table.items()}


def _at(words: Sequence[str], k: int, phrases: tuple[tuple[str, ...], ...]) -> int:
    """The length of the first of ``phrases`` at ``words[k]``, or 0."""
    if k >= len(words):
        return 0
    candidates = _by_first_word(phrases).get(words[k], ())
    return next((len(p) for p in candidates if tuple(words[k : k + len(p)]) == p), 0)


def _opens(tokens: Sequence[Token], k: int) -> bool:
    return k == 0 or (tokens[k - 1].kind == "punct" and tokens[k - 1].text != "%")


def _prefaces(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "I'm sorry if this is a silly question, but could it ..." -> "could it ..."."""
    words = [t.text for t in tokens]
    for k in range(len(words)):
        if not _opens(tokens, k) or not (_at(words, k, _PREFACES) or words[k] in _SELF):
            continue
        j = k
        while j < len(words) and not (tokens[j].kind == "punct" and tokens[j].text in ".!?;"):
            if words[j] == "but" and j + 1 < len(words):
                after = j + 1 + (tokens[j + 1].kind == "punct")
                said = words[k:j]
                if (
                    _REQUESTS_IN_PREFACE.isdisjoint(said)
                    and not object_words(said)
                    and not _says_amount(tokens[k:j], 0)
                ):
                    return [*tokens[:k], *_prefaces(tokens[after:], object_words)]
                break
            j += 1
    return tokens


def _courtesies(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "if it isn't too much trouble" -> "if possible"."""
    words = [t.text for t in tokens]
    if "if" not in words:
        return tokens
    for k, w in enumerate(words):
        n = _at(words, k + 1, _COURTESIES) if w == "if" else 0
        if not n:
            continue
        j = k + 1 + n
        while j < len(words) and words[j] in _TROUBLE:
            j += 1
        if j < len(words) and tokens[j].kind != "punct":
            continue  # "if you can see the vase, ...": a condition of its own
        hedge = [_new("if", tokens[k]), _new("possible", tokens[j - 1])]
        return [*tokens[:k], *hedge, *_courtesies(tokens[j:], object_words)]
    return tokens


def _wondering(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "I was wondering if you could soften them" -> "could you soften them"."""
    words = [t.text for t in tokens]
    for k in range(len(words)):
        n = _at(words, k, _WONDERING)
        if not n:
            continue
        s = k + n + (k + n < len(words) and words[k + n] in ("that",))
        modal = next((j for j in range(s, min(len(words), s + 5)) if words[j] in _MODALS), None)
        if modal is None or not all(w in _SUBJECTS for w in words[s:modal]) or modal == s:
            continue
        return [*tokens[:k], tokens[modal], *tokens[s:modal], *tokens[modal + 1 :]]
    return tokens


def _opinions(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "I think it would be safest if the arm never dipped ..." -> "the arm never dipped ..."."""
    words = [t.text for t in tokens]
    if "if" not in words:
        return tokens
    for k in range(len(words)):
        if not _opens(tokens, k):
            continue
        for opinion in _OPINIONS:
            j = k + len(opinion)
            if tuple(words[k:j]) != opinion:
                continue
            j += j < len(words) and words[j] == "that"
            n = _at(words, j, _WOULD_BE)
            if not n:
                continue
            m = j + n
            while m < len(words) and words[m] in _GOOD:
                m += 1
            if m < len(words) and words[m] == "if" and m > j + n:
                return [*tokens[:k], *tokens[m + 1 :]]
    return tokens


def _one_of_those(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "use one of those trapezoidal profiles" -> "use trapezoidal profiles"."""
    words = [t.text for t in tokens]
    taken = object_words(words)
    for k in range(len(words) - 3):
        if tuple(words[k : k + 2]) == ("one", "of") and words[k + 2] in ("those", "these") and k not in taken:
            return [*tokens[:k], *_one_of_those(tokens[k + 3 :], object_words)]
    return tokens


def _end_as_place(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "where it's supposed to end" -> "the goal"."""
    words = [t.text for t in tokens]
    for k, w in enumerate(words):
        if w not in ("where", "wherever"):
            continue
        j = k + 1
        while j < len(words) and j < k + 8 and (words[j] in _ENDING_SUBJECTS or words[j] in _END_MODALS):
            j += 1
        if j < len(words) and j > k + 1 and words[j] in _END_VERBS and not object_words(words[k : j + 1]):
            up = j + 1 + (j + 1 < len(words) and words[j + 1] in ("up", "anyway", "now", "normally"))
            goal = [_new("the", tokens[k]), _new("goal", tokens[k], tokens[up - 1])]
            return [*tokens[:k], *goal, *tokens[up:]]
    return tokens


def _same_direction(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "in the same direction it was already heading", "along its direction of motion there" -> "in the
    same direction"."""
    words = [t.text for t in tokens]
    for k in range(len(words)):
        n = _at(words, k, _SAME_WAY)
        own = _at(words, k, _OWN_DIRECTION)
        if not (n or own):
            continue
        j = k + (n or own)
        while not own and j < len(words) and words[j] in _HEADING:
            j += 1
        if j < len(words) and words[j] in ("there", "then"):
            j += 1
        elif tuple(words[j : j + 3]) == ("at", "the", "goal"):
            j += 3
        if j == k + n and not own:
            continue
        same = [_new(w, tokens[k], tokens[j - 1]) for w in ("in", "the", "same", "direction")]
        return [*tokens[:k], *same, *tokens[j:]]
    return tokens


def _those_parts(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "slow down on those parts" -> "slow down there"."""
    words = [t.text for t in tokens]
    taken = object_words(words)
    for k in range(len(words) - 2):
        if words[k] in _PART_PREPOSITIONS and words[k + 1] in _DEMONSTRATIVES and words[k + 2] in _PARTS:
            if words[k + 1] == "the" or taken & {k + 1, k + 2}:
                continue
            end = k + 3 + (tuple(words[k + 3 : k + 6]) == ("of", "the", "path"))
            if end < len(words) and tokens[end].kind != "punct":
                continue  # "on those parts of the table": an object's parts
            there = _new("there", tokens[k], tokens[end - 1])
            return [*tokens[:k], there, *_those_parts(tokens[end:], object_words)]
    return tokens


_GOAL_WORDS = frozenset(
    [
        "goal",
        "end",
        "ends",
        "finish",
        "finishes",
        "destination",
        "final",
        "reach",
        "reaches",
        "reaching",
        "reached",
        "arrive",
        "arrives",
        "arriving",
        "arrived",
        "endpoint",
    ]
)


def _sentence_start(tokens: Sequence[Token], k: int) -> int:
    while k > 0 and not (tokens[k - 1].kind == "punct" and tokens[k - 1].text in ".!?;"):
        k -= 1
    return k


def _resuming(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "then resume normal speed", "it can just carry on as it was" -> "resume normal speed"."""
    words = [t.text for t in tokens]
    for k in range(len(words)):
        j = k
        n = _at(words, k, _RESUMING)
        if n:
            j = k + n + (k + n < len(words) and words[k + n] in ("the", "its", "your", "a"))
            if j >= len(words) or words[j] not in _NORMAL:
                continue
            j += 1 + (j + 1 < len(words) and words[j + 1] in ("speed", "pace", "velocity", "speeds"))
        else:
            n = _at(words, k, _CARRYING_ON)
            m = _at(words, k + n, _AS_BEFORE) if n else 0
            if not m or _GOAL_WORDS.intersection(words[_sentence_start(tokens, k) : k]):
                continue  # "after reaching the goal, continue as before": an extension
            j = k + n + m
        if j < len(words) and tokens[j].kind != "punct":
            continue  # "carry on as before for 10 cm": an extension says more
        if object_words(words[k:j]):
            continue
        said = [_new(w, tokens[k], tokens[j - 1]) for w in ("resume", "normal", "speed")]
        return [*tokens[:k], *said, *_resuming(tokens[j:], object_words)]
    return tokens


# fmt: off
_APPROXIMATELY = frozenset(["about", "roughly", "approximately", "approx", "around", "circa", "ca", "~",
                            "nearly", "almost", "some", "something", "like"])
# fmt: on


def _amount_at(tokens: Sequence[Token], k: int) -> bool:
    """Does an amount start at ``tokens[k]`` ("90 cm", "ninety", "a centimetre", "half a metre")?"""
    if k >= len(tokens):
        return False
    t = tokens[k]
    if t.kind == "num" or t.text in NUMBER_WORDS:
        return True
    nxt = tokens[k + 1].text if k + 1 < len(tokens) else ""
    return t.text in ("a", "an", "half") and (nxt in LENGTH_UNITS_M or nxt in ("a", "an"))


def _approximations(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "lower than about 90 cm" -> "lower than 90 cm"."""
    words = [t.text for t in tokens]
    if _APPROXIMATELY.isdisjoint(words):
        return tokens
    taken = object_words(words)
    return [
        t
        for k, t in enumerate(tokens)
        if not (t.text in _APPROXIMATELY and k not in taken and _amount_at(tokens, k + 1)
                and not (k and words[k - 1] == "by" and t.text == "some"))
    ]  # fmt: skip


# fmt: off
_PURPOSE_SUBJECTS = frozenset(["that", "it", "it's", "the", "they", "you", "we", "this"])
#: "to avoid" after these opens no purpose ("try to avoid the X", "be careful to avoid it")
_TO_AFTER = frozenset(["try", "trying", "tries", "want", "wants", "need", "needs", "like", "have", "has",
                       "had", "going", "able", "sure", "careful", "remember", "attempt", "manage", "hope",
                       "plan", "please", "ought", "mind", "how", "way", "best", "important", "wise", "i'd",
                       "would"])
#: words before "so" that make it no purpose ("not so fast", "and so on")
_NOT_PURPOSE_BEFORE = frozenset(["not", "and", "or", "do", "just", "is", "if"])
# fmt: on


def _says_amount(tokens: Sequence[Token], k: int) -> bool:
    """Does the part from ``tokens[k]`` to the end of its sentence give an amount (then it says more than a
    purpose: "lengthen the path so that it runs 25 cm beyond ...")?"""
    for t in tokens[k:]:
        if t.kind == "punct" and t.text in ".!?;":
            return False
        if _amount_at([t], 0):
            return True
    return False


def _purposes(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "soften them a bit so it flows more nicely" -> "soften them a bit, so it flows more nicely"."""
    words = [t.text for t in tokens]
    if "so" not in words and "avoid" not in words:
        return tokens
    taken = object_words(words)
    out: list[Token] = []
    for k, t in enumerate(tokens):
        after = words[k + 1] if k + 1 < len(words) else ""
        if t.text == "that" and k and words[k - 1] == "so" and after in _PURPOSE_SUBJECTS - {"that"}:
            continue  # "so that they keep ...": "that" is no pronoun
        inside = k > 0 and tokens[k - 1].kind != "punct" and k not in taken
        if inside and t.text == "to" and after == "avoid" and words[k - 1] not in _TO_AFTER:
            out.append(Token(",", t.start, t.start, "punct"))  # "slow down near the X to avoid hitting it"
        purpose = inside and t.text == "so" and after in _PURPOSE_SUBJECTS
        if purpose and words[k - 1] not in _NOT_PURPOSE_BEFORE and not _says_amount(tokens, k):
            out.append(Token(",", t.start, t.start, "punct"))
        out.append(t)
    return out


_Rule = Callable[[list[Token], _ObjectWords], list[Token]]
#: the rules in the order they run, after the chat rules of :mod:`.normalise_chat`
POLITE_RULES: tuple[_Rule, ...] = (_approximations, _prefaces, _courtesies, _wondering, _opinions,
                                   _one_of_those, _end_as_place, _same_direction, _those_parts, _resuming,
                                   _purposes)  # fmt: skip
