"""The embedded parser's rules for the edits of issue #21 (a part of
:class:`gelato.language.embedded._Discourse`, like :mod:`.discourse_ends`).

- a clause that asks for one of them by itself ("never go higher than 1.25 m", "slow down in the sharp
  turns", "keep 0.1 m/s after passing the red bowl") gives its records
  (:func:`~gelato.language.edit_clauses.read_edits`), and the changes of place next to them stay
  ("go higher, zigzagging with 1 cm amplitude");
- a change and the condition next to it in the same sentence go together, whichever comes first:
  "stop | when you get near the red bowl", "speed up | while climbing", "when descending, | go
  slowly", "after the goal, | keep going 10 cm forward", "if you come within 5 cm of the vase, | stop"
  (:func:`~gelato.language.edit_clauses.combine`);
- "ramp up, cruise, ramp down" and "accelerate at the start, hold a steady speed, then decelerate at
  the end" are one trapezoidal profile, and so are a trapezoid and a cruise next to it ("trapezoidal
  profile, cruise at 0.12 m/s": the cruise speed);
- a condition no change takes ("when descending" alone, "go left while climbing") and a change whose
  "when/while" part cannot be read ("go faster while the kettle is boiling") are reported together:
  the change is never made unconditionally.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any

from gelato.language.amounts import NUMBER_WORDS
from gelato.language.clauses import Clause, Item
from gelato.language.discourse_rules import DiscourseRules
from gelato.language.drafts import _ATTACHING, _COORDINATING, _SEQUEL, Draft, _Skip
from gelato.language.edit_clauses import (
    STRONG_MARKS,
    Condition,
    Edit,
    NotAnEdit,
    Reading,
    SpeedChange,
    _objects,
    combine,
    condition_of,
    condition_only,
    going_on_words,
    leading_slope,
    read_edits,
    speed_change,
    speed_where,
)
from gelato.language.edit_words import PASSING

#: connectives after which a clause may be the condition of the change before it
_POST = _ATTACHING | frozenset(["", "once", "until", "as soon as"])
#: connectives after which a change may take the condition before it ("when descending, go slowly")
_AFTER_CONDITION = frozenset(["", "then", "and then"])
#: types a place ("near the vase") or a second object ("... or the train") can be given
_TARGETED = frozenset(["distance", "speed", "cartesian", "above", "below", "not_over", "stop", "section"])
#: the types of a speed change another part of the path may share ("... and in the sharp turns")
_SPEED_CHANGES = frozenset(["speed", "turn_speed", "climb", "section"])
_NO_PLACE = "a {type} runs over the whole path; it cannot be limited to the neighbourhood of an object"
_NO_CHANGE = "says when or where on the path, but not what to change there"


class Edits(DiscourseRules):
    """The discourse's rules for the edits of issue #21; its state and helpers are the discourse's."""

    text: str
    beyond: str | None
    previous_end: int
    extending: bool

    def _sentence(self, clause: Clause) -> None:
        raise NotImplementedError

    # -- several clauses ---------------------------------------------------------------------------
    def _edit_run(self, clauses: Sequence[Clause], i: int) -> int:
        """Read clauses ``i``, ``i + 1``, ... together when they make one edit; how many were used."""
        if self.beyond:
            return 0
        used = self._trapezoid(clauses, i)
        if used:
            return used
        if i + 1 >= len(clauses) or not self._same_sentence(clauses[i], clauses[i + 1]):
            return 0
        first, second = clauses[i], clauses[i + 1]
        if self._trapezoid_cruise(first, second):
            return 2
        used = self._without_stopping(clauses, i)
        if used:
            return used
        if self._region_where(first, second):
            return 2
        if not (_may_pair(first) or _may_pair(second) or leading_slope(first)):
            return 0
        pairs = []
        cond = condition_of(second)
        placed = speed_change(first) is not None and bool(condition_of(first) or _objects(first))
        if placed and _and_between(self.text[first.segment.end : second.segment.start], second):
            cond = None  # "slow down near the monitor | and when going downhill": one more part, not a limit
        if cond is not None and second.connective in _POST and condition_only(second, cond):
            pairs.append((first, cond))  # "stop | when you get near the red bowl"
        cond = condition_of(first)
        if cond is None and self._opens_sentence(first):
            cond = leading_slope(first)  # "going down, | add 2 cm/s"
        if cond is not None and second.connective in _AFTER_CONDITION and condition_only(first, cond):
            pairs.append((second, cond))  # "when descending, | go slowly"
        cond = _finished(first, second) or _extension_then_way(first, second)
        if cond is not None:
            pairs.append((second, cond))  # "finish the path and then | carry on 15 cm forward"
        for change, cond in pairs:
            other = second if change is first else first
            speeds = [a for a in other.amounts if a[0].kind in ("percent", "factor", "half", "speed")]
            if speeds and not any(
                a[0].kind in ("percent", "factor", "half", "speed") for a in change.amounts
            ):
                # "increase the speed | when going uphill by 50 %": the amount belongs to the change
                change = replace(change, amounts=[*change.amounts, *speeds])
            lengths = [a for a in other.amounts if a[0].kind == "length"]
            if cond.kind == "beyond" and lengths and not any(a[0].kind == "length" for a in change.amounts):
                # "add an extra 10 cm at the end, | heading right": the length goes the way said after it
                change = replace(change, amounts=[*change.amounts, *lengths])
            try:
                reading = combine(change, cond)
            except NotAnEdit as exc:
                self._sentence(first)
                self._skip_both(first, second, exc.reason)
                return 2
            if reading is not None and reading.edits:
                self._sentence(first)
                try:
                    self._emit(reading, change, [first, second])
                except _Skip as skip:
                    self._skip_both(first, second, skip.reason)
                self.previous_end = second.segment.end
                return 2
        return 0

    def _without_stopping(self, clauses: Sequence[Clause], i: int) -> int:
        """ "at the goal, don't stop: keep heading right for 0.3 m": the goal, a "don't stop" and the
        change after it are one extension (the "don't stop" says to go on)."""
        if i + 2 >= len(clauses):
            return 0
        first, second, third = clauses[i], clauses[i + 1], clauses[i + 2]
        if not (_no_stop(second) and self._same_sentence(second, third)):
            return 0
        cond = condition_of(first)
        if cond is None and _goal_only(first):
            cond = Condition("beyond")
        if cond is None or cond.kind != "beyond" or not condition_only(first, cond):
            return 0
        try:
            reading = combine(third, cond)
        except NotAnEdit:
            return 0
        if reading is None or not reading.edits:
            return 0
        self._sentence(first)
        try:
            self._emit(reading, third, [first, second, third])
        except _Skip as skip:
            self._skip_both(first, third, skip.reason)
        self.previous_end = third.segment.end
        return 3

    def _region_where(self, first: Clause, second: Clause) -> bool:
        """ "stay in the quadrant | where x and y are both positive", "keep to the region | where z is
        below 1.2": a part of the workspace, named by the bounds of the "where" clause after it, is those
        bounds (the region is no object). True when the two clauses were read so."""
        if second.connective not in _REGION_WHERE or not _region_only(first):
            return False
        try:
            reading = read_edits(second)
        except NotAnEdit:
            return False
        if reading is None or not reading.edits or reading.notes or reading.rest:
            return False
        if any(e.type != "bound" for e in reading.edits):
            return False
        self._sentence(first)
        try:
            self._emit(reading, second, [first, second])
        except _Skip as skip:
            self._skip_both(first, second, skip.reason)
        self.previous_end = second.segment.end
        return True

    def _opens_sentence(self, clause: Clause) -> bool:
        """Does the clause open its sentence (nothing but a sentence mark before it since the last one)?"""
        gap = self.text[self.previous_end : clause.segment.start]
        return self.previous_end == 0 or any(mark in gap for mark in ".!?;")

    def _same_sentence(self, a: Clause, b: Clause) -> bool:
        gap = self.text[a.segment.end : b.segment.start]
        return not any(mark in gap for mark in ".!?;")

    def _skip_both(self, first: Clause, second: Clause, reason: str) -> None:
        self._skip(second.segment, reason, start=first.segment.start)
        self.previous_end = second.segment.end
        self.frames, self.last_unsupported = [], True

    def _trapezoid(self, clauses: Sequence[Clause], i: int) -> int:
        """ "ramp up, cruise, ramp down", "accelerate at the start, hold a steady speed, then decelerate
        at the end": one trapezoidal profile (the cruise's speed, if it has one)."""
        loose = i + 2 < len(clauses) and _ramp(clauses[i + 1]) == "cruise"  # up, cruise, down: plain verbs do
        if _ramp(clauses[i], loose) != "up":
            return 0
        j = i + 1
        cruise = None
        if j < len(clauses) and _ramp(clauses[j]) == "cruise":
            cruise, j = clauses[j], j + 1
        if j >= len(clauses) or _ramp(clauses[j], loose) != "down":
            return 0
        fields: dict[str, Any] = {"kind": "trapezoidal"}
        speeds = [a.value for a, *_ in cruise.amounts if a.kind == "speed"] if cruise is not None else []
        if not speeds:  # "ramp the speed up to 0.1 m/s, hold it, ...": the ramp's top is the cruise
            speeds = [a.value for a, _, to, _ in clauses[i].amounts if a.kind == "speed" and to == "to"]
        if speeds and speeds[0] > 0:
            fields["speed"] = speeds[0]
        self._sentence(clauses[i])
        self._emit(Reading([Edit("profile", None, fields)]), clauses[i], list(clauses[i : j + 1]))
        self.previous_end = clauses[j].segment.end
        return j + 1 - i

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

    # -- one clause --------------------------------------------------------------------------------
    def _edit_clause(self, clause: Clause) -> bool:
        """Read one clause as edits of issue #21; True when it was (or was reported)."""
        if self.beyond:
            return False
        if self._follow_extension(clause):
            return True
        if self._pattern_tail(clause):
            return True
        if self._acceleration_tail(clause):
            return True
        try:
            reading = read_edits(clause)
        except NotAnEdit as exc:
            self._report(clause, exc.reason)
            return True
        if reading is None:
            if clause.unsupported or not (clause.marks or clause.subordinate):
                return False  # "zigzag between the cushions": the clause's own reason is reported
            cond = condition_of(clause)
            if cond is not None and cond.kind in ("slope", "turns") and condition_only(clause, cond):
                if self._shared_speed(clause, cond):
                    return True
                self._report(clause, _NO_CHANGE, retract=True)  # "go left while climbing"
                return True
            if clause.marked(*STRONG_MARKS) and not self._left_to_grammar(clause):
                self._report(clause, "no constraint type says this (its words are those of an edit of the "
                                     "whole path, but not in a way one says it)")  # fmt: skip
                return True
            return False
        try:
            self._emit(reading, clause, [clause])
        except _Skip as skip:
            self._report(clause, skip.reason)
        return True

    def _shared_speed(self, clause: Clause, cond: Condition) -> bool:
        """ "slow down near the monitor and in the sharp turns", "go 20 % faster after the kettle and
        uphill": a verbless part after "and" names one more part of the path for the speed change before
        it (a turn_speed or a climb with its direction and factor). True when it was read so."""
        if not _and_between(self.text[self.previous_end : clause.segment.start], clause):
            return False
        if clause.has_verb or clause.actions or clause.mentions:
            return False
        changes = [d for d in self.frames if d.type in _SPEED_CHANGES and not d.manner]
        if not changes or len(changes) != len(self.frames):
            return False
        if any(d.type == "speed" and d.target is None for d in changes):
            return False  # "slow down and in the turns": not one more part of a change over the whole path
        last = changes[-1]
        fields = last.fields
        change = SpeedChange(last.direction, fields.get("factor"), fields.get("speed"), fields.get("delta"),
                             last.intensity)  # fmt: skip
        try:
            reading = speed_where(cond, change)
        except NotAnEdit as exc:
            self._report(clause, exc.reason)
            return True
        if reading is None:
            return False
        try:
            self._emit(reading, clause, [clause])
        except _Skip as skip:
            self._report(clause, skip.reason)
        return True

    def _follow_extension(self, clause: Clause) -> bool:
        """After an extension ("after the goal, go up"), "then go left" is a second move beyond the goal,
        which no record chains: reported. A new sentence without "then" is back on the path."""
        if not self.extending:
            return False
        gap = self.text[self.previous_end : clause.segment.start]
        sequel = clause.connective in _SEQUEL or clause.connective in _COORDINATING
        if any(mark in gap for mark in ".!?;") and clause.connective not in _SEQUEL:
            self.extending = False
            return False
        moves = [a for a in clause.actions if a.type in ("cartesian", "above", "below")]
        if not (sequel and moves and not clause.mentions and len(moves) == len(clause.actions)):
            self.extending = False
            return False
        self._report(clause, "one extension after the goal is possible: no record chains two moves beyond it")
        return True

    def _pattern_tail(self, clause: Clause) -> bool:
        """ "follow a sine wave with an amplitude of 1.5 cm and 3 periods", "oscillate sinusoidally, 15 mm
        amplitude, five cycles", "zigzag, 2 cm to either side": the part after "and" (or a comma, in the same
        sentence) says more of the pattern before it."""
        params = clause.marked("pattern_param")
        lateral = clause.marked("lateral")  # "zigzag, 2 cm either side": the amplitude of the one before
        patterns = [d for d in self.frames if d.type == "pattern"]
        if not (params or lateral) or not patterns or clause.actions:
            return False
        gap = self.text[self.previous_end : clause.segment.start]
        listed = clause.connective == "" and not any(mark in gap for mark in ".!?;")
        if clause.connective not in _COORDINATING and not listed:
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
        gap = self.text[self.previous_end : clause.segment.start]
        listed = clause.connective == "" and not any(mark in gap for mark in ".!?;")
        if clause.connective not in _COORDINATING and not listed:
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

    @staticmethod
    def _left_to_grammar(clause: Clause) -> bool:
        """Stop words the grammar reads itself: "stop at the end" (a profile), "stop for 2 s" (a pause)."""
        return bool(clause.marked("stop")) and (clause.duration or bool(set(clause.ends) & {"goal", "both"}))

    def _report(self, clause: Clause, reason: str, retract: bool = False) -> None:
        start = clause.segment.start
        if retract and clause.connective in _ATTACHING and self.frames:
            start = self._retract(clause, start)
        self._skip(clause.segment, reason, start=start)
        self.frames, self.last_unsupported = [], True

    def _retract(self, clause: Clause, start: int) -> int:
        """Take back the changes of the clause before a condition no type expresses ("go faster | while
        the kettle is boiling"): they hold only then, so they are reported with it. The new start."""
        gap = self.text[self.previous_end : clause.segment.start]
        frames = [d for d in self.frames if d.target is None and d.end <= clause.segment.start]
        if not frames or any(mark in gap for mark in ".!?;"):
            return start
        self.drafts = [d for d in self.drafts if all(d is not f for f in frames)]
        return min(start, *(f.start for f in frames))

    # -- output ------------------------------------------------------------------------------------
    def _emit(self, reading: Reading, change: Clause, clauses: Sequence[Clause]) -> None:
        start = min(c.segment.start for c in clauses)
        end = max(c.segment.end for c in clauses)
        emphasis = any(c.emphasis for c in clauses) or any(p.emphasis for p in self.pending if not p.targets)
        hedge = any(c.hedge for c in clauses) or any(p.hedge for p in self.pending if not p.targets)
        self.pending = [p for p in self.pending if p.targets]
        for note in reading.notes:
            self._skip(change.segment, note)
        drafts: list[Draft] = []
        for edit in reading.edits:
            target = None
            if edit.mention is not None and edit.mention.anaphor and not self.last_targets:
                places = [p for p in self.pending if p.targets]
                if places:  # "pass around the kettle, not over it": "it" is the place named before
                    self.last_targets = list(places[-1].targets or [])
                    self.pending = [p for p in self.pending if p is not places[-1]]
            names: list[str | None] = [None]
            if edit.mention is not None:
                found = self._resolve(edit.mention)
                if not found:
                    raise _Skip("names no object of the scene")
                if len(found) > 1 and edit.type != "not_over":
                    raise _Skip(f"a {edit.type} is about one object, not several ({', '.join(found)})")
                names = list(found)  # "don't pass over the bowls": one record each
            intensity = edit.intensity if edit.intensity is not None else change.intensity
            for target in names:
                d = Draft(edit.type, edit.direction, target, start, end, intensity=intensity or 1.0,
                          fields=dict(edit.fields), emphasis=emphasis, hedge=hedge)  # fmt: skip
                same = next((x for x in self.drafts if _same_record(x, d)), None)
                if same is not None:  # "don't go past the teddy bear, stop there": one stop
                    same.end = max(same.end, d.end)
                    continue
                drafts.append(d)
        changed: list[Draft] = []
        if reading.rest:  # "go higher zigzagging", "move right while keeping a constant acceleration"
            keep = reading.rest
            rest = replace(
                change,
                actions=[change.actions[i] for i in keep],
                action_phrases=[change.action_phrases[i] for i in keep],
                action_intensity=[change.action_intensity[i] for i in keep],
                action_starts=[change.action_starts[i] for i in keep],
                amounts=[a for a in change.amounts if a[0].kind == "length"]
                if not any(e.type == "pattern" for e in reading.edits)
                else [],
                marks=[],
                profile=[],
                halt=False,
            )
            self._changes(rest)
            changed = list(self.frames)
        self.drafts.extend(drafts)
        self.frames, self.last_unsupported = changed + drafts, False
        self.extending = any(d.type == "extend" for d in drafts)
        named = [d.target for d in drafts if d.target]
        if named:
            self.last_targets = list(dict.fromkeys(named))

    def _speed_at_place(self, clause: Clause, targets: Sequence[str]) -> bool:
        """ "slow down in the sharp turns and near the monitor", "speed up after passing the mug and close
        to the kettle": a verbless place after "and" is one more part of the path for the speed change of
        a part before it — a speed near the object, with the change's direction and factor. True when it
        was read so (a bare "and the lamp" after a section is the section's second object instead)."""
        if not _and_between(self.text[self.previous_end : clause.segment.start], clause):
            return False
        places = [m for m in clause.mentions if m.cue and m.cue not in PASSING]
        if clause.time or clause.actions or not places or len(places) != len(clause.mentions):
            return False
        parts = [d for d in self.frames if d.type in ("turn_speed", "climb", "section")]
        if not parts or len(parts) != len(self.frames):
            return False
        if any(d.direction is None or {"speed", "delta"} & d.fields.keys() for d in parts):
            return False  # a speed in m/s, a change by m/s: no field of a speed near an object
        last = parts[-1]
        fields = {"factor": last.fields["factor"]} if "factor" in last.fields else {}
        seg = clause.segment
        copies = [Draft("speed", last.direction, name, seg.start, seg.end, intensity=last.intensity,
                        fields=dict(fields), emphasis=last.emphasis or clause.emphasis, hedge=last.hedge)
                  for name in targets]  # fmt: skip
        self.drafts.extend(copies)
        self.frames = copies
        self.last_targets = list(targets)
        return True

    def _place_for_edits(self, clause: Clause) -> None:
        """A place or a second object for edits that take none ("zigzag when near the vase", "never go
        higher than 1.2 m when close to the vase"): those edits hold only there, which no record says, so
        they are taken back and reported with the place."""
        untargeted = [d for d in self.frames if d.type not in _TARGETED]
        if not untargeted:
            return
        gap = self.text[self.previous_end : clause.segment.start]
        start = None
        if not any(mark in gap for mark in ".!?;"):
            self.drafts = [d for d in self.drafts if all(d is not f for f in untargeted)]
            start = min(d.start for d in untargeted)
        raise _Skip(_NO_PLACE.format(type=untargeted[0].type.replace("_", " ")), start=start)


