"""The seventh set's wording, rewritten before the grammar reads it (rules of :mod:`.normalise`, continued).

- **a signed speed change**: "plus 5 cm/s", "+ 2 cm/s", "minus 3 cm/s", "plus 20 %" -> "5 cm/s faster",
  "2 cm/s faster", "3 cm/s slower", "20 % faster": a speed said with a sign is a change of speed, never a
  constant speed ("going up: plus 5 cm/s" is a climb rising faster by 0.05 m/s); a length keeps its sign
  ("minus 2 cm amplitude" stays the error it is);
- **cutting the path where it first comes near an object**: "truncate the trajectory where it first gets
  within 8 cm of the X", "cut off the path when it comes within 5 cm of the X", "end the motion where it
  gets near the X" -> "stop when it gets within ...": a stop there, never a distance;
- **the teacher's "you" + a verb of change**: "you slow down in tight bends", "you make them soft", "you
  go around it instead", "you continue 20 cm to the right" -> the verb alone, as the imperative: a
  statement to "you" is a request. "you are too close to X", "you reach the goal", "you get near the X"
  (a state or an arrival, the tables' conditions) and "when / if / once / as soon as you ..." keep
  their subject;
- **a "there's / there are ..." sentence after a request, asking nothing** ("..., ok? there's eggs and
  stuff down there") is context and goes: it names what is there, never a move ("there" is no
  direction). One with a request word ("there should be no ...", "there's a vase, go around it": a
  clause after it) or opening the instruction stays.

No rule touches a word of a scene object.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

from gelato.language.amounts import find_amounts
from gelato.language.discourse_context import REQUEST_WORDS
from gelato.language.tokens import Token

__all__ = ["VOICE_RULES"]

_ObjectWords = Callable[[Sequence[str]], set[int]]

# fmt: off
_SIGNS = {"plus": "faster", "+": "faster", "minus": "slower"}
#: verbs of cutting the path short, and the particle some take ("cut *off*", "cut *short*")
_CUTTING = frozenset(["truncate", "truncating", "end", "ending", "terminate", "terminating", "cut", "cutting",
                      "finish", "finishing", "stop", "stopping"])
_CUT_PARTICLES = frozenset(["off", "short"])
_CUT_DETERMINERS = frozenset(["the", "your", "this", "my", "our", "its"])
_CUT_NOUNS = frozenset(["trajectory", "path", "motion", "movement", "route", "run"])
_CUT_WHEN = frozenset(["where", "when", "once", "wherever"])
_CUT_SUBJECTS = frozenset(["it", "you", "we", "the gripper", "the robot"])
#: verbs after a "you" that are requests ("you slow down", "you make them soft", "you continue ...")
_YOU_VERBS = frozenset([
    "slow", "speed", "move", "go", "make", "keep", "continue", "carry", "stay", "stop", "avoid", "accelerate",
    "decelerate", "smooth", "round", "shift", "raise", "lower", "zigzag", "weave", "follow", "take", "steer",
    "never", "always", "multiply", "halve", "double", "add", "end", "finish", "push", "travel", "head",
    "increase", "reduce", "drop", "ramp", "do", "don't", "dont", "extend", "pass", "fly", "hold",
])
#: words before "you" that make it the subject of a condition or a question ("when you ...", "can you")
_NOT_A_REQUEST_BEFORE = frozenset([
    "when", "whenever", "if", "once", "as", "soon", "after", "before", "until", "till", "while", "where",
    "wherever", "can", "could", "would", "will", "do", "did", "should", "may", "might", "that", "because",
    "since", "than", "unless", "each", "every", "time", "how", "what",
    "who", "whether", "let", "want", "need", "see", "thank", "thanks", "tell", "told", "ask", "asked",
])
# fmt: on


def _signed_changes(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "plus 5 cm/s", "minus 3 cm/s", "plus 20 %" -> "5 cm/s faster", "3 cm/s slower", "20 % faster"."""
    words = [t.text for t in tokens]
    if not _SIGNS.keys() & set(words):
        return tokens
    taken = object_words(words)
    amounts = {a.start: a for a in find_amounts(words) if a.kind in ("speed", "percent")}
    signed = {a.start: a for a in amounts.values() if words[a.start] == "minus"}
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        w = words[k]
        amount = amounts.get(k + 1) if w in _SIGNS else None
        if amount is None and w == "minus":
            amount = signed.get(k)  # the sign read into the amount ("minus 3 cm/s": -0.03 from "minus")
        if amount is not None and k not in taken:
            body = tokens[k + 1 : amount.end]
            out += body
            out.append(replace(tokens[amount.end - 1], text=_SIGNS[w], kind="word"))
            k = amount.end
            continue
        out.append(tokens[k])
        k += 1
    return out


