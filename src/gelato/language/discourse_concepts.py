"""The discourse's second reading (a part of :class:`gelato.language.embedded._Discourse`): what the grammar
reported unsupported, read again as concepts (:func:`gelato.language.concepts.read_concepts`).

After an instruction is read, each *unit* — a clause, or the clauses the grammar read together — that gave
no constraint and whose every part went to ``unsupported`` is offered to the concept reading; so is a
topic without a verb and the unit after it that refers back to it ("Kinks sharper than 25°? | Smooth them
away."). When the reading gives records, they take the unit's place (its ``order`` among the others) and
its reports are withdrawn; otherwise the reports stay as they were. Nothing the grammar read is changed.
"""

from __future__ import annotations

from collections.abc import Sequence

from gelato.language.clauses import Clause
from gelato.language.concepts import read_concepts
from gelato.language.drafts import Draft

#: words of a clause that refer back to the topic before it ("Smooth *them* away")
_BACK = frozenset(["them", "they", "those", "these", "it", "that"])
#: punctuation that may end a topic ("Kinks sharper than 25°? Smooth them away.", "Corners: round them")
_TOPIC_ENDS = frozenset("?:,")


class SecondReading:
    """The second reading of the discourse; its state is the discourse's."""

    text: str
    drafts: list[Draft]
    unsupported: list[tuple[int, int, str, str]]
    last_targets: list[str]

    def _read_again(self, clauses: Sequence[Clause], units: Sequence[tuple[int, int]]) -> None:
        """Offer each unit ``(first clause, clauses used)`` all of whose parts were reported unsupported to
        the concept reading (see the module docstring)."""
        failed = [self._failed(clauses[i : i + n]) for i, n in units]
        groups: list[list[Clause]] = []
        k = 0
        while k < len(units):
            i, n = units[k]
            here = list(clauses[i : i + n])
            if (
                failed[k]
                and k + 1 < len(units)
                and failed[k + 1]
                and self._topic_then_back(here, units[k + 1], clauses)
            ):
                j, m = units[k + 1]
                groups.append(here + list(clauses[j : j + m]))
                k += 2
                continue
            if failed[k]:
                groups.append(here)
            k += 1
        for group in reversed(groups):  # from the last, so the places of the earlier ones stay
            if not self._read_group(group) and len(group) > 1:
                for part in reversed(group):
                    # a part reported only together with the rest ("in the turns, | zigzag": a change and
                    # the condition it cannot take) is never read without it
                    if self._failed([part]):
                        self._read_group([part])

    def _failed(self, clauses: Sequence[Clause]) -> bool:
        """Did the clauses give no constraint, with every report about them lying within them?"""
        start, end = _span(clauses)
        if any(d.start < end and d.end > start for d in self.drafts):
            return False
        reports = [u for u in self.unsupported if u[0] < end and u[1] > start]
        return bool(reports) and all(u[0] >= start and self._within(u[1], end) for u in reports)

    def _within(self, report_end: int, end: int) -> bool:
        """Does a report ending at ``report_end`` end within a unit ending at ``end`` (or in the punctuation
        after it)?"""
        return report_end <= end or not self.text[end:report_end].strip(" .!?;,:")

    def _topic_then_back(
        self, topic: Sequence[Clause], unit: tuple[int, int], clauses: Sequence[Clause]
    ) -> bool:
        """Is ``topic`` one verbless clause, ended by "?", ":" or ",", and the unit after it one that refers
        back to it ("Kinks sharper than 25°? | Smooth them away.")?"""
        j, m = unit
        after = clauses[j : j + m]
        if len(topic) != 1 or topic[0].actions or topic[0].has_verb or topic[0].mentions:
            return False
        gap = self.text[topic[0].segment.end : after[0].segment.start]
        return any(c in _TOPIC_ENDS for c in gap) and any(w in _BACK for c in after for w in c.words)

    def _read_group(self, group: Sequence[Clause]) -> bool:
        """Read the clauses as concepts; on records, put them in the place of the clauses' reports."""
        found = read_concepts(group)
        if found is None:
            return False
        edits, target = found
        start, end = _span(group)
        self.unsupported = [
            u for u in self.unsupported if not (u[0] < end and u[1] > start and self._within(u[1], end))
        ]
        intensity = next((c.intensity for c in group if c.intensity is not None), None)
        drafts = [
            Draft(e.type, e.direction, target if e.type == "not_over" else None, start, end,
                  intensity=intensity or 1.0, fields=dict(e.fields), emphasis=any(c.emphasis for c in group),
                  hedge=any(c.hedge for c in group))
            for e in edits
        ]  # fmt: skip
        place = sum(1 for d in self.drafts if d.start < start)
        self.drafts[place:place] = drafts
        if target is not None:
            self.last_targets = [target]
        return True


def _span(clauses: Sequence[Clause]) -> tuple[int, int]:
    return min(c.segment.start for c in clauses), max(c.segment.end for c in clauses)
