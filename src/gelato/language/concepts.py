"""A second reading of what the grammar could not place: a clause's concepts, when exactly one edit fits.

The grammar (:mod:`gelato.language.clauses`, :mod:`gelato.language.edit_clauses`) reads words in the
orders people usually put them in. A clause it cannot place is reported unsupported — also when each of
its words is a word of one edit said with another verb or in another order: "ease every corner into a
curve", "give the corners a radius", "put a gentle sine wobble on the path", "all motion has to happen in
the second quadrant of the xy-plane", "lengthen the path by 25 cm". This module reads such a clause again,
as a bag of *concepts*:

1. every tagged word becomes a concept (``CORNER``, ``SMOOTH``, ``PATTERN``, ``OVER``, ``EXTEND``, ...:
   the tagger's categories and :data:`CONCEPT_WORDS`, any form of a verb: "eases", "lengthened"), a value
   (a length, an angle, a count), an object, or a function word (determiners, prepositions, politeness,
   "the path"). A word that is none of these — one no table knows, a speed, a duration, or an unsupported
   request such as "spiral" — ends the reading, and the clause stays unsupported;
2. each record has a :class:`Signature`: the concepts it needs and those it allows besides the function
   words. The clause gives the record only when **exactly one** signature fits: it has every concept the
   signature needs and no concept the signature does not allow.

A wrong record reported complete is worse than "unsupported", so the signatures are narrow: a negation
only where it is the meaning ("no flying over the X"), an object only for not_over, no speed word in a
shape edit, at most one length, one angle, one direction. The discourse
(:mod:`gelato.language.discourse_concepts`) offers this reading only clauses whose every part was reported
unsupported, and two clauses together only when the second refers back to the first ("Kinks sharper than
25°? Smooth them away.").
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

from gelato.errors import ConstraintError
from gelato.language.amounts import NUMBER_WORDS, Amount
from gelato.language.clauses import Clause, Item
from gelato.language.edit_clauses import Edit, NotAnEdit, _pattern
from gelato.language.lexicon import Action
from gelato.language.morphology import inflections
from gelato.language.noun_phrases import _SPEED_WORDS

__all__ = ["CONCEPT_WORDS", "SIGNATURES", "Signature", "read_concepts"]

# fmt: off
#: words the tagger leaves plain (or reports unsupported) that carry a concept; a verb in any of its forms
CONCEPT_WORDS: dict[str, str] = {
    **dict.fromkeys(["corner", "corners", "kink", "kinks", "bend", "bends", "vertex", "vertices", "elbow",
                     "elbows", "angle", "angles", "hairpin", "hairpins", "junction", "junctions"], "CORNER"),
    **dict.fromkeys(["ease", "round", "radius", "radii", "curve", "curves", "arc", "arcs", "fillet",
                     "fillets", "rounding", "roundness", "rounded", "curved", "chamfer", "bevel", "soften",
                     "blend", "smooth", "smoothen", "smoothly", "sweep", "sweeps"], "SMOOTH"),
    **dict.fromkeys(["lengthen", "prolong", "elongate", "longer", "extend", "extension", "overshoot",
                     "overrun", "extend the path", "go beyond", "past the goal", "beyond the goal",
                     "past the end", "go past the end", "continue past", "append", "stretch"], "EXTEND"),
    **dict.fromkeys(["put", "add", "apply", "give", "make", "introduce", "superimpose", "include", "use",
                     "impose", "overlay", "insert", "build in", "turn", "change", "convert", "transform",
                     "replace", "swap", "substitute", "want", "have", "get", "let"], "LIGHT"),
    **dict.fromkeys(["gentle", "slight", "subtle", "small", "little", "light", "soft", "faint", "mild",
                     "shallow", "tiny", "modest", "low", "nice"], "MILD"),
    **dict.fromkeys(["plane", "xy", "yx", "horizontal", "x y", "workspace", "floor plan"], "PLANE"),
    **dict.fromkeys(["happen", "occur", "take place", "lie", "run", "runs", "be", "stay", "remain", "keep",
                     "sit", "confined", "kept", "done"], "HAPPEN"),
    **dict.fromkeys(["airspace", "overhead", "air space"], "OVER"),
    **dict.fromkeys(["no", "not", "never"], "NEG"),
    **dict.fromkeys(["so", "that", "which", "currently", "now", "also", "just", "please", "then", "whole",
                     "entire", "all", "every", "each", "any", "into", "onto", "a", "an", "the", "its", "your",
                     "such", "some", "bit", "way", "thing", "things", "everything", "anything"], "FUNCTION"),
}
#: the concepts of tagged words, by the tagger's category (see :func:`_concept`)
_CATEGORY_CONCEPTS = {"turn": "CORNER", "smoothing": "SMOOTH", "pattern": "PATTERN", "pattern_param": "PARAM",
                      "lateral": "LATERAL", "quadrant": "QUADRANT", "not_over": "NOT_OVER",
                      "negation": "NEG", "anaphor": "PRONOUN"}
#: categories that carry nothing here
_FUNCTION_CATEGORIES = frozenset(["determiner", "cue", "hedge", "emphasis", "intensity", "filler"])
#: verb concepts whose words count in every form ("eases", "lengthened", "putting")
_VERB_CONCEPTS = frozenset(["SMOOTH", "EXTEND", "LIGHT", "HAPPEN"])
#: particles a verb of smoothing may take ("smooth them *away*", "round *off*")
_PARTICLES = frozenset(["away", "out", "off"])
#: words of keeping out of a space ("stay *out* of", "*avoid*", "*clear* of")
_KEEPING_OUT = frozenset(["out", "out of", "off", "clear of", "well clear of", "away from", "avoid",
                          "avoiding", "keep off", "stay off"])
#: the concepts that refuse a space ("*no* flying over", "stay *out* of", "*never over*")
_REFUSING = frozenset(["NEG", "KEEP_OUT", "NOT_OVER"])
#: the concepts every signature allows: function words and the path itself
_ALWAYS = frozenset(["FUNCTION", "PATH"])
# fmt: on


@dataclass(frozen=True)
class Signature:
    """What one record needs and allows: ``needs`` is a tuple of alternatives (one concept of each must be
    there), ``allows`` the other concepts it may have (besides :data:`_ALWAYS`)."""

    record: str
    needs: tuple[frozenset[str], ...]
    allows: frozenset[str]

    def fits(self, concepts: set[str]) -> bool:
        needed = all(concepts & need for need in self.needs)
        allowed = frozenset().union(*self.needs) | self.allows | _ALWAYS
        return needed and concepts <= allowed


# fmt: off
SIGNATURES = (
    Signature("smooth_corners", (frozenset(["CORNER"]), frozenset(["SMOOTH"])),
              frozenset(["ANGLE", "COMPARE", "LIGHT", "MILD", "PRONOUN", "PARTICLE"])),
    Signature("pattern", (frozenset(["PATTERN"]),),
              frozenset(["LENGTH", "COUNT", "PARAM", "LATERAL", "LIGHT", "MILD", "PRONOUN"])),
    Signature("not_over", (frozenset(["OVER", "NOT_OVER"]), frozenset(["OBJECT"]), _REFUSING),
              frozenset(["HAPPEN"])),
    Signature("quadrant", (frozenset(["QUADRANT"]),), frozenset(["PLANE", "HAPPEN"])),
    Signature("extend", (frozenset(["EXTEND"]),),
              frozenset(["LENGTH", "DIRECTION", "GOAL", "PAST", "HAPPEN", "PRONOUN", "LIGHT"])),
)
# fmt: on


@dataclass(frozen=True)
class _Word:
    """One tagged word as this reading sees it: its concept and the value it carries."""

    concept: str
    value: Any = None


def _concept_table() -> dict[str, str]:
    """:data:`CONCEPT_WORDS` with every form of its verbs."""
    table = dict(CONCEPT_WORDS)
    for word, concept in CONCEPT_WORDS.items():
        if concept in _VERB_CONCEPTS and " " not in word:
            for form in inflections(word):
                table.setdefault(form, concept)
    return table


_CONCEPTS = _concept_table()


def _action_concept(item: Item) -> _Word | None:
    """The concept of a verb or direction word of the grammar's table, or None."""
    action = item.value
    assert isinstance(action, Action)
    if item.text in _PARTICLES:
        return _Word("PARTICLE")
    if item.text in _KEEPING_OUT:
        return _Word("KEEP_OUT")
    if action.type == "above":
        return _Word("OVER")
    if action.type == "cartesian":
        return _Word("DIRECTION", action.direction)
    return None  # a speed, a distance, "below": no shape edit's word