def _cut_where(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "truncate the trajectory where it first gets within 8 cm of the X" -> "stop when it gets within 8 cm
    of the X" (also "cut off / cut short / end the path when it comes near the X")."""
    words = [t.text for t in tokens]
    taken = object_words(words)
    for k, w in enumerate(words):
        if w not in _CUTTING or k in taken:
            continue
        j = k + 1
        if j < len(words) and words[j] in _CUT_PARTICLES:
            j += 1
        if j < len(words) and words[j] in _CUT_DETERMINERS:
            j += 1
        if j >= len(words) or words[j] not in _CUT_NOUNS or j in taken:
            continue
        j += 1
        if j < len(words) and words[j] in _CUT_PARTICLES:
            j += 1
        if j >= len(words) or words[j] not in _CUT_WHEN:
            continue
        s = j + 1
        size = next((n for n in (2, 1) if " ".join(words[s : s + n]) in _CUT_SUBJECTS), 0)
        if not size:
            continue
        e = s + size
        rest = tokens[e + 1 :] if e < len(words) and words[e] in ("first", "just", "ever") else tokens[e:]
        stop = replace(tokens[k], text="stop")
        when = replace(tokens[j], text="when")
        return [*tokens[:k], stop, when, *tokens[s:e], *rest]
    return tokens


def _you_requests(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "you slow down in tight bends", "so you never move over it" -> "slow down in tight bends", "so never
    move over it": "you" and a verb of change, as a statement, is the imperative."""
    words = [t.text for t in tokens]
    if "you" not in words:
        return tokens
    taken = object_words(words)
    drop = set()
    for k, w in enumerate(words):
        if w != "you" or k in taken or k + 1 >= len(words) or words[k + 1] not in _YOU_VERBS:
            continue
        if k > 0 and tokens[k - 1].kind != "punct" and words[k - 1] in _NOT_A_REQUEST_BEFORE:
            continue
        if words[k + 1] == "do" and (k + 2 >= len(words) or words[k + 2] not in ("not", "n't")):
            continue  # "you do it" is no request of a kind the tables read
        drop.add(k)
    return [t for k, t in enumerate(tokens) if k not in drop]


_SENTENCE_MARKS = frozenset([".", "!", "?", ";"])


def _there_context(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "dont go lower than 85 cm ok? there's eggs and stuff down there" -> "... ok?": an existential
    sentence after a request, with no request of its own, is context."""
    words = [t.text for t in tokens]
    for k in range(1, len(words) - 1):
        opens = words[k] == "there's" or (words[k] == "there" and words[k + 1] in ("is", "are"))
        if not opens or tokens[k - 1].text not in _SENTENCE_MARKS:
            continue
        end = next((j for j in range(k, len(words)) if tokens[j].text in _SENTENCE_MARKS), len(words))
        said = words[k:end]
        if any(t.kind == "num" for t in tokens[k:end]) or any(
            w in REQUEST_WORDS or w.endswith("n't") or w == "," for w in said
        ):
            continue
        return [*tokens[:k], *_there_context(tokens[end:], object_words)]
    return tokens


_Rule = Callable[[list[Token], _ObjectWords], list[Token]]
#: the rules in the order they run, after the chat rules of :mod:`.normalise_chat`
VOICE_RULES: tuple[_Rule, ...] = (_signed_changes, _cut_where, _you_requests, _there_context)