#: connectives of a clause that says which part of the workspace is meant ("the region *where* x < 0")
_REGION_WHERE = frozenset(["where", "wherever", "in which"])
#: nouns of a part of the workspace ("stay in the *quadrant* where ..."), never objects there
_REGIONS = frozenset(["quadrant", "quadrants", "region", "regions", "area", "areas", "zone", "zones", "half",
                      "part", "side", "space", "workspace", "volume", "sector", "octant", "portion",
                      "halfspace", "subspace"])  # fmt: skip


def _region_only(clause: Clause) -> bool:
    """ "stay in the quadrant", "keep to the part of the workspace": a part of the workspace, and
    nothing else (no object, no change of its own)."""
    if clause.actions or clause.amounts or clause.marks or clause.profile or clause.ends or clause.time:
        return False
    if clause.content or clause.unsupported or clause.negations or not clause.mentions:
        return False
    regions = set(clause.words) & _REGIONS
    return bool(regions) and all(
        not m.names and not m.anaphor and bool(m.phrase) and m.phrase[-1] in _REGIONS | {"workspace"}
        for m in clause.mentions
    )


def _and_between(gap: str, clause: Clause) -> bool:
    """Is the clause joined to the one before it by "and" ("..., and in the sharp turns", "... and when
    going downhill") within the sentence (``gap``: the text between them)?"""
    if any(mark in gap for mark in ".!?;"):
        return False
    return clause.connective in _COORDINATING or "and" in gap.lower().replace(",", " ").split()


