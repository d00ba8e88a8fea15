"""Requirements-document English, rewritten before the grammar reads it (rules of :mod:`.normalise`).

A specification states what the motion shall be rather than asking for it; each rule turns one of its
constructions into the imperative or the modal the tables read:

- **"shall"** is "must" ("the end effector shall remain below 1.2 m");
- **"it is required / necessary / essential that" + a subjunctive**: "It is required that the path be
  extended by 0.12 m" -> "the path must be extended by 0.12 m";
- **a negative adverbial and the inversion after it**: "At no point shall the trajectory cross over the
  X", "Under no circumstances may the arm ...", "At no time must it ..." -> "the trajectory must never
  cross over the X";
- **the speed as the subject of a passive change**: "its speed shall be reduced by 40%", "the end effector
  speed shall be increased by a factor of 1.5", "the velocity must be lowered near the X" -> "reduce the
  speed by 40%", "increase the speed ...", "lower the speed near the X" (it was a move *closer* to the
  X); a negated one is the imperative negated ("shall not be increased" -> "do not increase the speed");
- **the speed named again**: after the speed was named, "... and reduced near the X", "... and reduce it
  near the X", "it shall then be increased" -> "... and reduce the speed near the X", "increase the
  speed" (the participle alone took the change before it, and "it" an object);
- **"by a factor of N"** is "N times" ("increased by a factor of 1.5": 1.5; "reduced by a factor of 2":
  half) — "factor" was taken for an object;
- **the path cut short, in the passive**: "the path shall be cut short / truncated / terminated once ..."
  -> "the path must stop once ...";
- **the ends kept**: "keep the endpoints fixed", "the start and goal shall remain unchanged", "endpoints
  fixed" -> "endpoints fixed", which the discourse drops beside edits that keep the ends
  (:mod:`.discourse_asides`) and reports otherwise ("endpoints" was taken for an object);
- **turns "exceeding" an angle**: "at every turn exceeding 90°", "corners in excess of 45 degrees" ->
  "... sharper than 90°" (the participle was read as a clause of its own);
- **"first" after a subject in a condition**: "when the end effector first comes within 6 cm of the X" ->
  "when the end effector comes within ...": a stop is at the first entry anyway.

No rule touches a word of a scene object.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

from gelato.language.amounts import NUMBER_WORDS
from gelato.language.tokens import Token

__all__ = ["SPEC_RULES"]

_ObjectWords = Callable[[Sequence[str]], set[int]]

# fmt: off
_MODALS = frozenset(["must", "should", "will", "shall", "may", "can", "would"])
#: "it is <one of these> that ..." only states a requirement
_REQUIRED = frozenset(["required", "necessary", "essential", "mandatory", "imperative", "important",
                       "expected", "desired", "requested", "crucial", "vital", "preferred", "preferable"])
#: verbs in the subjunctive after "it is required that <subject>" ("... the path *be* extended")
_SUBJUNCTIVE = frozenset(["be", "remain", "stay", "stop", "terminate", "end", "finish", "follow", "keep",
                          "go", "move", "pass", "avoid", "never", "not", "reach", "continue", "cross",
                          "travel", "slow", "run", "maintain", "use", "come", "get", "start", "begin",
                          "respect",
                          "approach", "decelerate", "accelerate", "zigzag", "weave", "oscillate", "have",
                          "always"])
#: negative adverbials that invert the clause after them ("at no point shall ...")
_NEGATIVE_ADVERBIALS = (("at", "no", "point"), ("at", "no", "time"), ("at", "no", "moment"),
                        ("under", "no", "circumstances"), ("under", "no", "circumstance"),
                        ("in", "no", "case"),
                        ("on", "no", "account"), ("in", "no", "event"))
#: the words a subject of the motion may have ("the end effector", "the trajectory", "it")
_SUBJECT_WORDS = frozenset(["the", "its", "your", "this", "our", "robot", "robot's", "arm", "arm's",
                            "gripper",
                            "end", "effector", "tool", "hand", "path", "trajectory", "motion", "movement",
                            "route", "tcp", "manipulator", "any", "part", "of", "it", "you", "we", "tip"])
_PRONOUN_SUBJECTS = frozenset(["it", "you", "we", "they"])
#: what may stand before a speed noun in a passive subject ("its speed", "the end effector speed")
_SPEED_OWNERS = frozenset(["the", "its", "your", "their", "our", "this", "robot", "robot's", "arm", "arm's",
                           "gripper", "gripper's", "end", "effector", "effector's", "tool", "tool's", "ee",
                           "tcp", "travel", "traversal", "motion", "movement", "path", "trajectory", "linear",
                           "cartesian", "overall", "current", "nominal"])
_SPEED_NOUNS = frozenset(["speed", "velocity", "pace", "speeds", "velocities", "feedrate"])
#: a passive participle of a change of speed -> its verb
_PARTICIPLES = {"reduced": "reduce", "decreased": "decrease", "lowered": "lower", "cut": "cut",
                "increased": "increase", "raised": "raise", "boosted": "boost", "halved": "halve",
                "doubled": "double", "tripled": "triple", "dropped": "drop", "slowed": "slow",
                "diminished": "diminish", "multiplied": "multiply", "scaled": "scale"}
_BASE_VERBS = frozenset(_PARTICIPLES.values()) - {"slow", "scale", "multiply"}
_TO_BE_AFTER = frozenset(["to"])  # "needs to be", "has to be", "is to be", "ought to be"
_TO_VERBS = frozenset(["needs", "need", "has", "have", "is", "are", "ought", "got"])
#: subordinators after which a subject's "first" only repeats what a stop means
_CONDITIONS = frozenset(["when", "once", "where", "whenever", "until", "as", "soon", "the", "moment"])
# fmt: on


def _new(text: str, like: Token) -> Token:
    return Token(text, like.start, like.end, "word")


def _shall(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "shall" -> "must"; "shan't" -> "must not"."""
    words = [t.text for t in tokens]
    if "shall" not in words and "shan't" not in words:
        return tokens
    taken = object_words(words)
    out: list[Token] = []
    for k, t in enumerate(tokens):
        if k in taken or t.text not in ("shall", "shan't"):
            out.append(t)
        else:
            out += [_new("must", t)] + ([_new("not", t)] if t.text == "shan't" else [])
    return out


