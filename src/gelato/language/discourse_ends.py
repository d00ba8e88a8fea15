"""The embedded parser's rules for the ends of the path: clauses about what happens after the goal or
before the start, endpoint and profile edits, and "At the end, ..." places (a part of
:class:`gelato.language.embedded._Discourse`, kept apart for size)."""

from __future__ import annotations

from dataclasses import replace

from gelato.language.clauses import Clause
from gelato.language.discourse_rules import DiscourseRules
from gelato.language.drafts import (
    _ARRIVALS,
    _ATTACHING,
    _BEYOND,
    _COORDINATING,
    _SEQUENCE,
    Draft,
    _Pending,
    _Skip,
)
from gelato.language.edit_clauses import passed
from gelato.language.path_edits import (
    NeedsChange,
    NotAPathEdit,
    PathEdit,
    edits_at_ends,
    read_path_edits,
    unused_amounts,
)

#: a direction word right after one of these is about the speed ("keep the pace up"), not a place
_PACE = frozenset(["speed", "pace", "velocity", "tempo"])


class PathEnds(DiscourseRules):
    """The discourse's rules for the ends of the path; its state and helpers are the discourse's."""

    beyond: str | None
    sentence_first: int
    previous_end: int
    text: str

    def _is_beyond(self, clause: Clause) -> bool:
        """ "after reaching the goal", "once you get to the end", "before the start", "overshoot"."""
        if clause.unsupported == _BEYOND:
            return True
        ends = set(clause.ends) | ({"start", "goal"} if "both" in clause.ends else set())
        words = {t.text for t in clause.segment.tokens}
        arrives = bool(words & _ARRIVALS) or any(
            p in ("reach", "go to", "come to") for p in clause.action_phrases
        )
        after = clause.time == "after" or (clause.connective in ("when", "whenever") and arrives)
        if clause.time == "after" and any(not m.soft and (m.anchored or m.definite) for m in clause.mentions):
            return True  # "after you reach the sofa, walk 1 m to the right": a sequence in time
        if any(not m.soft and passed(clause, m) for m in clause.mentions):
            return True  # "when you are past the vase, go left": the same
        return (after and "goal" in ends) or (clause.time == "before" and "start" in ends)

    def _beyond(self, clause: Clause) -> None:
        """Report the clause; a clause that only says "after reaching the goal" after a change of its
        sentence takes that change with it ("continue 20 cm to the right, after you reach the goal")."""
        own = [
            a
            for a, p in zip(clause.actions, clause.action_phrases, strict=True)
            if not (a.type == "distance" and (p in ("reach", "go to", "come to") or a.kind == "weak"))
        ]
        start = clause.segment.start
        words = {t.text for t in clause.segment.tokens}
        kind = self.beyond or (
            "before" if clause.time == "before" or words & {"before", "prior"} else "after"
        )
        previous = self.unsupported[-1][3] if self.unsupported else _BEYOND
        reason = previous if self.beyond else _BEYOND  # a later clause of the sentence: the same reason
        passing = any(passed(clause, m) for m in clause.mentions)  # "go left | when you are past the X"
        if not self.beyond and not clause.ends and (clause.time == "after" or passing):
            reason = _SEQUENCE
        if not self.beyond and not own and (not clause.connective or passing) and self.frames:
            sentence = self.drafts[self.sentence_first :]
            retract = [d for d in sentence if any(d is f for f in self.frames)]
            if retract:
                start = min(d.start for d in retract)
                self.drafts = [d for d in self.drafts if all(d is not r for r in retract)]
        self._skip(clause.segment, reason, start=start)
        self.beyond, self.frames, self.last_unsupported, self.pending = kind, [], True, []

    def _with_pending_ends(self, clause: Clause) -> Clause:
        """ "At the end, speed up": a waiting end of the path makes the next change a path edit."""
        waiting = [p for p in self.pending if p.ends]
        if not waiting or not (clause.actions or clause.mentions or clause.ends):
            return clause
        if clause.ends and clause.connective not in _COORDINATING:
            return clause  # "At the start ... . At the end, ...": each end its own
        self.pending = [p for p in self.pending if not p.ends]
        return replace(
            clause,
            ends=list(dict.fromkeys([*(e for p in waiting for e in p.ends), *clause.ends])),
            ends_from=min(p.start for p in waiting),  # the edit's text starts there ("At the end, ...")
        )

    def _path_edits(self, clause: Clause) -> bool:
        """Read the clause as endpoint / profile edits; True when it was one (or was reported)."""
        try:
            edits = read_path_edits(clause)
        except NeedsChange:
            if self._ends_for_frames(clause):
                return True
            self.pending.append(_Pending(clause.segment.start, emphasis=clause.emphasis, hedge=clause.hedge,
                                         ends=list(clause.ends)))  # fmt: skip
            return True
        except NotAPathEdit as exc:
            raise _Skip(exc.reason) from None
        if not edits:
            return False
        seg = clause.segment
        local = self._local_part(clause, edits)
        lengths = [a for a in clause.amounts if a[0].kind == "length"] if local else []
        rest = replace(clause, amounts=[a for a in clause.amounts if all(a is not x for x in lengths)])
        for note in unused_amounts(rest, edits):
            self._skip(seg, note)
        froms = [] if clause.ends_from is None else [clause.ends_from]
        start = min([seg.start, *froms, *(p.start for p in self.pending if not p.targets)])
        emphasis = clause.emphasis or any(p.emphasis for p in self.pending if not p.targets)
        hedge = clause.hedge or any(p.hedge for p in self.pending if not p.targets)
        self.pending = [p for p in self.pending if p.targets]
        drafts = []
        for edit in edits:
            target = None
            if edit.mention is not None:
                names = self._resolve(edit.mention)
                if not names or len(names) != 1:
                    raise _Skip("an end of the path moves onto one object, not several")
                target = names[0]
            intensity = edit.intensity if edit.intensity is not None else clause.intensity
            d = Draft(edit.type, edit.direction, target, start, seg.end, intensity=intensity or 1.0,
                      fields=dict(edit.fields), emphasis=emphasis, hedge=hedge)  # fmt: skip
            if not self._merge_profile(d):
                drafts.append(d)
        changed: list[Draft] = []
        if local is not None:  # "go left at 0.2 m/s": the change of place as well as the profile
            self._changes(replace(local, amounts=lengths))
            changed = list(self.frames)
        self.drafts.extend(drafts)
        self.frames, self.last_unsupported = changed + drafts, False
        if any(d.target for d in drafts):
            self.last_targets = [d.target for d in drafts if d.target]
        return True

    @staticmethod
    def _local_part(clause: Clause, edits: list[PathEdit]) -> Clause | None:
        """The clause's changes of place that its profile edits leave out ("go left at 0.2 m/s", "go
        to the front at a constant speed"), as a clause of their own; None when there are none. With
        an end of the path they are its moves instead ("end higher")."""
        if any(e.type != "profile" for e in edits) or clause.ends:
            return None
        words = [t.text for t in clause.segment.tokens if t.kind != "punct" or t.text == "%"]
        keep = [
            i
            for i, a in enumerate(clause.actions)
            if a.type in ("cartesian", "above", "below")
            and not (
                0 < clause.action_starts[i] <= len(words) and words[clause.action_starts[i] - 1] in _PACE
            )
        ]  # "keep the speed up": no direction
        if not keep:
            return None
        return replace(
            clause,
            actions=[clause.actions[i] for i in keep],
            action_phrases=[clause.action_phrases[i] for i in keep],
            action_intensity=[clause.action_intensity[i] for i in keep],
            action_starts=[clause.action_starts[i] for i in keep],
            profile=[],
            halt=False,
        )

    def _merge_profile(self, d: Draft) -> bool:
        """ "ease off towards the end and stop at the goal": one decelerate profile (to a stop)."""
        if d.type != "profile":
            return False
        same = [
            x for x in self.drafts if x.type == "profile" and x.fields.get("kind") == d.fields.get("kind")
        ]
        if not same:
            return False
        kept = same[0]
        kept.fields["stop"] = kept.fields.get("stop", False) or d.fields.get("stop", False)
        if "speed" in d.fields and kept.fields.get("speed", d.fields["speed"]) != d.fields["speed"]:
            # "go at 0.2 m/s, then at 0.3 m/s": two speeds are never merged into one silently
            self.drafts = [x for x in self.drafts if x is not kept]
            raise _Skip("two different constant speeds; say which one is meant", start=kept.start)
        if "speed" in d.fields:
            kept.fields.setdefault("speed", d.fields["speed"])
        kept.end = max(kept.end, d.end)
        return True

    def _ends_for_frames(self, clause: Clause) -> bool:
        """An end of the path with no change of its own, right after changes of the same sentence:

        - after endpoint or profile edits, "and" gives the new end the same edit ("lower the start by
          3 cm and the goal by 6 cm", "slow down at the start and at the end");
        - after global speed or cartesian changes, the end says where they apply ("go faster,
          especially towards the end" is an accelerate profile).
        """
        if clause.connective not in ("", *_COORDINATING, *_ATTACHING) or not self.frames or clause.inverted:
            return False
        whole_path = all(d.type in ("endpoint", "profile") and d.direction for d in self.frames)
        if whole_path and clause.connective in _COORDINATING:
            lengths = [a.value for a, *_ in clause.amounts if a.kind in ("length", "bare") and a.value > 0]
            try:
                copies = [
                    self._redraft(d, edit, clause)
                    for d in self.frames
                    for edit in edits_at_ends(
                        "speed" if d.type == "profile" else "cartesian",
                        d.direction,
                        lengths[0] if lengths else d.fields.get("amount"),
                        clause.ends,
                    )
                ]
            except NotAPathEdit as exc:
                raise _Skip(exc.reason) from None
            self.drafts.extend(copies)
            self.frames = copies
            return True
        if any(d.target is not None or d.type not in ("speed", "cartesian") for d in self.frames):
            return False
        try:
            rebuilt = [
                self._redraft(d, edit, clause)
                for d in self.frames
                for edit in edits_at_ends(d.type, d.direction, d.fields.get("amount"), clause.ends)
            ]
        except NotAPathEdit:
            return False
        for d in rebuilt:
            d.start = min(f.start for f in self.frames)
        self.drafts = [d for d in self.drafts if all(d is not f for f in self.frames)] + rebuilt
        self.frames = rebuilt
        return True

    @staticmethod
    def _redraft(d: Draft, edit: PathEdit, clause: Clause) -> Draft:
        return Draft(edit.type, edit.direction, None, clause.segment.start, clause.segment.end,
                     intensity=d.intensity, fields=dict(edit.fields), emphasis=d.emphasis,
                     hedge=d.hedge)  # fmt: skip

    def _is_place(self, clause: Clause) -> bool:
        """Is a verbless locative a place for a change ("Near the vase, slow down", "go left, near the
        pot", "... and near the glass")? Yes for "near"-like words; "above"/"below" are places only when
        the previous change already has one, else their own change ("go up and over the train")."""
        if clause.actions[0].type == "distance" or not self.frames or clause.subordinate:
            return True
        if all(d.type in ("above", "below") for d in self.frames):
            return False  # "stay under the lamp and above the keyboard": a vertical change of its own
        return all(d.target is not None for d in self.frames)
