"""An email's, a question's and a British speaker's wording, rewritten before the grammar reads it (rules
of :mod:`.normalise`).

- **a label before a colon** opening the request: "Quick one:", "Quick question:", "One more thing:",
  "Small request:", "A little favour:" ask nothing ("quick" is no speed) and are dropped;
- **a request asked as a question**: "What if it took the corners faster?", "Is there a way to route it
  so it never passes above the X?", "Is it possible for it to ...?", "Would it be possible to ...?" ->
  "it took the corners faster", "route it so ...": the question's frame asks nothing of its own;
- **British wording**: "whilst" / "amongst" -> "while" / "among"; "go easy on the speed" / "go easy" ->
  "slow down"; a tag after the request ("..., there's a love", "..., would you?", "..., will you?",
  "..., if you would", "..., ta") is dropped;
- **a hyphenated "zig-zag"**: "zig-zagged", "zig-zagging" are one word ("zigzagged").

No rule touches a word of a scene object.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import replace

from gelato.language.tokens import Token

__all__ = ["MAIL_RULES"]

_ObjectWords = Callable[[Sequence[str]], set[int]]

# fmt: off
#: words of a label before ":" ("quick one", "one more thing", "a small request")
_LABEL_WORDS = frozenset(["a", "one", "quick", "small", "little", "tiny", "last", "more", "another", "final",
                          "just", "brief"])
_LABEL_HEADS = frozenset(["one", "question", "thing", "request", "favour", "favor", "note", "ask", "change",
                          "tweak", "point", "q"])
#: a question's frame before its request, as word sequences (the longest first)
_QUESTION_FRAMES = (
    ("is", "there", "any", "way", "to"), ("is", "there", "a", "way", "to"),
    ("is", "there", "some", "way", "to"),
    ("would", "it", "be", "possible", "for", "it", "to"), ("would", "it", "be", "possible", "to"),
    ("is", "it", "possible", "for", "it", "to"), ("is", "it", "possible", "to"),
    ("is", "there", "any", "way", "for", "it", "to"), ("is", "there", "a", "way", "for", "it", "to"),
    ("what", "if"), ("how", "about", "if"),
)
_WORDS = {"whilst": "while", "amongst": "among"}
#: tags after a request that ask nothing ("..., there's a love", "..., would you?")
_TAGS = (("there's", "a", "love"), ("there", "is", "a", "love"), ("would", "you"), ("will", "you"),
         ("won't", "you"), ("could", "you"), ("can", "you"), ("if", "you", "would"), ("if", "you", "could"),
         ("ta",), ("cheers",), ("mate",), ("love",), ("thanks",))
# fmt: on


def _word(text: str, like: Token) -> Token:
    return Token(text, like.start, like.end, "word")


def _opens(tokens: Sequence[Token], k: int) -> bool:
    return k == 0 or tokens[k - 1].kind == "punct"


def _labels(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "Quick one: after it passes the X, ..." -> ": after it passes the X, ..."."""
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        j = k
        while j < len(tokens) and j - k < 4 and tokens[j].text in _LABEL_WORDS | _LABEL_HEADS:
            j += 1
        label = j > k and tokens[j - 1].text in _LABEL_HEADS and j < len(tokens)
        label = label and tokens[j].text in (":", "—")
        if _opens(tokens, k) and label and not object_words([t.text for t in tokens[k:j]]):
            k = j
            continue
        out.append(tokens[k])
        k += 1
    return out


def _questions(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "What if it took the corners faster?" -> "it took the corners faster?"."""
    words = [t.text for t in tokens]
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        frame = next((f for f in _QUESTION_FRAMES if tuple(words[k : k + len(f)]) == f), None)
        if frame and _opens(tokens, k) and k + len(frame) < len(tokens):
            k += len(frame)
            continue
        out.append(tokens[k])
        k += 1
    return out


def _british(tokens: list[Token], object_words: _ObjectWords) -> list[Token]:
    """ "whilst" -> "while"; "go easy on the speed" -> "slow down"; "..., there's a love" -> "...";
    "zig-zagged" -> "zigzagged"."""
    named = object_words([t.text for t in tokens])
    out: list[Token] = []
    k = 0
    while k < len(tokens):
        t = tokens[k]
        nxt = tokens[k + 1].text if k + 1 < len(tokens) else ""
        tag = _tag_at(tokens, k)
        if k in named:
            out.append(t)
        elif tag:
            k += tag
            continue
        elif t.text in _WORDS:
            out.append(replace(t, text=_WORDS[t.text]))
        elif t.text == "zig" and nxt.startswith("zag") and k + 1 not in named:
            out.append(Token("zig" + nxt, t.start, tokens[k + 1].end, "word"))
            k += 2
            continue
        elif t.text in ("go", "take") and nxt == "easy":
            out += [_word("slow", t), _word("down", tokens[k + 1])]
            k += _easy_on(tokens, k)
            continue
        else:
            out.append(t)
        k += 1
    return out


def _easy_on(tokens: Sequence[Token], k: int) -> int:
    """How many tokens from ``tokens[k]`` are "go easy (on the speed / on it)"."""
    words = [t.text for t in tokens[k + 2 : k + 5]]
    if words[:1] != ["on"]:
        return 2
    if words[1:] in (["the", "speed"], ["the", "pace"]):
        return 5
    return 4 if words[1:2] == ["it"] else 3


def _tag_at(tokens: Sequence[Token], k: int) -> int:
    """How many tokens from ``tokens[k]`` are a tag after a comma that ends the sentence ("..., there's a
    love.", "..., would you?"), or 0."""
    if k == 0 or tokens[k - 1].text != ",":
        return 0
    words = [t.text for t in tokens]
    for tag in _TAGS:
        end = k + len(tag)
        if tuple(words[k:end]) == tag and (end == len(tokens) or words[end] in (".", "!", "?")):
            return len(tag)
    return 0


MAIL_RULES = (_labels, _questions, _british)
