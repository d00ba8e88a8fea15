"""The embedded parser: clauses in their discourse -> constraint dicts (no network, no model).

An instruction is split into clauses (:func:`~gelato.language.tokens.split_clauses`), each read by
:mod:`gelato.language.clauses`; this module links them the way a listener does:

- a clause with a change and an object gives one constraint per action and object;
- a verbless clause with an object reuses the previous clause's change (a verb shared by two
  objects: "stay away from the vase and the glass"), or, introduced by "when/while", says where the
  previous change applies ("go faster when passing near the pot"); opening the instruction ("Near the
  vase, slow down") it waits for the next clause;
- pronouns ("it", "them", "there") refer to the latest object(s);
- negation and "too" invert the change; metric amounts fill the metric fields
  (:mod:`gelato.language.metrics`);
- a clause about an end of the path or its speed profile becomes an endpoint or profile edit
  (:mod:`gelato.language.path_edits`); "At the end, ..." says where the next change applies;
- a clause about what happens after the goal or before the start ("after reaching the goal, continue
  to the right") is unsupported, and so is the rest of its sentence; so is a duration ("hover for a
  few seconds");
- coordination shares what one side leaves out: "move left and up by 10 cm" moves both by 10 cm;
  two changes in one clause each keep their own object ("closer to the bow keeping a greater
  distance from the briard");
- a participle clause ("go to the front decelerating to 0 speed") is a clause of its own
  (:func:`~gelato.language.clauses.split_participles`): its change, or its reason in ``unsupported``;
- anything no constraint type expresses goes to ``unsupported`` with a reason, and the rest is kept.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import replace
from typing import Any

from gelato.errors import GelatoError, InputError
from gelato.language.amounts import find_amounts
from gelato.language.clauses import (
    PLACE_PARTICIPLES,
    Clause,
    Mention,
    analyse_segment,
    find_names,
    split_participles,
)
from gelato.language.corrections import Refused, take_corrections
from gelato.language.discourse_changes import Changes
from gelato.language.discourse_concepts import SecondReading
from gelato.language.discourse_context import settle_context
from gelato.language.discourse_edits import Edits
from gelato.language.discourse_ends import PathEnds
from gelato.language.discourse_refused import RefusedParts
from gelato.language.drafts import (
    _ATTACHING,
    _CONNECTIVE_PHRASES,
    _COORDINATING,
    _DURATION,
    _EXCEPTING,
    _MANIPULATION,
    _NO_CHANGE_AT_END,
    _NO_CHANGE_THERE,
    _PLACES,
    _PLACING,
    _SEQUEL,
    OPPOSITE,
    Draft,
    _Pending,
    _Skip,
    draft_dicts,
)
from gelato.language.function_words import ING_NOUNS
from gelato.language.grounding import Grounder
from gelato.language.layout import drop_headers, lay_out
from gelato.language.lexicon import UNSUPPORTED
from gelato.language.normalise import normalise
from gelato.language.normalise_ros import signed_axes
from gelato.language.priority import PriorityConfig
from gelato.language.tagging import axis_spans, range_spans
from gelato.language.tokens import MAX_INSTRUCTION_CHARS, Segment, split_clauses, tokenize

__all__ = ["OPPOSITE", "Draft", "parse_embedded"]

_NO_TYPE = (
    "no constraint type expresses this "
    "(supported: distance, cartesian, speed, above/below, endpoint, profile)"
)

_NO_PARTICIPLE = (
    "'{head}' says how to move, but no constraint type expresses it "
    "(supported: distance, cartesian, speed, above/below, endpoint, profile)"
)

_AND_PLACE = (
    "'and {place}' may say where the change before it applies or be a change of its own; say '... {place}' "
    "without 'and' for the first, or 'and move closer' for the second"
)

log = logging.getLogger(__name__)


class _Discourse(PathEnds, Changes, Edits, SecondReading, RefusedParts):
    """State carried from clause to clause (and from instruction to instruction in a list)."""

    def __init__(self, grounder: Grounder, axes: Any = None) -> None:
        self.grounder = grounder
        self.axes = axes  #: the scene's axes: which direction word a signed axis ("+z", "-y") is
        self.drafts: list[Draft] = []
        self.unsupported: list[tuple[int, int, str, str]] = []  # (start, end, text, reason)
        self.text = ""
        self.frames: list[Draft] = []
        self.last_targets: list[str] = []
        self.pending: list[_Pending] = []
        self.last_unsupported = False
        #: the sentence so far is about what happens after the goal ("after"), before the start ("before"),
        #: after passing an object ("after"), or at a place no type expresses ("place")
        self.beyond: str | None = None
        self.sentence_first = 0  #: index in ``drafts`` of the current sentence's first constraint
        self.previous_end = 0  #: character offset where the previous clause ended
        self.extending = False  #: an extension after the goal was read in this sentence (or its sequel)
        self.refused: list[Refused] = []  #: the negated parts of corrections not yet passed

    # -- entry point per instruction ---------------------------------------------------------------
    def read(self, text: str) -> None:
        self.text = text
        self.frames, self.pending, self.last_unsupported = [], [], False
        self.beyond, self.sentence_first, self.previous_end = None, len(self.drafts), 0
        self.extending = False
        first_new = len(self.drafts)
        tokens = normalise(tokenize(text), self._object_words, self.grounder)  # "speed it up": "speed up it"
        tokens = signed_axes(tokens, self.axes) if self.axes is not None else tokens  # "+z": "up"
        tokens, self.refused = take_corrections(tokens, self._object_words)  # "Not X — Y": X goes
        words = [t.text for t in tokens]
        protected = [(s, e - 1) for s, e, _ in find_names(words, self.grounder)]
        protected += _lexicon_spans(words)
        protected += [(a.start, a.end - 1) for a in find_amounts(words)]  # "30 cm or more"
        protected += range_spans(words)  # "between 1.0 and 1.3 m"
        protected += axis_spans(words)  # "keep x and y positive"
        clauses = [
            analyse_segment(part, self.grounder)
            for segment in split_clauses(tokens, protected)
            for part in split_participles(segment, self.grounder)
        ]
        i = 0
        units = []  # (first clause, clauses read together)
        while i < len(clauses):
            self._refused_before(clauses[i].segment.start)
            used = self._edit_run(clauses, i)  # a change and its condition ("stop | when near the X")
            if not used:
                self._take(clauses[i])
                used = 1
            units.append((i, used))
            i += used
        self._refused_before(len(text) + 1)
        self._flush_pending()
        self._read_again(clauses, units)  # what was reported unsupported, read as concepts
        for d in self.drafts[first_new:]:
            d.text = self._span_text(d.start, d.end)

    # -- helpers -----------------------------------------------------------------------------------
    def _object_words(self, words: Sequence[str]) -> set[int]:
        """Indices of ``words`` that belong to a scene object's name or are one of its words."""
        found = {k for s, e, _ in find_names(words, self.grounder) for k in range(s, e)}
        return found | {k for k, w in enumerate(words) if w in self.grounder.vocabulary}

    def _span_text(self, start: int, end: int) -> str:
        return self.text[start:end].strip()

    def _skip(self, seg: Segment, reason: str, start: int | None = None) -> None:
        s = seg.start if start is None else start
        self.unsupported.append((s, seg.end, self._span_text(s, seg.end), reason))

    def _resolve(self, mention: Mention) -> list[str] | None:
        """Names a mention refers to; None for a bare indefinite phrase that names nothing."""
        if mention.names:
            return mention.names
        if mention.anaphor:
            if not self.last_targets:
                raise _Skip(f"'{mention.word}' refers to no object named before")
            # "the toaster: slow down near it": the topic waiting for a change is the pronoun's
            self.pending = [p for p in self.pending if p.excepting or p.targets != self.last_targets]
            return self.last_targets if mention.anaphor == "all" else self.last_targets[-1:]
        try:
            return self.grounder.resolve(mention.phrase, plural=mention.plural)
        except GelatoError:
            if mention.soft and mention.span:  # "with the gripper open": no object, and not one expected
                start, end = mention.span
                reason = f"'{' '.join(mention.phrase)}' names no object of the scene; this part was not used"
                self.unsupported.append((start, end, self._span_text(start, end), reason))
                return None
            if mention.vague:  # "the height of the trajectory": the path itself, no object
                return None
            if mention.definite or mention.anchored:
                raise
            return None

    def _targets(self, clause: Clause) -> list[str] | None:
        targets: list[str] | None = None
        for mention in clause.mentions:
            names = self._resolve(mention)
            if names is None:
                continue
            if targets is None:
                targets = names
            elif set(names) != set(targets):
                self._skip(clause.segment, f"a second object ({', '.join(names)}) in one clause has no role")
        return targets

    # -- one clause --------------------------------------------------------------------------------
    def _take(self, clause: Clause) -> None:
        seg = clause.segment
        self._sentence(clause)
        if self._describes_unsupported(clause):
            return
        if self._edit_clause(clause):  # the edits of issue #21 (discourse_edits)
            self.previous_end = seg.end
            return
        self.previous_end = seg.end
        if clause.marked("stop") and "goal" in clause.ends and not clause.duration:
            clause = replace(clause, halt=True)  # "stop at the end": come to rest there
        placing = clause.unsupported == _MANIPULATION and clause.unsupported_phrase in _PLACING
        if placing and clause.whole_path:  # "put the goal on the toolbox", "hold a constant speed"
            clause = replace(clause, unsupported=None)
        if self.beyond or self._is_beyond(clause):
            self._beyond(clause)
            return
        if not clause.actions and any(a.kind == "angle" for a, *_ in clause.amounts):
            clause = replace(clause, unsupported=UNSUPPORTED["rotate"])  # "turn it by 45 degrees"
        if clause.duration:
            self._skip(seg, _DURATION)
            self.frames, self.last_unsupported = [], True
            return
        if clause.participle and self._participle_place(clause):
            return
        unknown = clause.unknown_head or not (clause.actions or clause.whole_path or clause.duration)
        if clause.participle and not clause.unsupported and unknown:
            # "go left frobnicating the zibble": a participle clause of its own, never a place or a
            # second object of the change before it, and never dropped
            self._skip(seg, _NO_PARTICIPLE.format(head=clause.head))
            self.frames, self.last_unsupported = [], True
            return
        if clause.unsupported:  # the whole clause: "pick it up" is no "up"
            if self.last_unsupported and clause.connective and not clause.content and not clause.mentions:
                return
            self._skip(seg, clause.unsupported)
            self.frames, self.last_unsupported = [], True
            if clause.unsupported in _PLACES and not (clause.actions or clause.has_verb):
                self.beyond = "place"  # the change that follows happens there: unsupported as well
            return
        axis_only = _axis_of_the_change(clause, self.text, self.previous_end)
        if self.last_unsupported and self.unsupported and axis_only:
            # "make a mirror image of the trajectory, front to back": how the unsupported change goes
            s, _, _, reason = self.unsupported[-1]
            self.unsupported[-1] = (s, seg.end, self._span_text(s, seg.end), reason)
            return
        try:
            clause = self._with_pending_ends(clause)
            if self._path_edits(clause):
                return
            if clause.locative_only and clause.mentions and self._is_place(clause):
                self._verbless(replace(clause, actions=[], action_phrases=[], action_intensity=[]), clause)
            elif clause.modifiers_only:
                self._modifiers(clause)
            elif not clause.actions:
                self._verbless(clause)
            else:
                self._changes(clause)
        except _Skip as skip:
            start = seg.start if skip.start is None else skip.start
            if clause.subordinate and clause.content and not clause.actions:
                start = self._retract(clause, start)  # "go faster | while the kettle is boiling"
            self._skip(seg, skip.reason, start=start)
            self.frames, self.last_unsupported = [], True

    def _describes_unsupported(self, clause: Clause) -> bool:
        """ "spiral outwards, | starting at the building blocks", "do a loop, | going around the vase": a
        participle right after an unsupported part of the same sentence says how that part goes, so it is
        reported with it (never an endpoint or a move of its own). True when it was."""
        if not (self.last_unsupported and self.unsupported) or clause.connective:
            return False
        gap = self.text[self.previous_end : clause.segment.start]
        if any(mark in gap for mark in ".!?;") or not clause.words:
            return False
        head = clause.words[0]
        if not (clause.participle or (len(head) >= 5 and head.endswith("ing") and head not in ING_NOUNS)):
            return False
        start, _, _, reason = self.unsupported[-1]
        self.unsupported[-1] = (start, clause.segment.end, self._span_text(start, clause.segment.end), reason)
        self.previous_end = clause.segment.end
        return True

    def _participle_place(self, clause: Clause) -> bool:
        """ "slow down approaching the vase", "go faster leaving the mug": a participle of moving
        relative to an object, after a change with no object, says where that change applies (as
        "when approaching the vase" does). True when the clause was read so."""
        if clause.head not in PLACE_PARTICIPLES or not clause.mentions or clause.whole_path:
            return False
        if clause.unsupported or any(
            not (a.type == "distance" and a.kind in ("direct", "weak")) for a in clause.actions
        ):
            return False  # "... moving away from the vase", "... getting closer to it": a change of its own
        if not any(d.target is None and d.type in ("speed", "cartesian") for d in self.frames):
            return False
        place = replace(clause, connective="when", actions=[], action_phrases=[], action_intensity=[],
                        action_starts=[], content=[], unknown_head=None)  # fmt: skip
        try:
            self._verbless(place)
        except _Skip as skip:
            self._skip(clause.segment, skip.reason)
            self.frames, self.last_unsupported = [], True
        return True

    # -- the whole path ----------------------------------------------------------------------------
    def _sentence(self, clause: Clause) -> None:
        """At a new sentence the "after the goal" reading ends, unless the clause follows in time."""
        gap = self.text[self.previous_end : clause.segment.start]
        if any(mark in gap for mark in ".!?;"):
            self.sentence_first = len(self.drafts)
            if not (self.beyond == "after" and clause.connective in _SEQUEL):
                self.beyond = None
        elif self.beyond == "before" and clause.connective in _SEQUEL:
            self.beyond = None  # "before the start, move left and then slow down near the vase"
        elif self.beyond == "place" and clause.connective:
            self.beyond = None  # "in the middle of the path, go higher", but "..., and slow down" is new

    def _modifiers(self, clause: Clause) -> None:
        """ "Above all, ...", "..., a lot": emphasis waits for the next change, intensity amends the last."""
        if clause.emphasis or clause.hedge:
            self.pending.append(_Pending(clause.segment.start, emphasis=clause.emphasis, hedge=clause.hedge))
        elif clause.intensity is not None and self.frames:
            for d in self.frames:
                d.intensity = clause.intensity
                d.end = max(d.end, clause.segment.end)

    def _verbless(self, clause: Clause, fallback: Clause | None = None) -> None:
        seg = clause.segment
        if clause.content or not clause.mentions:
            self._remember(clause)  # "the printer is hot, keep away": the printer is still named
            raise _Skip(_NO_TYPE)
        targets = self._targets(clause)
        if targets is None:
            raise _Skip(_NO_TYPE)
        if clause.connective in _EXCEPTING:
            self.pending.append(_Pending(seg.start, targets, clause.emphasis, clause.hedge, excepting=True))
            return
        if self._speed_at_place(clause, targets):
            return  # "slow down in the sharp turns and near the monitor": one more part of the path
        if clause.connective in _ATTACHING or fallback is not None or self.frames:
            self._place_for_edits(clause)  # "zigzag ... when near the vase": no place for a pattern
        if clause.connective in _ATTACHING or fallback is not None:
            open_frames = [d for d in self.frames if d.target is None]
            if open_frames and fallback is not None and clause.connective in _COORDINATING:
                # "go up 5 cm and near the lamp": the place of that change, or a change of its own?
                raise _Skip(_AND_PLACE.format(place=" ".join(clause.words)))
            if open_frames:
                for d in open_frames:
                    d.target = targets[0]
                    d.end = seg.end
                    d.emphasis |= clause.emphasis
                    self._place_radius(d, clause)
                self._copy_for_more_targets(open_frames, targets[1:])
                self.last_targets = targets
                return
            if self.frames and fallback is None:
                raise _Skip("this place adds a second object to a change that already has one")
        if self.last_unsupported and clause.connective:
            start, _, _, reason = self.unsupported.pop()
            self.unsupported.append((start, seg.end, self._span_text(start, seg.end), reason))
            return
        if self.frames and (clause.connective not in _ATTACHING or fallback is not None):
            copies = []
            for name in targets:
                for frame in self.frames:
                    copy = replace(
                        frame, target=name, start=seg.start, end=seg.end, fields=dict(frame.fields)
                    )
                    if clause.intensity is not None:
                        copy.intensity = clause.intensity
                    copy.emphasis = frame.emphasis or clause.emphasis
                    copies.append(copy)
            self.drafts.extend(copies)
            self.frames = copies
            self.last_targets = targets
            return
        self.pending.append(_Pending(seg.start, targets, clause.emphasis, clause.hedge, fallback=fallback))
        self.last_targets = targets  # "the toaster: slow down near it": the topic is named

    def _place_radius(self, d: Draft, clause: Clause) -> None:
        """ "slow down when within 10 cm of the vase": a place's length is the speed change's ``within``."""
        lengths = [(a.value, bound) for a, bound, _, _ in clause.amounts if a.kind in ("length", "bare")]
        if not lengths:
            return
        value, bound = lengths[0]
        if clause.inverted and bound:
            bound = "min" if bound == "max" else "max"
        if d.type == "speed" and bound != "min" and "within" not in d.fields:
            d.fields["within"] = value
        elif d.type != "speed":
            self._skip(clause.segment, f"a place within {value:g} m only limits a speed change")
        elif bound == "min":
            self._skip(clause.segment, f"a speed change beyond {value:g} m of an object has no metric field")

    def _remember(self, clause: Clause) -> None:
        """Note the objects a clause names definitely, even when the clause itself is unsupported."""
        for mention in clause.mentions:
            if mention.anaphor or not mention.definite:
                continue
            try:
                names = self._resolve(mention)
            except (GelatoError, _Skip):
                continue
            if names:
                self.last_targets = names

    def _copy_for_more_targets(self, frames: list[Draft], more: Sequence[str]) -> None:
        for name in more:
            for frame in frames:
                self.drafts.append(replace(frame, target=name, fields=dict(frame.fields)))

    def _flush_pending(self) -> None:
        """Modifiers left at the end of an instruction."""
        pending, self.pending = self.pending, []
        for p in pending:
            if p.fallback is not None:
                self._changes(p.fallback)
                continue
            if p.excepting and p.targets and self.frames:
                # "go fast, except near the person": the opposite change there
                for name in p.targets:
                    for frame in self.frames:
                        ctype, direction = OPPOSITE[(frame.type, frame.direction)]
                        self.drafts.append(
                            Draft(
                                ctype,
                                direction,
                                name,
                                p.start,
                                len(self.text.rstrip()),
                                intensity=frame.intensity,
                                emphasis=p.emphasis,
                            )
                        )
            elif p.targets or p.ends:
                end = len(self.text.rstrip())
                reason = _NO_CHANGE_THERE if p.targets else _NO_CHANGE_AT_END
                self.unsupported.append((p.start, end, self._span_text(p.start, end), reason))
            elif (p.emphasis or p.hedge) and self.frames:
                for d in self.frames:
                    d.emphasis |= p.emphasis
                    d.hedge |= p.hedge


