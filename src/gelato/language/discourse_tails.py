"""The discourse's rules for a part said after the edit it completes (a part of
:class:`gelato.language.embedded._Discourse`, like :mod:`.discourse_edits`).

A clause with no change of its own, right after an edit in the same sentence, may only say more of that
edit; it is read into the edit's record, never as a record of its own:

- more of a pattern ("follow a sine wave, 15 mm amplitude, three periods", "zigzag, 2 cm either side");
- the value of a constant acceleration ("brake evenly the whole way, 0.08 m/s² of deceleration");
- **the distance of a stop** ("stop short of the X, roughly ten centimetres away", "... 10 cm from it",
  "..., leaving 10 cm", "..., at 10 cm"): the stop's ``within``, never a distance constraint of its own
  (a verb of its own, "then move 10 cm away", or another object is a change of its own);
- **the way of an extension that has none** ("overshoot the goal by 4 cm, same direction", "..., in the
  same direction", "..., keeping the heading", "..., straight ahead"): the direction of motion, which is
  already the record's default, so it adds nothing and is no unsupported part;
- **the other side of a range on one axis** ("z >= 0.8 and z <= 1.2", "keep x above 0.1 and x below
  0.4"): one bound with ``min`` and ``max``, as "x between 0.1 and 0.4" is.
"""

from __future__ import annotations

from dataclasses import replace

from gelato.language.amounts import NUMBER_WORDS
from gelato.language.clauses import Clause, Item
from gelato.language.discourse_rules import DiscourseRules
from gelato.language.drafts import _COORDINATING, Draft
from gelato.language.edit_clauses import read_edits

__all__ = ["Tails"]

#: what else an acceleration said after a constant acceleration may say ("0.08 m/s² of deceleration")
_ACCELERATION_TAIL = frozenset(["of", "a", "an", "the", "at", "with", "rate", "acceleration", "deceleration",
                                "accel", "decel", "is", "and", "constant", "steady", "fixed"])  # fmt: skip
#: words a distance beside a stop may be said with ("roughly 10 cm *away from it*", "*leaving* 10 cm")
_STOP_DISTANCE_WORDS = frozenset(
    ["away", "from", "short", "of", "before", "in", "front", "clear", "off", "at", "about", "roughly",
     "approximately", "approx", "around", "some", "or", "so", "leaving", "leave", "with", "a", "an", "gap",
     "distance", "to", "spare", "left", "remaining", "still", "it", "there", "them", "the", "just", "say",
     "ish", "nearly", "almost", "exactly", "precisely", "margin", "clearance", "room", "space", "keeping",
     "within", "that", "is", "be", "when", "you're", "you", "are", "give", "take", "or so", "least", "no",
     "closer", "nearer", "than", "more", "less", "minimum", "maximum", "most"]
)  # fmt: skip
#: words an extension's way may be said with when it is the direction of motion ("in the same direction")
_SAME_WAY_WORDS = frozenset(
    ["same", "direction", "heading", "way", "line", "course", "bearing", "in", "the", "a", "along", "keep",
     "keeping", "hold", "holding", "maintain", "maintaining", "straight", "ahead", "on", "of", "travel",
     "travelling", "traveling", "motion", "movement", "current", "your", "its", "as", "before", "unchanged",
     "original", "continuing", "following", "going", "moving", "that", "this", "still", "it", "was", "is",
     "you", "were", "already"]
)  # fmt: skip
#: what makes those words the direction of motion: a sameness, "straight on", or the way travelled
_SAME_WAY = frozenset(["same", "straight", "current", "unchanged", "original", "travel", "motion"])
#: nouns of a way, which a verb of keeping makes the same one ("keep the heading")
_WAY_NOUNS = frozenset(["direction", "heading", "course", "bearing", "line"])
_KEEPING = frozenset(["keep", "keeping", "hold", "holding", "maintain", "maintaining"])


