"""What the embedded parser's rule mixins share: the discourse's state and the helpers it provides.

:class:`gelato.language.embedded._Discourse` is assembled from rule sets kept in their own modules
(:class:`~gelato.language.discourse_ends.PathEnds`, :class:`~gelato.language.discourse_changes.Changes`);
each inherits this declaration of the state they read and write and of the discourse's helpers, which
``_Discourse`` implements.
"""

from __future__ import annotations

from gelato.language.clauses import Clause, Mention
from gelato.language.drafts import Draft, _Pending
from gelato.language.tokens import Segment

__all__ = ["DiscourseRules"]


class DiscourseRules:
    """The discourse's state and helpers, as its rule sets see them."""

    drafts: list[Draft]
    frames: list[Draft]
    pending: list[_Pending]
    unsupported: list[tuple[int, int, str, str]]
    last_targets: list[str]
    last_unsupported: bool

    def _skip(self, seg: Segment, reason: str, start: int | None = None) -> None:
        raise NotImplementedError

    def _resolve(self, mention: Mention) -> list[str] | None:
        raise NotImplementedError

    def _changes(self, clause: Clause) -> None:
        raise NotImplementedError

    def _span_text(self, start: int, end: int) -> str:
        raise NotImplementedError
