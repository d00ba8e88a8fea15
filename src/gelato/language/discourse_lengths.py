"""A length said alone after the distance or extension it completes, settled after an instruction was read.

"Give the X a wide berth, | at least 30 cm", "Keep your distance from the X, | no closer than 10 cm",
"carry on a little further in the same direction, | about 40 mm": the part after the comma only gives the
change before it its length (a distance's ``min_distance``, an extension's ``amount``), never an unsupported
part of its own. Only a part that says nothing besides its one length and a bound that agrees with the change
(a minimum for keeping away; no bound, or an approximation, for an extension) fills it, and only a change of
the same sentence (or of the sentence right before: "Keep away from the X. At least 30 cm.") that has no
length yet; any other part is left as it was.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from gelato.language.amounts import find_amounts
from gelato.language.drafts import Draft
from gelato.language.tokens import tokenize

__all__ = ["settle_lengths"]

_Unsupported = tuple[int, int, str, str]

# fmt: off
#: words a length said alone may have besides its amount
_APPROXIMATE = frozenset(["about", "roughly", "around", "approximately", "say", "some", "another", "maybe",
                          "or", "so", "by", "a", "further", "farther", "more", "extra"])
_MINIMUM = frozenset(["at", "least", "no", "closer", "nearer", "than", "minimum", "min", "of", "a", "keep",
                      "clearance", "gap", "margin", "always", "never", "less"])
# fmt: on
#: what may stand between the change and its length: a comma, or the end of the change's sentence ("Keep
#: away from the X. At least 30 cm.")
_BETWEEN = re.compile(r"^\s*[,.;:—-]\s*(?:(?:about|roughly|around|approximately|say|maybe)\s*)?$", re.I)


def _next_to(gap: str) -> bool:
    return bool(_BETWEEN.match(gap))


def _length(words: Sequence[str], allowed: frozenset[str]) -> float | None:
    """The one length of a part whose other words are all ``allowed``, in metres (or None)."""
    amounts = find_amounts(words)
    if len(amounts) != 1 or amounts[0].kind != "length":
        return None
    amount = amounts[0]
    rest = [w for k, w in enumerate(words) if not amount.start <= k < amount.end]
    return float(amount.value) if all(w in allowed for w in rest) else None


def _fill(draft: Draft, words: Sequence[str]) -> bool:
    if draft.type == "distance" and draft.direction == "farther" and "min_distance" not in draft.fields:
        if not {"least", "closer", "nearer", "minimum", "min"} & set(words):
            return False  # "keep away from the X, 30 cm": a minimum, or how much farther?
        value = _length(words, _MINIMUM)
        if value is not None:
            draft.fields["min_distance"] = value
            return True
    if draft.type == "extend" and draft.fields.get("amount") is None:
        value = _length(words, _APPROXIMATE)
        if value is not None:
            draft.fields["amount"] = value
            return True
    return False


def settle_lengths(
    text: str, drafts: list[Draft], first: int, unsupported: list[_Unsupported], base: int
) -> None:
    """Fill, in place, the lengths of ``drafts[first:]`` from the parts ``unsupported[base:]`` that say
    only that (module docstring), and drop those parts."""
    kept = unsupported[:base]
    for part in unsupported[base:]:
        start, end, said, _ = part
        before = [d for d in drafts[first:] if d.end <= start and _next_to(text[d.end : start])]
        words = [t.text for t in tokenize(said) if t.kind != "punct"]
        host = before[-1] if before else None
        if host is not None and _fill(host, words):
            host.end = max(host.end, end)
            continue
        kept.append(part)
    unsupported[:] = kept
