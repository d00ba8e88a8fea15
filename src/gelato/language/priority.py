"""Importance of each constraint for the priority agents (paper: "Constraint Generation and Satisfaction").

The paper weighs constraints "based on the significance and fragility of the involved objects". The
embedded parser does it with three explicit factors, multiplied:

    importance = 1.0 · f_fragile · f_emphasis · f_hedge   (clipped to [0, 10])

- ``f_fragile``: the target is fragile — its ``fragile`` attribute when the scene gives one, else a
  word of its name or ``category`` in the fragility lexicon ("glass", "vase", "person", ...);
- ``f_emphasis``: the clause says it matters ("above all", "most importantly", "make sure");
- ``f_hedge``: the clause says it is optional ("if possible", "ideally").

``order`` is the position in the user's sequence (0 first), so a sequential agent follows the user
and a priority agent sorts by importance, keeping that order among equals.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from gelato.language.tokens import words_of
from gelato.language.vocabulary import FRAGILE_WORDS, singular

__all__ = ["PriorityConfig", "compute_importance", "is_fragile"]


@dataclass(frozen=True)
class PriorityConfig:
    """Factors of the importance rule (dimensionless)."""

    fragile: float = 1.5  #: a fragile target
    emphasis: float = 2.0  #: "above all", "most importantly"
    hedge: float = 0.5  #: "if possible", "ideally"
    maximum: float = 10.0  #: the records' upper bound


def is_fragile(name: str, attributes: Mapping[str, Any] | None) -> bool:
    """The object's ``fragile`` attribute if it has one (true/false, "yes"/"no"), else the lexicon."""
    attributes = attributes or {}
    flag = attributes.get("fragile")
    if isinstance(flag, bool):
        return flag
    if isinstance(flag, str) and flag.strip().lower() in ("yes", "true", "no", "false"):
        return flag.strip().lower() in ("yes", "true")
    if isinstance(flag, int | float):
        return bool(flag)
    words = set(words_of(name))
    category = attributes.get("category")
    if isinstance(category, str):
        words.update(words_of(category))
    words |= {singular(w) for w in words}
    return bool(words & FRAGILE_WORDS)


_DEFAULT = PriorityConfig()


def compute_importance(
    *, fragile: bool, emphasis: bool, hedge: bool, config: PriorityConfig = _DEFAULT
) -> float:
    """The importance rule of the module docstring."""
    value = 1.0
    if fragile:
        value *= config.fragile
    if emphasis:
        value *= config.emphasis
    if hedge:
        value *= config.hedge
    return float(min(max(value, 0.0), config.maximum))