def _amount_concept(amount: Amount, before: str) -> _Word | None:
    if amount.kind == "length":
        return _Word("LENGTH", amount)
    if amount.kind == "angle" or (amount.kind == "bare" and before == "than"):
        return _Word("ANGLE", amount.value)
    if amount.kind in ("bare", "factor"):
        return _Word("COUNT", amount.value)
    return None  # a speed, a duration, a percentage


def _concept(items: Sequence[Item], k: int) -> _Word | None:
    """The concept of ``items[k]``, or None when it is no word this reading knows."""
    item = items[k]
    category = item.category
    if category in _CATEGORY_CONCEPTS:
        return _Word(_CATEGORY_CONCEPTS[category], item.value)
    if category == "object":
        return _Word("OBJECT", item.value)
    if category == "amount" and isinstance(item.value, Amount):
        return _amount_concept(item.value, items[k - 1].text if k > 0 else "")
    if category == "action" and isinstance(item.value, Action):
        return _action_concept(item)
    if category == "end":
        return _Word("GOAL") if item.value == "goal" else None
    if category == "time":
        return _Word("PAST") if item.value == "after" else None
    if category == "cue" and item.text == "round":
        return _Word("SMOOTH")  # "round them": the verb (a place "round the X" has an object, no corner)
    if category == "bound":
        return _Word("COMPARE")  # "corners over 40 degrees"
    if category == "filler" and item.text in _SPEED_WORDS:
        return None  # "the speed": no shape edit's word
    if category == "filler" and item.text in ("the path", "the trajectory", "the route", "the motion"):
        return _Word("PATH")
    if category in _FUNCTION_CATEGORIES:
        return _Word("FUNCTION")
    if category in ("word", "unsupported"):
        if item.text in NUMBER_WORDS:
            return _Word("COUNT", float(NUMBER_WORDS[item.text]))
        concept = _CONCEPTS.get(item.text)
        return _Word(concept) if concept is not None else None
    return None


