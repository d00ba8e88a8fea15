"""Terse keyword notes ("height: max 1.1 m", "downhill -> x0.5", "sine, A = 20 mm", "post-goal: continue
0.2 m up", "no flying over: keyboard"), rewritten before the grammar reads them (rules of :mod:`.normalise`).

- **a key whose value completes it**: a key that wants an object or an amount after it ("no flying over:",
  "avoid:", "stop:", "keep away from:") loses its colon ("no flying over keyboard"), and so does a height
  or axis key before a limit ("height: max 1.1 m", "z: min 0.9" -> "height at most 1.1 m", "z at least
  0.9"; "max" / "min" before a number after any key are "at most" / "at least");
- **a factor written as a product**: "x0.5", "×2" glued to their number after a key, an arrow (read as
  ":" by :func:`~gelato.language.tokens.tokenize`) or a speed word -> "0.5 times the speed";
- **a symbol for an amplitude**: "A = 20 mm", "amp = 2 cm" -> "amplitude 20 mm";
- **an end of the path as a prefix**: "post-goal", "post goal" -> "after the goal"; "pre-start" ->
  "before the start";
- **the goal reached, said with a subject after the change**: "keep going a bit after it reaches the goal",
  "continue 5 cm once the arm gets to the goal" -> "... after the goal" (a time on the path, which "after
  it reaches" as a clause of its own hid from the extension).

No rule touches a word of a scene object.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from gelato.language.tokens import Token

__all__ = ["TERSE_RULES"]

_ObjectWords = Callable[[Sequence[str]], set[int]]

# fmt: off
#: last words of a key that wants its object or amount after it ("no flying over:", "stop:")
_WANTING = frozenset(["over", "above", "below", "under", "near", "past", "from", "around", "avoid", "stop",
                      "beside", "of", "clear"])
#: keys of a limit on a height or an axis ("height: max 1.1 m")
_LIMIT_KEYS = frozenset(["height", "altitude", "elevation", "x", "y", "z"])
_LIMITS = {"max": ("at", "most"), "maximum": ("at", "most"), "min": ("at", "least"),
           "minimum": ("at", "least")}
_SPEED_WORDS = frozenset(["speed", "vel", "velocity", "pace"])
_AMPLITUDE_SYMBOLS = frozenset(["a", "amp"])
_PREFIXED_ENDS = {("post", "goal"): ("after", "the", "goal"), ("post", "end"): ("after", "the", "goal"),
                  ("pre", "start"): ("before", "the", "start")}
#: subjects of "after it reaches the goal" and the verbs of reaching
_REACHERS = (("it",), ("you",), ("the", "arm"), ("the", "gripper"), ("the", "robot"), ("the", "tool"))
_REACHING = (("reaches",), ("has", "reached"), ("'s", "reached"), ("gets", "to"), ("arrives", "at"),
             ("hits",), ("is", "at"), ("makes", "it", "to"))
_AFTER = frozenset(["after", "once", "when"])
# fmt: on


def _word(text: str, like: Token) -> Token:
    return Token(text, like.start, like.end, "word")


def _opening(tokens: Sequence[Token], k: int) -> int:
    """Index of the first token of the clause ``tokens[k]`` is in."""
    while k > 0 and tokens[k - 1].kind != "punct":
        k -= 1
    return k


def _keys(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "no flying over: keyboard" -> "no flying over keyboard"; "height: max 1.1 m" -> "height at most
    1.1 m"; "speed: max 0.2 m/s" keeps its colon ("at most 0.2 m/s")."""
    out: list[Token] = []
    for k, t in enumerate(tokens):
        nxt = tokens[k + 1] if k + 1 < len(tokens) else None
        if t.text in _LIMITS and nxt is not None and nxt.kind == "num" and out and out[-1].text == ":":
            if len(out) >= 2 and out[-2].text in _LIMIT_KEYS and _opening(out, len(out) - 2) == len(out) - 2:
                out.pop()  # "height: max 1.1 m": the limit of the height
            out += [_word(w, t) for w in _LIMITS[t.text]]
            continue
        if t.text == ":" and nxt is not None and out:
            first = _opening(out, len(out) - 1)
            key = [x.text for x in out[first:]]
            if len(key) <= 4 and key[-1] in _WANTING and not object_words(key):
                continue
        out.append(t)
    return out


def _products(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "downhill -> x0.5", "speed ×2" -> "downhill : 0.5 times the speed", "speed 2 times the speed"."""
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        t = tokens[k]
        nxt = tokens[k + 1] if k + 1 < len(tokens) else None
        after = k == 0 or tokens[k - 1].text == ":" or tokens[k - 1].text in _SPEED_WORDS
        if t.text in ("x", "×") and nxt is not None and nxt.kind == "num" and nxt.start == t.end and after:
            out += [nxt, _word("times", nxt), _word("the", nxt), _word("speed", nxt)]
            k += 2
            continue
        out.append(t)
        k += 1
    return out


def _symbols(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "A = 20 mm" -> "amplitude 20 mm"; "post-goal" -> "after the goal"."""
    named = object_words([t.text for t in tokens])
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        t = tokens[k]
        nxt = tokens[k + 1].text if k + 1 < len(tokens) else ""
        after = tokens[k + 2] if k + 2 < len(tokens) else None
        if t.text in _AMPLITUDE_SYMBOLS and nxt == "=" and after is not None and after.kind == "num":
            out.append(_word("amplitude", t))
            k += 2
            continue
        ends = _PREFIXED_ENDS.get((t.text, nxt))
        if ends and not named & {k, k + 1}:
            out += [_word(w, t) for w in ends]
            k += 2
            continue
        out.append(t)
        k += 1
    return out


def _match(words: Sequence[str], k: int, options: Sequence[tuple[str, ...]]) -> int:
    return next((len(o) for o in options if tuple(words[k : k + len(o)]) == o), 0)


def _goal_reached(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "keep going a bit after it reaches the goal" -> "keep going a bit after the goal" (only after the
    change: at the opening of a sentence, "once the arm gets to the goal, ..." is read already)."""
    words = [t.text for t in tokens]
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        t = tokens[k]
        if t.text in _AFTER and k > 0 and tokens[k - 1].kind != "punct":
            who = _match(words, k + 1, _REACHERS)
            verb = _match(words, k + 1 + who, _REACHING) if who else 0
            end = k + 1 + who + verb
            if verb and words[end : end + 2] in (["the", "goal"], ["the", "end"]):
                out += [_word("after", t), tokens[end], tokens[end + 1]]
                k = end + 2
                continue
        out.append(t)
        k += 1
    return out


TERSE_RULES = (_symbols, _products, _keys, _goal_reached)
