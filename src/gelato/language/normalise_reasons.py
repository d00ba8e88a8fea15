"""Reasons and a narrative's framing, dropped before the grammar reads an instruction (rules of
:mod:`.normalise`, run first).

- **a reason clause**: "..., because it's fragile", "..., since there's a lamp overhead", "..., as the
  cable might snag", "Since the vase is fragile, ...": a reason asks for nothing, so it goes — from its
  word to the end of the sentence (or, opening the sentence, to its first comma). A reason that asks for
  a change itself ("because I want it slower", "since it should stay 10 cm away") stays, and is read or
  reported. Its nouns are never object names ("the scanner takes over" names no object).
  "as" is a reason only with a subject and a verb of state or a modal after it ("as it's fragile", "as
  the cable might snag"): "as it passes the vase" is a time (:mod:`.normalise`);
- **a clause that changes nothing**: "leave everything as it is", "everything else can stay as it is",
  "let it run as planned", "start out as usual", "follow the path as it is", "finish at the goal as
  before", "and then it's done", "that's all": a clause ending in "as usual / as planned / as before /
  as it is / as it was / as normal", or saying it is done, with no amount and no negation;
- **a narrative's connectives**: "First of all", "Last of all", "To begin with", "Start by / Begin by /
  Start off by" + an -ing form ("Start by raising the path" is "raising the path"), and "first" opening
  a sentence;
- **a complaint by a verb of dislike**: "I hate how fast it takes the turns", "I dislike that it goes so
  close", "it bugs me how fast ...": the dislike is "don't like", so the change it names is negated
  (asked the other way), as "I don't like how close it gets" is;
- **"let it reach the goal first; after that, ..."**: "after reaching the goal, ..." (what follows is
  beyond the goal: an extension).

No rule touches a word of a scene object.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from gelato.language.amounts import find_amounts
from gelato.language.function_words import NEGATIONS
from gelato.language.tokens import Token

__all__ = ["REASON_RULES"]

_ObjectWords = Callable[[Sequence[str]], set[int]]

# fmt: off
_SENTENCE_ENDS = frozenset([".", "!", "?", ";"])
_CLAUSE_ENDS = _SENTENCE_ENDS | {",", ":", "—", "–"}
_REASON_WORDS = frozenset(["because", "since", "as", "cause", "'cause", "coz", "cuz"])
#: subjects after which "as" / "since" open a reason
_SUBJECTS = frozenset(["it", "it's", "its", "the", "they", "they're", "there", "there's", "we", "we're", "i",
                       "i'm", "this", "that", "that's", "these", "those", "nothing", "something", "our", "my",
                       "your", "you", "you're", "he", "she", "a", "an", "otherwise", "people", "someone"])
#: verbs of state and modals that make "as <subject> ..." a reason ("as it's fragile", "as the X might ...")
_STATIVE = frozenset(["is", "are", "was", "were", "'s", "might", "may", "could", "would", "will", "can",
                      "tends", "tend", "has", "have", "had", "must", "should", "isn't", "aren't", "won't",
                      "can't", "doesn't", "don't", "likes", "like", "gets", "get"])
#: words that make a reason a request after all ("because I want it slower")
_ASKING = frozenset(["please", "want", "wants", "need", "needs", "i'd", "we'd", "prefer", "should", "must",
                     "ought", "shouldn't", "mustn't"])
#: the endings of a clause that keeps things as they are
_AS_BEFORE = (("as", "usual"), ("as", "planned"), ("as", "before"), ("as", "it", "is"), ("as", "it", "was"),
              ("as", "is"), ("as", "normal"), ("as", "always"), ("as", "they", "are"), ("as", "they", "were"),
              ("like", "before"), ("like", "normal"), ("as", "things", "are"))
_DONE = (("it's", "done"), ("it", "is", "done"), ("that's", "it"), ("that's", "all"), ("we're", "done"),
         ("you're", "done"), ("done",))
_FILLER_BEFORE_DONE = frozenset(["and", "then", "after", "that", "so"])
_OPENERS = (("first", "of", "all"), ("last", "of", "all"), ("to", "begin", "with"), ("to", "start", "with"),
            ("start", "off", "by"), ("start", "out", "by"), ("start", "by"), ("begin", "by"),
            ("firstly",), ("lastly",))
_REACH = frozenset(["reach", "get to", "arrive at", "hit", "complete", "finish"])
_GOALS = frozenset(["goal", "end", "target", "path", "trajectory"])
_AFTER_THAT = (("after", "that"), ("and", "then"), ("then",), ("after", "this"), ("afterwards",))
# fmt: on


def _clauses(tokens: Sequence[Token]) -> list[tuple[int, int]]:
    """(start, end) of each stretch between clause punctuation."""
    out, start = [], 0
    for k, t in enumerate(tokens):
        if t.text in _CLAUSE_ENDS:
            out.append((start, k))
            start = k + 1
    out.append((start, len(tokens)))
    return [(s, e) for s, e in out if e > s]


def _ends_with(words: Sequence[str], endings: Sequence[tuple[str, ...]]) -> bool:
    return any(tuple(words[-len(e) :]) == e for e in endings if len(words) >= len(e))


def _plain(tokens: Sequence[Token], words: Sequence[str]) -> bool:
    """No amount and no negation: nothing a clause that keeps things could also ask."""
    return not find_amounts(list(words)) and not NEGATIONS.intersection(words) and "no" not in words


def _sentence_end(tokens: Sequence[Token], k: int) -> int:
    return next((j for j in range(k, len(tokens)) if tokens[j].text in _SENTENCE_ENDS), len(tokens))


def _reason_at(tokens: Sequence[Token], words: Sequence[str], k: int) -> int:
    """The end of a reason clause opening at ``k`` (0 when none opens there)."""
    w = words[k]
    if w not in _REASON_WORDS:
        return 0
    before = words[k - 1] if k else "."
    opening = before in _SENTENCE_ENDS
    after = words[k + 1 : k + 6]
    if w in ("as", "since") and (not after or after[0] not in _SUBJECTS):
        return 0
    if w == "as" and not _STATIVE.intersection(after):
        return 0
    if w != "because" and not opening and before not in (",", "—", "–"):
        return 0
    end = _sentence_end(tokens, k)
    if opening:
        end = next((j for j in range(k, end) if words[j] == ","), 0)
        if not end:
            return 0
    said = words[k:end]
    if _ASKING.intersection(said) or find_amounts(list(said)):
        return 0
    return end


def _reasons(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "Slow down near the X, since it topples easily." -> "Slow down near the X, ."."""
    words = [t.text for t in tokens]
    if not _REASON_WORDS.intersection(words):
        return tokens
    taken = object_words(words)
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        end = _reason_at(tokens, words, k) if k not in taken else 0
        if end:
            k = end + 1 if end < len(tokens) and words[end] == "," else end
            continue
        out.append(tokens[k])
        k += 1
    return out