_OPPOSITE_SIDES = {"left": "right", "right": "left", "front": "back", "back": "front", "up": "down",
                   "down": "up"}  # fmt: skip


def _axis_of_the_change(clause: Clause, text: str, previous_end: int) -> bool:
    """Is the clause only two opposite sides after a comma of the same sentence ("front to back", "from left
    to right"), which says along which axis the change before it goes?"""
    gap = text[previous_end : clause.segment.start]
    if clause.connective or any(mark in gap for mark in ".!?;") or clause.mentions or clause.amounts:
        return False
    sides = [a.direction for a in clause.actions if a.type == "cartesian"]
    if len(sides) != 2 or len(clause.actions) != 2 or _OPPOSITE_SIDES.get(str(sides[0])) != sides[1]:
        return False
    return set(clause.words) - set(clause.action_phrases) <= {"from", "to", "and", "the"}


def _lexicon_spans(words: Sequence[str]) -> list[tuple[int, int]]:
    """Token ranges of lexicon phrases that contain a connective ("back and forth", "when possible")."""
    spans = []
    for i, word in enumerate(words):
        for length, phrases in _CONNECTIVE_PHRASES.get(word, {}).items():
            if tuple(words[i : i + length]) in phrases:
                spans.append((i, i + length - 1))
    return spans