def _may_pair(clause: Clause) -> bool:
    """Could the clause be the condition of a pair ("when descending", "after passing the bowl")?"""
    return bool(clause.marks or clause.time or clause.ends or clause.subordinate or clause.unsupported) or (
        bool(clause.mentions)
        and (any(w in ("on", "onwards", "onward") for w in clause.words) or clause.words[:1] == ["past"])
    )


#: going on at the goal, said as a stop negated ("at the goal, don't stop: keep heading right")
_NO_STOP = frozenset(
    f"{neg} {verb}{there}"
    for neg in ("don't", "do not", "never", "please don't", "please do not")
    for verb in ("stop", "halt", "stop moving")
    for there in ("", " there", " yet", " at the goal")
) | frozenset(["without stopping", "no stopping", "keep going", "keep moving", "carry on"])


#: participles of going a way ("add 10 cm at the end, *heading* right")
_HEADING = frozenset(["heading", "going", "moving", "travelling", "traveling", "pointing", "directed"])


def _extension_then_way(first: Clause, second: Clause) -> Condition | None:
    """ "go on beyond the final position, 40 cm to the back": an extension with no way, then a way and a
    length with no verb of its own (the way the extension goes)."""
    heading = second.words[:1] and second.words[0] in _HEADING  # "..., heading right"
    if (second.has_verb and not heading) or second.mentions or second.connective not in ("", "and"):
        return None
    if not second.actions or any(a.type not in ("cartesian", "above", "below") for a in second.actions):
        return None
    try:
        reading = read_edits(first)
    except NotAnEdit:
        return None
    if reading is None or [e.type for e in reading.edits] != ["extend"]:
        return None
    extension = reading.edits[0]
    if extension.direction is not None or (
        extension.fields and any(a.kind == "length" for a, *_ in second.amounts)
    ):
        return None  # the length said twice ("go on 10 cm, 20 cm to the left"): which one is meant?
    return Condition("beyond")