def _subject_end(words: Sequence[str], k: int) -> int:
    """Where a subject of the motion that starts at ``words[k]`` ends (exclusive), or ``k`` if none does."""
    if k < len(words) and words[k] in _PRONOUN_SUBJECTS:
        return k + 1
    j = k
    while j < len(words) and j < k + 6 and words[j] in _SUBJECT_WORDS:
        j += 1
    return j if j > k + 1 and words[k] in ("the", "its", "your", "this", "our", "any") else k


def _required_that(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "It is required that the path be extended" -> "the path must be extended"."""
    words = [t.text for t in tokens]
    for k in range(len(words) - 3):
        it_is = (
            tuple(words[k : k + 2]) == ("it", "is") and words[k + 2] in _REQUIRED and words[k + 3] == "that"
        )
        frame = it_is or (words[k] == "it's" and words[k + 1] in _REQUIRED and words[k + 2] == "that")
        if not frame:
            continue
        s = k + (4 if words[k] == "it" else 3)
        verb = next((j for j in range(s, min(len(words), s + 7)) if words[j] in _SUBJUNCTIVE), None)
        if verb is None or any(w in _MODALS for w in words[s:verb]):
            return [*tokens[:k], *tokens[s:]]
        return [*tokens[:k], *tokens[s:verb], _new("must", tokens[verb]), *tokens[verb:]]
    return tokens


def _negative_inversion(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "At no point shall the trajectory cross over the X" -> "the trajectory must never cross over ..."."""
    words = [t.text for t in tokens]
    if "no" not in words:
        return tokens
    for k in range(len(words)):
        n = next((len(p) for p in _NEGATIVE_ADVERBIALS if tuple(words[k : k + len(p)]) == p), 0)
        if not n:
            continue
        m = k + n
        while m < len(words) and tokens[m].kind == "punct":
            m += 1
        if m >= len(words) or words[m] not in _MODALS:
            continue
        end = _subject_end(words, m + 1)
        if end == m + 1:
            continue
        rest = end + (end < len(words) and words[end] == "ever")
        return [*tokens[:k], *tokens[m + 1 : end], _new("must", tokens[m]), _new("never", tokens[m]),
                *tokens[rest:]]  # fmt: skip
    return tokens


def _passive_at(words: Sequence[str], k: int) -> tuple[int, int, str] | None:
    """A passive change of speed whose subject starts at ``words[k]``: (the speed noun's index, the index
    after the participle, the verb), or None."""
    j = k
    while j < len(words) and words[j] in _SPEED_OWNERS:
        j += 1
    if j >= len(words) or words[j] not in _SPEED_NOUNS:
        return None
    noun = j
    j += 1
    if j + 1 < len(words) and words[j] == "of" and words[j + 1] in ("the", "its", "your"):
        j += 2
        while j < len(words) and words[j] in _SPEED_OWNERS:
            j += 1
    negated = False
    if j < len(words) and words[j] in _MODALS:
        j += 1
        if j < len(words) and words[j] in ("not", "never"):
            j, negated = j + 1, True
    elif j + 1 < len(words) and words[j] in _TO_VERBS and words[j + 1] in _TO_BE_AFTER:
        j += 2
    else:
        return None
    if j < len(words) and words[j] in ("then", "also", "additionally", "further"):
        j += 1
    if j + 1 >= len(words) or words[j] != "be" or words[j + 1] not in _PARTICIPLES:
        return None
    verb = _PARTICIPLES[words[j + 1]]
    end = j + 2
    if verb == "slow" and end < len(words) and words[end] == "down":
        end += 1
    return noun, end, ("not " if negated else "") + verb


def _passive_speed(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "its speed shall be reduced by 40%" -> "reduce the speed by 40%"."""
    words = [t.text for t in tokens]
    if not _SPEED_NOUNS & set(words) or "be" not in words:
        return tokens
    taken = object_words(words)
    for k in range(len(words)):
        if k and words[k - 1] in _SPEED_OWNERS:
            continue  # the subject starts at its first word
        found = _passive_at(words, k)
        if found is None or taken & set(range(k, found[1])):
            continue
        noun, end, verb = found
        said = (["do"] if verb.startswith("not ") else []) + verb.split()
        change = [_new(w, tokens[end - 1]) for w in said]
        change += [_new("down", tokens[end - 1])] if verb.endswith("slow") else []
        rewritten = [*change, _new("the", tokens[k]), replace(tokens[noun], text="speed")]
        return [*tokens[:k], *rewritten, *_passive_speed(tokens[end:], object_words)]
    return tokens


def _speed_again(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """After the speed was named: "... and reduced near the X", "... and reduce it near the X", "it shall
    then be increased" -> "... and reduce the speed near the X", "increase the speed"."""
    words = [t.text for t in tokens]
    named = next((k for k, w in enumerate(words) if w in _SPEED_NOUNS), None)
    if named is None or named in object_words(words):
        return tokens
    out = list(tokens[: named + 1])
    k = named + 1
    while k < len(tokens):
        w = words[k]
        after_and = words[k - 1] in ("and", "but", "then", ",") or tokens[k - 1].text == ","
        verb = _PARTICIPLES.get(w) if after_and else None
        if verb is None and w in _BASE_VERBS and k + 1 < len(words) and words[k + 1] == "it":
            verb, k = w, k + 1  # "reduce it near the X": the speed
        if verb is None and w == "it":
            found = _passive_at(["speed", *words[k + 1 :]], 0)  # "it shall then be increased"
            if found is not None:
                _, end, verb = found
                said = (["do"] if verb.startswith("not ") else []) + verb.split()
                out += [_new(s, tokens[k]) for s in said] + [_new("the", tokens[k]), _new("speed", tokens[k])]
                k += end
                continue
        if verb is None:
            out.append(tokens[k])
            k += 1
            continue
        out += [_new(verb, tokens[k]), _new("the", tokens[k]), _new("speed", tokens[k])]
        k += 1
    return out


def _number(token: Token) -> bool:
    return token.kind == "num" or token.text in NUMBER_WORDS


def _by_a_factor(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "by a factor of 1.5" -> "1.5 times"."""
    words = [t.text for t in tokens]
    if "factor" not in words:
        return tokens
    taken = object_words(words)
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        opens = tuple(words[k : k + 4]) in (("by", "a", "factor", "of"), ("with", "a", "factor", "of"))
        if opens and k + 4 < len(tokens) and _number(tokens[k + 4]) and k + 2 not in taken:
            out += [tokens[k + 4], _new("times", tokens[k + 2])]
            k += 5
            continue
        bare = tuple(words[k : k + 3]) == ("a", "factor", "of") and k + 1 not in taken
        if bare and k + 3 < len(tokens) and _number(tokens[k + 3]):
            out += [tokens[k + 3], _new("times", tokens[k + 1])]
            k += 4
            continue
        out.append(tokens[k])
        k += 1
    return out


def _first_entry(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "when the end effector first comes within ..." -> "when the end effector comes within ..."."""
    words = [t.text for t in tokens]
    if "first" not in words:
        return tokens
    drop = set()
    for k, w in enumerate(words):
        if w not in _CONDITIONS:
            continue
        end = _subject_end(words, k + 1)
        if end > k + 1 and end < len(words) and words[end] == "first":
            drop.add(end)
    return [t for k, t in enumerate(tokens) if k not in drop]


# fmt: off
_TURNS = frozenset(["turn", "turns", "corner", "corners", "bend", "bends", "curve", "curves", "kink", "kinks",
                    "angle", "angles", "direction", "changes"])
_EXCEEDING = (("exceeding",), ("surpassing",), ("in", "excess", "of"), ("which", "exceeds"),
              ("which", "exceed"))
# fmt: on


def _turns_exceeding(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "every turn exceeding 90°" -> "every turn sharper than 90°"."""
    words = [t.text for t in tokens]
    if _TURNS.isdisjoint(words):
        return tokens
    taken = object_words(words)
    for k in range(1, len(words)):
        n = next((len(p) for p in _EXCEEDING if tuple(words[k : k + len(p)]) == p), 0)
        if (
            n
            and words[k - 1] in _TURNS
            and k - 1 not in taken
            and k + n < len(tokens)
            and _number(tokens[k + n])
        ):
            than = [_new("sharper", tokens[k]), _new("than", tokens[k + n - 1])]
            return [*tokens[:k], *than, *_turns_exceeding(tokens[k + n :], object_words)]
    return tokens


_CUT_SHORT = (
    ("cut", "short"),
    ("cut", "off"),
    ("truncated",),
    ("terminated",),
    ("stopped",),
    ("ended",),
    ("halted",),
    ("interrupted",),
)


def _passive_cut(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "the path must be cut short once ..." -> "the path must stop once ..."."""
    words = [t.text for t in tokens]
    for k in range(1, len(words) - 1):
        if words[k] != "be" or words[k - 1] not in _MODALS:
            continue
        n = next((len(p) for p in _CUT_SHORT if tuple(words[k + 1 : k + 1 + len(p)]) == p), 0)
        if n and not object_words(words[k : k + 1 + n]):
            stop = Token("stop", tokens[k].start, tokens[k + n].end, "word")
            return [*tokens[:k], stop, *tokens[k + 1 + n :]]
    return tokens


_ENDS = (
    ("endpoints",),
    ("end", "points"),
    ("endpoint",),
    ("the", "endpoints"),
    ("the", "end", "points"),
    ("both", "endpoints"),
    ("both", "ends"),
    ("the", "ends"),
    ("start", "and", "goal"),
    ("the", "start", "and", "goal"),
    ("start", "and", "end"),
    ("the", "start", "and", "end"),
    ("start", "and", "end", "points"),
    ("the", "start", "and", "end", "points"),
)
_KEPT = (
    ("fixed",),
    ("unchanged",),
    ("in", "place"),
    ("where", "they", "are"),
    ("as", "they", "are"),
    ("pinned",),
    ("locked",),
    ("untouched",),
    ("the", "same"),
)
_KEPT_WORDS = frozenset(p[-1] for p in _KEPT)
_STAYING = frozenset(
    ["keep", "leave", "hold", "are", "stay", "remain", "must", "should", "shall", "will", "be", "to"]
)


def _ends_kept(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "keep the endpoints fixed", "the start and goal must remain unchanged" -> "endpoints fixed"."""
    words = [t.text for t in tokens]
    if _KEPT_WORDS.isdisjoint(words):
        return tokens
    for k in range(len(words)):
        n = next((len(p) for p in _ENDS if tuple(words[k : k + len(p)]) == p), 0)
        if not n or object_words(words[k : k + n]):
            continue
        first = k
        while first > 0 and words[first - 1] in ("keep", "leave", "hold"):
            first -= 1
        j = k + n
        while j < len(words) and words[j] in _STAYING:
            j += 1
        m = next((len(p) for p in _KEPT if tuple(words[j : j + len(p)]) == p), 0)
        if m:
            kept = [_new("endpoints", tokens[first]), _new("fixed", tokens[j + m - 1])]
            return [*tokens[:first], *kept, *_ends_kept(tokens[j + m :], object_words)]
    return tokens


_Rule = Callable[[list[Token], _ObjectWords], list[Token]]
#: the rules in the order they run, after the chat rules of :mod:`.normalise_chat`
SPEC_RULES: tuple[_Rule, ...] = (_shall, _required_that, _negative_inversion, _passive_speed, _speed_again,
                                 _by_a_factor, _passive_cut, _ends_kept,
                                 _first_entry, _turns_exceeding)  # fmt: skip
