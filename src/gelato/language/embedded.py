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
- anything no constraint type expresses goes to ``unsupported`` with a reason, and the rest is kept.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

from gelato.errors import GelatoError, InputError
from gelato.language.amounts import find_amounts
from gelato.language.clauses import Clause, Mention, analyse_segment, find_names
from gelato.language.grounding import Grounder
from gelato.language.lexicon import phrase_table
from gelato.language.metrics import fill_metrics
from gelato.language.priority import PriorityConfig, compute_importance, is_fragile
from gelato.language.tokens import MAX_INSTRUCTION_CHARS, Segment, split_clauses, tokenize

__all__ = ["OPPOSITE", "Draft", "parse_embedded"]

log = logging.getLogger(__name__)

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
_ATTACHING = frozenset(["when", "while", "whenever", "where"])
_EXCEPTING = frozenset(["except", "except for", "apart from", "other than"])
_COORDINATING = frozenset(["and", "as well as", "plus"])  #: "the vase and the cup": one noun phrase
_NO_CHANGE_THERE = "says where, but not what to change there"
_SPLITTING_WORDS = frozenset(["and", "then", "when", "where", "first", "or", "but", "while"])
_CONNECTIVE_PHRASES: dict[str, list[tuple[str, ...]]] = {}  #: by first word
for _phrase in phrase_table():
    if len(_phrase) > 1 and set(_phrase) & _SPLITTING_WORDS:
        _CONNECTIVE_PHRASES.setdefault(_phrase[0], []).append(_phrase)


@dataclass
class Draft:
    """A constraint being built, with the character span it came from."""

    type: str
    direction: str | None
    target: str | None
    start: int
    end: int
    intensity: float = 1.0
    fields: dict[str, float] = field(default_factory=dict)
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


class _Skip(Exception):
    """The clause cannot become a constraint; ``reason`` goes to ``unsupported``."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


class _Discourse:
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

    # -- entry point per instruction ---------------------------------------------------------------
    def read(self, text: str) -> None:
        self.text = text
        self.frames, self.pending, self.last_unsupported = [], [], False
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
        if clause.unsupported:  # the whole clause: "pick it up" is no "up"
            if self.last_unsupported and clause.connective and not clause.content and not clause.mentions:
                return
            self._skip(seg, clause.unsupported)
            self.frames, self.last_unsupported = [], True
            return
        try:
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

    def _is_place(self, clause: Clause) -> bool:
        """Is a verbless locative a place for a change ("Near the vase, slow down", "go left, near the
        pot", "... and near the glass")? Yes for "near"-like words; "above"/"below" are places only when
        the previous change already has one, else their own change ("go up and over the train")."""
        if clause.actions[0].type == "distance" or not self.frames or clause.subordinate:
            return True
        return all(d.target is not None for d in self.frames)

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
            raise _Skip(
                "no constraint type expresses this (supported: distance, cartesian, speed, above/below)"
            )
        targets = self._targets(clause)
        if targets is None:
            raise _Skip(
                "no constraint type expresses this (supported: distance, cartesian, speed, above/below)"
            )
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

    def _changes(self, clause: Clause) -> None:
        seg = clause.segment
        targets = self._targets(clause)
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
        for action, phrase, bound in zip(
            clause.actions, clause.action_phrases, clause.action_intensity, strict=True
        ):
            ctype, direction = action.type, action.direction
            if clause.inverted:
                ctype, direction = OPPOSITE[(ctype, direction)]
            names: list[str | None] = list(targets) if targets else [None]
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
        if self._merge_manner(drafts):
            return
        self.drafts.extend(drafts)
        self.frames = drafts
        self.last_unsupported = False
        named = [d.target for d in drafts if d.target]
        if named:
            self.last_targets = list(dict.fromkeys(named))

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
            elif p.targets:
                end = len(self.text.rstrip())
                self.unsupported.append((p.start, end, self._span_text(p.start, end), _NO_CHANGE_THERE))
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