def _no_stop(clause: Clause) -> bool:
    """ "don't stop", "do not stop there", "without stopping": a negated stop and nothing else."""
    if " ".join(clause.words) in _NO_STOP:
        return True
    stops = clause.marked("stop")
    return (
        bool(stops)
        and len(clause.marks) == len(stops)
        and clause.negations % 2 == 1
        and not (clause.actions or clause.amounts or clause.mentions or clause.profile or clause.ends)
    )


def _goal_only(clause: Clause) -> bool:
    """ "at the goal", "at the end": the goal and nothing else."""
    return (
        set(clause.ends) == {"goal"}
        and not (clause.actions or clause.amounts or clause.profile or clause.halt or clause.time)
        and not (clause.marks or clause.content)
    )


def _shifted(clause: Clause) -> Clause:
    """The clause with a pattern word marked before its words (its marks shifted by one)."""
    return replace(clause, marks=[0, *(k + 1 for k in clause.marks)])


def _same_record(a: Draft, b: Draft) -> bool:
    return (a.type, a.direction, a.target, a.fields) == (
        b.type,
        b.direction,
        b.target,
        b.fields,
    ) and a.type in ("stop", "not_over", "bound", "smooth_corners")


def _ramp(clause: Clause, loose: bool = False) -> str | None:
    """ "up" (speeding up at the start, "ramp up"), "down" (slowing down at the end, "ramp down"),
    "cruise" (a constant speed) or None, for clauses with no object. ``loose``: between them is a cruise,
    so a plain "accelerate" / "decelerate" is a ramp too ("accelerate, then cruise, then decelerate"), and
    "speed up to 0.1 m/s" one up to its cruise."""
    if _holding(clause) or _level(clause):
        return "cruise"
    if clause.mentions and any(not m.vague for m in clause.mentions):
        return None
    change = speed_change(clause)
    direction = change.direction if change is not None else None
    ends = set(clause.ends)
    plain = loose and not ends and change is not None and change.factor is None and change.speed is None
    top = any(a.kind == "speed" and before == "to" for a, _, before, _ in clause.amounts)
    up_to = loose and not ends and change is not None and change.factor is None and top
    if "accelerate" in clause.profile or (direction == "faster" and (ends == {"start"} or plain or up_to)):
        return "up"
    if "decelerate" in clause.profile or (direction == "slower" and (ends == {"goal"} or plain)):
        return "down"
    if "constant" in clause.profile and not ends and direction is None:
        return "cruise"
    return None


