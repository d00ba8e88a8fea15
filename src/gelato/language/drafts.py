"""What the embedded parser builds while it reads: constraint drafts, pending modifiers, and the words
and reasons its discourse rules share (:mod:`gelato.language.embedded`, :mod:`.discourse_ends`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from gelato.language.clauses import Clause
from gelato.language.lexicon import UNSUPPORTED, phrase_table
from gelato.language.priority import PriorityConfig, compute_importance, is_fragile

#: (type, direction) -> its opposite, for negation and "too".
OPPOSITE: dict[tuple[str, str | None], tuple[str, str | None]] = {
    ("distance", "closer"): ("distance", "farther"),
    ("distance", "farther"): ("distance", "closer"),
    ("speed", "faster"): ("speed", "slower"),
    ("speed", "slower"): ("speed", "faster"),
    ("cartesian", "left"): ("cartesian", "right"),
    ("cartesian", "right"): ("cartesian", "left"),
    ("cartesian", "front"): ("cartesian", "back"),
    ("cartesian", "back"): ("cartesian", "front"),
    ("cartesian", "up"): ("cartesian", "down"),
    ("cartesian", "down"): ("cartesian", "up"),
    ("above", None): ("below", None),
    ("below", None): ("above", None),
}
_NEEDS_TARGET = frozenset(["distance", "above", "below"])
_ATTACHING = frozenset(["when", "while", "whenever", "where", "if", "wherever", "every time", "each time"])
_EXCEPTING = frozenset(["except", "except for", "apart from", "other than"])
_COORDINATING = frozenset(["and", "as well as", "plus"])  #: "the vase and the cup": one noun phrase
_NO_CHANGE_THERE = "says where, but not what to change there"
_NO_CHANGE_AT_END = "says where on the path, but not what to change there"
_BEYOND = UNSUPPORTED["overshoot"]
_STOP = UNSUPPORTED["pause"]
_DURATION = "no constraint type takes a duration (dwelling, hovering, waiting or timing)"
_SEQUENCE = "no constraint type orders changes in time ('after the X'); say where instead ('near the X')"
_MANIPULATION = UNSUPPORTED["grab"]
#: manipulation verbs that, with an end of the path, only move it ("put the goal on the toolbox")
_PLACING = frozenset(["put", "place", "hold", "set"])
#: unsupported reasons of clauses that say where ("in the middle of the path, go higher")
_PLACES = frozenset([UNSUPPORTED["the middle"], UNSUPPORTED["between"], UNSUPPORTED["+x"]])
_METRIC_KEYS = ("amount", "min_distance", "max_distance", "clearance", "within", "factor")
#: words that say the path arrives somewhere: "after reaching the goal", "when you get to the end"
_ARRIVALS = frozenset(["reach", "reaching", "reached", "reaches", "arrive", "arriving", "arrived", "arrives",
                       "get", "getting", "got", "hit", "hitting", "at"])  # fmt: skip
#: connectives after which a clause follows the previous one in time ("after reaching the goal. Then ...")
_SEQUEL = frozenset(["then", "and then", "after that", "and after that", "afterwards", "thereafter",
                     "subsequently", "finally", "and finally", "lastly"])  # fmt: skip
_SPLITTING_WORDS = frozenset(
    ["and", "then", "when", "where", "first", "or", "but", "while", "if", "wherever", "time"]
)
#: lexicon phrases with a connective in them, by first word and length (looked up, not scanned)
_CONNECTIVE_PHRASES: dict[str, dict[int, set[tuple[str, ...]]]] = {}
for _phrase in phrase_table():
    if len(_phrase) > 1 and set(_phrase) & _SPLITTING_WORDS:
        _CONNECTIVE_PHRASES.setdefault(_phrase[0], {}).setdefault(len(_phrase), set()).add(_phrase)


@dataclass
class Draft:
    """A constraint being built, with the character span it came from."""

    type: str
    direction: str | None
    target: str | None
    start: int
    end: int
    intensity: float = 1.0
    fields: dict[str, Any] = field(default_factory=dict)
    emphasis: bool = False
    hedge: bool = False
    text: str = ""  #: the instruction's words this constraint came from
    manner: bool = False  #: from a manner phrase alone ("be careful"), global and without fields


@dataclass
class _Pending:
    """A modifier clause waiting for the next change: a place, or emphasis."""

    start: int
    targets: list[str] | None = None
    emphasis: bool = False
    hedge: bool = False
    excepting: bool = False
    fallback: Clause | None = None  #: "Near the vase." with nothing after it: go near the vase
    ends: list[str] = field(default_factory=list)  #: "At the end, ...": the next change is a path edit


class _Skip(Exception):
    """The clause cannot become a constraint; ``reason`` goes to ``unsupported`` (from ``start`` when the
    changes before the clause were taken back with it)."""

    def __init__(self, reason: str, start: int | None = None) -> None:
        super().__init__(reason)
        self.reason = reason
        self.start = start


def draft_dicts(
    drafts: Sequence[Draft], attributes: Mapping[str, Any], priority: PriorityConfig
) -> list[dict[str, Any]]:
    """The constraint dicts of the drafts, in order (``attributes``: each object's, for its fragility)."""
    constraints = []
    for order, d in enumerate(drafts):
        out: dict[str, Any] = {"type": d.type}
        if d.direction is not None and d.type not in ("above", "below"):
            out["direction"] = d.direction
        if d.target is not None:
            out["target"] = d.target
        out["intensity"] = d.intensity
        fragile = d.target is not None and is_fragile(d.target, attributes.get(d.target))
        out["importance"] = compute_importance(
            fragile=fragile, emphasis=d.emphasis, hedge=d.hedge, config=priority
        )
        out["order"] = order
        out.update(d.fields)
        out["text"] = d.text
        constraints.append(out)
    return constraints