_DEFAULT_PRIORITY = PriorityConfig()


def parse_embedded(
    texts: Sequence[str], scene: Any, *, priority: PriorityConfig = _DEFAULT_PRIORITY
) -> tuple[list[dict[str, Any]], list[dict[str, str]]]:
    """Instructions (read in order, as one discourse) -> (constraint dicts, unsupported dicts).

    The constraint dicts carry ``type``, ``direction`` (not for above/below), ``target`` where there
    is one, ``intensity``, ``importance``, ``order``, ``text`` and any metric fields; they are not yet
    validated (see :func:`gelato.language.parse_instruction`).

    Raises:
        InputError: an instruction is empty or longer than ``MAX_INSTRUCTION_CHARS``.
        UnknownObjectError, AmbiguousObjectError: an object cannot be matched to exactly one name.
    """
    grounder = Grounder.from_scene(scene)
    attributes = {o.name: getattr(o, "attributes", None) for o in getattr(scene, "objects", ())}
    discourse = _Discourse(grounder, getattr(scene, "axes", None))
    for text in texts:
        if not isinstance(text, str):
            raise InputError(f"an instruction must be text, got {type(text).__name__}")
        if len(text) > MAX_INSTRUCTION_CHARS:
            raise InputError(
                f"the instruction is {len(text)} characters long; at most {MAX_INSTRUCTION_CHARS} are read"
            )
        if not any(t.kind != "punct" for t in tokenize(text)):
            raise InputError("the instruction is empty; say what to change, e.g. 'slow down near the vase'")
        before = (len(discourse.drafts), len(discourse.unsupported))
        layout = lay_out(text, discourse._object_words)  # an email's framing, a list's lines (offsets kept)
        if any(t.kind != "punct" for t in tokenize(layout.text)):
            discourse.read(layout.text)
            settle_context(layout.text, discourse.drafts, before[0], discourse.unsupported, before[1])
            read = len(discourse.drafts) > before[0]
            drop_headers(layout, discourse.unsupported, before[1], read)
        if (len(discourse.drafts), len(discourse.unsupported)) == before:
            # nothing read and nothing reported ("stay under the speed limit"): said so, never a silent
            # "success" that changed nothing
            discourse.unsupported.append((0, 0, text, "nothing in it could be read as a change of the path"))
    constraints = draft_dicts(discourse.drafts, attributes, priority)
    unsupported = [{"text": text, "reason": reason} for _, _, text, reason in discourse.unsupported]
    return constraints, unsupported