#: what else an acceleration said after a constant acceleration may say ("0.08 m/s² of deceleration")
_ACCELERATION_TAIL = frozenset(["of", "a", "an", "the", "at", "with", "rate", "acceleration", "deceleration",
                                "accel", "decel", "is", "and", "constant", "steady", "fixed"])  # fmt: skip
#: words that name a trapezoid's flat top beside it ("top speed 0.2 m/s", "0.18 m/s in the middle")
_TOP_WORDS = frozenset(["top", "peak", "max", "maximum", "highest", "cruise", "cruising", "plateau", "middle",
                        "flat"])  # fmt: skip
#: what else such a clause may say
_TOP_FILLERS = frozenset(["speed", "velocity", "with", "a", "the", "of", "at", "in", "during", "on", "its",
                          "and", "part", "section", "stretch", "m", "s", "cm", "mm", "per", "second", "is",
                          "be"])  # fmt: skip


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
_LEVEL = frozenset(["flat", "level", "plateau", "plateaus", "even"])
_LEVEL_WORDS = _LEVEL | frozenset(["stay", "keep", "hold", "remain", "be", "go", "it", "there", "the",
                                   "speed",
                                   "then", "off", "out", "for", "a", "while", "bit"])  # fmt: skip


def _level(clause: Clause) -> bool:
    """ "stay flat", "level off", "plateau for a while": between two ramps, the speed kept (a cruise)."""
    words = set(clause.words)
    return bool(words & _LEVEL) and words <= _LEVEL_WORDS and not (clause.actions or clause.amounts)


