"""The discourse's rule for the negated parts of corrections (a part of
:class:`gelato.language.embedded._Discourse`, like :mod:`.discourse_changes`).

:func:`gelato.language.corrections.take_corrections` takes a correction's negated part out of the words
before they are split into clauses ("Not slower everywhere — only after passing the X": "not slower
everywhere" goes). Read in their place, such a part gives no record, but its objects are still named, so
that a pronoun after it may refer to them ("Not above the laptop — I mean around it"); a negated part
with nothing positive beside it ("Not slower near the vase.") is reported, never read as its opposite.
"""

from __future__ import annotations

from contextlib import suppress

from gelato.errors import GelatoError
from gelato.language.clauses import Clause, analyse_segment
from gelato.language.corrections import NEGATED_ONLY, Refused
from gelato.language.discourse_rules import DiscourseRules
from gelato.language.grounding import Grounder
from gelato.language.tokens import Segment

__all__ = ["RefusedParts"]


class RefusedParts(DiscourseRules):
    """The discourse's rule for refused parts; its state and helpers are the discourse's."""

    grounder: Grounder
    refused: list[Refused]  #: the negated parts of corrections not yet passed
    previous_end: int

    def _remember(self, clause: Clause) -> None:
        raise NotImplementedError

    def _refused_before(self, position: int) -> None:
        """The negated parts of corrections before ``position``: their objects are named, and one with no
        positive part is reported."""
        while self.refused and self.refused[0].start < position:
            part = self.refused.pop(0)
            with suppress(GelatoError):  # an unknown object in what is refused is no error
                self._remember(analyse_segment(Segment(part.tokens), self.grounder))
            if part.reported:
                text = self._span_text(part.start, part.end)
                self.unsupported.append((part.start, part.end, text, NEGATED_ONLY))
                self.frames, self.last_unsupported = [], True
            self.previous_end = max(self.previous_end, part.end)
