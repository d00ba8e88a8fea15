"""The discourse's rules for a trapezoidal profile said in parts (a part of
:class:`gelato.language.embedded._Discourse`, like :mod:`.discourse_edits`).

- "ramp up, cruise, ramp down" and "accelerate at the start, hold a steady speed, then decelerate at the
  end" are one trapezoidal profile, the cruise's speed (or the first ramp's "up to" speed) its speed;
- the cruise may be any keeping of the speed reached ("hold", "hold it there", "stay there", "level off",
  "coast"), the ramps said with "back" ("ramp back down": :mod:`.normalise_edits`), the ramp down by its
  particle alone ("then down");
- a ramp up to a speed right before a ramp down is the same ("speed up to 0.3 m/s, then slow down at the
  end"), and a slow start before the ramp up is its beginning ("start slow, speed up to 0.3 m/s, ...") —
  but "speed up, then slow down" are two speed changes, as they always were;
- a trapezoid and a cruise speed next to it are one trapezoidal profile with that speed ("trapezoidal
  profile, cruise at 0.12 m/s", "top speed 0.2 m/s", "peaking at 0.2 m/s").
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from gelato.language.amounts import NUMBER_WORDS
from gelato.language.clauses import Clause
from gelato.language.discourse_rules import DiscourseRules
from gelato.language.edit_clauses import Edit, NotAnEdit, Reading, read_edits, speed_change

__all__ = ["Ramps"]


class Ramps(DiscourseRules):
    """The discourse's rules for a trapezoid said in parts; its state and helpers are the discourse's."""

    previous_end: int

    def _sentence(self, clause: Clause) -> None:
        raise NotImplementedError

    def _emit(self, reading: Reading, change: Clause, clauses: Sequence[Clause]) -> None:
        raise NotImplementedError

    def _trapezoid(self, clauses: Sequence[Clause], i: int) -> int:
        """ "ramp up, cruise, ramp down", "accelerate at the start, hold a steady speed, then decelerate
        at the end", "speed up to 0.3 m/s, then slow down at the end": one trapezoidal profile (the cruise's
        speed, if it has one). A start said slow before the ramp up is its beginning ("start slow, speed up
        to 0.3 m/s, then slow back down at the end")."""
        if i + 1 < len(clauses) and _starts_slow(clauses[i]):
            used = self._trapezoid_from(clauses, i + 1, i)
            if used:
                return used
        return self._trapezoid_from(clauses, i, i)

    def _trapezoid_from(self, clauses: Sequence[Clause], i: int, first: int) -> int:
        """The trapezoid whose ramp up is clause ``i`` (the profile's text from clause ``first``); how many
        clauses from ``first`` it took, or 0."""
        loose = i + 2 < len(clauses) and _ramp(clauses[i + 1]) == "cruise"  # up, cruise, down: plain verbs do
        # a ramp down right after: "speed up to 0.3 m/s, then slow down at the end" (but "speed up, then slow
        # down" are two speed changes, as they always were)
        reached = i + 1 < len(clauses) and _ramp(clauses[i + 1]) == "down"
        if _ramp(clauses[i], loose, reached) != "up":
            return 0
        j = i + 1
        cruise = None
        if j < len(clauses) and _ramp(clauses[j]) == "cruise":
            cruise, j = clauses[j], j + 1
        if j >= len(clauses):
            return 0
        if _ramp(clauses[j], loose) != "down" and not _down_again(clauses[i], clauses[j]):
            return 0
        fields: dict[str, Any] = {"kind": "trapezoidal"}
        speeds = [a.value for a, *_ in cruise.amounts if a.kind == "speed"] if cruise is not None else []
        if not speeds:  # "ramp the speed up to 0.1 m/s, hold it, ...": the ramp's top is the cruise
            speeds = [a.value for a, _, to, _ in clauses[i].amounts if a.kind == "speed" and to == "to"]
        if speeds and speeds[0] > 0:
            fields["speed"] = speeds[0]
        self._sentence(clauses[first])
        self._emit(Reading([Edit("profile", None, fields)]), clauses[i], list(clauses[first : j + 1]))
        self.previous_end = clauses[j].segment.end
        return j + 1 - first

    def _trapezoid_cruise(self, first: Clause, second: Clause) -> bool:
        """ "trapezoidal profile, cruise at 0.12 m/s", "cruise at 0.1 m/s with a trapezoidal profile":
        a trapezoid and a cruise speed next to it are one trapezoidal profile with that speed. True when
        the two clauses were read so."""
        for trapezoid, cruise in ((first, second), (second, first)):
            speeds = [a.value for a, *_ in cruise.amounts if a.kind == "speed"]
            if len(speeds) != 1 or cruise.marks or cruise.ends:
                continue
            if not _top_speed(cruise):
                if _ramp(cruise) != "cruise":
                    continue
                change = speed_change(cruise)
                if change is not None and change.direction is not None:
                    continue  # "slow down to 0.1 m/s": a change, not the cruise
            try:
                reading = read_edits(trapezoid)
            except NotAnEdit:
                return False
            if reading is None or [e.type for e in reading.edits] != ["profile"]:
                continue
            edit = reading.edits[0]
            if edit.fields.get("kind") != "trapezoidal" or "speed" in edit.fields or reading.notes:
                continue
            if speeds[0] <= 0:
                return False
            edit.fields["speed"] = speeds[0]
            self._sentence(first)
            self._emit(reading, trapezoid, [first, second])
            self.previous_end = second.segment.end
            return True
        return False


def _ramp(clause: Clause, loose: bool = False, reached: bool = False) -> str | None:
    """ "up" (speeding up at the start, "ramp up"), "down" (slowing down at the end, "ramp down"),
    "cruise" (a constant speed) or None, for clauses with no object. ``loose``: between them is a cruise,
    so a plain "accelerate" / "decelerate" is a ramp too ("accelerate, then cruise, then decelerate"), and
    "speed up to 0.1 m/s" one up to its cruise; ``reached``: a ramp down follows, so "speed up to 0.1 m/s"
    is the ramp up to the speed kept until then."""
    if _holding(clause) or _level(clause):
        return "cruise"
    if clause.mentions and any(not m.vague for m in clause.mentions):
        return None
    if clause.marks or clause.time or clause.subordinate:
        return None  # "speed up uphill", "slow down in the turns", "... after the X": a part of the path
    change = speed_change(clause)
    direction = change.direction if change is not None else None
    ends = set(clause.ends)
    plain = loose and not ends and change is not None and change.factor is None and change.speed is None
    top = any(a.kind == "speed" and before == "to" for a, _, before, _ in clause.amounts)
    up_to = (loose or reached) and not ends and change is not None and change.factor is None and top
    if "accelerate" in clause.profile or (direction == "faster" and (ends == {"start"} or plain or up_to)):
        return "up"
    if "decelerate" in clause.profile or (direction == "slower" and (ends == {"goal"} or plain)):
        return "down"
    if "constant" in clause.profile and not ends and direction is None:
        return "cruise"
    return None


#: a ramp down said by its particle alone after a ramp up ("ramp up, cruise, then *down*")
_DOWN_AGAIN = (("down",), ("back", "down"), ("down", "again"), ("back", "down", "again"))


def _down_again(up: Clause, clause: Clause) -> bool:
    """ "ramp up to 0.3 m/s, cruise, then down": after a ramp, its particle alone is the ramp down."""
    return bool(up.words) and up.words[0] in ("ramp", "ramping") and tuple(clause.words) in _DOWN_AGAIN


def _starts_slow(clause: Clause) -> bool:
    """ "start slow", "begin slowly": the start of the path taken slowly, and nothing else (before a ramp
    up, the ramp's beginning)."""
    change = speed_change(clause)
    slow = change is not None and change.direction == "slower" and change.factor is None
    return (
        set(clause.ends) == {"start"}
        and (slow or "start_slow" in clause.profile)
        and not (clause.amounts or clause.mentions or clause.marks or clause.negations)
    )


#: words that name a trapezoid's flat top beside it ("top speed 0.2 m/s", "0.18 m/s in the middle")
_TOP_WORDS = frozenset(["top", "peak", "max", "maximum", "highest", "cruise", "cruising", "plateau", "middle",
                        "flat", "peaking", "peaks", "topping", "tops", "maxing", "maxes"])  # fmt: skip
#: what else such a clause may say
_TOP_FILLERS = frozenset(["speed", "velocity", "with", "a", "the", "of", "at", "in", "during", "on", "its",
                          "and", "part", "section", "stretch", "m", "s", "cm", "mm", "per", "second", "is",
                          "be", "between", "in between", "out"])  # fmt: skip


def _top_speed(clause: Clause) -> bool:
    """ "top speed 0.2 m/s", "with 0.18 m/s in the middle", "peak velocity of 0.3 m/s": a speed said as a
    trapezoid's flat top (beside a trapezoid it is its cruise speed, never a speed of its own)."""
    if any(not m.vague and not _TOP_WORDS.issuperset(m.phrase) for m in clause.mentions):
        return False  # "peak" alone reads as a noun
    if clause.negations or clause.profile or not _TOP_WORDS.intersection(clause.words):
        return False
    tops = [
        a for a, p in zip(clause.actions, clause.action_phrases, strict=True)
        if not (a.type == "cartesian" and p in _TOP_WORDS)
    ]  # "0.2 m/s at the top": the top of the trapezoid, no move up  # fmt: skip
    if any(a.type != "speed" or a.direction != "faster" for a in tops):
        return False  # "top speed" is an action of its own ("go at top speed"); nothing else may be
    amount_words = {k for a, *_ in clause.amounts for k in range(a.start, a.end)}
    words = [w for k, w in enumerate(clause.words) if k not in amount_words]
    return all(w in _TOP_WORDS or w in _TOP_FILLERS or w in NUMBER_WORDS for w in words)


#: a speed kept level between two ramps ("ramp up, *stay flat*, then ramp down", "level off")
_LEVEL = frozenset(["flat", "level", "plateau", "plateaus", "even", "coast", "coasting"])
_LEVEL_WORDS = _LEVEL | frozenset(["stay", "keep", "hold", "remain", "be", "go", "it", "there", "the",
                                   "speed",
                                   "then", "off", "out", "for", "a", "while", "bit"])  # fmt: skip


def _level(clause: Clause) -> bool:
    """ "stay flat", "level off", "plateau for a while": between two ramps, the speed kept (a cruise)."""
    words = set(clause.words)
    return bool(words & _LEVEL) and words <= _LEVEL_WORDS and not (clause.actions or clause.amounts)


#: verbs of keeping the speed reached ("hold it", "keep it there", "hold"), and words that may follow them
_HOLD_VERBS = frozenset(["hold", "keep", "maintain", "sustain"])
_HOLD_AFTER = frozenset(["there", "steady", "constant", "level", "for", "a", "while", "bit", "briefly", "it",
                         "that", "this"])  # fmt: skip
#: verbs of staying at the speed reached ("stay there", "remain at that speed"), and words that may follow
_STAY_VERBS = frozenset(["stay", "remain", "sit"])
_STAY_AFTER = _HOLD_AFTER | frozenset(["at", "speed", "pace", "velocity", "the", "same", "put", "on"])


def _holding(clause: Clause) -> bool:
    """ "hold it", "keep it there", "hold", "stay there", "remain at that speed": the speed just reached,
    kept (a cruise between two ramps; alone, "hold it" says nothing the grammar reads)."""
    words = clause.words
    if not words or clause.actions or clause.amounts or clause.marks or clause.ends or clause.profile:
        return False
    rest = set(words[1:])
    if words[0] in _HOLD_VERBS:
        return rest <= _HOLD_AFTER and (
            len(words) == 1 or words[1] in ("it", "that", "this") or words[0] == "hold"
        )
    # "stay" with no word of a place or a speed is no cruise ("stay"), "stay there" / "at that speed" is
    return words[0] in _STAY_VERBS and rest <= _STAY_AFTER and bool(rest & {"there", "at", "put", "on"})
