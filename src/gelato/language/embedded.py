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
- anything no constraint type expresses goes to ``unsupported`` with a reason, and the rest is kept.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import replace
from typing import Any

from gelato.errors import GelatoError, InputError
from gelato.language.amounts import find_amounts
from gelato.language.clauses import Clause, Mention, analyse_segment, find_names
from gelato.language.discourse_ends import PathEnds
from gelato.language.drafts import (
    _ATTACHING,
    _CONNECTIVE_PHRASES,
    _COORDINATING,
    _DURATION,
    _EXCEPTING,
    _MANIPULATION,
    _METRIC_KEYS,
    _NO_CHANGE_AT_END,
    _NO_CHANGE_THERE,
    _PLACES,
    _PLACING,
    _SEQUEL,
    _STOP,
    OPPOSITE,
    Draft,
    _Pending,
    _Skip,
)
from gelato.language.grounding import Grounder
from gelato.language.lexicon import UNSUPPORTED
from gelato.language.metrics import fill_metrics
from gelato.language.priority import PriorityConfig, compute_importance, is_fragile
from gelato.language.tokens import MAX_INSTRUCTION_CHARS, Segment, split_clauses, tokenize

__all__ = ["OPPOSITE", "Draft", "parse_embedded"]

_NO_TYPE = (
    "no constraint type expresses this "
    "(supported: distance, cartesian, speed, above/below, endpoint, profile)"
)

log = logging.getLogger(__name__)


