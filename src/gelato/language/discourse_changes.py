"""The embedded parser's rules for a clause that states a change: one constraint draft per action and
object, each action's own object when a clause holds two, metrics shared across coordination ("move
left and up by 10 cm"), and manner phrases folded into the change they describe (a part of
:class:`gelato.language.embedded._Discourse`, like :mod:`.discourse_ends`)."""

from __future__ import annotations

from collections.abc import Sequence

from gelato.language.clauses import Clause
from gelato.language.discourse_rules import DiscourseRules
from gelato.language.drafts import (
    _COORDINATING,
    _METRIC_KEYS,
    _NO_CHANGE_THERE,
    OPPOSITE,
    Draft,
    _Skip,
)
from gelato.language.metrics import fill_metrics


class Changes(DiscourseRules):
    """The discourse's rules for stated changes; its state and helpers are the discourse's."""

    def _targets(self, clause: Clause) -> list[str] | None:
        raise NotImplementedError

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
