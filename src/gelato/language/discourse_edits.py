"""The embedded parser's rules for the edits of issue #21 (a part of
:class:`gelato.language.embedded._Discourse`, like :mod:`.discourse_ends`).

- a clause that asks for one of them by itself ("never go higher than 1.25 m", "slow down in the sharp
  turns", "keep 0.1 m/s after passing the red bowl") gives its records
  (:func:`~gelato.language.edit_clauses.read_edits`), and the changes of place next to them stay
  ("go higher, zigzagging with 1 cm amplitude");
- a change and the condition next to it in the same sentence go together, whichever comes first:
  "stop | when you get near the red bowl", "speed up | while climbing", "when descending, | go
  slowly", "after the goal, | keep going 10 cm forward", "if you come within 5 cm of the vase, | stop"
  (:func:`~gelato.language.edit_clauses.combine`); so do a condition asked as a question opening its
  sentence ("going up? | faster"), a bare place before a stop ("near the kettle, | stop") and an ending
  early beside a place ("end the path early, | near the toaster": a stop there);
- a part of the workspace said after "when / where / if" ("where x is between 0.1 and 0.3, | slow
  down") is a place no record limits a change to: both are reported, never a bound and an unconditional
  change;
- "ramp up, cruise, ramp down" and a trapezoid beside its cruise are one trapezoidal profile
  (:mod:`.discourse_ramps`); a part that completes the edit before it is read into it
  (:mod:`.discourse_tails`: "stop short of the X, 10 cm away");
- a condition no change takes ("when descending" alone, "go left while climbing") and a change whose
  "when/while" part cannot be read ("go faster while the kettle is boiling") are reported together:
  the change is never made unconditionally.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any

from gelato.language.clauses import Clause, Mention
from gelato.language.discourse_ramps import Ramps
from gelato.language.discourse_tails import Tails
from gelato.language.drafts import _ATTACHING, _COORDINATING, _SEQUEL, Draft, _Skip
from gelato.language.edit_clauses import (
    _EARLY,
    STRONG_MARKS,
    Condition,
    NotAnEdit,
    Reading,
    SpeedChange,
    _ends_only,
    _objects,
    combine,
    condition_of,
    condition_only,
    going_on_words,
    leading_slope,
    read_edits,
    speed_change,
    speed_where,
    whole_path_only,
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
_NO_REGION = (
    "a change limited to a part of the workspace ('where x is above 0.3') has no record; a bound keeps the "
    "whole path in it ('keep x above 0.3')"
)


class Edits(Ramps, Tails):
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
        if i + 1 >= len(clauses):
            return 0
        first, second = clauses[i], clauses[i + 1]
        if not self._same_sentence(first, second):
            return self._asked_condition(first, second)
        if self._trapezoid_cruise(first, second):
            return 2
        used = self._without_stopping(clauses, i)
        if used:
            return used
        if self._region_where(first, second):
            return 2
        if self._bounds_as_place(first, second):
            return 2
        if not (
            _may_pair(first) or _may_pair(second) or leading_slope(first) or _place_of_stop(first, second)
        ):
            return 0
        pairs = []
        cond = condition_of(second)
        placed = speed_change(first) is not None and bool(condition_of(first) or _objects(first))
        if placed and _and_between(self.text[first.segment.end : second.segment.start], second):
            cond = None  # "slow down near the monitor | and when going downhill": one more part, not a limit
        if cond is not None and self._opens_next(clauses, i + 1):
            cond = None  # "move up 10 cm, | and when you reach the goal, | go on 15 cm right": the next one's
        if cond is not None and second.connective in _POST and condition_only(second, cond):
            pairs.append((first, cond))  # "stop | when you get near the red bowl"
        cond = self._leading_condition(first, second)
        if cond is not None:
            pairs.append((second, cond))  # "when descending, | go slowly"
        cond = _finished(first, second) or _extension_then_way(first, second)
        if cond is not None:
            pairs.append((second, cond))  # "finish the path and then | carry on 15 cm forward"
        place = _bare_place(second)
        if place is not None and _ends_early(first) and second.connective in _POST:
            pairs.append((first, Condition("object", None, place)))  # "end the path early, | near the X"
        return self._read_pairs(first, second, pairs)

    def _opens_next(self, clauses: Sequence[Clause], i: int) -> bool:
        """Is clause ``i``, joined to the one before it by "and", the leading condition of the change after
        it in the same sentence ("..., and when you reach the goal, | carry on 15 cm to the right")?"""
        if i < 1 or i + 1 >= len(clauses):
            return False
        before, clause, after = clauses[i - 1], clauses[i], clauses[i + 1]
        if not self._same_sentence(clause, after):
            return False
        if not _and_between(self.text[before.segment.end : clause.segment.start], clause):
            return False
        return self._leading_condition(clause, after) is not None

    def _leading_condition(self, first: Clause, second: Clause) -> Condition | None:
        """The condition ``first`` states for the change of ``second`` after it ("when descending, | go
        slowly", "going down, | add 2 cm/s", "near the kettle, | stop"), or None."""
        if second.connective not in _AFTER_CONDITION:
            return None
        cond = condition_of(first)
        if cond is None and self._opens_sentence(first):
            cond = leading_slope(first) or _place_of_stop(first, second)
        return cond if cond is not None and condition_only(first, cond) else None

    def _asked_condition(self, first: Clause, second: Clause) -> int:
        """ "going up? faster", "sharp turns? slow down there": a condition asked as a question opening its
        sentence, then the change, is that change's condition (as "when going up, faster"). How many
        clauses were used (2 or 0)."""
        gap = self.text[first.segment.end : second.segment.start]
        if "".join(gap.split()) != "?" or not self._opens_sentence(first):
            return 0
        cond = self._leading_condition(first, second)
        return 0 if cond is None else self._read_pairs(first, second, [(second, cond)])

    def _read_pairs(self, first: Clause, second: Clause, pairs: Sequence[tuple[Clause, Condition]]) -> int:
        """Read the first of ``pairs`` (a change of ``first`` or ``second`` and the condition the other
        states) that gives records; how many clauses were used (2 or 0)."""
        for change, cond in pairs:
            other = second if change is first else first
            refused = None if other.marked("smoothing") else whole_path_only(change, cond)
            if refused is not None:  # "in the turns, | zigzag" (but "smooth the corners" is no condition)
                self._sentence(first)
                self._skip_both(first, second, refused)
                return 2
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
        gap = self.text[second.segment.end : third.segment.start]
        if not (_no_stop(second) and not any(mark in gap for mark in ".!?")):  # "don't stop yet; go on 20 cm"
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

    def _bounds_as_place(self, first: Clause, second: Clause) -> bool:
        """ "where x is between 0.1 and 0.3, slow down", "slow down when z is above 1 m": a part of the
        workspace said after "when / where / if" is the place of the change next to it, which no record
        limits to it — both are reported (never a bound and an unconditional change). But "while staying
        below 1.3 m" keeps the path there: a bound of its own. True when they were reported."""
        for place, change in ((first, second), (second, first)):
            if place.connective not in _STATE_CONNECTIVES or _STAYING.intersection(place.words):
                continue
            if not _bounds_only(place) or _bounds_only(change):
                continue
            if not (change.actions or change.marks or speed_change(change) is not None):
                continue
            self._sentence(first)
            self._skip_both(first, second, _NO_REGION)
            return True
        return False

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

    # -- one clause --------------------------------------------------------------------------------
    def _edit_clause(self, clause: Clause) -> bool:
        """Read one clause as edits of issue #21; True when it was (or was reported)."""
        if self.beyond:
            return False
        if self._follow_extension(clause):
            return True
        if self._tail(clause):  # "..., 15 mm amplitude", "stop short of the X, 10 cm away"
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
                if self._listed(change) and self._merged_range(d):  # "z >= 0.8 and z <= 1.2"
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


#: the cues of a bare place ("*near* the kettle", "*by* the kettle")
_PLACE_CUES = frozenset(["near", "close to", "next to", "beside", "by", "nearby", "close by", "right next to",
                         "in front of", "at"])  # fmt: skip


def _bare_place(clause: Clause) -> Mention | None:
    """The object of a clause that is only a place ("near the kettle", "close to the toaster", "by the
    vase"), or None."""
    objects = _objects(clause)
    if len(objects) != 1 or len(clause.mentions) != 1 or objects[0].cue not in _PLACE_CUES:
        return None
    if clause.amounts or clause.marks or clause.ends or clause.time or clause.profile or clause.halt:
        return None
    if clause.content or clause.negations or clause.unsupported or clause.subordinate:
        return None
    if any(not (a.type == "distance" and a.kind == "weak") for a in clause.actions):
        return None
    return objects[0]


def _place_of_stop(first: Clause, second: Clause) -> Condition | None:
    """ "near the kettle, | stop", "by the vase, | come to a halt": a place opening the sentence, before a
    stop that names no place of its own, is where it stops (before another change it stays a place)."""
    place = _bare_place(first)
    if place is None or not (second.marked("stop") or second.halt) or _objects(second) or second.ends:
        return None
    return Condition("object", None, place)


def _ends_early(clause: Clause) -> bool:
    """ "end the path early", "finish prematurely": the path ends before its goal (a stop, where the place
    next to it says)."""
    return _ends_only(clause) and bool(_EARLY.intersection(clause.words))


#: connectives of a clause that says where or when a state holds ("*where* x is above 0.3")
_STATE_CONNECTIVES = frozenset(["when", "whenever", "where", "wherever", "if", "every time", "each time"])
#: verbs of keeping a state ("while *staying* below 1.3 m"): a bound of its own, never a place
_STAYING = frozenset(["stay", "stays", "staying", "keep", "keeps", "keeping", "remain", "remains",
                      "remaining"])  # fmt: skip


def _bounds_only(clause: Clause) -> bool:
    """Does the clause read as bounds of the workspace and nothing else ("x is between 0.1 and 0.3")?"""
    try:
        reading = read_edits(clause)
    except NotAnEdit:
        return False
    if reading is None or not reading.edits or reading.rest:
        return False
    return all(e.type == "bound" for e in reading.edits)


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
    for there in ("", " there", " yet", " there yet", " just yet", " at the goal", " at the goal yet")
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


def _same_record(a: Draft, b: Draft) -> bool:
    return (a.type, a.direction, a.target, a.fields) == (
        b.type,
        b.direction,
        b.target,
        b.fields,
    ) and a.type in ("stop", "not_over", "bound", "smooth_corners")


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