def _keeping(words: Sequence[str]) -> bool:
    if _ends_with(words, _AS_BEFORE):
        return True
    if not _ends_with(words, _DONE):
        return False
    done = next(len(e) for e in _DONE if len(words) >= len(e) and tuple(words[-len(e) :]) == e)
    return all(w in _FILLER_BEFORE_DONE for w in words[:-done])


def _unchanged(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "Raise the path by 3 cm; after that, leave everything as it is." -> "Raise the path by 3 cm;"."""
    words = [t.text for t in tokens]
    if not {"as", "like", "done", "that's", "it's"}.intersection(words):
        return tokens
    taken = object_words(words)
    drop: set[int] = set()
    for s, e in _clauses(tokens):
        said = words[s:e]
        if any(k in taken for k in range(s, e)) or not _keeping(said) or not _plain(tokens[s:e], said):
            continue
        drop.update(range(s, e))
        if e < len(tokens) and words[e] == ",":
            drop.add(e)
    return [t for k, t in enumerate(tokens) if k not in drop]


def _clause_start(words: Sequence[str], k: int) -> bool:
    return k == 0 or words[k - 1] in _CLAUSE_ENDS or words[k - 1] in ("and", "then")


def _openers(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "Start by raising the path by 3 cm" -> "raising the path by 3 cm"; "last of all make sure ..." ->
    "make sure ..."."""
    words = [t.text for t in tokens]
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        n = 0
        if _clause_start(words, k):
            n = next((len(o) for o in _OPENERS if tuple(words[k : k + len(o)]) == o), 0)
            if n and words[k] in ("start", "begin"):
                following = words[k + n] if k + n < len(words) else ""
                n = n if following.endswith("ing") else 0
            if not n and words[k] == "first" and (k == 0 or words[k - 1] in _SENTENCE_ENDS):
                n = 1
        if n:
            k += n
            if k < len(tokens) and words[k] == ",":
                k += 1
            continue
        out.append(tokens[k])
        k += 1
    return out


def _reached_first(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "Let it reach the goal first; after that, carry on 5 cm" -> "after reaching the goal, ..."."""
    words = [t.text for t in tokens]
    if "first" not in words:
        return tokens
    for s, e in _clauses(tokens):
        said = words[s:e]
        if said[-1:] != ["first"] or not _GOALS.intersection(said[-3:]):
            continue
        core = [w for w in said[:-1] if w not in ("let", "have", "it", "the", "you")]
        if " ".join(core[:-1]) not in _REACH:
            continue
        j = e + 1 if e < len(tokens) and words[e] in _CLAUSE_ENDS else e
        n = next((len(a) for a in _AFTER_THAT if tuple(words[j : j + len(a)]) == a), 0)
        if not n:
            continue
        rest = j + n + (1 if j + n < len(words) and words[j + n] == "," else 0)
        like = tokens[s]
        made = [Token(w, like.start, tokens[e - 1].end, "word") for w in ("after", "reaching", "the", "goal")]
        return [*tokens[:s], *made, Token(",", tokens[e - 1].end, tokens[e - 1].end, "punct"), *tokens[rest:]]
    return tokens


#: verbs of dislike, and what complains with "me" after it ("it bugs me how ...")
_DISLIKES = frozenset(["hate", "hates", "dislike", "dislikes", "detest", "detests", "loathe", "loathes"])
_BOTHERS = frozenset(["bugs", "annoys", "bothers", "irritates"])
#: what a complaint's clause opens with ("... how fast", "... that it rushes", "... the way it turns")
_SUBJECTS_IT = frozenset(["it", "this", "that"])
_COMPLAINT_OPENS = (("how",), ("that",), ("the", "way"), ("it", "when"), ("when",))


def _dislikes(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "I hate how fast ...", "it bugs me that ..." -> "I don't like how fast ...", "I don't like that
    ..."."""
    words = [t.text for t in tokens]
    if not (_DISLIKES | _BOTHERS).intersection(words):
        return tokens
    taken = object_words(words)
    for k, w in enumerate(words):
        if k in taken:
            continue
        if w in _DISLIKES and k and words[k - 1] in ("i", "we", "really", "just", "honestly"):
            span, rest = (k, k + 1), k + 1
        elif w in _BOTHERS and k and words[k - 1] in _SUBJECTS_IT and words[k + 1 : k + 2] == ["me"]:
            span, rest = (k - 1, k + 2), k + 2
        else:
            continue
        if not any(tuple(words[rest : rest + len(o)]) == o for o in _COMPLAINT_OPENS):
            continue
        first, last = tokens[span[0]], tokens[span[1] - 1]
        made = [Token(x, first.start, last.end, "word") for x in ("i", "don't", "like")]
        if w in _DISLIKES:
            made = made[1:]
        return [*tokens[: span[0]], *made, *tokens[span[1] :]]
    return tokens


_Rule = Callable[[list[Token], _ObjectWords], list[Token]]
#: the rules in the order they run, first of all rules
REASON_RULES: tuple[_Rule, ...] = (_reasons, _reached_first, _unchanged, _openers, _dislikes)
