"""The library's errors: one base class and a few specific ones.

Every message says what was wrong and, where it can, what would be valid. The command-line interface
turns any :class:`GelatoError` into one sentence on stderr and exit status 2 (bad input).
"""

from __future__ import annotations

from collections.abc import Iterable

__all__ = [
    "AmbiguousObjectError",
    "ConstraintError",
    "GelatoError",
    "InputError",
    "LLMError",
    "SessionError",
    "UnknownObjectError",
    "ValidationError",
]


class GelatoError(Exception):
    """Base class of every error gelato raises on purpose."""


class ValidationError(GelatoError, ValueError):
    """A parameter of a primitive, pose, scene or trajectory is invalid."""


class InputError(GelatoError):
    """A file or value given by the user cannot be read (missing file, malformed JSON, wrong shape)."""


class ConstraintError(GelatoError, ValueError):
    """A constraint record is invalid: unknown type, bad field, or a target that is not in the scene."""


def _listing(names: Iterable[str]) -> str:
    return ", ".join(names) or "(none)"


class UnknownObjectError(ConstraintError):
    """An instruction or constraint names an object the scene does not have."""

    def __init__(self, name: str, available: Iterable[str]) -> None:
        self.name = name
        self.available = list(available)
        super().__init__(f"no object {name!r} in the scene; objects: {_listing(self.available)}")


class AmbiguousObjectError(ConstraintError):
    """A phrase matches several scene objects equally well."""

    def __init__(self, phrase: str, candidates: Iterable[str]) -> None:
        self.phrase = phrase
        self.candidates = list(candidates)
        super().__init__(
            f"{phrase!r} is ambiguous: it could be any of {_listing(self.candidates)}; name one of them"
        )


class LLMError(GelatoError):
    """The language-model backend failed: unreachable, timed out, or kept answering invalid output."""


class SessionError(GelatoError):
    """A session cannot do what was asked: nothing to undo or redo, nothing to repeat, nothing to do."""