class Tails(DiscourseRules):
    """The discourse's rules for a part that completes the edit before it; its state is the discourse's."""

    text: str
    previous_end: int

    def _tail(self, clause: Clause) -> bool:
        """Read ``clause`` into the edit before it, if it only says more of that edit; True when it did."""
        if not self._listed(clause):
            return False
        return (
            self._pattern_tail(clause)
            or self._acceleration_tail(clause)
            or self._stop_distance(clause)
            or self._same_way(clause)
        )

    def _listed(self, clause: Clause) -> bool:
        """Does the clause follow the one before it in the same sentence, after "and" or a comma?"""
        gap = self.text[self.previous_end : clause.segment.start]
        if any(mark in gap for mark in ".!?;"):
            return False
        return clause.connective == "" or clause.connective in _COORDINATING

    def _pattern_tail(self, clause: Clause) -> bool:
        """ "follow a sine wave with an amplitude of 1.5 cm and 3 periods", "oscillate sinusoidally, 15 mm
        amplitude, five cycles", "zigzag, 2 cm to either side": the part after "and" (or a comma, in the same
        sentence) says more of the pattern before it."""
        params = clause.marked("pattern_param")
        lateral = clause.marked("lateral")  # "zigzag, 2 cm either side": the amplitude of the one before
        patterns = [d for d in self.frames if d.type == "pattern"]
        if not (params or lateral) or not patterns or clause.actions:
            return False
        numbers = all(m.phrase and all(w in NUMBER_WORDS for w in m.phrase) for m in clause.mentions)
        if (
            len(params) + len(lateral) != len(clause.marks)
            or not numbers
            or set(clause.content) - NUMBER_WORDS.keys()
        ):
            return False  # "five cycles", "amplitude zero": a number word is no object, nor other content
        probe = replace(
            clause, marks=[*clause.marks], items=[Item("pattern", 0, 0, "", "sine"), *clause.items]
        )
        reading = read_edits(_shifted(probe))
        if reading is None or not reading.edits:
            return False
        added = {k: v for k, v in reading.edits[0].fields.items() if k != "kind"}
        for d in patterns:
            for key, value in added.items():
                d.fields.setdefault(key, value)
            d.end = max(d.end, clause.segment.end)
        for note in reading.notes:
            self._skip(clause.segment, note)
        return True

    def _acceleration_tail(self, clause: Clause) -> bool:
        """ "brake evenly the whole way, 0.08 m/s² of deceleration", "accelerate uniformly, at 0.2 m/s²": an
        acceleration alone after a constant acceleration in the same sentence is its value."""
        values = [a.value for a, *_ in clause.amounts if a.kind == "acceleration"]
        if len(values) != 1 or len(clause.amounts) != 1 or values[0] <= 0:
            return False
        if clause.actions or clause.marks or clause.ends or clause.profile or clause.negations:
            return False
        amount = clause.amounts[0][0]
        rest = [w for k, w in enumerate(clause.words) if not amount.start <= k < amount.end]
        if not set(rest) <= _ACCELERATION_TAIL:
            return False
        profiles = [
            d for d in self.frames
            if d.type == "profile" and d.fields.get("kind") == "constant_acceleration"
            and "acceleration" not in d.fields
        ]  # fmt: skip
        if len(profiles) != 1:
            return False
        draft = profiles[0]
        slowing = "deceleration" in rest or "decel" in rest
        if slowing and draft.direction == "faster":
            return False  # "accelerate uniformly, 0.1 m/s² of deceleration": which one is meant is unsaid
        draft.fields["acceleration"] = values[0]
        draft.end = max(draft.end, clause.segment.end)
        self.previous_end = clause.segment.end
        return True

    def _stop_distance(self, clause: Clause) -> bool:
        """ "stop short of the potted plant, roughly ten centimetres away", "stop before the sofa, 15 cm from
        it", "halt near the X, at 15 cm": a length alone after a stop with none is where it stops."""
        stops = [d for d in self.frames if d.type == "stop"]
        if len(stops) != 1 or len(self.frames) != 1 or "within" in stops[0].fields:
            return False
        lengths = [a for a, *_ in clause.amounts if a.kind == "length"]
        if len(lengths) != 1 or len(clause.amounts) != 1 or lengths[0].value <= 0:
            return False
        if clause.marks or clause.ends or clause.profile or clause.negations or clause.unsupported:
            return False
        if any(a.type != "distance" for a in clause.actions):
            return False  # "..., then 10 cm to the left": a move of its own
        stop = stops[0]
        for mention in clause.mentions:
            names = mention.names or []
            if mention.anaphor or names == [stop.target]:
                continue
            if names or not _STOP_DISTANCE_WORDS.issuperset(mention.phrase):
                return False  # "..., 10 cm away from the teddy bear": a distance from another object
        amount = lengths[0]
        target_words = {w for m in clause.mentions if m.names for w in clause.words[m.start : m.end]}
        rest = [w for k, w in enumerate(clause.words) if not amount.start <= k < amount.end]
        if not all(w in _STOP_DISTANCE_WORDS or w in target_words for w in rest):
            return False
        stop.fields["within"] = amount.value
        stop.end = max(stop.end, clause.segment.end)
        self.previous_end = clause.segment.end
        return True

    def _same_way(self, clause: Clause) -> bool:
        """ "overshoot the goal by 4 cm, same direction", "..., keeping the same heading", "..., straight
        ahead": the way of an extension with none said is the direction of motion — its default, so the part
        adds nothing (and is no unsupported part)."""
        extensions = [d for d in self.frames if d.type == "extend"]
        if len(extensions) != 1 or extensions[0].direction is not None:
            return False
        words = set(clause.words)
        if clause.amounts or clause.marks or clause.negations or not words <= _SAME_WAY_WORDS:
            return False
        kept_way = bool(words & _KEEPING) and bool(words & _WAY_NOUNS)
        straight_on = "straight" in words and bool(words & {"ahead", "on"})
        if not (words & (_SAME_WAY - {"straight"}) or kept_way or straight_on):
            return False
        extensions[0].end = max(extensions[0].end, clause.segment.end)
        self.previous_end = clause.segment.end
        return True

    def _merged_range(self, draft: Draft) -> bool:
        """ "z >= 0.8 and z <= 1.2": a one-sided bound on the axis of the one-sided bound just before it, on
        the other side, is that bound's other side (one record, as "z between 0.8 and 1.2"). True when
        ``draft`` was merged into it."""
        axis = draft.fields.get("axis")
        sides = {"min", "max"} & draft.fields.keys()
        if draft.type != "bound" or axis is None or len(sides) != 1:
            return False
        (side,) = sides
        other = "max" if side == "min" else "min"
        before = [
            d for d in self.frames
            if d.type == "bound" and d.fields.get("axis") == axis and set(d.fields) == {"axis", other}
        ]  # fmt: skip
        if len(before) != 1:
            return False
        low, high = (draft.fields[side], before[0].fields[other])[:: 1 if side == "min" else -1]
        if low > high:
            return False  # "x below 0.1 and x above 0.4": no range between them
        before[0].fields[side] = draft.fields[side]
        before[0].fields = {"axis": axis, "min": before[0].fields["min"], "max": before[0].fields["max"]}
        before[0].end = max(before[0].end, draft.end)
        return True


def _shifted(clause: Clause) -> Clause:
    """The clause with a pattern word marked before its words (its marks shifted by one)."""
    return replace(clause, marks=[0, *(k + 1 for k in clause.marks)])