def _words(clauses: Sequence[Clause]) -> list[_Word] | None:
    """Every tagged word of the clauses as a concept, or None when one is no word this reading knows."""
    out = []
    for clause in clauses:
        if clause.duration:
            return None
        for k in range(len(clause.items)):
            word = _concept(clause.items, k)
            if word is None:
                return None
            out.append(word)
    return out


def _values(words: Sequence[_Word], concept: str) -> list[Any]:
    return [w.value for w in words if w.concept == concept]


def _angle(words: Sequence[_Word], quoted: str) -> dict[str, Any]:
    angles = _values(words, "ANGLE")
    if not angles:
        return {}
    if not 0.0 < angles[0] < 180.0:
        raise ConstraintError(f"a turning angle is between 0 and 180 degrees, got {angles[0]:g} in {quoted}")
    return {"angle_deg": angles[0]}


def _record(record: str, words: Sequence[_Word], clauses: Sequence[Clause]) -> list[Edit] | None:
    """The edits of the one signature that fits (None when its values do not: two lengths, two objects)."""
    quoted = "'" + " ".join(w for c in clauses for w in c.words) + "'"
    if record == "smooth_corners":
        return [Edit("smooth_corners", None, _angle(words, quoted))]
    if record == "quadrant":
        (x, y), *more = _values(words, "QUADRANT")
        if more:
            return None
        return [Edit("bound", None, {"axis": "x", x: 0.0}), Edit("bound", None, {"axis": "y", y: 0.0})]
    if record == "not_over":  # one object, and one word that refuses the space over it (two cancel)
        objects = set(_values(words, "OBJECT"))
        refusals = [w for w in words if w.concept in _REFUSING]
        return [Edit("not_over", None, {})] if len(objects) == 1 and len(refusals) == 1 else None
    if record == "extend":
        lengths, ways = _values(words, "LENGTH"), set(_values(words, "DIRECTION"))
        if len(lengths) > 1 or len(ways) > 1:
            return None
        fields = {} if not lengths else {"amount": lengths[0].value}
        if fields and fields["amount"] <= 0:
            raise ConstraintError(f"the length to go on after the goal must be above zero in {quoted}")
        return [Edit("extend", next(iter(ways), None), fields)]
    if record == "pattern" and len(clauses) == 1:
        try:  # the grammar's reader of a pattern's values, now that every word is known to be one of them
            reading = _pattern(replace(clauses[0], unsupported=None, mentions=[], actions=[]))
        except NotAnEdit:
            return None
        if reading is None or reading.notes:
            return None
        return reading.edits
    return None


def read_concepts(clauses: Sequence[Clause]) -> tuple[list[Edit], str | None] | None:
    """The edits the clauses ask for read as concepts (and the object a not_over is about), or None when
    no signature, or more than one, fits them.

    Raises:
        ConstraintError: the one record that fits has a value no record takes (an angle of 400°).
    """
    words = _words(clauses)
    if not words:
        return None
    concepts = {w.concept for w in words}
    fitting = [s for s in SIGNATURES if s.fits(concepts)]
    if len(fitting) != 1:
        return None
    edits = _record(fitting[0].record, words, clauses)
    if not edits:
        return None
    objects = _values(words, "OBJECT")
    return edits, (str(objects[0]) if objects else None)