#: verbs of keeping the speed reached ("hold it", "keep it there"), and words that may follow them
_HOLD_VERBS = frozenset(["hold", "keep", "maintain", "sustain"])
_HOLD_AFTER = frozenset(["there", "steady", "constant", "level", "for", "a", "while", "bit", "briefly"])


def _holding(clause: Clause) -> bool:
    """ "hold it", "keep it there", "maintain that for a while": the speed just reached, kept (a cruise
    between two ramps; alone, "hold it" says nothing the grammar reads)."""
    words = clause.words
    if len(words) < 2 or clause.actions or clause.amounts or clause.marks or clause.ends or clause.profile:
        return False
    return words[0] in _HOLD_VERBS and words[1] in ("it", "that", "this") and set(words[2:]) <= _HOLD_AFTER


def _finished(first: Clause, second: Clause) -> Condition | None:
    """ "finish the path and then carry on 15 cm forward", "at the end, continue 10 cm to the left",
    "reach the goal, then keep going 5 cm up": after the goal (but "At the end, go up 10 cm" moves the
    goal)."""
    if set(first.ends) != {"goal"} or first.amounts or first.profile or first.halt:
        return None
    if not all(_arriving(a, p) for a, p in zip(first.actions, first.action_phrases, strict=True)):
        return None  # "reach the goal" arrives there; "go left at the goal" moves it
    going_on = going_on_words(second.words, verbs=True)
    if not (second.connective in _SEQUEL or (second.connective in ("", "and") and going_on)):
        return None
    if first.time or first.mentions or first.marks:
        return None
    return Condition("beyond")


#: verbs of arriving at the goal ("reach the goal, then ...")
_ARRIVING_VERBS = frozenset(["reach", "get to", "come to", "arrive at", "go to", "move to", "make it to"])


def _arriving(action: Any, phrase: str) -> bool:
    """Is the action only a verb of arriving ("reach", "get to"), with no way of its own?"""
    return action.type == "distance" and phrase in _ARRIVING_VERBS
