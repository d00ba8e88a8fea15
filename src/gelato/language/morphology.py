"""Inflections of the tables' verbs, so a table lists a verb once and every form of it is read.

The word tables (:mod:`gelato.language.lexicon` and the modules it merges) list phrases as people write
them. Listing each verb's forms by hand ("climb", "climbs", "climbing", "climbed") left gaps that fresh
wording fell into ("when the arm is *lifting*", "the path *smoothed*"); here the forms are made by rule:
:func:`inflections` gives the third person, the past and the participles of a verb, and
:func:`with_inflections` adds, for every phrase whose first word is one of :data:`VERBS`, the same
phrase with that word inflected — never replacing a phrase some table lists itself (so "rising", a slope,
stays a slope although "rise" is a move up).

Only the verbs below are inflected: a verb of the tables, not any word, since many table words are also
nouns or adjectives ("back", "close", "right") whose "-s" or "-ing" forms mean something else.
"""

from __future__ import annotations

from collections.abc import Iterable

__all__ = ["IRREGULAR", "VERBS", "inflections", "with_inflections"]

# fmt: off
#: verbs of the word tables whose forms are read like the verb itself
VERBS = frozenset(
    # distance and speed
    ["approach", "hug", "touch", "hit", "brush", "graze", "avoid", "dodge", "evade", "bump", "accelerate",
     "decelerate", "slow", "speed", "hurry", "rush", "brake", "crawl", "creep", "reduce", "decrease",
     "increase", "cut", "halve", "double",
     # up and down
     "raise", "lift", "elevate", "ascend", "climb", "rise", "descend", "drop", "sink", "lower",
     # stopping, going on, the ends
     "stop", "halt", "freeze", "continue", "proceed", "extend", "overshoot", "overrun", "carry", "push",
     "press", "keep", "go", "move", "travel", "end", "finish", "terminate", "cease",
     # verbs of moving the grammar reads as fillers or places ("when it *gets* near the X")
     "get", "come", "stay", "remain", "head", "fly", "walk", "drive", "steer", "bring", "shift", "near",
     # corners and patterns
     "smooth", "smoothen", "soften", "round", "blend", "fillet", "remove", "eliminate", "straighten",
     "iron", "zigzag", "weave", "snake", "undulate", "oscillate", "wiggle", "wave", "slalom", "sway",
     "wobble", "swerve", "meander",
     # the ramps of a profile
     "ramp", "cruise", "build", "gain", "gather", "lose", "shed", "bleed", "taper", "wind"]
)
#: irregular forms (past, past participle) of those verbs
IRREGULAR: dict[str, tuple[str, ...]] = {
    "rise": ("rose", "risen"), "sink": ("sank", "sunk"), "speed": ("sped",), "cut": ("cut",),
    "hit": ("hit",), "freeze": ("froze", "frozen"), "go": ("went", "gone"), "keep": ("kept",),
    "build": ("built",), "lose": ("lost",), "shed": ("shed",), "bleed": ("bled",), "wind": ("wound",),
    "creep": ("crept",), "weave": ("wove", "woven"), "get": ("got", "gotten"), "come": ("came",),
    "fly": ("flew", "flown"), "drive": ("drove", "driven"), "bring": ("brought",),
}
#: short verbs whose last consonant doubles before "-ed" / "-ing" ("stop": "stopped", "stopping")
_DOUBLING = frozenset(["stop", "drop", "hug", "cut", "hit", "zigzag"])
# fmt: on

_SIBILANT_ENDS = ("s", "sh", "ch", "x", "z", "o")
_VOWELS = frozenset("aeiou")


def _third_person(verb: str) -> str:
    if verb.endswith("y") and verb[-2:-1] not in _VOWELS:
        return verb[:-1] + "ies"
    if verb.endswith(_SIBILANT_ENDS):
        return verb + "es"
    return verb + "s"


def _stem(verb: str) -> str:
    """The verb before a vowel suffix: "stop" -> "stopp", "ease" -> "eas", "round" -> "round"."""
    if verb in _DOUBLING:
        return verb + verb[-1]
    if verb.endswith("e") and not verb.endswith(("ee", "ye", "oe")):
        return verb[:-1]
    return verb


def _participle(verb: str) -> str:
    if verb.endswith("ie"):
        return verb[:-2] + "ying"
    return _stem(verb) + "ing"


def _past(verb: str) -> str:
    if verb.endswith("e"):
        return verb + "d"
    if verb.endswith("y") and verb[-2:-1] not in _VOWELS:
        return verb[:-1] + "ied"
    return _stem(verb) + "ed"


def inflections(verb: str) -> frozenset[str]:
    """The forms of ``verb`` other than itself: third person, past, participles ("lift" -> "lifts",
    "lifted", "lifting"; "rise" -> "rises", "rose", "risen", "rising")."""
    forms = {_third_person(verb), _participle(verb)}
    forms |= set(IRREGULAR[verb]) if verb in IRREGULAR else {_past(verb)}
    forms.discard(verb)
    return frozenset(forms)


def with_inflections(phrases: Iterable[tuple[str, ...]]) -> dict[tuple[str, ...], tuple[str, ...]]:
    """For each phrase whose first word is one of :data:`VERBS`, the same phrase with that word inflected,
    mapped to the phrase it comes from: ``("slows", "down") -> ("slow", "down")``. A form that is itself
    one of ``phrases`` is left out (the table's own entry wins), and so is a form two phrases share."""
    listed = set(phrases)
    out: dict[tuple[str, ...], tuple[str, ...]] = {}
    clashes: set[tuple[str, ...]] = set()
    for phrase in sorted(listed):
        if not phrase or phrase[0] not in VERBS:
            continue
        for form in inflections(phrase[0]):
            inflected = (form, *phrase[1:])
            if inflected in listed:
                continue
            if inflected in out and out[inflected] != phrase:
                clashes.add(inflected)
            out.setdefault(inflected, phrase)
    return {k: v for k, v in out.items() if k not in clashes}