class _Discourse(PathEnds):
    """State carried from clause to clause (and from instruction to instruction in a list)."""

    def __init__(self, grounder: Grounder) -> None:
        self.grounder = grounder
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

    # -- entry point per instruction ---------------------------------------------------------------
    def read(self, text: str) -> None:
        self.text = text
        self.frames, self.pending, self.last_unsupported = [], [], False
        self.beyond, self.sentence_first, self.previous_end = None, len(self.drafts), 0
        first_new = len(self.drafts)
        tokens = tokenize(text)
        words = [t.text for t in tokens]
        protected = [(s, e - 1) for s, e, _ in find_names(words, self.grounder)]
        protected += _lexicon_spans(words)
        protected += [(a.start, a.end - 1) for a in find_amounts(words)]  # "30 cm or more"
        for segment in split_clauses(tokens, protected):
            self._take(analyse_segment(segment, self.grounder))
        self._flush_pending()
        for d in self.drafts[first_new:]:
            d.text = self._span_text(d.start, d.end)

    # -- helpers -----------------------------------------------------------------------------------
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
        self.previous_end = seg.end
        if clause.unsupported == _STOP and "goal" in clause.ends:  # "stop at the end": come to rest there
            clause = replace(clause, unsupported=None, halt=True)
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
        if clause.unsupported:  # the whole clause: "pick it up" is no "up"
            if self.last_unsupported and clause.connective and not clause.content and not clause.mentions:
                return
            self._skip(seg, clause.unsupported)
            self.frames, self.last_unsupported = [], True
            if clause.unsupported in _PLACES and not (clause.actions or clause.has_verb):
                self.beyond = "place"  # the change that follows happens there: unsupported as well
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
            self._skip(seg, skip.reason)
            self.frames, self.last_unsupported = [], True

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
        if clause.connective in _ATTACHING or fallback is not None:
            open_frames = [d for d in self.frames if d.target is None]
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

    def _paired(self, clause: Clause) -> list[list[str] | None] | None:
        """Each action's own object when a clause holds two changes with an object each ("walk closer
        to the bow keeping a greater distance from the briard"), else None."""
        if len(clause.actions) < 2 or len(clause.mentions) < 2:
            return None
        own = [clause.own_mention(i) for i in range(len(clause.actions))]
        if sum(m is not None for m in own) < 2:
            return None
        names = [self._resolve(m) if m is not None else None for m in own]
        if len({tuple(n) for n in names if n}) < 2:
            return None
        first = next(n for n in names if n)
        return [n or first for n in names]

    def _changes(self, clause: Clause) -> None:
        seg = clause.segment
        paired = self._paired(clause)
        targets = paired[0] if paired else self._targets(clause)
        start = seg.start
        emphasis, hedge = clause.emphasis, clause.hedge
        for p in self.pending:
            emphasis |= p.emphasis
            hedge |= p.hedge
            if targets is None and p.targets:
                targets = p.targets
                start = min(start, p.start)
            elif p.targets and set(p.targets) != set(targets or ()):
                if clause.connective in _COORDINATING and p.fallback is None and not p.excepting:
                    # "give the vase and the cup more room": the objects share the change
                    targets = list(dict.fromkeys([*p.targets, *(targets or ())]))
                    start = min(start, p.start)
                else:
                    text = self._span_text(p.start, seg.start).rstrip(",;: ")
                    self.unsupported.append((p.start, p.start + len(text), text, _NO_CHANGE_THERE))
        self.pending = []
        if targets is None and clause.connective == "where" and self.last_targets:
            targets = self.last_targets[-1:]
        drafts: list[Draft] = []
        for i, (action, phrase, bound) in enumerate(
            zip(clause.actions, clause.action_phrases, clause.action_intensity, strict=True)
        ):
            ctype, direction = action.type, action.direction
            if clause.inverted:
                ctype, direction = OPPOSITE[(ctype, direction)]
            own = paired[i] if paired else targets
            names: list[str | None] = list(own) if own else [None]
            if targets is None and ctype in ("above", "below"):
                ctype, direction = "cartesian", "up" if ctype == "above" else "down"
            elif targets is None and ctype == "distance":
                if not self.last_targets:
                    raise _Skip(f"'{phrase or ctype}' needs an object to go {direction} to; none is named")
                names = list(self.last_targets[-1:])
            for name in names:
                d = Draft(
                    ctype,
                    direction,
                    name,
                    start,
                    seg.end,
                    intensity=bound if bound is not None else 1.0,
                    emphasis=emphasis,
                    hedge=hedge,
                )
                self._metrics(d, clause, phrase, action.factor)
                d.manner = action.manner and name is None and not d.fields
                drafts.append(d)
        self._share_metrics(clause, drafts)
        if self._merge_manner(drafts):
            return
        self.drafts.extend(drafts)
        self.frames = drafts
        self.last_unsupported = False
        named = [d.target for d in drafts if d.target]
        if named:
            self.last_targets = list(dict.fromkeys(named))

    def _share_metrics(self, clause: Clause, drafts: Sequence[Draft]) -> None:
        """ "move left and up by 10 cm", "go 10 cm left and up", "away from the vase and the mug by at
        least 20 cm": coordinated changes of one kind share the metric only one of them states. Only
        for an elliptical second part, a bare direction word or object ("and go up", "and increase the
        speed a lot" state a change of their own)."""
        elliptical = not (clause.has_verb or clause.inverted or clause.intensity is not None) and all(
            phrase == "" or action.type in ("cartesian", "above", "below")
            for action, phrase in zip(clause.actions, clause.action_phrases, strict=True)
        )
        if clause.connective not in _COORDINATING or not elliptical or not self.frames:
            return
        for d in drafts:
            for f in self.frames:
                if f.type != d.type or (f.type != "cartesian" and f.direction != d.direction):
                    continue
                for key in _METRIC_KEYS:
                    if key in f.fields and key not in d.fields and not clause.amounts:
                        d.fields[key] = f.fields[key]
                    elif key in d.fields and key not in f.fields:
                        f.fields[key] = d.fields[key]

    def _merge_manner(self, drafts: list[Draft]) -> bool:
        """ "be careful and slow down near the vase": a manner phrase next to a change of the same kind
        is that change's manner, not a second (global) one. Returns True when ``drafts`` were merged
        into the previous clause's (the manner came second: "slow down near it and be careful")."""

        def covered(some: list[Draft], by: list[Draft]) -> bool:
            return all(any((a.type, a.direction) == (b.type, b.direction) for b in by) for a in some)

        if drafts and self.frames and all(d.manner for d in drafts) and covered(drafts, self.frames):
            for f in self.frames:
                f.end = max(f.end, *(d.end for d in drafts))
            return True
        if self.frames and all(f.manner for f in self.frames) and covered(self.frames, drafts):
            manners = self.frames
            self.drafts = [d for d in self.drafts if all(d is not f for f in manners)]
            for d in drafts:
                d.start = min(d.start, *(f.start for f in manners))
        return False

    def _metrics(self, d: Draft, clause: Clause, phrase: str, phrase_factor: float | None) -> None:
        """Fill the metric fields of ``d`` (:func:`~gelato.language.metrics.fill_metrics`)."""
        for note in fill_metrics(d.type, d.direction, d.target, d.fields, clause, phrase, phrase_factor):
            self._skip(clause.segment, note)
        if "factor" in d.fields:
            d.direction = "faster" if d.fields["factor"] > 1 else "slower"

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


def _lexicon_spans(words: Sequence[str]) -> list[tuple[int, int]]:
    """Token ranges of lexicon phrases that contain a connective ("back and forth", "when possible")."""
    spans = []
    for i, word in enumerate(words):
        for phrase in _CONNECTIVE_PHRASES.get(word, ()):
            if tuple(words[i : i + len(phrase)]) == phrase:
                spans.append((i, i + len(phrase) - 1))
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
    discourse = _Discourse(grounder)
    for text in texts:
        if not isinstance(text, str):
            raise InputError(f"an instruction must be text, got {type(text).__name__}")
        if len(text) > MAX_INSTRUCTION_CHARS:
            raise InputError(
                f"the instruction is {len(text)} characters long; at most {MAX_INSTRUCTION_CHARS} are read"
            )
        if not any(t.kind != "punct" for t in tokenize(text)):
            raise InputError("the instruction is empty; say what to change, e.g. 'slow down near the vase'")
        discourse.read(text)
    constraints = []
    for order, d in enumerate(discourse.drafts):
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
    unsupported = [{"text": text, "reason": reason} for _, _, text, reason in discourse.unsupported]
    return constraints, unsupported
